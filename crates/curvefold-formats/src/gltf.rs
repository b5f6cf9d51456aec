//! glTF 2.0 export of the folded form, one self-contained `.gltf` file (JSON with the binary
//! buffer embedded as a base64 `data:` URI).
//!
//! - **Units: metres**, as glTF requires: every position is the model's mm × 0.001
//!   (`asset.extras.unit = "m"`, `asset.extras.mm_per_unit = 1000`). The root node turns the
//!   model's frame (sheet in x-y, sheet normal +z) into glTF's y-up frame (a +90° turn about
//!   x), so the sheet's front (its −z side, which the crease pattern shows) faces up, and
//!   seen from above it lies as the crease pattern is drawn, as FOLD's folded frame does.
//! - Flat shading: every face is fanned into triangles over its own copy of its vertices,
//!   with the face's normal from its rigid placement.
//! - UVs: crease-pattern coordinates divided by the sheet size, u = x / width, v = y / height
//!   (glTF's UV origin is the top-left corner, as is the sheet's), so a texture of the sheet
//!   maps without distortion.
//! - Paper: with `thickness_mm = 0` one surface with a double-sided material; with a
//!   thickness, the closed solid of [`crate::mesh::solid`] (as the thick STL and OBJ): two
//!   single-sided surfaces (materials `paper front` on the sheet's −z side, the side its
//!   crease pattern shows, and `paper back` on +z), each vertex moved by half the thickness
//!   along its mitre so that the faces of a side meet at the creases and rulings, and the
//!   walls along the sheet's edge and cuts (`paper edge`) that join them.
//!
//! The motion ([`motion`]) is an animation at 24 frames per second: when every model has the
//! same faces (the usual case: the rulings slide but the mesh keeps its topology) one mesh
//! with one morph target per frame and its weights animated (LINEAR); otherwise one node per
//! frame whose scale is switched between 0 and 1 (STEP).

use crate::FormatError;
use crate::mesh::Solid;
use curvefold_engine::DVec3;
use curvefold_engine::design::Design;
use curvefold_engine::model::Model;
use serde_json::{Value, json};

/// Frames per second of the motion animation.
pub const FPS: f64 = 24.0;
/// Metres per millimetre.
const M_PER_MM: f64 = 0.001;
/// Most frames written as morph targets (the weights grow as frames²); longer motions use
/// one node per frame.
pub const MAX_MORPH_FRAMES: usize = 1000;

/// glTF export options.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct GltfOptions {
    /// Paper thickness, mm: 0 writes one double-sided surface, more writes the two sides of
    /// the paper as two surfaces this far apart.
    pub thickness_mm: f64,
}

/// Vertex data of one side of the paper, flattened per face.
#[derive(Default)]
struct Surface {
    positions: Vec<[f32; 3]>,
    normals: Vec<[f32; 3]>,
    uvs: Vec<[f32; 2]>,
    indices: Vec<u32>,
}

/// The surfaces of `model`, one per material of [`materials`]: the one double-sided
/// surface, or with a thickness the front (the sheet's −z side, which its crease pattern
/// shows), the back and the walls of the closed solid (`solid` where the caller has made
/// it for this thickness).
fn surfaces(
    model: &Model,
    opt: &GltfOptions,
    solid: Option<&Solid>,
) -> Result<Vec<Surface>, FormatError> {
    if opt.thickness_mm > 0.0 {
        let own;
        let solid = match solid {
            Some(s) => s,
            None => {
                own = crate::mesh::solid(model, opt.thickness_mm);
                &own
            }
        };
        Ok(vec![
            surface(model, -1.0, Some(solid))?,
            surface(model, 1.0, Some(solid))?,
            walls(model, solid)?,
        ])
    } else {
        Ok(vec![surface(model, 0.0, None)?])
    }
}

fn err(reason: impl Into<String>) -> FormatError {
    FormatError::new("glTF export", "", reason)
}

/// The sheet's size, mm (the UVs' scale).
fn sheet_size(model: &Model) -> Result<(f64, f64), FormatError> {
    let (w, h) = (model.sheet.w, model.sheet.h);
    if !(w > 0.0 && h > 0.0 && w.is_finite() && h.is_finite()) {
        return Err(err(format!("sheet size {w} × {h} mm is not positive")));
    }
    Ok((w, h))
}

