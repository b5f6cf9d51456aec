//! Analytic cases and exactness checks of the engine.

mod common;

use common::constant_design;
use curvefold_engine::crease::Side;
use curvefold_engine::design::Design;
use curvefold_engine::metrics::evaluate;
use curvefold_engine::{DVec2, DVec3, build};
use std::f64::consts::{FRAC_PI_2, PI};

#[test]
fn circular_crease_at_constant_alpha_is_a_cone_pair() {
    let (k, alpha) = (0.01, 0.6_f64);
    let d = constant_design(k, 0.0, alpha, 5.0);
    let m = build(&d, 0.0).unwrap();
    let c = &m.primary;
    // β = π/2 on both sides.
    for b in &c.beta {
        assert!((b.left - FRAC_PI_2).abs() < 1e-15 && (b.right - FRAC_PI_2).abs() < 1e-15);
    }
    // The 2D crease is a circle of radius 1/(k cos α) around (0, 20 + r).
    let r2 = 1.0 / (k * alpha.cos());
    let centre = DVec2::new(0.0, 20.0 + r2);
    for p in &c.points_2d {
        assert!(((*p - centre).length() - r2).abs() < 1e-8);
    }
    // The folded crease is a planar polygon inscribed in a circle of radius 1/k (the
    // polygon with the 2D chord lengths), within the second-order discretisation error.
    let x = &c.points_3d;
    let n = (x[1] - x[0]).cross(x[2] - x[1]).normalize();
    for p in x {
        assert!((*p - x[0]).dot(n).abs() < 1e-9, "crease not planar");
    }
    let r3 = 1.0 / k;
    let chord = (c.points_2d[1] - c.points_2d[0]).length();
    let turn = 2.0 * (chord / (2.0 * r3)).asin();
    for i in 1..x.len() - 1 {
        let a = (x[i] - x[i - 1])
            .normalize()
            .dot((x[i + 1] - x[i]).normalize());
        assert!(
            (a.acos() - turn).abs() < 1e-4,
            "vertex {i}: {} vs {turn}",
            a.acos()
        );
    }
    // Rulings in space are perpendicular to the crease (the cone's generators).
    for i in 1..x.len() - 1 {
        let t = (x[i + 1] - x[i - 1]).normalize();
        for s in 0..2 {
            assert!(c.rulings_3d[s][i].dot(t).abs() < 1e-4);
        }
    }
}

#[test]
fn zero_torsion_obeys_the_reflection_principle() {
    // τ = 0 with varying α: the crease is planar and each ruling on one side is the mirror
    // image, through the crease's plane, of the ruling on the other side.
    let mut d = constant_design(0.012, 0.0, 0.5, 2.0);
    for (i, cp) in d.primary.control_points.iter_mut().enumerate() {
        cp.alpha = 0.45 + 0.04 * i as f64;
        cp.k2d = cp.k * cp.alpha.cos();
    }
    let m = build(&d, 0.0).unwrap();
    let c = &m.primary;
    let x = &c.points_3d;
    let n = (x[1] - x[0]).cross(x[5] - x[1]).normalize();
    let dev = x
        .iter()
        .map(|p| (*p - x[0]).dot(n).abs())
        .fold(0.0, f64::max);
    assert!(dev < 1e-9, "crease leaves its plane by {dev}");
    let mut worst = 0.0_f64;
    for i in 2..x.len() - 2 {
        let rl = c.rulings_3d[0][i];
        let rr = c.rulings_3d[1][i];
        // The ruling line continued through the crease: −r_R, mirrored, is r_L.
        let mirrored = -(rr - 2.0 * rr.dot(n) * n);
        worst = worst.max(mirrored.angle_between(rl));
    }
    assert!(
        worst.to_degrees() < 0.2,
        "reflection violated by {} deg",
        worst.to_degrees()
    );
}

#[test]
fn k2d_equals_k_cos_alpha_everywhere() {
    let mut d = Design::default();
    for (i, cp) in d.primary.control_points.iter_mut().enumerate() {
        cp.k = 0.008 + 0.001 * i as f64;
        cp.alpha = 0.7 - 0.08 * i as f64;
        cp.tau = 0.001 * i as f64;
    }
    let m = build(&d, 0.0).unwrap();
    for smp in &m.primary.samples {
        assert!((smp.k2d - smp.k * smp.alpha.cos()).abs() < 1e-15);
    }
}

