//! The glTF and DXF outputs of `curvefold export` and `curvefold motion` (their contents are
//! read back with real readers in curvefold-formats' tests; here: the CLI contract).

mod common;

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_curvefold"))
}

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name)
}

fn tmp(name: &str) -> PathBuf {
    common::tmp_in("curvefold-cli-formats", name)
}

fn run(args: &[&str], out: &Path) -> Output {
    bin().args(args).arg("-o").arg(out).output().unwrap()
}

fn ok(o: &Output) {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

fn json(p: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

#[test]
fn export_gltf_a_surface_or_a_solid() {
    let d = example("fig10d.json");
    let d = d.to_str().unwrap();
    let one = tmp("d.gltf");
    ok(&run(&["export", d], &one));
    let g = json(&one);
    assert_eq!(g["asset"]["version"], "2.0");
    assert_eq!(g["asset"]["extras"]["unit"], "m");
    assert_eq!(g["materials"].as_array().unwrap().len(), 1);
    assert_eq!(g["materials"][0]["doubleSided"], true);
    assert!(
        g["buffers"][0]["uri"]
            .as_str()
            .unwrap()
            .starts_with("data:application/octet-stream;base64,")
    );
    let two = tmp("d2.gltf");
    ok(&run(
        &["export", d, "--thickness", "0.3", "--fold", "0.2"],
        &two,
    ));
    let g = json(&two);
    // The solid: its front, its back and the walls along the sheet's edge.
    assert_eq!(g["materials"].as_array().unwrap().len(), 3);
    assert_eq!(g["materials"][2]["name"], "paper edge");
    assert_eq!(g["meshes"][0]["primitives"].as_array().unwrap().len(), 3);
    assert_eq!(g["asset"]["extras"]["thickness_mm"], 0.3);
    // A bad thickness is bad input, and the old file stays.
    let before = std::fs::read(&two).unwrap();
    let o = run(&["export", d, "--thickness", "-1"], &two);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(std::fs::read(&two).unwrap(), before);
}

#[test]
fn export_dxf_has_the_four_layers() {
    let d = example("fig10d.json");
    let out = tmp("d.dxf");
    ok(&run(&["export", d.to_str().unwrap()], &out));
    let text = std::fs::read_to_string(&out).unwrap();
    for layer in ["CUT", "MOUNTAIN", "VALLEY", "RULINGS"] {
        assert!(text.lines().any(|l| l.trim() == layer), "no layer {layer}");
    }
    assert!(text.lines().filter(|l| l.trim() == "LINE").count() > 100);
}

#[test]
fn motion_gltf_is_one_animation() {
    let d = example("fig10d-primary.json");
    let d = d.to_str().unwrap();
    // Near the flat sheet the faces stay the same: morph targets.
    let out = tmp("m.gltf");
    ok(&run(
        &["motion", d, "--frames", "5", "--from", "-1", "--to", "-0.7"],
        &out,
    ));
    let g = json(&out);
    let prim = &g["meshes"][0]["primitives"][0];
    assert_eq!(prim["targets"].as_array().unwrap().len(), 5);
    let s = &g["animations"][0]["samplers"][0];
    assert_eq!(
        g["accessors"][s["input"].as_u64().unwrap() as usize]["count"],
        5
    );
    assert_eq!(
        g["animations"][0]["channels"][0]["target"]["path"],
        "weights"
    );
    // The whole motion changes faces: one node per frame, switched by scale.
    let out = tmp("m2.gltf");
    ok(&run(
        &["motion", d, "--frames", "6", "--thickness", "0.2"],
        &out,
    ));
    let g = json(&out);
    assert_eq!(g["meshes"].as_array().unwrap().len(), 6);
    let ch = g["animations"][0]["channels"].as_array().unwrap();
    assert_eq!(ch.len(), 6);
    assert!(ch.iter().all(|c| c["target"]["path"] == "scale"));
    assert_eq!(g["asset"]["extras"]["frames"], 6);
}
