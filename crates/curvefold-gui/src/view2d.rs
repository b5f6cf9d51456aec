//! The 2D crease-pattern view: sheet, creases, rulings, control points and the start
//! point / start direction handles.

use crate::state::{AppState, crease_point_at};
use curvefold_engine::Side;
use curvefold_engine::model::EdgeKind;
use egui::{Color32, Pos2, Rect, Role, Sense, Stroke, Vec2, WidgetInfo};

/// Mountain crease colour (red).
pub const MOUNTAIN: Color32 = Color32::from_rgb(220, 40, 40);
/// Valley crease colour (blue).
pub const VALLEY: Color32 = Color32::from_rgb(40, 90, 230);
/// Left-side ruling colour.
pub const RULING_LEFT: Color32 = Color32::from_rgb(60, 150, 80);
/// Right-side ruling colour.
pub const RULING_RIGHT: Color32 = Color32::from_rgb(200, 130, 40);

/// Accessible label of the start-point handle.
pub const START_HANDLE: &str = "Start point";
/// Accessible label of the start-direction handle.
pub const DIRECTION_HANDLE: &str = "Start direction";
/// Accessible label of the crease-pattern canvas.
pub const CANVAS_2D: &str = "Crease pattern view";

/// Length of the direction handle's arm, screen points.
const ARM: f32 = 45.0;

/// Sheet (mm, y down) ↔ screen mapping with a uniform scale.
#[derive(Clone, Copy, Debug)]
pub struct SheetTransform {
    /// Screen position of the sheet's origin (top-left corner).
    pub origin: Pos2,
    /// Points per mm.
    pub scale: f32,
}

impl SheetTransform {
    /// Fits a `w × h` mm sheet into `rect` with a margin.
    pub fn fit(rect: Rect, w: f64, h: f64) -> Self {
        let margin = 24.0;
        let avail = (rect.size() - Vec2::splat(2.0 * margin)).max(Vec2::splat(10.0));
        let scale = (avail.x / w.max(1e-9) as f32).min(avail.y / h.max(1e-9) as f32);
        let size = Vec2::new(w as f32, h as f32) * scale;
        Self {
            origin: rect.center() - size / 2.0,
            scale,
        }
    }

    /// Sheet point (mm) to screen.
    pub fn to_screen(&self, p: [f64; 2]) -> Pos2 {
        self.origin + Vec2::new(p[0] as f32, p[1] as f32) * self.scale
    }

    /// Screen point to sheet (mm).
    pub fn to_sheet(&self, p: Pos2) -> [f64; 2] {
        let d = (p - self.origin) / self.scale;
        [d.x as f64, d.y as f64]
    }
}

