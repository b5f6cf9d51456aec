//! TRIM mode in the GUI (paper §3.2.3, Fig. 8), driven through the widgets with
//! egui_kittest: a stroke across a sheet corner cuts it off, REMOVE TRIM and undo, and a
//! stroke that does not reach the sheet's edge shows the engine's error.

use curvefold_engine::Design;
use curvefold_gui::app::{FOLD, REMOVE_TRIM, TRIM};
use curvefold_gui::trims::{TRIM_FAILED, TRIM_NOT_ADDED, faces_area, remove_trim_label};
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
    // It says so, as a FOLD stroke does.
    assert!(
        (st.last_info.as_deref()).is_some_and(|i| i.starts_with("TRIM: trim 1 added")),
        "{:?}",
        st.last_info
    );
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
    assert_eq!(
        h.state().state.last_info.as_deref(),
        Some("Trim 1 removed (Undo puts it back)")
    );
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
fn a_stroke_that_does_not_reach_the_edge_is_not_added_and_says_why() {
    let design = primary_only();
    let mut h = harness_with(design.clone(), false);
    h.get_by_label(TRIM).click();
    h.run();
    // Inside the sheet only: the curve does not cross the sheet from edge to edge.
    draw(&mut h, &line([20.0, 150.0], [60.0, 180.0], 20));
    let st = &h.state().state;
    assert_eq!(st.design, design, "the trim is not added");
    assert!(
        st.model.is_some() && st.build_error.is_none(),
        "the model stays"
    );
    let banner = st.last_error.clone().expect("banner");
    assert!(
        banner.starts_with(TRIM_NOT_ADDED)
            && banner.contains("edge to edge")
            && !banner.contains("trims["),
        "{banner}"
    );
    h.get_by_label(&format!("Error: {banner}"));
    // Nothing to undo.
    assert!(!h.state().state.can_undo());
    // On a design that does not build anyway the stroke is added, with the error.
    // (fig10d with control point 3's k doubled: L1 then crosses P.)
    let mut broken = curvefold_gui::state::default_design();
    broken.primary.control_points[3].k = 0.02;
    broken.primary.normalize();
    let mut h = harness_with(broken.clone(), false);
    assert!(h.state().state.model.is_none());
    h.get_by_label(TRIM).click();
    h.run();
    draw(&mut h, &line([20.0, 150.0], [60.0, 180.0], 20));
    let st = &h.state().state;
    assert_eq!(st.design.trims.len(), 1);
    let banner = st.last_error.clone().expect("banner");
    assert!(banner.starts_with(TRIM_FAILED), "{banner}");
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

#[test]
fn the_trim_list_removes_one_trim_and_undo_restores_it_exactly() {
    let text = include_str!("../../../examples/fig10d-trimmed.json");
    let mut d =
        curvefold_formats::design_json::from_str("fig10d-trimmed.json", text).expect("load");
    // A second trim across the top-right corner: a straight line through (155, 0) and
    // (200, 45), which cuts off a 1012.5 mm² triangle.
    d.trims.push(curvefold_engine::design::Trim {
        control_points: [
            [150.0, -5.0],
            [165.0, 10.0],
            [180.0, 25.0],
            [190.0, 35.0],
            [200.0, 45.0],
            [205.0, 50.0],
        ],
    });
    let mut h = harness_with(d.clone(), false);
    let both = area(&h);
    let both_faces = h.state().state.model.as_ref().expect("model").faces.clone();
    let both_kept = h.state().state.model.as_ref().expect("model").kept_area;
    // One "Remove trim N" button per trim, listed with its end points.
    h.get_by_label(&remove_trim_label(1));
    h.get_by_label("trim 2: (150, -5) to (205, 50) mm");
    assert!(h.query_by_label(&remove_trim_label(2)).is_none());

    // Remove the first trim (not the last one, which REMOVE TRIM would take).
    h.get_by_label(&remove_trim_label(0)).click();
    h.run();
    let st = &h.state().state;
    assert_eq!(st.design.trims, d.trims[1..], "the other trim stays");
    assert_eq!(st.undo_stack.len(), 1, "one undo step");
    let model = st.model.as_ref().expect("model builds");
    let one = area(&h);
    assert!(
        one > both + 1000.0,
        "the bottom-left corner is back: {both} → {one}"
    );
    // With one trim left the engine measures the kept area: the sheet less the top-right
    // corner.
    assert!(
        (model.kept_area - (200.0 * 200.0 - 1012.5)).abs() < 1.0,
        "{}",
        model.kept_area
    );
    assert!(
        (model.kept_area - one).abs() < 5.0,
        "{} vs {one}",
        model.kept_area
    );
    assert!(model.kept_area > both);
    assert!(h.query_by_label(&remove_trim_label(1)).is_none());

    h.get_by_label("Undo").click();
    h.run();
    let st = &h.state().state;
    assert_eq!(st.design, d);
    let model = st.model.as_ref().expect("model");
    assert_eq!(model.faces, both_faces);
    assert_eq!(area(&h), both);
    assert_eq!(model.kept_area.to_bits(), both_kept.to_bits());
    h.get_by_label("Redo").click();
    h.run();
    assert_eq!(h.state().state.design.trims, d.trims[1..]);
}
