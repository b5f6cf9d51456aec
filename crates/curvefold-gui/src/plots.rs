//! Graphs of the crease parameters along arc length s (egui_plot).

use crate::state::{AppState, interp};
use egui::Color32;
use egui_plot::{Line, MarkerShape, Plot, PlotPoints, Points, VLine};

/// One plotted series: name, colour and values at the crease vertices.
struct Series {
    name: &'static str,
    color: Color32,
    ys: Vec<f64>,
}

/// Draws the four graphs side by side in the remaining space of `ui`.
pub fn show(ui: &mut egui::Ui, st: &AppState) {
    let Some(model) = &st.model else {
        ui.label("No model to plot.");
        return;
    };
    let s = &model.primary.s;
    let smp = &model.primary.samples;
    let beta = &model.primary.beta;
    let k: Vec<f64> = smp.iter().map(|x| x.k).collect();
    let k2d: Vec<f64> = smp.iter().map(|x| x.k2d).collect();
    let tau: Vec<f64> = smp.iter().map(|x| x.tau).collect();
    let dalpha: Vec<f64> = smp.iter().map(|x| x.dalpha).collect();
    let alpha: Vec<f64> = smp.iter().map(|x| x.alpha.to_degrees()).collect();
    let bl: Vec<f64> = beta.iter().map(|b| b.left.to_degrees()).collect();
    let br: Vec<f64> = beta.iter().map(|b| b.right.to_degrees()).collect();

    let graphs: [(&str, &str, Vec<Series>); 4] = [
        (
            "plot_k",
            "curvature (1/mm):",
            vec![
                Series {
                    name: "k",
                    color: Color32::from_rgb(230, 90, 60),
                    ys: k,
                },
                Series {
                    name: "k2D",
                    color: Color32::from_rgb(80, 160, 240),
                    ys: k2d,
                },
            ],
        ),
        (
            "plot_tau",
            "torsion (1/mm), rate (rad/mm):",
            vec![
                Series {
                    name: "τ",
                    color: Color32::from_rgb(200, 120, 230),
                    ys: tau,
                },
                Series {
                    name: "dα/ds",
                    color: Color32::from_rgb(120, 200, 120),
                    ys: dalpha,
                },
            ],
        ),
        (
            "plot_alpha",
            "fold angle (°):",
            vec![Series {
                name: "α",
                color: Color32::from_rgb(240, 200, 60),
                ys: alpha,
            }],
        ),
        (
            "plot_beta",
            "ruling angle (°):",
            vec![
                Series {
                    name: "β left",
                    color: crate::view2d::RULING_LEFT,
                    ys: bl,
                },
                Series {
                    name: "β right",
                    color: crate::view2d::RULING_RIGHT,
                    ys: br,
                },
            ],
        ),
    ];

    let n_cp = st.design.primary.control_points.len();
    let cps: Vec<f64> = (0..n_cp).map(|i| st.control_s(i)).collect();
    let sel_s = st.control_s(st.selected_cp);
    let group = egui::Id::unique("plots_s_axis");
    let height = ui.available_height() - 4.0;
    let width = (ui.available_width() - 4.0 * ui.spacing().item_spacing.x) / 5.0;
    // Two points (the min and the max) per pixel column is all a line can show.
    let max_points = (2.0 * width * ui.ctx().pixels_per_point()).max(16.0) as usize;
    ui.horizontal(|ui| {
        for (id, title, series) in graphs {
            ui.vertical(|ui| {
                ui.set_width(width);
                let header = ui.horizontal_wrapped(|ui| {
                    ui.label(egui::RichText::new(title).small().strong());
                    for ser in &series {
                        ui.label(
                            egui::RichText::new(ser.name)
                                .small()
                                .strong()
                                .color(ser.color),
                        );
                    }
                });
                // A constant series (Fig. 11 a's α, τ = 0) gets a range around its value:
                // egui_plot's own spans hundreds of units around a flat line.
                let (lo, hi) = (series.iter().flat_map(|ser| ser.ys.iter()))
                    .filter(|v| v.is_finite())
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                        (a.min(v), b.max(v))
                    });
                let pad = (0.1 * hi.abs().max(lo.abs())).max(1e-3);
                let flat = lo.is_finite() && hi - lo < 1e-9 * (1.0 + hi.abs());
                let (y0, y1) = if flat { (lo - pad, hi + pad) } else { (lo, hi) };
                Plot::new(id)
                    .include_y(if y0.is_finite() { y0 } else { 0.0 })
                    .include_y(if y1.is_finite() { y1 } else { 0.0 })
                    .y_grid_spacer(egui_plot::uniform_grid_spacer(steps_125))
                    .y_axis_formatter(y_label)
                    // s in steps of 1, 2 or 5 × 10ⁿ, as the cost graph's: with steps of 10ⁿ
                    // a crease of 253 mm (Fig. 11) in a narrow graph had only "0" on its axis.
                    .x_grid_spacer(egui_plot::uniform_grid_spacer(steps_125))
                    // What the title leaves: at a small window it wraps to two or three
                    // lines, and a plot of the height less one line pushed its first
                    // lines out of the panel ("k k2D" with no "curvature").
                    .height(plot_height(height, header.response.rect.height()))
                    .width(width)
                    .link_axis(group, [true, false])
                    .x_axis_label("s (mm)")
                    .show(ui, |pui| {
                        pui.vline(
                            VLine::new("", sel_s)
                                .color(Color32::from_rgba_unmultiplied(255, 210, 0, 120)),
                        );
                        for ser in series {
                            let pts = PlotPoints::new(envelope(s, &ser.ys, max_points));
                            pui.line(Line::new(ser.name, pts).color(ser.color).width(1.5));
                            let marks: PlotPoints =
                                cps.iter().map(|&x| [x, interp(s, &ser.ys, x)]).collect();
                            pui.points(
                                Points::new("", marks)
                                    .shape(MarkerShape::Circle)
                                    .radius(3.0)
                                    .color(ser.color),
                            );
                        }
                    });
            });
        }
        ui.vertical(|ui| {
            ui.set_width(width);
            crease_cost_plot(ui, st, width, height);
        });
    });
}

