//! Additional creases in the GUI (paper §3.2.2–3.2.3): FOLD strokes, control-point drags,
//! RESTRICT, REMOVE / undo, OPTIMIZE and the foldable range, driven through the widgets
//! with egui_kittest.

use curvefold_engine::adjust::{self, CostKind};
use curvefold_engine::bspline::BSpline;
use curvefold_engine::{DVec2, Design, Side};
use curvefold_gui::app::{
    ADD, COST_FUNCTION, CREASE_INDEX, FOLD, KEEP_RANGE, OPTIMIZE, REMOVE, RESTRICT,
};
use curvefold_gui::creases::RESTRICT_REFUSED;
use curvefold_gui::view2d::{START_HANDLE, crease_point_label};
use curvefold_gui::{CurvefoldApp, state};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

mod common;
use common::{drag_through, draw, harness_with, sheet_transform};

/// Points along a crease's B-spline, mm.
fn along(control_points: [[f64; 2]; 6], n: usize) -> Vec<[f64; 2]> {
    let c = BSpline::new(control_points.map(|p| DVec2::new(p[0], p[1])));
    (0..=n)
        .map(|i| {
            let q = c.point(3.0 * i as f64 / n as f64);
            [q.x, q.y]
        })
        .collect()
}

fn without(id: &str) -> (Design, [[f64; 2]; 6]) {
    let mut d = state::default_design();
    let k = d
        .creases
        .iter()
        .position(|c| c.id == id)
        .expect("fig10d crease");
    let c = d.creases.remove(k);
    (d, c.control_points)
}

#[test]
fn a_fold_stroke_adds_a_crease_on_the_side_it_is_drawn_as_one_undo_step() {
    let (design, l1) = without("L1");
    let mut h = harness_with(design.clone(), false);
    h.get_by_label(FOLD).click();
    h.run();
    assert!(h.state().state.crease_ui.fold_mode);
    draw(&mut h, &along(l1, 40));
    let st = &h.state().state;
    assert_eq!(st.design.creases.len(), 2, "one crease added");
    let c = &st.design.creases[1];
    assert_eq!(c.id, "L1", "L1 is free again in this design");
    assert_eq!(c.side, Side::Left);
    // The fit follows the stroke: its ends are the stroke's ends.
    let tf = sheet_transform(&h);
    let tol = 1.5 / tf.scale as f64;
    let end = along(l1, 1)[1];
    assert!((c.control_points[5][0] - end[0]).abs() < tol, "{c:?}");
    assert_eq!(st.crease_ui.selected, 1);
    assert!(st.model.is_some(), "build error: {:?}", st.build_error);
    assert_eq!(st.undo_stack.len(), 1);
    assert_eq!(
        st.design.primary, design.primary,
        "the primary is untouched"
    );
    assert!(st.crease_ui.stroke.is_empty());
    h.get_by_label("Undo").click();
    h.run();
    assert_eq!(h.state().state.design, design);
}

#[test]
fn a_stroke_on_the_other_side_is_a_right_crease() {
    let (design, r1) = without("R1");
    let mut h = harness_with(design, false);
    h.get_by_label(ADD).click();
    h.run();
    draw(&mut h, &along(r1, 40));
    let st = &h.state().state;
    assert_eq!(st.design.creases.len(), 2);
    assert_eq!(st.design.creases[1].id, "R1");
    assert_eq!(st.design.creases[1].side, Side::Right);
}

/// A stroke between the primary crease and L1 goes before L1 (creases are built from the
/// primary outwards in the design's order: at the end it met none of the rulings it
/// crosses and did not build); one across the primary crease, or across another crease,
/// is not added, and the banner says what it crosses.
#[test]
fn a_stroke_goes_among_its_sides_creases_where_it_lies_and_one_across_a_crease_is_refused() {
    let design = state::default_design();
    let mut h = harness_with(design.clone(), false);
    h.get_by_label(FOLD).click();
    h.run();
    let between = [
        [0.0, 75.0],
        [40.0, 80.0],
        [70.0, 95.0],
        [88.0, 120.0],
        [92.0, 160.0],
        [90.0, 200.0],
    ];
    let stroke: Vec<[f64; 2]> = (0..=40)
        .map(|i| {
            let u = i as f64 / 40.0 * 5.0;
            let (k, f) = ((u as usize).min(4), u - (u as usize).min(4) as f64);
            let (a, b) = (between[k], between[k + 1]);
            [a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f]
        })
        .collect();
    draw(&mut h, &stroke);
    let st = &h.state().state;
    let ids: Vec<&str> = st.design.creases.iter().map(|c| c.id.as_str()).collect();
    assert_eq!(ids, ["L2", "L1", "R1"], "the new crease goes before L1");
    assert_eq!(st.crease_ui.selected, 0);
    let m = st
        .model
        .as_ref()
        .expect("it builds (its rulings may cross)");
    assert!(
        m.creases
            .iter()
            .any(|c| c.id == "L2" && c.points_2d.len() >= 2)
    );
    h.get_by_label("Undo").click();
    h.run();
    assert_eq!(h.state().state.design, design);
    // Across the sheet, through L1, the primary crease and R1.
    draw(&mut h, &[[-5.0, 150.0], [100.0, 150.0], [205.0, 150.0]]);
    let st = &h.state().state;
    assert_eq!(st.design, design, "not added");
    assert!(st.model.is_some());
    let banner = st.last_error.clone().unwrap_or_default();
    assert!(
        banner.starts_with("FOLD: the stroke was not added: it crosses"),
        "{banner}"
    );
    // Across L1 only.
    draw(
        &mut h,
        &[[0.0, 80.0], [40.0, 120.0], [80.0, 180.0], [60.0, 200.0]],
    );
    let st = &h.state().state;
    assert_eq!(st.design, design, "not added");
    let banner = st.last_error.clone().unwrap_or_default();
    assert!(banner.contains("it crosses crease L1"), "{banner}");
}

#[test]
fn a_fold_stroke_from_the_start_handle_does_not_move_the_start() {
    let mut design = state::default_design();
    design.creases.clear();
    let mut h = harness_with(design, false);
    h.get_by_label(FOLD).click();
    h.run();
    // From the handle (at the primary's start, the sheet's corner) to beyond the bottom
    // edge: a crease from edge to edge.
    let c = h.get_by_label(START_HANDLE).rect().center();
    let tf = sheet_transform(&h);
    assert!((tf.to_screen([0.0, 0.0]) - c).length() < 1.0);
    let pts: Vec<egui::Pos2> = (0..=10)
        .map(|k| tf.to_screen([2.0 * k as f64, 20.5 * k as f64]))
        .collect();
    drag_through(&mut h, &pts);
    let st = &h.state().state;
    assert_eq!(st.design.primary.start, [0.0, 0.0]);
    assert_eq!(st.design.creases.len(), 1, "the stroke drew a crease");
    // Whether it builds or not, the design keeps it (an error is shown if not).
    assert_eq!(st.build_error.is_some(), st.last_error.is_some());
}

