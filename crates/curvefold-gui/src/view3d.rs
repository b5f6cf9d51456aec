//! The 3D view: a CPU-projected, depth-sorted (painter's algorithm) mesh of the folded
//! paper with Lambert shading, and an orbit camera.

use crate::state::{AppState, ViewPreset, ViewSettings};
use crate::view2d::{MOUNTAIN, RULING_LEFT, RULING_RIGHT, VALLEY};
use curvefold_engine::model::{Assignment, EdgeKind, Model};
use curvefold_engine::{DVec3, Side};
use egui::{Color32, Mesh, Pos2, Rect, Role, Sense, Vec2, WidgetInfo};

/// Accessible label of the 3D canvas.
pub const CANVAS_3D: &str = "3D view";

/// Colour of the paper's front side (the sheet's −z side, which the crease pattern shows).
pub const FRONT: Color32 = Color32::from_rgb(245, 236, 210);
/// Colour of the paper's back side.
pub const BACK: Color32 = Color32::from_rgb(150, 190, 230);

/// World → camera rotation for `view`: camera x right, y down, z into the screen.
pub fn rotation(view: &ViewSettings) -> [[f64; 3]; 3] {
    let (sy, cy) = (view.yaw as f64).sin_cos();
    let (sp, cp) = (view.pitch as f64).sin_cos();
    // Rx(pitch) · Rz(yaw)
    let rz = [[cy, -sy, 0.0], [sy, cy, 0.0], [0.0, 0.0, 1.0]];
    let rx = [[1.0, 0.0, 0.0], [0.0, cp, -sp], [0.0, sp, cp]];
    let mut m = [[0.0; 3]; 3];
    for (i, row) in m.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = (0..3).map(|k| rx[i][k] * rz[k][j]).sum();
        }
    }
    m
}

fn apply(m: &[[f64; 3]; 3], p: DVec3) -> DVec3 {
    DVec3::new(
        m[0][0] * p.x + m[0][1] * p.y + m[0][2] * p.z,
        m[1][0] * p.x + m[1][1] * p.y + m[1][2] * p.z,
        m[2][0] * p.x + m[2][1] * p.y + m[2][2] * p.z,
    )
}

/// Centres the model in the view and picks a zoom that fits its projection (under the
/// current rotation) into `rect`.
pub fn fit(view: &mut ViewSettings, model: &Model, rect: Rect) {
    if model.vertices_3d.is_empty() {
        return;
    }
    let rot = rotation(view);
    let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
    for p in &model.vertices_3d {
        let c = apply(&rot, *p);
        lo = lo.min(c);
        hi = hi.max(c);
    }
    let c = (lo + hi) * 0.5;
    // Back to world coordinates: the rotation is orthonormal, its inverse its transpose.
    let t = [
        [rot[0][0], rot[1][0], rot[2][0]],
        [rot[0][1], rot[1][1], rot[2][1]],
        [rot[0][2], rot[1][2], rot[2][2]],
    ];
    let w = apply(&t, c);
    view.target = [w.x, w.y, w.z];
    let size = (hi - lo).max(DVec3::splat(1e-6));
    let zx = (rect.width() - 40.0).max(10.0) / size.x as f32;
    let zy = (rect.height() - 60.0).max(10.0) / size.y as f32;
    view.zoom = zx.min(zy);
    view.pan = [0.0, 0.0];
}

/// The preset and fit buttons above the 3D view.
pub fn toolbar(ui: &mut egui::Ui, view: &mut ViewSettings) {
    ui.horizontal_wrapped(|ui| {
        ui.label("View:");
        for (name, p) in [
            ("Top", ViewPreset::Top),
            ("Front", ViewPreset::Front),
            ("Iso", ViewPreset::Iso),
        ] {
            if ui.small_button(name).clicked() {
                let (yaw, pitch) = p.angles();
                view.yaw = yaw;
                view.pitch = pitch;
                view.fit_pending = true;
            }
        }
        if ui.small_button("Fit").clicked() {
            view.fit_pending = true;
        }
        ui.checkbox(&mut view.show_rulings, "Rulings");
    });
}

enum Prim {
    Face(usize),
    Line([DVec3; 2], Color32, f32),
}

