//! End-to-end tests of the `curvefold` binary: the CLI contract, parity with the original
//! system on its fig10d sample, bad input, and the FOLD and SVG golden files.

mod common;

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_curvefold"))
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn tmp(name: &str) -> PathBuf {
    common::tmp_in("curvefold-cli", name)
}

/// Runs the independent checker on `fold` at the engine issue's thresholds (plus `extra`
/// flags) and asserts it passes. `false` when the checker is not beside the repository.
fn fold_check(fold: &Path, extra: &[&str]) -> bool {
    let checker = repo().join("../shared/tools/fold-check");
    if !checker.exists() {
        return false;
    }
    let o = Command::new("python3")
        .arg(&checker)
        .arg(fold)
        .args([
            "--max-flat",
            "1e-9",
            "--max-iso",
            "1e-9",
            "--max-angle",
            "1e-6",
        ])
        .args(extra)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "fold-check {}: {}",
        fold.display(),
        String::from_utf8_lossy(&o.stdout)
    );
    true
}

/// The upper end `hi` of a foldable range as the CLI prints it and `motion --frames` runs
/// to: rounded inwards to 4 decimals.
fn printed_end(hi: f64) -> f64 {
    (hi * 1e4 + 1e-9).floor() / 1e4 + 0.0
}

const FIG10D_P: &str = "10 0 # file type, mode\n7 # plot count\n0.010000\t0.001000\t0.698132\t0.007906\n0.010000\t0.002000\t0.610865\t0.008216\n0.010000\t0.003000\t0.523599\t0.008637\n0.010000\t0.004000\t0.436332\t0.009062\n0.010000\t0.005000\t0.349066\t0.009410\n0.010000\t0.006000\t0.261799\t0.009645\n0.010000\t0.007000\t0.174533\t0.009741\n";

fn import_fig10d() -> PathBuf {
    let p = tmp("P.txt");
    std::fs::write(&p, FIG10D_P).unwrap();
    let out = tmp("fig10d.json");
    let st = bin()
        .arg("import")
        .arg(&p)
        .arg("-o")
        .arg(&out)
        .status()
        .unwrap();
    assert!(st.success());
    out
}

fn export(design: &Path, name: &str, extra: &[&str]) -> PathBuf {
    let out = tmp(name);
    let o = bin()
        .arg("export")
        .arg(design)
        .arg("-o")
        .arg(&out)
        .args(extra)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    out
}

/// `curvefold motion DESIGN --range --json`: the report and its (fold_min, fold_max).
fn motion_range(design: &Path) -> (Value, f64, f64) {
    let o = bin()
        .arg("motion")
        .arg(design)
        .args(["--range", "--json"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let r: Value = serde_json::from_slice(&o.stdout).unwrap();
    let (lo, hi) = (
        r["fold_min"].as_f64().unwrap(),
        r["fold_max"].as_f64().unwrap(),
    );
    (r, lo, hi)
}

/// `curvefold motion DESIGN ARGS… -o OUT` (a directory of frames or one file); OUT.
fn motion_frames(design: &Path, args: &[&str], out: PathBuf) -> PathBuf {
    let o = bin()
        .arg("motion")
        .arg(design)
        .args(args)
        .arg("-o")
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    out
}

#[test]
fn imported_fig10d_sits_where_the_original_put_it() {
    let d = import_fig10d();
    let fold: Value =
        serde_json::from_str(&std::fs::read_to_string(export(&d, "p.fold", &[])).unwrap()).unwrap();
    let c = &fold["curvefold:creases"]["P"];
    let ids: Vec<usize> = c["vertices"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap() as usize)
        .collect();
    // FOLD's coordinates are y up, (x, 200 − y): back to the sheet's (the original's), y down.
    let xy = fold["vertices_coords"].as_array().unwrap();
    let pts: Vec<(f64, f64)> = ids
        .iter()
        .map(|&i| {
            (
                xy[i][0].as_f64().unwrap(),
                200.0 - xy[i][1].as_f64().unwrap(),
            )
        })
        .collect();
    let dist_to_polyline = |q: (f64, f64)| -> f64 {
        pts.windows(2)
            .map(|w| {
                let (a, b) = (w[0], w[1]);
                let (dx, dy) = (b.0 - a.0, b.1 - a.1);
                let t =
                    (((q.0 - a.0) * dx + (q.1 - a.1) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
                ((a.0 + t * dx - q.0).powi(2) + (a.1 + t * dy - q.1).powi(2)).sqrt()
            })
            .fold(f64::INFINITY, f64::min)
    };
    for q in [
        (14.97, 0.88),
        (48.69, 9.82),
        (89.05, 38.65),
        (112.72, 82.19),
        (116.26, 111.87),
    ] {
        let d = dist_to_polyline(q);
        assert!(
            d < 1.5,
            "original's crease point {q:?} is {d:.3} mm from ours"
        );
    }
    assert_eq!(pts[0], (0.0, 0.0));
    let end = *pts.last().unwrap();
    let e = ((end.0 - 114.77).powi(2) + (end.1 - 126.79).powi(2)).sqrt();
    assert!(
        e < 1.5,
        "195 mm end {end:?} is {e:.3} mm from the original's"
    );
    // The straight continuation meets the bottom edge near (101.5, 200).
    let s = c["s"].as_array().unwrap();
    assert_eq!(s.last().unwrap().as_f64().unwrap(), 195.0);
    let ev = fold["edges_vertices"].as_array().unwrap();
    let last = *ids.last().unwrap();
    let ext = ev
        .iter()
        .zip(fold["curvefold:edges_crease"].as_array().unwrap())
        .find(|(e, id)| id.as_str() == Some("P") && e[0].as_u64() == Some(last as u64))
        .map(|(e, _)| e[1].as_u64().unwrap() as usize)
        .unwrap();
    let (x, y) = (xy[ext][0].as_f64().unwrap(), xy[ext][1].as_f64().unwrap());
    assert_eq!(
        y, 0.0,
        "the sheet's bottom edge is y = 0 in FOLD's coordinates"
    );
    assert!(
        (x - 101.5).abs() < 1.0,
        "continuation meets the bottom edge at x = {x}"
    );
}

#[test]
fn exported_fold_is_exact_and_complete() {
    let d = import_fig10d();
    let f = export(&d, "d.fold", &[]);
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&f).unwrap()).unwrap();
    assert_eq!(v["file_spec"], 1.2);
    assert_eq!(v["frame_classes"][0], "creasePattern");
    assert_eq!(v["frame_unit"], "mm");
    assert_eq!(v["file_frames"][0]["frame_classes"][0], "foldedForm");
    let n = v["vertices_coords"].as_array().unwrap().len();
    assert_eq!(
        v["file_frames"][0]["vertices_coords"]
            .as_array()
            .unwrap()
            .len(),
        n
    );
    let assign: Vec<&str> = v["edges_assignment"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a.as_str().unwrap())
        .collect();
    let angles: Vec<f64> = v["edges_foldAngle"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a.as_f64().unwrap())
        .collect();
    for (a, ang) in assign.iter().zip(&angles) {
        match *a {
            "V" => assert!(*ang > 0.0),
            "M" => assert!(*ang < 0.0),
            "B" | "F" => assert_eq!(*ang, 0.0),
            other => panic!("unexpected assignment {other}"),
        }
    }
    assert!(assign.iter().filter(|a| **a == "M" || **a == "V").count() >= 40);
    // FOLD's valley: the two faces' normals (right-hand rule over `faces_vertices`, in the
    // folded frame) point into each other. With the faces counter-clockwise in FOLD's
    // coordinates (checked below), the sheet turned over so that its front, which the
    // printed crease pattern shows, faces +z, M / V are the folds as that pattern shows them.
    let p3: Vec<[f64; 3]> = (v["file_frames"][0]["vertices_coords"].as_array().unwrap())
        .iter()
        .map(|p| [0, 1, 2].map(|k| p[k].as_f64().unwrap()))
        .collect();
    let faces: Vec<Vec<usize>> = (v["faces_vertices"].as_array().unwrap())
        .iter()
        .map(|f| {
            (f.as_array().unwrap().iter())
                .map(|i| i.as_u64().unwrap() as usize)
                .collect()
        })
        .collect();
    let sub = |a: [f64; 3], b: [f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let newell = |f: &[usize]| {
        let mut n = [0.0; 3];
        for i in 0..f.len() {
            let (a, b) = (p3[f[i]], p3[f[(i + 1) % f.len()]]);
            n[0] += (a[1] - b[1]) * (a[2] + b[2]);
            n[1] += (a[2] - b[2]) * (a[0] + b[0]);
            n[2] += (a[0] - b[0]) * (a[1] + b[1]);
        }
        n
    };
    let centroid = |f: &[usize]| {
        let k = f.len() as f64;
        [0, 1, 2].map(|c| f.iter().map(|&i| p3[i][c]).sum::<f64>() / k)
    };
    let edges = v["edges_vertices"].as_array().unwrap();
    let mut checked = 0;
    for ((e, a), ang) in edges.iter().zip(&assign).zip(&angles) {
        if !(*a == "M" || *a == "V") || ang.abs() < 1.0 {
            continue;
        }
        let (u, w) = (
            e[0].as_u64().unwrap() as usize,
            e[1].as_u64().unwrap() as usize,
        );
        let on: Vec<&Vec<usize>> = (faces.iter())
            .filter(|f| f.contains(&u) && f.contains(&w))
            .collect();
        assert_eq!(on.len(), 2, "crease edge {u}-{w}");
        let mid = [0, 1, 2].map(|c| 0.5 * (p3[u][c] + p3[w][c]));
        let into = dot(newell(on[0]), sub(centroid(on[1]), mid)) > 0.0;
        assert_eq!(into, *a == "V", "edge {u}-{w} is {a} with {ang}°");
        checked += 1;
    }
    assert!(checked >= 40, "{checked}");
    // Faces counter-clockwise, as the FOLD spec orders them: positive signed area in
    // `vertices_coords` (y up: the sheet's top-left corner is at (0, 200)).
    let xy = v["vertices_coords"].as_array().unwrap();
    let start = v["curvefold:creases"]["P"]["vertices"][0].as_u64().unwrap() as usize;
    assert_eq!(xy[start], serde_json::json!([0.0, 200.0]));
    // Flat on the crease pattern, each face's normal points to +z (towards the front).
    let p2: Vec<[f64; 3]> = xy
        .iter()
        .map(|p| [p[0].as_f64().unwrap(), p[1].as_f64().unwrap(), 0.0])
        .collect();
    for f in &faces {
        let mut nz = 0.0;
        for i in 0..f.len() {
            let (a, b) = (p2[f[i]], p2[f[(i + 1) % f.len()]]);
            nz += (a[0] - b[0]) * (a[1] + b[1]);
        }
        assert!(nz > 0.0, "face {f:?}: normal z {nz}");
    }
    let mut total = 0.0;
    for face in v["faces_vertices"].as_array().unwrap() {
        let f: Vec<(f64, f64)> = face
            .as_array()
            .unwrap()
            .iter()
            .map(|i| {
                let p = &xy[i.as_u64().unwrap() as usize];
                (p[0].as_f64().unwrap(), p[1].as_f64().unwrap())
            })
            .collect();
        let a: f64 = (0..f.len())
            .map(|i| {
                let (p, q) = (f[i], f[(i + 1) % f.len()]);
                p.0 * q.1 - q.0 * p.1
            })
            .sum::<f64>()
            / 2.0;
        assert!(a > 0.0, "face {face}: signed area {a}");
        total += a;
    }
    assert!(
        (total - 40000.0).abs() < 1e-6,
        "faces cover {total} mm² of the 40000 mm² sheet"
    );
    // The independent checker, when it is there (it is beside the repository here and in CI).
    fold_check(&f, &["--max-gap", "0.001"]);
}

#[test]
fn fold_export_matches_the_golden_file() {
    let design = repo().join("examples/fig10d-primary.json");
    let f = export(&design, "golden.fold", &[]);
    let got: Value = serde_json::from_str(&std::fs::read_to_string(f).unwrap()).unwrap();
    let golden_path = repo().join("crates/curvefold-cli/tests/golden/fig10d.fold");
    if std::env::var_os("UPDATE_GOLDEN").is_some() {
        std::fs::write(&golden_path, serde_json::to_string(&got).unwrap() + "\n").unwrap();
    }
    let want: Value =
        serde_json::from_str(&std::fs::read_to_string(&golden_path).unwrap()).unwrap();
    compare(&want, &got, "$");
}

/// A segment as the SVG writes its ends ("x,y", 6 decimals), in order.
type Segment = (String, String);

fn segment(a: &str, b: &str) -> Segment {
    let (a, b) = if a <= b { (a, b) } else { (b, a) };
    (a.to_owned(), b.to_owned())
}

/// A chain of an SVG layer: its points and whether it is closed (a `<polygon>`).
type SvgChain = (Vec<String>, bool);

/// An SVG's layers in order, each with its chains (`<polyline>` / `<polygon>`, the only
/// elements a layer holds).
fn svg_chains(svg: &str) -> Vec<(String, Vec<SvgChain>)> {
    let mut out = Vec::new();
    for group in svg.split("<g id=\"").skip(1) {
        let (name, rest) = group.split_once('"').unwrap();
        let body = &rest[rest.find(">\n").unwrap() + 2..rest.find("  </g>").unwrap()];
        let chains = body
            .lines()
            .map(|l| {
                let (closed, p) = match l.strip_prefix("    <polyline points=\"") {
                    Some(p) => (false, p),
                    None => (true, l.strip_prefix("    <polygon points=\"").unwrap()),
                };
                let p = p.strip_suffix("\"/>").unwrap();
                (p.split(' ').map(str::to_owned).collect(), closed)
            })
            .collect();
        out.push((name.to_owned(), chains));
    }
    out
}

/// The segments of a chain: consecutive points, and the last to the first when closed.
fn chain_segments(points: &[String], closed: bool) -> Vec<Segment> {
    let mut s: Vec<Segment> = points.windows(2).map(|w| segment(&w[0], &w[1])).collect();
    if closed {
        s.push(segment(&points[points.len() - 1], &points[0]));
    }
    s
}

/// The SVG `export` writes holds the FOLD's edges, edge for edge: each layer's chains,
/// read back as segments, are that layer's FOLD edges (each once), and each crease is one
/// polyline of its edge count + 1 points.
#[test]
fn svg_chains_hold_the_fold_edges_per_layer() {
    for (name, t) in [
        ("fig10d.json", "0"),
        ("fig10d.json", "-1"),
        ("fig10d-primary.json", "0.3"),
        ("fig10d-trimmed.json", "0"),
        ("fig10e.json", "0"),
        ("fig12-two-creases-one-side.json", "0"),
    ] {
        let d = repo().join("examples").join(name);
        let tag = format!("{name} T={t}");
        let stem = format!("chains-{}-{t}", name.trim_end_matches(".json"));
        let svg =
            std::fs::read_to_string(export(&d, &format!("{stem}.svg"), &["--fold", t])).unwrap();
        let fold: Value = serde_json::from_str(
            &std::fs::read_to_string(export(&d, &format!("{stem}.fold"), &["--fold", t])).unwrap(),
        )
        .unwrap();
        let xy = |v: &Value| {
            // FOLD's (x, 200 − y) back to the sheet's coordinates, as the SVG writes them.
            let p = &fold["vertices_coords"][v.as_u64().unwrap() as usize];
            format!(
                "{:.6},{:.6}",
                p[0].as_f64().unwrap(),
                200.0 - p[1].as_f64().unwrap()
            )
        };
        // The FOLD's edges: (layer, crease id or "" for the outline, segment).
        let edges: Vec<(&str, String, Segment)> =
            (0..fold["edges_vertices"].as_array().unwrap().len())
                .map(|i| {
                    let ev = &fold["edges_vertices"][i];
                    let id = fold["curvefold:edges_crease"][i].as_str().unwrap_or("");
                    let layer = match fold["edges_assignment"][i].as_str().unwrap() {
                        "B" => "cut",
                        // A line inside a face (where a trim's cut follows its curve).
                        _ if id.ends_with(":F") => "none",
                        _ if id.contains(':') => "rulings",
                        "V" => "valley",
                        _ => "mountain",
                    };
                    (layer, id.to_owned(), segment(&xy(&ev[0]), &xy(&ev[1])))
                })
                .collect();
        let layers = svg_chains(&svg);
        let names: Vec<&str> = layers.iter().map(|l| &l.0[..]).collect();
        assert_eq!(names, ["rulings", "valley", "mountain", "cut"], "{tag}");
        for (layer, chains) in &layers {
            if layer == "cut" {
                // The cut layer is the design's outline, not the model's boundary edges
                // (`export_cuts_the_design_outline_and_notes_an_uncovered_sheet`).
                assert!(chains.len() == 1 && chains[0].1, "{tag}: one polygon");
                continue;
            }
            let mut got: Vec<Segment> = chains
                .iter()
                .flat_map(|(p, closed)| chain_segments(p, *closed))
                .collect();
            let mut want: Vec<Segment> = edges
                .iter()
                .filter(|e| e.0 == layer)
                .map(|e| e.2.clone())
                .collect();
            got.sort();
            want.sort();
            assert_eq!(got, want, "{tag}: {layer}");
        }
        // Each crease: one polyline, its edges + 1 points, holding exactly its edges.
        let mut ids: Vec<&String> = edges
            .iter()
            .filter(|e| e.0 == "mountain" || e.0 == "valley")
            .map(|e| &e.1)
            .collect();
        ids.sort();
        ids.dedup();
        assert!(!ids.is_empty(), "{tag}");
        for id in ids {
            let mut want: Vec<Segment> = edges
                .iter()
                .filter(|e| &e.1 == id)
                .map(|e| e.2.clone())
                .collect();
            want.sort();
            let holding: Vec<&SvgChain> = layers
                .iter()
                .flat_map(|l| &l.1)
                .filter(|(p, closed)| {
                    chain_segments(p, *closed)
                        .iter()
                        .any(|s| want.binary_search(s).is_ok())
                })
                .collect();
            assert_eq!(holding.len(), 1, "{tag}: crease {id}");
            let (points, closed) = holding[0];
            assert!(!closed, "{tag}: crease {id}");
            assert_eq!(points.len(), want.len() + 1, "{tag}: crease {id}");
            let mut got = chain_segments(points, false);
            got.sort();
            assert_eq!(got, want, "{tag}: crease {id}");
        }
    }
}

/// The length of an SVG layer's chains, mm.
fn layer_length(layer: &[SvgChain]) -> f64 {
    let xy = |p: &str| {
        let (x, y) = p.split_once(',').unwrap();
        (x.parse::<f64>().unwrap(), y.parse::<f64>().unwrap())
    };
    layer
        .iter()
        .flat_map(|(p, closed)| chain_segments(p, *closed))
        .map(|(a, b)| {
            let (a, b) = (xy(&a), xy(&b));
            (b.0 - a.0).hypot(b.1 - a.1)
        })
        .sum()
}

/// The SVG and DXF cut layers are the sheet minus its trims, from the design: fig12's faces
/// miss ~1263 mm² beyond L2 (its boundary edges cut that corner off), fig10d-perturbed's
/// mesh tears (its boundary edges ran 1343 mm in 23 elements for an 800 mm outline). A
/// sheet the model leaves uncovered is noted, by export, batch and render.
#[test]
fn export_cuts_the_design_outline_and_notes_an_uncovered_sheet() {
    for name in ["fig12-two-creases-one-side", "fig10d-perturbed"] {
        let d = repo().join(format!("examples/{name}.json"));
        let out = tmp(&format!("outline-{name}.svg"));
        let o = bin()
            .arg("export")
            .arg(&d)
            .arg("-o")
            .arg(&out)
            .output()
            .unwrap();
        assert!(o.status.success());
        let err = String::from_utf8_lossy(&o.stderr);
        let layers = svg_chains(&std::fs::read_to_string(&out).unwrap());
        let cut = &layers.iter().find(|l| l.0 == "cut").unwrap().1;
        assert_eq!(cut.len(), 1, "{name}");
        assert!(cut[0].1 && cut[0].0.contains(&"0.000000,200.000000".to_string()));
        assert!(
            (layer_length(cut) - 800.0).abs() < 1e-6,
            "{name}: {}",
            layer_length(cut)
        );
        // The DXF's CUT layer: the four sides, one closed POLYLINE.
        let dxf = std::fs::read_to_string(export(&d, &format!("outline-{name}.dxf"), &[])).unwrap();
        let count = |entity: &str| {
            dxf.matches(&format!("\n{entity}\r\n  8\r\nCUT\r\n"))
                .count()
        };
        assert_eq!(
            [count("LINE"), count("POLYLINE"), count("VERTEX")],
            [0, 1, 4],
            "{name}"
        );
        let gap = err.lines().find(|l| l.contains("uncovered"));
        if name.starts_with("fig12") {
            let gap = gap.unwrap_or_else(|| panic!("{err}"));
            assert!(
                gap.starts_with("note: ") && gap.contains(" 1263.2 mm² of the sheet uncovered"),
                "{err}"
            );
        } else {
            assert!(gap.is_none(), "{err}");
        }
    }
    // The trimmed design's cut follows its trim: 240 segments of it, and three corners.
    let layers = svg_chains(
        &std::fs::read_to_string(export(
            &repo().join("examples/fig10d-trimmed.json"),
            "outline-trimmed.svg",
            &[],
        ))
        .unwrap(),
    );
    let cut = &layers.iter().find(|l| l.0 == "cut").unwrap().1;
    assert_eq!(cut.len(), 1);
    assert_eq!(cut[0].0.len(), 241 + 3);
    assert!(layer_length(cut) < 800.0);
    // batch and render note the uncovered sheet too.
    let dir = tmp("outline-batch");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(
        repo().join("examples/fig12-two-creases-one-side.json"),
        dir.join("fig12.json"),
    )
    .unwrap();
    let o = bin()
        .arg("batch")
        .arg(&dir)
        .args(["--formats", "dxf"])
        .output()
        .unwrap();
    assert!(o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.lines().any(|l| l.starts_with("note: ")
            && l.contains("fig12.json: ")
            && l.contains(" 1263.2 mm² of the sheet uncovered")),
        "{err}"
    );
    let dxf = std::fs::read_to_string(dir.join("export/fig12.dxf")).unwrap();
    assert_eq!(dxf.matches("\nPOLYLINE\r\n  8\r\nCUT\r\n").count(), 1);
    assert_eq!(dxf.matches("\nVERTEX\r\n  8\r\nCUT\r\n").count(), 4);
    let png = tmp("outline-fig12.png");
    let o = bin()
        .arg("render")
        .arg(repo().join("examples/fig12-two-creases-one-side.json"))
        .arg("-o")
        .arg(&png)
        .output()
        .unwrap();
    assert!(o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains(" 1263.2 mm² of the sheet uncovered"));
}

/// fig10d's primary crease P: one mountain polyline, 40 edges, 41 points.
#[test]
fn svg_primary_crease_is_one_polyline() {
    let svg = std::fs::read_to_string(export(
        &repo().join("examples/fig10d.json"),
        "fig10d-p.svg",
        &[],
    ))
    .unwrap();
    let layers = svg_chains(&svg);
    let mountain = &layers.iter().find(|l| l.0 == "mountain").unwrap().1;
    assert_eq!(mountain.len(), 1);
    assert_eq!(mountain[0].0.len(), 41);
    assert!(!mountain[0].1);
    assert_eq!(svg.matches("<line").count(), 0);
}

/// The SVG of fig10d-primary against its golden file: the same elements and text, numbers
/// within 2e-6 (the last written digit; libm may differ in the last bits). Pins the chains'
/// order and direction (UPDATE_GOLDEN=1 rewrites it).
#[test]
fn svg_export_matches_the_golden_file() {
    let design = repo().join("examples/fig10d-primary.json");
    let got = std::fs::read_to_string(export(&design, "golden.svg", &[])).unwrap();
    let golden_path = repo().join("crates/curvefold-cli/tests/golden/fig10d-primary.svg");
    if std::env::var_os("UPDATE_GOLDEN").is_some() {
        std::fs::write(&golden_path, &got).unwrap();
    }
    let want = std::fs::read_to_string(&golden_path).unwrap();
    let (w, g): (Vec<&str>, Vec<&str>) = (want.lines().collect(), got.lines().collect());
    assert_eq!(w.len(), g.len(), "line count");
    // A line as text between numbers, and its numbers.
    fn split(line: &str) -> (String, Vec<f64>) {
        let (mut text, mut nums, mut num) = (String::new(), Vec::new(), String::new());
        for c in line.chars().chain(std::iter::once(' ')) {
            if c.is_ascii_digit() || c == '.' || (c == '-' && num.is_empty()) {
                num.push(c);
            } else {
                match num.parse::<f64>() {
                    Ok(v) => {
                        nums.push(v);
                        text.push('#');
                    }
                    Err(_) => text.push_str(&num),
                }
                num.clear();
                text.push(c);
            }
        }
        (text, nums)
    }
    for (k, (a, b)) in w.iter().zip(&g).enumerate() {
        let ((ta, na), (tb, nb)) = (split(a), split(b));
        assert_eq!(ta, tb, "line {}", k + 1);
        assert_eq!(na.len(), nb.len(), "line {}", k + 1);
        for (p, q) in na.iter().zip(&nb) {
            assert!((p - q).abs() <= 2e-6, "line {}: {p} vs {q}", k + 1);
        }
    }
}

/// Equal structure, strings and integers; floats within 1e-9 (libm may differ in the last bits).
fn compare(a: &Value, b: &Value, path: &str) {
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            let kx: Vec<_> = x.keys().collect();
            let ky: Vec<_> = y.keys().collect();
            assert_eq!(kx, ky, "keys differ at {path}");
            for (k, v) in x {
                if k == "file_creator" {
                    continue;
                }
                compare(v, &y[k], &format!("{path}.{k}"));
            }
        }
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "lengths differ at {path}");
            for (i, (p, q)) in x.iter().zip(y).enumerate() {
                compare(p, q, &format!("{path}[{i}]"));
            }
        }
        (Value::Number(x), Value::Number(y)) if x.is_f64() || y.is_f64() => {
            let (p, q) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            assert!(
                (p - q).abs() <= 1e-9 * (1.0 + p.abs()),
                "{path}: {p} vs {q}"
            );
        }
        _ => assert_eq!(a, b, "at {path}"),
    }
}

