//! Crossed area: the part of the crease pattern that the faces cover more than once
//! (paper §3.3 cost iii, "the total area on the 2D crease pattern where the projection to
//! the 3D space is non-injective").
//!
//! Each face is a polygon of the crease pattern; where rulings cross it is turned over, in
//! part (a strip's quad whose two rulings cross is a bow tie: one lobe the right way round,
//! the other turned over) or whole. A face's winding number w_f(p) is the signed sum of its
//! fan triangles covering p (exactly, for any polygon, self-intersecting or not). The faces
//! together are the flat map of a disk whose boundary runs once around the sheet's edge, so
//! Σ_f w_f = 1 inside the sheet: a point is covered more than once exactly when some face
//! winds negatively around it (a face never winds twice round a point here). So the crossed
//! area is 0 when no fan triangle is turned over (the fast path), and otherwise the area of
//! the union of the regions {w_f < 0}, computed **exactly** by a slab decomposition: between
//! consecutive x-coordinates of all triangle vertices and edge–edge intersections, the
//! winding numbers along a vertical line change only at edges whose order is fixed, so the
//! crossed length is linear in x and its integral over the slab is the slab width times its
//! value at the slab's middle.
//!
//! (The union of the turned-over fan triangles, which an earlier version took, also counts
//! the part of a bow tie's fan triangle that its other fan triangle cancels: up to 8× the
//! true crossed area on a strip whose rulings cross.)

use glam::DVec2;

/// A triangle of the flat map.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tri(pub [DVec2; 3]);

impl Tri {
    /// Signed area, mm².
    pub fn signed_area(&self) -> f64 {
        let [a, b, c] = self.0;
        0.5 * (b - a).perp_dot(c - a)
    }

    /// Whether it is flipped (clockwise, by more than 1e-12 mm² of area).
    pub fn is_flipped(&self) -> bool {
        self.signed_area() < -1e-12
    }
}

/// Fan triangulation of a polygon from its first vertex.
pub fn fan(poly: &[DVec2]) -> impl Iterator<Item = Tri> + '_ {
    (1..poly.len().saturating_sub(1)).map(move |i| Tri([poly[0], poly[i], poly[i + 1]]))
}

/// Area (mm²) covered by at least two of `tris` (of either orientation).
pub fn covered_twice(tris: &[Tri]) -> f64 {
    covered_at_least(tris, 2)
}

/// Area (mm²) covered by at least `min` of `tris` (of either orientation).
pub fn covered_at_least(tris: &[Tri], min: i32) -> f64 {
    let tris: Vec<Tri> = tris
        .iter()
        .copied()
        .filter(|t| t.signed_area().abs() > 1e-12)
        .collect();
    if tris.len() < min as usize || min < 1 {
        return 0.0;
    }
    let Some(mut xs) = slab_edges(&tris, usize::MAX) else {
        return 0.0;
    };
    xs.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
    let txr: Vec<(f64, f64)> = tris
        .iter()
        .map(|t| {
            let lo = t.0.iter().map(|p| p.x).fold(f64::INFINITY, f64::min);
            let hi = t.0.iter().map(|p| p.x).fold(f64::NEG_INFINITY, f64::max);
            (lo, hi)
        })
        .collect();
    let mut tri_order: Vec<usize> = (0..tris.len()).collect();
    tri_order.sort_by(|&a, &b| txr[a].0.total_cmp(&txr[b].0));
    // Sweep the slabs left to right with the triangles that span each one. The section
    // ends (y, ±1, triangle) are kept from slab to slab, updated in place: between two
    // slabs their order changes only where edges cross, so the (adaptive, stable) sort of
    // the nearly sorted list is close to linear.
    let mut area = 0.0;
    let mut ev: Vec<(f64, i32, usize)> = Vec::new();
    let mut section: Vec<Option<(f64, f64)>> = vec![None; tris.len()];
    let mut next = 0;
    for w in xs.windows(2) {
        let (x0, x1) = (w[0], w[1]);
        let width = x1 - x0;
        if width <= 0.0 {
            continue;
        }
        let xm = 0.5 * (x0 + x1);
        while next < tri_order.len() && txr[tri_order[next]].0 <= xm {
            let ti = tri_order[next];
            ev.push((0.0, 1, ti));
            ev.push((0.0, -1, ti));
            next += 1;
        }
        // The sections of the listed triangles on the slab's middle line.
        for e in &ev {
            if e.1 == 1 {
                let (lo, hi) = txr[e.2];
                section[e.2] = (lo <= xm && xm <= hi).then(|| {
                    // (An empty section, at most at a vertex, counts for no length.)
                    vertical_section(&tris[e.2], xm).unwrap_or((tris[e.2].0[0].y, tris[e.2].0[0].y))
                });
            }
        }
        // The triangles whose x-range ended leave the list.
        ev.retain_mut(|e| match section[e.2] {
            Some((a, b)) => {
                e.0 = if e.1 == 1 { a } else { b };
                true
            }
            None => false,
        });
        if ev.len() < 2 * min as usize {
            continue;
        }
        ev.sort_by(|a, b| a.0.total_cmp(&b.0).then(b.1.cmp(&a.1)));
        let mut count = 0;
        let mut len = 0.0;
        let mut prev = 0.0;
        for &(y, d, _) in &ev {
            if count >= min {
                len += y - prev;
            }
            count += d;
            prev = y;
        }
        area += len * width;
    }
    area
}

