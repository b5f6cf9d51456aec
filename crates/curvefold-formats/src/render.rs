//! PNG renders without a window (tiny-skia, on the CPU): the crease pattern, the folded form
//! (orthographic, depth-sorted faces with Lambert shading, two colours for the two sides of
//! the paper, creases and rulings drawn in the same depth order), or both side by side.

use crate::fold::assignment;
use curvefold_engine::model::{EdgeKind, Model};
use curvefold_engine::{DVec2, DVec3};
use tiny_skia::{Color, FillRule, Paint, PathBuilder, Pixmap, Stroke, Transform};

/// What to render.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum View {
    /// The folded form.
    Folded,
    /// The crease pattern.
    Pattern,
    /// Both, side by side.
    Both,
}

fn paint(r: u8, g: u8, b: u8, a: u8) -> Paint<'static> {
    let mut p = Paint::default();
    p.set_color(Color::from_rgba8(r, g, b, a));
    p.anti_alias = true;
    p
}

fn edge_colour(kind: EdgeKind, fold_deg: f64) -> (Paint<'static>, f32) {
    match (kind, assignment(kind, fold_deg)) {
        (EdgeKind::Boundary, _) => (paint(20, 20, 20, 255), 1.6),
        (EdgeKind::Crease, "V") => (paint(40, 90, 230, 255), 2.2),
        (EdgeKind::Crease, _) => (paint(220, 40, 40, 255), 2.2),
        (EdgeKind::Ruling(curvefold_engine::Side::Left), _) => (paint(60, 150, 80, 150), 0.7),
        (EdgeKind::Ruling(_), _) => (paint(220, 140, 40, 150), 0.7),
    }
}

/// Fills the closed polygon through `points` (pixels).
fn fill_polygon(px: &mut Pixmap, points: impl Iterator<Item = (f32, f32)>, fill: &Paint) {
    let mut pb = PathBuilder::new();
    for (i, (x, y)) in points.enumerate() {
        if i == 0 {
            pb.move_to(x, y)
        } else {
            pb.line_to(x, y)
        }
    }
    pb.close();
    if let Some(path) = pb.finish() {
        px.fill_path(&path, fill, FillRule::Winding, Transform::identity(), None);
    }
}

/// Strokes the segment a–b (pixels) `width` pixels wide.
fn stroke_line(px: &mut Pixmap, a: (f32, f32), b: (f32, f32), paint: &Paint, width: f32) {
    let mut pb = PathBuilder::new();
    pb.move_to(a.0, a.1);
    pb.line_to(b.0, b.1);
    if let Some(path) = pb.finish() {
        let st = Stroke {
            width,
            ..Stroke::default()
        };
        px.stroke_path(&path, paint, &st, Transform::identity(), None);
    }
}

/// Renders `model` into a `width` × `height` pixmap region starting at x = `x0`.
fn pattern(px: &mut Pixmap, model: &Model, x0: f32, width: f32, height: f32) {
    let margin = 20.0;
    let s = ((width - 2.0 * margin) / model.sheet.w as f32)
        .min((height - 2.0 * margin) / model.sheet.h as f32);
    let ox = x0 + (width - s * model.sheet.w as f32) / 2.0;
    let oy = (height - s * model.sheet.h as f32) / 2.0;
    let to = |p: DVec2| (ox + s * p.x as f32, oy + s * p.y as f32);
    let fill = paint(250, 246, 236, 255);
    for f in &model.faces {
        fill_polygon(
            px,
            f.vertices
                .iter()
                .map(|&v| to(model.vertices_2d[v as usize])),
            &fill,
        );
    }
    let mut edges: Vec<_> = model.edges.iter().collect();
    // Rulings first, creases and boundary on top.
    edges.sort_by_key(|e| !matches!(e.kind, EdgeKind::Ruling(_)));
    for e in edges {
        let (p, w) = edge_colour(e.kind, e.fold_angle.to_degrees());
        let (a, b) = (
            to(model.vertices_2d[e.v[0] as usize]),
            to(model.vertices_2d[e.v[1] as usize]),
        );
        stroke_line(px, a, b, &p, w);
    }
}