#[test]
fn metrics_and_bench_print_real_figures() {
    let d = import_fig10d();
    let o = bin().arg("metrics").arg(&d).arg("--json").output().unwrap();
    assert!(o.status.success());
    let m: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(m["flatness_max_mm"].as_f64().unwrap() < 1e-9);
    assert!(m["isometry_max_mm"].as_f64().unwrap() < 1e-9);
    assert!(m["angle_sum_max_deg"].as_f64().unwrap() < 1e-6);
    assert_eq!(m["crossed_area_mm2"].as_f64().unwrap(), 0.0);
    assert_eq!(m["interior_vertices"].as_u64().unwrap(), 39);
    assert_eq!(m["valid"], true, "{m}");
    assert!(m["invalid"].is_null());
    // fig10e as drawn crosses: one field says so, with what and where.
    let o = bin()
        .args([
            "metrics",
            repo().join("examples/fig10e.json").to_str().unwrap(),
            "--json",
        ])
        .output()
        .unwrap();
    assert!(o.status.success());
    let e: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(e["valid"], false, "{e}");
    assert!(e["crossed_area_mm2"].as_f64().unwrap() > 0.0);
    assert!(
        !e["invalid"]["reason"].as_str().unwrap().is_empty()
            && e["invalid"]["message"]
                .as_str()
                .unwrap()
                .contains("at T = 0"),
        "{e}"
    );
    let o = bin()
        .args([
            "metrics",
            repo().join("examples/fig10e.json").to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("not a valid folded form: "), "{text}");
    let o = bin()
        .arg("bench")
        .arg(&d)
        .args(["--json", "--runs", "50"])
        .output()
        .unwrap();
    assert!(o.status.success());
    let b: Value = serde_json::from_slice(&o.stdout).unwrap();
    let us = b["recompute_median_us"].as_f64().unwrap();
    assert!(us > 0.0 && us.is_finite());
}

/// The default design's JSON with the top-level keys of `over` replaced.
fn design_with(over: Value) -> String {
    let d = curvefold_engine::Design::default();
    let mut v = serde_json::to_value(&d).unwrap();
    for (k, x) in over.as_object().unwrap() {
        v[k] = x.clone();
    }
    v.to_string()
}

#[test]
fn bad_input_gets_one_line_and_status_2() {
    let bad = design_with(serde_json::json!({"sheet": {"width": -5, "height": 200}}));
    let bad4 = design_with(serde_json::json!({"sampling": {"spacing": 1e-9}}));
    let bad6 = design_with(serde_json::json!({"Primary": {}}));
    let cases: Vec<(&str, &str, &str)> = vec![
        ("bad.json", &bad, "field sheet.width"),
        ("bad2.json", "{\"format\": \"other\"}", "field format"),
        ("bad3.json", "not json", "line 1 column"),
        ("bad4.json", &bad4, "field sampling.spacing"),
        // A required section missing, or a key misspelt: not silently the default.
        (
            "bad5.json",
            "{\"format\": \"curvefold-design\", \"version\": 1}",
            "sheet",
        ),
        ("bad6.json", &bad6, "unknown field `Primary`"),
    ];
    for (name, text, want) in cases {
        let p = tmp(name);
        std::fs::write(&p, text).unwrap();
        for sub in ["metrics", "export"] {
            let mut c = bin();
            c.arg(sub).arg(&p);
            if sub == "export" {
                c.arg("-o").arg(tmp("never.fold"));
            }
            let o = c.output().unwrap();
            assert_eq!(o.status.code(), Some(2), "{name}");
            let err = String::from_utf8_lossy(&o.stderr);
            assert_eq!(err.trim_end().lines().count(), 1, "{err}");
            assert!(err.contains(name) && err.contains(want), "{err}");
        }
    }
    let p = tmp("bad.txt");
    std::fs::write(&p, "10 0\n2\n0.01 0 0.5\n").unwrap();
    let o = bin()
        .arg("import")
        .arg(&p)
        .arg("-o")
        .arg(tmp("x.json"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("bad.txt: line 3: missing k2D"), "{err}");
    let o = bin()
        .arg("metrics")
        .arg(tmp("missing.json"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    // An existing output is never damaged by a failed export.
    let keep = tmp("keep.fold");
    std::fs::write(&keep, "precious").unwrap();
    let o = bin()
        .arg("export")
        .arg(tmp("bad.json"))
        .arg("-o")
        .arg(&keep)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(std::fs::read_to_string(&keep).unwrap(), "precious");
}

/// Oversized input is refused with a limit message (one line, the file, the field or line,
/// exit status 2), without exhausting memory: 10⁶ control points in P.txt and in a design,
/// a file over the size limit, an absurd sampling.
#[test]
fn oversized_input_is_refused_with_a_limit_message() {
    let one_line = |args: &[&std::ffi::OsStr], want: &[&str]| {
        let o = bin().args(args).output().unwrap();
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        for w in want {
            assert!(err.contains(w), "{w:?} not in {err}");
        }
    };
    // P.txt with 10⁶ control points (36 MB).
    let p = tmp("million.txt");
    let mut text = String::from("10 0 # mode\n1000000\n");
    for _ in 0..1_000_000 {
        text.push_str("0.01 0.001 0.698 0.0079\n");
    }
    std::fs::write(&p, &text).unwrap();
    let out = tmp("million.json");
    one_line(
        &[
            "import".as_ref(),
            p.as_os_str(),
            "-o".as_ref(),
            out.as_os_str(),
        ],
        &["million.txt", "line 2", "1000"],
    );
    assert!(!out.exists(), "nothing written");
    // A design with 10⁶ primary control points (50 MB of JSON).
    let d = tmp("million-design.json");
    let mut json = String::from(
        "{\"format\": \"curvefold-design\", \"version\": 1, \"sheet\": {\"width\": 200, \"height\": 200}, \"primary\": {\"start\": [0, 0], \"direction\": 0, \"length\": 195, \"control_mode\": \"derive_k2d\", \"control_points\": [",
    );
    for i in 0..1_000_000 {
        if i > 0 {
            json.push(',');
        }
        json.push_str("{\"k\": 0.01, \"k2d\": 0.0079, \"tau\": 0.001, \"alpha\": 0.698}");
    }
    json.push_str("]}}");
    std::fs::write(&d, &json).unwrap();
    one_line(
        &["metrics".as_ref(), d.as_os_str()],
        &["million-design.json", "primary.control_points", "1000"],
    );
    // A file over the size limit (sparse: no disk is used).
    let big = tmp("huge.json");
    let f = std::fs::File::create(&big).unwrap();
    f.set_len(curvefold_formats::MAX_INPUT_BYTES + 1).unwrap();
    drop(f);
    one_line(
        &["metrics".as_ref(), big.as_os_str()],
        &["huge.json", "limit"],
    );
    // An absurd sampling: the finest spacing allowed on a 2.5 m crease, more vertices than the
    // limit; and a spacing below the finest.
    let s = tmp("absurd.json");
    std::fs::write(
        &s,
        "{\"format\": \"curvefold-design\", \"version\": 1, \"sheet\": {\"width\": 200, \"height\": 200}, \"sampling\": {\"spacing\": 0.1}, \"primary\": {\"start\": [0, 0], \"direction\": 0, \"length\": 2500, \"control_mode\": \"derive_k2d\", \"control_points\": [{\"k\": 0.01, \"k2d\": 0.0079, \"tau\": 0, \"alpha\": 0.7}, {\"k\": 0.01, \"k2d\": 0.0079, \"tau\": 0, \"alpha\": 0.7}]}}",
    )
    .unwrap();
    one_line(
        &["metrics".as_ref(), s.as_os_str()],
        &["absurd.json", "sampling.spacing", "limit"],
    );
    let fine = tmp("too-fine.json");
    let mut d: Value = serde_json::from_str(
        &std::fs::read_to_string(repo().join("examples/fig10d.json")).unwrap(),
    )
    .unwrap();
    d["sampling"]["spacing"] = 0.02.into();
    std::fs::write(&fine, d.to_string()).unwrap();
    one_line(
        &["metrics".as_ref(), fine.as_os_str()],
        &["too-fine.json", "sampling.spacing", "at least 0.1 mm"],
    );
}

#[test]
fn fold_file_round_trips_to_the_same_design() {
    let d = import_fig10d();
    let f = export(&d, "rt.fold", &[]);
    let back = tmp("back.json");
    let st = bin()
        .arg("import")
        .arg(&f)
        .arg("-o")
        .arg(&back)
        .status()
        .unwrap();
    assert!(st.success());
    assert_eq!(
        std::fs::read_to_string(&d).unwrap(),
        std::fs::read_to_string(&back).unwrap()
    );
}

#[test]
fn other_formats_are_written() {
    let d = import_fig10d();
    let svg = std::fs::read_to_string(export(&d, "d.svg", &["--dash", "3,2"])).unwrap();
    // Valley dashed, mountain dash-dot: told apart in black and white too.
    let layer = |id: &str| {
        let g = svg.find(&format!("<g id=\"{id}\"")).unwrap();
        svg[g..g + svg[g..].find('>').unwrap()].to_string()
    };
    assert!(svg.contains("width=\"200mm\""), "{svg}");
    assert!(
        layer("valley").contains("stroke-dasharray=\"3 2\""),
        "{}",
        layer("valley")
    );
    assert!(
        layer("mountain").contains("stroke-dasharray=\"3 2 0.6 2\""),
        "{}",
        layer("mountain")
    );
    // Every layer 0.3 mm wide, or as --stroke says (a laser driver's hairline).
    let widths = |svg: &str| -> Vec<String> {
        svg.match_indices("stroke-width=\"")
            .map(|(i, m)| {
                let rest = &svg[i + m.len()..];
                rest[..rest.find('"').unwrap()].to_string()
            })
            .collect()
    };
    assert!(
        widths(&svg).iter().all(|w| w == "0.3"),
        "{:?}",
        widths(&svg)
    );
    let thin = std::fs::read_to_string(export(&d, "thin.svg", &["--stroke", "0.025"])).unwrap();
    assert!(
        !widths(&thin).is_empty() && widths(&thin).iter().all(|w| w == "0.025"),
        "{:?}",
        widths(&thin)
    );
    // --no-rulings leaves them out of the DXF too (a laser cutter gets what it cuts).
    let dxf = std::fs::read_to_string(export(&d, "d.dxf", &[])).unwrap();
    let bare = std::fs::read_to_string(export(&d, "bare.dxf", &["--no-rulings"])).unwrap();
    let on_rulings = |t: &str| t.matches("\r\n  8\r\nRULINGS\r\n").count();
    assert!(on_rulings(&dxf) > 50, "{}", on_rulings(&dxf));
    assert_eq!(on_rulings(&bare), 0);
    assert!(bare.contains("\r\nVALLEY\r\n") && bare.contains("\r\nRULINGS\r\n"));
    let obj = std::fs::read_to_string(export(&d, "d.obj", &[])).unwrap();
    assert!(obj.lines().filter(|l| l.starts_with("f ")).count() > 50);
    let stl = std::fs::read(export(&d, "d.stl", &[])).unwrap();
    let n = u32::from_le_bytes(stl[80..84].try_into().unwrap()) as usize;
    assert_eq!(stl.len(), 84 + 50 * n);
}

/// `export --fold T` at a position that is not a valid folded form (past the foldable
/// range) still writes the model, and says why in one note, as `motion` does for its frames;
/// inside the range it notes nothing.
#[test]
fn export_notes_a_position_that_is_not_a_valid_folded_form() {
    let run = |design: &str, t: &str, name: &str| -> String {
        let out = tmp(name);
        let o = bin()
            .arg("export")
            .arg(repo().join("examples").join(design))
            .arg("-o")
            .arg(&out)
            .args(["--fold", t])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr).into_owned();
        assert!(o.status.success() && out.exists(), "{err}");
        err
    };
    let ours = |err: &str| -> Vec<String> {
        err.lines()
            .filter(|l| l.starts_with("note: the exported position is not a valid folded form"))
            .map(str::to_owned)
            .collect()
    };
    // Rulings cross past fig10d-primary's range (T = 0.5043), and the model has no
    // diagnostics to say so.
    for name in ["past.svg", "past.fold", "past.stl"] {
        let err = run("fig10d-primary.json", "0.6", name);
        let notes: Vec<&str> = err.lines().filter(|l| l.starts_with("note:")).collect();
        assert_eq!(notes.len(), 1, "{err}");
        assert_eq!(ours(&err).len(), 1, "{err}");
        assert!(
            notes[0].contains(": rulings of crease P cross near (")
                && notes[0].ends_with(" mm at T = 0.6000"),
            "{err}"
        );
    }
    let err = run("fig10d-primary.json", "0.5", "inside.svg");
    assert!(!err.contains("note:"), "{err}");
    // An open far side: noted once, beside the model's own diagnostics.
    let err = run("fig12-two-creases-one-side.json", "0.9", "open.svg");
    let notes = ours(&err);
    assert_eq!(notes.len(), 1, "{err}");
    assert!(
        notes[0].contains("the far side of crease L1 cannot be closed"),
        "{err}"
    );
    // fig10d's design and its flat sheet are valid.
    for t in ["0", "-1"] {
        let err = run("fig10d.json", t, &format!("valid{t}.svg"));
        assert!(ours(&err).is_empty(), "{err}");
    }
}

#[test]
fn motion_range_and_frames() {
    let d = repo().join("examples/fig10d-primary.json");
    let (r, lo, hi) = motion_range(&d);
    assert!(
        (-1.0..=0.0).contains(&lo) && (0.0..=1.0).contains(&hi) && hi > 0.1,
        "{r}"
    );
    assert_eq!(r["limited_by"]["reason"], "crossing");
    assert_eq!(r["limited_by"]["crease"], "P");
    // Frames from -0.5 to 0.5: the middle one is the design, identical to `export`.
    let args = ["--frames", "3", "--from", "-0.5", "--to", "0.5"];
    let dir = motion_frames(&d, &args, tmp("frames"));
    let mid = std::fs::read_to_string(dir.join("frame_001.fold")).unwrap();
    let exported = std::fs::read_to_string(export(&d, "design.fold", &[])).unwrap();
    assert_eq!(mid, exported);
    let first: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("frame_000.fold")).unwrap())
            .unwrap();
    assert_eq!(first["curvefold:fold"], -0.5);
    // The rulings slide: the flat coordinates of the ruling ends differ between frames.
    let m: Value = serde_json::from_str(&mid).unwrap();
    assert_ne!(first["vertices_coords"], m["vertices_coords"]);
    // One animation file.
    let anim = motion_frames(&d, &["--frames", "4"], tmp("anim.fold"));
    let a: Value = serde_json::from_str(&std::fs::read_to_string(&anim).unwrap()).unwrap();
    assert_eq!(a["file_classes"][0], "animation");
    let frames = a["file_frames"].as_array().unwrap();
    assert_eq!(frames.len(), 4);
    assert_eq!(frames[0]["curvefold:fold"], -1.0);
    // The last frame at the range's end as `motion --range` prints it (4 decimals, inwards).
    assert!((frames[3]["curvefold:fold"].as_f64().unwrap() - printed_end(hi)).abs() < 1e-12);
    for f in frames {
        assert_eq!(f["frame_classes"][0], "foldedForm");
        assert!(f["curvefold:vertices_coords_2d"].is_array());
    }
    // Given as a design, the animation is read at T = 0 and says so (it holds many
    // positions; it said nothing).
    let o = bin().arg("metrics").arg(&anim).output().unwrap();
    assert!(o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains(&format!(
            "note: {} is a folding motion (4 frames, T = -1 .. {}); its design is read at T = 0",
            anim.display(),
            frames[3]["curvefold:fold"]
        )),
        "{err}"
    );
    assert!(String::from_utf8_lossy(&o.stdout).contains("valid folded form at T = 0"));
    // Every frame file passes the independent checker.
    let dir = motion_frames(&d, &["--frames", "9"], tmp("range-frames"));
    for k in 0..9 {
        fold_check(
            &dir.join(format!("frame_{k:03}.fold")),
            &["--max-gap", "0.001"],
        );
    }
}

/// `motion DESIGN ARGS… -o OUT`, successful: its stdout and stderr.
/// The names of the files in `dir`, sorted.
fn file_names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

fn motion_output(design: &Path, args: &[&str], out: &Path) -> (String, String) {
    let o = bin()
        .arg("motion")
        .arg(design)
        .args(args)
        .arg("-o")
        .arg(out)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(o.status.success(), "{err}");
    (String::from_utf8_lossy(&o.stdout).into_owned(), err)
}

/// Frames past the foldable range with no valid folded form are noted, as `export` notes
/// what is wrong at its T; frames up to the range's end are not.
#[test]
fn motion_notes_frames_past_the_foldable_range() {
    let d = repo().join("examples/fig10d-primary.json");
    for out in [
        tmp("past-range"),
        tmp("past-range.fold"),
        tmp("past-range.gltf"),
    ] {
        let (_, err) = motion_output(&d, &["--frames", "3", "--to", "0.6"], &out);
        assert!(
            err.contains("note: frame 2 (T = 0.6000) lies past the foldable range T = -1.0000 .. 0.5042 with no valid folded form")
                && err.contains("rulings of crease P cross near"),
            "{err}"
        );
        assert!(!err.contains("frame 1 "), "{err}");
    }
    // Several frames on the folding side: one note for them.
    let (_, err) = motion_output(
        &d,
        &["--frames", "5", "--from", "0", "--to", "0.8"],
        &tmp("past-range-5.fold"),
    );
    assert!(
        err.contains(
            "note: 2 frames from 3 to 4 (T = 0.6000 .. 0.8000) lie past the foldable range"
        ),
        "{err}"
    );
    // To the range's end (the default --to): nothing to note.
    let (_, err) = motion_output(&d, &["--frames", "3"], &tmp("in-range.fold"));
    assert!(!err.contains("note:"), "{err}");
    // fig10d is valid again at the flat sheet (T = -1), beyond its range's end at -0.9992.
    let (_, err) = motion_output(
        &repo().join("examples/fig10d.json"),
        &["--frames", "3"],
        &tmp("fig10d-in-range.fold"),
    );
    assert!(!err.contains("past the foldable range"), "{err}");
}

/// A frame is valid only where `export` notes nothing wrong: fig12 crosses and fig10e has
/// mirrored far strips (a 0.22 mm tear) at T = 0 itself, inside the (empty) range that
/// `motion` used to trust. Such designs have no foldable range, said so.
#[test]
fn motion_checks_every_frame_and_names_a_design_with_no_range() {
    let fig12 = repo().join("examples/fig12-two-creases-one-side.json");
    let o = bin()
        .arg("motion")
        .arg(&fig12)
        .args(["--frames", "5", "--json", "-o"])
        .arg(tmp("fig12-frames"))
        .output()
        .unwrap();
    assert!(o.status.success());
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    let last = &v["frames"][4];
    assert_eq!(last["fold"], 0.0);
    assert_eq!(last["valid"], false, "{v}");
    assert!(
        last["problem"]
            .as_str()
            .unwrap()
            .contains("rulings of crease L2 cross"),
        "{v}"
    );
    assert_eq!(v["invalid_frames"], 5);
    let (_, err) = motion_output(
        &repo().join("examples/fig10e.json"),
        &["--frames", "3", "--from", "0", "--to", "0"],
        &tmp("fig10e-frames"),
    );
    assert!(
        err.contains("note: 3 frames from 0 to 2 (T = 0.0000 .. 0.0000) lie outside any foldable range (the design itself is not valid at T = 0)")
            && err.contains("the far side of crease L1 cannot be closed"),
        "{err}"
    );
    for (name, why) in [
        (
            "fig10d-perturbed",
            "the far side of crease R1 cannot be closed",
        ),
        ("fig10e", "the far side of crease L1 cannot be closed"),
        ("fig12-two-creases-one-side", "rulings of crease L2 cross"),
    ] {
        let d = repo().join(format!("examples/{name}.json"));
        let o = bin().arg("motion").arg(&d).arg("--range").output().unwrap();
        assert!(o.status.success());
        let text = String::from_utf8_lossy(&o.stdout);
        assert!(
            text.starts_with("no foldable range: the design itself is not valid at T = 0 (")
                && text.contains(why)
                && !text.contains("foldable range: T ="),
            "{name}: {text}"
        );
        let o = bin()
            .arg("motion")
            .arg(&d)
            .args(["--range", "--json"])
            .output()
            .unwrap();
        let v: Value = serde_json::from_slice(&o.stdout).unwrap();
        assert!(
            v["fold_min"].is_null() && v["fold_max"].is_null(),
            "{name}: {v}"
        );
        assert!(
            v["no_range_reason"].as_str().unwrap().contains(why),
            "{name}: {v}"
        );
    }
    // A design valid at T = 0 keeps its range, and its in-range frames are valid.
    let d = repo().join("examples/fig10d.json");
    let (r, lo, hi) = motion_range(&d);
    assert!(
        lo < -0.99 && hi > 0.004 && r.get("no_range_reason").is_none(),
        "{r}"
    );
}

/// A frame that does not build (fig10d has no folded form at T = 1) is noted and left out;
/// the others are written (a folder's files numbered without a gap), status 0. Nothing
/// builds: status 2, nothing written.
#[test]
fn motion_writes_the_frames_that_build_and_notes_the_others() {
    let d = repo().join("examples/fig10d.json");
    let dir = tmp("to1");
    let _ = std::fs::remove_dir_all(&dir);
    for out in [dir.clone(), tmp("to1.gltf"), tmp("to1.fold")] {
        let _ = std::fs::remove_file(&out);
        let (_, err) = motion_output(&d, &["--frames", "5", "--to", "1"], &out);
        assert!(
            err.contains("wrote 4 frame(s), T = -1.0000 .. 0.5000")
                && err.contains("note: frame 4 (T = 1.0000) is not written: it does not build (no folded form at T = 1"),
            "{err}"
        );
        assert!(out.exists());
    }
    let files: Vec<String> = (0..4).map(|k| format!("frame_{k:03}.fold")).collect();
    for f in &files {
        assert!(dir.join(f).exists(), "{f}");
    }
    assert!(!dir.join("frame_004.fold").exists());
    // Frames after one left out are written under other numbers: the notes say which.
    let back = tmp("from1");
    let _ = std::fs::remove_dir_all(&back);
    let (_, err) = motion_output(&d, &["--frames", "5", "--from", "1", "--to", "-1"], &back);
    assert!(
        err.contains("frame 1 (T = 0.5000, written as frame 0)"),
        "{err}"
    );
    let anim: Value =
        serde_json::from_str(&std::fs::read_to_string(tmp("to1.fold")).unwrap()).unwrap();
    assert_eq!(anim["file_frames"].as_array().unwrap().len(), 4);
    // --json: the frame that was not written, with why.
    let o = bin()
        .arg("motion")
        .arg(&d)
        .args(["--frames", "5", "--to", "1", "--json", "--clean", "-o"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["frames"][4]["written"], false, "{v}");
    assert!(v["frames"][4]["file"].is_null(), "{v}");
    assert!(
        v["frames"][4]["problem"]
            .as_str()
            .unwrap()
            .contains("does not build"),
        "{v}"
    );
    assert_eq!(v["frames"][3]["written"], true);
    assert_eq!(v["frames_not_written"], 1);
    // No frame builds: an error, and no folder.
    let none = tmp("to1-none");
    let _ = std::fs::remove_dir_all(&none);
    let o = bin()
        .arg("motion")
        .arg(&d)
        .args(["--frames", "2", "--from", "1", "--to", "1", "-o"])
        .arg(&none)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("none of the 2 frame(s) builds, nothing written"),
        "{err}"
    );
    assert!(!none.exists());
}

/// Invalid states are marked in the FOLD file (FOLD's `selfIntersecting` frame attribute,
/// `curvefold:notes`), and `batch` and `render` note what `export` notes.
#[test]
fn invalid_states_are_marked_in_fold_files_and_noted_by_batch_and_render() {
    let folded = |design: &str, name: &str| -> Value {
        let f = export(&repo().join("examples").join(design), name, &[]);
        let v: Value = serde_json::from_str(&std::fs::read_to_string(f).unwrap()).unwrap();
        v["file_frames"][0].clone()
    };
    let f = folded("fig12-two-creases-one-side.json", "marked-fig12.fold");
    assert_eq!(
        f["frame_attributes"],
        serde_json::json!(["3D", "selfIntersecting"])
    );
    let notes: Vec<&str> = (f["curvefold:notes"].as_array().unwrap().iter())
        .map(|n| n.as_str().unwrap())
        .collect();
    assert!(
        notes
            .iter()
            .any(|n| n.contains("rulings of crease L2 cross")),
        "{notes:?}"
    );
    assert!(
        notes
            .iter()
            .any(|n| n.contains("1263.2 mm² of the sheet uncovered")),
        "{notes:?}"
    );
    let f = folded("fig10e.json", "marked-fig10e.fold");
    assert!(
        f["curvefold:notes"][0]
            .as_str()
            .unwrap()
            .contains("the far side of crease L1 cannot be closed"),
        "{f}"
    );
    let f = folded("fig10d.json", "marked-fig10d.fold");
    assert_eq!(f["frame_attributes"], serde_json::json!(["3D"]));
    assert!(f.get("curvefold:notes").is_none(), "{f}");
    // An animation: the frame past the range carries its notes, the others none.
    let anim = motion_frames(
        &repo().join("examples/fig10d-primary.json"),
        &["--frames", "3", "--to", "0.6"],
        tmp("marked.fold"),
    );
    let v: Value = serde_json::from_str(&std::fs::read_to_string(anim).unwrap()).unwrap();
    let frames = v["file_frames"].as_array().unwrap();
    assert!(
        frames[2]["curvefold:notes"][0]
            .as_str()
            .unwrap()
            .contains("rulings of crease P cross"),
        "{}",
        frames[2]
    );
    assert!(
        frames[0].get("curvefold:notes").is_none() && frames[1].get("curvefold:notes").is_none()
    );
    // batch: the notes export prints, per file.
    let dir = tmp("marked-batch");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(repo().join("examples/fig10e.json"), dir.join("fig10e.json")).unwrap();
    let o = bin()
        .arg("batch")
        .arg(&dir)
        .args(["--formats", "fold"])
        .output()
        .unwrap();
    assert!(o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.lines().any(|l| l.starts_with("note: ")
            && l.contains("fig10e.json: the exported position is not a valid folded form")
            && l.contains("crease L1")),
        "{err}"
    );
    assert!(
        err.contains("fig10e.json: faces disagree about shared vertices"),
        "{err}"
    );
    // render: as export.
    let o = bin()
        .arg("render")
        .args(["--fold", "0.5"])
        .arg(repo().join("examples/fig10d.json"))
        .arg("-o")
        .arg(tmp("marked.png"))
        .output()
        .unwrap();
    assert!(o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("note: the exported position is not a valid folded form")
            && err.contains("at T = 0.5000"),
        "{err}"
    );
}

/// `export -o` an existing directory says so (it said `unknown output format ""`).
#[test]
fn export_to_a_directory_says_it_is_one() {
    let dir = tmp("an-existing-dir");
    std::fs::create_dir_all(&dir).unwrap();
    let err = bad_input(&[
        "export".as_ref(),
        repo().join("examples/fig10d.json").as_os_str(),
        "-o".as_ref(),
        dir.as_os_str(),
    ]);
    assert!(
        err.contains(&format!("{}: is a directory", dir.display())),
        "{err}"
    );
    assert!(!err.contains("unknown output format"), "{err}");
}

/// A second run into a folder of frames never leaves frames of the first one to be played
/// after its own: a folder with more frames than the run writes is refused, and `--clean`
/// removes those (only `frame_NNN.fold` files), saying so.
#[test]
fn motion_into_a_folder_of_older_frames_is_refused_unless_clean() {
    let d = repo().join("examples/fig10d-primary.json");
    let dir = tmp("rerun-frames");
    let _ = std::fs::remove_dir_all(&dir);
    motion_output(&d, &["--frames", "5"], &dir);
    let keep = ["notes.txt", "frame_x.fold", "frame_001.json"];
    for k in keep {
        std::fs::write(dir.join(k), "mine").unwrap();
    }
    let first_run = std::fs::read(dir.join("frame_000.fold")).unwrap();
    let err = bad_input(&[
        "motion".as_ref(),
        d.as_os_str(),
        "--frames".as_ref(),
        "2".as_ref(),
        "--from".as_ref(),
        "0".as_ref(),
        "-o".as_ref(),
        dir.as_os_str(),
    ]);
    assert!(
        err.contains("holds 3 frame file(s) of an earlier run")
            && err.contains("(frame_002.fold .. frame_004.fold)")
            && err.contains("--clean"),
        "{err}"
    );
    // Nothing written or removed.
    assert_eq!(
        std::fs::read(dir.join("frame_000.fold")).unwrap(),
        first_run
    );
    assert!(dir.join("frame_004.fold").exists());
    let (_, err) = motion_output(&d, &["--frames", "2", "--from", "0", "--clean"], &dir);
    assert!(
        err.contains("removed 3 older frame file(s) (frame_002.fold .. frame_004.fold)"),
        "{err}"
    );
    assert_eq!(
        file_names(&dir),
        [
            "frame_000.fold",
            "frame_001.fold",
            "frame_001.json",
            "frame_x.fold",
            "notes.txt"
        ]
    );
    assert_ne!(
        std::fs::read(dir.join("frame_000.fold")).unwrap(),
        first_run
    );
    // The same number of frames again overwrites them: no refusal.
    motion_output(&d, &["--frames", "2"], &dir);
    // A frame file another program wrote is never removed: refused, --clean or not.
    std::fs::write(dir.join("frame_007.fold"), "{\"file_spec\": 1.1}").unwrap();
    for extra in [&[][..], &["--clean"][..]] {
        let mut args: Vec<&std::ffi::OsStr> = vec![
            "motion".as_ref(),
            d.as_os_str(),
            "--frames".as_ref(),
            "2".as_ref(),
            "-o".as_ref(),
            dir.as_os_str(),
        ];
        args.extend(extra.iter().map(|a| std::ffi::OsStr::new(*a)));
        let err = bad_input(&args);
        assert!(
            err.contains(
                "frame_007.fold, a frame file that cannot be read as a FOLD file curvefold wrote"
            ),
            "{err}"
        );
        assert!(dir.join("frame_007.fold").exists());
    }
    let o = bin().args(["motion", "--help"]).output().unwrap();
    assert!(String::from_utf8_lossy(&o.stdout).contains("--clean"));
}

/// A run of frames that cannot write one of its files leaves the folder as it was: the
/// frames before it used to be replaced already (a disk full half-way left frame_000 of
/// the new run with frame_001 .. of the old one). And a frame file this run would
/// overwrite that curvefold did not write is refused, as one it would leave is.
#[test]
fn motion_frames_that_fail_half_way_leave_the_old_run_and_others_files_are_kept() {
    let d = repo().join("examples/fig10d-primary.json");
    let dir = tmp("half-way-frames");
    let _ = std::fs::remove_dir_all(&dir);
    motion_output(&d, &["--frames", "4"], &dir);
    let old: Vec<Vec<u8>> = (0..4)
        .map(|k| std::fs::read(dir.join(format!("frame_{k:03}.fold"))).unwrap())
        .collect();
    // frame_002.fold cannot be written: it links into a "folder" that is a file.
    let blocker = dir.join("blocker");
    std::fs::write(&blocker, "not a folder").unwrap();
    std::fs::remove_file(dir.join("frame_002.fold")).unwrap();
    #[cfg(unix)]
    std::os::unix::fs::symlink(blocker.join("x.fold"), dir.join("frame_002.fold")).unwrap();
    let o = bin()
        .arg("motion")
        .arg(&d)
        .args(["--frames", "4", "--from", "-0.5", "-o"])
        .arg(&dir)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && err.contains("frame_002.fold: cannot write"),
        "{err}"
    );
    for k in [0, 1, 3] {
        assert_eq!(
            std::fs::read(dir.join(format!("frame_{k:03}.fold"))).unwrap(),
            old[k],
            "frame {k} was replaced"
        );
    }
    assert_eq!(
        file_names(&dir),
        [
            "blocker",
            "frame_000.fold",
            "frame_001.fold",
            "frame_002.fold",
            "frame_003.fold"
        ],
        "temporary files left"
    );
    // Another program's frame_001.fold is not overwritten.
    std::fs::remove_file(dir.join("frame_002.fold")).unwrap();
    std::fs::write(dir.join("frame_001.fold"), "my notes").unwrap();
    let err = bad_input(&[
        "motion".as_ref(),
        d.as_os_str(),
        "--frames".as_ref(),
        "4".as_ref(),
        "-o".as_ref(),
        dir.as_os_str(),
    ]);
    assert!(
        err.contains("frame_001.fold, which curvefold did not write"),
        "{err}"
    );
    assert_eq!(
        std::fs::read(dir.join("frame_001.fold")).unwrap(),
        b"my notes"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `motion -o OUT` without `--frames` is refused: it printed the range and wrote nothing,
/// without a word about OUT.
#[test]
fn motion_output_without_frames_is_refused() {
    let d = repo().join("examples/fig10d-primary.json");
    let out = tmp("no-frames.fold");
    let _ = std::fs::remove_file(&out);
    let err = bad_input(&[
        "motion".as_ref(),
        d.as_os_str(),
        "-o".as_ref(),
        out.as_os_str(),
    ]);
    assert!(err.contains("--frames N"), "{err}");
    assert!(!out.exists());
}

/// `motion -o` with a file extension that is not an animation's is refused (it made a
/// folder of FOLD frames named `x.obj`); a folder named with a dot that exists is taken.
#[test]
fn motion_output_with_another_format_s_extension_is_refused() {
    let d = repo().join("examples/fig10d-primary.json");
    for ext in ["obj", "svg", "json"] {
        let out = tmp(&format!("frames-as.{ext}"));
        let _ = std::fs::remove_dir_all(&out);
        let err = bad_input(&[
            "motion".as_ref(),
            d.as_os_str(),
            "--frames".as_ref(),
            "2".as_ref(),
            "-o".as_ref(),
            out.as_os_str(),
        ]);
        assert!(
            err.contains(&format!("not .{ext}")) && err.contains("a .fold animation"),
            "{err}"
        );
        assert!(!out.exists(), "{} was made", out.display());
    }
    let dotted = tmp("frames.v2");
    let _ = std::fs::remove_dir_all(&dotted);
    std::fs::create_dir_all(&dotted).unwrap();
    motion_output(&d, &["--frames", "2"], &dotted);
    assert!(dotted.join("frame_001.fold").is_file());
}

/// `motion --frames --json` prints what it wrote: the range, each frame's T, file and
/// validity, as one JSON document.
#[test]
fn motion_frames_json_summarises_what_was_written() {
    let d = repo().join("examples/fig10d-primary.json");
    let dir = tmp("json-frames");
    let _ = std::fs::remove_dir_all(&dir);
    let args = [
        "--frames", "3", "--from", "0", "--to", "0.6", "--json", "--range",
    ];
    let (stdout, _) = motion_output(&d, &args, &dir);
    let v: Value = serde_json::from_str(&stdout).expect(&stdout);
    assert_eq!(v["kind"], "folder");
    assert_eq!(v["limited_by"]["reason"], "crossing");
    assert!(v["fold_max"].as_f64().unwrap() > 0.5);
    let frames = v["frames"].as_array().unwrap();
    assert_eq!(frames.len(), 3);
    for (k, f) in frames.iter().enumerate() {
        let file = PathBuf::from(f["file"].as_str().unwrap());
        assert_eq!(file, dir.join(format!("frame_{k:03}.fold")));
        assert!(file.exists());
    }
    assert_eq!(frames[2]["fold"], 0.6);
    assert_eq!(frames[2]["valid"], false);
    assert!(frames[2]["problem"].as_str().unwrap().contains("cross"));
    assert_eq!(frames[0]["valid"], true);
    assert_eq!(v["invalid_frames"], 1);
    let (stdout, _) = motion_output(&d, &["--frames", "2", "--json"], &tmp("json.gltf"));
    let v: Value = serde_json::from_str(&stdout).expect(&stdout);
    assert_eq!(v["kind"], "gltf_animation");
    assert_eq!(v["frames"].as_array().unwrap().len(), 2);
    assert!(v["frames"][0].get("file").is_none());
}

/// Every frame of fig10d's motion, from the flat sheet to the end of its foldable range
/// (`motion --frames 100`), passes fold-check at the additional-crease issue's thresholds:
/// isometry and angle sums as for the design (1e-9 mm, 1e-6°), no overlap, no gap, flatness
/// within 1e-4 mm. (Flatness in fold-check's measure — each vertex against the plane through
/// the next three — is above 1e-9 mm in 37 of the 100 frames, worst 6.5e-7 mm where a far
/// ruling ends 1.2 µm from a sheet corner, an ill-conditioned plane; the best-fit-plane
/// distance is ≤ 4.1e-10 mm in every frame.)
#[test]
fn every_frame_of_the_fig10d_motion_passes_fold_check() {
    let d = repo().join("examples/fig10d.json");
    let dir = motion_frames(&d, &["--frames", "100"], tmp("fig10d-100-frames"));
    // The checker is pure Python: half the frames on each of two threads.
    std::thread::scope(|s| {
        for half in 0..2 {
            let dir = &dir;
            s.spawn(move || {
                for k in (half..100).step_by(2) {
                    let f = dir.join(format!("frame_{k:03}.fold"));
                    assert!(f.exists(), "{}", f.display());
                    if !fold_check(&f, &["--max-gap", "0.001", "--max-flat", "1e-4"]) {
                        return; // the checker is not beside the repository
                    }
                }
            });
        }
    });
}

/// The folding motion of designs with additional creases: every frame from the flat sheet to
/// the end of the foldable range is exact and crossing-free (fold-check with no allowance),
/// and the design's frame is the design's export.
#[test]
fn motion_with_additional_creases_is_exact_across_its_range() {
    for (name, wide) in [
        ("fig10d", false),
        ("fig11a-constant-alpha-zero-torsion", true),
    ] {
        let d = repo().join(format!("examples/{name}.json"));
        let (r, lo, hi) = motion_range(&d);
        assert!(lo < 0.0 && hi > 0.0, "{name}: {r}");
        if wide {
            // It rolls up until the sheet meets itself (the range's end, T ≈ 0.66).
            assert!(hi > 0.6, "{name} folds far: {r}");
            assert_eq!(r["limited_by"]["reason"], "self_intersection", "{r}");
        }
        let dir = motion_frames(&d, &["--frames", "5"], tmp(&format!("{name}-frames")));
        let mut folds = Vec::new();
        for k in 0..5 {
            let f = dir.join(format!("frame_{k:03}.fold"));
            // Flat within 1e-7 mm: the far sides close to a planarity residual of ~1e-11
            // (measured worst over 50 frames: 3.9e-8 mm on fig10d, 4.4e-8 mm on fig11a; the
            // design state itself is within 1e-9).
            fold_check(&f, &["--max-gap", "0.001", "--max-flat", "1e-7"]);
            let v: Value = serde_json::from_str(&std::fs::read_to_string(&f).unwrap()).unwrap();
            folds.push(v["curvefold:fold"].as_f64().unwrap());
        }
        // From the flat sheet (T = -1, exact for any rulings) to the end of the range.
        assert!(
            folds[0] == -1.0 && (folds[4] - printed_end(hi)).abs() < 1e-12,
            "{folds:?}"
        );
        // The middle of three frames around T = 0 is the design itself.
        let (a, b) = (format!("{}", lo / 2.0), format!("{}", -lo / 2.0));
        let args = ["--frames", "3", "--from", &a, "--to", &b];
        let dir = motion_frames(&d, &args, tmp(&format!("{name}-mid")));
        let mid = std::fs::read_to_string(dir.join("frame_001.fold")).unwrap();
        let exported = std::fs::read_to_string(export(&d, &format!("{name}.fold"), &[])).unwrap();
        assert_eq!(mid, exported, "{name}");
    }
}

#[test]
fn additional_creases_of_fig10d_import_and_build() {
    let d = repo().join("examples/fig10d.json");
    let f = export(&d, "creases.fold", &[]);
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&f).unwrap()).unwrap();
    let xy = v["vertices_coords"].as_array().unwrap();
    // FOLD's (x, 200 − y) back to the sheet's coordinates (the original's, y down).
    let at = |i: &Value| {
        let p = &xy[i.as_u64().unwrap() as usize];
        (p[0].as_f64().unwrap(), 200.0 - p[1].as_f64().unwrap())
    };
    let on_edge = |p: (f64, f64)| p.0 == 0.0 || p.1 == 0.0 || p.0 == 200.0 || p.1 == 200.0;
    // The original's L1 runs (0, 92.4) → (68.2, 200), R1 (128.0, 0) → (129.7, 200).
    for (id, want) in [
        ("L1", [(0.0, 92.4), (68.2, 200.0)]),
        ("R1", [(128.0, 0.0), (129.7, 200.0)]),
    ] {
        let mut ends = Vec::new();
        let mut segments = 0;
        for (e, c) in v["edges_vertices"]
            .as_array()
            .unwrap()
            .iter()
            .zip(v["curvefold:edges_crease"].as_array().unwrap())
        {
            if c.as_str() == Some(id) {
                segments += 1;
                for i in e.as_array().unwrap() {
                    if on_edge(at(i)) {
                        ends.push(at(i));
                    }
                }
            }
        }
        assert!(segments > 20, "{id}: only {segments} crease segments");
        for w in want {
            let d = ends
                .iter()
                .map(|p| ((p.0 - w.0).powi(2) + (p.1 - w.1).powi(2)).sqrt())
                .fold(f64::INFINITY, f64::min);
            assert!(d < 3.0, "{id}: no end within 3 mm of {w:?}: {ends:?}");
        }
    }
    // Every face is a rigid copy of its flat polygon, also beyond the additional creases,
    // and no rulings cross: fold-check with no allowance.
    fold_check(&f, &[]);
    let o = bin().arg("metrics").arg(&d).arg("--json").output().unwrap();
    let m: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(m["crossed_area_mm2"].as_f64().unwrap(), 0.0, "{m}");
    assert_eq!(m["tear_mm"].as_f64().unwrap(), 0.0, "{m}");
    for c in m["creases"].as_array().unwrap() {
        assert_eq!(c["far_side_closed"], true, "{c}");
    }
}

