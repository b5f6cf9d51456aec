//! Self-intersection of the folded form: paper cannot pass through itself.
//!
//! The model's faces are planar polygons in space (each the rigid image of its flat polygon).
//! The folded sheet passes through itself where an edge of one face crosses the interior of
//! another face that shares no vertex with it. Faces that share a vertex meet there by
//! construction and are not tested against each other; touching (an edge lying in another
//! face's plane, as everywhere on the flat sheet) does not count.

use crate::model::Model;
use glam::{DVec2, DVec3};

/// Where the folded form first passes through itself: the point on the crease pattern (mm)
/// where an edge of face `edge_face` pierces face `face`, found by testing every face edge
/// against the fan triangles of every face whose bounding box it meets.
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

/// The first place where the folded form passes through itself, if any.
pub fn first_piercing(m: &Model) -> Option<Piercing> {
    let v3 = &m.vertices_3d;
    let v2 = &m.vertices_2d;
    let size = (m.sheet.w + m.sheet.h).max(1e-9);
    let eps = CONTACT * size;
    let boxes: Vec<(DVec3, DVec3)> = m
        .faces
        .iter()
        .map(|f| {
            f.vertices.iter().fold(
                (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
                |(lo, hi), &v| (lo.min(v3[v as usize]), hi.max(v3[v as usize])),
            )
        })
        .collect();
    let overlap = |a: &(DVec3, DVec3), b: &(DVec3, DVec3)| {
        a.0.cmple(b.1 + eps).all() && b.0.cmple(a.1 + eps).all()
    };
    for (fi, f) in m.faces.iter().enumerate() {
        let n = f.vertices.len();
        for (gi, g) in m.faces.iter().enumerate() {
            if gi == fi
                || !overlap(&boxes[fi], &boxes[gi])
                || f.vertices.iter().any(|v| g.vertices.contains(v))
            {
                continue;
            }
            let normal = g.placement.normal();
            let o = v3[g.vertices[0] as usize];
            for i in 0..n {
                let (a, b) = (f.vertices[i] as usize, f.vertices[(i + 1) % n] as usize);
                // Signed distances of the edge's ends from g's plane: strictly on both sides.
                let (da, db) = ((v3[a] - o).dot(normal), (v3[b] - o).dot(normal));
                if !(da > eps && db < -eps || da < -eps && db > eps) {
                    continue;
                }
                let t = da / (da - db);
                let x = v3[a] + t * (v3[b] - v3[a]);
                if inside_face(m, gi, x, eps) {
                    return Some(Piercing {
                        at: v2[a] + t * (v2[b] - v2[a]),
                        edge_face: fi,
                        face: gi,
                    });
                }
            }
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
    let poly: Vec<DVec2> = g
        .vertices
        .iter()
        .map(|&v| m.vertices_2d[v as usize])
        .collect();
    let k = poly.len();
    let mut winding = 0i32;
    for i in 0..k {
        let (a, b) = (poly[i], poly[(i + 1) % k]);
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
    use crate::design::Design;

    fn example(name: &str) -> Design {
        let text = std::fs::read_to_string(format!(
            "{}/../../examples/{name}.json",
            env!("CARGO_MANIFEST_DIR")
        ))
        .unwrap();
        serde_json::from_str(&text).unwrap()
    }

    /// Fig. 11 (a) rolls into a cone as it folds: it clears itself at T = 0.3 and passes
    /// through itself at T = 0.9 (found first in its render); the flat sheet and the design
    /// states of the paper's examples do not.
    #[test]
    fn a_rolled_sheet_passes_through_itself_and_the_flat_sheet_does_not() {
        let d = example("fig11a-constant-alpha-zero-torsion");
        assert_eq!(first_piercing(&build(&d, 0.3).unwrap()), None);
        let p = first_piercing(&build(&d, 0.9).unwrap()).expect("T = 0.9 pierces");
        let sheet = crate::sheet::Rect {
            w: d.sheet.width,
            h: d.sheet.height,
        };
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
}
