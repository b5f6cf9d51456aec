//! Behaviour tests: drive the real widgets of the app headlessly with egui_kittest.

mod common;

use curvefold_engine::{ControlMode, Param};
use curvefold_gui::app::{CONTROL_MODE, CONTROL_POINT_INDEX, FOLDING_MOTION, PARAMETER_VALUE};
use curvefold_gui::files::{ExportItem, ExportKind};
use curvefold_gui::view2d::START_HANDLE;
use curvefold_gui::{CurvefoldApp, state};
use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT, Queryable};

/// The app on the paper's primary crease alone (fig10d without its additional creases), so
/// that large parameter edits keep a buildable model.
fn harness() -> Harness<'static, CurvefoldApp> {
    let mut design = state::default_design();
    design.creases.clear();
    harness_with(design)
}

/// The app on `design`, its foldable-range job on as in the application.
fn harness_with(design: curvefold_engine::Design) -> Harness<'static, CurvefoldApp> {
    common::harness_with(design, true)
}

/// The app on `design` with its autosave in `dir`, at the default window size, after one
/// frame.
fn autosaving(
    design: curvefold_engine::Design,
    dir: &std::path::Path,
) -> Harness<'static, CurvefoldApp> {
    let app = CurvefoldApp::new(design).with_autosave(dir.to_path_buf());
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .build_ui_state(|ui, app: &mut CurvefoldApp| app.ui(ui), app);
    h.run();
    h
}

fn slider<'a>(h: &'a Harness<'static, CurvefoldApp>, label: &'a str) -> egui_kittest::Node<'a> {
    h.get_by_role_and_label(Role::Slider, label)
}

#[test]
fn default_design_builds() {
    let h = harness_with(state::default_design());
    assert_eq!(
        h.state().state.design.creases.len(),
        2,
        "fig10d has L1 and R1"
    );
    let st = &h.state().state;
    assert!(st.model.is_some(), "build error: {:?}", st.build_error);
    assert_eq!(st.design.primary.control_points.len(), 7);
    assert!(st.metrics.as_ref().is_some_and(|m| m.faces > 10));
}

/// Values that a file may hold but the fields' drag ranges do not reach are shown as they
/// are: displaying them used to clamp them (egui's default), which changed the design and
/// marked it unsaved before any edit.
#[test]
fn a_design_beyond_the_fields_ranges_opens_unchanged() {
    let mut design = state::default_design();
    design.creases.clear();
    design.sampling.spacing = 0.05;
    design.sampling.smoothing = 150.0;
    design.primary.direction = 7.0; // 401°
    design.sheet.width = 20_000.0;
    design.primary.start = [-1e-10, 0.0];
    let mut h = harness_with(design.clone());
    h.run_steps(3);
    let st = &h.state().state;
    assert_eq!(st.design, design);
    assert!(!st.dirty && !st.can_undo());
}

#[test]
fn control_point_and_parameter_value_edit_the_design() {
    let mut h = harness();
    let before = h.state().state.design.clone();
    let rebuilt = h.state().state.rebuild_count;
    assert_eq!(h.state().state.selected_param, Param::K);

    slider(&h, CONTROL_POINT_INDEX).set_value_accesskit(3.0);
    h.run();
    assert_eq!(h.state().state.selected_cp, 3);
    assert_eq!(h.state().state.design, before, "selecting must not edit");

    slider(&h, PARAMETER_VALUE).set_value_accesskit(0.02);
    h.run();
    let st = &h.state().state;
    let cp = st.design.primary.control_points[3];
    assert!((cp.k - 0.02).abs() < 1e-12, "k = {}", cp.k);
    // derive_k2d: k2D follows k cos α.
    assert!((cp.k2d - 0.02 * cp.alpha.cos()).abs() < 1e-12);
    assert_eq!(
        st.design.primary.control_points[2],
        before.primary.control_points[2]
    );
    assert!(st.rebuild_count > rebuilt, "model not rebuilt");
    let model = st.model.as_ref().expect("model");
    let mid = model.primary.s.partition_point(|&s| s < st.control_s(3));
    assert!((model.primary.samples[mid].k - 0.02).abs() < 2e-3);
    assert!(st.dirty);
}

#[test]
fn alpha_is_edited_in_degrees() {
    let mut h = harness();
    h.state_mut().state.selected_param = Param::Alpha;
    h.run();
    slider(&h, PARAMETER_VALUE).set_value_accesskit(30.0);
    h.run();
    let cp = h.state().state.design.primary.control_points[0];
    assert!(
        (cp.alpha - 30f64.to_radians()).abs() < 1e-12,
        "α = {}",
        cp.alpha
    );
}

#[test]
fn undo_restores_exactly_and_redo_reapplies() {
    let mut h = harness();
    let original = h.state().state.design.clone();
    slider(&h, PARAMETER_VALUE).set_value_accesskit(0.03);
    h.run();
    let edited = h.state().state.design.clone();
    assert_ne!(edited, original);
    assert_eq!(h.state().state.undo_stack.len(), 1);

    h.get_by_label("Undo").click();
    h.run();
    assert_eq!(h.state().state.design, original);
    assert!(!h.state().state.dirty);

    h.get_by_label("Redo").click();
    h.run();
    assert_eq!(h.state().state.design, edited);

    // Keyboard: Ctrl+Z / Ctrl+Shift+Z.
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run();
    assert_eq!(h.state().state.design, original);
    h.key_press_modifiers(
        egui::Modifiers::COMMAND | egui::Modifiers::SHIFT,
        egui::Key::Z,
    );
    h.run();
    assert_eq!(h.state().state.design, edited);
}

#[test]
fn switching_control_mode_keeps_eq_3_3() {
    let mut h = harness();
    h.get_by_label(CONTROL_MODE).click();
    h.run();
    h.get_by_label("derive α").click();
    h.run();
    // fig10d in "derive α" is no valid folded form: asked first.
    h.get_by_label("Switch anyway").click();
    h.run();
    let st = &h.state().state;
    assert_eq!(st.design.primary.control_mode, ControlMode::DeriveAlpha);
    assert_ne!(
        st.selected_param,
        Param::Alpha,
        "derived parameter is not editable"
    );
    for cp in &st.design.primary.control_points {
        assert!((cp.k2d - cp.k * cp.alpha.cos()).abs() < 1e-9, "{cp:?}");
    }
    // Edit k2D in derive-α mode: α follows.
    h.state_mut().state.selected_param = Param::K2d;
    h.run();
    slider(&h, PARAMETER_VALUE).set_value_accesskit(0.005);
    h.run();
    let cp = h.state().state.design.primary.control_points[0];
    assert!((cp.k2d - 0.005).abs() < 1e-12);
    assert!((cp.k2d - cp.k * cp.alpha.cos()).abs() < 1e-9, "{cp:?}");

    h.get_by_label(CONTROL_MODE).click();
    h.run();
    h.get_by_label("derive k").click();
    h.run();
    let st = &h.state().state;
    assert_eq!(st.design.primary.control_mode, ControlMode::DeriveK);
    for cp in &st.design.primary.control_points {
        assert!((cp.k2d - cp.k * cp.alpha.cos()).abs() < 1e-9, "{cp:?}");
    }
}

#[test]
fn folding_slider_and_play_advance_t() {
    let mut h = harness();
    slider(&h, FOLDING_MOTION).set_value_accesskit(-0.5);
    h.run();
    assert!((h.state().state.fold_t + 0.5).abs() < 1e-9);
    assert_eq!(h.state().state.model.as_ref().map(|m| m.fold), Some(-0.5));
    // The motion is not an edit of the design.
    assert!(!h.state().state.dirty);

    h.get_by_label("Play").click();
    h.run_steps(30);
    let st = &h.state().state;
    assert!(st.playing);
    assert!(st.fold_t > -0.5 + 1e-3, "T did not advance: {}", st.fold_t);
    assert_eq!(st.model.as_ref().map(|m| m.fold), Some(st.fold_t));
    h.get_by_label("Pause").click();
    h.run_steps(2);
    let t = h.state().state.fold_t;
    h.run_steps(10);
    assert_eq!(h.state().state.fold_t, t);
}

#[test]
fn dragging_the_start_point_moves_the_crease_start_and_is_one_undo_step() {
    let mut h = harness();
    let original = h.state().state.design.clone();
    assert_eq!(original.primary.start, [0.0, 0.0]);
    let c = h.get_by_label(START_HANDLE).rect().center();
    h.drag_at(c);
    h.run_steps(2);
    for k in 1..=5 {
        h.hover_at(c + egui::vec2(8.0 * k as f32, 12.0 * k as f32));
        h.run_steps(1);
    }
    h.drop_at(c + egui::vec2(40.0, 60.0));
    h.run();
    let st = &h.state().state;
    let s = st.design.primary.start;
    assert!(s[0] > 1.0 && s[1] > 1.0, "start = {s:?}");
    assert!(s[0] <= st.design.sheet.width && s[1] <= st.design.sheet.height);
    // The drag is one undo step.
    assert_eq!(st.undo_stack.len(), 1);
    let model = st.model.as_ref().expect("model");
    let p0 = model.primary.points_2d[0];
    assert!((p0.x - s[0]).abs() < 1e-6 && (p0.y - s[1]).abs() < 1e-6);
    h.state_mut().state.undo();
    assert_eq!(h.state().state.design, original);
}