#[test]
fn dragging_a_crease_control_point_moves_it_as_one_undo_step() {
    let mut h = harness_with(state::default_design(), false);
    let original = h.state().state.design.clone();
    let label = crease_point_label("R1", 2);
    let c = h.get_by_label(&label).rect().center();
    let tf = sheet_transform(&h);
    let steps: Vec<egui::Pos2> = (0..=4)
        .map(|k| c + egui::vec2(5.0 * k as f32, -3.0 * k as f32))
        .collect();
    drag_through(&mut h, &steps);
    let st = &h.state().state;
    assert_eq!(st.crease_ui.selected, 1, "dragging selects R1");
    let before = original.creases[1].control_points[2];
    let after = st.design.creases[1].control_points[2];
    let want = tf.to_sheet(steps[4]);
    assert!(
        (after[0] - want[0]).abs() < 0.05 && (after[1] - want[1]).abs() < 0.05,
        "{after:?} vs {want:?}"
    );
    assert!(after[0] > before[0] + 5.0 / tf.scale as f64, "{after:?}");
    assert_eq!(st.design.creases[0], original.creases[0]);
    assert_eq!(st.undo_stack.len(), 1);
    h.state_mut().state.undo();
    assert_eq!(h.state().state.design, original);
}

/// The metrics and costs of the app's current design, evaluated afresh.
fn fresh_analysis(
    h: &Harness<'static, CurvefoldApp>,
) -> (curvefold_engine::Metrics, Vec<adjust::Costs>) {
    let st = &h.state().state;
    let model = curvefold_engine::build(&st.design, st.fold_t).expect("model");
    let m = curvefold_engine::metrics::evaluate(&st.design, &model);
    let at0 = curvefold_engine::build(&st.design, 0.0).expect("model at T = 0");
    let costs = (0..st.design.creases.len())
        .map(|k| adjust::costs(&at0, k).expect("costs"))
        .collect();
    (m, costs)
}

#[test]
fn metrics_and_costs_wait_while_a_drag_moves_and_follow_when_it_pauses_or_ends() {
    let mut h = harness_with(state::default_design(), false);
    let c = h.get_by_label(&crease_point_label("R1", 2)).rect().center();
    h.drag_at(c);
    h.run_steps(2);
    // The first step of the drag (past egui's 6-point drag threshold) still evaluates
    // them: nothing was moving before.
    h.hover_at(c + egui::vec2(8.0, 0.0));
    h.run_steps(1);
    assert_ne!(
        h.state().state.design,
        state::default_design(),
        "the drag has started"
    );
    let first_metrics = h.state().state.metrics.clone().expect("metrics");
    let first_costs = h.state().state.crease_ui.costs.clone();
    let builds = h.state().state.rebuild_count;
    for k in 3..=6 {
        h.hover_at(c + egui::vec2(4.0 * k as f32, 0.0));
        h.run_steps(1);
    }
    let st = &h.state().state;
    assert!(
        st.rebuild_count >= builds + 4,
        "the model follows every step"
    );
    assert!(st.analysis_pending());
    assert_eq!(st.metrics.as_ref(), Some(&first_metrics), "metrics wait");
    assert_eq!(st.crease_ui.costs, first_costs, "costs wait");
    let (m, _) = fresh_analysis(&h);
    assert_ne!(
        st.metrics.as_ref(),
        Some(&m),
        "they are not those of the moved design"
    );
    h.get_by_label("metrics and costs: updating when the edit pauses");

    // The pointer rests (still pressed): the next frames catch up.
    h.run_steps(2);
    let st = &h.state().state;
    assert!(!st.analysis_pending());
    let (m, costs) = fresh_analysis(&h);
    assert_eq!(st.metrics.as_ref(), Some(&m));
    assert_eq!(
        st.crease_ui.costs,
        costs.into_iter().map(Some).collect::<Vec<_>>()
    );

    // Moving again defers again; the drop brings them up to date.
    h.hover_at(c + egui::vec2(30.0, 0.0));
    h.run_steps(1);
    h.hover_at(c + egui::vec2(34.0, 0.0));
    h.run_steps(1);
    assert!(h.state().state.analysis_pending());
    h.drop_at(c + egui::vec2(34.0, 0.0));
    h.run();
    let st = &h.state().state;
    assert!(!st.analysis_pending());
    let (m, costs) = fresh_analysis(&h);
    assert_eq!(st.metrics.as_ref(), Some(&m));
    assert_eq!(
        st.crease_ui.costs,
        costs.into_iter().map(Some).collect::<Vec<_>>()
    );
    assert_eq!(st.undo_stack.len(), 1, "still one undo step");
    assert!(
        h.query_by_label("metrics and costs: updating when the edit pauses")
            .is_none()
    );
}

/// A screen offset (points) of R1's point `cp`, among `dirs` directions at `radius` points,
/// and the position it moves the point to: the one whose cost `kind` (checked with the
/// engine) `better` prefers, among those `ok` accepts given the cost before and after.
fn probe_move(
    h: &Harness<'static, CurvefoldApp>,
    design: &Design,
    (cp, kind): (usize, CostKind),
    (dirs, radius): (usize, f32),
    ok: impl Fn(f64, f64) -> bool,
    better: impl Fn(f64, f64) -> bool,
) -> Option<(egui::Vec2, [f64; 2])> {
    let tf = sheet_transform(h);
    let before = adjust::cost(design, 1, kind);
    assert!(before.is_finite());
    // The GUI keeps the drag start's foldable range by default.
    let keeper = adjust::RangeKeeper::new(design);
    let mut rb = curvefold_engine::rebuild::Rebuilder::new();
    let c = tf.to_screen(design.creases[1].control_points[cp]);
    let mut pick = None::<(f64, egui::Vec2, [f64; 2])>;
    for i in 0..dirs {
        let a = i as f32 * std::f32::consts::TAU / dirs as f32;
        let off = egui::vec2(a.cos(), a.sin()) * radius;
        let to = tf.to_sheet(c + off);
        let mut moved = design.clone();
        moved.creases[1].control_points[cp] = to;
        let after = adjust::cost(&moved, 1, kind);
        // A lowering move RESTRICT takes: one that also keeps the side's guard (no new
        // crossing, mirrored strip or open far side) and the foldable range.
        let kept = after >= before
            || adjust::restrict_step(&mut rb, design, before, (1, cp, to), kind, keeper.as_ref())
                .is_ok_and(|r| r.is_ok());
        if after.is_finite() && kept && ok(before, after) && pick.is_none_or(|p| better(after, p.0))
        {
            pick = Some((after, off, to));
        }
    }
    pick.map(|(_, off, to)| (off, to))
}

/// A move of R1's point 2 that raises `kind` by over 5 % (the largest rise of 8 directions).
fn rising_move(
    h: &Harness<'static, CurvefoldApp>,
    design: &Design,
    kind: CostKind,
) -> (egui::Vec2, [f64; 2]) {
    probe_move(
        h,
        design,
        (2, kind),
        (8, 25.0),
        |b, a| a > b * 1.05,
        |a, p| a > p,
    )
    .expect("some move raises the cost")
}

/// A move of R1's point 0 that RESTRICT takes and that lowers `kind` (the largest drop of
/// 32 directions; point 0, as most moves of the others by a few millimetres that lower the
/// torsion cost make R1's far rulings cross, which RESTRICT refuses).
fn lowering_move(
    h: &Harness<'static, CurvefoldApp>,
    design: &Design,
    kind: CostKind,
) -> (egui::Vec2, [f64; 2]) {
    probe_move(
        h,
        design,
        (0, kind),
        // Beyond egui's 6-point drag threshold.
        (32, 8.0),
        |b, a| a < b * 0.999,
        |a, p| a < p,
    )
    .expect("some move lowers the cost")
}

