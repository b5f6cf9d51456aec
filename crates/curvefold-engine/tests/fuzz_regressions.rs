//! Regression tests for inputs found by fuzzing (`fuzz/`, cargo-fuzz): each once built a
//! model with NaN in it or panicked. The minimised inputs are also in `fuzz/corpus/`.

use curvefold_engine::design::{ControlMode, ControlPoint, Design, PrimaryCrease, Sampling, Sheet};
use curvefold_engine::{BuildError, Model, build};

fn finite_model(m: &Model) -> bool {
    m.vertices_2d.iter().all(|p| p.is_finite())
        && m.vertices_3d.iter().all(|p| p.is_finite())
        && m.edges.iter().all(|e| e.fold_angle.is_finite())
}

fn cp(k: f64, tau: f64) -> ControlPoint {
    ControlPoint {
        k,
        k2d: k,
        tau,
        alpha: 0.0,
    }
}

/// A 1e-9 mm crease on a 1e-6 mm high sheet: both crease vertices snapped to the same
/// corner, and the zero-length chord between them made the folded form NaN. (Such a sheet
/// is now refused by its field; the same crease on a sheet 1 mm high is too short.)
#[test]
fn a_crease_shorter_than_the_boundary_tolerance_is_an_error_not_nan() {
    let d = Design {
        sheet: Sheet {
            width: 49803.921569129416,
            height: 1e-6,
        },
        primary: PrimaryCrease {
            start: [-1e-9, -1e-9],
            direction: -1000.0,
            length: 1e-9,
            control_mode: ControlMode::DeriveAlpha,
            control_points: vec![cp(-1000.0, -1000.0), cp(-0.05, -0.02)],
        },
        sampling: Sampling {
            spacing: 0.1,
            ..Sampling::default()
        },
        ..Design::default()
    };
    match build(&d, 0.0) {
        Err(BuildError::Design(e)) => assert_eq!(e.field, "sheet.height", "{e}"),
        other => panic!("a sheet 1e-6 mm high: {other:?}"),
    }
    let mut d = d;
    d.sheet.height = 1.0;
    for t in [-1.0, 0.0, 0.5] {
        match build(&d, t) {
            Err(BuildError::Geometry(m)) => assert!(m.contains("too short"), "{m}"),
            Ok(m) => assert!(finite_model(&m), "T = {t}: non-finite model"),
            Err(e) => panic!("T = {t}: unexpected {e}"),
        }
    }
    // A short crease well inside the sheet still builds.
    let mut ok = d.clone();
    ok.sheet = Sheet::default();
    ok.primary.start = [100.0, 100.0];
    ok.primary.length = 1e-3;
    ok.primary.control_points = vec![cp(0.01, 0.0), cp(0.01, 0.0)];
    let m = build(&ok, 0.0).unwrap();
    assert!(finite_model(&m));
}

/// Absurd designs at the fuzz target's limits (α = −π, k2D = ±1000 1/mm, τ = ±1000 1/mm, an
/// additional crease reaching 2 m off the sheet) folded to T = 0.999999999: the rigid
/// folding placed faces 1e24 mm away on coincident points, whose normals were NaN. Every
/// position either builds a finite model within the sheet's reach or is a clear error.
/// (A fold angle beyond 90° is now refused as such: the designs are taken with α clamped
/// to ±(90° − 1e-9 rad), as extreme as before.)
#[test]
fn an_extreme_fold_is_an_error_not_nan() {
    for (name, text) in [
        (
            "extreme-fold-1",
            include_str!("fuzz-found/extreme-fold-1.json"),
        ),
        (
            "extreme-fold-2",
            include_str!("fuzz-found/extreme-fold-2.json"),
        ),
    ] {
        let mut d: Design = serde_json::from_str(text).unwrap();
        let e = build(&d, 0.0).unwrap_err().to_string();
        assert!(
            e.contains("beyond ±90°") && !e.contains('\n'),
            "{name}: {e}"
        );
        for cp in &mut d.primary.control_points {
            let lim = std::f64::consts::FRAC_PI_2 - 1e-9;
            cp.alpha = cp.alpha.clamp(-lim, lim);
        }
        d.primary.normalize();
        let reach = 4.0 * (d.sheet.width + d.sheet.height);
        for t in [0.0, -0.617, 0.5, 0.999999999, 1.0, -1.0] {
            match build(&d, t) {
                Ok(m) => {
                    assert!(finite_model(&m), "{name} at T = {t}: NaN in the model");
                    let a = m.vertices_3d[0];
                    assert!(
                        m.vertices_3d
                            .iter()
                            .all(|p| (*p - a).length() <= reach * 1.000001),
                        "{name} at T = {t}: a face beyond the sheet's reach"
                    );
                }
                Err(BuildError::Geometry(e)) => {
                    assert!(!e.is_empty() && !e.contains('\n'), "{name}: {e}")
                }
                Err(e) => panic!("{name} at T = {t}: {e}"),
            }
        }
    }
}

