//! Snapshot images of the whole window (3D view, crease pattern, graphs and the control
//! panel), rendered with wgpu on the CPU (Vulkan lavapipe) by egui_kittest and compared
//! with the PNGs in `tests/snapshots/`. Refresh them with
//! `UPDATE_SNAPSHOTS=1 cargo test -p curvefold-gui --test snapshots` and look at the
//! result before committing it.
//!
//! Tolerance: a pixel fails when its YIQ distance to the stored one exceeds
//! [`THRESHOLD`], and a snapshot fails when more than [`MAX_FAILED_PIXELS`] pixels fail.
//! On one machine the CPU renderer is deterministic (0 failing pixels between runs); the
//! allowance only absorbs rasteriser differences between Mesa builds. A blank or missing
//! view changes tens of thousands of pixels, so it still fails (checked by blanking each
//! view in turn).

use curvefold_engine::Design;
use curvefold_gui::{CurvefoldApp, state};
use egui_kittest::{Harness, SnapshotOptions};

/// Per-pixel colour tolerance (egui_kittest's default).
const THRESHOLD: f32 = 0.6;
/// Pixels of the 1280 × 800 window (1 024 000) that may differ: 0.01 %.
const MAX_FAILED_PIXELS: usize = 100;

fn options() -> SnapshotOptions {
    SnapshotOptions::new()
        .threshold(THRESHOLD)
        .max_failed_pixels(MAX_FAILED_PIXELS)
}

fn example(name: &str) -> Design {
    let path = format!("{}/../../examples/{name}.json", env!("CARGO_MANIFEST_DIR"));
    curvefold_formats::design_json::read(std::path::Path::new(&path)).expect("example loads")
}

/// The app on `design` at `fold_t`, rendered by wgpu in a 1280 × 800 window, without the
/// background foldable-range job (its bar would depend on timing).
fn harness(design: Design, fold_t: f64) -> Harness<'static, CurvefoldApp> {
    let mut app = CurvefoldApp::new(design);
    app.state.crease_ui.range_enabled = false;
    app.state.fold_t = fold_t;
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .wgpu()
        .build_ui_state(|ui, app: &mut CurvefoldApp| app.ui(ui), app);
    h.run();
    assert!(h.state().state.model.is_some(), "the model builds");
    assert!(h.state().state.last_error.is_none());
    h
}

/// fig10d as designed (T = 0 is the designed fold: α 40° … 10° along the primary crease).
#[test]
fn snapshot_fig10d_designed_fold() {
    let mut h = harness(state::default_design(), 0.0);
    h.snapshot_options("fig10d_designed_fold", &options());
}

/// fig10d half unfolded (T = −0.5, inside its foldable range −1 … 0.005).
#[test]
fn snapshot_fig10d_half_unfolded() {
    let mut h = harness(state::default_design(), -0.5);
    h.snapshot_options("fig10d_half_unfolded", &options());
}

/// fig10d trimmed along a curve across its bottom-left corner, with the trim list.
#[test]
fn snapshot_fig10d_trimmed() {
    let mut h = harness(example("fig10d-trimmed"), 0.0);
    h.snapshot_options("fig10d_trimmed", &options());
}