/// The x-coordinates where a slab sweep over `tris` must cut (sorted): every vertex and
/// every proper crossing of two edges. `None` once more than `max_pairs` pairs of edges
/// have been tried (long rulings overlap in x nearly all: O(edges²)).
fn slab_edges(tris: &[Tri], max_pairs: usize) -> Option<Vec<f64>> {
    let mut xs: Vec<f64> = tris.iter().flat_map(|t| t.0.iter().map(|p| p.x)).collect();
    let edges: Vec<(DVec2, DVec2)> = tris
        .iter()
        .flat_map(|t| [(t.0[0], t.0[1]), (t.0[1], t.0[2]), (t.0[2], t.0[0])])
        .collect();
    let bbox: Vec<(f64, f64, f64, f64)> = edges
        .iter()
        .map(|(a, b)| (a.x.min(b.x), a.x.max(b.x), a.y.min(b.y), a.y.max(b.y)))
        .collect();
    let mut order: Vec<usize> = (0..edges.len()).collect();
    order.sort_by(|&a, &b| bbox[a].0.total_cmp(&bbox[b].0));
    let mut pairs = 0usize;
    for (oi, &i) in order.iter().enumerate() {
        for &j in &order[oi + 1..] {
            if bbox[j].0 > bbox[i].1 {
                break;
            }
            pairs += 1;
            if pairs > max_pairs {
                return None;
            }
            if bbox[j].3 < bbox[i].2 || bbox[j].2 > bbox[i].3 {
                continue;
            }
            if let Some(x) = segment_intersection_x(edges[i], edges[j]) {
                xs.push(x);
            }
        }
    }
    xs.sort_by(f64::total_cmp);
    Some(xs)
}

/// The y-interval of a triangle on the vertical line x = `x`.
fn vertical_section(t: &Tri, x: f64) -> Option<(f64, f64)> {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for k in 0..3 {
        let (a, b) = (t.0[k], t.0[(k + 1) % 3]);
        if (a.x <= x && x <= b.x) || (b.x <= x && x <= a.x) {
            if a.x == b.x {
                lo = lo.min(a.y.min(b.y));
                hi = hi.max(a.y.max(b.y));
            } else {
                let y = a.y + (b.y - a.y) * (x - a.x) / (b.x - a.x);
                lo = lo.min(y);
                hi = hi.max(y);
            }
        }
    }
    (hi > lo).then_some((lo, hi))
}

/// Where the lines of segments a→b and c→d meet, as the parameters (t, u) along each
/// (a + t (b − a) = c + u (d − c)); `None` when they are parallel.
pub fn segment_params((a, b): (DVec2, DVec2), (c, d): (DVec2, DVec2)) -> Option<(f64, f64)> {
    let r = b - a;
    let s = d - c;
    let den = r.perp_dot(s);
    if den.abs() < 1e-300 {
        return None;
    }
    Some(((c - a).perp_dot(s) / den, (c - a).perp_dot(r) / den))
}

/// x of the proper intersection of two segments, if they cross.
fn segment_intersection_x(p: (DVec2, DVec2), q: (DVec2, DVec2)) -> Option<f64> {
    let (t, u) = segment_params(p, q)?;
    (t > 0.0 && t < 1.0 && u > 0.0 && u < 1.0).then_some(p.0.x + t * (p.1.x - p.0.x))
}