/// The surface of `model` on `side` (−1 front, +1 back, 0 the one double-sided surface),
/// the two sides' vertices those of `solid`.
fn surface(model: &Model, side: f64, solid: Option<&Solid>) -> Result<Surface, FormatError> {
    let mut s = Surface::default();
    let (w, h) = sheet_size(model)?;
    let n_model = model.vertices_3d.len();
    for (fi, f) in model.faces.iter().enumerate() {
        if f.vertices.len() < 3 {
            continue;
        }
        let n = f.placement.normal();
        let len = n.length();
        if !(len > 1e-12 && len.is_finite()) {
            return Err(err(format!("face {fi} has no normal")));
        }
        let n = n / len;
        let base = s.positions.len() as u32;
        for &v in &f.vertices {
            let (Some(p3), Some(p2)) = (
                model.vertices_3d.get(v as usize),
                model.vertices_2d.get(v as usize),
            ) else {
                return Err(err(format!(
                    "face {fi} names vertex {v}, which does not exist"
                )));
            };
            // The solid's back (its first vertices) or front.
            let at = match solid {
                Some(solid) if side < 0.0 => solid.positions.get(n_model + v as usize),
                Some(solid) => solid.positions.get(v as usize),
                None => Some(p3),
            };
            let p = at.copied().unwrap_or(DVec3::NAN) * M_PER_MM;
            let nn = if side < 0.0 { -n } else { n };
            if !(p.is_finite() && p2.is_finite()) {
                return Err(err(format!("vertex {v} is not finite")));
            }
            s.positions.push([p.x as f32, p.y as f32, p.z as f32]);
            s.normals.push([nn.x as f32, nn.y as f32, nn.z as f32]);
            s.uvs.push([(p2.x / w) as f32, (p2.y / h) as f32]);
        }
        let k = f.vertices.len() as u32;
        for i in 1..k - 1 {
            if side < 0.0 {
                s.indices.extend([base, base + i + 1, base + i]);
            } else {
                s.indices.extend([base, base + i, base + i + 1]);
            }
        }
    }
    Ok(s)
}

/// The walls of `solid` along the sheet's boundary edges, a quad (two triangles, flat
/// shaded) per edge, outward; UVs those of the edge's ends.
fn walls(model: &Model, solid: &Solid) -> Result<Surface, FormatError> {
    let mut s = Surface::default();
    let (w, h) = sheet_size(model)?;
    let n = model.vertices_3d.len() as u32;
    for &(a, b) in &solid.boundary {
        // Back a, back b, front b, front a (as the solid's wall triangles b a a' and b a' b').
        let ids = [a, b, n + b, n + a];
        let p = ids.map(|i| {
            solid
                .positions
                .get(i as usize)
                .copied()
                .unwrap_or(DVec3::NAN)
        });
        let normal = ((p[0] - p[1]).cross(p[3] - p[1]) + (p[3] - p[1]).cross(p[2] - p[1]))
            .normalize_or_zero();
        let base = s.positions.len() as u32;
        for (k, q) in p.iter().enumerate() {
            let uv = model.vertices_2d.get(ids[k].rem_euclid(n) as usize);
            let (Some(uv), true) = (uv, q.is_finite()) else {
                return Err(err(format!("boundary edge {a}–{b} is not finite")));
            };
            let q = *q * M_PER_MM;
            s.positions.push([q.x as f32, q.y as f32, q.z as f32]);
            s.normals
                .push([normal.x as f32, normal.y as f32, normal.z as f32]);
            s.uvs.push([(uv.x / w) as f32, (uv.y / h) as f32]);
        }
        s.indices
            .extend([base + 1, base, base + 3, base + 1, base + 3, base + 2]);
    }
    Ok(s)
}

/// The binary buffer with its views and accessors.
#[derive(Default)]
struct Buffer {
    bin: Vec<u8>,
    views: Vec<Value>,
    accessors: Vec<Value>,
}

const ARRAY_BUFFER: u32 = 34962;
const ELEMENT_ARRAY_BUFFER: u32 = 34963;
const FLOAT: u32 = 5126;
const UNSIGNED_INT: u32 = 5125;

impl Buffer {
    fn view(&mut self, bytes: &[u8], target: Option<u32>) -> usize {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        let mut v = json!({
            "buffer": 0,
            "byteOffset": self.bin.len(),
            "byteLength": bytes.len(),
        });
        if let Some(t) = target {
            v["target"] = json!(t);
        }
        self.bin.extend_from_slice(bytes);
        self.views.push(v);
        self.views.len() - 1
    }

