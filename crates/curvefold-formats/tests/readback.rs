//! Every export read back with a real reader of its format (tobj, stl_io, gltf, dxf), and
//! compared with the model's own counts (no golden files).

use base64::Engine as _;
use curvefold_engine::model::{EdgeKind, Model};
use curvefold_engine::{Design, build};
use curvefold_formats::gltf::GltfOptions;
use curvefold_formats::{design_json, dxf, gltf, mesh, write_atomic};
use std::path::{Path, PathBuf};

fn example(name: &str) -> Design {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name);
    design_json::read(&p).unwrap()
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("curvefold-readback-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

fn models() -> Vec<(String, Model)> {
    let mut out = Vec::new();
    for name in ["fig10d-primary.json", "fig10d.json", "fig10d-trimmed.json"] {
        let d = example(name);
        for t in [0.0, 0.5] {
            if let Ok(m) = build(&d, t) {
                out.push((format!("{name} T={t}"), m));
            }
        }
    }
    assert!(out.len() >= 3);
    out
}

fn triangles(m: &Model) -> usize {
    m.faces
        .iter()
        .map(|f| f.vertices.len().saturating_sub(2))
        .sum()
}

fn corners(m: &Model) -> usize {
    m.faces
        .iter()
        .filter(|f| f.vertices.len() >= 3)
        .map(|f| f.vertices.len())
        .sum()
}

#[test]
fn obj_reads_back_with_tobj() {
    for (name, m) in models() {
        let p = tmp("m.obj");
        write_atomic(&p, mesh::obj(&m).as_bytes()).unwrap();
        let (ms, _) = tobj::load_obj(&p, &tobj::LoadOptions::default()).unwrap();
        assert_eq!(ms.len(), 1, "{name}");
        let mesh = &ms[0].mesh;
        // tobj keeps the vertices the faces use (a trimmed model has a few unused ones).
        let used: std::collections::BTreeSet<u32> = m
            .faces
            .iter()
            .flat_map(|f| f.vertices.iter().copied())
            .collect();
        assert_eq!(mesh.positions.len(), 3 * used.len(), "{name}");
        assert_eq!(mesh.texcoords.len(), 2 * used.len(), "{name}");
        assert!(
            mesh.texcoords
                .iter()
                .all(|&t| (-1e-6..=1.0 + 1e-6).contains(&t)),
            "{name}: UV outside [0, 1]"
        );
        assert_eq!(mesh.face_arities.len(), m.faces.len(), "{name}");
        let arities: Vec<u32> = m.faces.iter().map(|f| f.vertices.len() as u32).collect();
        if !mesh.face_arities.is_empty() {
            assert_eq!(mesh.face_arities, arities, "{name}");
        }
        let corners = m.faces.iter().flat_map(|f| f.vertices.iter());
        assert_eq!(mesh.indices.len(), corners.clone().count(), "{name}");
        for (&i, &v) in mesh.indices.iter().zip(corners) {
            let a = &mesh.positions[3 * i as usize..3 * i as usize + 3];
            let b = m.vertices_3d[v as usize];
            let d = (f64::from(a[0]) - b.x).abs()
                + (f64::from(a[1]) - b.y).abs()
                + (f64::from(a[2]) - b.z).abs();
            assert!(d < 1e-3, "{name}: corner {v} read back {d} mm off");
        }
    }
}

#[test]
fn stl_reads_back_with_stl_io() {
    for (name, m) in models() {
        let bytes = mesh::stl(&m);
        let mut c = std::io::Cursor::new(bytes);
        let tris: Vec<stl_io::Triangle> = stl_io::create_stl_reader(&mut c)
            .unwrap()
            .collect::<Result<_, _>>()
            .unwrap();
        assert_eq!(tris.len(), triangles(&m), "{name}");
        for t in &tris {
            let n = t.normal;
            let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
            assert!((len - 1.0).abs() < 1e-5, "{name}: normal length {len}");
            assert!(
                t.vertices
                    .iter()
                    .flat_map(|v| [v[0], v[1], v[2]])
                    .all(f32::is_finite)
            );
        }
    }
}

/// A validated glTF document and its decoded buffer.
fn load_gltf(text: &str) -> (::gltf::Gltf, Vec<u8>) {
    let g = ::gltf::Gltf::from_slice(text.as_bytes()).expect("valid glTF");
    let b = g.buffers().next().expect("one buffer");
    let ::gltf::buffer::Source::Uri(uri) = b.source() else {
        panic!("buffer is not a URI");
    };
    let data = uri
        .strip_prefix("data:application/octet-stream;base64,")
        .expect("data URI");
    let bin = base64::engine::general_purpose::STANDARD
        .decode(data)
        .unwrap();
    assert_eq!(bin.len(), b.length());
    (g, bin)
}

#[test]
fn gltf_reads_back_with_gltf() {
    for (name, m) in models() {
        for thickness in [0.0, 0.2] {
            let opt = GltfOptions {
                thickness_mm: thickness,
            };
            let text = gltf::to_string(&m, &opt).unwrap();
            let p = tmp("m.gltf");
            write_atomic(&p, text.as_bytes()).unwrap();
            let (g, bin) = load_gltf(&std::fs::read_to_string(&p).unwrap());
            let mats: Vec<_> = g.materials().collect();
            let prims: Vec<_> = g.meshes().flat_map(|me| me.primitives()).collect();
            if thickness == 0.0 {
                assert!(mats.iter().any(|m| m.double_sided()), "{name}");
                assert_eq!(prims.len(), 1);
            } else {
                assert_eq!(mats.len(), 2);
                assert_eq!(prims.len(), 2);
            }
            let mut sides = Vec::new();
            for prim in &prims {
                let r = prim.reader(|_| Some(&bin[..]));
                let pos: Vec<[f32; 3]> = r.read_positions().unwrap().collect();
                let nor: Vec<[f32; 3]> = r.read_normals().unwrap().collect();
                let uv: Vec<[f32; 2]> = r.read_tex_coords(0).unwrap().into_f32().collect();
                let idx: Vec<u32> = r.read_indices().unwrap().into_u32().collect();
                assert_eq!(pos.len(), corners(&m), "{name}");
                assert_eq!(nor.len(), pos.len());
                assert_eq!(uv.len(), pos.len());
                assert_eq!(idx.len(), 3 * triangles(&m), "{name}");
                assert!(idx.iter().all(|&i| (i as usize) < pos.len()));
                assert!(
                    uv.iter()
                        .flatten()
                        .all(|t| (-1e-6..=1.0 + 1e-6).contains(t))
                );
                for n in &nor {
                    let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
                    assert!((len - 1.0).abs() < 1e-5);
                }
                // Metres: the first corner is the model's first face's first vertex / 1000.
                let v0 = m
                    .faces
                    .iter()
                    .find(|f| f.vertices.len() >= 3)
                    .unwrap()
                    .vertices[0] as usize;
                let q = m.vertices_3d[v0] * 0.001;
                let d = ((f64::from(pos[0][0]) - q.x).powi(2)
                    + (f64::from(pos[0][1]) - q.y).powi(2)
                    + (f64::from(pos[0][2]) - q.z).powi(2))
                .sqrt();
                assert!(d <= 0.5 * thickness * 0.001 + 1e-6, "{name}: {d} m off");
                sides.push((pos, nor));
            }
            if thickness > 0.0 {
                // The two sides are the thickness apart, with opposite normals.
                let (a, b) = (&sides[0], &sides[1]);
                for k in 0..a.0.len() {
                    let gap: f32 = (0..3).map(|c| (a.0[k][c] - b.0[k][c]).powi(2)).sum();
                    assert!((gap.sqrt() - 0.2e-3).abs() < 1e-6);
                    assert!((0..3).all(|c| (a.1[k][c] + b.1[k][c]).abs() < 1e-6));
                }
            }
        }
    }
}

#[test]
fn gltf_motion_has_one_morph_target_per_frame() {
    // Near the flat sheet, the primary crease alone keeps its faces (a longer motion
    // changes them as rulings enter or leave the sheet).
    let d = example("fig10d-primary.json");
    let ts = curvefold_engine::motion::frames(-1.0, -0.62, 7);
    let ms: Vec<Model> = ts.iter().map(|&t| build(&d, t).unwrap()).collect();
    assert!(gltf::same_topology(&ms));
    let text = gltf::motion(&d, &ms, &GltfOptions::default()).unwrap();
    let (g, bin) = load_gltf(&text);
    let prim = g.meshes().next().unwrap().primitives().next().unwrap();
    assert_eq!(prim.morph_targets().count(), 7);
    let anim = g.animations().next().expect("an animation");
    let ch = anim.channels().next().unwrap();
    assert_eq!(
        ch.target().property(),
        ::gltf::animation::Property::MorphTargetWeights
    );
    let r = ch.reader(|_| Some(&bin[..]));
    let times: Vec<f32> = r.read_inputs().unwrap().collect();
    assert_eq!(times.len(), 7);
    assert!((times[6] - 6.0 / 24.0).abs() < 1e-6);
    let ::gltf::animation::util::ReadOutputs::MorphTargetWeights(w) = r.read_outputs().unwrap()
    else {
        panic!("not weights");
    };
    assert_eq!(w.into_f32().count(), 7 * 7);
    // Frame k's positions = base + target k = the model at T_k (in metres).
    let pr = prim.reader(|_| Some(&bin[..]));
    let base: Vec<[f32; 3]> = pr.read_positions().unwrap().collect();
    let last: Vec<[f32; 3]> = pr.read_morph_targets().nth(6).unwrap().0.unwrap().collect();
    let want = &ms[6];
    let v0 = want.faces[0].vertices[0] as usize;
    let q = want.vertices_3d[v0] * 0.001;
    for (c, w) in [q.x, q.y, q.z].into_iter().enumerate() {
        assert!((f64::from(base[0][c] + last[0][c]) - w).abs() < 1e-6);
    }
}

#[test]
fn gltf_motion_with_changing_faces_switches_nodes() {
    // With its additional creases, fig10d's faces change during the motion.
    let d = example("fig10d.json");
    let ts = curvefold_engine::motion::frames(-1.0, 0.3, 7);
    let ms: Vec<Model> = ts.iter().map(|&t| build(&d, t).unwrap()).collect();
    assert!(!gltf::same_topology(&ms));
    let text = gltf::motion(&d, &ms, &GltfOptions { thickness_mm: 0.1 }).unwrap();
    let (g, bin) = load_gltf(&text);
    assert_eq!(g.meshes().count(), 7);
    let anim = g.animations().next().unwrap();
    assert_eq!(anim.channels().count(), 7);
    for ch in anim.channels() {
        assert_eq!(ch.target().property(), ::gltf::animation::Property::Scale);
        assert_eq!(
            ch.sampler().interpolation(),
            ::gltf::animation::Interpolation::Step
        );
        let r = ch.reader(|_| Some(&bin[..]));
        assert!(r.read_inputs().unwrap().count() >= 2);
    }
    assert!(gltf::motion(&d, &[], &GltfOptions::default()).is_err());
    let bad = GltfOptions {
        thickness_mm: f64::NAN,
    };
    assert!(gltf::to_string(&ms[0], &bad).is_err());
}

#[test]
fn dxf_reads_back_with_dxf() {
    for (name, m) in models() {
        let p = tmp("m.dxf");
        write_atomic(&p, &dxf::to_bytes(&m).unwrap()).unwrap();
        let d = ::dxf::Drawing::load_file(&p).unwrap();
        let layers: Vec<String> = d.layers().map(|l| l.name.clone()).collect();
        for (l, _) in dxf::LAYERS {
            assert!(layers.iter().any(|x| x == l), "{name}: no layer {l}");
        }
        let mut count = std::collections::HashMap::<String, usize>::new();
        for e in d.entities() {
            let ::dxf::entities::EntityType::Line(line) = &e.specific else {
                panic!("{name}: not a LINE");
            };
            assert!(line.p1.y >= -1e-9 && line.p1.y <= m.sheet.h + 1e-9);
            *count.entry(e.common.layer.clone()).or_default() += 1;
        }
        let want = |pick: &dyn Fn(EdgeKind, f64) -> bool| {
            m.edges
                .iter()
                .filter(|e| pick(e.kind, e.fold_angle))
                .count()
        };
        let got = |l: &str| count.get(l).copied().unwrap_or(0);
        assert_eq!(got("CUT"), want(&|k, _| k == EdgeKind::Boundary), "{name}");
        assert_eq!(
            got("RULINGS"),
            want(&|k, _| matches!(k, EdgeKind::Ruling(_))),
            "{name}"
        );
        assert_eq!(
            got("VALLEY") + got("MOUNTAIN"),
            want(&|k, _| k == EdgeKind::Crease),
            "{name}"
        );
        assert_eq!(
            got("VALLEY"),
            // Valleys as seen in the drawing (the sheet's front, −z): negative fold angles.
            want(&|k, a| k == EdgeKind::Crease && a.to_degrees() < -1e-9),
            "{name}"
        );
        assert_eq!(d.entities().count(), m.edges.len(), "{name}");
        assert_eq!(
            d.header.default_drawing_units,
            ::dxf::enums::Units::Millimeters
        );
    }
}
