//! Trimming (paper §3.2.3, Fig. 8): cutting the sheet by a drawn curve. The part of the sheet
//! on the far side of the curve from the primary crease is removed; faces that the curve
//! crosses are cut along it, following its polyline to within [`CURVE_TOL`] (each piece
//! keeps its face's rigid placement, so the model stays exact; a face cut along a curve is
//! split along flat lines, [`EdgeKind::Flat`], into convex pieces and triangles), and the
//! cut becomes sheet boundary.

use crate::bspline::BSpline;
use crate::fasthash::FastMap;
use crate::model::{EdgeKind, VertexId, signed_area};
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

/// Where segment a–b first crosses the polyline, and where that is along the polyline
/// (segment k at fraction u: k + u).
fn crossing(a: DVec2, b: DVec2, line: &[DVec2]) -> Option<(DVec2, f64)> {
    let r = b - a;
    let mut best: Option<(f64, DVec2, f64)> = None;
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
            best = Some((t, a + t * r, k as f64 + u.clamp(0.0, 1.0)));
        }
    }
    best.map(|(_, x, along)| (x, along))
}

/// A corner of a cut face: one of the face's own vertices, a point where the cut crosses
/// its boundary, or a vertex of the trim polyline inside the face (not in the mesh yet).
#[derive(Clone, Copy, PartialEq)]
enum Corner {
    Vertex(VertexId),
    Cut(VertexId),
    Curve(DVec2),
}

/// The vertices of the trim polyline `line` strictly between the positions `from` and `to`
/// along it (see [`crossing`]), in that order, leaving out those within [`SNAP`] of the
/// cut's ends `ends`; `None` when one lies outside `face` (the polyline leaves the face in
/// between: the cut then runs straight).
fn curve_between(
    line: &[DVec2],
    (from, to): (f64, f64),
    ends: [DVec2; 2],
    face: &[DVec2],
) -> Option<Vec<DVec2>> {
    let (lo, hi) = (from.min(to), from.max(to));
    let mut ks: Vec<usize> = (lo.floor() as usize + 1..line.len())
        .take_while(|&k| (k as f64) < hi)
        .collect();
    if from > to {
        ks.reverse();
    }
    let mut run = vec![ends[0]];
    run.extend(
        ks.into_iter()
            .map(|k| line[k])
            .filter(|p| ends.iter().all(|e| (*p - *e).length() >= SNAP)),
    );
    run.push(ends[1]);
    if !run
        .iter()
        .all(|&p| point_in(p, face) || on_polygon(p, face))
    {
        return None;
    }
    // Only the vertices the cut needs to follow the polyline to within CURVE_TOL.
    let mut keep = vec![false; run.len()];
    simplify(&run, 0, run.len() - 1, &mut keep);
    Some(
        (1..run.len() - 1)
            .filter(|&i| keep[i])
            .map(|i| run[i])
            .collect(),
    )
}

/// How closely (mm) a cut follows the trim polyline (1 µm, the resolution the GUI records
/// a stroke at): its vertices closer than this to the chord between the ones kept are left
/// out (Douglas–Peucker). A straight trim adds none. On fig10d-trimmed the faces then
/// leave 7.6e-5 mm² of the kept sheet uncovered (2.8 mm² when cuts ran straight across
/// each face) with 47 more faces (182); at 0.01 mm, 0.053 mm² with 11 more.
pub const CURVE_TOL: f64 = 1e-3;

/// Douglas–Peucker: marks in `keep` the points of `run[a..=b]` (ends excluded) that stay.
fn simplify(run: &[DVec2], a: usize, b: usize, keep: &mut [bool]) {
    if b <= a + 1 {
        return;
    }
    let (far, d) = (a + 1..b)
        .map(|i| (i, segment_distance(run[i], run[a], run[b])))
        .fold((a, 0.0), |x, y| if y.1 > x.1 { y } else { x });
    if d > CURVE_TOL {
        keep[far] = true;
        simplify(run, a, far, keep);
        simplify(run, far, b, keep);
    }
}

