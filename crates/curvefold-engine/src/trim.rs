//! Trimming (paper §3.2.3, Fig. 8): cutting the sheet by a drawn curve. The part of the sheet
//! on the far side of the curve from the primary crease is removed; faces that the curve
//! crosses are cut along it, following its polyline to within [`CURVE_TOL`] (each piece
//! keeps its face's rigid placement, so the model stays exact; a face cut along a curve is
//! split along flat lines, [`EdgeKind::Flat`], into convex pieces and triangles), and the
//! cut becomes sheet boundary.

use crate::bspline::BSpline;
use crate::fasthash::FastMap;
use crate::model::{EdgeKind, Face, VertexId, signed_area};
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
/// the first's kept region cut by each of the others in turn ([`cut_polygon`], each trim's
/// polyline as [`kept_region`] makes it); `Ok(None)` where a later trim cuts the region
/// into more than two pieces (its polyline crosses the region's outline more than twice):
/// the caller falls back to the model's boundary edges. `Err` as [`kept_region`] when a
/// trim does not cross the sheet from edge to edge.
pub fn outline(sheet: &Rect, trims: &[BSpline], keep: DVec2) -> Result<Option<Vec<DVec2>>, String> {
    match trims {
        [] => Ok(Some(sheet.corners().iter().map(|c| c.1).collect())),
        [one] => kept_region(one, sheet, keep).map(|(region, _)| Some(region)),
        [first, rest @ ..] => {
            let mut region = kept_region(first, sheet, keep)?.0;
            for t in rest {
                match cut_by_trim(&region, &kept_region(t, sheet, keep)?, keep) {
                    Some(r) => region = r,
                    None => return Ok(None),
                }
            }
            Ok(Some(region))
        }
    }
}

/// [`cut_polygon`] of `region` by a trim (its kept region and polyline, from
/// [`kept_region`]), checked: every vertex of the result lies in the trim's kept region
/// (within 1e-6 mm), else `None` (a crossing the cut missed would otherwise leave what the
/// trim removes in the outline).
pub fn cut_by_trim(
    region: &[DVec2],
    (trim_region, line): &(Vec<DVec2>, Vec<DVec2>),
    keep: DVec2,
) -> Option<Vec<DVec2>> {
    let cut = cut_polygon(region, line, keep)?;
    let n = trim_region.len();
    let inside = |p: DVec2| {
        point_in(p, trim_region)
            || (0..n).any(|k| segment_distance(p, trim_region[k], trim_region[(k + 1) % n]) < 1e-6)
    };
    cut.iter().all(|&p| inside(p)).then_some(cut)
}

