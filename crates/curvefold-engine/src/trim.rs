//! Trimming (paper §3.2.3, Fig. 8): cutting the sheet by a drawn curve. The part of the sheet
//! on the far side of the curve from the primary crease is removed; faces that the curve
//! crosses are cut along it (each piece keeps its face's rigid placement, so the model stays
//! exact), and the cut becomes sheet boundary.

use crate::bspline::BSpline;
use crate::fasthash::FastMap;
use crate::model::{VertexId, signed_area};
use crate::region::{Mesh, clip_to_sheet};
use crate::sheet::Rect;
use glam::DVec2;

/// Cuts closer than this to a face vertex (mm) go through the vertex.
const SNAP: f64 = 1e-3;

/// Segments of the polyline that stands for a trim curve.
const SEGMENTS: usize = 240;

/// The kept region of the sheet: the polygon bounded by the trim curve (clipped to the
/// sheet) and the sheet's edge on the side of `keep`. `Err` when the curve does not cross
/// the sheet from edge to edge, or crosses itself (its two sides are then no two parts of
/// the sheet).
pub fn kept_region(
    curve: &BSpline,
    sheet: &Rect,
    keep: DVec2,
) -> Result<(Vec<DVec2>, Vec<DVec2>), String> {
    let (t0, t1) = clip_to_sheet(curve, sheet)?;
    let line: Vec<DVec2> = (0..=SEGMENTS)
        .map(|i| {
            let t = t0 + (t1 - t0) * i as f64 / SEGMENTS as f64;
            let p = curve.point(t);
            if i == 0 || i == SEGMENTS {
                sheet.snap(p)
            } else {
                p
            }
        })
        .collect();
    if let Some(p) = self_crossing(&line) {
        return Err(format!(
            "the curve crosses itself near ({:.1}, {:.1}) mm: a trim must cut the sheet along a curve that does not loop",
            p.x, p.y
        ));
    }
    let per = sheet.perimeter();
    let (a, b) = (line[0], line[SEGMENTS]);
    let (ua, ub) = (sheet.perimeter_u(a), sheet.perimeter_u(b));
    // Two candidate regions: the curve a → b, then the edge from b around to a, one way or
    // the other.
    let walk = |from: f64, to: f64| -> Vec<DVec2> {
        let len = (to - from).rem_euclid(per);
        let mut c: Vec<(f64, DVec2)> = sheet
            .corners()
            .iter()
            .map(|&(u, p)| ((u - from).rem_euclid(per), p))
            .filter(|&(w, _)| w > 1e-9 && w < len - 1e-9)
            .collect();
        c.sort_by(|x, y| x.0.total_cmp(&y.0));
        c.into_iter().map(|x| x.1).collect()
    };
    let mut r1 = line.clone();
    r1.extend(walk(ub, ua));
    let mut r2 = line.clone();
    let mut back = walk(ua, ub);
    back.reverse();
    r2.extend(back);
    let region = if point_in(keep, &r1) { r1 } else { r2 };
    let region = if signed_area(&region) < 0.0 {
        region.into_iter().rev().collect()
    } else {
        region
    };
    Ok((region, line))
}

/// The flat outline of the sheet after its trims, as a cutter cuts it: the sheet rectangle
/// cut by the trim curves `trims`, keeping the part that holds `keep` (the primary crease's
/// middle, as the build keeps), counter-clockwise in the sheet's coordinates (positive
/// signed area), a trim followed as the polyline [`kept_region`] makes of it. It is made
/// from the design alone, whatever the model's faces cover.
///
/// No trim: the sheet's four corners. One trim: [`kept_region`]'s polygon. Two or more:
/// `Ok(None)`. They are not cut successively here: each trim's kept region shares stretches
/// of the sheet's edge with the others' (collinear, overlapping boundaries, the degenerate
/// case of polygon intersection), and a later trim may cut an earlier one's region into
/// several pieces; the caller falls back to the model's boundary edges. `Err` as
/// [`kept_region`] when a trim does not cross the sheet from edge to edge.
pub fn outline(sheet: &Rect, trims: &[BSpline], keep: DVec2) -> Result<Option<Vec<DVec2>>, String> {
    match trims {
        [] => Ok(Some(sheet.corners().iter().map(|c| c.1).collect())),
        [one] => kept_region(one, sheet, keep).map(|(region, _)| Some(region)),
        _ => Ok(None),
    }
}

/// Even-odd point-in-polygon test.
pub fn point_in(p: DVec2, poly: &[DVec2]) -> bool {
    let mut c = false;
    let n = poly.len();
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        if (a.y > p.y) != (b.y > p.y) {
            let t = (p.y - a.y) / (b.y - a.y);
            if p.x < a.x + t * (b.x - a.x) {
                c = !c;
            }
        }
    }
    c
}

/// Where the polyline `line` crosses itself (two segments that are not neighbours meet), if
/// it does: a sweep along its longer axis, testing the segments whose extents overlap.
fn self_crossing(line: &[DVec2]) -> Option<DVec2> {
    let n = line.len().saturating_sub(1);
    let (lo, hi) = line
        .iter()
        .fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(*p), hi.max(*p))
        });
    let along_x = hi.x - lo.x >= hi.y - lo.y;
    let key = |p: DVec2| if along_x { p.x } else { p.y };
    let mut segs: Vec<(f64, f64, usize)> = (0..n)
        .map(|i| {
            let (a, b) = (key(line[i]), key(line[i + 1]));
            (a.min(b), a.max(b), i)
        })
        .collect();
    segs.sort_by(|p, q| p.0.total_cmp(&q.0));
    for (k, &(_, end, i)) in segs.iter().enumerate() {
        for &(start, _, j) in &segs[k + 1..] {
            if start > end {
                break;
            }
            if i.abs_diff(j) < 2 {
                continue;
            }
            let (a, b) = (line[i], line[i + 1]);
            let hit = crate::overlap::segment_params((a, b), (line[j], line[j + 1]))
                .filter(|&(t, u)| (0.0..=1.0).contains(&t) && (0.0..=1.0).contains(&u));
            if let Some((t, _)) = hit {
                return Some(a + t * (b - a));
            }
        }
    }
    None
}