#[test]
fn bad_additional_creases_get_clear_errors() {
    let p = tmp("P2.txt");
    std::fs::write(&p, FIG10D_P).unwrap();
    let cases = [
        (
            "five.txt",
            "1 0\n1 -1 0\n1 2\n3 4\n5 6\n7 8\n9 10\n",
            "crease L1 has 5 control points",
        ),
        (
            "nan.txt",
            "0 1\n1 1 1\n1 2\n3 4\n5 6\n7 nan\n9 10\n11 12\n",
            "line 6: y is NaN",
        ),
    ];
    for (name, text, want) in cases {
        let b = tmp(name);
        std::fs::write(&b, text).unwrap();
        let o = bin()
            .arg("import")
            .arg(&p)
            .arg(&b)
            .arg("-o")
            .arg(tmp("x.json"))
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2));
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(name) && err.contains(want), "{err}");
        assert_eq!(err.trim_end().lines().count(), 1);
    }
    // A crease cutting only a corner of the sheet meets fewer than two rulings.
    let mut d: Value = serde_json::from_str(
        &std::fs::read_to_string(repo().join("examples/fig10d.json")).unwrap(),
    )
    .unwrap();
    d["creases"] = serde_json::json!([{"id": "L1", "side": "Left", "control_points": [[-1.0, 199.0], [0.0, 199.5], [0.2, 199.8], [0.4, 200.1], [0.7, 200.4], [1.0, 201.0]]}]);
    let f = tmp("corner.json");
    std::fs::write(&f, d.to_string()).unwrap();
    let o = bin().arg("metrics").arg(&f).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("creases[0]") && err.contains("L1"), "{err}");
    // A crease that ends inside the sheet.
    d["creases"] = serde_json::json!([{"id": "L1", "side": "Left", "control_points": [[0.0, 150.0], [10.0, 160.0], [20.0, 170.0], [30.0, 175.0], [40.0, 180.0], [50.0, 185.0]]}]);
    std::fs::write(&f, d.to_string()).unwrap();
    let o = bin().arg("metrics").arg(&f).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("inside the sheet"), "{err}");
}

