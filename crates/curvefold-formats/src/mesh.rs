//! Folded-mesh exports: Wavefront OBJ (with UVs = crease-pattern coordinates divided by
//! the sheet size, so a texture of the sheet maps without distortion) and binary STL.

use curvefold_engine::model::Model;
use std::fmt::Write;

/// OBJ text: one `v` per model vertex (folded, mm), one `vt` per vertex (u = x / width,
/// v = 1 − y / height), one polygon `f` per face. OBJ states no units nor up axis: the
/// header comment says them (mm, Z up: the flat sheet lies in the XY plane, as in the STL;
/// an importer that assumes metres and Y up, as Blender's does, needs scale 0.001 and
/// Z up; the glTF export is in metres, Y up).
pub fn obj(model: &Model) -> String {
    let mut s = String::from(
        "# curvefold folded form\n# units: mm; Z up (the flat sheet lies in the XY plane)\n",
    );
    for p in &model.vertices_3d {
        let _ = writeln!(s, "v {} {} {}", p.x, p.y, p.z);
    }
    for p in &model.vertices_2d {
        let _ = writeln!(
            s,
            "vt {} {}",
            p.x / model.sheet.w,
            1.0 - p.y / model.sheet.h
        );
    }
    for f in &model.faces {
        s.push('f');
        for &v in &f.vertices {
            let _ = write!(s, " {0}/{0}", v + 1);
        }
        s.push('\n');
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