/// Whether polygons `a` and `b` (either orientation) share a point: a vertex of one inside
/// the other, or two of their edges crossing (touching counts).
pub fn touches(a: &[DVec2], b: &[DVec2]) -> bool {
    fn edges(p: &[DVec2]) -> impl Iterator<Item = (DVec2, DVec2)> + '_ {
        let n = p.len();
        (0..n).map(move |i| (p[i], p[(i + 1) % n]))
    }
    let within = |t: f64| (-1e-12..=1.0 + 1e-12).contains(&t);
    a.iter().any(|&p| point_in(p, b))
        || b.iter().any(|&p| point_in(p, a))
        || edges(a).any(|e| {
            edges(b).any(|f| {
                crate::overlap::segment_params(e, f).is_some_and(|(t, u)| within(t) && within(u))
            })
        })
}

/// Where segment a–b first crosses the polyline.
fn crossing(a: DVec2, b: DVec2, line: &[DVec2]) -> Option<DVec2> {
    let r = b - a;
    let mut best: Option<(f64, DVec2)> = None;
    for k in 0..line.len() - 1 {
        let (c, d) = (line[k], line[k + 1]);
        let s = d - c;
        let den = r.perp_dot(s);
        if den.abs() < 1e-300 {
            continue;
        }
        let t = (c - a).perp_dot(s) / den;
        let u = (c - a).perp_dot(r) / den;
        if (-1e-12..=1.0 + 1e-12).contains(&t)
            && (-1e-12..=1.0 + 1e-12).contains(&u)
            && best.is_none_or(|x| t < x.0)
        {
            best = Some((t, a + t * r));
        }
    }
    best.map(|(_, x)| x)
}

/// Cuts the mesh's faces to `region` (see [`kept_region`]); `line` is the trim polyline.
pub fn apply(mesh: &mut Mesh, region: &[DVec2], line: &[DVec2]) {
    let faces = std::mem::take(&mut mesh.faces);
    let mut cross_ids: FastMap<(VertexId, VertexId), VertexId> = FastMap::default();
    for face in faces {
        let v = &face.vertices;
        let n = v.len();
        let inside: Vec<bool> = v
            .iter()
            .map(|&i| {
                let p = mesh.v2[i as usize];
                point_in(p, region) || on_polygon(p, region)
            })
            .collect();
        if inside.iter().all(|&x| x) {
            mesh.faces.push(face);
            continue;
        }
        let Some(start) = inside.iter().position(|&x| x) else {
            continue; // wholly cut off
        };
        let mut out: Vec<VertexId> = Vec::with_capacity(n + 4);
        for s in 0..n {
            let i = (start + s) % n;
            let j = (i + 1) % n;
            let (a, b) = (v[i], v[j]);
            if inside[i] {
                out.push(a);
            }
            if inside[i] != inside[j] {
                let (pa, pb) = (mesh.v2[a as usize], mesh.v2[b as usize]);
                let Some(x) = crossing(pa, pb, line) else {
                    continue;
                };
                let key = (a.min(b), a.max(b));
                // A cut within a micrometre of a vertex goes through the vertex: no sliver.
                let xid = if (x - pa).length() < SNAP {
                    a
                } else if (x - pb).length() < SNAP {
                    b
                } else {
                    // On the edge's own segment in space, so that both faces that share the
                    // edge agree on it exactly.
                    let (qa, qb) = (mesh.v3[a as usize], mesh.v3[b as usize]);
                    let t = ((x - pa).length() / (pb - pa).length()).clamp(0.0, 1.0);
                    let x3 = if qa.is_finite() && qb.is_finite() {
                        qa + t * (qb - qa)
                    } else {
                        face.placement.apply(x)
                    };
                    *cross_ids.entry(key).or_insert_with(|| mesh.inner(x, x3))
                };
                // The two pieces of a cut crease or ruling keep its kind.
                if let (Some(&info), true) = (mesh.edge_info.get(&key), xid != a && xid != b) {
                    for piece in [(a.min(xid), a.max(xid)), (b.min(xid), b.max(xid))] {
                        mesh.edge_info.insert(piece, info);
                    }
                }
                if inside[i] {
                    out.push(xid);
                } else {
                    // Entering again. The cut runs straight between the face's two crossing
                    // points: the trim curve is followed at the mesh's own resolution, and no
                    // runs of nearly collinear points make faces ill-conditioned.
                    out.push(xid);
                }
            }
        }
        // Edges along the cut have no kind, so they become sheet boundary (one face each).
        mesh.face_with_crease(out, face.kind, face.placement, face.crease);
    }
}

fn on_polygon(p: DVec2, poly: &[DVec2]) -> bool {
    let n = poly.len();
    (0..n).any(|i| segment_distance(p, poly[i], poly[(i + 1) % n]) < 1e-9)
}

/// Distance (mm) from `p` to the segment `a`–`b`.
pub fn segment_distance(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    let ab = b - a;
    let t = ((p - a).dot(ab) / ab.length_squared().max(1e-300)).clamp(0.0, 1.0);
    (a + t * ab - p).length()
}
