//! TRIM mode in the GUI (paper §3.2.3, Fig. 8), driven through the widgets with
//! egui_kittest: a stroke across a sheet corner cuts it off, REMOVE TRIM and undo, and a
//! stroke that does not reach the sheet's edge shows the engine's error.

use curvefold_engine::Design;
use curvefold_gui::app::{FOLD, REMOVE_TRIM, TRIM};
use curvefold_gui::trims::{TRIM_FAILED, faces_area};
use curvefold_gui::{CurvefoldApp, state};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;

mod common;
use common::{draw, harness_with};

/// A straight stroke from `a` to `b` in `n` steps, mm.
fn line(a: [f64; 2], b: [f64; 2], n: usize) -> Vec<[f64; 2]> {
    (0..=n)
        .map(|i| {
            let u = i as f64 / n as f64;
            [a[0] + (b[0] - a[0]) * u, a[1] + (b[1] - a[1]) * u]
        })
        .collect()
}

fn area(h: &Harness<'static, CurvefoldApp>) -> f64 {
    faces_area(h.state().state.model.as_ref().expect("model builds"))
}

/// The primary crease alone (fig10d's additional creases run to the bottom-left corner).
fn primary_only() -> Design {
    let mut d = state::default_design();
    d.creases.clear();
    d
}

#[test]
fn trim_and_fold_modes_exclude_each_other() {
    let mut h = harness_with(primary_only(), false);
    h.get_by_label(FOLD).click();
    h.run();
    assert!(h.state().state.crease_ui.fold_mode);
    h.get_by_label(TRIM).click();
    h.run();
    let t = &h.state().state.crease_ui;
    assert!(t.trim_mode && !t.fold_mode);
    h.get_by_label(FOLD).click();
    h.run();
    let t = &h.state().state.crease_ui;
    assert!(t.fold_mode && !t.trim_mode);
}

#[test]
fn a_stroke_across_a_corner_cuts_it_off_and_remove_trim_and_undo_restore_it() {
    let design = primary_only();
    let mut h = harness_with(design.clone(), false);
    let full = area(&h);
    assert!((full - 200.0 * 200.0).abs() < 1.0, "whole sheet: {full}");

    h.get_by_label(TRIM).click();
    h.run();
    assert!(h.state().state.crease_ui.trim_mode);
    // Across the bottom-left corner (y down): from beyond the left edge to beyond the
    // bottom edge; the corner triangle (0,150)–(0,200)–(50,200) has 1250 mm².
    draw(&mut h, &line([-10.0, 140.0], [60.0, 210.0], 30));
    let st = &h.state().state;
    assert_eq!(st.design.trims.len(), 1, "one trim added");
    assert_eq!(st.design.creases, design.creases, "no crease drawn");
    assert_eq!(st.design.primary, design.primary);
    assert!(st.build_error.is_none(), "{:?}", st.build_error);
    assert!(st.last_error.is_none(), "{:?}", st.last_error);
    assert_eq!(st.undo_stack.len(), 1, "one undo step");
    assert!(st.crease_ui.stroke.is_empty());
    let cut = area(&h);
    assert!(
        (full - cut - 1250.0).abs() < 30.0,
        "the corner is gone: {full} → {cut}"
    );
    let model = st.model.as_ref().expect("model");
    assert!(
        (model.kept_area - cut).abs() < 1.0,
        "{} vs {cut}",
        model.kept_area
    );
    // No face is left in the corner.
    let corner = model
        .faces
        .iter()
        .flat_map(|f| &f.vertices)
        .map(|&v| model.vertices_2d[v as usize])
        .filter(|p| p.x + (200.0 - p.y) < 49.0)
        .count();
    assert_eq!(corner, 0, "vertices left in the cut-off corner");
    let trimmed = st.design.clone();
    let trimmed_faces = model.faces.clone();

    // REMOVE TRIM restores the whole sheet; undo brings the trim back exactly.
    h.get_by_label(REMOVE_TRIM).click();
    h.run();
    assert!(h.state().state.design.trims.is_empty());
    assert_eq!(h.state().state.design, design);
    assert!((area(&h) - full).abs() < 1e-9);
    h.get_by_label("Undo").click();
    h.run();
    let st = &h.state().state;
    assert_eq!(st.design, trimmed);
    assert_eq!(st.model.as_ref().expect("model").faces, trimmed_faces);
    assert_eq!(area(&h), cut);
    // Undo once more: the design before the trim.
    h.get_by_label("Undo").click();
    h.run();
    assert_eq!(h.state().state.design, design);
    h.get_by_label("Redo").click();
    h.run();
    assert_eq!(h.state().state.design, trimmed);
}

#[test]
fn a_stroke_that_does_not_reach_the_edge_shows_the_engines_error_and_undo_removes_it() {
    let design = primary_only();
    let mut h = harness_with(design.clone(), false);
    h.get_by_label(TRIM).click();
    h.run();
    // Inside the sheet only: the curve does not cross the sheet from edge to edge.
    draw(&mut h, &line([20.0, 150.0], [60.0, 180.0], 20));
    let st = &h.state().state;
    assert_eq!(st.design.trims.len(), 1, "the trim is kept, with an error");
    let err = st.build_error.clone().expect("the engine refuses it");
    assert!(err.contains("trims[0]"), "{err}");
    let banner = st.last_error.clone().expect("banner");
    assert!(
        banner.starts_with(TRIM_FAILED) && banner.contains(&err),
        "{banner}"
    );
    h.get_by_label(&format!("Error: {banner}"));
    h.get_by_label("Undo").click();
    h.run();
    let st = &h.state().state;
    assert_eq!(st.design, design);
    assert!(st.model.is_some() && st.build_error.is_none());
}

#[test]
fn a_trimmed_design_loads_with_its_trim_drawn_and_removable() {
    let text = include_str!("../../../examples/fig10d-trimmed.json");
    let d = curvefold_formats::design_json::from_str("fig10d-trimmed.json", text).expect("load");
    assert_eq!(d.trims.len(), 1);
    let mut h = harness_with(d.clone(), false);
    let cut = area(&h);
    assert!(cut < 200.0 * 200.0 - 100.0, "{cut}");
    h.get_by_label(REMOVE_TRIM).click();
    h.run();
    assert!(h.state().state.design.trims.is_empty());
    assert!(area(&h) > cut + 100.0);
    h.get_by_label("Undo").click();
    h.run();
    assert_eq!(h.state().state.design, d);
}
