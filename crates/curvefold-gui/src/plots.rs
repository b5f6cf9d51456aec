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
    let width = (ui.available_width() - 3.0 * ui.spacing().item_spacing.x) / 4.0;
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
    });
}