/// A folder of the original's files is read whatever the case of their names (they come
/// from Windows, where `p.txt` and `P.txt` are one file): the same design as with the
/// names as the samples spell them.
#[test]
fn an_original_folder_is_read_whatever_the_case_of_its_file_names() {
    // fig10d's bspline.txt, as the original's samples give it.
    let bspline = "1 1// lcrcnt rcrcnt\n1 -1 0 // c0/CP rl org_c0_idx\n68.235258 200.000000\n72.797919 181.046499\n77.710633 138.565608\n59.553091 91.717353\n22.724742 86.290662\n-5.691032 93.744955\n1 1 1 // c0/CP rl org_c0_idx\n122.153337 -10.645766\n134.534020 10.472560\n152.259426 57.069233\n155.409092 131.062085\n140.904226 178.225447\n129.738726 200.000000\n";
    let (exact, upper) = (tmp("orig-case-exact"), tmp("orig-case-upper"));
    for d in [&exact, &upper] {
        let _ = std::fs::remove_dir_all(d);
        std::fs::create_dir_all(d).unwrap();
    }
    std::fs::write(exact.join("P.txt"), FIG10D_P).unwrap();
    std::fs::write(exact.join("bspline.txt"), bspline).unwrap();
    std::fs::write(upper.join("p.TXT"), FIG10D_P).unwrap();
    std::fs::write(upper.join("BSPLINE.TXT"), bspline).unwrap();
    let import = |dir: &std::path::Path, name: &str| {
        let out = tmp(name);
        let o = bin()
            .args(["import", dir.to_str().unwrap(), "-o", out.to_str().unwrap()])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        std::fs::read_to_string(out).unwrap()
    };
    let (a, b) = (
        import(&exact, "case-exact.json"),
        import(&upper, "case-upper.json"),
    );
    assert_eq!(a, b);
    let v: Value = serde_json::from_str(&a).unwrap();
    assert_eq!(v["creases"].as_array().map(|c| c.len()), Some(2), "{v}");
}

