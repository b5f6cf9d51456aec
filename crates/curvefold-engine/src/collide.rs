//! Self-intersection of the folded form: paper cannot pass through itself.
//!
//! The model's faces are planar polygons in space (each the rigid image of its flat polygon).
//! The folded sheet passes through itself where an edge of one face crosses the interior of
//! another face that shares no vertex with it. Faces that share a vertex meet there by
//! construction and are not tested against each other; touching (an edge lying in another
//! face's plane, as everywhere on the flat sheet) does not count.

use crate::model::{Face, FaceKind, Model};
use glam::{DVec2, DVec3};

/// Where the folded form passes through itself: the point on the crease pattern (mm) where
/// an edge of face `edge_face` pierces face `face`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Piercing {
    /// The flat point of the piercing edge where it crosses the other face, mm.
    pub at: DVec2,
    /// The face whose edge pierces.
    pub edge_face: usize,
    /// The face it pierces.
    pub face: usize,
}

/// Relative tolerance (of the model's size) for "strictly through": an edge end within it of
/// the other face's plane, or a crossing within it of that face's outline, is contact, not a
/// piercing.
const CONTACT: f64 = 1e-9;

/// A place where a face of crease `crease`'s strip (the faces with [`Face::crease`] equal
/// to it: for an additional crease, its far side) passes through another face, or another
/// face through it, if any.
pub fn piercing_of(m: &Model, crease: u16) -> Option<Piercing> {
    piercing_among(m, |f| f.crease == crease)
}

/// A place where a face that a move of additional crease `crease` places anew passes
/// through another face, or another face through it, if any: its far strip and the strips of
/// the creases after it on its side of the primary crease (built on its far side). (The strip
/// it cuts keeps its surface and only grows or shrinks; testing it too would triple the cost
/// on fig10d, so it is not tested.) `None` for a crease with no faces (one that did not build).
pub fn piercing_of_move(m: &Model, crease: u16) -> Option<Piercing> {
    let side = m.faces.iter().find(|f| f.crease == crease).map(face_side)?;
    // The additional creases on a side are built in the design's order, outwards.
    piercing_among(m, |f| f.crease >= crease && face_side(f) == side)
}

/// A place where a face on side `side` of the primary crease (its strip there, the
/// additional creases' strips beyond, its caps) passes through another face, or another face
/// through it, if any: where a design differs from one that does not pass through itself
/// only on that side (moves of that side's creases), what [`first_piercing`] finds, as the
/// pairs of two faces of the other side are the unchanged ones (up to the contact
/// tolerance, relative to the model's size, which the move can change a little). Checking
/// the foldable range a move keeps asks this at every position: the whole sweep was half
/// its cost.
pub fn piercing_on_side(m: &Model, side: crate::crease::Side) -> Option<Piercing> {
    piercing_among(m, |f| face_side(f) == side)
}

/// The side of the primary crease a face lies on.
fn face_side(f: &Face) -> crate::crease::Side {
    match f.kind {
        FaceKind::Strip(s, _) | FaceKind::StartCap(s) | FaceKind::EndCap(s) => s,
    }
}

/// A place where a face for which `moved` holds passes through another face, or another face
/// through it, if any: each such face against every face whose box overlaps its own (a
/// RESTRICT step asks this of the faces one crease changes, a fraction of the sheet: a
/// sweep over every face would sort and visit all of them).
///
/// [`Face::crease`]: crate::model::Face::crease
fn piercing_among(m: &Model, moved: impl Fn(&Face) -> bool) -> Option<Piercing> {
    let eps = contact(m);
    let faces: Vec<FaceGeometry> = (0..m.faces.len()).map(|f| geometry(m, f, eps)).collect();
    let is_moved: Vec<bool> = m.faces.iter().map(moved).collect();
    for (fi, f) in faces.iter().enumerate().filter(|(fi, _)| is_moved[*fi]) {
        for (gi, g) in faces.iter().enumerate() {
            // Most pairs are apart: the box test first, an axis at a time.
            if !boxes_overlap(f, g) {
                continue;
            }
            // Each pair once: a pair of two moved faces from its lower index.
            if gi == fi || (is_moved[gi] && gi < fi) {
                continue;
            }
            if let Some(p) = pair_pierces(m, (fi, f), (gi, g), eps) {
                return Some(p);
            }
        }
    }
    None
}

