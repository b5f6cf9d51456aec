//! Helpers shared by the GUI's kittest suites.
// Each test binary uses a subset of these helpers.
#![allow(dead_code)]

use curvefold_engine::Design;
use curvefold_gui::CurvefoldApp;
use curvefold_gui::files::{ExportItem, ExportKind};
use curvefold_gui::view2d::{CANVAS_2D, SheetTransform};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;

/// The app on `design` in a 1280 × 800 harness, the foldable-range job on or off.
pub fn harness_with(design: Design, range: bool) -> Harness<'static, CurvefoldApp> {
    harness_stepping(design, range, 0.25)
}

/// [`harness_with`], each frame `step_dt` seconds after the last (kittest's default is
/// 0.25 s, more than egui's 0.3 s double-click takes over two frames).
pub fn harness_stepping(
    design: Design,
    range: bool,
    step_dt: f32,
) -> Harness<'static, CurvefoldApp> {
    let mut app = CurvefoldApp::new(design);
    app.state.crease_ui.range_enabled = range;
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .with_step_dt(step_dt)
        .build_ui_state(|ui, app: &mut CurvefoldApp| app.ui(ui), app);
    h.run();
    h
}

/// File > Export > `kind` through the menus, into `path` (the save dialog answered by
/// `next_save_path`).
pub fn export_via_menu(
    h: &mut Harness<'static, CurvefoldApp>,
    kind: ExportKind,
    path: &std::path::Path,
) {
    h.state_mut().next_save_path = Some(path.to_path_buf());
    h.get_by_label("File").click();
    h.run();
    h.get_by_label("Export").click();
    h.run();
    h.get_by_label(kind.label()).click();
    h.run();
}

/// The sheet ↔ screen mapping of the crease-pattern view, as the view computes it.
pub fn sheet_transform(h: &Harness<'static, CurvefoldApp>) -> SheetTransform {
    let rect = h.get_by_label(CANVAS_2D).rect();
    let st = &h.state().state;
    let sheet = st.design.sheet;
    SheetTransform::view(
        rect,
        sheet.width,
        sheet.height,
        st.view.pattern_zoom,
        st.view.pattern_pan,
    )
}

/// Drags the pointer through `pts` (screen).
pub fn drag_through(h: &mut Harness<'static, CurvefoldApp>, pts: &[egui::Pos2]) {
    h.drag_at(pts[0]);
    h.run_steps(2);
    for &p in &pts[1..] {
        h.hover_at(p);
        h.run_steps(1);
    }
    h.drop_at(pts[pts.len() - 1]);
    h.run();
}

/// Drags through the sheet points `mm` on the crease-pattern view.
pub fn draw(h: &mut Harness<'static, CurvefoldApp>, mm: &[[f64; 2]]) {
    let tf = sheet_transform(h);
    let pts: Vec<egui::Pos2> = mm.iter().map(|&p| tf.to_screen(p)).collect();
    drag_through(h, &pts);
}
