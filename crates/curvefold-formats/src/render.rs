//! PNG renders without a window, on the CPU: the crease pattern (tiny-skia), the folded form
//! (orthographic, a depth buffer at 3 × 3 samples per pixel, Lambert shading, two colours for
//! the two sides of the paper, creases and rulings depth-tested against the faces), or both
//! side by side.

use crate::fold::assignment;
use curvefold_engine::model::{Edge, EdgeKind, Model};
use curvefold_engine::{DVec2, DVec3};
use tiny_skia::{
    Color, FillRule, Paint, PathBuilder, Pixmap, PremultipliedColorU8, Stroke, Transform,
};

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

/// Colour (RGBA) and width (pixels) of an edge.
fn edge_style(e: &Edge) -> ([u8; 4], f32) {
    match (e.kind, assignment(e)) {
        (EdgeKind::Boundary, _) => ([20, 20, 20, 255], 1.6),
        (EdgeKind::Crease, "V") => ([40, 90, 230, 255], 2.2),
        (EdgeKind::Crease, _) => ([220, 40, 40, 255], 2.2),
        (EdgeKind::Ruling(curvefold_engine::Side::Left), _) => ([60, 150, 80, 150], 0.7),
        (EdgeKind::Ruling(_), _) => ([220, 140, 40, 150], 0.7),
        // (Not drawn: see `edges_in_drawing_order`.)
        (EdgeKind::Flat, _) => ([0, 0, 0, 0], 0.0),
    }
}

fn edge_colour(e: &Edge) -> (Paint<'static>, f32) {
    let ([r, g, b, a], w) = edge_style(e);
    (paint(r, g, b, a), w)
}

/// The model's edges, rulings first, creases and boundary after them (drawn on top).
fn edges_in_drawing_order(model: &Model) -> Vec<&curvefold_engine::model::Edge> {
    // Lines inside a face (where a trim's cut follows its curve) are no lines of the pattern.
    let mut edges: Vec<_> = (model.edges.iter())
        .filter(|e| e.kind != EdgeKind::Flat)
        .collect();
    edges.sort_by_key(|e| !matches!(e.kind, EdgeKind::Ruling(_)));
    edges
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
    // All faces as one path, filled once: filled one by one, the anti-aliased edges of two
    // faces that share an edge each covered it partly, and the background showed through
    // as a hairline along every shared edge (fans of grey lines where a trim splits faces,
    // which the SVG does not draw).
    let mut pb = PathBuilder::new();
    for f in &model.faces {
        for (i, &v) in f.vertices.iter().enumerate() {
            let (x, y) = to(model.vertices_2d[v as usize]);
            if i == 0 {
                pb.move_to(x, y)
            } else {
                pb.line_to(x, y)
            }
        }
        pb.close();
    }
    if let Some(path) = pb.finish() {
        px.fill_path(&path, &fill, FillRule::Winding, Transform::identity(), None);
    }
    for e in edges_in_drawing_order(model) {
        let (p, w) = edge_colour(e);
        let (a, b) = (
            to(model.vertices_2d[e.v[0] as usize]),
            to(model.vertices_2d[e.v[1] as usize]),
        );
        stroke_line(px, a, b, &p, w);
    }
}

/// Samples per output pixel along each axis in the folded view.
const SS: usize = 3;

/// The background colour.
const BACKGROUND: [u8; 3] = [34, 36, 40];

/// A face ready to rasterise: colour, outline (sample coordinates) and depth plane (a point
/// of it, its depth and the depth gradient in sample coordinates).
type FaceRaster = ([f32; 3], Vec<(f64, f64)>, ((f64, f64), f64, f64, f64));

/// Output rows rendered at a time (the buffers hold one band of them).
const BAND: usize = 32;

/// A band of supersampled colour and depth (larger is nearer the eye), with the depth slope
/// (per sample) of the face that each sample shows: sample rows `y0 .. y0 + h`.
struct Raster {
    w: usize,
    h: usize,
    y0: usize,
    rgb: Vec<[f32; 3]>,
    depth: Vec<f32>,
    slope: Vec<f32>,
}