#[test]
fn start_point_is_clamped_to_the_sheet() {
    let mut h = harness();
    let c = h.get_by_label(START_HANDLE).rect().center();
    h.drag_at(c);
    h.run_steps(2);
    h.hover_at(c + egui::vec2(-30.0, -30.0));
    h.run_steps(1);
    h.hover_at(c + egui::vec2(-200.0, -200.0));
    h.run_steps(1);
    h.drop_at(c + egui::vec2(-200.0, -200.0));
    h.run();
    assert_eq!(h.state().state.design.primary.start, [0.0, 0.0]);
}

/// The "Unsaved changes" prompt is modal for the keyboard too: Ctrl+Z does not undo the
/// design behind it, and Ctrl+O does not turn the New it asks about into an Open.
#[test]
fn shortcuts_wait_while_the_unsaved_changes_prompt_is_up() {
    let mut h = harness();
    slider(&h, PARAMETER_VALUE).set_value_accesskit(0.03);
    h.run();
    let edited = h.state().state.design.clone();
    h.get_by_label("File").click();
    h.run();
    h.get_by_label("New").click();
    h.run();
    assert_eq!(
        h.state().state.pending,
        Some(curvefold_gui::state::PendingAction::New)
    );
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run();
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::O);
    h.run();
    let st = &h.state().state;
    assert_eq!(st.design, edited, "Ctrl+Z behind the prompt undid the edit");
    assert_eq!(st.pending, Some(curvefold_gui::state::PendingAction::New));
    h.get_by_label("Discard changes").click();
    h.run();
    assert_eq!(h.state().state.design, curvefold_engine::Design::default());
}

#[test]
fn unsaved_changes_prompt_before_new() {
    let mut h = harness();
    slider(&h, PARAMETER_VALUE).set_value_accesskit(0.03);
    h.run();
    h.get_by_label("File").click();
    h.run();
    h.get_by_label("New").click();
    h.run();
    assert!(h.state().state.pending.is_some());
    h.get_by_label("Cancel").click();
    h.run();
    assert!(h.state().state.pending.is_none());
    assert!(h.state().state.dirty, "cancel keeps the edit");

    h.get_by_label("File").click();
    h.run();
    h.get_by_label("New").click();
    h.run();
    h.get_by_label("Discard changes").click();
    h.run();
    let st = &h.state().state;
    assert!(!st.dirty);
    assert_eq!(st.design, curvefold_engine::Design::default());
    assert!(st.undo_stack.is_empty());
}