/// Draws the crease-pattern view into the remaining space of `ui` and handles its drags.
pub fn show(ui: &mut egui::Ui, st: &mut AppState) {
    ui.horizontal(|ui| {
        ui.label("Crease pattern:");
        for (name, c) in [
            ("mountain", MOUNTAIN),
            ("valley", VALLEY),
            ("rulings left", RULING_LEFT),
            ("rulings right", RULING_RIGHT),
        ] {
            ui.label(egui::RichText::new(name).color(c).strong());
        }
    });
    let (rect, canvas) = ui.allocate_exact_size(ui.available_size(), Sense::click());
    canvas.widget_info(|| WidgetInfo::labeled(Role::Canvas, true, CANVAS_2D));
    let painter = ui.painter_at(rect);
    painter.rect_filled(rect, 0.0, Color32::from_gray(40));
    let sheet = st.design.sheet;
    let tf = SheetTransform::fit(rect, sheet.width, sheet.height);
    let sheet_rect = Rect::from_two_pos(
        tf.to_screen([0.0, 0.0]),
        tf.to_screen([sheet.width, sheet.height]),
    );
    painter.rect_filled(sheet_rect, 0.0, Color32::from_rgb(250, 248, 240));

    if let Some(model) = &st.model {
        let v = &model.vertices_2d;
        let pos = |i: u32| {
            let p = v[i as usize];
            tf.to_screen([p.x, p.y])
        };
        // Rulings first, creases over them, boundary last.
        for pass in 0..3 {
            for e in &model.edges {
                let (stroke, this_pass) = match e.kind {
                    EdgeKind::Ruling(side) => {
                        let c = if side == Side::Left {
                            RULING_LEFT
                        } else {
                            RULING_RIGHT
                        };
                        (Stroke::new(0.8, c), 0)
                    }
                    EdgeKind::Crease => {
                        let c = if e.fold_angle > 1e-9 {
                            VALLEY
                        } else if e.fold_angle < -1e-9 {
                            MOUNTAIN
                        } else {
                            Color32::GRAY
                        };
                        (Stroke::new(2.0, c), 1)
                    }
                    EdgeKind::Boundary => (Stroke::new(1.5, Color32::BLACK), 2),
                };
                if this_pass != pass || (pass == 0 && !st.view.show_rulings) {
                    continue;
                }
                painter.line_segment([pos(e.v[0]), pos(e.v[1])], stroke);
            }
        }
    } else {
        painter.rect_stroke(
            sheet_rect,
            0.0,
            Stroke::new(1.5, Color32::BLACK),
            egui::StrokeKind::Middle,
        );
    }
    if let Some(err) = &st.build_error {
        painter.text(
            rect.center(),
            egui::Align2::CENTER_CENTER,
            format!("Cannot build the model:\n{err}"),
            egui::FontId::proportional(14.0),
            Color32::from_rgb(255, 90, 90),
        );
    }
    if let Some(m) = &st.metrics
        && m.crossed_area_mm2 > 1e-3
    {
        painter.text(
            rect.left_bottom() + Vec2::new(6.0, -4.0),
            egui::Align2::LEFT_BOTTOM,
            format!(
                "Warning: rulings cross: {:.1} mm² of the sheet is covered twice",
                m.crossed_area_mm2
            ),
            egui::FontId::proportional(14.0),
            Color32::from_rgb(255, 120, 60),
        );
    }

    // Control points: select by click.
    let n = st.design.primary.control_points.len();
    if let Some(model) = &st.model {
        let mut clicked = None;
        for i in 0..n {
            let Some(p) = crease_point_at(model, st.control_s(i)) else {
                continue;
            };
            let c = tf.to_screen(p);
            let r = Rect::from_center_size(c, Vec2::splat(14.0));
            let resp = ui.interact(r, ui.scope_id().with(("cp", i)), Sense::click());
            resp.widget_info(|| {
                WidgetInfo::labeled(Role::Button, true, format!("Control point {i}"))
            });
            if resp.clicked() {
                clicked = Some(i);
            }
            let selected = i == st.selected_cp;
            let (radius, fill) = if selected {
                (6.5, Color32::from_rgb(255, 210, 0))
            } else if resp.hovered() {
                (5.0, Color32::WHITE)
            } else {
                (4.0, Color32::from_gray(230))
            };
            painter.circle(c, radius, fill, Stroke::new(1.2, Color32::BLACK));
        }
        if let Some(i) = clicked {
            st.selected_cp = i;
        }
    }

    // Start point and direction handles.
    let start = st.design.primary.start;
    let sp = tf.to_screen(start);
    let dir = st.design.primary.direction as f32;
    let arm_end = sp + Vec2::new(dir.cos(), dir.sin()) * ARM;

    let dir_resp = ui.interact(
        Rect::from_center_size(arm_end, Vec2::splat(16.0)),
        ui.scope_id().with("direction_handle"),
        Sense::drag(),
    );
    dir_resp.widget_info(|| WidgetInfo::labeled(Role::Button, true, DIRECTION_HANDLE));
    let start_resp = ui.interact(
        Rect::from_center_size(sp, Vec2::splat(18.0)),
        ui.scope_id().with("start_handle"),
        Sense::drag(),
    );
    start_resp.widget_info(|| WidgetInfo::labeled(Role::Button, true, START_HANDLE));

    if start_resp.dragged()
        && let Some(p) = start_resp.interact_pointer_pos()
    {
        let q = tf.to_sheet(p);
        st.design.primary.start = [q[0].clamp(0.0, sheet.width), q[1].clamp(0.0, sheet.height)];
    } else if dir_resp.dragged()
        && let Some(p) = dir_resp.interact_pointer_pos()
    {
        let d = p - sp;
        if d.length() > 2.0 {
            st.design.primary.direction = (d.y as f64).atan2(d.x as f64);
        }
    }

    let handle_col = |r: &egui::Response| {
        if r.dragged() || r.hovered() {
            Color32::from_rgb(255, 210, 0)
        } else {
            Color32::from_rgb(255, 0, 200)
        }
    };
    painter.line_segment([sp, arm_end], Stroke::new(2.0, handle_col(&dir_resp)));
    painter.circle_filled(arm_end, 5.0, handle_col(&dir_resp));
    painter.rect_stroke(
        Rect::from_center_size(sp, Vec2::splat(17.0)),
        2.0,
        Stroke::new(2.5, handle_col(&start_resp)),
        egui::StrokeKind::Middle,
    );
    if start_resp.hovered() || dir_resp.hovered() {
        ui.ctx().set_cursor_icon(egui::CursorIcon::Grab);
    }
}