/// The default sheet and crease with k = 0.01 1/mm, α falling from 0.698 rad by 0.087 rad
/// and τ rising from 0.001 1/mm by 0.001 1/mm per control point (k2D = k cos α).
fn varying_design() -> Design {
    let mut d = Design::default();
    for (i, cp) in d.primary.control_points.iter_mut().enumerate() {
        cp.k = 0.01;
        cp.alpha = 0.698 - 0.087 * i as f64;
        cp.tau = 0.001 * (i + 1) as f64;
        cp.k2d = cp.k * cp.alpha.cos();
    }
    d
}

#[test]
fn model_is_exactly_developable_and_covers_the_sheet() {
    let d = varying_design();
    let m = build(&d, 0.0).unwrap();
    let mt = evaluate(&d, &m);
    assert!(mt.flatness_max_mm < 1e-10, "{mt:?}");
    assert!(mt.isometry_max_mm < 1e-10, "{mt:?}");
    assert!(mt.angle_sum_max_deg < 1e-8, "{mt:?}");
    assert!(mt.gap_area_mm2 < 1e-6, "{mt:?}");
    assert_eq!(mt.crossed_area_mm2, 0.0);
    assert!(mt.crease_deviation_mm < 0.05, "{mt:?}");
}

#[test]
fn folded_crease_converges_to_frenet_at_second_order() {
    let mut d = varying_design();
    let mut crease = Vec::new();
    let mut ruling = Vec::new();
    for h in [5.0, 2.5, 1.25] {
        d.sampling.spacing = h;
        let m = build(&d, 0.0).unwrap();
        let mt = evaluate(&d, &m);
        crease.push(mt.crease_deviation_mm);
        ruling.push(mt.ruling_deviation_deg);
    }
    let order = |e: &[f64]| ((e[0] / e[1]).log2() + (e[1] / e[2]).log2()) / 2.0;
    let (oc, or) = (order(&crease), order(&ruling));
    assert!(oc > 1.8, "crease order {oc}: {crease:?}");
    assert!(or > 1.8, "ruling order {or}: {ruling:?}");
    eprintln!("crease deviation {crease:?} (order {oc:.2}), ruling {ruling:?} deg (order {or:.2})");
}

#[test]
fn flat_state_coincides_with_the_crease_pattern() {
    let mut d = Design::default();
    for cp in &mut d.primary.control_points {
        cp.tau = 0.003;
    }
    let m = build(&d, -1.0).unwrap();
    for (p2, p3) in m.vertices_2d.iter().zip(&m.vertices_3d) {
        assert!(
            p3.z == 0.0 && (p2.extend(0.0) - *p3).length() < 1e-9,
            "{p2} vs {p3}"
        );
    }
    let _ = (Side::Left, DVec3::ZERO);
}

/// The far rulings of the Darboux construction (module `darboux`, no smoothing) are those of
/// an exactly developable far side in the limit: the turn that closing it exactly needs
/// shrinks as the sampling is refined (fig10d's R1: 1.8° at 5 mm, 0.2° at 2.5 mm).
#[test]
fn far_side_targets_converge_to_exactly_developable() {
    let base: Design = serde_json::from_str(include_str!("../../../examples/fig10d.json")).unwrap();
    let turn = |spacing: f64| {
        let mut d = base.clone();
        d.sampling.spacing = spacing;
        d.sampling.smoothing = 0.0;
        let m = build(&d, 0.0).unwrap();
        let r1 = m.creases.iter().find(|c| c.id == "R1").unwrap();
        assert!(r1.closed, "{spacing} mm");
        (r1.far_turn.to_degrees(), r1.far_slide)
    };
    let (t5, s5) = turn(5.0);
    let (t25, s25) = turn(2.5);
    let (t125, _) = turn(1.25);
    assert!(t5 < 3.0 && s5 < 0.2, "{t5}° {s5} mm");
    assert!(
        t25 < t5 / 4.0 && s25 < s5 / 2.0,
        "{t5}° → {t25}°, {s5} → {s25} mm"
    );
    assert!(t125 < t25, "{t25}° → {t125}°");
}