/// The rotation of the corners at `at` (flat) whose fan from the first corner has every
/// triangle the right way round (counter-clockwise, by more than 1e-9 mm²), the first
/// corner one of those `hub` allows: the first corner itself where it serves.
fn fan_start(at: &[DVec2], hub: &[bool]) -> Option<usize> {
    let n = at.len();
    (0..n).filter(|&r| hub[r]).find(|&r| {
        (1..n - 1).all(|i| {
            let (a, b, c) = (at[r], at[(r + i) % n], at[(r + i + 1) % n]);
            0.5 * (b - a).perp_dot(c - a) > 1e-9
        })
    })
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
        let poly: Vec<DVec2> = v.iter().map(|&i| mesh.v2[i as usize]).collect();
        let mut out: Vec<Corner> = Vec::with_capacity(n + 8);
        // Where the boundary last left the kept region: the cut's start, and its position
        // along the trim polyline.
        let mut left: Option<(DVec2, f64)> = None;
        for s in 0..n {
            let i = (start + s) % n;
            let j = (i + 1) % n;
            let (a, b) = (v[i], v[j]);
            if inside[i] {
                out.push(Corner::Vertex(a));
            }
            if inside[i] != inside[j] {
                let (pa, pb) = (mesh.v2[a as usize], mesh.v2[b as usize]);
                let Some((x, along)) = crossing(pa, pb, line) else {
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
                    out.push(Corner::Cut(xid));
                    left = Some((mesh.v2[xid as usize], along));
                } else {
                    // Entering again: the cut follows the trim polyline from where the
                    // boundary left (its vertices inside the face become the face's, placed
                    // by the face's rigid map: on its plane, exactly isometric), as the
                    // outline the cutter cuts does ([`outline`]). It used to run straight
                    // between the two crossings: fig10d-trimmed left 2.8 mm² uncovered.
                    let here = mesh.v2[xid as usize];
                    if let Some((from, at)) = left.take()
                        && let Some(pts) = curve_between(line, (at, along), [from, here], &poly)
                    {
                        out.extend(pts.into_iter().map(Corner::Curve));
                    }
                    out.push(Corner::Cut(xid));
                }
            }
        }
        // A crossing snapped onto the vertex next to it (within SNAP) is that vertex.
        let id_of = |c: &Corner| match *c {
            Corner::Vertex(id) | Corner::Cut(id) => Some(id),
            Corner::Curve(_) => None,
        };
        out.dedup_by(|b, a| id_of(a).is_some() && id_of(a) == id_of(b));
        while out.len() > 1
            && id_of(&out[0]).is_some()
            && id_of(&out[0]) == id_of(&out[out.len() - 1])
        {
            out.pop();
        }
        if out.len() < 3 {
            continue;
        }
        let point = |c: &Corner| match *c {
            Corner::Vertex(id) | Corner::Cut(id) => mesh.v2[id as usize],
            Corner::Curve(p) => p,
        };
        let at: Vec<DVec2> = out.iter().map(point).collect();
        // Split into pieces by the fan from one of the face's own corners (see `pieces`). A
        // face whose piece is fan-shaped from none (a curve bulging deep into it) keeps its
        // straight cuts, a convex piece.
        let hub: Vec<bool> = out.iter().map(|c| matches!(c, Corner::Vertex(_))).collect();
        let out: Vec<Corner> = match fan_start(&at, &hub) {
            Some(r) => {
                let mut out = out;
                out.rotate_left(r);
                out
            }
            None => out
                .into_iter()
                .filter(|c| !matches!(c, Corner::Curve(_)))
                .collect(),
        };
        let on_curve: Vec<bool> = out.iter().map(|c| matches!(c, Corner::Curve(_))).collect();
        let at: Vec<DVec2> = out.iter().map(point).collect();
        let ids: Vec<VertexId> = out
            .into_iter()
            .map(|c| match c {
                Corner::Vertex(id) | Corner::Cut(id) => id,
                Corner::Curve(p) => mesh.inner(p, face.placement.apply(p)),
            })
            .collect();
        if ids.len() < 3 {
            continue;
        }
        // Edges along the cut have no kind, so they become sheet boundary (one face each).
        for piece in pieces(&at, &on_curve) {
            let (first, last) = (piece[1], piece[piece.len() - 1]);
            for k in [first, last] {
                // The lines the face is split along (the ends of the fan, n − 1 and 1,
                // are the face's own edges).
                if k != 1 && k != at.len() - 1 {
                    let key = (ids[0].min(ids[k]), ids[0].max(ids[k]));
                    mesh.edge_info.insert(key, (EdgeKind::Flat, face.crease));
                }
            }
            let vs: Vec<VertexId> = piece.iter().map(|&k| ids[k]).collect();
            mesh.face_with_crease(vs, face.kind, face.placement, face.crease);
        }
    }
}

/// The cut face with corners `at` (its fan from corner 0, one of the face's own vertices,
/// the right way round, see [`fan_start`]; `on_curve`: the trim polyline's vertices inside
/// the face) as pieces to mesh, corner indices, counter-clockwise: the fan's triangles,
/// merged across each corner that is not on the curve while the piece stays convex. A
/// piece so holds curve points only at its ends, next to the hub, and never three
/// consecutive points of the cut, whose plane (the paper's flatness measure takes a vertex
/// against the plane through the next three) is barely defined: convex pieces of the
/// face's own corners and its cuts' ends (and a curve point next to the hub), and
/// triangles. Without corners on the curve, the face whole.
fn pieces(at: &[DVec2], on_curve: &[bool]) -> Vec<Vec<usize>> {
    let n = at.len();
    if !on_curve.contains(&true) {
        return vec![(0..n).collect()];
    }
    let turn = |a: DVec2, b: DVec2, c: DVec2| (b - a).perp_dot(c - b);
    let mut out = Vec::new();
    let mut cur = vec![0, 1, 2];
    for i in 2..n - 1 {
        // Triangle (0, i, i + 1): merged into `cur` (which ends at i) across corner i?
        let convex =
            turn(at[i - 1], at[i], at[i + 1]) > 0.0 && turn(at[i + 1], at[0], at[cur[1]]) > 0.0;
        if !on_curve[i] && convex {
            cur.push(i + 1);
        } else {
            out.push(std::mem::replace(&mut cur, vec![0, i, i + 1]));
        }
    }
    out.push(cur);
    out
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
