//! The rebuilder (module `rebuild`) reuses parts of earlier builds; what it returns must be
//! what a fresh build returns, field for field and bit for bit, whatever the edit.

use curvefold_engine::design::{Design, Trim};
use curvefold_engine::{Rebuilder, Side, build};
use proptest::prelude::*;

fn example(name: &str) -> Design {
    let path = format!("{}/../../examples/{name}.json", env!("CARGO_MANIFEST_DIR"));
    serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap()
}

/// The model (or the error) as text: `Debug` prints every f64 exactly (shortest round
/// trip), so equal text is equal bits (and NaN is equal to NaN).
fn fresh(d: &Design, t: f64) -> String {
    format!("{:?}", build(d, t))
}

fn rebuilt(rb: &mut Rebuilder, d: &Design, t: f64) -> String {
    format!("{:?}", rb.build(d, t))
}

fn index_of(d: &Design, id: &str) -> usize {
    d.creases.iter().position(|c| c.id == id).unwrap()
}

#[test]
fn an_edit_of_one_crease_rebuilds_its_side_only_and_gives_the_fresh_model() {
    let mut d = example("fig10d");
    let mut rb = Rebuilder::new();
    assert_eq!(rebuilt(&mut rb, &d, 0.0), fresh(&d, 0.0));
    let c0 = rb.counts();
    assert_eq!((c0.primaries, c0.stages, c0.sides), (1, [1, 0], [2, 0]));
    let r1 = index_of(&d, "R1");
    assert_eq!(d.creases[r1].side, Side::Right);
    for step in 1..=5 {
        d.creases[r1].control_points[2][0] += 0.7 * step as f64;
        assert_eq!(rebuilt(&mut rb, &d, 0.0), fresh(&d, 0.0), "step {step}");
    }
    let c = rb.counts();
    // Five edits of R1: the primary and the stage kept, the left side reused every time.
    assert_eq!(c.primaries, 1);
    assert_eq!(c.stages, [1, 5]);
    assert_eq!(c.sides, [2 + 5, 5]);
    // The same design again: nothing computed.
    assert_eq!(rebuilt(&mut rb, &d, 0.0), fresh(&d, 0.0));
    assert_eq!(rb.counts().sides, [7, 7]);
}

#[test]
fn every_kind_of_edit_gives_the_fresh_model() {
    let mut rb = Rebuilder::new();
    for name in [
        "fig10d",
        "fig10e",
        "fig12-two-creases-one-side",
        "fig11b-torsion-varying-alpha",
        "fig10d-trimmed",
    ] {
        let mut d = example(name);
        let mut check = |d: &Design, t: f64, what: &str| {
            assert_eq!(rebuilt(&mut rb, d, t), fresh(d, t), "{name}: {what}");
        };
        check(&d, 0.0, "as loaded");
        check(&d, 0.3, "folded on");
        check(&d, -1.0, "flat");
        check(&d, 0.0, "back at T = 0");
        for k in 0..d.creases.len() {
            d.creases[k].control_points[3][1] -= 2.5;
            check(&d, 0.0, "a crease moved");
            check(&d, -0.5, "a crease moved, half unfolded");
        }
        d.primary.control_points[0].tau += 1e-3;
        check(&d, 0.0, "the primary's torsion");
        d.sampling.smoothing *= 1.5;
        check(&d, 0.0, "the smoothing");
        d.sampling.spacing *= 0.8;
        check(&d, 0.0, "the sampling");
        d.trims.push(Trim {
            control_points: [
                [0.0, 20.0],
                [40.0, 18.0],
                [80.0, 16.0],
                [120.0, 16.0],
                [160.0, 18.0],
                [200.0, 20.0],
            ],
        });
        check(&d, 0.0, "a trim added");
        d.trims.clear();
        check(&d, 0.0, "the trims removed");
        if !d.creases.is_empty() {
            d.creases.remove(0);
            check(&d, 0.0, "a crease removed");
        }
        let side = |s| {
            if s == Side::Left {
                Side::Right
            } else {
                Side::Left
            }
        };
        if let Some(c) = d.creases.first_mut() {
            c.side = side(c.side);
            check(&d, 0.0, "a crease on the other side (may not build)");
        }
        d.sheet.width += 10.0;
        check(&d, 0.0, "the sheet");
    }
}