/// The points (x, y) of a line, at most about `max_points` of them: all if there are few
/// enough, else the first and last and, in each of `max_points / 2` runs of consecutive
/// samples, the lowest and the highest in their order along x (so no peak is lost).
pub fn envelope(xs: &[f64], ys: &[f64], max_points: usize) -> Vec<[f64; 2]> {
    let n = xs.len().min(ys.len());
    let bins = (max_points / 2).max(1);
    if n <= max_points.max(2) {
        return (0..n).map(|i| [xs[i], ys[i]]).collect();
    }
    let mut out = Vec::with_capacity(2 * bins + 2);
    out.push([xs[0], ys[0]]);
    for b in 0..bins {
        let (lo, hi) = (1 + b * (n - 2) / bins, 1 + (b + 1) * (n - 2) / bins);
        if lo >= hi {
            continue;
        }
        let by = |a: &usize, c: &usize| ys[*a].total_cmp(&ys[*c]);
        let (Some(min), Some(max)) = ((lo..hi).min_by(by), (lo..hi).max_by(by)) else {
            continue;
        };
        for i in [min.min(max), min.max(max)] {
            out.push([xs[i], ys[i]]);
        }
    }
    out.push([xs[n - 1], ys[n - 1]]);
    out.dedup();
    out
}

/// Colour of |Δτ| in the crease-cost graph.
pub const DTAU_COLOR: Color32 = Color32::from_rgb(200, 120, 230);
/// Colour of |Δβ| in the crease-cost graph.
pub const DBETA_COLOR: Color32 = Color32::from_rgb(240, 160, 40);

/// A plot's height under a title `title` points high, in a column `height` points high:
/// the same as under one line of title (a row of 20 points), less where the title wraps.
fn plot_height(height: f32, title: f32) -> f32 {
    (height - 20.0_f32.max(title)).max(40.0)
}

/// The cost along the selected additional crease (paper Fig. 7): |Δτ| (×1000, in 1/mm, so
/// that it shares the axis with the angle) and |Δβ| (degrees) against its arc length.
fn crease_cost_plot(ui: &mut egui::Ui, st: &AppState, width: f32, height: f32) {
    let k = st.crease_ui.selected;
    let id = st.design.creases.get(k).map(|c| c.id.as_str());
    let header = ui.horizontal_wrapped(|ui| {
        let title = match id {
            Some(id) => format!("cost along {id}:"),
            None => "cost along a crease:".to_string(),
        };
        ui.label(egui::RichText::new(title).small().strong());
        ui.label(
            egui::RichText::new("|Δτ| ×1000 (1/mm)")
                .small()
                .strong()
                .color(DTAU_COLOR),
        );
        ui.label(
            egui::RichText::new("|Δβ| (°)")
                .small()
                .strong()
                .color(DBETA_COLOR),
        );
    });
    let along = st.crease_ui.costs_of(k).map(|c| c.along.as_slice());
    let plot_h = plot_height(height, header.response.rect.height());
    // Nothing to plot: say why in the graph's place (an empty plot's default axes, −1..1,
    // put their tick labels over each other in the corner).
    let Some(along) = along.filter(|a| !a.is_empty()) else {
        let why = match (id, along) {
            (None, _) => "No additional crease: ADD, then draw one.",
            (Some(_), Some(_)) => "Nothing of this crease is left after the trims.",
            (Some(_), None) => "No cost: this crease is not built at T = 0.",
        };
        ui.allocate_ui(egui::vec2(width, plot_h), |ui| {
            ui.centered_and_justified(|ui| {
                ui.label(egui::RichText::new(why).small().weak());
            });
        });
        return;
    };
    Plot::new("plot_crease_cost")
        .y_grid_spacer(egui_plot::uniform_grid_spacer(steps_125))
        .y_axis_formatter(y_label)
        .x_grid_spacer(egui_plot::uniform_grid_spacer(steps_125))
        .height(plot_h)
        .width(width)
        .x_axis_label("s along the crease (mm)")
        .show(ui, |pui| {
            let xs: Vec<f64> = along.iter().map(|a| a[0]).collect();
            let max_points = (2.0 * width * pui.ctx().pixels_per_point()).max(16.0) as usize;
            let ys: Vec<f64> = along.iter().map(|a| a[1] * 1e3).collect();
            let dtau = PlotPoints::new(envelope(&xs, &ys, max_points));
            let ys: Vec<f64> = along.iter().map(|a| a[2].to_degrees()).collect();
            let dbeta = PlotPoints::new(envelope(&xs, &ys, max_points));
            pui.line(Line::new("|Δτ|", dtau).color(DTAU_COLOR).width(1.5));
            pui.line(Line::new("|Δβ|", dbeta).color(DBETA_COLOR).width(1.5));
        });
}

