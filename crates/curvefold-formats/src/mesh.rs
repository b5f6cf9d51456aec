//! Folded-mesh exports: Wavefront OBJ (with UVs = crease-pattern coordinates divided by
//! the sheet size, so a texture of the sheet maps without distortion) and binary STL, of
//! the sheet as a surface or, given a thickness, as a closed solid ([`solid`]).

use curvefold_engine::model::Model;
use std::fmt::Write;

/// OBJ text: one `v` per model vertex (folded, mm), one `vt` per vertex (u = x / width,
/// v = 1 − y / height), one polygon `f` per face. OBJ states no units nor up axis: the
/// header comment says them (mm, Z up: the flat sheet lies in the XY plane, as in the STL;
/// an importer that assumes metres and Y up, as Blender's does, needs scale 0.001 and
/// Z up; the glTF export is in metres, Y up).
pub fn obj(model: &Model) -> String {
    let mut s = obj_vertices("curvefold folded form", &model.vertices_3d, model, 1);
    for f in &model.faces {
        s.push('f');
        for &v in &f.vertices {
            let _ = write!(s, " {0}/{0}", v + 1);
        }
        s.push('\n');
    }
    s
}

/// An OBJ's header (`title`, units and axes), a `v` per position and a `vt` per position:
/// `model`'s UVs (u = x / width, v = 1 − y / height), `copies` times over (once per side of
/// a solid).
fn obj_vertices(
    title: &str,
    positions: &[curvefold_engine::DVec3],
    model: &Model,
    copies: usize,
) -> String {
    let mut s = format!("# {title}\n# units: mm; Z up (the flat sheet lies in the XY plane)\n");
    for p in positions {
        let _ = writeln!(s, "v {} {} {}", p.x, p.y, p.z);
    }
    for _ in 0..copies {
        for p in &model.vertices_2d {
            let _ = writeln!(
                s,
                "vt {} {}",
                p.x / model.sheet.w,
                1.0 - p.y / model.sheet.h
            );
        }
    }
    s
}

/// Binary STL: every face fanned into triangles, normals from the face placement, turned
/// to agree with the triangle's winding (right-handed, as STL readers take it) where the
/// two disagree: on a face the model places as a mirror image (an invalid folded form, as
/// where rulings cross) the placement's normal points the other way.
pub fn stl(model: &Model) -> Vec<u8> {
    let at = |v: u32| {
        model
            .vertices_3d
            .get(v as usize)
            .copied()
            .unwrap_or_default()
    };
    let (mut tris, mut normals) = (Vec::new(), Vec::new());
    for f in &model.faces {
        let n = f.placement.normal();
        for i in 1..f.vertices.len().saturating_sub(1) {
            let t = [f.vertices[0], f.vertices[i], f.vertices[i + 1]];
            let winding = (at(t[1]) - at(t[0])).cross(at(t[2]) - at(t[0]));
            tris.push(t);
            normals.push(if winding.dot(n) < 0.0 { -n } else { n });
        }
    }
    let mut out = Vec::with_capacity(84 + 50 * tris.len());
    let mut header = [0u8; 80];
    let title = b"curvefold folded form (mm)";
    header[..title.len()].copy_from_slice(title);
    out.extend_from_slice(&header);
    out.extend_from_slice(&(tris.len() as u32).to_le_bytes());
    for (t, n) in tris.iter().zip(normals) {
        for c in [n.x, n.y, n.z] {
            out.extend_from_slice(&(c as f32).to_le_bytes());
        }
        for &v in t {
            let p = at(v);
            for c in [p.x, p.y, p.z] {
                out.extend_from_slice(&(c as f32).to_le_bytes());
            }
        }
        out.extend_from_slice(&[0, 0]);
    }
    out
}

