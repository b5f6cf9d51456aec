//! Cross-check of our FOLD output with the reference JavaScript library (edemaine's FOLD,
//! npm `fold@0.12`): the library loads each exported file and reports its counts, rebuilds
//! the faces from the crease pattern's edges and the edges from our faces. The npm install is
//! cached under target/tmp, so reruns take about a second. Skipped (with a message) only
//! when `node` or `npm` is missing.

mod common;

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

const SCRIPT: &str = r#"
const FOLD = require('fold');
const f = JSON.parse(require('fs').readFileSync(process.argv[2], 'utf8'));
const out = {
  vertices: FOLD.filter.numVertices(f),
  edges: FOLD.filter.numEdges(f),
  faces: FOLD.filter.numFaces(f),
  mountain: FOLD.filter.mountainEdges(f).length,
  valley: FOLD.filter.valleyEdges(f).length,
  boundary: FOLD.filter.boundaryEdges(f).length,
  flat: FOLD.filter.flatEdges(f).length,
  frames: (f.file_frames || []).length,
};
// The faces of the crease pattern's planar graph, found by the library from the edges alone.
const g = {vertices_coords: f.vertices_coords, edges_vertices: f.edges_vertices};
FOLD.convert.edges_vertices_to_faces_vertices(g);
const key = (a) => { const m = a.indexOf(Math.min(...a)); return a.slice(m).concat(a.slice(0, m)).join(','); };
const lib = new Set(g.faces_vertices.map(key));
out.faces_from_edges = g.faces_vertices.length;
// The library walks faces counter-clockwise in the raw coordinates (y up), as the spec
// orders them; ours are too (the sheet turned over the x axis, y up, its front towards +z).
out.our_faces_found = f.faces_vertices.filter((fv) => lib.has(key(fv))).length;
out.our_faces_found_reversed = f.faces_vertices.filter((fv) => lib.has(key(fv.slice().reverse()))).length;
// The edges implied by our faces.
const h = {faces_vertices: f.faces_vertices};
FOLD.convert.faces_vertices_to_edges(h);
out.edges_from_faces = h.edges_vertices.length;
console.log(JSON.stringify(out));
"#;

fn have(tool: &str) -> bool {
    Command::new(tool)
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success())
}

/// The folder with `node_modules/fold` (installed on first use).
fn fold_js() -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("fold-js-0.12");
    if !dir.join("node_modules/fold/package.json").exists() {
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("package.json"), "{\"private\": true}\n").unwrap();
        let o = Command::new("npm")
            .args(["install", "--no-audit", "--no-fund", "--prefix"])
            .arg(&dir)
            .arg("fold@0.12")
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "npm install fold@0.12 failed: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
    std::fs::write(dir.join("check.js"), SCRIPT).unwrap();
    dir
}

fn tmp(name: &str) -> PathBuf {
    common::tmp_in("curvefold-fold-js", name)
}

