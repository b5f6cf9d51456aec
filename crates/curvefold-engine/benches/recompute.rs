//! Benchmarks of the engine (divan): a full recompute of the paper's fig10d primary crease
//! and of a finer sampling, with and without the crossed-area pass.

use curvefold_engine::build;
use curvefold_engine::design::Design;
use curvefold_engine::metrics::evaluate;

/// The allocator the binaries use (curvefold-cli, curvefold-gui).
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() {
    divan::main();
}

/// The paper's Fig. 10 (d) primary crease (the original's P.txt), at `spacing` mm.
fn fig10d(spacing: f64) -> Design {
    let mut d: Design =
        serde_json::from_str(include_str!("../../../examples/fig10d-primary.json")).unwrap();
    d.sampling.spacing = spacing;
    d
}

#[divan::bench(args = [5.0, 1.0, 0.2])]
fn build_model(spacing: f64) {
    let d = fig10d(spacing);
    divan::black_box(build(divan::black_box(&d), 0.0).unwrap());
}

#[divan::bench(args = [5.0, 1.0])]
fn build_and_crossed_area(spacing: f64) {
    let d = fig10d(spacing);
    let m = build(divan::black_box(&d), 0.0).unwrap();
    divan::black_box(m.crossed_area());
}

#[divan::bench]
fn metrics_fig10d(bencher: divan::Bencher) {
    let d = fig10d(5.0);
    let m = build(&d, 0.0).unwrap();
    bencher.bench(|| evaluate(divan::black_box(&d), divan::black_box(&m)));
}

#[divan::bench(args = [-1.0, -0.5, 0.5, 0.9])]
fn build_at_fold(t: f64) {
    let d = fig10d(5.0);
    divan::black_box(build(divan::black_box(&d), t).unwrap());
}

/// The paper's Fig. 10 (d) with its additional creases L1 and R1.
fn fig10d_creases() -> Design {
    serde_json::from_str(include_str!("../../../examples/fig10d.json")).unwrap()
}

#[divan::bench]
fn fig10d_with_creases_recompute(bencher: divan::Bencher) {
    let d = fig10d_creases();
    bencher.bench(|| {
        let m = build(divan::black_box(&d), 0.0).unwrap();
        divan::black_box(m.crossed_area())
    });
}

#[divan::bench]
fn fig10d_restrict_move(bencher: divan::Bencher) {
    use curvefold_engine::adjust::{CostKind, restrict_move};
    let d = fig10d_creases();
    let p = d.creases[1].control_points[3];
    bencher.bench(|| {
        restrict_move(
            divan::black_box(&d),
            1,
            3,
            [p[0] + 0.5, p[1]],
            CostKind::Area,
        )
        .unwrap()
    });
}

#[divan::bench(sample_count = 10)]
fn optimize_perturbed_fig10d(bencher: divan::Bencher) {
    use curvefold_engine::adjust::{CostKind, Method, Options, optimize};
    let mut d = fig10d_creases();
    d.creases[1].control_points[3][0] -= 20.0;
    bencher.bench(|| {
        optimize(
            divan::black_box(&d),
            1,
            CostKind::Area,
            Options::new(Method::Best, 3000),
        )
    });
}

#[divan::bench]
fn fig10d_restrict_move_known_cost(bencher: divan::Bencher) {
    use curvefold_engine::adjust::{CostKind, cost, restrict_move_from};
    let d = fig10d_creases();
    let p = d.creases[1].control_points[3];
    let c = cost(&d, 1, CostKind::Area);
    bencher.bench(|| {
        restrict_move_from(
            divan::black_box(&d),
            c,
            1,
            3,
            [p[0] + 0.5, p[1]],
            CostKind::Area,
        )
        .unwrap()
    });
}
