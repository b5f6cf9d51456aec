//! Graphs of the crease parameters along arc length s (egui_plot).

use crate::state::{AppState, interp};
use egui::Color32;
use egui_plot::{Line, MarkerShape, Plot, PlotPoints, Points, VLine};

/// One plotted series: name, colour, values at arc lengths `xs` and the marks of the
/// control points.
struct Series {
    name: &'static str,
    color: Color32,
    xs: Vec<f64>,
    ys: Vec<f64>,
    marks: Vec<[f64; 2]>,
}

/// Arc lengths at which [`show`] draws the crease's parameters where the crease leaves the
/// sheet (its vertices are only on the sheet): this many over the whole crease, with them.
const WHOLE_CREASE_POINTS: usize = 400;

/// The four graphs of [`show`]: id, title and series each.
fn graphs(
    st: &AppState,
    model: &curvefold_engine::Model,
) -> [(&'static str, &'static str, Vec<Series>); 4] {
    let vertex_s = &model.primary.s;
    let beta = &model.primary.beta;
    let f = curvefold_engine::crease::CreaseFunctions::new(&st.design.primary);
    let length = st.design.primary.length;
    let clipped =
        vertex_s.first().is_some_and(|&a| a > 0.0) || vertex_s.last().is_some_and(|&b| b < length);
    let whole: Vec<f64>;
    let s: &[f64] = if clipped {
        let n = WHOLE_CREASE_POINTS;
        let mut all: Vec<f64> = (0..=n).map(|i| length * i as f64 / n as f64).collect();
        all.extend(vertex_s);
        all.sort_by(f64::total_cmp);
        all.dedup();
        whole = all;
        &whole
    } else {
        vertex_s
    };
    let smp: Vec<curvefold_engine::crease::Sample> =
        s.iter().map(|&x| f.sample(x, model.fold)).collect();
    let bl: Vec<f64> = beta.iter().map(|b| b.left.to_degrees()).collect();
    let br: Vec<f64> = beta.iter().map(|b| b.right.to_degrees()).collect();
    let cps: Vec<f64> = (0..st.design.primary.control_points.len())
        .map(|i| st.control_s(i))
        .collect();
    // A parameter `g` of the samples along the crease, and at the control points their own
    // values (at the folding position).
    let series = |name, color, g: fn(&curvefold_engine::crease::Sample) -> f64| Series {
        name,
        color,
        xs: s.to_vec(),
        ys: smp.iter().map(g).collect(),
        marks: (cps.iter())
            .map(|&x| [x, g(&f.sample(x, model.fold))])
            .collect(),
    };
    // (The ruling angles' marks where the control point is among the vertices.)
    let inside = |x: f64| {
        vertex_s.first().is_some_and(|&a| x >= a) && vertex_s.last().is_some_and(|&b| x <= b)
    };
    let ruling_series = |name, color, ys: Vec<f64>| {
        let marks = (cps.iter().copied())
            .filter(|&x| inside(x))
            .map(|x| [x, interp(vertex_s, &ys, x)])
            .collect();
        Series {
            name,
            color,
            xs: vertex_s.to_vec(),
            ys,
            marks,
        }
    };

    [
        (
            "plot_k",
            "curvature (1/mm):",
            vec![
                series("k", Color32::from_rgb(230, 90, 60), |x| x.k),
                series("k2D", Color32::from_rgb(80, 160, 240), |x| x.k2d),
            ],
        ),
        (
            "plot_tau",
            "torsion (1/mm), rate (rad/mm):",
            vec![
                series("τ", Color32::from_rgb(200, 120, 230), |x| x.tau),
                series("dα/ds", Color32::from_rgb(120, 200, 120), |x| x.dalpha),
            ],
        ),
        (
            "plot_alpha",
            "fold angle (°):",
            vec![series("α", Color32::from_rgb(240, 200, 60), |x| {
                x.alpha.to_degrees()
            })],
        ),
        (
            "plot_beta",
            "ruling angle (°):",
            vec![
                ruling_series("β left", crate::view2d::RULING_LEFT, bl),
                ruling_series("β right", crate::view2d::RULING_RIGHT, br),
            ],
        ),
    ]
}

/// Draws the four graphs side by side in the remaining space of `ui`.
///
/// The parameters (k, k2D, τ, dα/ds, α at the folding position) are drawn along the whole
/// crease, with a mark at each control point at its value; where the crease leaves the sheet
/// the model's vertices are only on its part on the sheet, and the parameters are sampled
/// over the rest too (the marks beyond it sat on the last vertex's value). The ruling angles
/// exist at the vertices only: their marks are drawn where the control point is among them.
pub fn show(ui: &mut egui::Ui, st: &AppState) {
    let Some(model) = &st.model else {
        ui.label("No model to plot.");
        return;
    };
    let graphs = graphs(st, model);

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
                        // (Whole on a line: "β left" is two words.)
                        ui.add(
                            egui::Label::new(
                                egui::RichText::new(ser.name)
                                    .small()
                                    .strong()
                                    .color(ser.color),
                            )
                            .extend(),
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
                            let pts = PlotPoints::new(envelope(&ser.xs, &ser.ys, max_points));
                            pui.line(Line::new(ser.name, pts).color(ser.color).width(1.5));
                            let marks: PlotPoints = ser.marks.into_iter().collect();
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
        // Each series' name whole on a line: wrapped inside, "(°)" was left on a line of
        // its own.
        for (name, color) in [("|Δτ| ×1000 (1/mm)", DTAU_COLOR), ("|Δβ| (°)", DBETA_COLOR)] {
            ui.add(
                egui::Label::new(egui::RichText::new(name).small().strong().color(color)).extend(),
            );
        }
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
    use super::{envelope, graphs, steps_125, y_label};
    use crate::state::AppState;

    /// A crease that leaves the sheet: each control point's mark is at its own value, on the
    /// curve drawn over the whole crease (the marks past the sheet sat on the last vertex's
    /// value, τ 0.0017 where the point says 0.004); the ruling angles', which exist at the
    /// vertices only, where the control point is among them.
    #[test]
    fn marks_are_at_the_control_points_values_where_the_crease_leaves_the_sheet() {
        let mut d = crate::state::default_design();
        d.primary.length = 2000.0;
        let st = AppState::new(d.clone());
        let model = st.model.as_ref().expect("it builds");
        let last = *model.primary.s.last().unwrap();
        assert!(last < 400.0, "premise: clipped at {last} mm");
        let g = graphs(&st, model);
        let (tau, alpha, beta) = (&g[1].2[0], &g[2].2[0], &g[3].2[0]);
        assert_eq!((tau.name, alpha.name, beta.name), ("τ", "α", "β left"));
        let n = d.primary.control_points.len();
        assert_eq!((tau.marks.len(), alpha.marks.len()), (n, n));
        for (i, cp) in d.primary.control_points.iter().enumerate() {
            let s = d.primary.control_s(i);
            assert_eq!(tau.marks[i][0], s);
            assert!(
                (tau.marks[i][1] - cp.tau).abs() < 1e-12,
                "{i}: {:?}",
                tau.marks[i]
            );
            assert!((alpha.marks[i][1] - cp.alpha.to_degrees()).abs() < 1e-9);
        }
        // The curves run over the whole crease, the ruling angles' over the vertices.
        assert_eq!(tau.xs.last(), Some(&2000.0));
        assert_eq!(beta.xs.last(), Some(&last));
        let on_sheet = (0..n).filter(|&i| d.primary.control_s(i) <= last).count();
        assert!(on_sheet < n);
        assert_eq!(beta.marks.len(), on_sheet);
    }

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