/// The flat end of the motion with additional creases: exactly flat, and the ruling pattern
/// is the limit of the motion's (continuous with T = -0.999).
#[test]
fn flat_end_with_additional_creases_is_the_limit_pattern() {
    let d: Design = serde_json::from_str(include_str!("../../../examples/fig10d.json")).unwrap();
    let flat = build(&d, -1.0).unwrap();
    assert!(flat.vertices_3d.iter().all(|v| v.z == 0.0));
    for (v2, v3) in flat.vertices_2d.iter().zip(&flat.vertices_3d) {
        assert_eq!((v2.x, v2.y), (v3.x, v3.y));
    }
    assert_eq!(flat.crossed_area(), 0.0);
    assert!(flat.diagnostics.iter().any(|g| g.code == "flat"));
    let near = build(&d, -0.999).unwrap();
    for (a, b) in flat.creases.iter().zip(&near.creases) {
        assert_eq!(a.beta_far.len(), b.beta_far.len());
        let worst = a
            .beta_far
            .iter()
            .zip(&b.beta_far)
            .map(|(x, y)| (x - y).abs().to_degrees())
            .fold(0.0, f64::max);
        assert!(
            worst < 5.0,
            "{}: far rulings {worst}° from T = -0.999",
            a.id
        );
    }
}

/// A crease straight on the sheet across the primary's bent strip: k2D = 0 = k cos α needs
/// α = 90°, so it folds flat, its far side lying on the near side. Its edges' fold angles
/// are ±180° to rounding; they came out valley, mountain, valley along the crease (the
/// sign of the atan2 of two opposite normals). They now have one sign, and a note says so.
#[test]
fn a_straight_crease_across_a_bent_strip_folds_flat_with_one_sign() {
    use curvefold_engine::design::AdditionalCrease;
    use curvefold_engine::model::EdgeKind;
    let mut d: Design =
        serde_json::from_str(include_str!("../../../examples/fig10d-primary.json")).unwrap();
    let (a, b) = ([-6.0, 94.0], [68.0, 200.0]);
    let at = |t: f64| [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
    d.creases.push(AdditionalCrease {
        id: "L1".into(),
        side: Side::Left,
        control_points: [0.0, 0.2, 0.4, 0.6, 0.8, 1.0].map(at),
    });
    for t in [-0.5, 0.0] {
        let m = build(&d, t).unwrap();
        let l1 = m.crease_ids.iter().position(|c| c == "L1").unwrap() as u16;
        let angles: Vec<f64> = (m.edges.iter())
            .filter(|e| e.kind == EdgeKind::Crease && e.crease == l1)
            .map(|e| e.fold_angle)
            .collect();
        assert!(angles.len() > 10, "T = {t}: {} edges", angles.len());
        for &x in &angles {
            assert!(
                (x.abs() - PI).abs() < 1e-6,
                "T = {t}: {x} is not folded flat"
            );
        }
        let first = angles[0].signum();
        assert!(
            angles.iter().all(|x| x.signum() == first),
            "T = {t}: {angles:?}"
        );
        let mut assigned: Vec<_> = (m.edges.iter())
            .filter(|e| e.kind == EdgeKind::Crease && e.crease == l1)
            .map(|e| e.assignment)
            .collect();
        assigned.dedup();
        assert_eq!(assigned.len(), 1, "T = {t}: {assigned:?}");
        assert!(
            m.diagnostics
                .iter()
                .any(|g| g.code == "folded_flat" && g.message.contains("crease L1")),
            "T = {t}: {:?}",
            m.diagnostics
        );
    }
    // The flat sheet (T = −1, laid flat from a probe near it) has no crease folded flat.
    let flat = build(&d, -1.0).unwrap();
    assert!(
        !flat.diagnostics.iter().any(|g| g.code == "folded_flat"),
        "{:?}",
        flat.diagnostics
    );
    // A crease that bends on the sheet is not folded flat.
    let m = build(
        &serde_json::from_str(include_str!("../../../examples/fig10d.json")).unwrap(),
        0.0,
    )
    .unwrap();
    assert!(!m.diagnostics.iter().any(|g| g.code == "folded_flat"));
}