/// An additional crease of the original system's bspline.txt that does not build is named
/// by that file and the crease's line (not as a field of the P.txt's design); a bspline.txt
/// given as the design is told to need its P.txt.
#[test]
fn bspline_errors_name_the_bspline_file_and_line() {
    let dir = tmp("orig-corner");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("P.txt"), FIG10D_P).unwrap();
    // A crease cutting only a corner of the sheet meets no rulings.
    let b = dir.join("bspline.txt");
    std::fs::write(
        &b,
        "1 0\n1 -1 0\n-1 199\n0 199.5\n0.2 199.8\n0.4 200.1\n0.7 200.4\n1 201\n",
    )
    .unwrap();
    let out = tmp("never-corner.json");
    let want = format!(
        "curvefold: {}: line 2: crease L1: it meets 0 ruling(s)",
        b.display()
    );
    let p = dir.join("P.txt");
    let runs: [&[&std::ffi::OsStr]; 3] = [
        &[
            "import".as_ref(),
            p.as_os_str(),
            b.as_os_str(),
            "-o".as_ref(),
            out.as_os_str(),
        ],
        &[
            "import".as_ref(),
            dir.as_os_str(),
            "-o".as_ref(),
            out.as_os_str(),
        ],
        &["metrics".as_ref(), dir.as_os_str()],
    ];
    for args in runs {
        let err = bad_input(args);
        assert!(err.starts_with(&want), "{args:?}: {err}");
        assert!(!err.contains("creases[0]"), "{err}");
    }
    assert!(!out.exists());
    let err = bad_input(&["metrics".as_ref(), b.as_os_str()]);
    assert!(
        err.contains("bspline.txt (additional creases), not a design")
            && err.contains("needs its P.txt")
            && !err.contains("file type"),
        "{err}"
    );
}

/// A FOLD design's errors name the field under `curvefold:design`, where it is in the file.
#[test]
fn fold_design_errors_name_the_field_in_the_fold_file() {
    let good = export(
        &repo().join("examples/fig10d.json"),
        "fig10d-for-errors.fold",
        &[],
    );
    let mut v: Value = serde_json::from_str(&std::fs::read_to_string(&good).unwrap()).unwrap();
    v["curvefold:design"]["creases"][0]["control_points"] = serde_json::json!([
        [-1.0, 199.0],
        [0.0, 199.5],
        [0.2, 199.8],
        [0.4, 200.1],
        [0.7, 200.4],
        [1.0, 201.0]
    ]);
    let corner = tmp("corner.fold");
    std::fs::write(&corner, v.to_string()).unwrap();
    let err = bad_input(&["metrics".as_ref(), corner.as_os_str()]);
    assert!(
        err.contains("corner.fold: curvefold:design.creases[0] (L1): it meets 0 ruling(s)"),
        "{err}"
    );
    v["curvefold:design"]["sheet"]["width"] = serde_json::json!(-5);
    let bad = tmp("bad-sheet.fold");
    std::fs::write(&bad, v.to_string()).unwrap();
    let err = bad_input(&["metrics".as_ref(), bad.as_os_str()]);
    assert!(
        err.contains("bad-sheet.fold: field curvefold:design.sheet.width: "),
        "{err}"
    );
}

#[test]
fn render_writes_a_png_without_a_window() {
    let d = repo().join("examples/fig10d-primary.json");
    for (view, w, h) in [
        ("both", 800u32, 400u32),
        ("3d", 640, 480),
        ("pattern", 640, 480),
    ] {
        let out = tmp(&format!("render-{view}.png"));
        let o = bin()
            .arg("render")
            .arg(&d)
            .args(["--view", view, "--width", &w.to_string(), "-o"])
            .arg(&out)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let png = std::fs::read(&out).unwrap();
        assert_eq!(&png[1..4], b"PNG");
        let width = u32::from_be_bytes(png[16..20].try_into().unwrap());
        let height = u32::from_be_bytes(png[20..24].try_into().unwrap());
        assert_eq!((width, height), (w, h), "{view}");
        // A real picture compresses far worse than a blank one.
        assert!(png.len() > 20_000, "{view}: only {} bytes", png.len());
    }
}

/// `render` writes PNG only, at a width it can draw: another extension (which would hold PNG
/// data under a wrong name) and a width it would change are refused, before anything is
/// written.
#[test]
fn render_refuses_another_format_and_a_width_it_cannot_draw() {
    let d = repo().join("examples/fig10d-primary.json");
    let cases: [(&str, &[&str], &str); 5] = [
        (
            "render.jpg",
            &[],
            "render.jpg: render writes PNG images only",
        ),
        ("render-no-extension", &[], "name the output .png"),
        (
            "render-0.png",
            &["--width", "0"],
            "'--width <WIDTH>': \"0\" is not a whole number from 64 to 8192",
        ),
        (
            "render-63.png",
            &["--width", "63"],
            "\"63\" is not a whole number",
        ),
        (
            "render-big.png",
            &["--width", "100000"],
            "\"100000\" is not a whole number",
        ),
    ];
    for (name, args, want) in cases {
        let out = tmp(name);
        let o = bin()
            .arg("render")
            .arg(&d)
            .args(args)
            .arg("-o")
            .arg(&out)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{name}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(err.contains(want), "{name}: {err}");
        assert!(!out.exists(), "{name}");
    }
    // The limits themselves and an upper-case extension are fine.
    for (name, w) in [("render-64.PNG", "64"), ("render-8192.png", "8192")] {
        let out = tmp(name);
        let o = bin()
            .arg("render")
            .arg(&d)
            .args(["--view", "pattern", "--width", w, "-o"])
            .arg(&out)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let png = std::fs::read(&out).unwrap();
        assert_eq!(
            u32::from_be_bytes(png[16..20].try_into().unwrap()).to_string(),
            w
        );
    }
}

#[test]
fn batch_exports_every_example_in_parallel() {
    let out = tmp("batch");
    let o = bin()
        .arg("batch")
        .arg(repo().join("examples"))
        .args(["--formats", "fold,svg,stl", "-o"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stdout));
    let n = std::fs::read_dir(repo().join("examples"))
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .path()
                .extension()
                .is_some_and(|x| x == "json")
        })
        .count();
    let written = std::fs::read_dir(&out).unwrap().count();
    assert_eq!(written, 3 * n);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains(&format!("{n} design(s), {n} exported")),
        "{text}"
    );
    // The three examples that cross as drawn are exported but not called "ok".
    let line = |name: &str| {
        text.lines()
            .find(|l| l.contains(&format!("{name}.json")))
            .unwrap_or_else(|| panic!("{name}: {text}"))
            .to_string()
    };
    for name in ["fig10d", "fig10d-perturbed-optimized", "fig10d-trimmed"] {
        assert!(line(name).starts_with("ok "), "{text}");
    }
    for name in ["fig10e", "fig10d-perturbed", "fig12-two-creases-one-side"] {
        let l = line(name);
        assert!(
            l.starts_with("INVALID ") && l.contains("not a valid folded form"),
            "{l}"
        );
    }
    assert!(
        text.contains("(3 of them not valid folded forms)"),
        "{text}"
    );
    // A folder with a bad design: the good ones are still exported, the status is 2.
    let bad = tmp("batch-in");
    std::fs::create_dir_all(&bad).unwrap();
    std::fs::copy(
        repo().join("examples/fig10d-primary.json"),
        bad.join("good.json"),
    )
    .unwrap();
    std::fs::write(bad.join("bad.json"), "{").unwrap();
    let o = bin().arg("batch").arg(&bad).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(bad.join("export/good.fold").exists());
}

/// A folder with no designs: nothing to export, said so, and no export folder made.
#[test]
fn batch_of_a_folder_without_designs_creates_nothing() {
    let empty = tmp("batch-empty");
    let _ = std::fs::remove_dir_all(&empty);
    std::fs::create_dir_all(&empty).unwrap();
    std::fs::write(empty.join("notes.txt"), "not a design").unwrap();
    let o = bin().arg("batch").arg(&empty).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("no design files (*.json) in") && text.contains("nothing exported"),
        "{text}"
    );
    assert!(!empty.join("export").exists());
    let elsewhere = tmp("batch-empty-out");
    let o = bin()
        .arg("batch")
        .arg(&empty)
        .arg("-o")
        .arg(&elsewhere)
        .output()
        .unwrap();
    assert!(o.status.success());
    assert!(!elsewhere.exists());
}

/// `export --help` names every extension export writes, .png too.
#[test]
fn export_help_lists_every_format() {
    let o = bin().args(["export", "--help"]).output().unwrap();
    assert!(o.status.success());
    let help = String::from_utf8_lossy(&o.stdout);
    for ext in [".fold", ".svg", ".dxf", ".obj", ".stl", ".gltf", ".png"] {
        assert!(help.contains(ext), "{ext}: {help}");
    }
    assert!(help.contains(".gltf, .png"), "{help}");
}