#[test]
fn restrict_refuses_a_move_that_raises_the_cost() {
    let design = state::default_design();
    let mut h = harness_with(design.clone(), false);
    h.get_by_label(RESTRICT).click();
    h.run();
    assert!(h.state().state.crease_ui.restrict);
    assert_eq!(h.state().state.crease_ui.cost_kind, CostKind::Torsion);
    let (off, to) = rising_move(&h, &design, CostKind::Torsion);
    let c = h.get_by_label(&crease_point_label("R1", 2)).rect().center();
    let below = h.get_by_label(curvefold_gui::app::REMOVE_TRIM).rect();
    drag_through(&mut h, &[c, c + off]);
    let st = &h.state().state;
    assert_eq!(st.design, design, "the point stays");
    // The note's line is there with or without a note: the controls below stay put.
    assert_eq!(
        h.get_by_label(curvefold_gui::app::REMOVE_TRIM).rect(),
        below
    );
    // The note says why: this move raises the torsion cost.
    let note = st.crease_ui.note.clone().unwrap_or_default();
    assert!(
        note.starts_with(RESTRICT_REFUSED) && note.contains("the torsion cost would rise"),
        "{note}"
    );
    assert!(st.undo_stack.is_empty());
    h.get_by_label(&note); // shown in the panel

    // The same move without RESTRICT goes through; unticking it takes the note away.
    h.get_by_label(RESTRICT).click();
    h.run();
    assert_eq!(h.state().state.crease_ui.note, None);
    drag_through(&mut h, &[c, c + off]);
    let p = h.state().state.design.creases[1].control_points[2];
    assert!(
        (p[0] - to[0]).abs() < 0.05 && (p[1] - to[1]).abs() < 0.05,
        "{p:?} vs {to:?}"
    );
    assert!(h.state().state.crease_ui.note.is_none());
}

/// With "keep foldable range" (on by default) RESTRICT refuses a drag that lowers the cost
/// but costs the unfolding: fig10d's R1 end point moved 0.5 mm along +x (the design then
/// unfolds only to T = −0.08). Unticked, the same drag goes through.
#[test]
fn restrict_keeps_the_foldable_range_of_the_drag_start() {
    use curvefold_engine::motion::{RANGE_TOL, foldable_range};
    let design = state::default_design();
    let mut h = harness_with(design.clone(), false);
    h.get_by_label(RESTRICT).click();
    h.run();
    assert!(h.state().state.crease_ui.keep_range, "on by default");
    let tf = sheet_transform(&h);
    let c = h.get_by_label(&crease_point_label("R1", 5)).rect().center();
    let off = egui::vec2(0.5 * tf.scale, 0.0);
    // Under the click distance: the press is held until it counts as a drag.
    let slow_drag = |h: &mut Harness<'static, CurvefoldApp>| {
        h.drag_at(c);
        h.run_steps(60);
        h.hover_at(c + off);
        h.run_steps(1);
        h.drop_at(c + off);
        h.run();
    };
    slow_drag(&mut h);
    let st = &h.state().state;
    // (Where the press lies, a fraction of a µm from the point, it may move.)
    let p0 = design.creases[1].control_points[5];
    let p = st.design.creases[1].control_points[5];
    assert!((p[0] - p0[0]).abs() < 1e-3, "refused: {p:?}");
    assert_eq!(
        st.crease_ui.note.as_deref(),
        Some(
            format!(
                "{RESTRICT_REFUSED}: {}",
                curvefold_gui::creases::refusal_text(
                    &curvefold_engine::adjust::Refusal::Range,
                    CostKind::Torsion,
                    0.0
                )
            )
            .as_str()
        ),
        "refused for the range"
    );
    let (lo, hi) = foldable_range(&st.design, RANGE_TOL).rounded(4);
    assert!(lo <= -1.0 && hi >= 0.0047, "{lo} .. {hi}");
    h.get_by_label(KEEP_RANGE).click();
    h.run();
    assert!(!h.state().state.crease_ui.keep_range);
    slow_drag(&mut h);
    let st = &h.state().state;
    let p = st.design.creases[1].control_points[5];
    let want = p0[0] + 0.5;
    assert!((p[0] - want).abs() < 0.01, "{p:?}");
    assert!(st.crease_ui.note.is_none(), "{:?}", st.crease_ui.note);
    let (lo, _) = foldable_range(&st.design, RANGE_TOL).rounded(4);
    assert!(lo > -1.0, "the move costs the unfolding: {lo}");
}

#[test]
fn restrict_accepts_a_move_that_lowers_the_cost_as_one_undo_step() {
    let design = state::default_design();
    let mut h = harness_with(design.clone(), false);
    h.get_by_label(RESTRICT).click();
    h.run();
    let (off, to) = lowering_move(&h, &design, CostKind::Torsion);
    let c = h.get_by_label(&crease_point_label("R1", 0)).rect().center();
    let counts = h.state().state.rebuild_counts();
    drag_through(&mut h, &[c, c + off]);
    let st = &h.state().state;
    // The drag rebuilt R1's side only: the primary crease's stage and the left side were
    // reused at every step, and the model is the one a fresh build makes.
    let after = st.rebuild_counts();
    assert_eq!(after.primaries, counts.primaries);
    assert!(after.stages[1] > counts.stages[1], "{counts:?} → {after:?}");
    assert!(after.sides[1] > counts.sides[1], "{counts:?} → {after:?}");
    assert_eq!(
        format!("{:?}", st.model),
        format!("{:?}", curvefold_engine::build(&st.design, st.fold_t).ok())
    );
    let p = st.design.creases[1].control_points[0];
    assert!(
        (p[0] - to[0]).abs() < 0.05 && (p[1] - to[1]).abs() < 0.05,
        "{p:?} vs {to:?}; note {:?}",
        st.crease_ui.note
    );
    assert!(st.crease_ui.note.is_none(), "{:?}", st.crease_ui.note);
    assert_eq!(st.undo_stack.len(), 1);
    assert!(
        adjust::cost(&st.design, 1, CostKind::Torsion)
            < adjust::cost(&design, 1, CostKind::Torsion)
    );
}

#[test]
fn restricts_cached_cost_is_the_engines_cost_at_t0() {
    for name in ["fig10d", "fig10d-perturbed", "fig12-two-creases-one-side"] {
        let path = format!("{}/../../examples/{name}.json", env!("CARGO_MANIFEST_DIR"));
        let d = curvefold_formats::design_json::read(std::path::Path::new(&path)).expect("load");
        let mut st = curvefold_gui::AppState::new(d.clone());
        st.crease_ui.range_enabled = false;
        for t in [0.0, 0.6] {
            st.fold_t = t;
            for k in 0..d.creases.len() {
                for kind in [CostKind::Torsion, CostKind::Angle, CostKind::Area] {
                    let want = adjust::cost(&d, k, kind);
                    assert_eq!(
                        st.current_cost(k, kind),
                        want,
                        "{name} T={t} crease {k} {kind:?}"
                    );
                }
            }
        }
        // After an edit the cache follows the design.
        let mut moved = d.clone();
        moved.creases[0].control_points[3][0] += 4.0;
        st.design = moved.clone();
        let want = adjust::cost(&moved, 0, CostKind::Angle);
        assert_eq!(
            st.current_cost(0, CostKind::Angle),
            want,
            "{name} after an edit"
        );
    }
}

