//! Every export read back with a real reader of its format (tobj, stl_io, gltf, dxf), and
//! compared with the model's own counts (no golden files).

use base64::Engine as _;
use curvefold_engine::model::{EdgeKind, Model};
use curvefold_engine::{Design, build};
use curvefold_formats::gltf::GltfOptions;
use curvefold_formats::{design_json, dxf, gltf, mesh, svg, write_atomic};
use std::path::{Path, PathBuf};

fn example(name: &str) -> Design {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name);
    design_json::read(&p).unwrap()
}

/// `name` in this process's own temporary folder, emptied on first use (a folder of an
/// earlier run whose process had the same id can hold its files).
fn tmp(name: &str) -> PathBuf {
    static DIR: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    let d = DIR.get_or_init(|| {
        let d = std::env::temp_dir().join(format!("curvefold-readback-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        d
    });
    std::fs::create_dir_all(d).unwrap();
    d.join(name)
}

fn models() -> Vec<(String, Model)> {
    let mut out = Vec::new();
    for name in [
        "fig10d-primary.json",
        "fig10d.json",
        "fig10d-trimmed.json",
        "fig10d-bottom-cut.json",
        // Invalid folded forms too (crossed rulings: faces placed as mirror images).
        "fig10d-perturbed.json",
    ] {
        let d = example(name);
        for t in [0.0, 0.5, 1.0] {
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
            // The normal agrees with the winding (where the triangle is not a sliver).
            let [a, b, c] = t.vertices.map(|v| [v[0] as f64, v[1] as f64, v[2] as f64]);
            let (u, w) = (
                [0, 1, 2].map(|i| b[i] - a[i]),
                [0, 1, 2].map(|i| c[i] - a[i]),
            );
            let cross = [
                u[1] * w[2] - u[2] * w[1],
                u[2] * w[0] - u[0] * w[2],
                u[0] * w[1] - u[1] * w[0],
            ];
            let area2 = cross.iter().map(|x| x * x).sum::<f64>().sqrt();
            let along: f64 = (0..3).map(|i| cross[i] * n[i] as f64).sum();
            assert!(
                area2 < 1e-3 || along > 0.0,
                "{name}: a facet's normal against its winding ({along} of {area2})"
            );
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
                assert_eq!(mats.len(), 3);
                assert_eq!(prims.len(), 3);
            }
            let mut sides = Vec::new();
            for prim in &prims[..prims.len().min(2)] {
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
                let limit = mesh::MITRE_LIMIT * 0.5 * thickness * 0.001;
                assert!(d <= limit + 1e-6, "{name}: {d} m off");
                sides.push((pos, nor));
            }
            if thickness > 0.0 {
                // The two sides have opposite normals, and with the walls they are the
                // solid's triangles (closed: `the_thick_solid_is_closed…`), in metres.
                let (a, b) = (&sides[0], &sides[1]);
                for k in 0..a.0.len() {
                    assert!((0..3).all(|c| (a.1[k][c] + b.1[k][c]).abs() < 1e-6));
                }
                let solid = mesh::solid(&m, thickness);
                let key = |p: [f32; 3]| p.map(f32::to_bits);
                let mut got = Vec::new();
                for prim in &prims {
                    let r = prim.reader(|_| Some(&bin[..]));
                    let pos: Vec<[f32; 3]> = r.read_positions().unwrap().collect();
                    let idx: Vec<u32> = r.read_indices().unwrap().into_u32().collect();
                    got.extend(
                        idx.chunks_exact(3)
                            .map(|t| [0, 1, 2].map(|k| key(pos[t[k] as usize]))),
                    );
                }
                let mut want: Vec<_> = (solid.triangles.iter())
                    .map(|t| {
                        t.map(|i| {
                            let p = solid.positions[i as usize] * 0.001;
                            key([p.x as f32, p.y as f32, p.z as f32])
                        })
                    })
                    .collect();
                got.sort_unstable();
                want.sort_unstable();
                assert!(got == want, "{name}: not the solid's triangles");
                let walls = prims[2].reader(|_| Some(&bin[..]));
                let wall_corners = walls.read_positions().unwrap().count();
                assert_eq!(wall_corners, 4 * solid.boundary.len(), "{name}");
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
    // Thick: the front, the back and the walls, each with a target per frame.
    let thick = gltf::motion(&d, &ms, &GltfOptions { thickness_mm: 0.2 }).unwrap();
    let (gt, _) = load_gltf(&thick);
    let prims: Vec<_> = gt.meshes().next().unwrap().primitives().collect();
    assert_eq!(prims.len(), 3);
    assert!(prims.iter().all(|p| p.morph_targets().count() == 7));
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
        assert_eq!(d.header.version, ::dxf::enums::AcadVersion::R12, "{name}");
        let layers: Vec<String> = d.layers().map(|l| l.name.clone()).collect();
        for (l, _) in dxf::LAYERS {
            assert!(layers.iter().any(|x| x == l), "{name}: no layer {l}");
        }
        let mut count = std::collections::HashMap::<String, usize>::new();
        // Edges per layer: one per LINE, n − 1 per open POLYLINE of n vertices, n per closed.
        for e in d.entities() {
            let inside = |p: &::dxf::Point| {
                assert!(p.y >= -1e-9 && p.y <= m.sheet.h + 1e-9, "{name}: {p:?}");
                assert!(p.x >= -1e-9 && p.x <= m.sheet.w + 1e-9, "{name}: {p:?}");
            };
            let edges = match &e.specific {
                ::dxf::entities::EntityType::Line(line) => {
                    inside(&line.p1);
                    inside(&line.p2);
                    1
                }
                ::dxf::entities::EntityType::Polyline(p) => {
                    let n = p.vertices().inspect(|v| inside(&v.location)).count();
                    assert!(n >= 3, "{name}: a POLYLINE of {n} vertices");
                    if p.is_closed() { n } else { n - 1 }
                }
                other => panic!("{name}: not a LINE or POLYLINE: {other:?}"),
            };
            *count.entry(e.common.layer.clone()).or_default() += edges;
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
        // Every edge but the lines inside faces (where a trim's cut follows its curve).
        let drawn = m.edges.iter().filter(|e| e.kind != EdgeKind::Flat).count();
        assert_eq!(count.values().sum::<usize>(), drawn, "{name}");
        assert_eq!(
            d.header.default_drawing_units,
            ::dxf::enums::Units::Millimeters
        );
    }
}

/// The group code / value pairs of a DXF text, checking the lines are CRLF pairs.
fn dxf_pairs(text: &str) -> Vec<(i32, &str)> {
    let body = text.strip_suffix("\r\n").expect("ends with CRLF");
    let lines: Vec<&str> = body.split("\r\n").collect();
    assert_eq!(lines.len() % 2, 0, "odd number of lines");
    assert!(
        !body.replace("\r\n", "").contains(['\r', '\n']),
        "a bare CR or LF"
    );
    lines
        .chunks(2)
        .map(|c| (c[0].trim().parse().expect("a group code"), c[1]))
        .collect()
}

/// The pairs of one section, between `0 SECTION / 2 name` and `0 ENDSEC`.
fn dxf_section<'a>(pairs: &'a [(i32, &'a str)], name: &str) -> &'a [(i32, &'a str)] {
    let start = pairs
        .windows(2)
        .position(|w| w[0] == (0, "SECTION") && w[1] == (2, name))
        .unwrap_or_else(|| panic!("no {name} section"))
        + 2;
    let len = pairs[start..]
        .iter()
        .position(|&p| p == (0, "ENDSEC"))
        .expect("ENDSEC");
    &pairs[start..start + len]
}

/// The value pairs of a header variable.
fn dxf_var<'a>(header: &'a [(i32, &'a str)], name: &str) -> Vec<(i32, &'a str)> {
    let i = header
        .iter()
        .position(|&p| p == (9, name))
        .unwrap_or_else(|| panic!("no {name}"));
    header[i + 1..]
        .iter()
        .take_while(|p| p.0 != 9)
        .copied()
        .collect()
}

/// The records (a `0` pair and what follows up to the next) of a group of pairs.
fn dxf_records<'a>(pairs: &'a [(i32, &'a str)]) -> Vec<&'a [(i32, &'a str)]> {
    let mut out = Vec::new();
    let mut start = 0;
    for i in 1..=pairs.len() {
        if i == pairs.len() || pairs[i].0 == 0 {
            out.push(&pairs[start..i]);
            start = i;
        }
    }
    out
}

fn dxf_get<'a>(record: &[(i32, &'a str)], code: i32) -> Option<&'a str> {
    record.iter().find(|p| p.0 == code).map(|p| p.1)
}

/// A complete R12 file (the old R2000 output failed this: version, zero extents, handles,
/// subclass markers, no BLOCKS): header, every table, blocks, only LINEs, EOF.
#[test]
fn dxf_is_a_complete_r12_file() {
    for (name, m) in models() {
        let text = String::from_utf8(dxf::to_bytes(&m).unwrap()).unwrap();
        assert!(text.is_ascii(), "{name}");
        let pairs = dxf_pairs(&text);
        assert_eq!(pairs.last(), Some(&(0, "EOF")), "{name}");
        // Sections in R12's order.
        let sections: Vec<&str> = pairs
            .windows(2)
            .filter(|w| w[0] == (0, "SECTION"))
            .map(|w| w[1].1)
            .collect();
        assert_eq!(
            sections,
            ["HEADER", "TABLES", "BLOCKS", "ENTITIES"],
            "{name}"
        );
        // No handles (`$HANDLING` 0) and no R13+ subclass markers or owners.
        assert!(
            pairs
                .iter()
                .all(|p| ![5, 100, 105, 330, 360].contains(&p.0)),
            "{name}: R13+ group codes"
        );
        let header = dxf_section(&pairs, "HEADER");
        assert_eq!(dxf_var(header, "$ACADVER"), [(1, "AC1009")], "{name}");
        assert_eq!(dxf_var(header, "$HANDLING"), [(70, "0")], "{name}");
        assert_eq!(dxf_var(header, "$INSUNITS"), [(70, "4")], "{name}");
        assert_eq!(dxf_var(header, "$MEASUREMENT"), [(70, "1")], "{name}");
        let point = |var: &str| -> Vec<(i32, f64)> {
            dxf_var(header, var)
                .into_iter()
                .map(|(c, v)| (c, v.parse().unwrap()))
                .collect()
        };
        let (w, h) = (m.sheet.w, m.sheet.h);
        let near = |got: Vec<(i32, f64)>, want: &[(i32, f64)]| {
            got.len() == want.len()
                && got
                    .iter()
                    .zip(want)
                    .all(|(a, b)| a.0 == b.0 && (a.1 - b.1).abs() < 1e-9)
        };
        let zero3 = [(10, 0.0), (20, 0.0), (30, 0.0)];
        // The extents are the bounds of the lines drawn (less than the sheet once a trim cuts
        // a whole side away).
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        // (A POLYLINE's own point is its elevation, not a point drawn: its VERTEXes are.)
        let drawn = dxf_records(dxf_section(&pairs, "ENTITIES"));
        for r in drawn.into_iter().filter(|r| r[0] != (0, "POLYLINE")) {
            for (cx, cy) in [(10, 20), (11, 21)] {
                if let (Some(x), Some(y)) = (dxf_get(r, cx), dxf_get(r, cy)) {
                    let (x, y): (f64, f64) = (x.trim().parse().unwrap(), y.trim().parse().unwrap());
                    lo = [lo[0].min(x), lo[1].min(y)];
                    hi = [hi[0].max(x), hi[1].max(y)];
                }
            }
        }
        assert!(
            near(point("$EXTMIN"), &[(10, lo[0]), (20, lo[1]), (30, 0.0)]),
            "{name}: $EXTMIN {:?} {lo:?}",
            point("$EXTMIN")
        );
        assert!(
            near(point("$EXTMAX"), &[(10, hi[0]), (20, hi[1]), (30, 0.0)]),
            "{name}: $EXTMAX {:?} {hi:?}",
            point("$EXTMAX")
        );
        if name.starts_with("fig10d-bottom-cut") {
            assert!(
                (lo[1] - 50.0).abs() < 1e-9 && hi[1] == h,
                "{name}: {lo:?} {hi:?}"
            );
        } else {
            assert_eq!((lo, hi), ([0.0, 0.0], [w, h]), "{name}");
        }
        assert!(near(point("$LIMMIN"), &zero3[..2]), "{name}: $LIMMIN");
        assert!(near(point("$LIMMAX"), &[(10, w), (20, h)]), "{name}");
        // Every table, with as many entries as its head says.
        let mut tables = std::collections::BTreeMap::new();
        let records = dxf_records(dxf_section(&pairs, "TABLES"));
        let mut i = 0;
        while i < records.len() {
            let head = records[i];
            assert_eq!(head[0], (0, "TABLE"), "{name}");
            let table = dxf_get(head, 2).unwrap();
            let count: usize = dxf_get(head, 70).unwrap().trim().parse().unwrap();
            let end = i
                + 1
                + records[i + 1..]
                    .iter()
                    .position(|r| r[0] == (0, "ENDTAB"))
                    .expect("ENDTAB");
            let entries = &records[i + 1..end];
            assert_eq!(entries.len(), count, "{name}: table {table}");
            assert!(entries.iter().all(|e| e[0] == (0, table)), "{name}");
            tables.insert(table, entries.to_vec());
            i = end + 1;
        }
        let names: Vec<&str> = tables.keys().copied().collect();
        assert_eq!(
            names,
            [
                "APPID", "DIMSTYLE", "LAYER", "LTYPE", "STYLE", "UCS", "VIEW", "VPORT"
            ],
            "{name}"
        );
        let entry_names = |t: &str| -> Vec<&str> {
            tables[t]
                .iter()
                .map(|e| dxf_get(e, 2).expect("a name"))
                .collect()
        };
        assert_eq!(entry_names("VPORT"), ["*ACTIVE"]);
        assert_eq!(entry_names("LTYPE"), ["CONTINUOUS"]);
        let layers: Vec<(&str, u8, &str)> = tables["LAYER"]
            .iter()
            .map(|e| {
                let colour = dxf_get(e, 62).unwrap().trim().parse().unwrap();
                (dxf_get(e, 2).unwrap(), colour, dxf_get(e, 6).unwrap())
            })
            .collect();
        let want: Vec<(&str, u8, &str)> = [("0", 7)]
            .into_iter()
            .chain(dxf::LAYERS)
            .map(|(l, c)| (l, c, "CONTINUOUS"))
            .collect();
        assert_eq!(layers, want, "{name}");
        // The two blocks of an R12 file, empty.
        let blocks: Vec<&str> = dxf_records(dxf_section(&pairs, "BLOCKS"))
            .iter()
            .filter(|r| r[0] == (0, "BLOCK"))
            .map(|r| dxf_get(r, 2).unwrap())
            .collect();
        assert_eq!(blocks, ["$MODEL_SPACE", "$PAPER_SPACE"], "{name}");
        // LINEs, and POLYLINEs with their VERTEXes and SEQEND, on the layers of the table,
        // inside the sheet: as many edges as the model has (a LINE one, an open POLYLINE of
        // n vertices n − 1, a closed one n), the sheet's outline one closed POLYLINE.
        let entities = dxf_records(dxf_section(&pairs, "ENTITIES"));
        let inside = |e: &[(i32, &str)]| {
            for &(c, v) in &e[2..] {
                let v: f64 = v.parse().unwrap();
                let max = match c {
                    10 | 11 => w,
                    20 | 21 => h,
                    _ => 0.0,
                };
                assert!((-1e-9..=max + 1e-9).contains(&v), "{name}: {c} {v}");
            }
        };
        let (mut edges, mut closed_cut, mut i) = (0, 0, 0);
        while i < entities.len() {
            let e = entities[i];
            let layer = dxf_get(e, 8).unwrap();
            assert!(dxf::LAYERS.iter().any(|l| l.0 == layer), "{name}: {layer}");
            let codes: Vec<i32> = e[1..].iter().map(|p| p.0).collect();
            i += 1;
            match e[0].1 {
                "LINE" => {
                    assert_eq!(codes, [8, 10, 20, 30, 11, 21, 31], "{name}");
                    inside(e);
                    edges += 1;
                }
                "POLYLINE" => {
                    assert_eq!(codes, [8, 66, 10, 20, 30, 70], "{name}");
                    let closed = dxf_get(e, 70) == Some("1");
                    let mut n = 0;
                    while entities[i][0] == (0, "VERTEX") {
                        let v = entities[i];
                        let codes: Vec<i32> = v[1..].iter().map(|p| p.0).collect();
                        assert_eq!(codes, [8, 10, 20, 30], "{name}");
                        assert_eq!(dxf_get(v, 8), Some(layer), "{name}");
                        inside(v);
                        (n, i) = (n + 1, i + 1);
                    }
                    assert_eq!(entities[i][0], (0, "SEQEND"), "{name}");
                    assert_eq!(dxf_get(entities[i], 8), Some(layer), "{name}");
                    i += 1;
                    assert!(n >= 3, "{name}: a POLYLINE of {n} vertices");
                    edges += if closed { n } else { n - 1 };
                    closed_cut += usize::from(closed && layer == "CUT");
                }
                other => panic!("{name}: entity {other}"),
            }
        }
        let drawn = m.edges.iter().filter(|e| e.kind != EdgeKind::Flat).count();
        assert_eq!(edges, drawn, "{name}");
        // (On a valid, untrimmed model; a torn one's boundary runs in pieces, which the
        // CLI and the GUI replace by the sheet's outline, `cut_outline`.)
        let whole = ["fig10d-primary.json T=0", "fig10d.json T=0"];
        if whole.contains(&name.as_str()) {
            assert_eq!(
                closed_cut, 1,
                "{name}: the sheet's outline is one closed POLYLINE"
            );
        }
    }
}

/// A segment as the SVG writes its end points (6 decimals), its ends in order.
type Segment = (String, String);

fn segment(a: String, b: String) -> Segment {
    if a <= b { (a, b) } else { (b, a) }
}

/// A chain read back from an SVG layer: its points and whether it is a `<polygon>`.
struct SvgChain {
    points: Vec<String>,
    closed: bool,
}

impl SvgChain {
    /// Its segments: consecutive points, and the last to the first when closed.
    fn segments(&self) -> Vec<Segment> {
        let p = &self.points;
        let mut s: Vec<Segment> = p
            .windows(2)
            .map(|w| segment(w[0].clone(), w[1].clone()))
            .collect();
        if self.closed {
            s.push(segment(p[p.len() - 1].clone(), p[0].clone()));
        }
        s
    }
}

/// The SVG's layers in order, each with its chains (`<polyline>` / `<polygon>`, the only
/// elements a layer may hold).
fn svg_layers(svg: &str) -> Vec<(String, Vec<SvgChain>)> {
    let mut out = Vec::new();
    for group in svg.split("<g id=\"").skip(1) {
        let (name, rest) = group.split_once('"').unwrap();
        let body = &rest[rest.find(">\n").unwrap() + 2..rest.find("  </g>").unwrap()];
        let mut chains = Vec::new();
        for line in body.lines() {
            let (closed, points) = if let Some(p) = line.strip_prefix("    <polyline points=\"") {
                (false, p)
            } else if let Some(p) = line.strip_prefix("    <polygon points=\"") {
                (true, p)
            } else {
                panic!("{name}: not a polyline or polygon: {line}");
            };
            let points = points.strip_suffix("\"/>").unwrap();
            let points: Vec<String> = points.split(' ').map(str::to_owned).collect();
            for p in &points {
                let (x, y) = p.split_once(',').unwrap();
                for c in [x, y] {
                    assert_eq!(c.split_once('.').unwrap().1.len(), 6, "{p}");
                    c.parse::<f64>().unwrap();
                }
            }
            assert!(points.len() >= if closed { 3 } else { 2 }, "{line}");
            chains.push(SvgChain { points, closed });
        }
        out.push((name.to_owned(), chains));
    }
    out
}

/// The SVG layer of an edge (as `svg` decides it: valley as seen on the page, a crease
/// that is not a valley on `mountain`; a line inside a face on none).
fn svg_layer(e: &curvefold_engine::model::Edge) -> &'static str {
    match e.kind {
        EdgeKind::Boundary => "cut",
        EdgeKind::Ruling(_) => "rulings",
        EdgeKind::Crease if curvefold_formats::fold::assignment(e) == "V" => "valley",
        EdgeKind::Crease => "mountain",
        EdgeKind::Flat => "none",
    }
}

fn model_segment(m: &Model, e: &curvefold_engine::model::Edge) -> Segment {
    let p = |v: u32| {
        let p = m.vertices_2d[v as usize];
        format!("{:.6},{:.6}", p.x, p.y)
    };
    segment(p(e.v[0]), p(e.v[1]))
}

#[test]
fn svg_chains_hold_exactly_the_model_edges_per_layer() {
    let mut all = models();
    let flat = build(&example("fig10d.json"), -1.0).unwrap();
    all.push(("fig10d.json T=-1".into(), flat));
    for (name, m) in all {
        for rulings in [true, false] {
            let opt = svg::SvgOptions {
                rulings,
                ..Default::default()
            };
            let layers = svg_layers(&svg::to_string(&m, &opt));
            let names: Vec<&str> = layers.iter().map(|l| &l.0[..]).collect();
            let want_names: &[&str] = if rulings {
                &["rulings", "valley", "mountain", "cut"]
            } else {
                &["valley", "mountain", "cut"]
            };
            assert_eq!(names, want_names, "{name}");
            let written: usize = layers.iter().map(|l| l.1.len()).sum();
            assert!(written > 0, "{name}");
            for (layer, chains) in &layers {
                let mut got: Vec<Segment> = chains.iter().flat_map(SvgChain::segments).collect();
                let mut want: Vec<Segment> = m
                    .edges
                    .iter()
                    .filter(|e| svg_layer(e) == layer)
                    .map(|e| model_segment(&m, e))
                    .collect();
                got.sort();
                want.sort();
                // The same segments, each once: none added, none lost, none doubled.
                assert_eq!(got, want, "{name}: {layer}");
                // Chained: fewer elements than edges wherever a crease has several.
                if layer != "rulings" && !want.is_empty() {
                    assert!(chains.len() < want.len(), "{name}: {layer}");
                }
            }
        }
    }
}

#[test]
fn svg_writes_each_crease_as_one_polyline() {
    let m = build(&example("fig10d.json"), 0.0).unwrap();
    let layers = svg_layers(&svg::to_string(&m, &Default::default()));
    let layer = |n: &str| &layers.iter().find(|l| l.0 == n).unwrap().1;
    for (k, id) in m.crease_ids.iter().enumerate() {
        let edges: Vec<_> = m
            .edges
            .iter()
            .filter(|e| e.kind == EdgeKind::Crease && e.crease as usize == k)
            .collect();
        assert!(edges.len() > 10, "{id}");
        let l = svg_layer(edges[0]);
        assert!(edges.iter().all(|e| svg_layer(e) == l), "{id}");
        let mut want: Vec<Segment> = edges.iter().map(|e| model_segment(&m, e)).collect();
        want.sort();
        let mine: Vec<&SvgChain> = layer(l)
            .iter()
            .filter(|c| c.segments().iter().any(|s| want.contains(s)))
            .collect();
        assert_eq!(mine.len(), 1, "{id}: one chain on {l}");
        let c = mine[0];
        assert!(!c.closed, "{id}");
        assert_eq!(c.points.len(), edges.len() + 1, "{id}");
        let mut got = c.segments();
        got.sort();
        assert_eq!(got, want, "{id}");
    }
    assert_eq!(m.crease_ids[0], "P");
    assert_eq!(layer("mountain").len(), 1, "P alone on mountain");
    // The untrimmed sheet's outline: one closed loop.
    let cut = layer("cut");
    assert_eq!(cut.len(), 1);
    assert!(cut[0].closed);
    let boundary = m.edges.iter().filter(|e| e.kind == EdgeKind::Boundary);
    assert_eq!(cut[0].points.len(), boundary.count());
}

/// The sheet's area (mm²): its faces' flat areas.
fn sheet_area(m: &Model) -> f64 {
    (0..m.faces.len())
        .map(|i| {
            let p = m.face_polygon(i);
            0.5 * (0..p.len())
                .map(|k| p[k].perp_dot(p[(k + 1) % p.len()]))
                .sum::<f64>()
                .abs()
        })
        .sum()
}

/// The thick solid of every valid example is closed (every edge of its triangles met once
/// each way, read back by stl_io) and holds the sheet's area times its thickness: to
/// rounding on the flat sheet, within 1 % folded (fig10d-trimmed, 0.83 % short, has the
/// sharpest folds: R1's faces 153° apart near the top edge).
#[test]
fn the_thick_solid_is_closed_and_holds_area_times_thickness() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let mut checked = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let p = entry.unwrap().path();
        if p.extension().and_then(|e| e.to_str()) != Some("json") {
            continue;
        }
        let d = design_json::read(&p).unwrap();
        for (t, tol) in [(-1.0, 1e-9), (0.0, 0.01)] {
            let Ok(m) = curvefold_engine::motion::check(&d, t) else {
                continue;
            };
            let name = format!("{} T={t}", p.display());
            let thickness = 0.3;
            let s = mesh::solid(&m, thickness);
            assert_eq!(s.open_edges, 0, "{name}");
            let want = sheet_area(&m) * thickness;
            let v = s.volume();
            assert!(
                (v / want - 1.0).abs() < tol,
                "{name}: volume {v} for {want}"
            );
            let mut c = std::io::Cursor::new(s.stl());
            let mesh = stl_io::read_stl(&mut c).unwrap();
            assert_eq!(mesh.faces.len(), s.triangles.len(), "{name}");
            checked += 1;
        }
    }
    assert!(checked >= 12, "{checked} models checked");
}

/// Every export but FOLD (PNG too) opened as a design says what it is (under its own name, as a
/// `.txt` and without an extension: files are read by their content): "line 1: file type
/// "<svg" is not a number" and the like named nothing. FOLD opens as its design.
#[test]
fn an_export_opened_as_a_design_says_what_it_is() {
    use curvefold_formats::export::{ExportOptions, Format, to_bytes};
    let d = example("fig10d.json");
    let m = build(&d, 0.0).unwrap();
    // (PNG too: the render of both views.)
    for format in Format::ALL {
        let bytes = to_bytes(format, &d, &m, &ExportOptions::default())
            .unwrap()
            .bytes;
        let ext = format.extension();
        for name in [
            format!("x.{ext}"),
            format!("x_{ext}.txt"),
            format!("x{ext}"),
        ] {
            let path = tmp(&name);
            std::fs::write(&path, &bytes).unwrap();
            let r = curvefold_formats::read_design(&path);
            if format == Format::Fold {
                assert_eq!(r.expect("FOLD reopens"), d, "{name}");
            } else {
                let e = r.expect_err(&name).to_string();
                assert!(
                    e.contains("which curvefold writes as an export") && !e.contains('\n'),
                    "{name}: {e}"
                );
            }
        }
    }
    // Prose is not a P.txt gone wrong ("line 1: file type "hello" is not a number"); a
    // P.txt with a bad number is.
    for name in ["notes.txt", "notes"] {
        let path = tmp(name);
        std::fs::write(&path, "hello world\nsome notes\n").unwrap();
        let e = curvefold_formats::read_design(&path)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("not a design: curvefold opens a design JSON"),
            "{e}"
        );
    }
    let path = tmp("P.txt");
    std::fs::write(&path, "10 0\n7\n0.01 x\n").unwrap();
    let e = curvefold_formats::read_design(&path)
        .unwrap_err()
        .to_string();
    assert!(e.contains("line 3: tau \"x\" is not a number"), "{e}");
    // (Its comments are not its first word.)
    std::fs::write(&path, "# my notes\n10 0\n7\n0.01 x\n").unwrap();
    let e = curvefold_formats::read_design(&path)
        .unwrap_err()
        .to_string();
    assert!(e.contains("line 4: tau \"x\" is not a number"), "{e}");
}

/// A thick solid that passes through itself, or is turned inside out, is said so in the
/// export's notes (it was written without a word): fig10d at 1 mm, where its two sides
/// cross near the primary crease's start; at 0.3 mm they do not, but two faces of about
/// 0.24 mm² at the first two crease vertices (5 and 10 mm from the corner) are narrower
/// than the thickness where the crease folds sharply, and the offset triangle on one side of
/// each is turned over; at 0.1 mm neither, and no note is made.
#[test]
fn a_thick_solid_that_passes_through_itself_is_noted() {
    use curvefold_formats::export::{ExportOptions, Format, to_bytes};
    let d = example("fig10d.json");
    let m = build(&d, 0.0).unwrap();
    let notes = |t: f64| {
        let opt = ExportOptions {
            thickness_mm: t,
            ..Default::default()
        };
        to_bytes(Format::Stl, &d, &m, &opt).unwrap().notes
    };
    let thick = notes(1.0);
    assert!(
        thick
            .iter()
            .any(|n| n.contains("the 1 mm solid passes through itself near (10.1, 0.5, 0.6) mm")),
        "{thick:?}"
    );
    let thinner = notes(0.3);
    assert_eq!(thinner.len(), 1, "{thinner:?}");
    assert!(
        thinner[0].contains("the 0.3 mm solid is turned inside out near (3.4, 0.1, 0.2) mm"),
        "{thinner:?}"
    );
    let solid = |t: f64| {
        let s = mesh::solid(&m, t);
        let x = s.inverted.map(|x| x.truncate());
        (s.self_piercing().is_some(), x)
    };
    let (through, at) = solid(0.3);
    assert!(
        !through && at.is_some_and(|x| x.x < 10.0 && x.y < 1.0),
        "{at:?}"
    );
    assert_eq!(solid(0.1), (false, None));
    assert!(notes(0.1).is_empty(), "{:?}", notes(0.1));
    // The export's reason, which `--require-valid` refuses.
    let reason = |t: f64| {
        let opt = ExportOptions {
            thickness_mm: t,
            ..Default::default()
        };
        to_bytes(Format::Gltf, &d, &m, &opt).unwrap().solid_defect
    };
    assert_eq!(reason(0.3).as_deref(), Some(thinner[0].as_str()));
    assert_eq!(reason(0.1), None);
    // The test itself: two triangles of a solid, one through the other, and apart.
    let mut s = mesh::solid(&m, 0.3);
    assert_eq!(s.self_piercing(), None);
    let base = s.positions.len() as u32;
    // (Far from the sheet.)
    let at = |x: f64, y: f64, z: f64| curvefold_engine::DVec3::new(x, y, z) + 1000.0;
    s.positions.extend([
        at(0.0, 0.0, -1.0),
        at(1.0, 0.0, 1.0),
        at(0.0, 1.0, 1.0),
        at(-1.0, -1.0, 0.0),
        at(3.0, -1.0, 0.0),
        at(-1.0, 3.0, 0.0),
    ]);
    s.triangles.push([base + 3, base + 4, base + 5]);
    assert_eq!(s.self_piercing(), None, "one triangle alone");
    s.triangles.push([base, base + 1, base + 2]);
    assert!(s.self_piercing().is_some());
}

/// glTF shows the sheet front up (its −z side, which the crease pattern shows), as FOLD
/// writes its folded frame, and seen from above lies as its crease pattern is drawn: the
/// root node maps the model's (x, y, z) to (x, −z, y). It showed the back, mirrored.
#[test]
fn gltf_shows_the_front_up_as_the_crease_pattern_lies() {
    use curvefold_engine::DVec3;
    // The flat sheet (T = −1): the front's normals all point up in the scene.
    let d = example("fig10d.json");
    let m = build(&d, -1.0).unwrap();
    let text = gltf::to_string(&m, &GltfOptions { thickness_mm: 0.2 }).unwrap();
    let (g, bin) = load_gltf(&text);
    let root = g.scenes().next().unwrap().nodes().next().unwrap();
    let [x, y, z, w] = root.transform().decomposed().1;
    // v' = v + 2w (q × v) + 2 q × (q × v), q the quaternion's vector part.
    let (q, w) = (DVec3::new(x as f64, y as f64, z as f64), w as f64);
    let scene = |v: DVec3| v + 2.0 * w * q.cross(v) + 2.0 * q.cross(q.cross(v));
    let up = scene(DVec3::NEG_Z);
    assert!((up - DVec3::Y).length() < 1e-6, "the front faces {up}");
    let p = scene(DVec3::new(10.0, 20.0, 0.0));
    assert!((p - DVec3::new(10.0, 0.0, 20.0)).length() < 1e-6, "{p}");
    let doc: serde_json::Value = serde_json::from_str(&text).unwrap();
    let front_material =
        (doc["materials"].as_array().unwrap().iter()).position(|m| m["name"] == "paper front");
    assert!(front_material.is_some());
    let front = (g.meshes().flat_map(|me| me.primitives()))
        .find(|p| p.material().index() == front_material)
        .expect("front");
    let normals: Vec<[f32; 3]> = (front.reader(|_| Some(&bin[..])).read_normals())
        .unwrap()
        .collect();
    assert!(!normals.is_empty());
    for n in normals {
        let s = scene(DVec3::new(n[0] as f64, n[1] as f64, n[2] as f64));
        assert!(s.y > 0.999, "a front normal points {s}");
    }
}