impl Raster {
    /// Fills the simple polygon `p` (sample coordinates) with `colour` where its depth
    /// (`depth_at`, a plane) is nearer than what is there.
    fn polygon(
        &mut self,
        p: &[(f64, f64)],
        colour: [f32; 3],
        slope: f64,
        depth_at: impl Fn(f64, f64) -> f64,
    ) {
        let (ymin, ymax) = p
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), q| {
                (a.min(q.1), b.max(q.1))
            });
        let y0 = (ymin.floor().max(0.0) as usize).max(self.y0);
        let y1 = (ymax.ceil().max(0.0) as usize).min(self.y0 + self.h);
        let mut xs: Vec<f64> = Vec::with_capacity(8);
        for py in y0..y1 {
            let yc = py as f64 + 0.5;
            // Even-odd crossings of the scanline with the polygon's edges.
            xs.clear();
            for i in 0..p.len() {
                let (a, b) = (p[i], p[(i + 1) % p.len()]);
                if (a.1 <= yc) != (b.1 <= yc) {
                    xs.push(a.0 + (yc - a.1) / (b.1 - a.1) * (b.0 - a.0));
                }
            }
            xs.sort_by(f64::total_cmp);
            for span in xs.chunks_exact(2) {
                let x0 = (span[0] - 0.5).ceil().max(0.0) as usize;
                let x1 = ((span[1] - 0.5).floor() + 1.0).clamp(0.0, self.w as f64) as usize;
                for px in x0..x1 {
                    let z = depth_at(px as f64 + 0.5, yc) as f32;
                    let k = (py - self.y0) * self.w + px;
                    if z > self.depth[k] {
                        self.depth[k] = z;
                        self.slope[k] = slope as f32;
                        self.rgb[k] = colour;
                    }
                }
            }
        }
    }

    /// Blends a segment `width` pixels wide from `a` to `b` (sample coordinates, with their
    /// depths) where it is not behind the surface: a sample off the segment by `d` shows the
    /// face the segment lies on at up to (d + 1) × that face's slope from the segment's own
    /// depth, plus `bias` for round-off.
    fn segment(
        &mut self,
        a: (f64, f64, f64),
        b: (f64, f64, f64),
        style: ([u8; 4], f32),
        bias: f64,
    ) {
        let ([r, g, bl, al], width) = style;
        let half = 0.5 * width as f64 * SS as f64;
        let alpha = al as f32 / 255.0;
        let colour = [r as f32, g as f32, bl as f32];
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let len2 = (dx * dx + dy * dy).max(1e-12);
        let x0 = (a.0.min(b.0) - half).floor().max(0.0) as usize;
        let x1 = ((a.0.max(b.0) + half).ceil().max(0.0) as usize).min(self.w);
        let y0 = ((a.1.min(b.1) - half).floor().max(0.0) as usize).max(self.y0);
        let y1 = ((a.1.max(b.1) + half).ceil().max(0.0) as usize).min(self.y0 + self.h);
        for py in y0..y1 {
            for px in x0..x1 {
                let (cx, cy) = (px as f64 + 0.5, py as f64 + 0.5);
                let t = (((cx - a.0) * dx + (cy - a.1) * dy) / len2).clamp(0.0, 1.0);
                let (qx, qy) = (a.0 + t * dx, a.1 + t * dy);
                let d2 = (cx - qx).powi(2) + (cy - qy).powi(2);
                if d2 > half * half {
                    continue;
                }
                let z = a.2 + t * (b.2 - a.2);
                let k = (py - self.y0) * self.w + px;
                let reach = bias + (d2.sqrt() + 1.0) * self.slope[k] as f64;
                if z + reach >= self.depth[k] as f64 {
                    let c = &mut self.rgb[k];
                    for i in 0..3 {
                        c[i] += alpha * (colour[i] - c[i]);
                    }
                }
            }
        }
    }
}