#[test]
fn remove_then_undo_restores_the_crease_exactly() {
    let mut h = harness_with(state::default_design(), false);
    let original = h.state().state.design.clone();
    h.get_by_label(CREASE_INDEX).click();
    h.run();
    h.get_by_label("1: R1").click();
    h.run();
    assert_eq!(h.state().state.crease_ui.selected, 1);
    h.get_by_label(REMOVE).click();
    h.run();
    let st = &h.state().state;
    assert_eq!(st.design.creases.len(), 1);
    assert_eq!(st.design.creases[0], original.creases[0]);
    assert_eq!(st.crease_ui.selected, 0);
    assert_eq!(
        st.last_info.as_deref(),
        Some("REMOVE: crease R1 removed (Undo puts it back)")
    );
    h.get_by_label("Undo").click();
    h.run();
    assert_eq!(h.state().state.design, original);
    h.get_by_label("Redo").click();
    h.run();
    assert_eq!(h.state().state.design.creases.len(), 1);
}

#[test]
fn reset_restores_the_crease_as_loaded() {
    let mut h = harness_with(state::default_design(), false);
    let original = h.state().state.design.clone();
    let c = h.get_by_label(&crease_point_label("L1", 3)).rect().center();
    drag_through(
        &mut h,
        &[c, c + egui::vec2(10.0, 0.0), c + egui::vec2(20.0, 0.0)],
    );
    assert_ne!(h.state().state.design, original);
    assert_eq!(h.state().state.crease_ui.selected, 0);
    h.get_by_label(curvefold_gui::app::RESET).click();
    h.run();
    assert_eq!(h.state().state.design, original);
    assert_eq!(h.state().state.undo_stack.len(), 2, "drag, reset");
}

fn wait_for(h: &mut Harness<'static, CurvefoldApp>, done: impl Fn(&CurvefoldApp) -> bool) {
    let t0 = Instant::now();
    while !done(h.state()) {
        assert!(t0.elapsed() < Duration::from_secs(300), "timed out");
        std::thread::sleep(Duration::from_millis(10));
        h.step();
    }
    h.run();
}

/// OPTIMIZE of a cost that is already 0 says so (it said "no move lowered 0 mm² … in 1
/// evaluation", as if the search had failed).
#[test]
fn optimize_of_a_cost_already_zero_says_so() {
    let design = state::default_design();
    let mut h = harness_with(design.clone(), false);
    h.state_mut().state.crease_ui.cost_kind = CostKind::Area;
    assert_eq!(adjust::cost(&design, 0, CostKind::Area), 0.0, "premise");
    h.get_by_label(OPTIMIZE).click();
    h.step();
    wait_for(&mut h, |a| !a.state.crease_ui.optimizing());
    let st = &h.state().state;
    assert_eq!(st.design, design);
    assert_eq!(
        st.last_info.as_deref(),
        Some("OPTIMIZE (area): the cost is already 0; the design is unchanged")
    );
}

#[test]
fn optimize_runs_in_the_background_lowers_the_cost_and_is_one_undo_step() {
    let design = state::default_design();
    let mut h = harness_with(design.clone(), false);
    // The first moves that lower L1's angle cost make its far side pass through the sheet,
    // which OPTIMIZE does not end in: 200 evaluations get past them.
    h.state_mut().state.crease_ui.max_evals = 200;
    h.get_by_label(COST_FUNCTION).click();
    h.run();
    h.get_by_label("angle").click();
    h.run();
    assert_eq!(h.state().state.crease_ui.cost_kind, CostKind::Angle);
    let before = adjust::cost(&design, 0, CostKind::Angle);
    h.get_by_label(OPTIMIZE).click();
    h.step();
    assert!(h.state().state.crease_ui.optimizing(), "OPTIMIZE started");
    wait_for(&mut h, |a| !a.state.crease_ui.optimizing());
    let st = &h.state().state;
    assert_eq!(st.last_error, None);
    let after = adjust::cost(&st.design, 0, CostKind::Angle);
    assert!(after <= before, "{after} > {before}");
    assert_ne!(st.design, design, "200 evaluations find a better L1");
    assert_eq!(st.design.creases[1], design.creases[1], "only L1 moves");
    assert_eq!(st.undo_stack.len(), 1);
    assert!(
        st.last_info
            .as_deref()
            .is_some_and(|i| i.starts_with("OPTIMIZE"))
    );
    let optimized = st.design.clone();
    // RESET puts L1 back as loaded, and its message replaces OPTIMIZE's, which no longer
    // describes the design shown (it used to stay).
    h.get_by_label(curvefold_gui::app::RESET).click();
    h.run();
    let st = &h.state().state;
    assert_eq!(st.design, design);
    let info = st.last_info.clone().unwrap_or_default();
    assert!(info.starts_with("RESET: crease L1"), "{info}");
    h.get_by_label("Undo").click();
    h.run();
    assert_eq!(h.state().state.design, optimized);
    h.get_by_label("Undo").click();
    h.run();
    assert_eq!(h.state().state.design, design);
}

#[test]
fn stop_ends_optimize_early_with_its_best_design() {
    let design = state::default_design();
    let mut h = harness_with(design.clone(), false);
    h.state_mut().state.crease_ui.max_evals = 100_000;
    h.get_by_label(OPTIMIZE).click();
    h.step();
    h.step();
    assert!(h.state().state.crease_ui.optimizing());
    h.get_by_label(curvefold_gui::app::STOP).click();
    wait_for(&mut h, |a| !a.state.crease_ui.optimizing());
    let st = &h.state().state;
    let after = adjust::cost(&st.design, 0, CostKind::Torsion);
    assert!(after <= adjust::cost(&design, 0, CostKind::Torsion));
    assert!(st.undo_stack.len() <= 1);
    // Its message says it was stopped (it read like a finished search).
    let info = st.last_info.clone().unwrap_or_default();
    assert!(info.starts_with("OPTIMIZE (torsion) (stopped): "), "{info}");
    // Undo takes the message about the undone result away with it.
    if st.undo_stack.len() == 1 {
        h.get_by_label("Undo").click();
        h.run();
        assert_eq!(h.state().state.last_info, None);
    }
}

/// Clicks OPTIMIZE and returns the running job's stop flag and progress.
fn start_optimize(
    h: &mut Harness<'static, CurvefoldApp>,
) -> (Arc<AtomicBool>, Arc<Mutex<(usize, f64)>>) {
    h.get_by_label(OPTIMIZE).click();
    h.step();
    let job = h
        .state()
        .state
        .crease_ui
        .optimize
        .as_ref()
        .expect("running");
    (job.stop.clone(), job.progress.clone())
}