fn folded(px: &mut Pixmap, model: &Model, x0: f32, width: f32, height: f32) {
    // Isometric-ish orthographic camera looking down at the sheet's +z side.
    let view = DVec3::new(-0.55, 0.65, 0.52).normalize();
    let right = DVec3::Z.cross(view).normalize_or(DVec3::X);
    let up = view.cross(right);
    let proj = |p: DVec3| DVec2::new(p.dot(right), -p.dot(up));
    let pts: Vec<DVec2> = model.vertices_3d.iter().map(|&p| proj(p)).collect();
    let (lo, hi) = pts.iter().fold(
        (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    );
    let span = (hi - lo).max(DVec2::splat(1e-9));
    let margin = 20.0;
    let s = ((width as f64 - 2.0 * margin) / span.x).min((height as f64 - 2.0 * margin) / span.y);
    let off = DVec2::new(
        x0 as f64 + (width as f64 - s * span.x) / 2.0,
        (height as f64 - s * span.y) / 2.0,
    );
    let to = |p: DVec2| {
        let q = off + s * (p - lo);
        (q.x as f32, q.y as f32)
    };
    let light = DVec3::new(-0.3, 0.5, 0.8).normalize();
    // Painter's algorithm: far faces first.
    let mut order: Vec<(f64, usize)> = model
        .faces
        .iter()
        .enumerate()
        .map(|(i, f)| {
            let c: DVec3 = f
                .vertices
                .iter()
                .map(|&v| model.vertices_3d[v as usize])
                .sum::<DVec3>()
                / f.vertices.len() as f64;
            (c.dot(view), i)
        })
        .collect();
    order.sort_by(|a, b| a.0.total_cmp(&b.0));
    let edge_of: std::collections::HashMap<(u32, u32), usize> = model
        .edges
        .iter()
        .enumerate()
        .map(|(i, e)| ((e.v[0].min(e.v[1]), e.v[0].max(e.v[1])), i))
        .collect();
    for (_, fi) in order {
        let f = &model.faces[fi];
        let n = f.placement.normal();
        let front = n.dot(view) >= 0.0;
        let lambert = (0.35 + 0.65 * n.dot(light).abs()) as f32;
        let (r, g, b) = if front {
            (245.0, 236.0, 214.0)
        } else {
            (150.0, 185.0, 225.0)
        };
        let fill = paint(
            (r * lambert) as u8,
            (g * lambert) as u8,
            (b * lambert) as u8,
            255,
        );
        fill_polygon(px, f.vertices.iter().map(|&v| to(pts[v as usize])), &fill);
        // This face's creases and rulings, drawn right after it so nothing shows through.
        let m = f.vertices.len();
        for i in 0..m {
            let (a, b) = (f.vertices[i], f.vertices[(i + 1) % m]);
            if let Some(&ei) = edge_of.get(&(a.min(b), a.max(b))) {
                let e = &model.edges[ei];
                let (p, w) = edge_colour(e.kind, e.fold_angle.to_degrees());
                let (pa, pb2) = (to(pts[a as usize]), to(pts[b as usize]));
                stroke_line(px, pa, pb2, &p, w);
            }
        }
    }
}

/// PNG bytes of `model`, `width` pixels wide (the height follows the view).
pub fn png(model: &Model, view: View, width: u32) -> Result<Vec<u8>, String> {
    let width = width.clamp(64, 8192);
    let (w, h) = match view {
        View::Both => (width, width / 2),
        _ => (width, width * 3 / 4),
    };
    let mut px = Pixmap::new(w, h).ok_or("cannot allocate the image")?;
    px.fill(Color::from_rgba8(34, 36, 40, 255));
    match view {
        View::Pattern => pattern(&mut px, model, 0.0, w as f32, h as f32),
        View::Folded => folded(&mut px, model, 0.0, w as f32, h as f32),
        View::Both => {
            folded(&mut px, model, 0.0, w as f32 / 2.0, h as f32);
            pattern(&mut px, model, w as f32 / 2.0, w as f32 / 2.0, h as f32);
        }
    }
    px.encode_png().map_err(|e| e.to_string())
}