/// Crossed area of flat faces that together are a disk mapped with degree one onto the
/// sheet (a model's faces), mm²: the area of the union of the regions where a face winds
/// negatively (module docs).
pub fn crossed_area<'a>(faces: impl IntoIterator<Item = &'a [DVec2]>) -> f64 {
    // The faces with a turned-over fan triangle, as all their fan triangles.
    let turned: Vec<Vec<Tri>> = faces
        .into_iter()
        .map(|f| fan(f).collect::<Vec<_>>())
        .filter(|t| t.iter().any(Tri::is_flipped))
        .collect();
    if turned.is_empty() {
        return 0.0;
    }
    let all: usize = turned.iter().map(Vec::len).sum();
    // (A bow tie is two fan triangles, one turned over: twice the turned-over triangles'
    // bound of [`turned_over_area`].)
    if all > 2 * MAX_EXACT_TRIANGLES {
        // Rulings cross nearly everywhere: the exact union would cost O(n²) edge
        // intersections and slabs; the summed area of the flipped triangles bounds it from
        // above (and the sheet's area does too).
        let flipped: Vec<Tri> = (turned.iter().flatten().copied())
            .filter(Tri::is_flipped)
            .collect();
        return bound_of(&flipped);
    }
    negative_winding_area(&turned)
}

/// The turned-over parts of polygon `poly` (a face of the crease pattern): its loops of
/// negative orientation once it is split at its self-crossings (a bow tie's turned-over
/// lobe; the whole polygon where it is turned over as a whole; none where it is not).
pub fn turned_over_loops(poly: &[DVec2]) -> Vec<Vec<DVec2>> {
    let mut out = Vec::new();
    split_loops(poly.to_vec(), &mut out, 0);
    out.retain(|l| signed_area_of(l) < -1e-12);
    out
}

/// Signed area of a polygon, mm² (positive counter-clockwise).
fn signed_area_of(p: &[DVec2]) -> f64 {
    0.5 * (0..p.len())
        .map(|i| p[i].perp_dot(p[(i + 1) % p.len()]))
        .sum::<f64>()
}

/// Splits `poly` at its first proper self-crossing into two loops, recursively (depth
/// bounded), into `out`.
fn split_loops(poly: Vec<DVec2>, out: &mut Vec<Vec<DVec2>>, depth: usize) {
    let n = poly.len();
    if depth < 8 && n >= 4 {
        for i in 0..n {
            for j in i + 2..n {
                if i == 0 && j == n - 1 {
                    continue;
                }
                let (e, f) = ((poly[i], poly[(i + 1) % n]), (poly[j], poly[(j + 1) % n]));
                let Some((t, u)) = segment_params(e, f) else {
                    continue;
                };
                if t > 1e-12 && t < 1.0 - 1e-12 && u > 1e-12 && u < 1.0 - 1e-12 {
                    let x = e.0 + t * (e.1 - e.0);
                    let a: Vec<DVec2> = std::iter::once(x)
                        .chain(poly[i + 1..=j].iter().copied())
                        .collect();
                    let b: Vec<DVec2> = std::iter::once(x)
                        .chain(poly[j + 1..].iter().copied())
                        .chain(poly[..=i].iter().copied())
                        .collect();
                    split_loops(a, out, depth + 1);
                    split_loops(b, out, depth + 1);
                    return;
                }
            }
        }
    }
    out.push(poly);
}

/// The area (mm²) of the union of the turned-over fan triangles of `faces`: an upper bound
/// of [`crossed_area`] (it also counts the part of a bow tie's turned-over fan triangle that
/// its other fan triangle cancels) with the same zero set, larger where the exact area is
/// small; OPTIMIZE steers by it. Above [`MAX_EXACT_TRIANGLES`] turned-over triangles, the
/// bound of [`crossed_area`].
pub fn turned_over_area<'a>(faces: impl IntoIterator<Item = &'a [DVec2]>) -> f64 {
    let flipped: Vec<Tri> = faces
        .into_iter()
        .flat_map(fan)
        .filter(Tri::is_flipped)
        .collect();
    if flipped.is_empty() {
        return 0.0;
    }
    if flipped.len() > MAX_EXACT_TRIANGLES {
        return bound_of(&flipped);
    }
    covered_at_least(&flipped, 1)
}

/// An upper bound of the crossed area under the turned-over triangles `flipped`: their
/// summed area, at most their bounding box's.
fn bound_of(flipped: &[Tri]) -> f64 {
    let sum: f64 = flipped.iter().map(|t| t.signed_area().abs()).sum();
    let (lo, hi) = crate::trim::bounds(flipped.iter().flat_map(|t| t.0));
    let bbox = (hi - lo).x * (hi - lo).y;
    sum.min(bbox)
}