/// The folded sheet as a closed solid `thickness` mm thick, for 3D printing and CAD: its
/// back (the sheet's +z side) and its front (−z), each moved half the thickness from the
/// folded surface, joined by walls along the sheet's boundary (its edges and the trims'
/// cuts).
///
/// Vertex `v` of the model gives two vertices, `v` on the back and `n + v` on the front
/// (`n` the model's vertex count), moved by ±thickness/2 along its mitre direction `m`:
/// the least-squares solution of `nᵢ · m = 1` over the distinct normals `nᵢ` of the faces
/// around it (so each face's offset surface stays parallel to the face, half the
/// thickness from it, wherever the faces at a vertex allow: two faces always, three or
/// more when their planes meet in a point), its length at most [`MITRE_LIMIT`]. Where a
/// crease folds sharply the mitre is long and a thick sheet's two sides may pass through
/// each other: the limit keeps them near.
#[derive(Clone, Debug, PartialEq)]
pub struct Solid {
    /// Vertices, mm: the back's, then the front's.
    pub positions: Vec<curvefold_engine::DVec3>,
    /// Triangles, outward by the right-hand rule: the back's and the front's of each face,
    /// then two per wall.
    pub triangles: Vec<[u32; 3]>,
    /// The sheet's boundary edges (its outline, cuts and holes) as vertex pairs a → b of the
    /// model with their face on the left, sorted: each is the wall of back a, back b,
    /// front b, front a.
    pub boundary: Vec<(u32, u32)>,
    /// Directed edges of `triangles` without their reverse (0 for a closed solid): where
    /// the model's faces do not meet edge to edge (a torn, invalid model).
    pub open_edges: usize,
    /// Where a side's triangle faces against its face, if one does: the triangle's centre
    /// (mm). A face narrower than the thickness at a sharp fold has mitred offsets that
    /// cross over it, and its offset triangle on one side is turned over: the solid is
    /// inside out there (its triangles share their corners, so [`Solid::self_piercing`]
    /// does not see it).
    pub inverted: Option<curvefold_engine::DVec3>,
}

/// Thickest paper the exports take (the CLI's `--thickness`, the GUI's Export menu), mm:
/// sheet material, not a block (1e9 mm wrote glTF coordinates of ±490 km).
pub const MAX_THICKNESS_MM: f64 = 100.0;

/// Longest mitre of [`solid`], in half-thicknesses: that of a crease whose faces' normals
/// are 165.6° apart (1 / cos(82.8°) = 8). At 4 (151°) the sharp folds of R1 near fig10d's
/// top edge were clamped, and fig10d-trimmed's solid held 3.8 % less than its area times
/// its thickness; at 8, 0.83 % (faces meeting four at a vertex, whose offset planes meet
/// in no point, take the least-squares compromise).
pub const MITRE_LIMIT: f64 = 8.0;