/// Opening another design while OPTIMIZE runs stops the search: it neither keeps a core
/// busy for the old document nor reports on it.
#[test]
fn opening_a_design_stops_a_running_optimize() {
    let design = state::default_design();
    let mut h = harness_with(design.clone(), false);
    h.state_mut().state.crease_ui.max_evals = 100_000;
    let (stop, progress) = start_optimize(&mut h);
    assert!(!stop.load(Ordering::Relaxed));
    let path = std::env::temp_dir().join(format!("cf-open-while-opt-{}.json", std::process::id()));
    let mut other = design.clone();
    other.creases.truncate(1);
    curvefold_formats::write_atomic(
        &path,
        curvefold_formats::design_json::to_string(&other).as_bytes(),
    )
    .unwrap();
    h.state_mut().open_path(path.clone());
    h.run();
    let st = &h.state().state;
    assert!(stop.load(Ordering::Relaxed), "asked to stop");
    assert!(!st.crease_ui.optimizing());
    assert_eq!(st.design, other);
    assert!(
        st.last_info
            .as_deref()
            .is_some_and(|i| i.contains("OPTIMIZE stopped")),
        "{:?}",
        st.last_info
    );
    // The search ends within a round of being asked: its count settles (a debug build on a
    // busy machine may take a second to reach its next check: the foldable range it keeps
    // is found before the first round) within one round of the paper's search (48 trials)
    // and the start's evaluation.
    let at_stop = progress.lock().unwrap().0;
    let t0 = Instant::now();
    let settled = loop {
        let a = progress.lock().unwrap().0;
        std::thread::sleep(Duration::from_millis(300));
        let b = progress.lock().unwrap().0;
        if a == b {
            break b;
        }
        assert!(
            t0.elapsed() < Duration::from_secs(20),
            "still evaluating: {b}"
        );
    };
    assert!(settled <= at_stop + 49, "{at_stop} → {settled}");
    assert_eq!(h.state().state.design, other, "nothing applied");
    std::fs::remove_file(&path).ok();
    // New does the same, and says so.
    let (stop, _) = start_optimize(&mut h);
    h.state_mut().request(state::PendingAction::New);
    h.run();
    let st = &h.state().state;
    assert!(stop.load(Ordering::Relaxed) && !st.crease_ui.optimizing());
    assert_eq!(
        st.last_info.as_deref(),
        Some("New design (OPTIMIZE stopped)")
    );
}

/// An edit of anything while OPTIMIZE runs (here the primary crease's τ) stops the search
/// at once and says so; the edit stays. (The search used to run on, and its result was
/// discarded when it ended.)
#[test]
fn an_edit_stops_a_running_optimize_and_is_kept() {
    let mut h = harness_with(state::default_design(), false);
    h.state_mut().state.crease_ui.max_evals = 100_000;
    let (stop, _) = start_optimize(&mut h);
    assert!(!stop.load(Ordering::Relaxed));
    h.state_mut().state.test_edit();
    h.step();
    let st = &h.state().state;
    assert!(stop.load(Ordering::Relaxed), "asked to stop");
    assert!(!st.crease_ui.optimizing());
    assert!(
        (st.last_info.as_deref()).is_some_and(|i| i.starts_with("OPTIMIZE stopped")),
        "{:?}",
        st.last_info
    );
    assert_eq!(
        st.design.primary.control_points[0].tau,
        state::TEST_EDIT_TAU
    );
}

/// A drag on a crease's point while OPTIMIZE runs is such an edit: it stops the search and
/// moves the point. (The points were deaf to it, and the drag panned the view instead.)
#[test]
fn dragging_a_point_while_optimize_runs_stops_it_and_moves_the_point() {
    let mut h = harness_with(state::default_design(), false);
    h.state_mut().state.crease_ui.max_evals = 100_000;
    let (stop, _) = start_optimize(&mut h);
    let original = h.state().state.design.creases[1].control_points[2];
    let pan = h.state().state.view.pattern_pan;
    let c = h.get_by_label(&crease_point_label("R1", 2)).rect().center();
    let steps: Vec<egui::Pos2> = (0..=4)
        .map(|k| c + egui::vec2(5.0 * k as f32, 0.0))
        .collect();
    drag_through(&mut h, &steps);
    let st = &h.state().state;
    assert!(stop.load(Ordering::Relaxed), "asked to stop");
    assert!(!st.crease_ui.optimizing());
    let moved = st.design.creases[1].control_points[2];
    assert!(moved[0] > original[0] + 1.0, "{original:?} → {moved:?}");
    assert_eq!(st.view.pattern_pan, pan, "the view did not pan");
}

/// Ctrl+Z while OPTIMIZE runs takes back the search, not the edit before it (it used to
/// undo that too, with no message); the edit stays undoable after.
#[test]
fn undo_while_optimize_runs_cancels_the_search_only() {
    let mut h = harness_with(state::default_design(), false);
    h.state_mut().state.crease_ui.max_evals = 100_000;
    h.state_mut().state.test_edit();
    h.state_mut().state.commit();
    let edited = h.state().state.design.clone();
    let steps = h.state().state.undo_stack.len();
    let (stop, _) = start_optimize(&mut h);
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.step();
    let st = &h.state().state;
    assert!(stop.load(Ordering::Relaxed), "asked to stop");
    assert!(!st.crease_ui.optimizing());
    assert_eq!(st.design, edited, "the edit before the search stays");
    assert_eq!(st.undo_stack.len(), steps);
    assert!(
        (st.last_info.as_deref()).is_some_and(|i| i.starts_with("OPTIMIZE cancelled by Undo")),
        "{:?}",
        st.last_info
    );
    // A second Ctrl+Z undoes the edit.
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.step();
    assert_ne!(h.state().state.design, edited);
}

/// OPTIMIZE's progress line is cut to the panel: its longest text ("no design yet whose far
/// side closes …") widened the resizable panel to ~590 points, which squeezed the views and
/// stayed after the search.
#[test]
fn optimize_progress_does_not_widen_the_panel() {
    let mut h = harness_with(state::default_design(), false);
    h.state_mut().state.crease_ui.max_evals = 100_000;
    h.run();
    let canvas = h.get_by_label(curvefold_gui::view2d::CANVAS_2D).rect();
    let (stop, progress) = start_optimize(&mut h);
    *progress.lock().unwrap() = (1, 2.0 * adjust::OPEN_PENALTY.max(adjust::THROUGH_PENALTY));
    for _ in 0..4 {
        h.step();
    }
    let during = h.get_by_label(curvefold_gui::view2d::CANVAS_2D).rect();
    stop.store(true, Ordering::Relaxed);
    // (It moved by ~290 points; a fraction of a point is the STOP button's width.)
    assert!(
        (canvas.left() - during.left()).abs() < 2.0,
        "the crease-pattern view moved: {canvas:?} → {during:?}"
    );
}

/// The three cost rows stay (with "—") while the model does not build, so that ADD,
/// OPTIMIZE and what is below them do not move under the pointer.
#[test]
fn the_cost_rows_stay_when_the_model_does_not_build() {
    let mut h = harness_with(state::default_design(), false);
    h.run();
    let before = h.get_by_label(OPTIMIZE).rect();
    // Control point 3's k doubled: L1 then crosses P and the model cannot be built (a
    // design the files could not hold, such as a start off the sheet, is taken back).
    let cp = &mut h.state_mut().state.design.primary.control_points[3];
    cp.k = 0.02;
    h.state_mut().state.design.primary.normalize();
    h.run();
    assert!(h.state().state.model.is_none(), "the model still builds");
    assert_eq!(h.get_by_label(OPTIMIZE).rect(), before);
}