/// A design whose sides build at T = 0 but whose join rejects the model (a face beyond the
/// sheet's reach): the cost of its crease above a bound is answered from its side (a finite
/// value above the bound) and the cost itself (no bound) is infinite. Found by the engine
/// fuzz target's check of the costs decided before the join.
#[test]
fn a_design_the_join_rejects_has_an_infinite_cost_and_is_never_moved_into() {
    use curvefold_engine::adjust::{CostKind, cost_within};
    let d: Design = serde_json::from_str(include_str!("fuzz-found/join-rejects.json")).unwrap();
    assert!(build(&d, 0.0).is_err());
    for kind in [CostKind::Torsion, CostKind::Angle, CostKind::Area] {
        assert_eq!(cost_within(&d, 0, kind, f64::INFINITY), f64::INFINITY);
        let c = cost_within(&d, 0, kind, f64::NEG_INFINITY);
        assert!(c >= 0.0, "{kind:?}: {c}");
    }
}

/// A 915 mm primary crease with a control point of k = 1.01 /mm (a 1 mm coil) on a
/// 200 mm sheet: rulings cross everywhere, and the exact union of its faces for the
/// uncovered area took 4 s (two minutes under the fuzzer's sanitizer, a timeout). The
/// uncovered area is then not measured; everything else stays finite.
#[test]
fn a_sheet_crossed_everywhere_has_its_uncovered_area_unmeasured() {
    let d: Design = serde_json::from_str(include_str!(
        "../../../fuzz/corpus/design_json/coil-1mm-crossing-everywhere.json"
    ))
    .unwrap();
    let m = build(&d, 0.0).unwrap();
    let mt = curvefold_engine::metrics::evaluate(&d, &m);
    assert!(!mt.gap_measured && mt.gap_area_mm2 == 0.0, "{mt:?}");
    assert!(mt.crossed_area_mm2 > 0.0 && mt.crossed_area_mm2.is_finite());
    assert_eq!(curvefold_engine::metrics::uncovered_area(&m), None);
    // A design that crosses a little is measured (fig12: its hole beyond L2).
    let f12: Design = serde_json::from_str(include_str!(
        "../../../examples/fig12-two-creases-one-side.json"
    ))
    .unwrap();
    let m = build(&f12, 0.0).unwrap();
    let mt = curvefold_engine::metrics::evaluate(&f12, &m);
    assert!(mt.gap_measured && mt.gap_area_mm2 > 1000.0, "{mt:?}");
}

/// fig10d-perturbed-optimized with its creases moved, sampled at 0.5 mm: L1's far rulings
/// cross all along it, and the exact union for the uncovered area took 0.5 s per measure
/// (7 s for one `export` to FOLD, which measures it twice). It is left unmeasured, as where
/// rulings cross nearly everywhere.
#[test]
fn a_crease_crossed_all_along_at_fine_sampling_has_its_uncovered_area_unmeasured() {
    let d: Design = serde_json::from_str(include_str!(
        "../../../fuzz/corpus/design_json/crossing-along-a-finely-sampled-crease.json"
    ))
    .unwrap();
    let m = build(&d, 0.0).unwrap();
    assert!(m.crossed_area() > 100.0);
    assert_eq!(curvefold_engine::metrics::uncovered_area(&m), None);
    let mt = curvefold_engine::metrics::evaluate(&d, &m);
    assert!(!mt.gap_measured, "{mt:?}");
}

/// The uncovered area sweeps only the faces around the crossings (the others cover their
/// own area): it agrees with the union of every face, swept whole.
#[test]
fn the_uncovered_area_agrees_with_the_union_of_every_face() {
    use curvefold_engine::overlap::{fan, winding_area};
    let mut crossed = 0;
    for name in [
        "fig10d-perturbed.json",
        "fig10e.json",
        "fig12-two-creases-one-side.json",
    ] {
        let path = format!("{}/../../examples/{name}", env!("CARGO_MANIFEST_DIR"));
        let d: Design = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
        let m = build(&d, 0.0).unwrap();
        assert!(m.crossed_area() > 0.0, "{name}");
        crossed += 1;
        let faces: Vec<Vec<_>> = (0..m.faces.len())
            .map(|i| fan(&m.face_polygon(i)).collect())
            .collect();
        let union = winding_area(&faces, |w| w != 0, usize::MAX).unwrap();
        let want = (d.sheet.width * d.sheet.height - union).max(0.0);
        let got = curvefold_engine::metrics::uncovered_area(&m).unwrap();
        assert!((got - want).abs() < 1e-6, "{name}: {got} mm² for {want}");
    }
    assert_eq!(crossed, 3);
}