fn folded(px: &mut Pixmap, model: &Model, x0: f32, width: f32, height: f32) {
    // Isometric-ish orthographic camera looking at the sheet's front (its −z side, which
    // the crease pattern shows).
    let view = DVec3::new(-0.55, 0.65, -0.52).normalize();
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
        (width as f64 - s * span.x) / 2.0,
        (height as f64 - s * span.y) / 2.0,
    );
    // The region's pixels, and every vertex in sample coordinates with its depth.
    let rx0 = (x0.max(0.0) as usize).min(px.width() as usize);
    let rw = (width.max(0.0) as usize).min(px.width() as usize - rx0);
    let rh = (height.max(0.0) as usize).min(px.height() as usize);
    let ss = SS as f64;
    let scr: Vec<(f64, f64)> = pts
        .iter()
        .map(|&p| {
            let q = off + s * (p - lo);
            (q.x * ss, q.y * ss)
        })
        .collect();
    let depth: Vec<f64> = model.vertices_3d.iter().map(|p| p.dot(view)).collect();
    let (dmin, dmax) = depth
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &d| {
            (a.min(d), b.max(d))
        });
    let bg = BACKGROUND.map(f32::from);
    let light = DVec3::new(-0.3, 0.5, 0.8).normalize();
    // Each face's colour, outline in samples and depth plane (depth is linear in the sample
    // coordinates: the gradient from the vertex triple with the largest projected area);
    // `None` for a face seen edge-on.
    let faces: Vec<FaceRaster> = model
        .faces
        .iter()
        .filter_map(|f| {
            let n = f.placement.normal();
            let lambert = (0.35 + 0.65 * n.dot(light).abs()) as f32;
            // Paper colour on the front (the sheet's −z side, which the crease pattern
            // shows), blue on the back: as in the GUI.
            let base = if n.dot(view) <= 0.0 {
                [245.0, 236.0, 214.0]
            } else {
                [150.0, 185.0, 225.0]
            };
            let v = &f.vertices;
            let mut best = (0.0, 0, 0);
            for i in 1..v.len() {
                for j in i + 1..v.len() {
                    let (a, b, c) = (scr[v[0] as usize], scr[v[i] as usize], scr[v[j] as usize]);
                    let area = (b.0 - a.0) * (c.1 - a.1) - (c.0 - a.0) * (b.1 - a.1);
                    if area.abs() > f64::abs(best.0) {
                        best = (area, i, j);
                    }
                }
            }
            let (area, i1, i2) = best;
            if area.abs() < 1e-9 {
                return None;
            }
            let (a, b, c) = (scr[v[0] as usize], scr[v[i1] as usize], scr[v[i2] as usize]);
            let (za, zb, zc) = (
                depth[v[0] as usize],
                depth[v[i1] as usize],
                depth[v[i2] as usize],
            );
            let gx = ((zb - za) * (c.1 - a.1) - (zc - za) * (b.1 - a.1)) / area;
            let gy = ((zc - za) * (b.0 - a.0) - (zb - za) * (c.0 - a.0)) / area;
            let poly = v.iter().map(|&k| scr[k as usize]).collect();
            Some((base.map(|c| c * lambert), poly, (a, za, gx, gy)))
        })
        .collect();
    // Creases and rulings on top where they are not behind a face.
    let bias = 1e-5 * (dmax - dmin).max(1e-9);
    let edges = edges_in_drawing_order(model);
    let pw = px.width() as usize;
    let pixels = px.pixels_mut();
    let w = rw * SS;
    let mut r = Raster {
        w,
        h: BAND * SS,
        y0: 0,
        rgb: vec![bg; w * BAND * SS],
        depth: vec![f32::NEG_INFINITY; w * BAND * SS],
        slope: vec![0.0; w * BAND * SS],
    };
    for band in (0..rh).step_by(BAND) {
        let rows = BAND.min(rh - band);
        r.y0 = band * SS;
        r.h = rows * SS;
        r.rgb.fill(bg);
        r.depth.fill(f32::NEG_INFINITY);
        r.slope.fill(0.0);
        for (colour, poly, (a, za, gx, gy)) in &faces {
            let slope = gx.hypot(*gy);
            r.polygon(poly, *colour, slope, |x, y| {
                za + gx * (x - a.0) + gy * (y - a.1)
            });
        }
        for e in &edges {
            let (a, b) = (e.v[0] as usize, e.v[1] as usize);
            r.segment(
                (scr[a].0, scr[a].1, depth[a]),
                (scr[b].0, scr[b].1, depth[b]),
                edge_style(e),
                bias,
            );
        }
        // Down to the output pixels: the mean of each pixel's samples.
        for y in 0..rows {
            for x in 0..rw {
                let mut c = [0.0f32; 3];
                for sy in 0..SS {
                    for sx in 0..SS {
                        let q = r.rgb[(y * SS + sy) * w + x * SS + sx];
                        for i in 0..3 {
                            c[i] += q[i];
                        }
                    }
                }
                let n = (SS * SS) as f32;
                let [cr, cg, cb] = c.map(|v| (v / n).round().clamp(0.0, 255.0) as u8);
                if let Some(p) = PremultipliedColorU8::from_rgba(cr, cg, cb, 255) {
                    pixels[(band + y) * pw + rx0 + x] = p;
                }
            }
        }
    }
}