fn curvefold(args: &[&str], out: &Path) {
    let o = Command::new(env!("CARGO_BIN_EXE_curvefold"))
        .args(args)
        .arg("-o")
        .arg(out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

fn library_counts(js: &Path, file: &Path) -> Value {
    let o = Command::new("node")
        .arg(js.join("check.js"))
        .arg(file)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "{}: {}",
        file.display(),
        String::from_utf8_lossy(&o.stderr)
    );
    serde_json::from_slice(&o.stdout).unwrap()
}

#[test]
fn the_fold_library_reads_our_files_alike() {
    if !have("node") || !have("npm") {
        eprintln!(
            "SKIPPED: node or npm is not installed, so the FOLD JavaScript cross-check cannot run"
        );
        return;
    }
    let js = fold_js();
    let examples = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let mut names: Vec<String> = std::fs::read_dir(&examples)
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.ends_with(".json"))
        .collect();
    names.sort();
    assert!(names.len() >= 4);
    for name in &names {
        let design = examples.join(name);
        let o = Command::new(env!("CARGO_BIN_EXE_curvefold"))
            .arg("metrics")
            .arg(&design)
            .arg("--json")
            .output()
            .unwrap();
        let metrics: Value = serde_json::from_slice(&o.stdout).unwrap();
        let crossing = metrics["crossed_area_mm2"].as_f64().unwrap() > 0.0;
        let out = tmp(&name.replace(".json", ".fold"));
        curvefold(&["export", design.to_str().unwrap()], &out);
        let ours: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
        let lib = library_counts(&js, &out);
        let n = |k: &str| ours[k].as_array().unwrap().len() as u64;
        let count = |a: &str| {
            ours["edges_assignment"]
                .as_array()
                .unwrap()
                .iter()
                .filter(|x| *x == a)
                .count() as u64
        };
        assert_eq!(lib["vertices"], n("vertices_coords"), "{name}: {lib}");
        assert_eq!(lib["edges"], n("edges_vertices"), "{name}: {lib}");
        assert_eq!(lib["faces"], n("faces_vertices"), "{name}: {lib}");
        for (k, a) in [
            ("mountain", "M"),
            ("valley", "V"),
            ("boundary", "B"),
            ("flat", "F"),
        ] {
            assert_eq!(lib[k], count(a), "{name}: {k}: {lib}");
        }
        assert_eq!(lib["frames"], 1, "{name}");
        // Our faces imply exactly our edges.
        assert_eq!(
            lib["edges_from_faces"],
            n("edges_vertices"),
            "{name}: {lib}"
        );
        // Without crossed rulings the crease pattern is a planar graph whose faces are ours.
        // fig10d's R1 far rulings cross (4827 mm², see `curvefold metrics`), so there the
        // library finds fewer faces.
        if crossing {
            assert!(
                lib["our_faces_found"].as_u64() < Some(n("faces_vertices")),
                "{name}: {lib}"
            );
        } else {
            // The library gives an edge shorter than 1e-3 (its geom.EPS = 1e-6 on the squared
            // length) no direction, so it cannot walk the faces at its ends: those faces
            // aside, it finds exactly ours. (OPTIMIZE can stop with two ruling ends 0.5 µm
            // apart on the sheet's edge, as in fig10e-optimized.)
            let xy = |v: &Value| {
                let p = &ours["vertices_coords"][v.as_u64().unwrap() as usize];
                (p[0].as_f64().unwrap(), p[1].as_f64().unwrap())
            };
            let short: Vec<(u64, u64)> = ours["edges_vertices"]
                .as_array()
                .unwrap()
                .iter()
                .filter(|e| {
                    let (a, b) = (xy(&e[0]), xy(&e[1]));
                    (a.0 - b.0).hypot(a.1 - b.1) < 1e-3
                })
                .map(|e| (e[0].as_u64().unwrap(), e[1].as_u64().unwrap()))
                .collect();
            let touching = ours["faces_vertices"]
                .as_array()
                .unwrap()
                .iter()
                .filter(|f| {
                    let f: Vec<u64> = f
                        .as_array()
                        .unwrap()
                        .iter()
                        .map(|v| v.as_u64().unwrap())
                        .collect();
                    short.iter().any(|(a, b)| f.contains(a) || f.contains(b))
                })
                .count() as u64;
            assert!(
                touching <= 4,
                "{name}: {touching} faces at sub-micron edges"
            );
            if touching == 0 {
                assert_eq!(
                    lib["faces_from_edges"],
                    n("faces_vertices"),
                    "{name}: {lib}"
                );
            }
            // None clockwise: every face is in the spec's (and the library's) orientation.
            if touching == 0 {
                assert_eq!(lib["our_faces_found_reversed"], 0, "{name}: {lib}");
            }
            let found = lib["our_faces_found"].as_u64().unwrap();
            assert!(
                found >= n("faces_vertices") - touching && found <= n("faces_vertices"),
                "{name}: {lib}, {touching} faces at sub-micron edges"
            );
        }
    }
    // A motion file: the library sees the crease pattern and one frame per position.
    let anim = tmp("motion.fold");
    let d = examples.join("fig10d-primary.json");
    curvefold(&["motion", d.to_str().unwrap(), "--frames", "5"], &anim);
    let lib = library_counts(&js, &anim);
    assert_eq!(lib["frames"], 5, "{lib}");
    assert_eq!(lib["faces_from_edges"], lib["faces"], "{lib}");
}