/// Draws the 3D view into the remaining space of `ui` and handles the camera.
pub fn show(ui: &mut egui::Ui, st: &mut AppState) {
    toolbar(ui, &mut st.view);
    let (rect, resp) = ui.allocate_exact_size(ui.available_size(), Sense::click_and_drag());
    resp.widget_info(|| WidgetInfo::labeled(Role::Canvas, true, CANVAS_3D));
    let painter = ui.painter_at(rect);
    painter.rect_filled(rect, 0.0, Color32::from_gray(28));

    // Camera input.
    let shift = ui.input(|i| i.modifiers.shift);
    let selected_s = st.control_s(st.selected_cp);
    let view = &mut st.view;
    if resp.dragged_by(egui::PointerButton::Secondary)
        || resp.dragged_by(egui::PointerButton::Middle)
        || (resp.dragged_by(egui::PointerButton::Primary) && shift)
    {
        let d = resp.drag_delta();
        view.pan[0] += d.x;
        view.pan[1] += d.y;
    } else if resp.dragged_by(egui::PointerButton::Primary) {
        let d = resp.drag_delta();
        view.yaw -= d.x * 0.01;
        view.pitch = (view.pitch + d.y * 0.01).clamp(-3.1, 3.1);
    }
    if resp.hovered() {
        let scroll = ui.input(|i| i.smooth_scroll_delta.y);
        if scroll != 0.0 {
            view.zoom = (view.zoom * (scroll * 0.002).exp()).clamp(1e-3, 1e3);
        }
    }
    if resp.double_clicked() {
        view.fit_pending = true;
    }

    let Some(model) = &st.model else {
        painter.text(
            rect.center(),
            egui::Align2::CENTER_CENTER,
            "No folded form (see the error)",
            egui::FontId::proportional(14.0),
            Color32::from_rgb(255, 90, 90),
        );
        return;
    };
    if view.fit_pending {
        fit(view, model, rect);
        view.fit_pending = false;
    } else if let Some([w, h]) = view.canvas_size
        && (w - rect.width()).abs() + (h - rect.height()).abs() > 0.5
        // (A canvas squeezed to nothing keeps the zoom, and its size is not kept: the
        // next real size scales from the last real one.)
        && rect.width().min(rect.height()) >= 1.0
    {
        // A resized canvas (window, panels): zoom and pan scale with its smaller side (the
        // ratio of the smaller sides, so that a resize and its reverse cancel: the smaller
        // of the two sides' ratios left the model tiny after shrinking and enlarging).
        let k = rect.width().min(rect.height()) / w.min(h).max(1.0);
        view.zoom = (view.zoom * k).clamp(1e-3, 1e3);
        view.pan = [view.pan[0] * k, view.pan[1] * k];
    }
    if rect.width().min(rect.height()) >= 1.0 {
        view.canvas_size = Some([rect.width(), rect.height()]);
    }

    let rot = rotation(view);
    let target = DVec3::from(view.target);
    let center = rect.center() + Vec2::new(view.pan[0], view.pan[1]);
    let zoom = view.zoom;
    let cam: Vec<DVec3> = model
        .vertices_3d
        .iter()
        .map(|&p| apply(&rot, p - target))
        .collect();
    let screen = |c: DVec3| center + Vec2::new(c.x as f32, c.y as f32) * zoom;
    // While the motion plays, a model that grows out of the view is fitted again (at T =
    // 0.5 fig10d ran off the view's left edge until Fit was pressed); a still view keeps the
    // user's framing.
    if st.playing && !cam.iter().all(|&c| rect.contains(screen(c))) {
        view.fit_pending = true;
        ui.ctx().request_repaint();
    }

    // Primitives with their depth (camera z, larger = farther).
    let mut prims: Vec<(f64, Prim)> = Vec::with_capacity(model.faces.len() + model.edges.len());
    for (i, f) in model.faces.iter().enumerate() {
        if f.vertices.len() < 3 {
            continue;
        }
        let z =
            f.vertices.iter().map(|&v| cam[v as usize].z).sum::<f64>() / f.vertices.len() as f64;
        prims.push((z, Prim::Face(i)));
    }
    for e in &model.edges {
        let (color, width) = match e.kind {
            EdgeKind::Ruling(side) => {
                if !view.show_rulings {
                    continue;
                }
                let c = if side == Side::Left {
                    RULING_LEFT
                } else {
                    RULING_RIGHT
                };
                (c, 1.0)
            }
            EdgeKind::Crease => (
                if e.assignment == Assignment::Valley {
                    VALLEY
                } else {
                    MOUNTAIN
                },
                2.2,
            ),
            EdgeKind::Boundary => (Color32::from_gray(20), 1.2),
            // A line inside a face (where a trim's cut follows its curve): no line.
            EdgeKind::Flat => continue,
        };
        let (a, b) = (cam[e.v[0] as usize], cam[e.v[1] as usize]);
        // A small bias towards the viewer so an edge draws over the faces it borders.
        let z = 0.5 * (a.z + b.z) - 1e-3 * (1.0 + a.z.abs().max(b.z.abs()));
        prims.push((z, Prim::Line([a, b], color, width)));
    }
    prims.sort_by(|a, b| b.0.total_cmp(&a.0));

    let light = DVec3::new(-0.35, -0.5, -0.8).normalize();
    let mut mesh = Mesh::default();
    for (_, prim) in &prims {
        match prim {
            Prim::Face(i) => {
                let vs = &model.faces[*i].vertices;
                let pts: Vec<DVec3> = vs.iter().map(|&v| cam[v as usize]).collect();
                // Newell normal in camera space.
                let mut n = DVec3::ZERO;
                for k in 0..pts.len() {
                    let (p, q) = (pts[k], pts[(k + 1) % pts.len()]);
                    n.x += (p.y - q.y) * (p.z + q.z);
                    n.y += (p.z - q.z) * (p.x + q.x);
                    n.z += (p.x - q.x) * (p.y + q.y);
                }
                let len = n.length();
                if len <= 0.0 || !len.is_finite() {
                    continue;
                }
                let n = n / len;
                // The faces are counter-clockwise in the sheet's (y-down) coordinates; a
                // face whose normal (+z of the sheet) points away from the viewer shows its
                // −z side, the front.
                let base = if n.z > 0.0 { FRONT } else { BACK };
                let lambert = n.dot(light).abs() as f32;
                let shade = 0.35 + 0.65 * lambert;
                let col = Color32::from_rgb(
                    (base.r() as f32 * shade) as u8,
                    (base.g() as f32 * shade) as u8,
                    (base.b() as f32 * shade) as u8,
                );
                let i0 = mesh.vertices.len() as u32;
                for p in &pts {
                    mesh.colored_vertex(screen(*p), col);
                }
                for k in 1..pts.len() as u32 - 1 {
                    mesh.add_triangle(i0, i0 + k, i0 + k + 1);
                }
            }
            Prim::Line([a, b], color, width) => {
                add_line(&mut mesh, screen(*a), screen(*b), *width, *color);
            }
        }
    }
    painter.add(egui::Shape::mesh(mesh));
    // The selected control point on the folded crease, as on the pattern (the paper's
    // Fig. 5 marks it in both views).
    if let Some(p) = point_at_s(&model.primary.s, &model.primary.points_3d, selected_s) {
        painter.circle(
            screen(apply(&rot, p - target)),
            5.5,
            Color32::from_rgb(255, 210, 0),
            egui::Stroke::new(1.2, Color32::BLACK),
        );
    }
    painter.text(
        rect.left_top() + Vec2::new(6.0, 4.0),
        egui::Align2::LEFT_TOP,
        format!("Folded form  T = {:+.2}", st.fold_t),
        egui::FontId::proportional(13.0),
        Color32::from_gray(200),
    );
    // Wrapped to the canvas, from its bottom left.
    let hint = painter.layout(
        "drag: orbit · right/shift-drag: pan · scroll: zoom · double-click: fit".into(),
        egui::FontId::proportional(11.0),
        Color32::from_gray(150),
        (rect.width() - 12.0).max(40.0),
    );
    let at = rect.left_bottom() + Vec2::new(6.0, -4.0 - hint.size().y);
    painter.galley(at, hint, Color32::from_gray(150));
}

