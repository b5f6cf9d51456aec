//! Frame time of the GUI during a control-point drag: one frame = the app's whole `ui`
//! (model rebuild of the moved design, control panel, graphs, 3D view and crease pattern)
//! plus egui's tessellation of everything drawn, headless, in a 1280 × 800 window. The
//! GPU's part (uploading and rasterising the meshes) is not included.
//!
//! Run with `cargo bench -p curvefold-gui --bench frame`. The target is ≤ 4 ms per frame on
//! the project's 2-core machine. The times are wall-clock: on a machine busy with other
//! work (builds, fuzzing) they include the time the benchmark waits for a core; to measure
//! the frame alone, give it one, e.g. `chrt -f 10 target/release/deps/frame-<hash> --bench`.
//! `part_model_build` and `part_redraw` split a drag step into the engine's build and the
//! drawing.

use curvefold_engine::Design;
use curvefold_gui::CurvefoldApp;
use curvefold_gui::view2d::crease_point_label;
use egui::{Event, Modifiers, PointerButton, Pos2, RawInput, Rect, vec2};

/// The allocator the app uses (src/main.rs).
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() {
    divan::main();
}

const SIZE: egui::Vec2 = vec2(1280.0, 800.0);

fn fig10d() -> Design {
    curvefold_gui::state::default_design()
}

/// fig10d sampled finely enough for about 1000 rulings.
fn fig10d_fine() -> Design {
    let mut d = fig10d();
    d.sampling.spacing = FINE_SPACING;
    d
}

/// `sampling.spacing` (mm) that gives fig10d about 1000 rulings.
const FINE_SPACING: f64 = 0.75;

/// An app mid-drag of crease R1's control point 2, driven by raw egui input.
struct Drag {
    ctx: egui::Context,
    app: CurvefoldApp,
    time: f64,
    at: Pos2,
    flip: bool,
}

impl Drag {
    fn new(design: Design) -> Self {
        let mut app = CurvefoldApp::new(design);
        app.state.crease_ui.range_enabled = false;
        let mut d = Drag {
            ctx: egui::Context::default(),
            app,
            time: 0.0,
            at: Pos2::ZERO,
            flip: false,
        };
        // A few frames to settle the layout, with AccessKit on to find the handle.
        d.ctx.enable_accesskit();
        let label = crease_point_label("R1", 2);
        let mut at = None;
        for _ in 0..4 {
            let out = d.frame_output(Vec::new());
            let tree = out
                .platform_output
                .accesskit_update
                .expect("AccessKit update");
            at = tree
                .nodes
                .iter()
                .find(|(_, n)| n.label() == Some(label.as_str()))
                .and_then(|(_, n)| n.bounds())
                .map(|r| Pos2::new((r.x0 + r.x1) as f32 / 2.0, (r.y0 + r.y1) as f32 / 2.0));
        }
        d.ctx.disable_accesskit();
        d.at = at.expect("the handle of R1's point 2");
        let at = d.at;
        for _ in 0..2 {
            d.frame(vec![Event::PointerMoved(at)]);
        }
        d.frame(vec![Event::PointerButton {
            pos: at,
            button: PointerButton::Primary,
            pressed: true,
            modifiers: Modifiers::NONE,
        }]);
        // Past egui's drag threshold: the drag has started and moves the point.
        let before = d.app.state.design.clone();
        d.step();
        d.step();
        assert_ne!(
            d.app.state.design, before,
            "the drag moves the control point"
        );
        assert_eq!(d.app.state.crease_ui.selected, 1, "R1 is dragged");
        let builds = d.app.state.rebuild_count;
        d.step();
        assert_eq!(d.app.state.rebuild_count, builds + 1, "one build per frame");
        d
    }

    /// One frame with `events`; returns the number of tessellated primitives.
    fn frame(&mut self, events: Vec<Event>) -> usize {
        let out = self.frame_output(events);
        self.ctx.tessellate(out.shapes, out.pixels_per_point).len()
    }

    /// One frame with `events`, not tessellated.
    fn frame_output(&mut self, events: Vec<Event>) -> egui::FullOutput {
        self.time += 1.0 / 60.0;
        let input = RawInput {
            screen_rect: Some(Rect::from_min_size(Pos2::ZERO, SIZE)),
            time: Some(self.time),
            predicted_dt: 1.0 / 60.0,
            events,
            ..Default::default()
        };
        let app = &mut self.app;
        let mut out = self.ctx.run_ui(input, |ui| app.ui(ui));
        // No GPU here: the font atlas updates are dropped.
        out.textures_delta.clear();
        out
    }

    /// One drag step: the pointer moves 8 points right or left of the handle's start.
    fn step(&mut self) -> usize {
        self.flip = !self.flip;
        let dx = if self.flip { 8.0 } else { -8.0 };
        self.frame(vec![Event::PointerMoved(self.at + vec2(dx, 0.0))])
    }

    fn rulings(&self) -> usize {
        self.app.state.model.as_ref().map_or(0, |m| {
            m.edges
                .iter()
                .filter(|e| matches!(e.kind, curvefold_engine::model::EdgeKind::Ruling(_)))
                .count()
        })
    }
}

/// One drag step of fig10d as shipped (sampling.spacing 5 mm).
#[divan::bench(sample_count = 200)]
fn drag_step_fig10d(b: divan::Bencher) {
    let mut d = Drag::new(fig10d());
    b.bench_local(|| d.step());
}

/// One drag step of fig10d at about 1000 rulings.
#[divan::bench(sample_count = 100)]
fn drag_step_fig10d_1000_rulings(b: divan::Bencher) {
    let mut d = Drag::new(fig10d_fine());
    let n = d.rulings();
    assert!((800..=1300).contains(&n), "{n} rulings");
    b.bench_local(|| d.step());
}

/// The two parts of a drag step, for comparison: the engine's model build alone (the same
/// two alternating designs a drag step builds) …
#[divan::bench(args = [5.0, FINE_SPACING])]
fn part_model_build(b: divan::Bencher, spacing: f64) {
    let mut d = Drag::new(fig10d());
    d.step();
    let a = d.app.state.design.clone();
    d.step();
    let mut designs = [a, d.app.state.design.clone()];
    for x in &mut designs {
        x.sampling.spacing = spacing;
    }
    assert_ne!(designs[0], designs[1]);
    let mut i = 0;
    b.bench_local(|| {
        i ^= 1;
        curvefold_engine::build(&designs[i], 0.0).map(|m| m.faces.len())
    });
}

/// … and a frame of the drag with the pointer at rest (the model and its metrics are up
/// to date): drawing every view and tessellating it.
#[divan::bench(args = [5.0, FINE_SPACING])]
fn part_redraw(b: divan::Bencher, spacing: f64) {
    let mut design = fig10d();
    design.sampling.spacing = spacing;
    let mut d = Drag::new(design);
    let p = d.at + vec2(if d.flip { 8.0 } else { -8.0 }, 0.0);
    for _ in 0..3 {
        d.frame(vec![Event::PointerMoved(p)]);
    }
    let builds = d.app.state.rebuild_count;
    assert!(!d.app.state.analysis_pending());
    b.bench_local(|| d.frame(vec![Event::PointerMoved(p)]));
    assert_eq!(
        d.app.state.rebuild_count, builds,
        "no rebuild while at rest"
    );
}