#[test]
fn the_frame_that_takes_a_finished_range_asks_for_one_more_to_show_it() {
    // The panels are drawn before the jobs are polled: the frame that takes the result still
    // shows "computing…", and without another frame it stayed so until the mouse moved.
    let mut design = state::default_design();
    design.creases.truncate(1);
    let mut h = harness_with(design, true);
    let st = &mut h.state_mut().state;
    st.design.creases.pop();
    let t0 = Instant::now();
    loop {
        let again = st.poll_jobs(false);
        if st.crease_ui.range_for(&st.design).is_some() {
            assert!(
                again,
                "the range came in and no frame is asked for to show it"
            );
            break;
        }
        assert!(again, "a range job is running");
        assert!(t0.elapsed() < Duration::from_secs(300), "timed out");
        std::thread::sleep(Duration::from_millis(5));
    }
    // Nothing running, nothing new: no more frames.
    assert!(!st.poll_jobs(false));
}

#[test]
fn the_foldable_range_is_computed_in_the_background_and_shown() {
    // fig10d's creases cross at T = 0 already (so its range is empty): the primary alone.
    let mut design = state::default_design();
    design.creases.truncate(1);
    let mut h = harness_with(design, true);
    wait_for(&mut h, |a| {
        a.state.crease_ui.range_for(&a.state.design).is_some()
    });
    let st = &h.state().state;
    let r = st.crease_ui.range_for(&st.design).expect("range").clone();
    assert!(r.fold_min <= 0.0 && 0.0 <= r.fold_max, "{r:?}");
    assert!(r.fold_max - r.fold_min > 0.1, "{r:?}");
    // Rounded inwards: both ends shown are valid positions.
    let (lo, hi) = r.rounded(3);
    assert!(r.fold_min <= lo && hi <= r.fold_max, "{r:?}");
    h.get_by_label(&format!("foldable T = {lo:.3} .. {hi:.3}"));
    // An edit makes it stale and it is recomputed.
    h.state_mut().state.design.creases.pop();
    h.step();
    assert!(h.state().state.crease_ui.range_running());
    wait_for(&mut h, |a| {
        a.state.crease_ui.range_for(&a.state.design).is_some()
    });
}

#[test]
fn in_fold_mode_a_drag_from_a_control_point_moves_it_instead_of_drawing() {
    let design = state::default_design();
    let mut h = harness_with(design.clone(), false);
    h.get_by_label(FOLD).click();
    h.run();
    assert!(h.state().state.crease_ui.fold_mode);
    let tf = common::sheet_transform(&h);
    let from = design.creases[0].control_points[3];
    let to = [from[0] + 6.0, from[1] + 4.0];
    let pts: Vec<egui::Pos2> = (0..=6)
        .map(|i| {
            let u = i as f64 / 6.0;
            tf.to_screen([
                from[0] + u * (to[0] - from[0]),
                from[1] + u * (to[1] - from[1]),
            ])
        })
        .collect();
    common::drag_through(&mut h, &pts);
    let st = &h.state().state;
    assert_eq!(
        st.design.creases.len(),
        design.creases.len(),
        "no new crease"
    );
    let got = st.design.creases[0].control_points[3];
    assert!(
        (got[0] - to[0]).abs() < 0.5 && (got[1] - to[1]).abs() < 0.5,
        "{got:?} {to:?}"
    );
    // Elsewhere a drag still draws a crease.
    common::draw(&mut h, &[[150.0, 205.0], [160.0, 150.0], [205.0, 120.0]]);
    assert_eq!(
        h.state().state.design.creases.len(),
        design.creases.len() + 1
    );
}

/// Runs OPTIMIZE of crease `k` for `kind` to its end and waits for its result's foldable
/// range: the message shown then, and the range.
fn optimize_until_its_range_is_known(
    h: &mut Harness<'static, CurvefoldApp>,
    k: usize,
    kind: CostKind,
) -> (String, curvefold_engine::motion::FoldRange) {
    let st = &mut h.state_mut().state;
    st.crease_ui.selected = k;
    st.crease_ui.cost_kind = kind;
    st.start_optimize();
    assert!(st.wait_optimize());
    wait_for(h, |a| {
        a.state.crease_ui.range_for(&a.state.design).is_some()
    });
    let st = &h.state().state;
    let info = st.last_info.clone().unwrap_or_default();
    (info, st.crease_ui.range_for(&st.design).unwrap().clone())
}

#[test]
fn optimize_says_how_the_foldable_range_changed() {
    // fig10d unfolds to the flat sheet. OPTIMIZE of L1's torsion keeps that (the checkbox,
    // on by default); with it off, the lower cost costs the unfolding (the CLI says the
    // same).
    for keep in [true, false] {
        let design = state::default_design();
        let mut h = harness_with(design, true);
        wait_for(&mut h, |a| {
            a.state.crease_ui.range_for(&a.state.design).is_some()
        });
        assert!(h.state().state.crease_ui.keep_range, "on by default");
        if !keep {
            h.get_by_label(KEEP_RANGE).click();
            h.run();
            assert!(!h.state().state.crease_ui.keep_range);
        }
        let (info, r) = optimize_until_its_range_is_known(&mut h, 0, CostKind::Torsion);
        assert!(info.starts_with("OPTIMIZE (torsion)"), "{info}");
        assert!(
            info.contains("foldable T = ") && info.contains("(was -1.000 .. "),
            "{info}"
        );
        assert_eq!(info.contains("foldable range kept"), keep, "{info}");
        assert_eq!(r.fold_min <= -1.0, keep, "{info} {r:?}");
        assert_eq!(
            info.contains("it no longer unfolds to the flat sheet"),
            !keep,
            "{info} {r:?}"
        );
    }
}