/// The closed solid of `model`, `thickness` mm thick (> 0): [`Solid`].
pub fn solid(model: &Model, thickness: f64) -> Solid {
    use curvefold_engine::{DMat3, DVec3};
    let n = model.vertices_3d.len();
    let half = 0.5 * thickness;
    // The distinct unit normals of the faces around each vertex.
    let mut normals: Vec<Vec<DVec3>> = vec![Vec::new(); n];
    for f in &model.faces {
        let nf = f.placement.normal().normalize_or_zero();
        for &v in &f.vertices {
            if let Some(list) = normals.get_mut(v as usize)
                && !list.iter().any(|m| (*m - nf).length() < 1e-9)
            {
                list.push(nf);
            }
        }
    }
    let mitre = |list: &[DVec3]| -> DVec3 {
        if list.is_empty() {
            return DVec3::ZERO;
        }
        // (Σ nᵢnᵢᵀ + εI) m = Σ nᵢ: the least-norm solution where the planes are parallel
        // (ε = 1e-4 shortens a mitre by at most 5e-5 of itself; 1e-9 left the 3 × 3
        // inverse to rounding where the normals are one or nearly parallel).
        let mut a = DMat3::from_diagonal(DVec3::splat(1e-4));
        let mut b = DVec3::ZERO;
        for &m in list {
            a += DMat3::from_cols(m * m.x, m * m.y, m * m.z);
            b += m;
        }
        let inv = a.inverse();
        let mut m = inv * b;
        // Iterative refinement: the damping's bias falls by ε/(λ + ε) a step along each
        // eigenvector of Σ nᵢnᵢᵀ (eigenvalue λ), to rounding along those of the planes
        // that meet (a face alone: m = n), while the near-parallel ones stay damped.
        for _ in 0..3 {
            let r: DVec3 = list.iter().map(|&nv| nv * (1.0 - nv.dot(m))).sum();
            m += inv * r;
        }
        let len = m.length();
        if !len.is_finite() || len == 0.0 {
            list[0]
        } else if len > MITRE_LIMIT {
            m * (MITRE_LIMIT / len)
        } else {
            m
        }
    };
    let offsets: Vec<DVec3> = normals.iter().map(|l| mitre(l) * half).collect();
    let mut positions: Vec<DVec3> = (model.vertices_3d.iter().zip(&offsets))
        .map(|(p, o)| *p + *o)
        .collect();
    positions.extend(model.vertices_3d.iter().zip(&offsets).map(|(p, o)| *p - *o));
    let nn = n as u32;
    let mut triangles = Vec::new();
    let mut directed: std::collections::HashSet<(u32, u32)> = std::collections::HashSet::new();
    let mut inverted = None;
    for f in &model.faces {
        let v = &f.vertices;
        let nf = f.placement.normal().normalize_or_zero();
        for i in 1..v.len().saturating_sub(1) {
            // Counter-clockwise on the flat sheet: the back's outward normal is the face's.
            let back = [v[0], v[i], v[i + 1]];
            let front = [nn + v[0], nn + v[i + 1], nn + v[i]];
            // Turned over: its area along its face's outward normal is negative (beyond
            // rounding: 1e-9 of the thickness squared). A triangle of the fan over collinear
            // corners has no area on the surface itself, and its offsets' differing mitres
            // give it one of either sign: it is not counted (1e-9 of its longest edge
            // squared).
            let [p, q, r] = back.map(|k| model.vertices_2d[k as usize]);
            let longest = (q - p).length().max((r - q).length()).max((p - r).length());
            let flat_area = (q - p).perp_dot(r - p).abs() > 1e-9 * longest * longest;
            for (t, out) in [(back, nf), (front, -nf)] {
                let [a, b, c] = t.map(|k| positions[k as usize]);
                if inverted.is_none()
                    && flat_area
                    && (b - a).cross(c - a).dot(out) < -1e-9 * thickness * thickness
                {
                    inverted = Some((a + b + c) / 3.0);
                }
            }
            triangles.push(back);
            triangles.push(front);
        }
        for (i, &a) in v.iter().enumerate() {
            directed.insert((a, v[(i + 1) % v.len()]));
        }
    }
    // A wall along each boundary edge a → b (the face on its left): back b → a, front
    // a → b, each the reverse of the side's own edge.
    let mut boundary: Vec<(u32, u32)> = directed
        .iter()
        .copied()
        .filter(|&(a, b)| !directed.contains(&(b, a)))
        .collect();
    boundary.sort_unstable();
    for &(a, b) in &boundary {
        triangles.push([b, a, nn + a]);
        triangles.push([b, nn + a, nn + b]);
    }
    // Closed where every directed edge of the triangles has its reverse.
    let mut count: std::collections::HashMap<(u32, u32), i32> = std::collections::HashMap::new();
    for t in &triangles {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            *count.entry((a, b)).or_default() += 1;
        }
    }
    let open_edges = count
        .iter()
        .filter(|&(&(a, b), &c)| c != 1 || count.get(&(b, a)) != Some(&1))
        .count();
    Solid {
        positions,
        triangles,
        boundary,
        open_edges,
        inverted,
    }
}