#[test]
fn save_and_reopen_roundtrip() {
    let dir = std::env::temp_dir().join(format!("cf-gui-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join("d.json");
    let mut h = harness();
    slider(&h, PARAMETER_VALUE).set_value_accesskit(0.015);
    h.run();
    assert!(h.state_mut().save_to(path.clone()));
    assert!(!h.state().state.dirty);
    let saved = h.state().state.design.clone();
    let mut app = CurvefoldApp::new(curvefold_engine::Design::default());
    app.open_path(path.clone());
    assert_eq!(app.state.design, saved);
    app.open_path(dir.join("missing.json"));
    assert!(app.state.last_error.is_some());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn parameter_buttons_select_and_the_derived_one_is_disabled() {
    let mut h = harness();
    h.get_by_role_and_label(Role::Button, "α").click();
    h.run();
    assert_eq!(h.state().state.selected_param, Param::Alpha);
    slider(&h, PARAMETER_VALUE).set_value_accesskit(30.0);
    h.run();
    let cp = h.state().state.design.primary.control_points[0];
    assert!((cp.alpha - 30f64.to_radians()).abs() < 1e-12);
    // k2D is derived in the default mode: its button does nothing.
    h.get_by_role_and_label(Role::Button, "k2D (derived)")
        .click();
    h.run();
    assert_eq!(h.state().state.selected_param, Param::Alpha);
}

#[test]
fn clicking_a_control_point_in_the_crease_pattern_selects_it() {
    let mut h = harness();
    h.get_by_label("Control point 4").click();
    h.run();
    assert_eq!(h.state().state.selected_cp, 4);
    h.get_by_label("Control point 1").click();
    h.run();
    assert_eq!(h.state().state.selected_cp, 1);
}

#[test]
fn dragging_the_direction_handle_rotates_the_start_direction() {
    let mut h = harness();
    assert_eq!(h.state().state.design.primary.direction, 0.0);
    let start = h.get_by_label(START_HANDLE).rect().center();
    let c = h
        .get_by_label(curvefold_gui::view2d::DIRECTION_HANDLE)
        .rect()
        .center();
    h.drag_at(c);
    h.run_steps(2);
    // Swing the arm down to point straight along +y (downwards on the sheet).
    let target = start + egui::vec2(0.0, 45.0);
    for k in 1..=4 {
        h.hover_at(c + (target - c) * (k as f32 / 4.0));
        h.run_steps(1);
    }
    h.drop_at(target);
    h.run();
    let dir = h.state().state.design.primary.direction;
    assert!(
        (dir - std::f64::consts::FRAC_PI_2).abs() < 0.05,
        "direction = {dir}"
    );
    assert_eq!(h.state().state.undo_stack.len(), 1);
}

#[test]
fn orbit_drag_in_the_3d_view_changes_the_camera_not_the_design() {
    let mut h = harness();
    let design = h.state().state.design.clone();
    let yaw = h.state().state.view.yaw;
    let c = h
        .get_by_label(curvefold_gui::view3d::CANVAS_3D)
        .rect()
        .center();
    h.drag_at(c);
    h.run_steps(2);
    h.hover_at(c + egui::vec2(30.0, 0.0));
    h.run_steps(1);
    h.hover_at(c + egui::vec2(60.0, 0.0));
    h.run_steps(1);
    h.drop_at(c + egui::vec2(60.0, 0.0));
    h.run();
    assert!((h.state().state.view.yaw - yaw).abs() > 0.1);
    assert_eq!(h.state().state.design, design);
    assert!(h.state().state.undo_stack.is_empty());
}

#[test]
fn autosave_is_written_and_offered_for_recovery() {
    let dir = std::env::temp_dir().join(format!("cf-gui-autosave-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let mut h = autosaving(state::default_design(), &dir);
    assert!(
        !dir.join("autosave.json").exists(),
        "clean design is not autosaved"
    );
    slider(&h, PARAMETER_VALUE).set_value_accesskit(0.025);
    h.run();
    let edited = h.state().state.design.clone();
    let saved = curvefold_gui::files::load_design(&dir.join("autosave.json")).expect("autosave");
    assert_eq!(saved, edited);

    // A crash (no clean exit): the next start offers the autosave.
    drop(h);
    let start = || autosaving(state::default_design(), &dir);
    let mut h = start();
    // Closed without an answer: the autosave is kept for the next start (this used to count
    // as a clean exit, and the work was never offered again).
    h.get_by_label("Recover unsaved work?");
    h.state_mut().on_clean_exit();
    drop(h);
    let mut h = start();
    h.get_by_label("Recover").click();
    h.run();
    assert_eq!(h.state().state.design, edited);
    assert!(h.state().state.dirty);

    // Saved, then a crash: the saved file supersedes the autosave, which is not offered.
    let file = dir.join("saved.json");
    assert!(h.state_mut().save_to(file.clone()));
    drop(h);
    let autosave = curvefold_gui::files::Autosave::new(dir.clone());
    assert!(autosave.recoverable().is_none());
    // Edited again: the newer autosave is offered.
    std::thread::sleep(std::time::Duration::from_millis(20));
    let mut h = start();
    slider(&h, PARAMETER_VALUE).set_value_accesskit(0.02);
    h.run();
    assert_eq!(autosave.recoverable(), Some(dir.join("autosave.json")));

    // After a clean exit nothing is offered.
    h.state_mut().on_clean_exit();
    drop(h);
    let autosave = curvefold_gui::files::Autosave::new(dir.clone());
    assert!(autosave.recoverable().is_none());
    let _ = std::fs::remove_dir_all(&dir);
}

/// The slots `spawn_recovery` was asked to open (one test uses it).
static SPAWNED: std::sync::Mutex<Vec<usize>> = std::sync::Mutex::new(Vec::new());

/// After a crash with two windows open, the window started next offers the other window's
/// autosave too (it was offered only once a second window was started): opened in a new
/// window (`--recover-slot`, which recovers it as its own), discarded, or left for later.
#[test]
fn other_windows_autosaves_are_offered_after_a_crash() {
    use curvefold_gui::app::{ORPHANS_DISCARD, ORPHANS_HEADING, ORPHANS_OPEN};
    use curvefold_gui::files::Autosave;
    let dir = std::env::temp_dir().join(format!("cf-gui-orphans-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    // Window B's work in slot 1, never closed cleanly (its lock went with its process).
    let mut edited = state::default_design();
    edited.primary.control_points[0].tau = 0.0042;
    let b = Autosave {
        dir: dir.clone(),
        slot: 1,
    };
    b.write(
        &edited,
        Some(std::path::Path::new("/somewhere/fig10e.json")),
        None,
    )
    .expect("write");
    let start = |slot: Option<usize>| {
        let mut app =
            CurvefoldApp::new(state::default_design()).with_autosave_slot(dir.clone(), slot);
        app.spawn_recovery = |k| {
            SPAWNED.lock().unwrap().push(k);
            Ok(())
        };
        let mut h = Harness::builder()
            .with_size(egui::vec2(1280.0, 800.0))
            .build_ui_state(|ui, app: &mut CurvefoldApp| app.ui(ui), app);
        h.run();
        h
    };
    // Later: nothing happens, and it is offered again at the next start.
    let mut h = start(None);
    h.get_by_label(ORPHANS_HEADING);
    // While it is offered, its slot is held: a window starting now takes another one.
    let (other, _lock) = Autosave::claim(dir.clone());
    assert_eq!(other.slot, 2);
    drop(_lock);
    h.get_by_label("• unsaved work on /somewhere/fig10e.json");
    h.get_by_label("Later").click();
    h.run();
    assert!(h.query_by_label(ORPHANS_HEADING).is_none());
    drop(h);
    // Open: a window for slot 1.
    let mut h = start(None);
    h.get_by_label(ORPHANS_OPEN).click();
    h.run();
    assert_eq!(*SPAWNED.lock().unwrap(), [1]);
    drop(h);
    // That window claims slot 1 and offers its autosave as its own.
    let mut h = start(Some(1));
    assert!(h.query_by_label(ORPHANS_HEADING).is_none());
    h.get_by_label("Recover").click();
    h.run();
    assert_eq!(h.state().state.design, edited);
    drop(h);
    // Discard: slot 1's autosave is no work to recover any more.
    let mut h = start(None);
    h.get_by_label(ORPHANS_DISCARD).click();
    h.run();
    assert!(b.recoverable().is_none());
    drop(h);
    assert!(start(None).query_by_label(ORPHANS_HEADING).is_none());
    let _ = std::fs::remove_dir_all(&dir);
}

fn close_window(h: &mut Harness<'static, CurvefoldApp>) {
    h.input_mut()
        .viewports
        .entry(egui::ViewportId::ROOT)
        .or_default()
        .events
        .push(egui::ViewportEvent::Close);
}

fn sent(h: &Harness<'static, CurvefoldApp>, f: impl Fn(&egui::ViewportCommand) -> bool) -> bool {
    h.output()
        .viewport_output
        .get(&egui::ViewportId::ROOT)
        .is_some_and(|v| v.commands.iter().any(f))
}

/// Asks the window to close and checks that it stays open for the quit prompt.
fn close_and_expect_the_quit_prompt(h: &mut Harness<'static, CurvefoldApp>) {
    close_window(h);
    h.step();
    assert_eq!(
        h.state().state.pending,
        Some(curvefold_gui::state::PendingAction::Quit)
    );
    assert!(sent(h, |c| matches!(c, egui::ViewportCommand::CancelClose)));
}

#[test]
fn quitting_with_unsaved_changes_asks_first() {
    let mut h = harness();
    slider(&h, PARAMETER_VALUE).set_value_accesskit(0.03);
    h.run();
    close_and_expect_the_quit_prompt(&mut h);
    h.run();
    h.get_by_label("Discard changes").click();
    h.step();
    assert!(h.state().state.pending.is_none());
    assert!(sent(&h, |c| matches!(c, egui::ViewportCommand::Close)));
    // The window now closes without asking again.
    close_window(&mut h);
    h.step();
    assert!(!sent(&h, |c| matches!(
        c,
        egui::ViewportCommand::CancelClose
    )));
}

/// Quitting a saved design while OPTIMIZE runs asks first (its result would be lost: the
/// window closed at once); Quit then closes it.
#[test]
fn quitting_while_optimize_runs_asks_first() {
    let mut h = common::harness_with(state::default_design(), false);
    h.state_mut().state.crease_ui.max_evals = 100_000;
    h.get_by_label(curvefold_gui::app::OPTIMIZE).click();
    h.step();
    h.step();
    assert!(h.state().state.crease_ui.optimizing());
    assert!(!h.state().state.dirty);
    close_and_expect_the_quit_prompt(&mut h);
    h.step();
    h.get_by_label("Quitting stops OPTIMIZE: its result is lost.");
    h.get_by_label("Quit").click();
    h.step();
    assert!(sent(&h, |c| matches!(c, egui::ViewportCommand::Close)));
}

#[test]
fn quitting_a_saved_design_does_not_ask() {
    let mut h = harness();
    close_window(&mut h);
    h.step();
    assert!(h.state().state.pending.is_none());
    assert!(!sent(&h, |c| matches!(
        c,
        egui::ViewportCommand::CancelClose
    )));
}

#[test]
fn typing_a_value_is_one_undo_step() {
    let mut h = harness();
    let original = h.state().state.design.clone();
    type_into(&mut h, "k =", "0.0234");
    let st = &h.state().state;
    let k = st.design.primary.control_points[0].k;
    assert!((k - 0.0234).abs() < 1e-12, "k = {k}");
    assert_eq!(st.undo_stack.len(), 1, "one step for the whole typed value");
    h.state_mut().state.undo();
    assert_eq!(h.state().state.design, original);
}

/// Types `text` into the spin button `label` and presses Enter.
fn type_into(h: &mut Harness<'static, CurvefoldApp>, label: &str, text: &str) {
    type_without_enter(h, label, text);
    h.key_press(egui::Key::Enter);
    h.run();
}

/// Types `text` into the spin button `label`, its old text cleared, and leaves it there
/// (no Enter: the field still has the keyboard).
fn type_without_enter(h: &mut Harness<'static, CurvefoldApp>, label: &str, text: &str) {
    h.get_by_role_and_label(Role::SpinButton, label).click();
    h.run();
    h.get_by_role_and_label(Role::SpinButton, label).focus();
    h.run();
    for _ in 0..12 {
        h.key_press(egui::Key::Backspace);
        h.key_press(egui::Key::Delete);
    }
    h.run();
    for ch in text.chars() {
        h.get_by_role_and_label(Role::SpinButton, label)
            .type_text(&ch.to_string());
        h.run();
    }
}

/// A typed parameter is held to the design's limits (1e9 set k to it, and the model
/// failed on it), and "nan" or "inf" is no edit (a bounded field took NaN as its maximum).
#[test]
fn typed_values_keep_to_the_limits_and_nan_is_no_edit() {
    let mut h = harness();
    type_into(&mut h, "k =", "1e9");
    let k = h.state().state.design.primary.control_points[0].k;
    assert_eq!(k, curvefold_engine::design::limits::MAX_CURVATURE);
    h.state_mut().state.undo();
    h.run();
    // The slider's own number field (the slider does not clamp) too.
    slider(&h, PARAMETER_VALUE).set_value_accesskit(1e9);
    h.run();
    let k = h.state().state.design.primary.control_points[0].k;
    assert_eq!(k, curvefold_engine::design::limits::MAX_CURVATURE);
    h.state_mut().state.undo();
    h.run();
    let before = h.state().state.design.clone();
    for (field, named) in [("k =", "k of control point 0"), ("start x", "start x")] {
        type_into(&mut h, field, "nan");
        type_into(&mut h, field, "inf");
        // Said (it was dropped without a word), as is text that is no number, with the
        // field's name.
        let err = h.state().state.last_error.clone().unwrap_or_default();
        assert!(
            err.contains(&format!("{named}: \"inf\" is not a finite number")),
            "{field}: {err}"
        );
        type_into(&mut h, field, "abc");
        let err = h.state().state.last_error.clone().unwrap_or_default();
        assert!(
            err.contains(&format!("{named}: \"abc\" is not a finite number")),
            "{field}: {err}"
        );
    }
    assert_eq!(h.state().state.design, before);
    // A number typed is no such error.
    h.state_mut().state.last_error = None;
    type_into(&mut h, "start x", "10");
    assert_eq!(h.state().state.last_error, None);
}

/// A geometry field's edit clamped to its range says so (it was silent), and the crease
/// length's range is the design's (ten sheet diagonals): 1e9 typed was clamped to 250 km,
/// then refused, reporting 250000 as what was typed.
#[test]
fn a_clamped_geometry_edit_says_so() {
    let mut h = harness();
    type_into(&mut h, "crease length", "1e9");
    let st = &h.state().state;
    let longest = 10.0 * st.design.sheet.width.hypot(st.design.sheet.height);
    assert!(
        (st.design.primary.length - longest).abs() < 1e-9,
        "{}",
        st.design.primary.length
    );
    assert_eq!(st.last_error, None);
    let info = st.last_info.clone().unwrap_or_default();
    assert!(
        info.starts_with("crease length: 2828.4271 mm, the most it can be (1 to 2828.4271 mm)"),
        "{info}"
    );
    type_into(&mut h, "sheet width", "-5");
    let info = h.state().state.last_info.clone().unwrap_or_default();
    assert!(
        info.starts_with("sheet width: 1 mm, the least it can be"),
        "{info}"
    );
    // An edit within the range says nothing of the kind.
    h.state_mut().state.last_info = None;
    type_into(&mut h, "sheet width", "150");
    assert_eq!(h.state().state.last_info, None);
}

/// A long value does not widen the control panel: k = 1000 1/mm shown as "1000.00000" in
/// the slider's field widened it by 20 points for good, and its labels were cut at its edge.
#[test]
fn a_long_parameter_value_does_not_widen_the_panel() {
    let mut h = harness();
    h.run();
    let left = |h: &Harness<'static, CurvefoldApp>| h.get_by_label("View:").rect().left();
    let before = left(&h);
    type_into(&mut h, "k =", "-1000");
    h.run();
    assert_eq!(h.state().state.design.primary.control_points[0].k, -1000.0);
    assert!((left(&h) - before).abs() < 0.5, "{before} → {}", left(&h));
}

/// So do a primary control point's parameter and OPTIMIZE's evaluation budget: 1e6 typed for
/// k became 1000 1/mm, and 0 evaluations 1, without a word.
#[test]
fn a_clamped_parameter_or_budget_says_so() {
    let mut h = harness();
    type_into(&mut h, "k =", "1e6");
    let st = &h.state().state;
    assert_eq!(st.design.primary.control_points[0].k, 1000.0);
    let info = st.last_info.clone().unwrap_or_default();
    assert_eq!(
        info,
        "k of control point 0: 1000 1/mm, the most it can be (-1000 to 1000 1/mm)"
    );
    type_into(&mut h, "max evaluations", "0");
    let st = &h.state().state;
    assert_eq!(st.crease_ui.max_evals, 1);
    let info = st.last_info.clone().unwrap_or_default();
    assert_eq!(
        info,
        "max evaluations: 1, the least it can be (1 to 100000)"
    );
    // Within the limits, nothing of the kind.
    h.state_mut().state.last_info = None;
    type_into(&mut h, "max evaluations", "500");
    assert_eq!(h.state().state.crease_ui.max_evals, 500);
    assert_eq!(h.state().state.last_info, None);
}

/// The Metrics section, the left panel's last, keeps its height while the model does not
/// build: shrunk to one error line, it moved everything above it under the pointer of a
/// panel scrolled to its end.
#[test]
fn the_metrics_section_keeps_its_height_while_the_model_does_not_build() {
    let mut h = harness();
    h.run();
    let built = h.state().state.metrics_height;
    assert!(built > 200.0, "{built}");
    // A crease too short to sample: no model.
    h.state_mut().state.design.primary.start = [0.0, 0.0];
    h.state_mut().state.design.primary.direction = std::f64::consts::PI;
    h.run();
    h.run();
    assert!(
        h.state().state.model.is_none(),
        "{:?}",
        h.state().state.build_error
    );
    assert_eq!(h.state().state.metrics_height, built);
    let end = h.get_by_label_contains("curvefold 0.").rect().bottom();
    let heading = h.get_by_label("Metrics").rect().top();
    assert!(
        end - heading >= built - 30.0,
        "{} of {built}",
        end - heading
    );
}

#[test]
fn importing_a_p_txt_replaces_the_design_without_a_file_path() {
    let dir = std::env::temp_dir().join(format!("cf-gui-ptxt-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let p = dir.join("P.txt");
    let rows: String = (0..5)
        .map(|i| format!("0.01 0.001 {} 0\n", 0.5 + 0.05 * i as f64))
        .collect();
    std::fs::write(&p, format!("10 0 # test\n5\n{rows}")).expect("write");
    let mut h = harness();
    h.state_mut().open_path(p);
    h.run();
    let st = &h.state().state;
    assert_eq!(st.last_error, None);
    assert_eq!(st.design.primary.control_points.len(), 5);
    assert!(st.path.is_none(), "an import is not the document's file");
    let cp = st.design.primary.control_points[2];
    assert!((cp.k2d - 0.01 * 0.6f64.cos()).abs() < 1e-9, "{cp:?}");
    assert!(st.model.is_some());
    // A broken file is reported, not fatal.
    let bad = dir.join("bad.txt");
    std::fs::write(&bad, "11 0\n").expect("write");
    h.state_mut().open_path(bad);
    h.run();
    assert!(h.state().state.last_error.is_some());
    assert_eq!(h.state().state.design.primary.control_points.len(), 5);
    // A good file opened next clears that error, also when it holds the design shown (the
    // error stayed beside "Opened …", as nothing in the design changed).
    h.state_mut().open_path(dir.join("P.txt"));
    h.run();
    let st = &h.state().state;
    assert_eq!(st.last_error, None);
    assert!(
        st.last_info
            .as_ref()
            .is_some_and(|i| i.starts_with("Opened"))
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Export > PNG picture writes the model's render (the crease pattern and the folded form,
/// as `curvefold render --view both`), not a screenshot of the window (panels, banners and
/// all, which is an item of its own).
#[test]
fn png_export_from_the_menu_writes_a_render_of_the_model() {
    let dir = std::env::temp_dir().join(format!("cf-gui-png-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let path = dir.join("design.png");
    let mut h = harness_with(state::default_design());
    h.run();
    common::export_via_menu(&mut h, ExportKind::Png, &path);
    let st = &h.state().state;
    assert_eq!(st.last_error, None);
    let png = std::fs::read(&path).expect("written at once");
    let model = st.model.as_ref().expect("model");
    let want = curvefold_formats::render::png(model, curvefold_formats::render::View::Both, 1600)
        .expect("render");
    assert_eq!(png, want);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn gltf_export_from_the_menu_writes_a_gltf_2_file() {
    let dir = std::env::temp_dir().join(format!("cf-gui-gltf-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let path = dir.join("folded.gltf");
    let mut h = harness_with(state::default_design());
    h.state_mut().state.fold_t = 0.5;
    h.run();
    common::export_via_menu(&mut h, ExportKind::Gltf, &path);
    let st = &h.state().state;
    assert_eq!(st.last_error, None);
    // The model shown is written, at the motion's T, and the message says so (and that
    // fig10d at T = 0.5 is not a valid folded form).
    let info = st.last_info.clone().unwrap_or_default();
    assert!(
        info.starts_with(&format!(
            "Exported {} (the folding motion's position T = 0.500; Reset T exports the design at T = 0); note: {}",
            path.display(),
            curvefold_gui::files::NOT_VALID_EXPORT
        )),
        "{info}"
    );
    let text = std::fs::read_to_string(&path).expect("the glTF file is written");
    let doc: serde_json::Value = serde_json::from_str(&text).expect("JSON");
    assert_eq!(doc["asset"]["version"], "2.0");
    let meshes = doc["meshes"].as_array().expect("meshes");
    assert!(!meshes.is_empty());
    // The mesh is the folded form at T = 0.5: as many triangles as the model's faces fan
    // into, and not flat (the sheet is in x-z after the y-up turn, so y varies).
    let model = st.model.as_ref().expect("model");
    let triangles: usize = model.faces.iter().map(|f| f.vertices.len() - 2).sum();
    let prim = &meshes[0]["primitives"][0];
    let acc = &doc["accessors"];
    let idx = prim["indices"].as_u64().expect("indices") as usize;
    assert_eq!(acc[idx]["count"].as_u64(), Some(3 * triangles as u64));
    let pos = &acc[prim["attributes"]["POSITION"].as_u64().expect("POSITION") as usize];
    let (lo, hi) = (
        pos["min"].as_array().expect("min"),
        pos["max"].as_array().expect("max"),
    );
    let extent = |i: usize| hi[i].as_f64().unwrap_or(0.0) - lo[i].as_f64().unwrap_or(0.0);
    assert!(extent(1) > 0.005, "folded: {lo:?} .. {hi:?}");
    let names: Vec<_> = std::fs::read_dir(&dir)
        .expect("dir")
        .map(|e| e.expect("entry").file_name())
        .collect();
    assert_eq!(
        names,
        ["folded.gltf"],
        "written atomically, no temporary left"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `design`'s additional creases as the original system's `bspline.txt` (left creases
/// first, each side from the primary crease outwards, every number in full precision).
fn bspline_txt(design: &curvefold_engine::Design) -> String {
    use curvefold_engine::Side;
    let side = |s: Side| design.creases.iter().filter(move |c| c.side == s);
    let mut text = format!(
        "{} {}// lcrcnt rcrcnt\n",
        side(Side::Left).count(),
        side(Side::Right).count()
    );
    for (flag, s) in [(-1, Side::Left), (1, Side::Right)] {
        for (i, c) in side(s).enumerate() {
            text += &format!("1 {flag} {i} // c0/CP rl org_c0_idx\n");
            for p in c.control_points {
                text += &format!("{} {}\n", p[0], p[1]);
            }
        }
    }
    text
}

/// A file dropped on the window (what eframe hands egui on a desktop).
#[derive(Debug)]
struct Dropped(std::path::PathBuf);

impl egui::DroppedFile for Dropped {
    fn path(&self) -> &std::path::Path {
        &self.0
    }
    fn bytes(&self) -> Result<Vec<u8>, String> {
        std::fs::read(&self.0).map_err(|e| e.to_string())
    }
}

impl Dropped {
    fn handle(p: &std::path::Path) -> egui::DroppedFileHandle {
        std::sync::Arc::new(Dropped(p.to_path_buf()))
    }
}

/// A scratch folder for one test.
fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("cf-gui-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

#[test]
fn a_fold_export_reopens_as_its_design_and_save_does_not_write_over_it() {
    let dir = scratch("fold-open");
    let design = state::default_design();
    let model = curvefold_engine::build(&design, 0.0).expect("fig10d builds");
    let fold = dir.join("d.fold");
    let text = curvefold_formats::fold::to_string(&design, &model);
    std::fs::write(&fold, &text).expect("write");
    let mut h = harness();
    h.state_mut().open_path(fold.clone());
    h.run();
    let st = &h.state().state;
    assert_eq!(st.last_error, None);
    assert_eq!(st.design, design, "the FOLD file's curvefold:design");
    assert!(st.model.is_some());
    assert!(
        st.path.is_none(),
        "Save must ask for a design file, not write JSON over the FOLD export"
    );
    // Named in the title as the file it came from (it read "untitled").
    assert_eq!(h.state().document_name(), "d.fold (imported)");
    h.state_mut().state.test_edit();
    h.run();
    // With dialogs off, Save without a path and no answer writes nothing.
    assert!(!h.state_mut().save(false));
    assert_eq!(std::fs::read_to_string(&fold).expect("read"), text);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A FOLD exported part-way through the folding motion opens at that T, showing the
/// model the file holds, and says so; the slider then goes on from there.
#[test]
fn a_fold_export_opens_at_the_folding_position_it_was_written_at() {
    let dir = scratch("fold-at");
    let design = state::default_design();
    let model = curvefold_engine::build(&design, -0.25).expect("fig10d builds at T = -0.25");
    let fold = dir.join("d.fold");
    std::fs::write(&fold, curvefold_formats::fold::to_string(&design, &model)).expect("write");
    let mut h = harness();
    h.state_mut().state.fold_t = 0.5;
    h.state_mut().open_path(fold);
    h.run();
    let st = &h.state().state;
    assert_eq!(st.last_error, None);
    assert_eq!(st.fold_t, -0.25);
    let shown = st.model.as_ref().expect("model");
    assert_eq!(shown.fold, -0.25);
    assert_eq!(
        shown.vertices_3d, model.vertices_3d,
        "the model the file holds"
    );
    let info = st.last_info.as_deref().unwrap_or("");
    assert!(info.contains("T = -0.2500"), "{info}");
    // An animation holds many positions: its design opens at T = 0, and the message says
    // what the file is.
    let models: Vec<_> = [-1.0, -0.5, 0.0]
        .iter()
        .map(|&t| curvefold_engine::build(&design, t).expect("builds"))
        .collect();
    let anim = dir.join("motion.fold");
    let text =
        serde_json::to_string(&curvefold_formats::fold::animation(&design, &models)).unwrap();
    std::fs::write(&anim, text).expect("write");
    h.state_mut().open_path(anim);
    h.run();
    let st = &h.state().state;
    assert_eq!(st.last_error, None);
    assert_eq!(st.fold_t, 0.0);
    let info = st.last_info.as_deref().unwrap_or("");
    assert!(
        info.contains("a folding motion of 3 frames (T = -1.0000 .. 0.0000): its design, at T = 0"),
        "{info}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn dropping_the_originals_p_txt_and_bspline_txt_opens_fig10d_with_its_creases() {
    let dir = scratch("drop");
    let fig10d = state::default_design();
    let (p, b) = (dir.join("P.txt"), dir.join("bspline.txt"));
    let rows: String = (fig10d.primary.control_points.iter())
        .map(|c| format!("{} {} {} {}\n", c.k, c.tau, c.alpha, c.k2d))
        .collect();
    let n = fig10d.primary.control_points.len();
    std::fs::write(
        &p,
        format!("10 0 # file type, mode\n{n} # plot count\n{rows}"),
    )
    .expect("P");
    std::fs::write(&b, bspline_txt(&fig10d)).expect("bspline");
    let mut primary_only = state::default_design();
    primary_only.creases.clear();
    let mut h = harness_with(primary_only);
    // Dropped on the window together, in either order; the state has no unsaved changes,
    // so no prompt.
    h.input_mut().dropped_files = vec![Dropped::handle(&b), Dropped::handle(&p)];
    h.run();
    let st = &h.state().state;
    assert_eq!(st.last_error, None);
    assert_eq!(
        st.design.creases, fig10d.creases,
        "L1 and R1 from bspline.txt"
    );
    assert!(st.path.is_none(), "imported, not the document's file");
    assert!(st.model.is_some(), "{:?}", st.build_error);
    assert!(
        st.last_info
            .as_deref()
            .is_some_and(|i| i.contains("bspline.txt"))
    );

    // The other order.
    let mut h3 = harness();
    h3.input_mut().dropped_files = vec![Dropped::handle(&p), Dropped::handle(&b)];
    h3.run();
    assert_eq!(
        h3.state().state.design,
        h.state().state.design,
        "P.txt first"
    );

    // The folder holding both (the original's sample layout), dropped on the window.
    let mut h2 = harness();
    h2.input_mut().dropped_files = vec![Dropped::handle(&dir)];
    h2.run();
    let st2 = &h2.state().state;
    assert_eq!(st2.last_error, None);
    assert_eq!(
        st2.design,
        h.state().state.design,
        "the folder's P.txt and bspline.txt"
    );
    assert!(st2.path.is_none(), "Save must not write into the folder");

    // P.txt opened alone (File ▸ Open, the command line) brings the bspline.txt beside it,
    // as its folder does: its creases were left out without a word.
    let mut h4 = harness();
    h4.state_mut().open_path(p.clone());
    h4.run();
    let st4 = &h4.state().state;
    assert_eq!(st4.last_error, None);
    assert_eq!(st4.design, h.state().state.design, "P.txt with bspline.txt");
    assert!(
        (st4.last_info.as_deref()).is_some_and(|i| i.contains("bspline.txt")),
        "{:?}",
        st4.last_info
    );

    // A bspline.txt alone replaces the creases as one undoable edit.
    let mut one = fig10d.clone();
    one.creases.retain(|c| c.id == "R1");
    one.creases[0].control_points[3][0] -= 20.0;
    let b1 = dir.join("r1.txt");
    std::fs::write(&b1, bspline_txt(&one)).expect("write");
    h.state_mut().drop_files(vec![b1]);
    h.run();
    let st = &h.state().state;
    assert_eq!(st.last_error, None);
    assert_eq!(st.design.creases, one.creases);
    h.state_mut().state.undo();
    h.run();
    assert_eq!(h.state().state.design.creases, fig10d.creases, "undo");

    // A .txt that is neither file, or two designs, change nothing and say why.
    let junk = dir.join("notes.txt");
    std::fs::write(&junk, "hello\n").expect("write");
    for drop in [vec![junk.clone()], vec![p.clone(), p.clone()]] {
        h.state_mut().state.last_error = None;
        h.state_mut().drop_files(drop);
        h.run();
        let st = &h.state().state;
        assert!(st.last_error.is_some());
        assert_eq!(st.design.creases, fig10d.creases);
    }
    assert!((h.state().state.last_error.as_deref()).is_some_and(|e| e.contains("drop one design")),);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_bad_bspline_txt_is_named_with_the_reason_and_changes_nothing() {
    let dir = scratch("bad-bspline");
    let fig10d = state::default_design();
    let cases = [
        ("1 0\n1 -1 0\n0 0\n1 1\n2 2\n3 3\n4 4\n", "5 control points"),
        ("1 0\n1 -1 0\n0 0\n1 1\nNaN 2\n3 3\n4 4\n5 5\n", "line 5"),
    ];
    let mut h = harness_with(fig10d.clone());
    for (text, why) in cases {
        let b = dir.join("bspline.txt");
        std::fs::write(&b, text).expect("write");
        h.state_mut().import_creases(&b);
        h.run();
        let st = &h.state().state;
        let e = st.last_error.clone().expect("an error");
        assert!(e.contains("bspline.txt") && e.contains(why), "{e}");
        assert_eq!(st.design, fig10d);
        assert!(!st.can_undo(), "nothing to undo");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_design_json_dropped_with_a_bspline_txt_is_unsaved_work_and_a_drop_asks_first() {
    let dir = scratch("json-bspline");
    let mut primary_only = state::default_design();
    primary_only.creases.clear();
    let json = dir.join("primary.json");
    curvefold_gui::files::save_design(&json, &primary_only).expect("save");
    let saved = std::fs::read_to_string(&json).expect("read");
    let b = dir.join("bspline.txt");
    std::fs::write(&b, bspline_txt(&state::default_design())).expect("write");
    let mut h = harness();
    h.input_mut().dropped_files = vec![Dropped::handle(&json), Dropped::handle(&b)];
    h.run();
    let st = &h.state().state;
    assert_eq!(st.last_error, None);
    assert_eq!(st.design.creases.len(), 2);
    assert!(st.dirty, "the creases are not in primary.json");
    assert!(
        st.path.is_none(),
        "Save must not write over primary.json unasked"
    );

    // With unsaved changes a drop asks first and changes nothing until answered.
    let before = h.state().state.design.clone();
    h.input_mut().dropped_files = vec![Dropped::handle(&json)];
    h.run();
    assert_eq!(h.state().state.design, before);
    assert!(
        h.state().state.pending.is_some(),
        "the unsaved-changes prompt"
    );
    h.get_by_label("Discard changes").click();
    h.run();
    let st = &h.state().state;
    assert_eq!(st.design, primary_only);
    assert_eq!(st.path.as_deref(), Some(json.as_path()));
    assert!(!st.dirty);
    assert_eq!(std::fs::read_to_string(&json).expect("read"), saved);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_broken_p_txt_dropped_is_reported_with_its_line() {
    let dir = scratch("bad-p");
    let p = dir.join("P.txt");
    std::fs::write(&p, "10 0 # file type, mode\n3 # plot count\n0.01 0.001\n").expect("write");
    let mut h = harness_with(state::default_design());
    h.input_mut().dropped_files = vec![Dropped::handle(&p)];
    h.run();
    let st = &h.state().state;
    let e = st.last_error.clone().expect("an error");
    assert!(e.contains("P.txt") && e.contains("line 3"), "{e}");
    assert_eq!(st.design, state::default_design());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn reset_after_undoing_an_import_restores_the_crease_as_it_was_loaded() {
    let dir = scratch("reset-import");
    let fig10d = state::default_design();
    let mut moved = fig10d.clone();
    for c in &mut moved.creases {
        c.control_points[2][0] += 3.0;
    }
    let b = dir.join("bspline.txt");
    std::fs::write(&b, bspline_txt(&moved)).expect("write");
    let mut h = harness_with(fig10d.clone());
    h.state_mut().import_creases(&b);
    h.run();
    assert_eq!(h.state().state.design.creases, moved.creases);
    h.state_mut().state.undo();
    h.run();
    assert_eq!(h.state().state.design.creases, fig10d.creases);
    // An edit of L1 (one undo step), then RESET of L1.
    let edit_and_reset = |h: &mut Harness<'static, CurvefoldApp>| {
        let st = &mut h.state_mut().state;
        st.design.creases[0].control_points[1][1] += 2.0;
        st.commit();
        st.crease_ui.selected = 0;
        st.reset_selected_crease();
        h.run();
    };
    // Back to L1 as loaded with fig10d, not as imported.
    edit_and_reset(&mut h);
    assert_eq!(h.state().state.design.creases, fig10d.creases);
    // Import, undo, redo: RESET of the imported crease restores it as imported.
    let mut h = harness_with(fig10d.clone());
    h.state_mut().import_creases(&b);
    h.state_mut().state.undo();
    h.state_mut().state.redo();
    h.run();
    assert_eq!(h.state().state.design.creases, moved.creases);
    edit_and_reset(&mut h);
    assert_eq!(h.state().state.design.creases, moved.creases);
    let _ = std::fs::remove_dir_all(&dir);
}

/// fig10d with control point 3's k doubled: L1 then crosses P and the model cannot be built.
fn broken_design() -> curvefold_engine::Design {
    let mut d = state::default_design();
    let cp = &mut d.primary.control_points[3];
    cp.k = 0.02;
    d.primary.normalize();
    d
}

/// Shrinking the window and enlarging it again gives the 3D view its zoom back (it scaled
/// by the smaller of the two sides' ratios each time, and the model stayed tiny).
#[test]
fn the_3d_view_keeps_its_zoom_through_a_resize_and_back() {
    let mut h = harness_with(state::default_design());
    h.run();
    let zoom = h.state().state.view.zoom;
    for size in [egui::vec2(800.0, 500.0), egui::vec2(1280.0, 800.0)] {
        h.set_size(size);
        h.run();
    }
    let back = h.state().state.view.zoom;
    assert!((back / zoom - 1.0).abs() < 1e-3, "zoom {zoom} → {back}");
}

/// The Export menu's paper thickness makes OBJ, STL and glTF the closed solid (as the CLI's
/// `--thickness`).
#[test]
fn the_export_menus_thickness_writes_the_solid() {
    use curvefold_gui::app::{EXPORT_STROKE, EXPORT_THICKNESS};
    let mut h = harness_with(state::default_design());
    h.run();
    h.get_by_label("File").click();
    h.run();
    h.get_by_label("Export").click();
    h.run();
    // (And the SVG's line width, as the CLI's --stroke.)
    type_into(&mut h, EXPORT_STROKE, "0.05");
    assert_eq!(h.state().state.export.stroke_mm, 0.05);
    {
        let st = &h.state().state;
        let path = scratch("stroke").join("thin.svg");
        let model = st.model.as_ref().expect("model");
        curvefold_gui::files::export(ExportKind::Svg, &path, &st.design, model, &st.export)
            .expect("export");
        let svg = std::fs::read_to_string(&path).unwrap();
        assert!(
            svg.contains("stroke-width=\"0.05\"") && !svg.contains("stroke-width=\"0.3\""),
            "{svg}"
        );
    }
    type_into(&mut h, EXPORT_THICKNESS, "0.3");
    let st = &h.state().state;
    assert_eq!(st.export.thickness_mm, 0.3);
    let model = st.model.as_ref().expect("model");
    let dir = scratch("thick");
    let path = dir.join("solid.stl");
    curvefold_gui::files::export(ExportKind::Stl, &path, &st.design, model, &st.export)
        .expect("export");
    let want = curvefold_formats::mesh::solid(model, 0.3);
    assert_eq!(want.open_edges, 0);
    assert_eq!(std::fs::read(&path).unwrap(), want.stl());
    let path = dir.join("solid.gltf");
    curvefold_gui::files::export(ExportKind::Gltf, &path, &st.design, model, &st.export)
        .expect("export");
    let opt = curvefold_formats::gltf::GltfOptions { thickness_mm: 0.3 };
    let gltf = curvefold_formats::gltf::to_string(model, &opt).unwrap();
    assert_eq!(std::fs::read_to_string(&path).unwrap(), gltf);
    assert!(gltf.contains("\"paper edge\""));
    let _ = std::fs::remove_dir_all(&dir);
}

/// Without a model the exports are disabled in the menu (they led through the file dialog
/// to "There is no model to export"); the window's screenshot stays.
#[test]
fn exports_are_disabled_without_a_model() {
    for (design, built) in [(broken_design(), false), (state::default_design(), true)] {
        let mut h = harness_with(design);
        h.run();
        assert_eq!(h.state().state.model.is_some(), built);
        h.get_by_label("File").click();
        h.run();
        h.get_by_label("Export").click();
        h.run();
        for kind in ExportKind::ALL {
            let disabled = h.get_by_label(kind.label()).accesskit_node().is_disabled();
            assert_eq!(disabled, !built, "{} with a model: {built}", kind.label());
        }
        let shot = h.get_by_label(curvefold_gui::app::SCREENSHOT_ITEM);
        assert!(!shot.accesskit_node().is_disabled());
    }
}

/// Where the model cannot be built, the primary crease is still drawn from the design, and
/// its control points can still be picked to undo the edit (they used to vanish with it).
#[test]
fn without_a_model_the_primary_crease_s_control_points_can_still_be_picked() {
    let mut h = harness_with(broken_design());
    h.run();
    let st = &h.state().state;
    assert!(
        st.model.is_none() && st.build_error.is_some(),
        "premise: no model"
    );
    h.get_by_label("Control point 4").click();
    h.run();
    assert_eq!(h.state().state.selected_cp, 4);
    h.get_by_label("Control point 2").click();
    h.run();
    assert_eq!(h.state().state.selected_cp, 2);
}

/// The design's flat primary crease (drawn without a model) is the model's own.
#[test]
fn the_primary_crease_from_the_design_is_the_models() {
    let d = state::default_design();
    let m = curvefold_engine::build(&d, 0.0).unwrap();
    let line = curvefold_gui::view2d::primary_from_design(&d);
    assert!(line.len() > 100);
    let mut worst = 0.0_f64;
    for (s, p) in &line {
        if let Some(q) = state::crease_point_at(&m, *s) {
            worst = worst.max((p[0] - q[0]).hypot(p[1] - q[1]));
        }
    }
    // The model's crease is a polygon through points of the same curve, 5 mm apart: its
    // chords are within k·h²/8 = 0.03 mm of it.
    assert!(worst < 0.05, "{worst} mm");
}

/// Switching the control mode keeps the control points' values but changes what is
/// interpolated between them, so the crease moves a little: the app says how far.
#[test]
fn switching_control_mode_says_how_far_the_crease_moved() {
    let mut h = harness();
    h.get_by_label(CONTROL_MODE).click();
    h.run();
    h.get_by_label("derive α").click();
    h.run();
    h.get_by_label("Switch anyway").click();
    h.run();
    let info = h.state().state.last_info.clone().unwrap_or_default();
    let moved: f64 = info
        .split("moved by up to ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("no distance in {info:?}"));
    assert!(moved > 0.0 && moved < 50.0, "{info}");
}

/// A RESTRICT refusal is about the drag it refused: undo, redo, OPTIMIZE, REMOVE and RESET
/// clear it (it used to stay on the canvas through all of them).
#[test]
fn undo_clears_a_restrict_note() {
    let mut h = harness_with(state::default_design());
    let st = &mut h.state_mut().state;
    st.design.primary.control_points[0].tau = 0.0015;
    st.commit();
    st.crease_ui.note = Some("RESTRICT: move refused".into());
    st.undo();
    assert_eq!(st.crease_ui.note, None);
    st.crease_ui.note = Some("RESTRICT: move refused".into());
    st.redo();
    assert_eq!(st.crease_ui.note, None);
    st.crease_ui.note = Some("RESTRICT: move refused".into());
    st.reset_selected_crease();
    assert_eq!(st.crease_ui.note, None);
}

/// Recovered work goes back on the document it was made on: Save writes to that file (it
/// used to come back untitled, asking where to save), and Undo reaches the file as saved.
#[test]
fn recovered_work_is_on_its_document_again() {
    let dir = std::env::temp_dir().join(format!("cf-gui-recover-doc-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let doc = dir.join("my design.json");
    curvefold_gui::files::save_design(&doc, &state::default_design()).unwrap();
    let state_dir = dir.join("state");
    let start = || autosaving(state::default_design(), &state_dir);
    let mut h = start();
    h.state_mut().open_path(doc.clone());
    h.run();
    slider(&h, PARAMETER_VALUE).set_value_accesskit(0.025);
    h.run();
    let edited = h.state().state.design.clone();
    assert!(h.state().state.dirty);
    // A crash: no clean exit.
    drop(h);
    let mut h = start();
    h.get_by_label_contains("unsaved work on");
    h.get_by_label("Recover").click();
    h.run();
    let st = &h.state().state;
    assert_eq!(st.design, edited);
    assert!(st.dirty, "recovered work is unsaved");
    assert_eq!(st.path.as_deref(), Some(doc.as_path()));
    // Undo goes back to the document as saved (it was disabled), Redo to the work.
    assert!(st.can_undo());
    h.state_mut().state.undo();
    assert_eq!(h.state().state.design, state::default_design());
    assert!(!h.state().state.dirty, "undone to the file as saved");
    h.state_mut().state.redo();
    assert!(h.state().state.dirty);
    assert_eq!(h.state().state.design, edited);
    // Save writes it to its document.
    assert!(h.state_mut().save(false));
    assert_eq!(curvefold_gui::files::load_design(&doc).unwrap(), edited);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A message coming or going does not move the panels: the message line under the menu is
/// there, empty, without one (a click meant for STOP as OPTIMIZE ended, when its message
/// appeared, used to land on OPTIMIZE).
#[test]
fn a_message_does_not_move_the_controls() {
    let mut h = harness();
    h.run();
    let at = |h: &Harness<'static, CurvefoldApp>| h.get_by_label("Undo").rect();
    h.state_mut().state.last_info = None;
    h.state_mut().state.last_error = None;
    h.run();
    let without = at(&h);
    h.state_mut().state.last_info = Some("Exported somewhere".into());
    h.run();
    let with_info = at(&h);
    h.state_mut().state.last_error = Some("something failed".into());
    h.run();
    let with_both = at(&h);
    assert_eq!(without, with_info);
    assert_eq!(without, with_both);
    h.get_by_label("Exported somewhere");
}

/// While Play (or a drag) defers the metrics, the crease pattern's warnings, which come from
/// them, are left out rather than shown for another T: Play used to show the crossings of
/// T = −1 over the whole motion.
#[test]
fn deferred_metrics_are_not_shown_as_current() {
    let mut h = harness_with(state::default_design());
    h.run();
    let st = &mut h.state_mut().state;
    assert!(st.current_metrics().is_some());
    st.defer_analysis = true;
    st.fold_t = -0.5;
    st.refresh();
    assert!(st.metrics.is_some(), "the older metrics are kept");
    assert!(st.current_metrics().is_none(), "but not as the model's");
    st.defer_analysis = false;
    st.refresh();
    assert!(st.current_metrics().is_some());
}

/// An edit that is autosaved and then undone back to the design as opened leaves nothing to
/// recover after a crash: the next start offered the autosave, the same design as its file.
#[test]
fn undoing_back_to_the_opened_design_leaves_nothing_to_recover() {
    let dir = std::env::temp_dir().join(format!("cf-undo-clean-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let mut design = state::default_design();
    design.creases.clear();
    let mut h = autosaving(design, &dir);
    let autosave = curvefold_gui::files::Autosave::new(dir.clone());
    assert!(autosave.recoverable().is_none(), "nothing at the start");
    slider(&h, PARAMETER_VALUE).set_value_accesskit(0.02);
    h.run();
    assert!(h.state().state.dirty);
    assert!(autosave.recoverable().is_some(), "the edit is autosaved");
    h.get_by_label("Undo").click();
    h.run();
    assert!(!h.state().state.dirty);
    assert!(autosave.recoverable().is_none(), "nothing left to recover");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A message from before an edit (here OPTIMIZE's kind: an edit's result) goes when the next
/// edit begins; one set by the edit's own frame stays; an error too.
#[test]
fn a_message_goes_when_the_next_edit_begins() {
    let mut h = harness_with(state::default_design());
    h.run();
    h.state_mut().state.last_info = Some("OPTIMIZE R1: torsion 0.0199 to 0.0074".into());
    h.state_mut().state.last_error = Some("FOLD: the stroke was not added: …".into());
    h.step();
    h.step();
    assert!(h.state().state.last_info.is_some() && h.state().state.last_error.is_some());
    // An edit, and its own message in the same frame.
    h.state_mut().state.test_edit();
    h.state_mut().state.last_info = Some("the edit's own".into());
    h.step();
    let st = &h.state().state;
    assert_eq!(st.last_info.as_deref(), Some("the edit's own"));
    assert_eq!(st.last_error, None);
    // Frames without an edit keep it; the next edit clears it.
    h.step();
    h.step();
    assert_eq!(h.state().state.last_info.as_deref(), Some("the edit's own"));
    h.state_mut().state.design.primary.control_points[1].tau = 0.0025;
    h.step();
    assert_eq!(h.state().state.last_info, None);
}

/// A message longer than the window is cut to it, its Dismiss button first and on the
/// window (a long one used to run off the edge, its button with it); two messages share
/// the row.
#[test]
fn a_long_message_keeps_its_dismiss_button_on_the_window() {
    let mut h = harness_with(state::default_design());
    let long = format!(
        "CONTROL MODE derive α: {}",
        "α changed by up to 0.10° and dα/ds with it; ".repeat(12)
    );
    h.state_mut().state.last_info = Some(long.clone());
    h.state_mut().state.last_error =
        Some(format!("FOLD: {}", "the stroke was not added; ".repeat(12)));
    h.run();
    let width = h.ctx.content_rect().width();
    for label in ["Dismiss", "Dismiss error"] {
        let r = h.get_by_label(label).rect();
        assert!(r.right() <= width, "{label} at {r:?}, window {width}");
    }
    h.get_by_label("Dismiss").click();
    h.run();
    assert_eq!(h.state().state.last_info, None);
    assert!(h.state().state.last_error.is_some());
}

/// A design opens as designed (T = 0, not playing): the last document's position in its
/// folding motion carried over, with warnings about that position for the new design.
#[test]
fn a_design_opens_at_t_zero() {
    let mut h = harness_with(state::default_design());
    h.state_mut().state.fold_t = -0.6;
    h.state_mut().state.playing = true;
    h.run_steps(2);
    let path = std::env::temp_dir().join(format!("cf-open-t0-{}.json", std::process::id()));
    curvefold_formats::write_atomic(
        &path,
        curvefold_formats::design_json::to_string(&state::default_design()).as_bytes(),
    )
    .unwrap();
    h.state_mut().open_path(path.clone());
    h.run_steps(2);
    let st = &h.state().state;
    assert_eq!(st.fold_t, 0.0);
    assert!(!st.playing);
    std::fs::remove_file(&path).ok();
}

/// An edit that would leave the design invalid is taken back, with the reason: in "derive
/// k" mode α = 90° makes k = k2D / cos α far beyond ±1000 1/mm. The editor used to keep
/// such a design, save it and autosave it, and neither it nor the CLI could read the file
/// back (nor recover the autosave).
#[test]
fn an_edit_that_leaves_the_design_invalid_is_taken_back_and_what_is_saved_reopens() {
    let dir = scratch("invalid-edit");
    let path = dir.join("d.json");
    let mut h = harness();
    h.state_mut().state.set_control_mode(ControlMode::DeriveK);
    h.state_mut().state.selected_param = Param::Alpha;
    h.run();
    let before = h.state().state.design.clone();
    type_into(&mut h, "α =", "90");
    let st = &h.state().state;
    assert_eq!(st.design, before, "the invalid edit was kept");
    let e = st.last_error.as_deref().unwrap_or_default();
    assert!(
        e.starts_with(state::NOT_APPLIED) && e.contains("primary.control_points[0]"),
        "{e}"
    );
    // A valid edit still applies, and what is saved opens again.
    type_into(&mut h, "α =", "60");
    let alpha = h.state().state.design.primary.control_points[0].alpha;
    assert!((alpha - 60f64.to_radians()).abs() < 1e-12, "α = {alpha}");
    assert!(h.state_mut().save_to(path.clone()));
    let mut app = CurvefoldApp::new(curvefold_engine::Design::default());
    app.open_path(path.clone());
    assert!(app.state.last_error.is_none(), "{:?}", app.state.last_error);
    assert_eq!(app.state.design, h.state().state.design);
    let _ = std::fs::remove_dir_all(&dir);
}

/// Ctrl+S while a number field holds a typed value (before Enter) saves that value; Ctrl+Q
/// there asks about it first. Ctrl+S did nothing, and Ctrl+Q quit at once, the value lost.
#[test]
fn save_and_quit_shortcuts_take_the_value_being_typed() {
    let dir = scratch("typed-save");
    let path = dir.join("d.json");
    let mut h = harness();
    assert!(h.state_mut().save_to(path.clone()));
    type_without_enter(&mut h, "k =", "0.0123");
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::S);
    for _ in 0..4 {
        h.run();
    }
    let saved = curvefold_formats::design_json::read(&path).expect("saved design");
    assert_eq!(saved.primary.control_points[0].k, 0.0123);
    assert!(!h.state().state.dirty);
    type_without_enter(&mut h, "k =", "0.0145");
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Q);
    let mut closing = false;
    for _ in 0..4 {
        h.step();
        closing |= sent(&h, |c| matches!(c, egui::ViewportCommand::Close));
    }
    assert!(closing, "Ctrl+Q did not close the window");
    assert_eq!(h.state().state.design.primary.control_points[0].k, 0.0145);
    assert!(h.state().state.dirty);
    // The window's close then asks first.
    close_and_expect_the_quit_prompt(&mut h);
    let _ = std::fs::remove_dir_all(&dir);
}

/// An export of a position that is not a valid folded form says so, as the CLI's `export`
/// does (fig10d at T = 0.5: L1's far side cannot close, the sheet is written torn); the
/// GUI's message said only "Exported …". The design's own position has no such note.
#[test]
fn exporting_a_position_that_is_not_a_valid_folded_form_says_so() {
    let dir = scratch("invalid-export");
    let mut h = harness_with(state::default_design());
    let path = dir.join("d.fold");
    assert!(h.state_mut().export_to(ExportKind::Fold, path.clone()));
    let info = h.state().state.last_info.clone().unwrap_or_default();
    assert!(
        !info.contains(curvefold_gui::files::NOT_VALID_EXPORT),
        "{info}"
    );
    h.state_mut().state.fold_t = 0.5;
    h.run();
    assert!(h.state_mut().export_to(ExportKind::Fold, path.clone()));
    let info = h.state().state.last_info.clone().unwrap_or_default();
    assert!(
        info.starts_with("Exported")
            && info.contains(curvefold_gui::files::NOT_VALID_EXPORT)
            && info.contains("L1"),
        "{info}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Work on an imported document (a FOLD export, which Save does not write back to) is
/// recovered under its name, "NAME (imported)", with the prompt saying whose work it is: it
/// came back "untitled", the prompt naming nothing.
#[test]
fn recovered_work_on_an_imported_fold_keeps_its_name() {
    let dir = scratch("recover-imported");
    let fold = dir.join("t05.fold");
    let d = state::default_design();
    let m = curvefold_engine::build(&d, 0.0).unwrap();
    std::fs::write(&fold, curvefold_formats::fold::to_string(&d, &m)).unwrap();
    let autosaves = dir.join("autosave");
    let start = || autosaving(state::default_design(), &autosaves);
    let mut h = start();
    h.state_mut().open_path(fold.clone());
    h.run();
    assert_eq!(h.state().document_name(), "t05.fold (imported)");
    slider(&h, PARAMETER_VALUE).set_value_accesskit(0.012);
    h.run();
    let edited = h.state().state.design.clone();
    // A crash: the next start offers the work, and names the file it was imported from.
    drop(h);
    let mut h = start();
    h.get_by_label(&format!(
        "It is unsaved work on {} (imported)",
        std::path::absolute(&fold).unwrap().display()
    ));
    h.get_by_label("Recover").click();
    h.run();
    let app = h.state();
    assert_eq!(app.state.design, edited);
    assert!(app.state.dirty);
    assert_eq!(app.document_name(), "t05.fold (imported)");
    assert!(
        (app.state.last_info.as_deref()).is_some_and(|i| i.contains("t05.fold (imported)")),
        "{:?}",
        app.state.last_info
    );
    assert_eq!(app.state.path, None, "Save does not write over the FOLD");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Switching fig10d to "derive α" changes how α runs between the control points, and with
/// it the additional creases' folding: its rulings cross over 1553 mm². The switch is not
/// applied but asked about ("Switch anyway" / "Keep"); applied, the message says first that
/// the design is no longer a valid folded form (it led with "moved by up to 0.01 mm"), and
/// "Undo restores it" once.
#[test]
fn a_control_mode_that_breaks_the_folded_form_asks_first() {
    let mut h = harness_with(state::default_design());
    let before = h.state().state.design.clone();
    h.state_mut()
        .state
        .set_control_mode(ControlMode::DeriveAlpha);
    h.run();
    assert_eq!(
        h.state().state.design,
        before,
        "not applied before the answer"
    );
    let asked = h.state().state.mode_confirm.clone().expect("asked");
    assert_eq!(
        (asked.mode, asked.from),
        (ControlMode::DeriveAlpha, ControlMode::DeriveK2d)
    );
    h.get_by_label("Switch to \"derive α\"?");
    h.get_by_label("Keep \"derive k2D\"").click();
    h.run();
    assert_eq!(h.state().state.mode_confirm, None);
    assert_eq!(h.state().state.design, before, "kept");
    // Asked again and confirmed.
    h.state_mut()
        .state
        .set_control_mode(ControlMode::DeriveAlpha);
    h.run();
    h.get_by_label("Switch anyway").click();
    h.run();
    let st = &h.state().state;
    assert_eq!(st.design.primary.control_mode, ControlMode::DeriveAlpha);
    let info = st.last_info.clone().unwrap_or_default();
    assert!(
        info.starts_with("CONTROL MODE: the design is no longer a valid folded form (")
            && info.matches("Undo restores it").count() == 1,
        "{info}"
    );
    // A switch that keeps it valid says nothing of the kind.
    let mut h = harness();
    h.state_mut().state.set_control_mode(ControlMode::DeriveK);
    h.run();
    let info = h.state().state.last_info.clone().unwrap_or_default();
    assert!(info.starts_with("CONTROL MODE: k is now derived"), "{info}");
}

/// Keeping the control mode says so; a design opened selects its first control point
/// (index 3 of the last document carried over).
#[test]
fn keeping_the_control_mode_and_opening_a_design_are_said_and_reset() {
    let mut h = harness_with(state::default_design());
    h.state_mut()
        .state
        .set_control_mode(ControlMode::DeriveAlpha);
    h.run();
    h.get_by_label("Keep \"derive k2D\"").click();
    h.run();
    let info = h.state().state.last_info.clone().unwrap_or_default();
    assert!(
        info.starts_with("CONTROL MODE: kept \"derive k2D\""),
        "{info}"
    );
    // The question is modal (no shortcut edits the design behind it) and goes with the
    // design it asks about (an undo or a document opened: "Switch anyway" then applied it
    // to the other design).
    h.state_mut().state.set_param_ui_value(0.011);
    h.run();
    h.state_mut().state.commit();
    h.state_mut().state.set_param_ui_value(0.01);
    h.run();
    h.state_mut()
        .state
        .set_control_mode(ControlMode::DeriveAlpha);
    h.run();
    assert!(h.state().state.mode_confirm.is_some(), "asked again");
    let asked = h.state().state.design.clone();
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run();
    assert_eq!(h.state().state.design, asked, "Ctrl+Z behind the question");
    h.state_mut().state.undo();
    h.run();
    assert_eq!(h.state().state.mode_confirm, None);
    h.state_mut().state.selected_cp = 3;
    let d = state::default_design();
    h.state_mut().state.load(d, None, "opened".into());
    h.run();
    assert_eq!(h.state().state.selected_cp, 0);
}

/// While the motion plays, a model that grows out of the 3D view is fitted again (it ran
/// off the view's edge until Fit was pressed); a still view keeps the user's zoom.
#[test]
fn the_3d_view_refits_a_model_that_leaves_it_while_playing() {
    let mut h = harness_with(state::default_design());
    h.run();
    let fitted = h.state().state.view.zoom;
    h.state_mut().state.view.zoom = fitted * 8.0;
    h.run();
    h.run();
    assert_eq!(h.state().state.view.zoom, fitted * 8.0, "still: kept");
    h.state_mut().state.playing = true;
    for _ in 0..3 {
        h.step();
    }
    let zoom = h.state().state.view.zoom;
    assert!(zoom < fitted * 2.0, "{zoom} against {fitted}");
}