    /// A float accessor of `comps`-component elements (`SCALAR`, `VEC2`, `VEC3`).
    fn floats(&mut self, data: &[f32], comps: usize, target: Option<u32>, bounds: bool) -> usize {
        let bytes: Vec<u8> = data.iter().flat_map(|x| x.to_le_bytes()).collect();
        let view = self.view(&bytes, target);
        let kind = match comps {
            1 => "SCALAR",
            2 => "VEC2",
            3 => "VEC3",
            _ => "VEC4",
        };
        let mut a = json!({
            "bufferView": view,
            "componentType": FLOAT,
            "count": data.len() / comps.max(1),
            "type": kind,
        });
        if bounds {
            let mut lo = vec![f32::INFINITY; comps];
            let mut hi = vec![f32::NEG_INFINITY; comps];
            for e in data.chunks_exact(comps) {
                for c in 0..comps {
                    lo[c] = lo[c].min(e[c]);
                    hi[c] = hi[c].max(e[c]);
                }
            }
            if data.is_empty() {
                lo.fill(0.0);
                hi.fill(0.0);
            }
            a["min"] = json!(lo);
            a["max"] = json!(hi);
        }
        self.accessors.push(a);
        self.accessors.len() - 1
    }

    fn indices(&mut self, data: &[u32]) -> usize {
        let bytes: Vec<u8> = data.iter().flat_map(|x| x.to_le_bytes()).collect();
        let view = self.view(&bytes, Some(ELEMENT_ARRAY_BUFFER));
        self.accessors.push(json!({
            "bufferView": view,
            "componentType": UNSIGNED_INT,
            "count": data.len(),
            "type": "SCALAR",
        }));
        self.accessors.len() - 1
    }
}

fn flat<const N: usize>(v: &[[f32; N]]) -> Vec<f32> {
    v.iter().flatten().copied().collect()
}

/// One primitive of `surface` (with `material`), its accessors added to `buf`.
fn primitive(buf: &mut Buffer, s: &Surface, material: usize) -> Value {
    let pos = buf.floats(&flat(&s.positions), 3, Some(ARRAY_BUFFER), true);
    let nor = buf.floats(&flat(&s.normals), 3, Some(ARRAY_BUFFER), false);
    let uv = buf.floats(&flat(&s.uvs), 2, Some(ARRAY_BUFFER), false);
    let ind = buf.indices(&s.indices);
    json!({
        "attributes": {"POSITION": pos, "NORMAL": nor, "TEXCOORD_0": uv},
        "indices": ind,
        "material": material,
        "mode": 4,
    })
}

fn materials(opt: &GltfOptions) -> Value {
    let mat = |name: &str, rgb: [f64; 3], double: bool| {
        json!({
            "name": name,
            "doubleSided": double,
            "pbrMetallicRoughness": {
                "baseColorFactor": [rgb[0], rgb[1], rgb[2], 1.0],
                "metallicFactor": 0.0,
                "roughnessFactor": 0.9,
            },
        })
    };
    if opt.thickness_mm > 0.0 {
        json!([
            mat("paper front", [0.95, 0.94, 0.90], false),
            // The GUI's and render's back colour.
            mat("paper back", [0.59, 0.75, 0.90], false),
            mat("paper edge", [0.85, 0.84, 0.80], false),
        ])
    } else {
        json!([mat("paper", [0.95, 0.94, 0.90], true)])
    }
}

/// Standard base64 (RFC 4648, with padding).
fn base64(bytes: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for c in bytes.chunks(3) {
        let b = [c[0], *c.get(1).unwrap_or(&0), *c.get(2).unwrap_or(&0)];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            if k <= c.len() {
                s.push(A[((n >> (18 - 6 * k)) & 63) as usize] as char);
            } else {
                s.push('=');
            }
        }
    }
    s
}

fn check_options(opt: &GltfOptions) -> Result<(), FormatError> {
    if !(opt.thickness_mm >= 0.0 && opt.thickness_mm.is_finite()) {
        return Err(err(format!(
            "thickness {} mm must be 0 or more",
            opt.thickness_mm
        )));
    }
    Ok(())
}