impl Solid {
    /// Where the solid passes through itself, if it does: a point (mm) where an edge of one
    /// of its triangles crosses the inside of another that shares no vertex with it. Its
    /// two sides pass through each other where faces narrower than the thickness meet at a
    /// sharp fold (the mitred offsets of a sliver face cross), and where the folded sheet
    /// itself does. Touching does not count: an edge end within 1e-9 of the solid's size
    /// of the other triangle's plane, or a crossing within 1e-9 (of the triangle's
    /// parameters) of its outline. Sweep and prune along x over the triangles' boxes.
    pub fn self_piercing(&self) -> Option<curvefold_engine::DVec3> {
        use curvefold_engine::DVec3;
        let p = &self.positions;
        let (lo, hi) = p.iter().fold(
            (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
            |(lo, hi), &v| (lo.min(v), hi.max(v)),
        );
        let eps = 1e-9 * (hi - lo).length().max(1e-9);
        let corners = |t: &[u32; 3]| t.map(|v| p[v as usize]);
        let boxes: Vec<(DVec3, DVec3)> = (self.triangles.iter())
            .map(|t| {
                let [a, b, c] = corners(t);
                (a.min(b).min(c) - eps, a.max(b).max(c) + eps)
            })
            .collect();
        // An edge of triangle `s` through the inside of triangle `t`: where.
        let edge_through = |s: &[u32; 3], t: &[u32; 3]| -> Option<DVec3> {
            let [a, b, c] = corners(t);
            let n = (b - a).cross(c - a);
            let len = n.length();
            if len.is_nan() || len <= 0.0 {
                return None;
            }
            let n = n / len;
            let q = corners(s);
            (0..3).find_map(|k| {
                let (x, y) = (q[k], q[(k + 1) % 3]);
                let (dx, dy) = (n.dot(x - a), n.dot(y - a));
                if dx.abs() <= eps || dy.abs() <= eps || (dx > 0.0) == (dy > 0.0) {
                    return None;
                }
                let hit = x + (y - x) * (dx / (dx - dy));
                // Barycentric coordinates of the crossing in t.
                let (e0, e1, h) = (b - a, c - a, hit - a);
                let (d00, d01, d11) = (e0.dot(e0), e0.dot(e1), e1.dot(e1));
                let (d20, d21) = (h.dot(e0), h.dot(e1));
                let det = d00 * d11 - d01 * d01;
                let v = (d11 * d20 - d01 * d21) / det;
                let w = (d00 * d21 - d01 * d20) / det;
                (v > 1e-9 && w > 1e-9 && v + w < 1.0 - 1e-9).then_some(hit)
            })
        };
        let mut order: Vec<usize> = (0..self.triangles.len()).collect();
        order.sort_by(|&i, &j| boxes[i].0.x.total_cmp(&boxes[j].0.x));
        let mut active: Vec<usize> = Vec::new();
        for &i in &order {
            let (bl, bh) = boxes[i];
            active.retain(|&j| boxes[j].1.x >= bl.x);
            for &j in &active {
                let (cl, ch) = boxes[j];
                if bh.y < cl.y || ch.y < bl.y || bh.z < cl.z || ch.z < bl.z {
                    continue;
                }
                let (s, t) = (&self.triangles[i], &self.triangles[j]);
                if s.iter().any(|v| t.contains(v)) {
                    continue;
                }
                if let Some(x) = edge_through(s, t).or_else(|| edge_through(t, s)) {
                    return Some(x);
                }
            }
            active.push(i);
        }
        None
    }

    /// Volume enclosed, mm³ (divergence theorem; exact for a closed solid).
    pub fn volume(&self) -> f64 {
        self.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| self.positions[i as usize]);
                a.dot(b.cross(c)) / 6.0
            })
            .sum()
    }

    /// Binary STL of the solid (normals from the triangles' winding).
    pub fn stl(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(84 + 50 * self.triangles.len());
        let mut header = [0u8; 80];
        let title = b"curvefold folded form, solid (mm)";
        header[..title.len()].copy_from_slice(title);
        out.extend_from_slice(&header);
        out.extend_from_slice(&(self.triangles.len() as u32).to_le_bytes());
        for t in &self.triangles {
            let [a, b, c] = t.map(|i| self.positions[i as usize]);
            let nrm = (b - a).cross(c - a).normalize_or_zero();
            for p in [nrm, a, b, c] {
                for x in [p.x, p.y, p.z] {
                    out.extend_from_slice(&(x as f32).to_le_bytes());
                }
            }
            out.extend_from_slice(&[0, 0]);
        }
        out
    }

    /// OBJ text of the solid (units and axes as [`obj`]'s): UVs are the sheet coordinates
    /// of the vertex each side's vertex comes from (`model`'s).
    pub fn obj(&self, model: &Model) -> String {
        let mut s = obj_vertices("curvefold folded form, solid", &self.positions, model, 2);
        for t in &self.triangles {
            let _ = writeln!(s, "f {0}/{0} {1}/{1} {2}/{2}", t[0] + 1, t[1] + 1, t[2] + 1);
        }
        s
    }
}