/// −0.0 and 0.0 are equal numbers but reach the model's signs of zero differently: an edit
/// from one to the other is an edit (found by review: the start's x on fig10d).
#[test]
fn a_zero_that_changes_sign_is_an_edit() {
    let mut d = example("fig10d");
    let mut rb = Rebuilder::new();
    assert_eq!(rebuilt(&mut rb, &d, 0.0), fresh(&d, 0.0));
    for flip in [
        |d: &mut Design| d.primary.start[0] = -d.primary.start[0],
        |d: &mut Design| d.primary.direction = -d.primary.direction,
    ] {
        flip(&mut d);
        assert_eq!(rebuilt(&mut rb, &d, 0.0), fresh(&d, 0.0));
        flip(&mut d);
        assert_eq!(rebuilt(&mut rb, &d, 0.0), fresh(&d, 0.0));
    }
    assert_eq!(d.primary.start[0], 0.0, "the case tested is a signed zero");
    assert_eq!(d.primary.direction, 0.0, "the case tested is a signed zero");
}

#[test]
fn the_counts_go_on_across_an_edit_of_the_primary_crease() {
    let mut d = example("fig10d");
    let mut rb = Rebuilder::new();
    rb.build(&d, 0.0).unwrap();
    d.creases[0].control_points[2][1] += 1.0;
    rb.build(&d, 0.0).unwrap();
    let before = rb.counts();
    d.primary.control_points[0].tau += 1e-4;
    rb.build(&d, 0.0).unwrap();
    let after = rb.counts();
    assert_eq!(after.primaries, before.primaries + 1);
    assert_eq!(after.stages, [before.stages[0] + 1, before.stages[1]]);
    assert_eq!(after.sides, [before.sides[0] + 2, before.sides[1]]);
}

#[test]
fn a_bad_edit_fails_as_a_fresh_build_does_and_the_next_good_one_builds() {
    let good = example("fig10d");
    let mut rb = Rebuilder::new();
    assert_eq!(rebuilt(&mut rb, &good, 0.0), fresh(&good, 0.0));
    let mut bad = good.clone();
    let r1 = index_of(&bad, "R1");
    // A crease that meets no ruling: moved off the sheet.
    for p in &mut bad.creases[r1].control_points {
        p[0] += 500.0;
    }
    let e = rebuilt(&mut rb, &bad, 0.0);
    assert!(e.starts_with("Err("), "{e}");
    assert_eq!(e, fresh(&bad, 0.0));
    bad.creases[r1].control_points[1][0] = f64::NAN;
    assert_eq!(rebuilt(&mut rb, &bad, 0.0), fresh(&bad, 0.0));
    assert!(rebuilt(&mut rb, &good, 2.0).starts_with("Err("));
    assert_eq!(rebuilt(&mut rb, &good, 0.0), fresh(&good, 0.0));
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// Random walks of control-point moves on both sides, at random fold positions.
    #[test]
    fn random_edit_sequences_give_the_fresh_models(
        moves in prop::collection::vec(
            (0usize..2, 0usize..6, -6.0..6.0f64, -6.0..6.0f64, prop::sample::select(vec![0.0, 0.0, -0.4, 0.2])),
            1..8,
        )
    ) {
        let mut d = example("fig10d");
        let mut rb = Rebuilder::new();
        for (k, cp, dx, dy, t) in moves {
            let p = &mut d.creases[k].control_points[cp];
            p[0] += dx;
            p[1] += dy;
            prop_assert_eq!(rebuilt(&mut rb, &d, t), fresh(&d, t));
        }
    }
}