/// The document around `meshes`, `nodes` (children of the root node) and `animations`.
fn document(
    buf: Buffer,
    meshes: Vec<Value>,
    nodes: Vec<Value>,
    animations: Vec<Value>,
    opt: &GltfOptions,
    extras: Value,
) -> String {
    let children: Vec<usize> = (1..=nodes.len()).collect();
    let mut all_nodes = vec![json!({
        "name": "curvefold",
        // +90° about x: the model's −z (the sheet's front) becomes glTF's +y (up), and the
        // sheet's +y glTF's +z, so that seen from above the sheet lies as its crease
        // pattern is drawn (front up, as FOLD writes it; −90° showed the back, mirrored).
        "rotation": [std::f64::consts::FRAC_1_SQRT_2, 0.0, 0.0, std::f64::consts::FRAC_1_SQRT_2],
        "children": children,
    })];
    all_nodes.extend(nodes);
    let mut asset_extras = json!({
        "unit": "m",
        "mm_per_unit": 1000.0,
        "thickness_mm": opt.thickness_mm,
        "frame": "model x, y (sheet, y down), z (sheet normal) turned by the root node to glTF y-up",
    });
    if let (Value::Object(a), Value::Object(b)) = (&mut asset_extras, extras) {
        a.extend(b);
    }
    let mut doc = json!({
        "asset": {
            "version": "2.0",
            "generator": concat!("curvefold ", env!("CARGO_PKG_VERSION")),
            "extras": asset_extras,
        },
        "scene": 0,
        "scenes": [{"name": "curvefold", "nodes": [0]}],
        "nodes": all_nodes,
        "meshes": meshes,
        "materials": materials(opt),
        "buffers": [{
            "byteLength": buf.bin.len(),
            "uri": format!("data:application/octet-stream;base64,{}", base64(&buf.bin)),
        }],
        "bufferViews": buf.views,
        "accessors": buf.accessors,
    });
    if !animations.is_empty() {
        doc["animations"] = Value::Array(animations);
    }
    let mut s = serde_json::to_string(&doc).unwrap_or_default();
    s.push('\n');
    s
}

/// The glTF file text of the folded form of `model`.
pub fn to_string(model: &Model, opt: &GltfOptions) -> Result<String, FormatError> {
    to_string_with(model, opt, None)
}

/// [`to_string`], with the thick paper's solid where the caller has it
/// ([`crate::mesh::solid`] of `model` at `opt.thickness_mm`).
pub(crate) fn to_string_with(
    model: &Model,
    opt: &GltfOptions,
    solid: Option<&Solid>,
) -> Result<String, FormatError> {
    check_options(opt)?;
    let mut buf = Buffer::default();
    let prims: Vec<Value> = (surfaces(model, opt, solid)?.iter().enumerate())
        .map(|(k, s)| primitive(&mut buf, s, k))
        .collect();
    let meshes = vec![json!({"name": "folded form", "primitives": prims})];
    let nodes = vec![json!({"name": "folded form", "mesh": 0})];
    Ok(document(
        buf,
        meshes,
        nodes,
        Vec::new(),
        opt,
        json!({"fold": model.fold}),
    ))
}

/// Whether every model has the same faces as the first (so the flattened vertex data lines
/// up and the frames can be morph targets of one mesh).
pub fn same_topology(models: &[Model]) -> bool {
    let Some(first) = models.first() else {
        return true;
    };
    models.iter().all(|m| {
        m.faces.len() == first.faces.len()
            && m.faces
                .iter()
                .zip(&first.faces)
                .all(|(a, b)| a.vertices == b.vertices)
    })
}