/// The part of the polygon `poly` (counter-clockwise) that holds `keep` once the polyline
/// `line` cuts it, counter-clockwise: `poly` itself where `line` does not cross it (it runs
/// outside, or only touches), `None` where it crosses its outline more than twice (the
/// polygon falls into three or more pieces) or `keep` lies on neither side. The points
/// where `line` meets the outline (within 1e-9 mm, its ends included) are those of the
/// pieces: a trim's end on the sheet's edge where that edge is still the outline, or its
/// crossing of an earlier trim's cut.
pub fn cut_polygon(poly: &[DVec2], line: &[DVec2], keep: DVec2) -> Option<Vec<DVec2>> {
    const ON: f64 = 1e-9;
    let n = poly.len();
    if n < 3 || line.len() < 2 {
        return None;
    }
    // (position along `line`, position along the outline, point).
    let mut hits: Vec<(f64, f64, DVec2)> = Vec::new();
    for i in 0..line.len() - 1 {
        let (a, b) = (line[i], line[i + 1]);
        for j in 0..n {
            let (c, d) = (poly[j], poly[(j + 1) % n]);
            let on_cd = |p: DVec2| -> Option<f64> {
                let e = d - c;
                let len2 = e.length_squared();
                let w = if len2 > 0.0 {
                    (p - c).dot(e) / len2
                } else {
                    0.0
                };
                ((-1e-12..=1.0 + 1e-12).contains(&w)
                    && (c + w.clamp(0.0, 1.0) * e - p).length() < ON)
                    .then_some(w.clamp(0.0, 1.0))
            };
            // (A crossing at a vertex of either has parameters 0 or 1, which rounding may
            // put just outside both segments: a little slack, clamped; the dedup below
            // merges the double hits.)
            let within = |x: f64| (-1e-12..=1.0 + 1e-12).contains(&x);
            if let Some((t, w)) = crate::overlap::segment_params((a, b), (c, d))
                .filter(|&(t, w)| within(t) && within(w))
            {
                let (t, w) = (t.clamp(0.0, 1.0), w.clamp(0.0, 1.0));
                hits.push((i as f64 + t, j as f64 + w, a + t * (b - a)));
            }
            // The line's ends on the outline (a parallel edge finds no crossing).
            if i == 0
                && let Some(w) = on_cd(a)
            {
                hits.push((0.0, j as f64 + w, a));
            }
            if i + 2 == line.len()
                && let Some(w) = on_cd(b)
            {
                hits.push(((line.len() - 1) as f64, j as f64 + w, b));
            }
        }
    }
    hits.sort_by(|x, y| x.0.total_cmp(&y.0));
    // A crossing at a vertex of either is found on both of its segments: once.
    hits.dedup_by(|x, y| (x.2 - y.2).length() < ON);
    match hits.len() {
        0 | 1 => return Some(poly.to_vec()),
        2 => {}
        _ => return None,
    }
    let (ha, hb) = (hits[0], hits[1]);
    // The cut: the line from its first meeting with the outline to its second.
    let mut cut = vec![ha.2];
    let first = ha.0.floor() as usize + 1;
    let last = hb.0.ceil() as usize;
    let end = last.min(line.len());
    let inner = first.min(end)..end;
    cut.extend(
        (line[inner.clone()].iter().zip(inner))
            .filter(|&(_, k)| (k as f64) > ha.0 && (k as f64) < hb.0)
            .map(|(p, _)| *p),
    );
    cut.push(hb.2);
    // It must run inside: a line that meets the outline twice from outside does not cut.
    let mid = if cut.len() > 2 {
        cut[cut.len() / 2]
    } else {
        0.5 * (cut[0] + cut[1])
    };
    if !point_in(mid, poly) {
        return Some(poly.to_vec());
    }
    // The outline's vertices strictly after outline position `from`, up to `to` (going
    // forwards, wrapping).
    let walk = |from: f64, to: f64| -> Vec<DVec2> {
        let span = (to - from).rem_euclid(n as f64);
        (1..=n)
            .map(|k| (from.floor() as usize + k) % n)
            .take_while(|&j| {
                let at = (j as f64 - from).rem_euclid(n as f64);
                at > 0.0 && at < span
            })
            .map(|j| poly[j])
            .collect()
    };
    // The cut a → b closed by the outline from b forwards to a, or from b backwards to a.
    let mut one = cut.clone();
    one.extend(walk(hb.1, ha.1));
    let mut other = cut;
    let mut back = walk(ha.1, hb.1);
    back.reverse();
    other.extend(back);
    let region = if point_in(keep, &one) {
        one
    } else if point_in(keep, &other) {
        other
    } else {
        return None;
    };
    Some(if signed_area(&region) < 0.0 {
        region.into_iter().rev().collect()
    } else {
        region
    })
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
    let (lo, hi) = bounds(line.iter().copied());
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

/// Where segment a–b crosses the polyline, in order from a: each point, where that is
/// along the polyline (segment k at fraction u: k + u) and k. A crossing at a vertex of the
/// polyline, which both of its segments there report, is given once.
/// Only the segments `segs` of the polyline are tried (those near the face, see [`apply`]).
fn crossings(a: DVec2, b: DVec2, line: &[DVec2], segs: &[usize]) -> Vec<(DVec2, f64, usize)> {
    let r = b - a;
    let mut out: Vec<(f64, DVec2, f64, usize)> = Vec::new();
    for &k in segs {
        let (c, d) = (line[k], line[k + 1]);
        let s = d - c;
        let den = r.perp_dot(s);
        if den.abs() < 1e-300 {
            continue;
        }
        let t = (c - a).perp_dot(s) / den;
        let u = (c - a).perp_dot(r) / den;
        if (-1e-12..=1.0 + 1e-12).contains(&t) && (-1e-12..=1.0 + 1e-12).contains(&u) {
            out.push((t, a + t * r, k as f64 + u.clamp(0.0, 1.0), k));
        }
    }
    out.sort_by(|x, y| x.0.total_cmp(&y.0));
    let len = r.length();
    // The same point from two segments: keep the first segment's, as the face on the
    // edge's other side (which sees the crossings in the other order) does.
    out.dedup_by(|y, x| {
        let same = (y.0 - x.0).abs() * len < 1e-9;
        if same && y.3 < x.3 {
            *x = *y;
        }
        same
    });
    out.into_iter()
        .map(|(_, x, along, k)| (x, along, k))
        .collect()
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
/// along it (see [`crossings`]), in that order, leaving out those within [`SNAP`] of the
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

/// A node of a cut face's boundary: one of its own vertices or a point where the trim
/// polyline crosses one of its edges, in order around the face, with where the polyline
/// passes it (`along`, see [`crossings`]; a vertex only where the polyline passes through it).
#[derive(Clone, Copy)]
struct Node {
    id: VertexId,
    at: DVec2,
    along: Option<f64>,
    vertex: bool,
}

/// Cuts the mesh's faces to `region` (see [`kept_region`]); `line` is the trim polyline.
///
/// A face the polyline crosses (each of its edges may be crossed any number of times) is
/// cut as Weiler and Atherton clip: its boundary is split at every crossing, each part kept
/// or not by whether its middle is in `region`, and the kept parts are joined by the pieces
/// of the polyline inside the face between the crossings they end at. A face so gives one
/// polygon per part of it that is kept (a curve that weaves through it cuts it into
/// several); each is split into convex pieces and triangles ([`pieces`],
/// [`ear_triangles`]).
pub fn apply(mesh: &mut Mesh, region: &[DVec2], line: &[DVec2]) {
    let faces = std::mem::take(&mut mesh.faces);
    // Crossing points by face edge and polyline segment: the two faces of an edge share them.
    let mut cross_ids: FastMap<(VertexId, VertexId, usize), VertexId> = FastMap::default();
    let kept = |p: DVec2| point_in(p, region) || on_polygon(p, region);
    for face in faces {
        let v = &face.vertices;
        let n = v.len();
        let poly: Vec<DVec2> = v.iter().map(|&i| mesh.v2[i as usize]).collect();
        // The polyline's segments whose boxes meet the face's (with SNAP to spare): where
        // there is none, the face lies wholly on one side of the cut, as its centre does.
        // (Trying every segment on every edge doubled the build of fig10d-trimmed.)
        let (lo, hi) = bounds(poly.iter().copied());
        let near = (lo - DVec2::splat(SNAP), hi + DVec2::splat(SNAP));
        let segs: Vec<usize> = (0..line.len() - 1)
            .filter(|&k| segment_meets_box(line[k], line[k + 1], near))
            .collect();
        if segs.is_empty() {
            let centre = poly.iter().copied().sum::<DVec2>() / n as f64;
            if kept(centre) {
                mesh.faces.push(face);
            }
            continue;
        }
        // 1. The boundary's nodes.
        let mut nodes: Vec<Node> = Vec::with_capacity(n + 8);
        // Where the polyline passes through a vertex (a crossing snapped onto it).
        let mut through: Vec<Option<f64>> = vec![None; n];
        let mut edge_nodes: Vec<Vec<Node>> = Vec::with_capacity(n);
        for i in 0..n {
            let j = (i + 1) % n;
            let (a, b) = (v[i], v[j]);
            let (pa, pb) = (poly[i], poly[j]);
            let mut on_edge = Vec::new();
            for (x, along, seg) in crossings(pa, pb, line, &segs) {
                // A cut within a micrometre of a vertex goes through the vertex: no sliver.
                if (x - pa).length() < SNAP {
                    through[i] = Some(along);
                } else if (x - pb).length() < SNAP {
                    through[j] = Some(along);
                } else {
                    let key = (a.min(b), a.max(b), seg);
                    let id = *cross_ids.entry(key).or_insert_with(|| {
                        // On the edge's own segment in space, so that both faces that share
                        // the edge agree on it exactly.
                        let (qa, qb) = (mesh.v3[a as usize], mesh.v3[b as usize]);
                        let t = ((x - pa).length() / (pb - pa).length()).clamp(0.0, 1.0);
                        let x3 = if qa.is_finite() && qb.is_finite() {
                            qa + t * (qb - qa)
                        } else {
                            face.placement.apply(x)
                        };
                        mesh.inner(x, x3)
                    });
                    let at = mesh.v2[id as usize];
                    if on_edge.last().is_none_or(|l: &Node| l.id != id) {
                        on_edge.push(Node {
                            id,
                            at,
                            along: Some(along),
                            vertex: false,
                        });
                    }
                }
            }
            // The pieces of a cut crease or ruling keep its kind.
            if !on_edge.is_empty()
                && let Some(&info) = mesh.edge_info.get(&(a.min(b), a.max(b)))
            {
                let chain: Vec<VertexId> = std::iter::once(a)
                    .chain(on_edge.iter().map(|x| x.id))
                    .chain(std::iter::once(b))
                    .collect();
                for w in chain.windows(2) {
                    mesh.edge_info
                        .insert((w[0].min(w[1]), w[0].max(w[1])), info);
                }
            }
            edge_nodes.push(on_edge);
        }
        for i in 0..n {
            nodes.push(Node {
                id: v[i],
                at: poly[i],
                along: through[i],
                vertex: true,
            });
            nodes.extend(edge_nodes[i].iter().copied());
        }
        // 2. Which parts of the boundary are kept: part k runs from node k to node k + 1.
        let m = nodes.len();
        let part_kept: Vec<bool> = (0..m)
            .map(|k| kept(0.5 * (nodes[k].at + nodes[(k + 1) % m].at)))
            .collect();
        let corner = |k: usize| {
            if nodes[k].vertex {
                Corner::Vertex(nodes[k].id)
            } else {
                Corner::Cut(nodes[k].id)
            }
        };
        if part_kept.iter().all(|&x| x) {
            if m == n {
                mesh.faces.push(face);
            } else {
                // The polyline touches the face's boundary without cutting it: the face
                // whole, with the touch points its neighbours have on the shared edges (no
                // T-junction).
                mesh_cut_polygon(mesh, &face, (0..m).map(corner).collect());
            }
            continue;
        }
        if !part_kept.contains(&true) {
            continue; // wholly cut off
        }
        let polygons = match clip_walk(&nodes, &part_kept, line, &poly) {
            Some(p) => p,
            // A boundary whose crossings do not pair up (a degenerate touch): each run of
            // kept parts closed straight, a polygon of its own (one polygon of them all
            // would run across what is cut away between them).
            None => {
                let start = (0..m)
                    .find(|&k| part_kept[k] && !part_kept[(k + m - 1) % m])
                    .unwrap_or(0);
                let mut runs: Vec<Vec<Corner>> = Vec::new();
                let mut run: Vec<Corner> = Vec::new();
                for s in 0..m {
                    let k = (start + s) % m;
                    if part_kept[k] {
                        if run.is_empty() {
                            run.push(Corner::Cut(nodes[k].id));
                        }
                        let next = (k + 1) % m;
                        run.push(if part_kept[next] {
                            corner(next)
                        } else {
                            Corner::Cut(nodes[next].id)
                        });
                    } else if !run.is_empty() {
                        runs.push(std::mem::take(&mut run));
                    }
                }
                if !run.is_empty() {
                    runs.push(run);
                }
                runs
            }
        };
        for out in polygons {
            mesh_cut_polygon(mesh, &face, out);
        }
    }
}

/// The polygons of a cut face (see [`apply`]): from each node where the boundary leaves
/// the kept region, along the polyline inside the face to the node where it comes back,
/// along the kept boundary to the next leaving node, and so on round. `None` when a
/// leaving node has no partner (the crossings do not pair up).
fn clip_walk(
    nodes: &[Node],
    part_kept: &[bool],
    line: &[DVec2],
    face: &[DVec2],
) -> Option<Vec<Vec<Corner>>> {
    let m = nodes.len();
    let leaves = |k: usize| part_kept[(k + m - 1) % m] && !part_kept[k];
    let enters = |k: usize| !part_kept[(k + m - 1) % m] && part_kept[k];
    let mut turning: Vec<usize> = (0..m).filter(|&k| leaves(k) || enters(k)).collect();
    // Where the polyline passes each turning node (the only ones asked): given, or its
    // nearest point.
    let along: Vec<f64> = (0..m)
        .map(|k| match nodes[k].along {
            Some(a) => a,
            None if leaves(k) || enters(k) => nearest_along(line, nodes[k].at),
            None => f64::NAN,
        })
        .collect();
    turning.sort_by(|&a, &b| along[a].total_cmp(&along[b]));
    let in_face = |p: DVec2| point_in(p, face) || on_polygon(p, face);
    // The entering node the polyline reaches from leaving node k inside the face.
    let partner = |k: usize| -> Option<usize> {
        let q = turning.iter().position(|&x| x == k)?;
        let mut cands = Vec::new();
        if q > 0 {
            cands.push(turning[q - 1]);
        }
        if q + 1 < turning.len() {
            cands.push(turning[q + 1]);
        }
        cands.into_iter().filter(|&e| enters(e)).find(|&e| {
            let mid = point_along(line, 0.5 * (along[k] + along[e]));
            in_face(mid)
        })
    };
    let mut used = vec![false; m];
    let mut out = Vec::new();
    for start in (0..m).filter(|&k| leaves(k)) {
        if used[start] {
            continue;
        }
        let mut poly: Vec<Corner> = Vec::new();
        let mut k = start;
        let mut guard = 0;
        loop {
            guard += 1;
            if guard > m + 1 {
                return None;
            }
            used[k] = true;
            poly.push(Corner::Cut(nodes[k].id));
            let e = partner(k)?;
            if let Some(pts) =
                curve_between(line, (along[k], along[e]), [nodes[k].at, nodes[e].at], face)
            {
                // A polyline vertex on a node of the boundary (where the polyline touches
                // it) is that node: a second vertex at its place would pinch the polygon.
                poly.extend(pts.into_iter().map(|p| {
                    match nodes.iter().find(|x| (x.at - p).length() < SNAP) {
                        Some(x) => Corner::Cut(x.id),
                        None => Corner::Curve(p),
                    }
                }));
            }
            // Along the kept boundary from e to the next leaving node.
            let mut j = e;
            loop {
                poly.push(if nodes[j].vertex && j != e {
                    Corner::Vertex(nodes[j].id)
                } else {
                    Corner::Cut(nodes[j].id)
                });
                j = (j + 1) % m;
                if leaves(j) {
                    break;
                }
                if j == e {
                    return None;
                }
            }
            if j == start {
                break;
            }
            if used[j] {
                return None;
            }
            k = j;
        }
        out.push(poly);
    }
    Some(out)
}

/// The position along `line` (segment k at fraction u: k + u) of its point nearest `p`.
fn nearest_along(line: &[DVec2], p: DVec2) -> f64 {
    let mut best = (f64::INFINITY, 0.0);
    for k in 0..line.len() - 1 {
        let (u, d) = segment_nearest(p, line[k], line[k + 1]);
        if d < best.0 {
            best = (d, k as f64 + u);
        }
    }
    best.1
}

/// The point of `line` at position `along` (segment k at fraction u: k + u).
fn point_along(line: &[DVec2], along: f64) -> DVec2 {
    let k = (along.floor().max(0.0) as usize).min(line.len() - 2);
    let u = along - k as f64;
    line[k] + u * (line[k + 1] - line[k])
}

/// Meshes one polygon of a cut face (corners counter-clockwise; see [`apply`]): split into
/// pieces along flat lines, each placed by the face's rigid map.
fn mesh_cut_polygon(mesh: &mut Mesh, face: &Face, mut out: Vec<Corner>) {
    // A crossing snapped onto the vertex next to it (within SNAP) is that vertex.
    let id_of = |c: &Corner| match *c {
        Corner::Vertex(id) | Corner::Cut(id) => Some(id),
        Corner::Curve(_) => None,
    };
    out.dedup_by(|b, a| id_of(a).is_some() && id_of(a) == id_of(b));
    while out.len() > 1 && id_of(&out[0]).is_some() && id_of(&out[0]) == id_of(&out[out.len() - 1])
    {
        out.pop();
    }
    if out.len() < 3 {
        return;
    }
    let point = |c: &Corner| match *c {
        Corner::Vertex(id) | Corner::Cut(id) => mesh.v2[id as usize],
        Corner::Curve(p) => p,
    };
    let at: Vec<DVec2> = out.iter().map(point).collect();
    // Split into pieces by the fan from one of the face's own corners (see `pieces`). A
    // face whose piece is fan-shaped from none (a curve bulging deep into it) is cut into
    // triangles by ear clipping instead ([`ear_triangles`]); only where that finds no
    // ear (a degenerate outline) does it keep its straight cuts, a convex piece.
    let hub: Vec<bool> = out.iter().map(|c| matches!(c, Corner::Vertex(_))).collect();
    let (out, ears): (Vec<Corner>, Option<Vec<Vec<usize>>>) = match fan_start(&at, &hub) {
        Some(r) => {
            let mut out = out;
            out.rotate_left(r);
            (out, None)
        }
        None => match ear_triangles(&at) {
            Some(t) => (out, Some(t.into_iter().map(Vec::from).collect())),
            None => (
                out.into_iter()
                    .filter(|c| !matches!(c, Corner::Curve(_)))
                    .collect(),
                None,
            ),
        },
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
        return;
    }
    let n = ids.len();
    // Edges along the cut have no kind, so they become sheet boundary (one face each).
    for piece in ears.unwrap_or_else(|| pieces(&at, &on_curve)) {
        // The lines the face is split along: a piece's sides that are none of the
        // face's own (corners not next to each other around it).
        for (k, &a) in piece.iter().enumerate() {
            let b = piece[(k + 1) % piece.len()];
            if (a + 1) % n != b && (b + 1) % n != a {
                let key = (ids[a].min(ids[b]), ids[a].max(ids[b]));
                mesh.edge_info.insert(key, (EdgeKind::Flat, face.crease));
            }
        }
        let vs: Vec<VertexId> = piece.iter().map(|&k| ids[k]).collect();
        mesh.face_with_crease(vs, face.kind, face.placement, face.crease);
    }
}

/// Triangles (corner indices, counter-clockwise) of the simple counter-clockwise polygon
/// `at`, by ear clipping: at each step the ear (a convex corner whose triangle holds no
/// other corner) of the largest area over squared longest side, so that no sliver is
/// made where a better-shaped ear exists. `None` when at some step there is no ear (a
/// degenerate polygon).
fn ear_triangles(at: &[DVec2]) -> Option<Vec<[usize; 3]>> {
    let mut idx: Vec<usize> = (0..at.len()).collect();
    let mut out = Vec::with_capacity(at.len().saturating_sub(2));
    while idx.len() > 3 {
        let n = idx.len();
        let mut best: Option<(f64, usize)> = None;
        for k in 0..n {
            let (ia, ib, ic) = (idx[(k + n - 1) % n], idx[k], idx[(k + 1) % n]);
            let (a, b, c) = (at[ia], at[ib], at[ic]);
            let area2 = (b - a).perp_dot(c - a);
            if area2 <= 0.0 {
                continue;
            }
            let blocked = idx
                .iter()
                .filter(|&&i| i != ia && i != ib && i != ic)
                .any(|&i| in_triangle(at[i], a, b, c));
            if blocked {
                continue;
            }
            let longest = (b - a)
                .length_squared()
                .max((c - b).length_squared())
                .max((a - c).length_squared());
            let quality = area2 / longest;
            if best.is_none_or(|x| quality > x.0) {
                best = Some((quality, k));
            }
        }
        let (_, k) = best?;
        out.push([idx[(k + n - 1) % n], idx[k], idx[(k + 1) % n]]);
        idx.remove(k);
    }
    if idx.len() == 3 {
        out.push([idx[0], idx[1], idx[2]]);
    }
    Some(out)
}

/// Whether `p` lies in the counter-clockwise triangle `a`, `b`, `c` or on its sides.
fn in_triangle(p: DVec2, a: DVec2, b: DVec2, c: DVec2) -> bool {
    (b - a).perp_dot(p - a) >= 0.0
        && (c - b).perp_dot(p - b) >= 0.0
        && (a - c).perp_dot(p - c) >= 0.0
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
    segment_nearest(p, a, b).1
}

/// The point of segment `a`–`b` nearest `p`: its fraction t along the segment (0 at `a`)
/// and its distance from `p`, mm.
fn segment_nearest(p: DVec2, a: DVec2, b: DVec2) -> (f64, f64) {
    let ab = b - a;
    let t = ((p - a).dot(ab) / ab.length_squared().max(1e-300)).clamp(0.0, 1.0);
    (t, (a + t * ab - p).length())
}

/// The box of `pts` (its lower and upper corner; +∞ and −∞ for no point), mm.
pub(crate) fn bounds(pts: impl IntoIterator<Item = DVec2>) -> (DVec2, DVec2) {
    pts.into_iter()
        .fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p), hi.max(p))
        })
}

/// Whether the box of segment `a`–`b` meets the box `(lo, hi)` (see [`bounds`]).
pub(crate) fn segment_meets_box(a: DVec2, b: DVec2, (lo, hi): (DVec2, DVec2)) -> bool {
    a.min(b).cmple(hi).all() && a.max(b).cmpge(lo).all()
}