/// Area (mm²) of the union over the faces `faces` (each as its fan triangles, of either
/// orientation) of the region where the face's winding number is negative.
pub fn negative_winding_area(faces: &[Vec<Tri>]) -> f64 {
    winding_area(faces, |w| w < 0, usize::MAX).unwrap_or(f64::NAN)
}

/// Area (mm²) of the union over the faces `faces` (each as its fan triangles) of the region
/// where the face's winding number `w` has `keep(w)`: with `w != 0`, the area the faces
/// cover (each as the polygon it is, bow ties included). `None` once the sweep has visited
/// more than `max_work` triangle sections (the sum over its slabs of the triangles over
/// each; it grows as slabs × triangles, and slabs as the rulings' crossings) or tried more
/// than `max_work` pairs of edges for the slabs' ends. `keep` must hold for every winding
/// number ≥ 1 or for none (`w != 0`, `w < 0`): a face without turned-over triangles is
/// taken as winding 1 wherever it is.
pub fn winding_area(
    faces: &[Vec<Tri>],
    keep: impl Fn(i32) -> bool,
    max_work: usize,
) -> Option<f64> {
    // Each triangle with its face and its x-range, by the range's start: a slab sweeps only
    // the triangles over it (the active ones), not every face.
    let mut tris: Vec<(usize, Tri, f64, f64)> = (faces.iter().enumerate())
        .flat_map(|(i, f)| {
            (f.iter().copied())
                .filter(|t| t.signed_area().abs() > 1e-12)
                .map(move |t| {
                    let xs = t.0.map(|p| p.x);
                    (
                        i,
                        t,
                        xs[0].min(xs[1]).min(xs[2]),
                        xs[0].max(xs[1]).max(xs[2]),
                    )
                })
        })
        .collect();
    if tris.is_empty() {
        return Some(0.0);
    }
    tris.sort_by(|a, b| a.2.total_cmp(&b.2));
    // Faces whose triangles all turn counter-clockwise have winding 1 wherever they are and
    // 0 elsewhere: their sections go straight into the union (or not at all); only the
    // others (bow ties, turned-over faces) need their own winding swept.
    let mut mixed = vec![false; faces.len()];
    for &(i, t, _, _) in &tris {
        mixed[i] |= t.signed_area() < 0.0;
    }
    let simple = keep(1) && !keep(0);
    let mut xs = slab_edges(&tris.iter().map(|t| t.1).collect::<Vec<_>>(), max_work)?;
    xs.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
    let mut area = 0.0;
    let mut events: Vec<(f64, i32)> = Vec::new();
    let mut negative: Vec<(f64, f64)> = Vec::new();
    // Indices into `tris` of the triangles whose x-range may hold the slab's middle.
    let mut active: Vec<usize> = Vec::new();
    let mut work = 0;
    let mut mixed_active: Vec<usize> = Vec::new();
    let mut next = 0;
    for w in xs.windows(2) {
        let (x0, x1) = (w[0], w[1]);
        if x1 <= x0 {
            continue;
        }
        let xm = 0.5 * (x0 + x1);
        while next < tris.len() && tris[next].2 <= xm {
            active.push(next);
            next += 1;
        }
        active.retain(|&k| tris[k].3 >= xm);
        work += active.len();
        if work > max_work {
            return None;
        }
        negative.clear();
        mixed_active.clear();
        for &k in &active {
            let (face, t, _, _) = &tris[k];
            if mixed[*face] {
                mixed_active.push(k);
            } else if simple && let Some(section) = vertical_section(t, xm) {
                negative.push(section);
            }
        }
        // Grouped by face (the winding number is each face's own).
        mixed_active.sort_unstable_by_key(|&k| (tris[k].0, k));
        for group in mixed_active.chunk_by(|&a, &b| tris[a].0 == tris[b].0) {
            events.clear();
            for &k in group {
                let t = &tris[k].1;
                if let Some((lo, hi)) = vertical_section(t, xm) {
                    let s = if t.signed_area() > 0.0 { 1 } else { -1 };
                    events.push((lo, s));
                    events.push((hi, -s));
                }
            }
            if events.is_empty() {
                continue;
            }
            events.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
            let mut wind = 0;
            let mut from = 0.0;
            for &(y, d) in &events {
                let next = wind + d;
                if !keep(wind) && keep(next) {
                    from = y;
                } else if keep(wind) && !keep(next) && y > from {
                    negative.push((from, y));
                }
                wind = next;
            }
        }
        if negative.is_empty() {
            continue;
        }
        negative.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
        let mut len = 0.0;
        let (mut lo, mut hi) = negative[0];
        for &(a, b) in &negative[1..] {
            if a > hi {
                len += hi - lo;
                (lo, hi) = (a, b);
            } else {
                hi = hi.max(b);
            }
        }
        len += hi - lo;
        area += len * (x1 - x0);
    }
    Some(area)
}

