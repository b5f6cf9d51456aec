#![no_main]
//! Structured designs: arbitrary (often absurd) control values, start, direction, length,
//! spacing, sheet, control mode and fold position T (including outside [-1, 1], NaN, ±∞).
//! `validate` and `build` must never panic; a model that builds must be finite throughout,
//! and so must its metrics and crossed area; rebuilt after an edit, it must be the same.

use arbitrary::{Arbitrary, Unstructured};
use curvefold_engine::Rebuilder;
use curvefold_engine::adjust::{self, CostKind};
use curvefold_engine::crease::Side;
use curvefold_engine::design::{
    AdditionalCrease, ControlMode, ControlPoint, Design, PrimaryCrease, Sampling, Sheet,
};
use curvefold_fuzz::{build_and_check, check_design};
use libfuzzer_sys::fuzz_target;
use std::f64::consts::PI;

/// A number drawn mostly from a plausible range, sometimes from the whole range the
/// validation allows, sometimes from awkward special values, sometimes any bit pattern.
#[derive(Arbitrary, Debug, Clone, Copy)]
enum Num {
    Plausible(u16),
    Wide(u16),
    Special(u8),
    Raw(f64),
}

const SPECIALS: [f64; 16] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    1e-300,
    -1e-300,
    f64::MIN_POSITIVE,
    f64::EPSILON,
    1e-9,
    -1e-9,
    1.0 - 1e-9,
    -1.0 + 1e-9,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::MAX,
];

impl Num {
    /// The value, with `plausible` and `wide` ranges (lo, hi).
    fn get(self, plausible: (f64, f64), wide: (f64, f64)) -> f64 {
        let lerp = |(lo, hi): (f64, f64), u: u16| lo + (hi - lo) * (u as f64 / u16::MAX as f64);
        match self {
            Num::Plausible(u) => lerp(plausible, u),
            Num::Wide(u) => lerp(wide, u),
            Num::Special(i) => {
                let v = SPECIALS[i as usize % SPECIALS.len()];
                // Specials relative to the range's ends, too.
                match i / 16 % 4 {
                    0 => v,
                    1 => plausible.0 + v,
                    2 => wide.1 - v,
                    _ => wide.0 + v,
                }
            }
            Num::Raw(v) => v,
        }
    }
}

#[derive(Arbitrary, Debug)]
struct Cp {
    k: Num,
    k2d: Num,
    tau: Num,
    alpha: Num,
}

#[derive(Arbitrary, Debug)]
struct Input {
    width: Num,
    height: Num,
    start: [Num; 2],
    direction: Num,
    length: Num,
    spacing: Num,
    mode: u8,
    normalize: bool,
    cps: Vec<Cp>,
    creases: Vec<(bool, [[Num; 2]; 6])>,
    fold: Num,
    extra_folds: [Num; 2],
}

fn design(inp: &Input) -> Design {
    let lim = curvefold_engine::design::limits::MAX_CURVATURE;
    let width = inp.width.get((10.0, 500.0), (1e-6, 1e5));
    let height = inp.height.get((10.0, 500.0), (1e-6, 1e5));
    let (w, h) = (
        if width.is_finite() { width } else { 200.0 },
        if height.is_finite() { height } else { 200.0 },
    );
    let diag = (w * w + h * h).sqrt();
    let control_points = inp
        .cps
        .iter()
        .take(64)
        .map(|c| ControlPoint {
            k: c.k.get((-0.05, 0.05), (-lim, lim)),
            k2d: c.k2d.get((-0.05, 0.05), (-lim, lim)),
            tau: c.tau.get((-0.02, 0.02), (-lim, lim)),
            alpha: c.alpha.get((-PI / 2.0, PI / 2.0), (-PI, PI)),
        })
        .collect();
    let control_mode = ControlMode::ALL[inp.mode as usize % 3];
    let mut primary = PrimaryCrease {
        start: [
            inp.start[0].get((0.0, w), (-1e-9, w + 1e-9)),
            inp.start[1].get((0.0, h), (-1e-9, h + 1e-9)),
        ],
        direction: inp.direction.get((-PI, PI), (-1e3, 1e3)),
        length: inp.length.get((1.0, 2.0 * diag), (1e-9, 100.0 * diag)),
        control_mode,
        control_points,
    };
    if inp.normalize {
        primary.normalize();
    }
    let creases = inp
        .creases
        .iter()
        .take(3)
        .enumerate()
        .map(|(i, (left, pts))| AdditionalCrease {
            id: format!("C{i}"),
            side: if *left { Side::Left } else { Side::Right },
            control_points: pts.map(|p| {
                [
                    p[0].get((0.0, w), (-10.0 * w, 10.0 * w)),
                    p[1].get((0.0, h), (-10.0 * h, 10.0 * h)),
                ]
            }),
        })
        .collect();
    Design {
        sheet: Sheet { width, height },
        primary,
        sampling: Sampling {
            spacing: inp.spacing.get((0.5, 20.0), (0.01, 1e4)),
            ..Sampling::default()
        },
        creases,
        ..Design::default()
    }
}