/// The glTF file text of a folding motion: `models` at successive folding positions,
/// played at [`FPS`] frames per second (frame k at k / 24 s). `design` is kept in
/// `asset.extras.curvefold_design`.
pub fn motion(design: &Design, models: &[Model], opt: &GltfOptions) -> Result<String, FormatError> {
    check_options(opt)?;
    if models.is_empty() {
        return Err(err("a motion needs at least one frame"));
    }
    let n = models.len();
    let times: Vec<f32> = (0..n).map(|k| (k as f64 / FPS) as f32).collect();
    let folds: Vec<f64> = models.iter().map(|m| m.fold).collect();
    let mut buf = Buffer::default();
    let extras = json!({
        "frames": n,
        "fps": FPS,
        "fold": folds,
        "curvefold_design": serde_json::to_value(design).unwrap_or(Value::Null),
    });
    if same_topology(models) && n <= MAX_MORPH_FRAMES {
        // One mesh; frame 0 is the base, target k moves it to frame k.
        let mut prims = Vec::new();
        let frames: Vec<Vec<Surface>> =
            (models.iter().map(|m| surfaces(m, opt, None))).collect::<Result<_, _>>()?;
        for (side_k, base) in frames[0].iter().enumerate() {
            let mut prim = primitive(&mut buf, base, side_k);
            let mut targets = Vec::with_capacity(n);
            for frame in &frames {
                let s = &frame[side_k];
                if s.positions.len() != base.positions.len() {
                    return Err(err("the frames' solids have different walls"));
                }
                let dp: Vec<f32> = s
                    .positions
                    .iter()
                    .zip(&base.positions)
                    .flat_map(|(a, b)| [a[0] - b[0], a[1] - b[1], a[2] - b[2]])
                    .collect();
                let dn: Vec<f32> = s
                    .normals
                    .iter()
                    .zip(&base.normals)
                    .flat_map(|(a, b)| [a[0] - b[0], a[1] - b[1], a[2] - b[2]])
                    .collect();
                let p = buf.floats(&dp, 3, Some(ARRAY_BUFFER), true);
                let q = buf.floats(&dn, 3, Some(ARRAY_BUFFER), false);
                targets.push(json!({"POSITION": p, "NORMAL": q}));
            }
            prim["targets"] = Value::Array(targets);
            prims.push(prim);
        }
        let input = buf.floats(&times, 1, None, true);
        let mut weights = vec![0f32; n * n];
        for k in 0..n {
            weights[k * n + k] = 1.0;
        }
        let output = buf.floats(&weights, 1, None, false);
        let mut mesh_weights = vec![0.0; n];
        mesh_weights[0] = 1.0;
        let names: Vec<String> = folds.iter().map(|t| format!("T = {t:.4}")).collect();
        let meshes = vec![json!({
            "name": "folded form",
            "primitives": prims,
            "weights": mesh_weights,
            "extras": {"targetNames": names},
        })];
        let nodes = vec![json!({"name": "folded form", "mesh": 0})];
        let anim = json!({
            "name": "folding motion",
            "samplers": [{"input": input, "output": output, "interpolation": "LINEAR"}],
            "channels": [{"sampler": 0, "target": {"node": 1, "path": "weights"}}],
        });
        return Ok(document(buf, meshes, nodes, vec![anim], opt, extras));
    }
    // One node per frame, shown while its frame plays.
    let mut meshes = Vec::with_capacity(n);
    let mut nodes = Vec::with_capacity(n);
    let mut samplers = Vec::with_capacity(n);
    let mut channels = Vec::with_capacity(n);
    for (k, m) in models.iter().enumerate() {
        let prims: Vec<Value> = (surfaces(m, opt, None)?.iter().enumerate())
            .map(|(k, s)| primitive(&mut buf, s, k))
            .collect();
        meshes.push(json!({"name": format!("T = {:.4}", m.fold), "primitives": prims}));
        let shown = if k == 0 { 1.0 } else { 0.0 };
        nodes.push(json!({
            "name": format!("frame {k}"),
            "mesh": k,
            "scale": [shown, shown, shown],
        }));
        let mut keys: Vec<(f32, f32)> = Vec::new();
        if k > 0 {
            keys.push((0.0, 0.0));
        }
        keys.push((times[k], 1.0));
        if k + 1 < n {
            keys.push((times[k + 1], 0.0));
        }
        let t: Vec<f32> = keys.iter().map(|k| k.0).collect();
        let s: Vec<f32> = keys.iter().flat_map(|k| [k.1; 3]).collect();
        let input = buf.floats(&t, 1, None, true);
        let output = buf.floats(&s, 3, None, false);
        samplers.push(json!({"input": input, "output": output, "interpolation": "STEP"}));
        channels.push(json!({"sampler": k, "target": {"node": k + 1, "path": "scale"}}));
    }
    let anim = json!({"name": "folding motion", "samplers": samplers, "channels": channels});
    Ok(document(buf, meshes, nodes, vec![anim], opt, extras))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_matches_rfc4648_vectors() {
        for (a, b) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(a.as_bytes()), b);
        }
    }
}