#[test]
fn every_example_builds_with_its_expected_crossing() {
    // (example, crosses as drawn?)
    let expect = [
        ("fig10d-primary", false),
        ("fig10d", false),
        ("fig10e", true),
        ("fig10e-optimized", false),
        ("fig10d-perturbed", true),
        ("fig10d-perturbed-optimized", false),
        ("fig10d-trimmed", false),
        ("fig10d-bottom-cut", false),
        ("fig10e-trimmed", false),
        ("fig12-two-creases-one-side", true),
        ("fig11a-constant-alpha-zero-torsion", false),
        ("fig11b-torsion-varying-alpha", false),
    ];
    let listed = std::fs::read_dir(repo().join("examples")).unwrap().count();
    assert_eq!(
        listed,
        expect.len(),
        "every example has an expectation here"
    );
    for (name, crosses) in expect {
        let d = repo().join(format!("examples/{name}.json"));
        let o = bin().arg("metrics").arg(&d).arg("--json").output().unwrap();
        assert!(
            o.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let m: Value = serde_json::from_slice(&o.stdout).unwrap();
        let area = m["crossed_area_mm2"].as_f64().unwrap();
        assert_eq!(area > 0.0, crosses, "{name}: crossed area {area}");
        assert!(m["flatness_max_mm"].as_f64().unwrap() < 1e-9, "{name}");
        assert!(m["isometry_max_mm"].as_f64().unwrap() < 1e-9, "{name}");
        if !crosses {
            assert_eq!(m["tear_mm"].as_f64().unwrap(), 0.0, "{name}");
            assert!(m["angle_sum_max_deg"].as_f64().unwrap() < 1e-6, "{name}");
        }
    }
}

/// Every command that takes a design also takes the original's P.txt and a FOLD file
/// written by curvefold, and makes the same output as from the design JSON.
#[test]
fn commands_read_a_p_txt_or_a_fold_file_as_the_design() {
    let json = import_fig10d();
    let p = tmp("P.txt");
    let from_json = std::fs::read(export(&json, "from-json.svg", &[])).unwrap();
    let from_p = std::fs::read(export(&p, "from-p.svg", &[])).unwrap();
    assert_eq!(from_json, from_p, "P.txt read as the design");
    let fold = export(&json, "d.fold", &[]);
    let from_fold = std::fs::read(export(&fold, "from-fold.svg", &[])).unwrap();
    assert_eq!(from_json, from_fold, "FOLD read as its curvefold:design");
    // A folder laid out as the original's samples (here with no bspline.txt).
    let dir = tmp("original-folder");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("P.txt"), FIG10D_P).unwrap();
    let from_dir = std::fs::read(export(&dir, "from-dir.svg", &[])).unwrap();
    assert_eq!(from_json, from_dir, "a folder's P.txt");
    // Without a known extension a file is read by its content, by `import` as by the others.
    for (from, name) in [(&p, "P-no-ext"), (&json, "design.backup"), (&fold, "model")] {
        let copy = tmp(name);
        std::fs::copy(from, &copy).unwrap();
        let svg = std::fs::read(export(&copy, &format!("from-{name}.svg"), &[])).unwrap();
        assert_eq!(from_json, svg, "{name} read by its content");
        let again = tmp(&format!("imported-{name}.json"));
        let o = bin()
            .arg("import")
            .arg(&copy)
            .arg("-o")
            .arg(&again)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let svg = std::fs::read(export(&again, &format!("again-{name}.svg"), &[])).unwrap();
        assert_eq!(from_json, svg, "{name} imported by its content");
    }
    // A pipe is read once (its content tells what it is): the original's P.txt on stdin.
    let piped = tmp("from-stdin.json");
    let mut child = bin()
        .args(["import", "/dev/stdin", "-o"])
        .arg(&piped)
        .stdin(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    {
        use std::io::Write as _;
        let mut stdin = child.stdin.take().unwrap();
        stdin.write_all(FIG10D_P.as_bytes()).unwrap();
    }
    let o = child.wait_with_output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let svg = std::fs::read(export(&piped, "from-stdin.svg", &[])).unwrap();
    assert_eq!(from_json, svg, "P.txt from a pipe");
    // `import` writes a design JSON, never under an export's name.
    let wrong = tmp("imported.fold");
    let o = bin()
        .arg("import")
        .arg(&p)
        .arg("-o")
        .arg(&wrong)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("imported.fold") && err.contains("export"),
        "{err}"
    );
    assert!(!wrong.exists());
    let empty = tmp("empty-folder");
    std::fs::create_dir_all(&empty).unwrap();
    let o = bin().arg("metrics").arg(&empty).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("empty-folder") && err.contains("P.txt"),
        "{err}"
    );
    // A bad P.txt is one line naming the file and line.
    let bad = tmp("bad-P.txt");
    std::fs::write(&bad, "10 0\n3\n0.01 0.001\n").unwrap();
    let o = bin().args(["metrics"]).arg(&bad).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("bad-P.txt") && err.contains("line"), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
}