/// Most primary-crease vertices of a design this target builds.
const ENGINE_VERTICES: f64 = 300.0;

fuzz_target!(|data: &[u8]| {
    let mut u = Unstructured::new(data);
    let Ok(inp) = Input::arbitrary(&mut u) else {
        return;
    };
    let d = design(&inp);
    let t = inp.fold.get((-1.0, 1.0), (-1.0, 1.0));
    if std::env::var_os("CURVEFOLD_FUZZ_SHOW").is_some() {
        // `CURVEFOLD_FUZZ_SHOW=1 cargo fuzz run engine <input>` prints the decoded design.
        eprintln!(
            "T = {t:?}, extra T = {:?}",
            inp.extra_folds.map(|f| f.get((-1.0, 1.0), (-1.0, 1.0)))
        );
        eprintln!("{}", curvefold_formats::design_json::to_string(&d));
    }
    let valid = d.validate().is_ok();
    if valid {
        check_design(&d);
    }
    // This target is about values, not sizes (those have their own limits and tests): at
    // most ENGINE_VERTICES crease vertices, so that one execution builds three models in
    // about a millisecond and a campaign reaches 10⁶ executions in hours, not days.
    let n = (d.primary.length / d.sampling.spacing).ceil() + 1.0;
    if !(n.is_finite() && n <= ENGINE_VERTICES) {
        return;
    }
    let built = build_and_check(&d, t).is_some();
    assert!(valid || !built, "an invalid design built");
    if built {
        // The same design along the motion.
        for f in inp.extra_folds {
            build_and_check(&d, f.get((-1.0, 1.0), (-1.0, 1.0)));
        }
        // The rebuilder (module `rebuild`): after an edit (the last crease moved, else the
        // fold position), the design rebuilt from what it kept is the fresh model, bit for
        // bit (`Debug` prints every number exactly).
        let mut rb = Rebuilder::new();
        let mut edited = d.clone();
        let t_edit = match edited.creases.last_mut() {
            Some(c) => {
                c.control_points[2][0] += 1.0;
                t
            }
            None => inp.extra_folds[0].get((-1.0, 1.0), (-1.0, 1.0)),
        };
        let _ = rb.build(&edited, t_edit);
        let again = format!("{:?}", rb.build(&d, t));
        let fresh = format!("{:?}", curvefold_engine::build(&d, t));
        assert!(again == fresh, "the rebuilt model differs from the fresh one");
        // A crease's cost above the bound is decided from its side before the join (RESTRICT,
        // OPTIMIZE): below every bound, it is the joined model's cost, bit for bit, where
        // that model builds (where the join rejects it, the side's figure is still a cost).
        let at0 = curvefold_engine::build(&d, 0.0);
        for k in 0..d.creases.len().min(3) {
            for kind in [CostKind::Torsion, CostKind::Angle, CostKind::Area] {
                let early = adjust::cost_with(&mut rb, &d, k, kind, f64::NEG_INFINITY);
                match &at0 {
                    Ok(m) => {
                        let joined = adjust::model_cost(m, k, kind, f64::NEG_INFINITY);
                        assert!(
                            early.to_bits() == joined.to_bits(),
                            "crease {k} {kind:?}: {early} before the join, {joined} in the model"
                        );
                    }
                    Err(_) => assert!(early >= 0.0, "crease {k} {kind:?}: {early}"),
                }
            }
        }
    }
});