/// A result that folds but not from the flat sheet says so, also where the start had no
/// foldable range to lose (fig12's L2 on the area cost: its crossings go, and the result
/// folds only over T = −0.048 .. 0).
#[test]
fn optimize_says_when_its_result_does_not_unfold_to_the_flat_sheet() {
    let path = format!(
        "{}/../../examples/fig12-two-creases-one-side.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let design = curvefold_formats::design_json::read(std::path::Path::new(&path)).unwrap();
    let l2 = design.creases.iter().position(|c| c.id == "L2").unwrap();
    let mut h = harness_with(design, true);
    wait_for(&mut h, |a| {
        a.state.crease_ui.range_for(&a.state.design).is_some()
    });
    let (info, r) = optimize_until_its_range_is_known(&mut h, l2, CostKind::Area);
    assert!(
        r.design_invalid().is_none() && r.fold_min > -1.0,
        "premise: {r:?}"
    );
    assert!(
        info.contains("(was none): it does not unfold to the flat sheet"),
        "{info}"
    );
}

/// The foldable range's text says when the design does not unfold to the flat sheet
/// (fig10d-perturbed-optimized folds over T = −0.50 .. 0.002), and not where it does.
#[test]
fn the_range_text_says_when_the_design_does_not_unfold_to_the_flat_sheet() {
    use curvefold_gui::app::NOT_FROM_FLAT;
    for (name, not_flat) in [("fig10d-perturbed-optimized", true), ("fig10d", false)] {
        let path = format!("{}/../../examples/{name}.json", env!("CARGO_MANIFEST_DIR"));
        let design = curvefold_formats::design_json::read(std::path::Path::new(&path)).unwrap();
        let mut h = harness_with(design, true);
        wait_for(&mut h, |a| {
            a.state.crease_ui.range_for(&a.state.design).is_some()
        });
        let r = h
            .state()
            .state
            .crease_ui
            .range_for(&h.state().state.design)
            .cloned();
        let (lo, hi) = r.expect("range").rounded(3);
        let base = format!("foldable T = {lo:.3} .. {hi:.3}");
        let warned = format!("{base} · {NOT_FROM_FLAT}");
        assert_eq!(h.query_by_label(&warned).is_some(), not_flat, "{name}");
        assert_eq!(h.query_by_label(&base).is_some(), !not_flat, "{name}");
    }
}

/// fig10d after a FOLD `stroke` that is not added: the design, the history and the model
/// as they were, the banner saying why (with `why` in it).
fn stroke_not_added(stroke: &[[f64; 2]], why: &str) -> Harness<'static, CurvefoldApp> {
    let design = state::default_design();
    let mut h = harness_with(design.clone(), false);
    h.get_by_label(FOLD).click();
    h.run();
    draw(&mut h, stroke);
    let st = &h.state().state;
    assert_eq!(st.design, design, "nothing added");
    assert!(st.undo_stack.is_empty());
    let e = st.last_error.clone().unwrap_or_default();
    assert!(
        e.starts_with("FOLD: the stroke was not added") && e.contains(why),
        "{e}"
    );
    assert!(st.model.is_some(), "the model stays");
    h
}

#[test]
fn a_fold_stroke_that_does_not_run_edge_to_edge_is_not_added() {
    let design = state::default_design();
    let mut h = stroke_not_added(&[[150.0, 150.0], [160.0, 140.0], [175.0, 120.0]], "edge");
    // A stroke that is added takes the failed one's error away.
    draw(&mut h, &[[190.0, -2.0], [191.0, 100.0], [190.0, 202.0]]);
    let st = &h.state().state;
    assert_eq!(st.design.creases.len(), design.creases.len() + 1, "added");
    let e = st.last_error.clone().unwrap_or_default();
    assert!(!e.starts_with("FOLD:"), "{e}");
}

/// Turns the mouse wheel by `dy` points over `at`.
fn scroll_at(h: &mut Harness<'static, CurvefoldApp>, at: egui::Pos2, dy: f32) {
    h.hover_at(at);
    h.run_steps(1);
    h.event(egui::Event::MouseWheel {
        unit: egui::MouseWheelUnit::Point,
        delta: egui::vec2(0.0, dy),
        phase: egui::TouchPhase::Move,
        source: egui::MouseWheelSource::Unknown,
        modifiers: egui::Modifiers::NONE,
    });
    h.run();
}

/// Two clicks at `at`, one frame each: a double-click (in a harness of 1/60 s frames;
/// after half a second without one, so that it is not taken for more clicks of the last).
fn double_click_at(h: &mut Harness<'static, CurvefoldApp>, at: egui::Pos2) {
    h.hover_at(at);
    h.run_steps(30);
    for _ in 0..2 {
        for pressed in [true, false] {
            h.event(egui::Event::PointerButton {
                pos: at,
                button: egui::PointerButton::Primary,
                pressed,
                modifiers: egui::Modifiers::NONE,
            });
        }
        h.step();
    }
    h.run();
}

fn point_on_screen(h: &Harness<'static, CurvefoldApp>, id: &str, i: usize) -> egui::Pos2 {
    h.get_by_label(&crease_point_label(id, i)).rect().center()
}

/// The crease-pattern view zooms about the pointer with the wheel and pans with a drag on
/// the empty canvas; neither edits the design.
#[test]
fn the_crease_pattern_zooms_about_the_pointer_and_pans() {
    let mut h = harness_with(state::default_design(), false);
    let design = h.state().state.design.clone();
    let (p2, p4) = (point_on_screen(&h, "R1", 2), point_on_screen(&h, "R1", 4));
    scroll_at(&mut h, p2, 200.0);
    let zoom = h.state().state.view.pattern_zoom;
    assert!(zoom > 1.2, "zoom {zoom}");
    let q2 = point_on_screen(&h, "R1", 2);
    assert!(
        (q2 - p2).length() < 0.5,
        "{q2:?} left the pointer at {p2:?}"
    );
    let ratio = (point_on_screen(&h, "R1", 4) - q2).length() / (p4 - p2).length();
    assert!(
        (f64::from(ratio) - zoom).abs() < 1e-3 * zoom,
        "{ratio} against {zoom}"
    );
    // The drawn transform is the tests' too (`sheet_transform`).
    let tf = sheet_transform(&h);
    let cp = design.creases[1].control_points[2];
    assert!((tf.to_screen(cp) - q2).length() < 0.5);

    let canvas = h.get_by_label(curvefold_gui::view2d::CANVAS_2D).rect();
    let empty = canvas.left_center() + egui::vec2(8.0, 0.0);
    drag_through(
        &mut h,
        &[
            empty,
            empty + egui::vec2(20.0, 10.0),
            empty + egui::vec2(40.0, 20.0),
        ],
    );
    let moved = point_on_screen(&h, "R1", 2) - q2;
    assert!(
        (moved - egui::vec2(40.0, 20.0)).length() < 0.5,
        "panned by {moved:?}"
    );
    assert_eq!(h.state().state.view.pattern_zoom, zoom);
    // A drag in small steps, as a mouse makes it, pans by all of them (egui starts the
    // drag only past its threshold: the first steps were lost).
    let q = point_on_screen(&h, "R1", 2);
    let corner = canvas.right_bottom() - egui::vec2(40.0, 8.0);
    let steps: Vec<egui::Pos2> = (0..=12)
        .map(|i| corner + egui::vec2(2.0 * i as f32, 0.0))
        .collect();
    drag_through(&mut h, &steps);
    let moved = point_on_screen(&h, "R1", 2) - q;
    assert!(
        (moved - egui::vec2(24.0, 0.0)).length() < 0.5,
        "panned by {moved:?}"
    );
    let st = &h.state().state;
    assert_eq!(st.design, design, "navigating does not edit");
    assert!(!st.dirty && !st.can_undo());
}

