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
    ui.horizontal(|ui| {
        for (id, title, series) in graphs {
            ui.vertical(|ui| {
                ui.set_width(width);
                ui.horizontal(|ui| {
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
                Plot::new(id)
                    .height((height - 20.0).max(40.0))
                    .width(width)
                    .link_axis(group, [true, false])
                    .x_axis_label("s (mm)")
                    .show(ui, |pui| {
                        pui.vline(
                            VLine::new("", sel_s)
                                .color(Color32::from_rgba_unmultiplied(255, 210, 0, 120)),
                        );
                        for ser in series {
                            let pts: PlotPoints =
                                s.iter().zip(&ser.ys).map(|(&x, &y)| [x, y]).collect();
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

/// Colour of |Δτ| in the crease-cost graph.
pub const DTAU_COLOR: Color32 = Color32::from_rgb(200, 120, 230);
/// Colour of |Δβ| in the crease-cost graph.
pub const DBETA_COLOR: Color32 = Color32::from_rgb(240, 160, 40);

/// The cost along the selected additional crease (paper Fig. 7): |Δτ| (×1000, in 1/mm, so
/// that it shares the axis with the angle) and |Δβ| (degrees) against its arc length.
fn crease_cost_plot(ui: &mut egui::Ui, st: &AppState, width: f32, height: f32) {
    let k = st.crease_ui.selected;
    let id = st.design.creases.get(k).map(|c| c.id.as_str());
    ui.horizontal(|ui| {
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
    Plot::new("plot_crease_cost")
        .height((height - 20.0).max(40.0))
        .width(width)
        .x_axis_label("s along the crease (mm)")
        .show(ui, |pui| {
            let Some(along) = along else {
                return;
            };
            let dtau: PlotPoints = along.iter().map(|a| [a[0], a[1] * 1e3]).collect();
            let dbeta: PlotPoints = along.iter().map(|a| [a[0], a[2].to_degrees()]).collect();
            pui.line(Line::new("|Δτ|", dtau).color(DTAU_COLOR).width(1.5));
            pui.line(Line::new("|Δβ|", dbeta).color(DBETA_COLOR).width(1.5));
        });
}