/// The point at arc length `s` of the polygon `points` with arc lengths `ss` (increasing),
/// linearly between its vertices; `None` off its ends (a crease clipped by the sheet).
fn point_at_s(ss: &[f64], points: &[DVec3], s: f64) -> Option<DVec3> {
    if ss.len() < 2 || ss.len() != points.len() {
        return None;
    }
    let (first, last) = (ss[0], ss[ss.len() - 1]);
    if !(first - 1e-9..=last + 1e-9).contains(&s) {
        return None;
    }
    let i = ss.partition_point(|&x| x < s).clamp(1, ss.len() - 1);
    let (a, b) = (ss[i - 1], ss[i]);
    let t = if b > a {
        ((s - a) / (b - a)).clamp(0.0, 1.0)
    } else {
        0.0
    };
    Some(points[i - 1].lerp(points[i], t))
}

/// Appends a line of `width` points from `a` to `b` as a quad.
fn add_line(mesh: &mut Mesh, a: Pos2, b: Pos2, width: f32, color: Color32) {
    let d = b - a;
    let len = d.length();
    if len < 1e-3 || !len.is_finite() {
        return;
    }
    let n = Vec2::new(-d.y, d.x) / len * (width * 0.5);
    let i0 = mesh.vertices.len() as u32;
    mesh.colored_vertex(a + n, color);
    mesh.colored_vertex(a - n, color);
    mesh.colored_vertex(b - n, color);
    mesh.colored_vertex(b + n, color);
    mesh.add_triangle(i0, i0 + 1, i0 + 2);
    mesh.add_triangle(i0, i0 + 2, i0 + 3);
}

#[cfg(test)]
mod tests {
    use super::point_at_s;
    use curvefold_engine::DVec3;

    #[test]
    fn a_point_at_an_arc_length_lies_on_the_polygon() {
        let ss = [0.0, 1.0, 3.0];
        let pts = [DVec3::ZERO, DVec3::X, DVec3::new(1.0, 2.0, 0.0)];
        assert_eq!(point_at_s(&ss, &pts, 0.0), Some(DVec3::ZERO));
        assert_eq!(point_at_s(&ss, &pts, 0.5), Some(DVec3::new(0.5, 0.0, 0.0)));
        assert_eq!(point_at_s(&ss, &pts, 2.0), Some(DVec3::new(1.0, 1.0, 0.0)));
        assert_eq!(point_at_s(&ss, &pts, 3.0), Some(DVec3::new(1.0, 2.0, 0.0)));
        assert_eq!(point_at_s(&ss, &pts, 3.5), None);
        assert_eq!(point_at_s(&ss[..1], &pts[..1], 0.0), None);
        assert_eq!(point_at_s(&ss, &pts[..2], 0.0), None);
    }
}