/// A control point off the sheet, beyond the view, is reached again by a double-click,
/// which fits the sheet and every handle; with all of them on the sheet it fits the sheet.
#[test]
fn a_double_click_brings_every_handle_into_the_crease_pattern_view() {
    let mut design = state::default_design();
    let r1 = design.creases.iter().position(|c| c.id == "R1").unwrap();
    design.creases[r1].control_points[5][1] = 420.0;
    let mut h = common::harness_stepping(design, false, 1.0 / 60.0);
    let canvas = h.get_by_label(curvefold_gui::view2d::CANVAS_2D).rect();
    assert!(
        !canvas.contains(point_on_screen(&h, "R1", 5)),
        "the point starts off the view"
    );
    let empty = canvas.left_center() + egui::vec2(8.0, 0.0);
    double_click_at(&mut h, empty);
    let view = h.state().state.view.clone();
    assert!(view.pattern_zoom < 0.6, "zoomed out: {}", view.pattern_zoom);
    let tf = sheet_transform(&h);
    for p in [[0.0, 0.0], [200.0, 200.0], [0.0, 420.0]] {
        assert!(canvas.contains(tf.to_screen(p)), "{p:?} in view");
    }
    assert!(canvas.contains(point_on_screen(&h, "R1", 5)));
    // Idempotent; and once the point is back, the fit is about the sheet's again (fig10d's
    // handles lie within 6 mm of it).
    double_click_at(&mut h, empty);
    assert_eq!(h.state().state.view, view);
    h.state_mut().state.design.creases[r1].control_points[5][1] = 200.0;
    h.run();
    double_click_at(&mut h, empty);
    let zoom = h.state().state.view.pattern_zoom;
    assert!((0.9..=1.0).contains(&zoom), "zoom {zoom}");
    let tf = sheet_transform(&h);
    let st = &h.state().state;
    let handles = st.design.creases.iter().flat_map(|c| c.control_points);
    for p in handles.chain([[0.0, 0.0], [200.0, 200.0], st.design.primary.start]) {
        assert!(canvas.contains(tf.to_screen(p)), "{p:?} in view");
    }
}

/// A RESTRICT step refused on a crease whose far side is open already (fig10e as drawn:
/// every cost there carries OPTIMIZE's penalty) says the cost would rise, and by how much;
/// it said the far side would open, which it was, on every refused step.
#[test]
fn a_refusal_on_an_open_crease_says_the_cost_rose() {
    use curvefold_engine::adjust::{OPEN_PENALTY, Refusal};
    use curvefold_gui::creases::refusal_text;
    let open = |c: f64| OPEN_PENALTY + c;
    let t = refusal_text(
        &Refusal::CostRises(open(0.0045)),
        CostKind::Torsion,
        open(0.0044),
    );
    assert!(
        t.starts_with("the torsion cost would rise by 1.000e-4 1/mm or more"),
        "{t}"
    );
    // From a closed crease, a step that opens it.
    let t = refusal_text(&Refusal::CostRises(open(0.0045)), CostKind::Torsion, 0.0044);
    assert!(t.contains("far side would open"), "{t}");
    // The engine takes some steps on fig10e and refuses others (cost rises, penalised).
    let d = curvefold_formats::design_json::read(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/fig10e.json"
    )))
    .unwrap();
    let m = curvefold_engine::build(&d, 0.0).unwrap();
    let before = adjust::model_cost(&m, 1, CostKind::Torsion, f64::INFINITY);
    assert!(before >= OPEN_PENALTY, "premise: R1 is open ({before})");
    let mut rb = curvefold_engine::rebuild::Rebuilder::new();
    let (mut taken, mut rose) = (0, 0);
    for cp in 0..6 {
        for (dx, dy) in [(0.5, 0.0), (-0.5, 0.0), (0.0, 0.5), (0.0, -0.5)] {
            let p = d.creases[1].control_points[cp];
            match adjust::restrict_step(
                &mut rb,
                &d,
                before,
                (1, cp, [p[0] + dx, p[1] + dy]),
                CostKind::Torsion,
                None,
            )
            .unwrap()
            {
                Ok(_) => taken += 1,
                Err(why @ Refusal::CostRises(_)) => {
                    rose += 1;
                    let t = refusal_text(&why, CostKind::Torsion, before);
                    assert!(t.starts_with("the torsion cost would rise by"), "{t}");
                }
                Err(_) => {}
            }
        }
    }
    assert!(taken > 0 && rose > 0, "taken {taken}, rose {rose}");
}

/// A stroke whose crease would not build (across the bottom-right corner it meets one of
/// R1's far rulings only) is not added, as a stroke that does not run edge to edge is not:
/// it used to be added and leave the design without a folded form until undone.
#[test]
fn a_fold_stroke_whose_crease_does_not_build_is_not_added() {
    stroke_not_added(&[[190.0, -2.0], [196.0, 4.0], [202.0, 10.0]], "ruling");
}

/// A cost that prints as zero reads 0, not "-0.000e0 1/mm" or "-0.000°".
#[test]
fn costs_that_print_as_zero_have_no_minus_sign() {
    use curvefold_gui::creases::cost_ui;
    assert_eq!(cost_ui(CostKind::Torsion, -0.0), "0.000e0 1/mm");
    assert_eq!(cost_ui(CostKind::Angle, -1e-9), "0.000°");
    assert_eq!(cost_ui(CostKind::Area, -1e-6), "0.00 mm²");
    assert_eq!(cost_ui(CostKind::Angle, -0.5f64.to_radians()), "-0.500°");
}

/// A RESTRICT step that takes a penalty off (here R1's far side, open on fig10d-perturbed,
/// closes) is taken though the crossed area shown rises with it (6 098 → 8 720 mm²): the
/// note says why, or RESTRICT seemed to raise its own cost. (The step this was first seen
/// with, fig12's L1 from 0 to 233.5 mm², is now refused: it also took L2 from 32 mm² of
/// crossings, closed, to 1 070 mm², open, and a crease's crossed area is lowered without
/// raising the side's other creases'.)
#[test]
fn a_restrict_step_that_takes_a_penalty_off_says_why_the_cost_shown_rose() {
    let design: Design =
        serde_json::from_str(include_str!("../../../examples/fig10d-perturbed.json")).unwrap();
    let k = design.creases.iter().position(|c| c.id == "R1").unwrap();
    let mut h = harness_with(design.clone(), false);
    {
        let st = &mut h.state_mut().state;
        st.crease_ui.restrict = true;
        st.crease_ui.cost_kind = CostKind::Area;
        st.crease_ui.keep_range = false;
    }
    h.run();
    let p = design.creases[k].control_points[4];
    let to = [p[0] - 3.0, p[1]];
    let before = adjust::costs(&curvefold_engine::build(&design, 0.0).unwrap(), k).unwrap();
    assert!(h.state_mut().state.move_crease_point(k, 4, to), "taken");
    let st = &h.state().state;
    let after = adjust::costs(&curvefold_engine::build(&st.design, 0.0).unwrap(), k).unwrap();
    assert!(
        after.area > before.area + 1.0,
        "{} → {}",
        before.area,
        after.area
    );
    let note = st.crease_ui.note.clone().unwrap_or_default();
    assert!(
        note.contains("no longer pass through the folded sheet") && note.contains("may rise"),
        "{note}"
    );
    // An ordinary step that is taken has no such note.
    let mut h = harness_with(state::default_design(), false);
    h.state_mut().state.crease_ui.restrict = true;
    h.state_mut().state.crease_ui.cost_kind = CostKind::Area;
    h.run();
    let r1 = state::default_design()
        .creases
        .iter()
        .position(|c| c.id == "R1")
        .unwrap();
    let q = state::default_design().creases[r1].control_points[2];
    if h.state_mut()
        .state
        .move_crease_point(r1, 2, [q[0], q[1] + 0.001])
    {
        assert_eq!(h.state().state.crease_ui.note, None);
    }
}