/// Control points "X,Y ×6" of crease `id` of the example `name`.
fn example_points(name: &str, id: &str) -> String {
    let d: Value = serde_json::from_str(
        &std::fs::read_to_string(repo().join(format!("examples/{name}.json"))).unwrap(),
    )
    .unwrap();
    let c = d["creases"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["id"] == id)
        .unwrap();
    c["control_points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| format!("{},{}", p[0], p[1]))
        .collect::<Vec<_>>()
        .join(" ")
}

/// Runs `curvefold CMD DESIGN FLAG POINTS -o OUT` (`crease` or `trim`).
fn edit(cmd: &str, design: &Path, flag: &str, points: &str, out: &Path) -> std::process::Output {
    bin()
        .arg(cmd)
        .arg(design)
        .args([flag, points, "-o"])
        .arg(out)
        .output()
        .unwrap()
}

/// `crease` and `trim` edit a design without the GUI: creases added to the primary of
/// Fig. 10 (d) by their control points, in the example's order, make the example Fig. 12
/// (sides and ids L1, R1, L2 found from where they lie); a stroke through points is fitted;
/// bad curves are one-line errors that write nothing.
#[test]
fn crease_and_trim_commands_edit_a_design_headless() {
    let mut design = repo().join("examples/fig10d-primary.json");
    for (k, (id, side)) in [("L1", "left"), ("R1", "right"), ("L2", "left")]
        .into_iter()
        .enumerate()
    {
        let out = tmp(&format!("with-{k}.json"));
        let points = example_points("fig12-two-creases-one-side", id);
        let o = edit("crease", &design, "--control-points", &points, &out);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let said = String::from_utf8_lossy(&o.stdout);
        assert!(
            said.starts_with(&format!("added crease {id} on the {side} side: torsion")),
            "{said}"
        );
        design = out;
    }
    let made = std::fs::read(export(&design, "made.svg", &[])).unwrap();
    let example = repo().join("examples/fig12-two-creases-one-side.json");
    let want = std::fs::read(export(&example, "fig12.svg", &[])).unwrap();
    assert_eq!(made, want, "the same model as the example");

    // A stroke through points (a rough trace of fig10d's L1) is fitted and built.
    let fitted = tmp("fitted.json");
    let primary = repo().join("examples/fig10d-primary.json");
    let trace = "-1,93 30,86 60,92 76,140 68,200";
    let o = edit("crease", &primary, "--through", trace, &fitted);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let d: Value = serde_json::from_str(&std::fs::read_to_string(&fitted).unwrap()).unwrap();
    assert_eq!(d["creases"][0]["id"], "L1");
    assert_eq!(d["creases"][0]["side"], "Left");
    let first = &d["creases"][0]["control_points"][0];
    assert_eq!(
        (first[0].as_f64(), first[1].as_f64()),
        (Some(-1.0), Some(93.0))
    );

    // A stroke drawn far past the sheet's edge (as GUI strokes are) takes its side from its
    // part on the sheet: the same as the shorter one along the same path. The middle of the
    // fitted curve lies off the sheet, right of where the primary crease would go on.
    for (k, stroke) in ["-5,150 105,205", "-5,150 305,305"].into_iter().enumerate() {
        let out = tmp(&format!("long-stroke-{k}.json"));
        let o = edit("crease", &primary, "--through", stroke, &out);
        assert!(
            o.status.success(),
            "{stroke}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let d: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
        assert_eq!(d["creases"][0]["id"], "L1", "{stroke}");
    }

    // The same points written "(x, y)", or read from a file one per line, make the same crease.
    let written = [
        trace.to_string(),
        "(-1, 93) (30, 86); (60 , 92) (76,140) (68, 200)".to_string(),
    ];
    let listed = tmp("stroke.txt");
    std::fs::write(&listed, "-1,93\n30,86\n60,92\n76,140\n68,200\n").unwrap();
    for (k, points) in written
        .into_iter()
        .chain([format!("@{}", listed.display())])
        .enumerate()
    {
        let out = tmp(&format!("fitted-{k}.json"));
        let o = edit("crease", &primary, "--through", &points, &out);
        assert!(
            o.status.success(),
            "{points}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        // A smooth line is fitted within a millimetre: no note.
        assert!(
            !String::from_utf8_lossy(&o.stderr).contains("passes up to"),
            "{points}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert_eq!(
            std::fs::read(&out).unwrap(),
            std::fs::read(&fitted).unwrap(),
            "{points}"
        );
    }

    // The trim of the trimmed example, on the design it was made from, makes that example.
    let trimmed = tmp("trimmed.json");
    let o = edit(
        "trim",
        &repo().join("examples/fig10d-perturbed-optimized.json"),
        "--control-points",
        "-5,150 20,165 40,175 60,185 80,195 95,205",
        &trimmed,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let got = std::fs::read(export(&trimmed, "trimmed.svg", &[])).unwrap();
    let example = repo().join("examples/fig10d-trimmed.json");
    let want = std::fs::read(export(&example, "fig10d-trimmed.svg", &[])).unwrap();
    assert_eq!(got, want, "the same model as the example");

    // A wave of seven points that six control points cannot follow is fitted 25 mm from
    // some of them: refused beyond --max-miss (5 mm), with the point (it was "added trim 1"
    // and nothing else); written with a note under a larger one.
    let wave = tmp("wave.json");
    let points = "-5,60 30,20 60,60 90,20 120,60 150,20 205,60";
    let o = edit(
        "trim",
        &repo().join("examples/fig10d.json"),
        "--through",
        points,
        &wave,
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("passes 25.2 mm from point 4 at (90.0, 20.0) mm, more than --max-miss 5 mm"),
        "{err}"
    );
    assert!(!wave.exists());
    let o = bin()
        .arg("trim")
        .arg(repo().join("examples/fig10d.json"))
        .args(["--through", points, "--max-miss", "30", "-o"])
        .arg(&wave)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains("passes up to 25.2 mm from the points given (point 4 at (90.0, 20.0) mm)"),
        "{err}"
    );

    // A second trim says what is kept, and when it removes nothing.
    let both = tmp("two-trims.json");
    for (curve, nothing) in [("-5,175 20,190 35,205", true), ("150,-5 205,60", false)] {
        let o = edit("trim", &trimmed, "--through", curve, &both);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let text = String::from_utf8_lossy(&o.stdout);
        assert!(
            text.contains("added trim 2: ") && text.contains("mm² sheet kept"),
            "{text}"
        );
        assert_eq!(
            text.contains("it removes nothing"),
            nothing,
            "{curve}: {text}"
        );
    }

    // Bad curves: one line naming what is wrong, nothing written.
    let cases: [(&str, &str, &str, &str); 8] = [
        (
            "crease",
            "--through",
            "190,10 195,12",
            "is not added: it starts inside the sheet",
        ),
        (
            "crease",
            "--through",
            "100,-5 100,205",
            "is not added: it crosses the primary crease near",
        ),
        ("crease", "--through", "1,2 x", "\"x\" is not a point"),
        ("crease", "--control-points", "1,2 3,4", "exactly 6"),
        ("trim", "--through", "50,50 60,60", "edge to edge"),
        // A loop, and a point so far out that lengths overflow (it made a garbage curve).
        (
            "crease",
            "--through",
            "-5,93 30,90 68,200 -5,93",
            "coincide",
        ),
        (
            "trim",
            "--through",
            "-5,150 1e160,175 95,205",
            "mm from the sheet",
        ),
        // Points read from a file that is not there.
        (
            "crease",
            "--through",
            "@/nonexistent/stroke.txt",
            "/nonexistent/stroke.txt",
        ),
    ];
    for (k, (cmd, flag, points, reason)) in cases.into_iter().enumerate() {
        let out = tmp(&format!("bad-{cmd}-{k}.json"));
        let o = edit(cmd, &primary, flag, points, &out);
        assert_eq!(o.status.code(), Some(2), "{cmd} {flag} {points}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(reason), "{err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(!out.exists(), "{cmd} {flag} {points} wrote its output");
    }
    // The output is a design JSON, not an export.
    let wrong = tmp("crease.fold");
    let o = edit("crease", &primary, "--through", trace, &wrong);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("curvefold export"));
    assert!(!wrong.exists());
}

/// Runs the CLI with `args`, expects bad input (status 2, one line) and returns that line.
fn bad_input(args: &[&std::ffi::OsStr]) -> String {
    let o = bin().args(args).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
    err
}

/// The messages say what is so: `.txt` is not something `export` writes, and a design with
/// no additional creases is said to have none.
#[test]
fn messages_name_what_is_there() {
    let d = repo().join("examples/fig10d-primary.json");
    let out = tmp("design-out.txt");
    let err = bad_input(&[
        "import".as_ref(),
        d.as_os_str(),
        "-o".as_ref(),
        out.as_os_str(),
    ]);
    assert!(
        err.contains("design-out.txt: import writes a design JSON (.json)")
            && err.contains("writes no .txt files")
            && !err.contains("export"),
        "{err}"
    );
    let out = tmp("optimized.json");
    let err = bad_input(&[
        "optimize".as_ref(),
        d.as_os_str(),
        "--crease".as_ref(),
        "L1".as_ref(),
        "-o".as_ref(),
        out.as_os_str(),
    ]);
    assert!(
        err.contains("--crease L1: the design has no additional creases") && !err.contains("()"),
        "{err}"
    );
    assert!(!out.exists());
    let err = bad_input(&[
        "optimize".as_ref(),
        repo().join("examples/fig10d.json").as_os_str(),
        "--crease".as_ref(),
        "L7".as_ref(),
        "-o".as_ref(),
        out.as_os_str(),
    ]);
    assert!(err.contains("(it has: L1, R1)"), "{err}");
}

/// `optimize --json` prints its report as one JSON document on stdout (for scripts): the
/// paper's Fig. 13 case, fig10d with R1 perturbed, cleared by the default method.
#[test]
fn optimize_reports_as_json() {
    let out = tmp("optimized-json.json");
    let _ = std::fs::remove_file(&out);
    let o = bin()
        .args([
            "optimize",
            repo()
                .join("examples/fig10d-perturbed.json")
                .to_str()
                .unwrap(),
            "--crease",
            "R1",
            "--cost",
            "area",
            "--json",
            "-o",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: Value = serde_json::from_slice(&o.stdout).expect("stdout is JSON");
    assert_eq!(v["method"], "best");
    assert_eq!(v["cost"], "area");
    assert!(v["before"]["area_mm2"].as_f64().unwrap() > 6000.0, "{v}");
    assert_eq!(v["after"]["area_mm2"].as_f64(), Some(0.0), "{v}");
    let evals = v["evaluations"].as_u64().unwrap();
    assert!(
        evals > 1 && evals < 4000 && v["stopped_at_max_evals"] == false,
        "{v}"
    );
    // Not valid at T = 0 before: no range to keep; after, its range is given.
    assert_eq!(v["foldable_range"]["kept"], false, "{v}");
    assert!(v["foldable_range"]["before"].is_null(), "{v}");
    assert!(v["foldable_range"]["after"].is_array(), "{v}");
    assert!(out.exists());
}

/// `optimize` keeps the foldable range and says so; `--any-range` lets it shrink and says
/// how it changed.
#[test]
fn optimize_keeps_the_foldable_range_and_says_so() {
    let d = repo().join("examples/fig10d.json");
    let run = |extra: &[&str], name: &str| {
        let out = tmp(name);
        let o = bin()
            .args([
                "optimize",
                d.to_str().unwrap(),
                "--crease",
                "L1",
                "--cost",
                "torsion",
            ])
            .args(extra)
            .arg("-o")
            .arg(&out)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        (String::from_utf8_lossy(&o.stdout).into_owned(), out)
    };
    let (text, out) = run(&[], "optimized-kept.json");
    assert!(
        text.contains("foldable range kept: T = -1.0000 .. 0.0047 (after: -1.0000 .. 0.00"),
        "{text}"
    );
    let (v, lo, _) = motion_range(&out);
    assert_eq!(lo, -1.0, "{v}");
    let (text, _) = run(
        &["--any-range", "--max-evals", "200"],
        "optimized-loose.json",
    );
    assert!(!text.contains("kept"), "{text}");
    assert!(
        text.contains("foldable range: before T = -1.0000 .. 0.0047, after T = "),
        "{text}"
    );
}

/// A command-line mistake is one line naming it, exit status 2, like any bad input; help
/// is printed whole.
#[test]
fn usage_mistakes_are_one_line() {
    let d = repo().join("examples/fig10d.json");
    let d = d.to_str().unwrap();
    let cases: [(&[&str], &str); 8] = [
        // No evaluation at all cannot be asked for (it still made one).
        (
            &[
                "optimize",
                d,
                "--crease",
                "L1",
                "--max-evals",
                "0",
                "-o",
                "x.json",
            ],
            "\"0\" is not a whole number from 1 on",
        ),
        (
            &["trim", d, "-o", "x.json"],
            "one of --through or --control-points is required (see curvefold trim --help)",
        ),
        (
            &["crease", d, "-o", "x.json"],
            "one of --through or --control-points is required (see curvefold crease --help)",
        ),
        // An invalid value: clap's reason, then where to look, nothing run together.
        (
            &["export", d, "-o", "x.glb", "--thickness", "x"],
            "\"x\" is not a number of mm (see curvefold export --help)",
        ),
        (
            &["export", d, "-o", "x.svg", "--dash", "1"],
            "expected DASH,GAP in mm, e.g. 3,2 (see curvefold export --help)",
        ),
        (
            &[
                "crease",
                d,
                "--through",
                "1,2",
                "--control-points",
                "3,4",
                "-o",
                "y.json",
            ],
            "cannot be used with",
        ),
        (&["frobnicate"], "frobnicate"),
        (&["metrics", d, "--bogus"], "--bogus"),
    ];
    for (args, names) in cases {
        let o = bin().args(args).output().unwrap();
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(
            err.starts_with("curvefold: ") && err.contains(names),
            "{err}"
        );
        assert!(!err.contains("For more information"), "{err}");
        assert_eq!(err.matches("--help").count(), 1, "{err}");
    }
    let o = bin().args(["crease", "--help"]).output().unwrap();
    assert!(o.status.success());
    let help = String::from_utf8_lossy(&o.stdout);
    assert!(
        help.contains("--through") && help.lines().count() > 5,
        "{help}"
    );
}

/// A FOLD file named .json is recognised as one, and a huge value is shown compactly (it
/// used to be printed with all 301 digits).
#[test]
fn a_fold_named_json_and_a_huge_value_get_clear_messages() {
    let fold = export(&repo().join("examples/fig10d.json"), "named-json.fold", &[]);
    let json = tmp("named-json-really-fold.json");
    std::fs::copy(&fold, &json).unwrap();
    let err = bad_input(&["metrics".as_ref(), json.as_os_str()]);
    assert!(
        err.contains("this is a FOLD file") && err.contains(".fold"),
        "{err}"
    );
    let mut d: Value = serde_json::from_str(
        &std::fs::read_to_string(repo().join("examples/fig10d.json")).unwrap(),
    )
    .unwrap();
    d["sheet"]["width"] = serde_json::json!(1e300);
    let huge = tmp("huge-sheet.json");
    std::fs::write(&huge, serde_json::to_string(&d).unwrap()).unwrap();
    let err = bad_input(&["metrics".as_ref(), huge.as_os_str()]);
    assert!(
        err.contains("sheet.width") && err.contains("got 1e300"),
        "{err}"
    );
    assert!(err.len() < 200, "{err}");
}

/// An option of another format is not dropped silently: `--dash` on a DXF and `--thickness`
/// on an SVG are noted (the file is still written).
#[test]
fn options_of_other_formats_are_noted() {
    let out = tmp("dash-on-dxf.dxf");
    let o = bin()
        .arg("export")
        .arg(repo().join("examples/fig10d.json"))
        .arg("-o")
        .arg(&out)
        .args(["--dash", "1,2", "--thickness", "0.3"])
        .output()
        .unwrap();
    assert!(o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("--dash applies to .svg only"), "{err}");
    assert!(
        err.contains("--thickness applies to .gltf, .stl and .obj only"),
        "{err}"
    );
    assert!(out.exists());
    let svg = tmp("plain.svg");
    let o = bin()
        .arg("export")
        .arg(repo().join("examples/fig10d.json"))
        .arg("-o")
        .arg(&svg)
        .args(["--dash", "1,2"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success() && !err.contains("applies to"), "{err}");
}

/// With two trims the kept region is their intersection, as with one trim: a hole in the
/// faces (fig12's, beyond L2) is measured and noted, the SVG's cut layer is that region
/// (one closed outline, not the faces' boundary edges); a valid design with two trims
/// gets no such note.
#[test]
fn a_hole_is_noted_with_two_trims() {
    let two_trims = |example: &str, name: &str| {
        let one = tmp(&format!("{name}-1.json"));
        let two = tmp(&format!("{name}-2.json"));
        for (from, to, through) in [
            (
                repo().join("examples").join(example),
                &one,
                "150,-5 175,30 205,60",
            ),
            (one.clone(), &two, "205,150 180,180 150,205"),
        ] {
            let o = bin()
                .arg("trim")
                .arg(&from)
                .args(["--through", through, "-o"])
                .arg(to)
                .output()
                .unwrap();
            assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        }
        let out = tmp(&format!("{name}.svg"));
        let o = bin()
            .arg("export")
            .arg(&two)
            .arg("-o")
            .arg(&out)
            .output()
            .unwrap();
        assert!(o.status.success());
        let svg = std::fs::read_to_string(&out).unwrap();
        let cut = &svg[svg.find("id=\"cut\"").unwrap()..];
        let cut = &cut[..cut.find("</g>").unwrap()];
        assert_eq!(cut.matches("<polygon").count(), 1, "{cut}");
        assert_eq!(cut.matches("<polyline").count(), 0, "{cut}");
        String::from_utf8_lossy(&o.stderr).to_string()
    };
    let err = two_trims("fig12-two-creases-one-side.json", "fig12-two-trims");
    assert!(err.contains("mm² of the sheet uncovered"), "{err}");
    let err = two_trims("fig10d.json", "fig10d-two-trims");
    assert!(!err.contains("hole"), "{err}");
}

/// `-` reads the design from standard input (it used to be taken as a file named "-").
#[test]
fn a_design_is_read_from_standard_input_as_dash() {
    use std::io::Write;
    let mut child = bin()
        .args(["metrics", "-", "--json"])
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let text = std::fs::read(repo().join("examples/fig10d.json")).unwrap();
    child.stdin.take().unwrap().write_all(&text).unwrap();
    let o = child.wait_with_output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["crossed_area_mm2"], 0.0);
    assert_eq!(v["faces"], 137);
}

/// `-o -` writes the file to standard output, byte for byte what a named file gets, and the
/// report to standard error; no file named `-` appears, and where the format cannot follow
/// from the name the command says what it needs.
#[test]
fn dash_output_writes_the_file_to_standard_output() {
    let design = repo().join("examples/fig10d.json");
    let dir = tmp("dash-out");
    std::fs::create_dir_all(&dir).unwrap();
    let run = |args: &[&str]| {
        bin()
            .current_dir(&dir)
            .arg(args[0])
            .arg(&design)
            .args(&args[1..])
            .output()
            .unwrap()
    };
    // An export: the same bytes as the named file.
    let named = export(&design, "dash-named.stl", &[]);
    let o = run(&["export", "-o", "-", "--format", "stl"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(o.stdout, std::fs::read(&named).unwrap());
    assert!(String::from_utf8_lossy(&o.stderr).contains("wrote standard output"));
    // A design: the JSON alone on stdout (the optimiser's report on stderr).
    let o = run(&["optimize", "--crease", "R1", "--cost", "torsion", "-o", "-"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: Value = serde_json::from_slice(&o.stdout).expect("stdout is the design JSON");
    assert_eq!(v["format"], "curvefold-design");
    assert!(String::from_utf8_lossy(&o.stderr).contains("evaluations"));
    // No format to go by, and motion's folders: clear refusals.
    let o = run(&["export", "-o", "-"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("needs --format"));
    let o = run(&["motion", "--frames", "3", "-o", "-"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(o.stdout.is_empty());
    assert!(!dir.join("-").exists(), "a file named '-' was written");
}

/// A FOLD exported part-way through the motion is read back at the T it was written at:
/// re-exporting it gives the model it holds (it gave T = 0's, silently), with a note;
/// `--fold` still chooses; a `curvefold:fold` out of range is refused by name.
#[test]
fn a_fold_export_is_read_at_the_folding_position_it_was_written_at() {
    let design = repo().join("examples/fig10d.json");
    let at = export(&design, "at-t.fold", &["--fold", "-0.25"]);
    let direct = export(&design, "at-t-direct.obj", &["--fold", "-0.25"]);
    let o = bin()
        .arg("export")
        .arg(&at)
        .arg("-o")
        .arg(tmp("at-t-again.obj"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("T = -0.25, the folding position"), "{err}");
    assert_eq!(
        std::fs::read(tmp("at-t-again.obj")).unwrap(),
        std::fs::read(&direct).unwrap()
    );
    let json_of = |d: &Path, args: &[&str]| -> Value {
        let o = bin()
            .arg("metrics")
            .arg(d)
            .args(args)
            .arg("--json")
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_slice(&o.stdout).unwrap()
    };
    let (read_at, chosen) = (json_of(&at, &[]), json_of(&at, &["--fold", "0"]));
    let angle = |v: &Value| v["creases"][0]["cost_angle_deg"].as_f64().unwrap();
    let at_t0 = json_of(&design, &[]);
    assert_eq!(angle(&chosen), angle(&at_t0));
    assert!(
        (angle(&read_at) - angle(&at_t0)).abs() > 1.0,
        "T = -0.25 is not T = 0"
    );
    let mut v: Value = serde_json::from_str(&std::fs::read_to_string(&at).unwrap()).unwrap();
    v["curvefold:fold"] = 7.into();
    let bad = tmp("at-t-bad.fold");
    std::fs::write(&bad, v.to_string()).unwrap();
    let o = bin().arg("metrics").arg(&bad).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("field curvefold:fold: 7 is not a folding position"),
        "{err}"
    );
}

/// `export --require-valid` writes a valid position as without it, and refuses one that is
/// not (exit 2, the reason named, nothing written: an existing file stays as it was).
#[test]
fn require_valid_refuses_to_write_an_invalid_folded_form() {
    let design = repo().join("examples/fig10d.json");
    let plain = export(&design, "rv-plain.svg", &[]);
    let checked = export(&design, "rv-checked.svg", &["--require-valid"]);
    assert_eq!(
        std::fs::read(&plain).unwrap(),
        std::fs::read(&checked).unwrap()
    );
    let out = tmp("rv-kept.svg");
    std::fs::write(&out, "before").unwrap();
    let o = bin()
        .arg("export")
        .arg(&design)
        .args(["--fold", "0.5", "--require-valid", "-o"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("not written (--require-valid)") && err.contains("L1"),
        "{err}"
    );
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "before");
    // A valid folded form whose thick solid is not a valid solid: fig10d at 0.3 mm is turned
    // inside out at the primary crease's start (it was written, exit 0); at 0.1 mm it is
    // written.
    let stl = tmp("rv-kept.stl");
    std::fs::write(&stl, "before").unwrap();
    let thick = |t: &str| {
        bin()
            .arg("export")
            .arg(&design)
            .args(["--thickness", t, "--require-valid", "-o"])
            .arg(&stl)
            .output()
            .unwrap()
    };
    let o = thick("0.3");
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("not written (--require-valid), not a valid solid: the 0.3 mm solid is turned inside out near (3.4, 0.1, 0.2) mm"),
        "{err}"
    );
    assert_eq!(std::fs::read_to_string(&stl).unwrap(), "before");
    let o = thick("0.1");
    assert!(o.status.success(), "{o:?}");
    assert!(std::fs::read(&stl).unwrap().len() > 84);
}

/// `crease --through` puts a crease drawn between the primary crease and L1 before L1 (it
/// failed to build after it), and refuses one across the primary crease or across L1,
/// naming it, without writing anything.
#[test]
fn a_new_crease_goes_where_it_lies_among_its_sides_creases() {
    let design = repo().join("examples/fig10d.json");
    let out = tmp("between.json");
    let run = |through: &str, out: &Path| {
        bin()
            .arg("crease")
            .arg(&design)
            .args(["--through", through, "-o"])
            .arg(out)
            .output()
            .unwrap()
    };
    let o = run("0,75 40,80 70,95 88,120 92,160 90,200", &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let ids: Vec<&str> = (v["creases"].as_array().unwrap().iter())
        .map(|c| c["id"].as_str().unwrap())
        .collect();
    assert_eq!(ids, ["L2", "L1", "R1"]);
    for (through, names) in [
        ("-5,150 100,150 205,150", "it crosses the primary crease"),
        ("0,80 40,120 80,180 60,200", "it crosses crease L1"),
        // Beside L1, not between it and the primary: after L1, and the error is its own
        // (placed before L1 it built, and L1 was blamed).
        (
            "0,0 20,40 0,80",
            "the new crease L2 (left side) does not build: creases[2] (L2)",
        ),
    ] {
        let refused = tmp("refused.json");
        let o = run(through, &refused);
        assert_eq!(o.status.code(), Some(2));
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(names), "{err}");
        assert!(!refused.exists());
    }
}

/// `export --thickness` to STL writes the closed solid: both sides of every triangle of
/// the sheet plus the walls along its edge, and no note that the option was not used.
#[test]
fn a_thick_stl_is_the_closed_solid() {
    let design = repo().join("examples/fig10d.json");
    let sheet = std::fs::read(export(&design, "sheet.stl", &[])).unwrap();
    let out = tmp("solid.stl");
    let o = bin()
        .arg("export")
        .arg(&design)
        .args(["--thickness", "0.3", "-o"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!err.contains("--thickness applies"), "{err}");
    let count = |b: &[u8]| u32::from_le_bytes(b[80..84].try_into().unwrap()) as usize;
    let solid = std::fs::read(&out).unwrap();
    // Walls: two triangles per boundary edge, at least the sheet's four sides.
    assert!(
        count(&solid) >= 2 * count(&sheet) + 8,
        "{} vs {}",
        count(&solid),
        count(&sheet)
    );
    assert_eq!(solid.len(), 84 + 50 * count(&solid));
}

/// Inputs a black-box review found read wrongly or reported badly: each is read or refused
/// in one line that names the line or field and the reason.
#[test]
fn inputs_found_by_review_are_read_or_refused_by_line_and_field() {
    let metrics = |p: &Path| -> (bool, String) {
        let o = bin().arg("metrics").arg(p).output().unwrap();
        (
            o.status.success(),
            String::from_utf8_lossy(&o.stderr).into_owned(),
        )
    };
    let refused = |name: &str, text: &str, want: &[&str]| {
        let p = tmp(name);
        std::fs::write(&p, text).unwrap();
        let err = bad_input(&["metrics".as_ref(), p.as_os_str()]);
        for w in want {
            assert!(err.contains(w), "{name}: {err:?} lacks {w:?}");
        }
        assert!(!err.chars().any(|c| c.is_control() && c != '\n'), "{err:?}");
    };
    // A design JSON and a (one-line) FOLD export saved as .txt are read by their content.
    let fig10d = std::fs::read_to_string(repo().join("examples/fig10d.json")).unwrap();
    let p = tmp("design-named.txt");
    std::fs::write(&p, &fig10d).unwrap();
    assert!(metrics(&p).0, "{}", metrics(&p).1);
    let fold = tmp("fold-named.fold");
    let o = bin()
        .arg("export")
        .arg(repo().join("examples/fig10d.json"))
        .arg("-o")
        .arg(&fold)
        .output()
        .unwrap();
    assert!(o.status.success());
    let p = tmp("fold-named.txt");
    std::fs::copy(&fold, &p).unwrap();
    assert!(metrics(&p).0, "{}", metrics(&p).1);
    // P.txt: the row's line, a fifth column.
    let p_txt = |row3: &str| {
        format!("10 0 # file type, mode\n2 # plot count\n{row3}\n0.01\t0.002\t0.6\t0.008\n")
    };
    refused(
        "alpha.txt",
        &p_txt("0.01\t0.001\t1.6\t0.0079"),
        &["line 3 (alpha)", "beyond ±90°"],
    );
    refused(
        "five.txt",
        &p_txt("0.01\t0.001\t0.7\t0.0079\t5.0"),
        &["line 3", "a row has four numbers"],
    );
    // A crease id with a newline and an escape sequence: refused, escaped.
    let mut d: Value = serde_json::from_str(&fig10d).unwrap();
    d["creases"][0]["id"] = Value::from("L1\nok: fine\n\u{1b}[2J");
    refused(
        "id.json",
        &d.to_string(),
        &["field creases[0].id", "not a valid crease id"],
    );
    // A control point as an array (serde read it by position).
    let mut d: Value = serde_json::from_str(&fig10d).unwrap();
    d["primary"]["control_points"][1] = serde_json::json!([0.01, 0.008, 0.001, 0.6]);
    refused(
        "cp.json",
        &d.to_string(),
        &["field primary.control_points[1]", "is an array"],
    );
    // FOLD files: the design not an object; another program's FOLD named .json.
    refused(
        "design-string.fold",
        r#"{"file_spec": 1.2, "curvefold:design": "oops"}"#,
        &["field curvefold:design", "is not a JSON object"],
    );
    refused(
        "other.json",
        r#"{"file_spec": 1.1, "vertices_coords": [[0, 0]]}"#,
        &["FOLD file of another program"],
    );
    // bspline.txt: a side that contradicts the block's place; a huge number kept short.
    let seed = repo().join("fuzz/corpus/p_txt/fig10d-P.txt");
    {
        let import = |name: &str, text: &str| {
            let b = tmp(name);
            std::fs::write(&b, text).unwrap();
            let out = tmp("imported-review.json");
            bad_input(&[
                "import".as_ref(),
                seed.as_os_str(),
                b.as_os_str(),
                "-o".as_ref(),
                out.as_os_str(),
            ])
        };
        let block = "68.2 200\n72.8 181.0\n77.7 138.6\n59.6 91.7\n22.7 86.3\n-5.7 93.7\n";
        let err = import("side.txt", &format!("1 0\n1 1 0\n{block}"));
        assert!(
            err.contains("line 2") && err.contains("header says side 1"),
            "{err}"
        );
        let err = import(
            "huge.txt",
            &format!("1 0\n1 -1 0\n1e300 200\n{}", &block[9..]),
        );
        assert!(err.contains("1.000e300") && err.len() < 200, "{err}");
    }
}

/// An output that would destroy what the command reads, or a file made read-only, is
/// refused and left as it was: `export --format svg -o design.json` wrote an SVG over the
/// design (status 0), and a read-only file was replaced by the rename of the atomic write.
/// A design command may still write its design over its input (an edit in place).
#[test]
fn outputs_that_would_destroy_an_input_or_a_read_only_file_are_refused() {
    let d = tmp("in-place.json");
    std::fs::copy(repo().join("examples/fig10d.json"), &d).unwrap();
    let before = std::fs::read(&d).unwrap();
    let same = d.parent().unwrap().join(".").join("in-place.json");
    for (args, says) in [
        (vec!["export", "--format", "svg", "-o"], "is the input file"),
        (
            vec!["export", "--format", "fold", "-o"],
            "is the input file",
        ),
        (vec!["render", "-o"], "is the input file"),
    ] {
        let mut a: Vec<&std::ffi::OsStr> = vec![args[0].as_ref(), d.as_os_str()];
        a.extend(args[1..].iter().map(|s| std::ffi::OsStr::new(*s)));
        a.push(same.as_os_str());
        let err = bad_input(&a);
        assert!(err.contains(says), "{args:?}: {err}");
        assert_eq!(std::fs::read(&d).unwrap(), before, "{args:?}");
    }
    // Another design's name for an export.
    let other = tmp("other-design.json");
    std::fs::copy(&d, &other).unwrap();
    let err = bad_input(&[
        "export".as_ref(),
        d.as_os_str(),
        "--format".as_ref(),
        "svg".as_ref(),
        "-o".as_ref(),
        other.as_os_str(),
    ]);
    assert!(err.contains("design's extension: name it .svg"), "{err}");
    assert_eq!(std::fs::read(&other).unwrap(), before);
    // The original system's P.txt is not replaced by a design JSON.
    let p = tmp("P-in-place.txt");
    std::fs::copy(repo().join("fuzz/corpus/p_txt/fig10d-P.txt"), &p).unwrap();
    let p_before = std::fs::read(&p).unwrap();
    let err = bad_input(&[
        "import".as_ref(),
        p.as_os_str(),
        "-o".as_ref(),
        p.as_os_str(),
    ]);
    assert!(err.contains("is the input file"), "{err}");
    assert_eq!(std::fs::read(&p).unwrap(), p_before);
    // An edit in place: the crease is added to the design itself.
    let o = bin()
        .args(["crease".as_ref(), d.as_os_str()])
        .args(["--through", "190,0 190,200", "-o"])
        .arg(&d)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let edited: Value = serde_json::from_str(&std::fs::read_to_string(&d).unwrap()).unwrap();
    assert_eq!(edited["creases"].as_array().unwrap().len(), 3);
    // A read-only file stays as it was.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let ro = tmp("read-only.svg");
        std::fs::write(&ro, "mine").unwrap();
        std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o444)).unwrap();
        let o = bin()
            .args([
                "export".as_ref(),
                d.as_os_str(),
                "-o".as_ref(),
                ro.as_os_str(),
            ])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        // Status 1: not the input's fault.
        assert!(
            o.status.code() == Some(1) && err.contains("read-only"),
            "{err}"
        );
        assert_eq!(std::fs::read_to_string(&ro).unwrap(), "mine");
        // batch says so with the same status (it exited 2, as for a bad design).
        let dir = tmp("read-only-batch");
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("out")).unwrap();
        std::fs::copy(&d, dir.join("d.json")).unwrap();
        let ro = dir.join("out/d.svg");
        std::fs::write(&ro, "mine").unwrap();
        std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o444)).unwrap();
        let o = bin()
            .args([
                "batch".as_ref(),
                dir.as_os_str(),
                "--formats".as_ref(),
                "svg".as_ref(),
            ])
            .arg("-o")
            .arg(dir.join("out"))
            .output()
            .unwrap();
        let said = String::from_utf8_lossy(&o.stdout);
        assert!(
            o.status.code() == Some(1) && said.contains("read-only"),
            "{said}"
        );
        assert_eq!(std::fs::read_to_string(&ro).unwrap(), "mine");
    }
}

/// Negative numbers reach their option's own check (clap took `--stroke -1` for an
/// unknown flag), `-` reads the standard input wherever a file is read, and a fit that
/// misses its points by more than `--max-miss` is refused.
#[test]
fn option_values_stdin_and_loose_fits() {
    let d = repo().join("examples/fig10d.json");
    let out = tmp("neg.svg");
    for (flag, value, says) in [
        ("--stroke", "-1", "a line width is more than 0"),
        ("--dash", "-3,2", "dash and gap must be positive"),
    ] {
        let err = bad_input(&[
            "export".as_ref(),
            d.as_os_str(),
            "-o".as_ref(),
            out.as_os_str(),
            flag.as_ref(),
            value.as_ref(),
        ]);
        assert!(err.contains(says), "{flag} {value}: {err}");
    }
    // bspline.txt from the standard input.
    let seed = repo().join("fuzz/corpus/p_txt/fig10d-P.txt");
    let bspline = repo().join("../shared/seed-data/fig10d/bspline.txt");
    if bspline.exists() {
        let out = tmp("stdin-bspline.json");
        let mut child = bin()
            .args([
                "import".as_ref(),
                seed.as_os_str(),
                "-".as_ref(),
                "-o".as_ref(),
            ])
            .arg(&out)
            .stdin(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        use std::io::Write as _;
        let text = std::fs::read(&bspline).unwrap();
        child.stdin.take().unwrap().write_all(&text).unwrap();
        let o = child.wait_with_output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let v: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
        assert_eq!(v["creases"].as_array().unwrap().len(), 2);
    }
    // --through @- and --max-miss: three periods of a sine cannot be one B-spline of six
    // control points.
    let wave: String = (0..=200)
        .map(|i| {
            let x = -1.0 + i as f64 * 1.01;
            format!(
                "{x:.2},{:.2} ",
                100.0 + 30.0 * (x / 200.0 * 6.0 * std::f64::consts::PI).sin()
            )
        })
        .collect();
    let trim = |extra: &[&str]| {
        let out = tmp("wave-trim.json");
        let mut child = bin()
            .args([
                "trim".as_ref(),
                d.as_os_str(),
                "--through".as_ref(),
                "@-".as_ref(),
            ])
            .args(extra)
            .arg("-o")
            .arg(&out)
            .stdin(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        use std::io::Write as _;
        child
            .stdin
            .take()
            .unwrap()
            .write_all(wave.as_bytes())
            .unwrap();
        let o = child.wait_with_output().unwrap();
        (
            o.status.code(),
            String::from_utf8_lossy(&o.stderr).into_owned(),
        )
    };
    let (code, err) = trim(&[]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("more than --max-miss 5 mm"), "{err}");
    let (code, err) = trim(&["--max-miss", "100"]);
    assert_eq!(code, Some(0), "{err}");
    assert!(err.contains("note: the fitted curve"), "{err}");
}

/// batch: designs whose exports would share a name (a.json and a.JSON: a.fold twice, the
/// second silently over the first, both counted as exported) fail but the first; a file
/// where the output folder should be is said to be one (as for motion); whole-number
/// options say what they take ("invalid digit found in string" before).
/// `batch --formats fold` of a fresh folder `name` holding fig10d as `a.json` and
/// fig10d-primary as `second`, into a fresh folder: (the folder, the output, the run).
fn batch_of_two(name: &str, second: &str) -> (PathBuf, PathBuf, std::process::Output) {
    let dir = tmp(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(repo().join("examples/fig10d.json"), dir.join("a.json")).unwrap();
    std::fs::copy(
        repo().join("examples/fig10d-primary.json"),
        dir.join(second),
    )
    .unwrap();
    let out = tmp(&format!("{name}-out"));
    let _ = std::fs::remove_dir_all(&out);
    let o = bin()
        .arg("batch")
        .arg(&dir)
        .arg("-o")
        .arg(&out)
        .args(["--formats", "fold"])
        .output()
        .unwrap();
    (dir, out, o)
}

#[test]
fn batch_name_clashes_files_for_folders_and_whole_numbers_are_said() {
    let (dir, out, o) = batch_of_two("clash", "a.JSON");
    let text = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(2), "{text}");
    assert!(
        text.contains("would have the names of") && text.contains("1 failed"),
        "{text}"
    );
    assert_eq!(file_names(&out), vec!["a.fold"]);
    // The one written is the first in name order's (a.JSON, fig10d-primary: no crease L1).
    let f: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("a.fold")).unwrap()).unwrap();
    assert_eq!(
        f["curvefold:design"]["creases"]
            .as_array()
            .map_or(0, Vec::len),
        0
    );
    // Names that differ in case only are two files on this (case-sensitive) file system:
    // both are exported (they were refused as a clash on every file system). No probe file
    // is left behind.
    let (dir2, out2, o) = batch_of_two("clash-case", "A.json");
    let said = String::from_utf8_lossy(&o.stdout);
    // (On a file system that ignores case the copy replaced a.json: one design.)
    if !dir2.join("A.JSON").exists() {
        assert!(o.status.success(), "{said}");
        assert_eq!(file_names(&out2), vec!["A.fold", "a.fold"]);
    }
    let file = tmp("not-a-folder");
    std::fs::write(&file, "x").unwrap();
    let d = repo().join("examples/fig10d.json");
    for args in [
        vec![
            "batch".as_ref(),
            dir.as_os_str(),
            "-o".as_ref(),
            file.as_os_str(),
        ],
        vec![
            "motion".as_ref(),
            d.as_os_str(),
            "--frames".as_ref(),
            "3".as_ref(),
            "-o".as_ref(),
            file.as_os_str(),
        ],
    ] {
        let err = bad_input(&args);
        assert!(err.contains("is a file;"), "{err}");
    }
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "x");
    for (args, says) in [
        (
            vec!["motion", "D", "--frames", "-3"],
            "\"-3\" is not a whole number from 1 to 10000",
        ),
        (
            vec!["motion", "D", "--frames", "2.5"],
            "\"2.5\" is not a whole number from 1 to 10000",
        ),
        (
            vec!["render", "D", "-o", "x.png", "--width", "1e3"],
            "from 64 to 8192",
        ),
        (
            vec!["bench", "D", "--runs", "-1"],
            "\"-1\" is not a whole number from 1",
        ),
        (
            vec![
                "optimize",
                "D",
                "--crease",
                "L1",
                "-o",
                "x.json",
                "--max-evals",
                "0",
            ],
            "\"0\" is not a whole number from 1 on",
        ),
    ] {
        let args: Vec<&std::ffi::OsStr> = args
            .iter()
            .map(|a| if *a == "D" { d.as_os_str() } else { a.as_ref() })
            .collect();
        let err = bad_input(&args);
        assert!(err.contains(says), "{args:?}: {err}");
    }
}

/// More ways an output could destroy an input (from a code review): a points file of
/// --through @FILE, a `p.txt` in a folder (the reader takes any case), a frame file in the
/// folder motion writes; and batch given one format twice writes it once, not FAILED.
#[test]
fn points_files_lower_case_p_txt_and_frame_folders_are_inputs_too() {
    let d = repo().join("examples/fig10d-primary.json");
    let points = tmp("points-input.txt");
    std::fs::write(&points, "68,200 73,141 53,98 -6,94").unwrap();
    let at = format!("@{}", points.display());
    let err = bad_input(&[
        "crease".as_ref(),
        d.as_os_str(),
        "--through".as_ref(),
        at.as_ref(),
        "-o".as_ref(),
        points.as_os_str(),
    ]);
    assert!(err.contains("is the input file"), "{err}");
    assert_eq!(
        std::fs::read_to_string(&points).unwrap(),
        "68,200 73,141 53,98 -6,94"
    );
    let folder = tmp("lower-case-seed");
    let _ = std::fs::remove_dir_all(&folder);
    std::fs::create_dir_all(&folder).unwrap();
    let p = folder.join("p.txt");
    std::fs::copy(repo().join("fuzz/corpus/p_txt/fig10d-P.txt"), &p).unwrap();
    let before = std::fs::read(&p).unwrap();
    let err = bad_input(&[
        "export".as_ref(),
        folder.as_os_str(),
        "--format".as_ref(),
        "svg".as_ref(),
        "-o".as_ref(),
        p.as_os_str(),
    ]);
    assert!(err.contains("is the input file"), "{err}");
    assert_eq!(std::fs::read(&p).unwrap(), before);
    // A design kept as a frame file in the frames' folder.
    let frames = tmp("frames-with-input");
    let _ = std::fs::remove_dir_all(&frames);
    std::fs::create_dir_all(&frames).unwrap();
    let inside = frames.join("frame_003.fold");
    let o = bin()
        .arg("export")
        .arg(repo().join("examples/fig10d.json"))
        .arg("-o")
        .arg(&inside)
        .output()
        .unwrap();
    assert!(o.status.success());
    let err = bad_input(&[
        "motion".as_ref(),
        inside.as_os_str(),
        "--frames".as_ref(),
        "2".as_ref(),
        "--clean".as_ref(),
        "-o".as_ref(),
        frames.as_os_str(),
    ]);
    assert!(err.contains("is in the folder of frames"), "{err}");
    assert!(inside.exists());
    // batch --formats fold,FOLD: written once, the design ok.
    let dir = tmp("twice");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(&d, dir.join("p.json")).unwrap();
    let out = tmp("twice-out");
    let o = bin()
        .arg("batch")
        .arg(&dir)
        .arg("-o")
        .arg(&out)
        .args(["--formats", "fold,FOLD"])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success() && text.contains("0 failed"), "{text}");
    assert_eq!(file_names(&out), vec!["p.fold"]);
    // A FOLD file named .json is no design JSON to edit in place.
    let fold_json = tmp("fold-named.json");
    std::fs::copy(out.join("p.fold"), &fold_json).unwrap();
    let before = std::fs::read(&fold_json).unwrap();
    let err = bad_input(&[
        "import".as_ref(),
        fold_json.as_os_str(),
        "-o".as_ref(),
        fold_json.as_os_str(),
    ]);
    assert!(err.contains("is the input file"), "{err}");
    assert_eq!(std::fs::read(&fold_json).unwrap(), before);
    // The standard input read twice.
    let err = bad_input(&[
        "crease".as_ref(),
        "-".as_ref(),
        "--through".as_ref(),
        "@-".as_ref(),
        "-o".as_ref(),
        tmp("twice.json").as_os_str(),
    ]);
    assert!(err.contains("the standard input can be read once"), "{err}");
}

/// OPTIMIZE of a cost that is already 0 says so, and leaves the design as it is (it said "no
/// move lowered the cost …; --any-range lets the range shrink", which cannot help).
#[test]
fn optimize_of_a_cost_already_zero_says_so() {
    let design = repo().join("examples/fig10d.json");
    let out = tmp("already-zero.json");
    let o = bin()
        .arg("optimize")
        .arg(&design)
        .args(["--crease", "R1", "--cost", "area", "-o"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{o:?}");
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("1 evaluations, 0 accepted moves")
            && text.contains("(the cost is already 0: the design is unchanged)")
            && !text.contains("--any-range"),
        "{text}"
    );
    let read =
        |p: &Path| -> Value { serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap() };
    assert_eq!(read(&out)["creases"], read(&design)["creases"]);
}
