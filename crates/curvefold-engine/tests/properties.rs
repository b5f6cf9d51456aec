//! Property tests over random designs: no panic, no NaN, exactly developable, the sheet
//! covered, wherever the model exists.

use curvefold_engine::design::{ControlMode, ControlPoint, Design};
use curvefold_engine::metrics::evaluate;
use curvefold_engine::region::WELD;
use curvefold_engine::{BuildError, build};
use proptest::prelude::*;

fn design() -> impl Strategy<Value = Design> {
    let cp = (0.002..0.03f64, -0.01..0.01f64, 0.1..1.2f64);
    (
        prop::collection::vec(cp, 2..9),
        0usize..3,
        (0.0..1.0f64, 0.0..1.0f64, -0.5..0.5f64),
        60.0..260.0f64,
        1.0..8.0f64,
        any::<bool>(),
    )
        .prop_map(|(cps, mode, (sx, sy, dir), length, spacing, on_edge)| {
            let mut d = Design::default();
            d.primary.control_mode = ControlMode::ALL[mode];
            d.primary.control_points = cps
                .into_iter()
                .map(|(k, tau, alpha)| ControlPoint {
                    k,
                    k2d: k * alpha.cos(),
                    tau,
                    alpha,
                })
                .collect();
            d.primary.start = if on_edge {
                [0.0, 200.0 * sy]
            } else {
                [40.0 * sx, 40.0 + 120.0 * sy]
            };
            d.primary.direction = dir;
            d.primary.length = length;
            d.sampling.spacing = spacing;
            d
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 192, ..ProptestConfig::default() })]

    #[test]
    fn random_designs_are_exact_where_they_exist(d in design()) {
        match build(&d, 0.0) {
            Err(BuildError::Geometry(_)) => {}
            Err(e) => prop_assert!(false, "valid design rejected: {e}"),
            Ok(m) => {
                prop_assert!(m.vertices_2d.iter().all(|p| p.is_finite()));
                prop_assert!(m.vertices_3d.iter().all(|p| p.is_finite()));
                let mt = evaluate(&d, &m);
                // Every face is a rigid copy of its polygon, whatever the design, but for
                // vertices shared where faces disagree by at most WELD (welded round-off).
                prop_assert!(isometric(&mt), "{mt:?}");
                // Where the model is valid (no crossing, the folded form exists) it is exact
                // to fold-check's thresholds; where rulings cross, faces are flipped, the
                // corner angles no longer add up and sliver faces make the plane-distance
                // measure ill-conditioned.
                if m.closure_miss == 0.0 && mt.crossed_area_mm2 == 0.0 {
                    prop_assert!(mt.isometry_max_mm < 1e-9, "{mt:?}");
                    prop_assert!(mt.flatness_max_mm < 1e-9, "{mt:?}");
                    prop_assert!(mt.plane_deviation_max_mm < 1e-9, "{mt:?}");
                    prop_assert!(mt.angle_sum_max_deg < 1e-6, "{mt:?}");
                    prop_assert!(mt.tear_mm == 0.0, "{mt:?}");
                }
                if mt.crossed_area_mm2 == 0.0 {
                    prop_assert!(mt.gap_area_mm2 < 1e-6, "{mt:?}");
                }
                prop_assert!(mt.crossed_area_mm2.is_finite() && mt.crossed_area_mm2 >= 0.0);
            }
        }
    }

    #[test]
    fn folding_positions_never_produce_nan(d in design(), t in -1.0..=1.0f64) {
        if let Ok(m) = build(&d, t) {
            prop_assert!(m.vertices_3d.iter().all(|p| p.is_finite()));
            prop_assert!(m.edges.iter().all(|e| e.fold_angle.is_finite()));
            let mt = evaluate(&d, &m);
            prop_assert!(isometric(&mt), "{mt:?}");
        }
    }
}

/// A trim of fig10d from a point beyond one edge of the sheet to a point beyond another,
/// through four points scattered up to ±40 mm about the chord between them: wiggly curves
/// that cross faces several times, bulge into wide ones and pass near their corners.
fn trimmed_fig10d() -> impl Strategy<Value = Design> {
    let beyond = (0usize..4, 10.0..190.0f64).prop_map(|(edge, t)| match edge {
        0 => [t, -8.0],
        1 => [208.0, t],
        2 => [t, 208.0],
        _ => [-8.0, t],
    });
    (
        beyond.clone(),
        beyond,
        prop::array::uniform8(-40.0..40.0f64),
    )
        .prop_filter("ends far enough apart", |(a, b, _)| {
            (a[0] - b[0]).abs() + (a[1] - b[1]).abs() >= 80.0
        })
        .prop_map(|(a, b, w)| {
            let mut d: Design =
                serde_json::from_str(include_str!("../../../examples/fig10d.json")).unwrap();
            let mut cps = [a; 6];
            for (i, cp) in cps.iter_mut().enumerate().take(5).skip(1) {
                let s = i as f64 / 5.0;
                *cp = [
                    a[0] + (b[0] - a[0]) * s + w[2 * i - 2],
                    a[1] + (b[1] - a[1]) * s + w[2 * i - 1],
                ];
            }
            cps[5] = b;
            d.trims = vec![curvefold_engine::design::Trim {
                control_points: cps,
            }];
            d
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// The faces of a trimmed sheet cover its kept region, the cutter's outline, and nothing
    /// past it, to the 1 µm the cut follows the curve's polyline by (over a cut up to a few
    /// hundred mm long); the model stays isometric and has no face turned over.
    #[test]
    fn random_trims_cut_the_faces_along_the_curve(d in trimmed_fig10d()) {
        if let Ok(m) = build(&d, 0.0) {
            let mt = evaluate(&d, &m);
            prop_assert!(mt.gap_measured, "{mt:?}");
            prop_assert!(mt.beyond_cut_mm2.is_some_and(|a| a < 0.1), "{mt:?}");
            prop_assert!(mt.gap_area_mm2 < 0.1, "{mt:?}");
            prop_assert!(isometric(&mt), "{mt:?}");
            prop_assert!(mt.plane_deviation_max_mm < 1e-9, "{mt:?}");
            for i in 0..m.faces.len() {
                let a = curvefold_engine::model::signed_area(&m.face_polygon(i));
                prop_assert!(a > 0.0, "face {i} has area {a}");
            }
        }
    }
}

/// Isometric to 1e-9 mm, or to [`WELD`] where faces placed a shared vertex differently (a
/// tear: gaps up to WELD are welded, larger ones torn apart).
fn isometric(mt: &curvefold_engine::metrics::Metrics) -> bool {
    mt.isometry_max_mm < 1e-9 || (mt.tear_mm > 0.0 && mt.isometry_max_mm <= WELD * (1.0 + 1e-6))
}