/// Above this many flipped triangles the crossed area is an upper bound, not exact. The
/// exact union costs O(n²) edge intersections, each a slab swept across the n triangles:
/// 64 keeps it within milliseconds (the examples that cross have 1–12; the optimiser works
/// where few remain, and above this bound it still sees the bound fall).
pub const MAX_EXACT_TRIANGLES: usize = 64;

#[cfg(test)]
mod tests {
    use super::*;

    fn sq(x: f64, y: f64, s: f64) -> Vec<Tri> {
        let p = [
            DVec2::new(x, y),
            DVec2::new(x + s, y),
            DVec2::new(x + s, y + s),
            DVec2::new(x, y + s),
        ];
        fan(&p).collect()
    }

    /// Area covered at least `min` times by brute force: midpoint sampling on a fine grid
    /// (the reference for the sweep, to within the grid's resolution).
    fn sampled(tris: &[Tri], min: i32, n: usize, (lo, hi): (DVec2, DVec2)) -> f64 {
        let inside = |t: &Tri, p: DVec2| {
            let [a, b, c] = t.0;
            let s = t.signed_area().signum();
            s * (b - a).perp_dot(p - a) >= 0.0
                && s * (c - b).perp_dot(p - b) >= 0.0
                && s * (a - c).perp_dot(p - c) >= 0.0
        };
        let d = (hi - lo) / n as f64;
        let mut count = 0usize;
        for i in 0..n {
            for j in 0..n {
                let p = lo + DVec2::new((i as f64 + 0.5) * d.x, (j as f64 + 0.5) * d.y);
                if tris.iter().filter(|t| inside(t, p)).count() as i32 >= min {
                    count += 1;
                }
            }
        }
        count as f64 * d.x * d.y
    }