/// The y grid's three step sizes: the smallest 1, 2 or 5 × 10ⁿ at or above egui_plot's
/// minimal step, then multiples of it (1 → 5 → 10, 2 → 10 → 20, 5 → 10 → 50), so that the
/// labelled ticks are evenly spaced. Its default (steps of 10ⁿ only) left the graphs' short
/// y axes one tick label ("0.0") on a torsion range of 0.001–0.014.
fn steps_125(input: egui_plot::GridInput) -> [f64; 3] {
    let base = input.base_step_size.max(f64::MIN_POSITIVE);
    let decade = 10f64.powf(base.log10().floor());
    let (m, k) = [(1.0, [5.0, 10.0]), (2.0, [5.0, 10.0]), (5.0, [2.0, 10.0])]
        .into_iter()
        .find(|&(m, _)| m * decade >= base * (1.0 - 1e-9))
        .unwrap_or((10.0, [5.0, 10.0]));
    let a = m * decade;
    [a, k[0] * a, k[1] * a]
}

/// A y tick label with as many decimals as its step needs (0.0095 at a step of 0.0005, where
/// egui_plot's default rounds to 3 decimals and labels two ticks "0.010").
fn y_label(mark: egui_plot::GridMark, _range: &std::ops::RangeInclusive<f64>) -> String {
    let decimals = (-mark.step_size.log10() - 1e-9).ceil().clamp(0.0, 12.0) as usize;
    format!("{:.*}", decimals, mark.value)
}

#[cfg(test)]
mod tests {
    use super::{envelope, steps_125, y_label};

    #[test]
    fn envelope_keeps_short_lines_and_the_extremes_of_long_ones() {
        let xs: Vec<f64> = (0..10).map(f64::from).collect();
        let ys: Vec<f64> = xs.iter().map(|x| x * x).collect();
        assert_eq!(envelope(&xs, &ys, 100).len(), 10);

        let n = 5000;
        let xs: Vec<f64> = (0..n).map(|i| i as f64 * 0.1).collect();
        let mut ys: Vec<f64> = xs.iter().map(|x| x.sin()).collect();
        ys[1234] = 50.0; // one spike
        ys[4321] = -50.0;
        let e = envelope(&xs, &ys, 300);
        assert!(e.len() <= 302, "{}", e.len());
        assert_eq!(e.first(), Some(&[xs[0], ys[0]]));
        assert_eq!(e.last(), Some(&[xs[n - 1], ys[n - 1]]));
        assert!(e.contains(&[xs[1234], 50.0]) && e.contains(&[xs[4321], -50.0]));
        assert!(e.windows(2).all(|w| w[0][0] < w[1][0]), "in order along x");
        let (lo, hi) = e
            .iter()
            .fold((f64::MAX, f64::MIN), |(l, h), p| (l.min(p[1]), h.max(p[1])));
        assert_eq!((lo, hi), (-50.0, 50.0));
    }

    #[test]
    fn y_grid_steps_are_1_2_5_and_multiples_of_each_other() {
        let at = |base: f64| {
            steps_125(egui_plot::GridInput {
                bounds: (0.0, 1.0),
                base_step_size: base,
            })
        };
        for (base, want) in [
            (0.0009, [0.001, 0.005, 0.01]),
            (0.0011, [0.002, 0.01, 0.02]),
            (3.0, [5.0, 10.0, 50.0]),
            (7.0, [10.0, 50.0, 100.0]),
        ] {
            let got = at(base);
            for (g, w) in got.iter().zip(want) {
                assert!((g - w).abs() < 1e-12 * w, "{base}: {got:?}");
            }
        }
        let mark = |value, step_size| egui_plot::GridMark { value, step_size };
        assert_eq!(y_label(mark(0.0095, 0.0005), &(0.0..=1.0)), "0.0095");
        assert_eq!(y_label(mark(0.005, 0.005), &(0.0..=1.0)), "0.005");
        assert_eq!(y_label(mark(50.0, 10.0), &(0.0..=1.0)), "50");
    }
}