/// Narrowest image [`png`] draws, pixels.
pub const MIN_WIDTH: u32 = 64;
/// Widest image [`png`] draws, pixels.
pub const MAX_WIDTH: u32 = 8192;

/// PNG bytes of `model`, `width` pixels wide (the height follows the view; a width outside
/// [`MIN_WIDTH`]..=[`MAX_WIDTH`] is taken as the nearer of the two).
pub fn png(model: &Model, view: View, width: u32) -> Result<Vec<u8>, String> {
    let width = width.clamp(MIN_WIDTH, MAX_WIDTH);
    let (w, h) = match view {
        View::Both => (width, width / 2),
        _ => (width, width * 3 / 4),
    };
    let mut px = Pixmap::new(w, h).ok_or("cannot allocate the image")?;
    let [br, bgc, bb] = BACKGROUND;
    px.fill(Color::from_rgba8(br, bgc, bb, 255));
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

#[cfg(test)]
mod tests {
    use super::*;

    fn raster(w: usize, h: usize) -> Raster {
        Raster {
            w,
            h,
            y0: 0,
            rgb: vec![[0.0; 3]; w * h],
            depth: vec![f32::NEG_INFINITY; w * h],
            slope: vec![0.0; w * h],
        }
    }

    /// The nearer of two overlapping faces shows, whichever is drawn first (the painter's
    /// order of face centroids got this wrong for long strips), and an edge shows on its
    /// face but not through a nearer one.
    #[test]
    fn the_depth_buffer_keeps_the_nearer_face_and_hides_edges_behind() {
        let square = [(2.0, 2.0), (18.0, 2.0), (18.0, 18.0), (2.0, 18.0)];
        let tilted = [(10.0, 0.0), (20.0, 0.0), (20.0, 20.0), (10.0, 20.0)];
        let near = [255.0, 0.0, 0.0];
        let far = [0.0, 0.0, 255.0];
        for order in [0, 1] {
            let mut r = raster(20, 20);
            // A plane at depth 1 and one rising from depth 0 at x = 10 to 2 at x = 20: it is
            // behind the first left of x = 15 and in front right of it.
            let draw_flat = |r: &mut Raster| r.polygon(&square, far, 0.0, |_, _| 1.0);
            let draw_tilted =
                |r: &mut Raster| r.polygon(&tilted, near, 0.2, |x, _| 0.2 * (x - 10.0));
            if order == 0 {
                draw_flat(&mut r);
                draw_tilted(&mut r);
            } else {
                draw_tilted(&mut r);
                draw_flat(&mut r);
            }
            let at = |x: usize, y: usize| r.rgb[y * 20 + x];
            assert_eq!(at(12, 10), far, "order {order}");
            assert_eq!(at(17, 10), near, "order {order}");
            assert_eq!(at(5, 10), far, "order {order}");
            // An edge on the flat face at x = 12 is behind the tilted one only where that
            // is nearer: it shows at x = 12 (tilted depth 0.4 < 1).
            let mut with_edge = r;
            let style = ([0, 255, 0, 255], 1.0 / SS as f32);
            with_edge.segment((12.5, 3.0, 1.0), (12.5, 17.0, 1.0), style, 1e-6);
            assert_eq!(with_edge.rgb[10 * 20 + 12], [0.0, 255.0, 0.0]);
            // The same edge at depth 0.5, at x = 17 (tilted depth 1.4): hidden.
            with_edge.segment((17.5, 3.0, 0.5), (17.5, 17.0, 0.5), style, 1e-6);
            assert_eq!(with_edge.rgb[10 * 20 + 17], near);
        }
    }
}