    /// A small deterministic generator of numbers in [0, 1) (xorshift; no dependency for the
    /// tests).
    fn uniform(mut seed: u64) -> impl FnMut() -> f64 {
        move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    #[test]
    fn sweep_agrees_with_sampling_on_random_triangles() {
        let mut rnd = uniform(0x2545_f491_4f6c_dd1d);
        for case in 0..6 {
            let tris: Vec<Tri> = (0..8 + 4 * case)
                .map(|_| {
                    Tri([
                        DVec2::new(10.0 * rnd(), 10.0 * rnd()),
                        DVec2::new(10.0 * rnd(), 10.0 * rnd()),
                        DVec2::new(10.0 * rnd(), 10.0 * rnd()),
                    ])
                })
                .collect();
            for min in [1, 2, 3] {
                let exact = covered_at_least(&tris, min);
                let grid = sampled(&tris, min, 400, (DVec2::ZERO, DVec2::splat(10.0)));
                // The grid errs by a fraction of the boundary layer of one cell (measured
                // ≤ 0.012 mm² here); a wrong count threshold errs by over 10 mm².
                assert!(
                    (exact - grid).abs() < 0.05,
                    "case {case}, min {min}: sweep {exact}, sampled {grid}"
                );
            }
        }
    }

    #[test]
    fn overlapping_squares() {
        let mut t = sq(0.0, 0.0, 2.0);
        t.extend(sq(1.0, 1.0, 2.0));
        assert!((covered_twice(&t) - 1.0).abs() < 1e-12);
        let mut t = sq(0.0, 0.0, 1.0);
        t.extend(sq(1.0, 0.0, 1.0));
        assert!(covered_twice(&t).abs() < 1e-12);
    }

    #[test]
    fn bowtie_quad_between_crossing_rulings() {
        // Crease from (0,0) to (1,0); rulings from (0,0) to (1,2) and from (1,0) to (0,2)
        // cross at (0.5, 1). The face (P0, P1, Q1, Q0) is a bowtie; its far triangle is
        // folded over: covered twice = area of triangle (Q1, Q0, X) = 0.5.
        let face = [
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, 0.0),
            DVec2::new(0.0, 2.0),
            DVec2::new(1.0, 2.0),
        ];
        let tris: Vec<Tri> = fan(&face).collect();
        assert!((covered_twice(&tris) - 0.5).abs() < 1e-12);
        // The turned-over lobe alone (the union of the turned-over fan triangles is 1.0).
        assert!((crossed_area([&face[..]]) - 0.5).abs() < 1e-12);
        assert!((turned_over_area([&face[..]]) - 1.0).abs() < 1e-12);
        let lobes = turned_over_loops(&face);
        assert_eq!(lobes.len(), 1);
        assert!((signed_area_of(&lobes[0]) + 0.5).abs() < 1e-12, "{lobes:?}");
        assert!(lobes[0].contains(&DVec2::new(0.5, 1.0)));
        let ok = [
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, 0.0),
            DVec2::new(1.0, 2.0),
            DVec2::new(0.0, 2.0),
        ];
        assert_eq!(crossed_area([&ok[..]]), 0.0);
    }

    /// The winding number of polygon `poly` around `p` (crossings of a ray to +x).
    fn winding(poly: &[DVec2], p: DVec2) -> i32 {
        let mut w = 0;
        for i in 0..poly.len() {
            let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
            let side = (b - a).perp_dot(p - a);
            if a.y <= p.y && b.y > p.y && side > 0.0 {
                w += 1;
            } else if b.y <= p.y && a.y > p.y && side < 0.0 {
                w -= 1;
            }
        }
        w
    }

    /// The area of [0, size]² where some polygon of `polys` has a winding number `w` with
    /// `keep(w)`, sampled at the midpoints of a 400 × 400 grid.
    fn sampled_winding(polys: &[Vec<DVec2>], size: f64, keep: impl Fn(i32) -> bool) -> f64 {
        let n = 400;
        let d = size / n as f64;
        let mut count = 0;
        for i in 0..n {
            for j in 0..n {
                let p = DVec2::new((i as f64 + 0.5) * d, (j as f64 + 0.5) * d);
                if polys.iter().any(|q| keep(winding(q, p))) {
                    count += 1;
                }
            }
        }
        count as f64 * d * d
    }

    /// Random self-intersecting pentagons: the exact union of their negative-winding regions
    /// agrees with grid sampling of the winding numbers.
    #[test]
    fn negative_winding_area_agrees_with_sampling_on_random_polygons() {
        let mut rnd = uniform(0x9e37_79b9_7f4a_7c15);
        for case in 0..12 {
            let polys: Vec<Vec<DVec2>> = (0..3)
                .map(|_| {
                    (0..5)
                        .map(|_| DVec2::new(4.0 * rnd(), 4.0 * rnd()))
                        .collect()
                })
                .collect();
            let faces: Vec<Vec<Tri>> = polys.iter().map(|p| fan(p).collect()).collect();
            let exact = negative_winding_area(&faces);
            let grid = sampled_winding(&polys, 4.0, |w| w < 0);
            assert!(
                (exact - grid).abs() < 0.05,
                "case {case}: sweep {exact}, sampled {grid}"
            );
        }
    }

    /// The area covered (winding ≠ 0) by random polygons — bow ties, turned over, or not
    /// (faces without turned-over triangles go straight into the union) — and random
    /// convex quadrilaterals that overlap, against sampling.
    #[test]
    fn covered_area_agrees_with_sampling_on_random_polygons() {
        let mut rnd = uniform(0x2545_f491_4f6c_dd1d);
        for case in 0..12 {
            let mut polys: Vec<Vec<DVec2>> = (0..3)
                .map(|_| {
                    (0..5)
                        .map(|_| DVec2::new(4.0 * rnd(), 4.0 * rnd()))
                        .collect()
                })
                .collect();
            for _ in 0..3 {
                let (x, y, w) = (3.0 * rnd(), 3.0 * rnd(), 0.3 + rnd());
                polys.push(vec![
                    DVec2::new(x, y),
                    DVec2::new(x + w, y),
                    DVec2::new(x + w, y + w),
                    DVec2::new(x, y + w),
                ]);
            }
            let faces: Vec<Vec<Tri>> = polys.iter().map(|p| fan(p).collect()).collect();
            let exact = winding_area(&faces, |w| w != 0, usize::MAX).unwrap();
            let grid = sampled_winding(&polys, 4.5, |w| w != 0);
            assert!(
                (exact - grid).abs() < 0.06,
                "case {case}: sweep {exact}, sampled {grid}"
            );
            // A budget too small to sweep gives up instead of answering.
            assert_eq!(winding_area(&faces, |w| w != 0, 3), None);
        }
    }
}