/// Where faces `fi` and `gi` (whose boxes overlap) pass through each other, if they do: an
/// edge of either through the other, unless they share a vertex (they then meet there by
/// construction).
fn pair_pierces(
    m: &Model,
    (fi, f): (usize, &FaceGeometry),
    (gi, g): (usize, &FaceGeometry),
    eps: f64,
) -> Option<Piercing> {
    if share_a_vertex(m, fi, gi) {
        return None;
    }
    edge_through(m, fi, (gi, g), eps).or_else(|| edge_through(m, gi, (fi, f), eps))
}

/// The contact tolerance of model `m`, mm.
fn contact(m: &Model) -> f64 {
    CONTACT * (m.sheet.w + m.sheet.h).max(1e-9)
}

/// Face `f`'s bounding box and plane in space (`eps`: the contact tolerance).
fn geometry(m: &Model, f: usize, eps: f64) -> FaceGeometry {
    let (v3, f) = (&m.vertices_3d, &m.faces[f]);
    let (lo, hi) = f.vertices.iter().fold(
        (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
        |(lo, hi), &v| (lo.min(v3[v as usize]), hi.max(v3[v as usize])),
    );
    let normal = f.placement.normal();
    let offset = normal.dot(v3[f.vertices[0] as usize]);
    FaceGeometry {
        lo,
        hi,
        hi_eps: hi + eps,
        normal,
        offset,
    }
}

/// Whether two faces' boxes overlap (within the contact tolerance), an axis at a time.
fn boxes_overlap(f: &FaceGeometry, g: &FaceGeometry) -> bool {
    let (a, b) = (f, g);
    b.lo.x <= a.hi_eps.x
        && a.lo.x <= b.hi_eps.x
        && b.lo.y <= a.hi_eps.y
        && a.lo.y <= b.hi_eps.y
        && b.lo.z <= a.hi_eps.z
        && a.lo.z <= b.hi_eps.z
}

/// Whether faces `a` and `b` share a vertex (they then meet there by construction).
fn share_a_vertex(m: &Model, a: usize, b: usize) -> bool {
    let (av, bv) = (&m.faces[a].vertices, &m.faces[b].vertices);
    av.iter().any(|v| bv.contains(v))
}

/// A place where the folded form passes through itself, if any: the faces' bounding boxes
/// swept along the model's longest axis; each pair of faces whose boxes overlap and that
/// share no vertex is tested once, both ways (an edge of one crossing the other's plane
/// inside it).
pub fn first_piercing(m: &Model) -> Option<Piercing> {
    let eps = contact(m);
    let faces: Vec<FaceGeometry> = (0..m.faces.len()).map(|f| geometry(m, f, eps)).collect();
    let (lo, hi) = faces.iter().fold(
        (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
        |(lo, hi), g| (lo.min(g.lo), hi.max(g.hi)),
    );
    let extent = hi - lo;
    let axis = if extent.x >= extent.y && extent.x >= extent.z {
        0
    } else if extent.y >= extent.z {
        1
    } else {
        2
    };
    let mut order: Vec<usize> = (0..faces.len()).collect();
    order.sort_by(|&a, &b| faces[a].lo[axis].total_cmp(&faces[b].lo[axis]));
    for (k, &fi) in order.iter().enumerate() {
        let f = &faces[fi];
        for &gi in &order[k + 1..] {
            let g = &faces[gi];
            if g.lo[axis] > f.hi[axis] + eps {
                break;
            }
            if !boxes_overlap(f, g) {
                continue;
            }
            if let Some(p) = pair_pierces(m, (fi, f), (gi, g), eps) {
                return Some(p);
            }
        }
    }
    None
}

/// A face's bounding box (and its upper corner plus the contact tolerance) and plane
/// (`normal · x = offset`), in space.
struct FaceGeometry {
    lo: DVec3,
    hi: DVec3,
    hi_eps: DVec3,
    normal: DVec3,
    offset: f64,
}

/// Where an edge of face `fi` crosses the interior of face `gi` (of geometry `g`), if one
/// does.
fn edge_through(
    m: &Model,
    fi: usize,
    (gi, g): (usize, &FaceGeometry),
    eps: f64,
) -> Option<Piercing> {
    let (v2, v3) = (&m.vertices_2d, &m.vertices_3d);
    let f = &m.faces[fi].vertices;
    let n = f.len();
    // Signed distances of f's vertices from g's plane; an edge pierces only where they are
    // strictly on both sides.
    let dist = |i: usize| g.normal.dot(v3[f[i % n] as usize]) - g.offset;
    let (mut above, mut below) = (false, false);
    for i in 0..n {
        let d = dist(i);
        above |= d > eps;
        below |= d < -eps;
    }
    if !(above && below) {
        return None;
    }
    for i in 0..n {
        let (a, b) = (f[i] as usize, f[(i + 1) % n] as usize);
        let (da, db) = (dist(i), dist(i + 1));
        if !(da > eps && db < -eps || da < -eps && db > eps) {
            continue;
        }
        let t = da / (da - db);
        let x = v3[a] + t * (v3[b] - v3[a]);
        let in_box = x.cmpge(g.lo - eps).all() && x.cmple(g.hi + eps).all();
        if in_box && inside_face(m, gi, x, eps) {
            return Some(Piercing {
                at: v2[a] + t * (v2[b] - v2[a]),
                edge_face: fi,
                face: gi,
            });
        }
    }
    None
}

/// Whether the point `x` of face `gi`'s plane lies inside that face by more than `eps`:
/// mapped back to the flat sheet by the face's rigid placement and tested against its flat
/// polygon (winding number, and its distance from every edge).
fn inside_face(m: &Model, gi: usize, x: DVec3, eps: f64) -> bool {
    let g = &m.faces[gi];
    let r = &g.placement;
    let q = x - r.o3;
    let p = r.o2 + DVec2::new(q.dot(r.ex), q.dot(r.ey));
    let poly = |i: usize| m.vertices_2d[g.vertices[i % g.vertices.len()] as usize];
    let k = g.vertices.len();
    let mut winding = 0i32;
    for i in 0..k {
        let (a, b) = (poly(i), poly(i + 1));
        let e = b - a;
        let len = e.length();
        if len > 0.0 {
            // Within eps of the outline: contact.
            let t = ((p - a).dot(e) / (len * len)).clamp(0.0, 1.0);
            if (a + t * e - p).length() <= eps {
                return false;
            }
        }
        let side = e.perp_dot(p - a);
        if a.y <= p.y {
            if b.y > p.y && side > 0.0 {
                winding += 1;
            }
        } else if b.y <= p.y && side < 0.0 {
            winding -= 1;
        }
    }
    winding != 0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::build;

    use crate::test_util::example;

    /// Fig. 11 (a) rolls into a cone as it folds: it clears itself at T = 0.3 and passes
    /// through itself at T = 0.9 (found first in its render); the flat sheet and the design
    /// states of the paper's examples do not.
    #[test]
    fn a_rolled_sheet_passes_through_itself_and_the_flat_sheet_does_not() {
        let d = example("fig11a-constant-alpha-zero-torsion");
        assert_eq!(first_piercing(&build(&d, 0.3).unwrap()), None);
        let p = first_piercing(&build(&d, 0.9).unwrap()).expect("T = 0.9 pierces");
        let sheet = crate::sheet::Rect::of(&d.sheet);
        assert!(sheet.contains(p.at, 0.0), "{p:?}");
        for name in [
            "fig10d",
            "fig10d-primary",
            "fig11a-constant-alpha-zero-torsion",
        ] {
            let d = example(name);
            for t in [-1.0, 0.0] {
                assert_eq!(
                    first_piercing(&build(&d, t).unwrap()),
                    None,
                    "{name} at {t}"
                );
            }
        }
    }

    /// The sweep over sorted boxes finds a piercing exactly where testing every pair of faces
    /// does, and a crease's own test only where the whole sheet's finds one.
    #[test]
    fn the_sweep_agrees_with_testing_every_pair() {
        // Every ordered pair of faces of which one is `wanted`.
        let all_pairs = |m: &Model, wanted: &dyn Fn(&Face) -> bool| {
            let size = (m.sheet.w + m.sheet.h).max(1e-9);
            let eps = CONTACT * size;
            let n = m.faces.len();
            let geometry = |f: usize| {
                let v = &m.faces[f].vertices;
                let normal = m.faces[f].placement.normal();
                FaceGeometry {
                    lo: DVec3::splat(f64::NEG_INFINITY),
                    hi: DVec3::splat(f64::INFINITY),
                    hi_eps: DVec3::splat(f64::INFINITY),
                    normal,
                    offset: normal.dot(m.vertices_3d[v[0] as usize]),
                }
            };
            (0..n).any(|f| {
                (0..n).any(|g| {
                    f != g
                        && (wanted(&m.faces[f]) || wanted(&m.faces[g]))
                        && !m.faces[f]
                            .vertices
                            .iter()
                            .any(|v| m.faces[g].vertices.contains(v))
                        && edge_through(m, f, (g, &geometry(g)), eps).is_some()
                })
            })
        };
        let (mut seen, mut seen_of, mut seen_move) = ([0, 0], [0, 0], [0, 0]);
        for name in [
            "fig10d",
            "fig11a-constant-alpha-zero-torsion",
            "fig12-two-creases-one-side",
            "fig10d-perturbed-optimized",
        ] {
            let d = example(name);
            for t in [-0.5, 0.0, 0.3, 0.6, 0.9] {
                let Ok(m) = build(&d, t) else { continue };
                let swept = first_piercing(&m).is_some();
                assert_eq!(swept, all_pairs(&m, &|_| true), "{name} at {t}");
                seen[swept as usize] += 1;
                for c in 0..=d.creases.len() as u16 {
                    let of = piercing_of(&m, c).is_some();
                    let own = |f: &Face| f.crease == c;
                    assert_eq!(of, all_pairs(&m, &own), "{name} at {t}, crease {c}");
                    assert!(!of || swept, "{name} at {t}, crease {c}");
                    seen_of[of as usize] += 1;
                }
                // A move of additional crease k places anew, on its side, its far strip and the
                // strips beyond (here from the design: the creases after it on that side).
                for (k, crease) in d.creases.iter().enumerate() {
                    let beyond: Vec<u16> = (d.creases.iter().enumerate())
                        .filter(|(i, c)| c.side == crease.side && *i >= k)
                        .map(|(i, _)| i as u16 + 1)
                        .collect();
                    let c = k as u16 + 1;
                    let changed = |f: &Face| beyond.contains(&f.crease);
                    let of = piercing_of_move(&m, c).is_some();
                    assert_eq!(of, all_pairs(&m, &changed), "{name} at {t}, move of {c}");
                    assert!(!of || swept, "{name} at {t}, move of {c}");
                    seen_move[of as usize] += 1;
                }
            }
        }
        assert!(seen[0] > 0 && seen[1] > 0, "both outcomes tested: {seen:?}");
        assert!(
            seen_of[0] > 0 && seen_of[1] > 0,
            "both outcomes of a crease's own test: {seen_of:?}"
        );
        assert!(
            seen_move[0] > 0 && seen_move[1] > 0,
            "both outcomes of a move's test: {seen_move:?}"
        );
    }
}
