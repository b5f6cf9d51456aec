//! Near-singular designs, case by case: each gives a valid, exact model or a precise error
//! (issue "Reliability", item 5). Every case states which of the two it is.

mod common;

use curvefold_engine::design::{AdditionalCrease, ControlMode, Design};
use curvefold_engine::metrics::evaluate;
use curvefold_engine::{Side, build};
use std::f64::consts::FRAC_PI_2;

fn fig10d() -> Design {
    serde_json::from_str(include_str!("../../../examples/fig10d.json")).unwrap()
}

fn constant(k: f64, tau: f64, alpha: f64) -> Design {
    common::constant_design(k, tau, alpha, Design::default().sampling.spacing)
}

/// The model at T = 0 and at a few motion positions is finite everywhere and exact.
fn assert_valid_and_exact(name: &str, d: &Design) {
    for t in [0.0, -0.5, 0.5] {
        let m = build(d, t).unwrap_or_else(|e| panic!("{name} at T = {t}: {e}"));
        assert!(
            m.vertices_3d.iter().all(|v| v.is_finite())
                && m.vertices_2d.iter().all(|v| v.is_finite()),
            "{name} at T = {t}: non-finite vertex"
        );
        let mt = evaluate(d, &m);
        // (A closure miss at round-off, ≤ 1e-12 rad, counts as none, as in `motion::check`.)
        if m.tear_mm == 0.0 && m.closure_miss <= 1e-12 {
            assert!(
                mt.flatness_max_mm < 1e-8
                    && mt.isometry_max_mm < 1e-9
                    && mt.angle_sum_max_deg < 1e-6,
                "{name} at T = {t}: {mt:?}"
            );
        } else {
            // Where it is not exact it says so.
            assert!(
                m.diagnostics.iter().any(|g| matches!(
                    g.code,
                    "torn" | "welded" | "far_side_open" | "no_folded_form" | "closure"
                )),
                "{name} at T = {t}: tear {} without a diagnostic: {:?}",
                m.tear_mm,
                m.diagnostics
            );
        }
        // The sheet is covered wherever rulings do not cross. (Where they cross badly, as
        // when L1 is dragged into the corner below, far rulings can run back across their
        // own crease and leave a hole, reported as uncovered area.)
        assert!(
            mt.gap_area_mm2.abs() < 1e-6 || mt.crossed_area_mm2 > 0.0,
            "{name} at T = {t}: gap {}",
            mt.gap_area_mm2
        );
    }
}

#[test]
fn straight_crease_k_near_zero_is_a_flat_fold_or_flat() {
    let d = constant(1e-12, 0.0, 0.5);
    assert_valid_and_exact("k = 1e-12", &d);
}

#[test]
fn fold_angle_near_zero_is_nearly_flat_and_exact() {
    let d = constant(0.01, 0.0, 1e-9);
    assert_valid_and_exact("alpha = 1e-9", &d);
    let m = build(&d, 0.0).unwrap();
    let zmax = m.vertices_3d.iter().map(|v| v.z.abs()).fold(0.0, f64::max);
    // Exact (planar, isometric) but the degree-4 vertex solve resolves a dihedral only to
    // ~√ε ≈ 1e-8 rad, so a 1e-9 rad fold comes out up to ~5e-7 rad: measured |z| ≤ 9.6e-5 mm
    // at 200 mm from the crease.
    assert!(zmax < 1e-3, "barely folded: |z| ≤ {zmax}");
}

#[test]
fn fold_angle_near_right_angle_is_refused_or_exact() {
    // k2D given, α → π/2: k = k2D / cos α → 1e7 1/mm, beyond the curvature limit.
    let mut d = constant(0.01, 0.0, FRAC_PI_2 - 1e-9);
    d.primary.control_mode = ControlMode::DeriveK;
    for c in &mut d.primary.control_points {
        c.k2d = 0.008;
    }
    match build(&d, 0.0) {
        Ok(_) => assert_valid_and_exact("alpha = pi/2 - 1e-9", &d),
        Err(e) => {
            let msg = e.to_string();
            assert!(
                msg.contains("primary.control_points[") && !msg.contains('\n'),
                "{msg}"
            );
        }
    }
}

#[test]
fn rulings_parallel_to_the_sheet_edges() {
    // A straight-ish crease along y = 100 at constant α and zero τ: rulings at β = π/2,
    // parallel to the left and right edges.
    let mut d = constant(0.0005, 0.0, 0.6);
    d.primary.start = [0.0, 100.0];
    d.primary.length = 200.0;
    assert_valid_and_exact("rulings parallel to the edges", &d);
}

#[test]
fn additional_crease_ending_in_a_sheet_corner() {
    let mut d = fig10d();
    // L1 moved so that it ends exactly in the bottom-left corner (0, 200).
    let l1 = d.creases.iter_mut().find(|c| c.id == "L1").unwrap();
    l1.control_points[0] = [0.0, 200.0];
    match build(&d, 0.0) {
        Ok(_) => assert_valid_and_exact("crease into a corner", &d),
        Err(e) => panic!("a crease into a corner must build: {e}"),
    }
}

#[test]
fn additional_crease_tangent_to_the_primary() {
    // R1 drawn so that it touches the primary crease: it crosses it, which the design cannot
    // have; the error names the crease.
    let mut d = fig10d();
    let m = build(&d, 0.0).unwrap();
    let touch = m.primary.points_2d[m.primary.points_2d.len() / 2];
    let r1 = d.creases.iter_mut().find(|c| c.id == "R1").unwrap();
    r1.control_points[2] = [touch.x, touch.y];
    r1.control_points[3] = [touch.x, touch.y];
    match build(&d, 0.0) {
        Ok(m) => {
            let mt = evaluate(&d, &m);
            assert!(
                mt.flatness_max_mm.is_finite() && mt.isometry_max_mm < 1e-9,
                "{mt:?}"
            );
        }
        Err(e) => {
            let msg = e.to_string();
            assert!(msg.contains("R1") && !msg.contains('\n'), "{msg}");
        }
    }
}

#[test]
fn additional_crease_on_the_wrong_side_is_named() {
    let mut d = fig10d();
    d.creases.push(AdditionalCrease {
        id: "R2".into(),
        side: Side::Right,
        control_points: [
            [0.0, 150.0],
            [10.0, 160.0],
            [20.0, 170.0],
            [30.0, 180.0],
            [40.0, 190.0],
            [50.0, 200.0],
        ],
    });
    let e = build(&d, 0.0).unwrap_err().to_string();
    assert!(e.contains("R2") && !e.contains('\n'), "{e}");
}

/// A first crease on a side given the other side (a hand-edited design: fig10d's L1 with
/// `"side": "Right"`) is refused for its id, which names the left side; under an id of its
/// own it meets no ruling there, and the error says on which side it lies and names the
/// field, not only "move it across the rulings".
#[test]
fn a_crease_given_the_wrong_side_is_told_so() {
    let mut d = fig10d();
    d.creases[0].side = Side::Right;
    let e = build(&d, 0.0).unwrap_err().to_string();
    assert!(
        e.contains("creases[0].side") && e.contains("\"L1\" names a crease on the Left side"),
        "{e}"
    );
    d.creases[0].id = "top".into();
    let e = build(&d, 0.0).unwrap_err().to_string();
    let hint = "it lies on the primary crease's left side: is its \"side\" right (\"Left\")?";
    assert!(
        e.contains("creases[0] (top): it meets 0 ruling(s)")
            && e.contains(hint)
            && !e.contains('\n'),
        "{e}"
    );
    // On its own side the same crease builds.
    d.creases[0].side = Side::Left;
    build(&d, 0.0).unwrap();
}

/// A sampling spacing as long as the primary crease leaves it its two ends only, and an
/// additional crease then meets no ruling: the error says why, naming `sampling.spacing`
/// (with 1e300 mm it only said "move it across the rulings").
#[test]
fn a_spacing_longer_than_the_crease_is_named() {
    for sp in [1e300, 195.0] {
        let mut d = fig10d();
        d.sampling.spacing = sp;
        let e = build(&d, 0.0).unwrap_err().to_string();
        assert!(
            e.contains("creases[0] (L1): it meets")
                && e.contains("the primary crease has 2 vertices: is sampling.spacing too coarse?"),
            "{sp}: {e}"
        );
    }
}

/// A crease drawn again on top of L1 (the same control points, in either order) is refused
/// by name; it used to build, with a "strip" between the two folding 9 798 mm² of crossings.
#[test]
fn a_crease_on_top_of_another_is_refused() {
    for reversed in [false, true] {
        let mut d = fig10d();
        let mut l2 = d.creases[0].clone();
        l2.id = "L2".into();
        if reversed {
            l2.control_points.reverse();
        }
        d.creases.push(l2);
        let e = build(&d, 0.0).unwrap_err().to_string();
        assert!(
            e.contains("creases[2]") && e.contains("creases[0] (L1)") && !e.contains('\n'),
            "{e}"
        );
        // A copy moved by 0.5 mm is another crease: it is judged by its geometry.
        d.creases[2].control_points[2][0] += 0.5;
        assert!(!build(&d, 0.0).is_err_and(|e| e.to_string().contains("same control points")));
    }
}

/// Opt-in refinement (`sampling.refine`): the Fig. 12 example's L2 lies in a fan of L1's far
/// rulings and gets only a few vertices; refined, the primary is sampled more densely there
/// and L2 gets several times more, the model staying exact.
#[test]
fn refinement_samples_a_crease_in_a_fan_densely() {
    let mut d: Design = serde_json::from_str(include_str!(
        "../../../examples/fig12-two-creases-one-side.json"
    ))
    .unwrap();
    let count = |d: &Design| {
        let m = build(d, 0.0).unwrap();
        let l2 = m.creases.iter().find(|c| c.id == "L2").unwrap();
        let gap = l2
            .points_2d
            .windows(2)
            .map(|w| (w[1] - w[0]).length())
            .fold(0.0, f64::max);
        (l2.points_2d.len(), gap, m)
    };
    let (n0, gap0, _) = count(&d);
    d.sampling.refine = true;
    let (n1, gap1, m) = count(&d);
    assert!(n1 >= 2 * n0, "L2 vertices {n0} → {n1}");
    // (Measured: 20.8 → 16.2 mm; the widest gap left is fed by one primary ruling.)
    assert!(gap1 < 0.9 * gap0, "largest gap {gap0:.1} → {gap1:.1} mm");
    assert!(m.diagnostics.iter().any(|g| g.code == "refined"));
    let mt = evaluate(&d, &m);
    assert!(
        mt.isometry_max_mm < 1e-9 && mt.angle_sum_max_deg < 1e-6,
        "{mt:?}"
    );
}

/// Refinement never makes a design worse: on fig10d (valid as sampled uniformly) the refined
/// model's L1 far rulings cross (14.6 mm²), so the uniform model is kept and says why; the
/// design folds as far as without the option.
#[test]
fn refinement_that_would_make_a_valid_design_invalid_is_not_applied() {
    let mut d = fig10d();
    d.sampling.refine = true;
    let m = build(&d, 0.0).unwrap();
    assert_eq!(m.crossed_area(), 0.0);
    let note = m
        .diagnostics
        .iter()
        .find(|g| g.code == "refinement_not_applied")
        .expect("a note");
    assert!(
        note.message.contains("rulings of crease L1 cross"),
        "{}",
        note.message
    );
    assert!(!m.diagnostics.iter().any(|g| g.code == "refined"));
    let uniform = build(&fig10d(), 0.0).unwrap();
    assert_eq!(m.vertices_3d, uniform.vertices_3d, "the uniform model");
    let r = curvefold_engine::motion::foldable_range(&d, 1e-4);
    assert!(r.unfolds_to_flat() && r.fold_max > 0.004, "{r:?}");
}

/// A far strip that the closing makes planar only as a mirror image (its two far rulings on
/// opposite sides of the crease edge in space, where eqs 3.4–3.5 ask for nearly tangent
/// rulings) has no folded form: the crease is not called closed, the strip is named, the
/// diagnostic says where, and the tear stays local. Fig. 10 (e)'s L1 at its top end; and a
/// state of fig10d that an optimiser once reached (R1's last strip), where the crossed area
/// is 0 but the mesh tears by 0.1 mm.
#[test]
fn a_mirrored_far_strip_is_not_called_closed() {
    let e: Design = serde_json::from_str(include_str!("../../../examples/fig10e.json")).unwrap();
    let mut reached = fig10d();
    let r1 = reached.creases.iter().position(|c| c.id == "R1").unwrap();
    reached.creases[r1].control_points = [
        [119.32490987525381, -7.81733887525381],
        [134.53402, 10.47256],
        [152.259426, 57.069233],
        [143.409092, 131.062085],
        [134.0757988752538, 181.0538741247462],
        [129.738726, 200.0],
    ];
    for (name, d, id) in [("fig10e", &e, "L1"), ("reached", &reached, "R1")] {
        let m = build(d, 0.0).unwrap();
        let c = m.creases.iter().find(|c| c.id == id).unwrap();
        assert!(!c.closed, "{name}: {id} must not be called closed");
        assert!(
            !c.far_mirrored.is_empty() && c.far_mirrored.len() <= 2,
            "{name}: {id}: {:?}",
            c.far_mirrored
        );
        assert!(
            m.diagnostics
                .iter()
                .any(|g| g.code == "far_side_mirrored"
                    && g.message.contains(&format!("crease {id}"))),
            "{name}: {:?}",
            m.diagnostics
        );
        // The rest of the far side is exact: the tear is that of one strip, not of an open
        // far side (which tears by millimetres on these designs).
        assert!(
            m.tear_mm > 0.0 && m.tear_mm < 0.3,
            "{name}: tear {}",
            m.tear_mm
        );
        // And the motion's range check says the far side cannot be closed there.
        let lim = curvefold_engine::motion::check(d, 0.0).unwrap_err();
        assert_eq!(lim.reason, "open_far_side", "{name}");
    }
    // Where every strip comes out right the crease is closed and nothing tears.
    let m = build(&fig10d(), 0.0).unwrap();
    assert!(
        m.creases
            .iter()
            .all(|c| c.closed && c.far_mirrored.is_empty())
    );
    assert_eq!(m.tear_mm, 0.0);
}

/// Every face edge is one of the model's edges and every edge borders a face; an edge of
/// the primary crease runs between two of its vertices (or its straight continuations'
/// ends on the sheet's edge), never to a sheet corner off the crease.
fn assert_edges_match_faces(name: &str, m: &curvefold_engine::Model) {
    use curvefold_engine::model::EdgeKind;
    use std::collections::HashSet;
    let key = |a: u32, b: u32| (a.min(b), a.max(b));
    let mut in_faces = HashSet::new();
    for f in &m.faces {
        let n = f.vertices.len();
        for i in 0..n {
            in_faces.insert(key(f.vertices[i], f.vertices[(i + 1) % n]));
        }
    }
    let edges: HashSet<_> = m.edges.iter().map(|e| key(e.v[0], e.v[1])).collect();
    assert_eq!(in_faces, edges, "{name}: edges and faces disagree");
    let on_primary: HashSet<u32> = m.primary.vertex_ids.iter().copied().collect();
    // (Or a copy of one: where the sheet tears, one side's faces hold copies of the
    // crease's vertices, at the same flat points.)
    let near = |v: u32| {
        let p = m.vertices_2d[v as usize];
        on_primary.contains(&v)
            || m.primary.points_2d.contains(&p)
            || m.primary.ends_2d.iter().any(|q| (*q - p).length() < 1e-6)
    };
    for e in &m.edges {
        if e.kind == EdgeKind::Crease && e.crease == 0 {
            assert!(
                near(e.v[0]) && near(e.v[1]),
                "{name}: primary crease edge {:?} leaves the crease",
                e.v
            );
        }
    }
}

/// The two sides of the primary crease are built apart and joined: an edge the right side
/// makes between two vertices both sides share keeps its kind (here a ruling snapped onto
/// the sheet corner (w, 0)), and where the two sides place a shared vertex differently (a
/// torn model) the edges still follow the faces.
#[test]
fn the_joined_sides_keep_their_edges() {
    let primary: Design =
        serde_json::from_str(include_str!("../../../examples/fig10d-primary.json")).unwrap();
    let mut snapped = primary.clone();
    snapped.sheet.width = 148.267767812688;
    let m = build(&snapped, 0.0).unwrap();
    assert_edges_match_faces("snapped", &m);
    let corner = m
        .vertices_2d
        .iter()
        .position(|p| (*p - curvefold_engine::DVec2::new(snapped.sheet.width, 0.0)).length() < 1e-9)
        .unwrap() as u32;
    let to_corner: Vec<_> = m
        .edges
        .iter()
        .filter(|e| e.v.contains(&corner) && e.fold_angle != 0.0)
        .collect();
    assert!(!to_corner.is_empty(), "a ruling ends on the corner");
    assert!(
        to_corner.iter().all(|e| matches!(
            e.kind,
            curvefold_engine::model::EdgeKind::Ruling(Side::Right)
        )),
        "{to_corner:?}"
    );
    let mut torn = primary;
    torn.primary.length = 150.0;
    let last = torn.primary.control_points.len() - 1;
    torn.primary.control_points[last].k = 0.022541396315951038;
    torn.primary.control_points[last].tau = 0.03933170425576352;
    torn.primary.control_points[last].alpha = -0.02914402434204577;
    let m = build(&torn, 0.0).unwrap();
    assert!(m.tear_mm > 1.0, "premise: the two end caps disagree");
    assert_edges_match_faces("torn", &m);
    for name in [
        "fig10d",
        "fig10d-trimmed",
        "fig12-two-creases-one-side",
        "fig10e",
    ] {
        let d: Design = serde_json::from_str(
            &std::fs::read_to_string(format!(
                "{}/../../examples/{name}.json",
                env!("CARGO_MANIFEST_DIR")
            ))
            .unwrap(),
        )
        .unwrap();
        for t in [0.0, -0.5] {
            assert_edges_match_faces(name, &build(&d, t).unwrap());
        }
    }
}

/// The boundary edges of `m` that do not lie on the sheet's outline: cut lines in the crease
/// pattern's exports (SVG, DXF) where the sheet is whole.
fn interior_cuts(m: &curvefold_engine::Model) -> usize {
    use curvefold_engine::model::EdgeKind;
    let on = |v: u32| m.sheet.on_boundary(m.vertices_2d[v as usize]);
    (m.edges.iter())
        .filter(|e| e.kind == EdgeKind::Boundary && !(on(e.v[0]) && on(e.v[1])))
        .count()
}

/// The vertices of `m` that share their flat position with another vertex.
fn duplicated_vertices(m: &curvefold_engine::Model) -> usize {
    let mut seen = std::collections::HashSet::new();
    (m.vertices_2d.iter())
        .filter(|p| !seen.insert((p.x.to_bits(), p.y.to_bits())))
        .count()
}

/// At 0.5 mm sampling the far sides close to round-off (faces disagree by ~2.6e-9 mm about
/// some shared vertices; at 1 mm they did too until the folded crease edges were taken from
/// the near faces, and now agree exactly): those vertices are shared (welded), not copied,
/// so the crease pattern has no cut lines inside the sheet. They used to be copies, each
/// seam exported as cut lines across the sheet.
#[test]
fn round_off_at_fine_sampling_is_welded_not_cut() {
    let mut d = fig10d();
    d.sampling.spacing = 0.5;
    let m = build(&d, 0.0).unwrap();
    assert!(
        m.tear_mm > 0.0 && m.tear_mm < 1e-6,
        "premise: {}",
        m.tear_mm
    );
    assert_eq!(interior_cuts(&m), 0);
    assert_eq!(duplicated_vertices(&m), 0);
    assert!(
        m.diagnostics.iter().any(|g| g.code == "welded"),
        "{:?}",
        m.diagnostics
    );
    let mt = evaluate(&d, &m);
    assert!(mt.isometry_max_mm <= m.tear_mm * (1.0 + 1e-6), "{mt:?}");
}

/// Where the sheet truly tears in space (fig10e: L1's far side has a strip with no folded
/// form, 0.22 mm), the two copies of the torn edge keep the crease's kind and fold: the
/// crease pattern is whole, with no cut lines inside it.
#[test]
fn a_tear_in_space_is_not_a_cut_in_the_pattern() {
    let d: Design = serde_json::from_str(include_str!("../../../examples/fig10e.json")).unwrap();
    let m = build(&d, 0.0).unwrap();
    assert!(m.tear_mm > 0.1, "premise: {}", m.tear_mm);
    assert!(
        duplicated_vertices(&m) > 0,
        "premise: the torn vertices have copies"
    );
    assert_eq!(interior_cuts(&m), 0);
}

/// The flat sheet (T = −1, the first frame of a motion) is the probe's pattern laid flat:
/// its creases keep their mountain / valley assignment (they used to be all `F`, and
/// exported all as mountains), and the probe's torn copies are welded back.
#[test]
fn the_flat_sheet_keeps_mountains_and_valleys_and_is_whole() {
    use curvefold_engine::model::{Assignment, EdgeKind};
    let d = fig10d();
    let folded = build(&d, 0.0).unwrap();
    let flat = build(&d, -1.0).unwrap();
    let count = |m: &curvefold_engine::Model, a: Assignment| {
        (m.edges.iter())
            .filter(|e| e.kind == EdgeKind::Crease && e.assignment == a)
            .count()
    };
    assert!(flat.edges.iter().all(|e| e.fold_angle == 0.0));
    for a in [Assignment::Mountain, Assignment::Valley] {
        assert!(count(&flat, a) > 10, "{a:?}: {}", count(&flat, a));
        // The same creases as at the design state (the primary and L1 / R1 keep their
        // directions through the motion).
        let ratio = count(&flat, a) as f64 / count(&folded, a) as f64;
        assert!((0.5..2.0).contains(&ratio), "{a:?}: {ratio}");
    }
    assert_eq!(count(&flat, Assignment::Flat), 0);
    assert_eq!(interior_cuts(&flat), 0);
    assert_eq!(duplicated_vertices(&flat), 0);
    let mt = evaluate(&d, &flat);
    assert!(
        mt.isometry_max_mm == 0.0 && mt.gap_area_mm2 < 1e-6,
        "{mt:?}"
    );
}

/// Deriving α (eq. 3.3, α = ±acos(k2D / k)) keeps the sign α had, in the control points
/// and along the crease: a negative fold stays negative (it became positive, a different
/// design: 4 500 mm² of crossings instead of 8.8 on one example).
#[test]
fn deriving_alpha_keeps_its_sign() {
    let mut d = constant(0.01, 0.002, -0.5);
    d.creases.clear();
    let before = build(&d, 0.0).unwrap();
    d.primary.control_mode = ControlMode::DeriveAlpha;
    d.primary.normalize();
    for cp in &d.primary.control_points {
        assert!((cp.alpha + 0.5).abs() < 1e-12, "{cp:?}");
    }
    let after = build(&d, 0.0).unwrap();
    for (a, b) in after.primary.samples.iter().zip(&before.primary.samples) {
        assert!(
            (a.alpha - b.alpha).abs() < 1e-9,
            "{} vs {}",
            a.alpha,
            b.alpha
        );
    }
    let dv = after.vertices_3d.iter().zip(&before.vertices_3d);
    assert!(dv.map(|(p, q)| (*p - *q).length()).fold(0.0, f64::max) < 1e-6);
}

/// Where α is derived, a control point with |k2D| > |k| (no fold angle has k2D = k cos α)
/// or with k2D and k of opposite signs (α beyond 90°) is refused by name; it was clamped to
/// α = 0 without a word (a model that did not satisfy eq. 3.3, torn by 219 mm). And a fold
/// angle beyond 90° is refused in every mode (the unfolding passed through the folded-flat
/// singularity on its way to the flat sheet).
#[test]
fn a_fold_angle_that_eq_3_3_cannot_give_is_refused() {
    for (k2d, word) in [(0.02, "exceeds"), (-0.005, "other sign")] {
        let mut d = constant(0.01, 0.0, 0.5);
        d.primary.control_mode = ControlMode::DeriveAlpha;
        d.primary.control_points[1].k2d = k2d;
        let e = build(&d, 0.0).unwrap_err().to_string();
        assert!(
            e.contains("primary.control_points[1].k2d") && e.contains(word) && !e.contains('\n'),
            "{e}"
        );
    }
    let mut d = constant(0.01, 0.0, 0.5);
    d.primary.control_points[0].alpha = 2.0;
    let e = build(&d, 0.0).unwrap_err().to_string();
    assert!(
        e.contains("primary.control_points[0].alpha") && e.contains("90°"),
        "{e}"
    );
    let mut d = constant(0.01, 0.0, 0.5);
    d.primary.control_mode = ControlMode::DeriveK;
    d.primary.control_points[0].alpha = std::f64::consts::FRAC_PI_2 - 1e-9;
    let e = build(&d, 0.0).unwrap_err().to_string();
    assert!(e.contains("too close to 90°"), "{e}");
}

/// The primary crease alone, flat (T = −1, its exact limit pattern): its crease keeps the
/// direction it folds in (it was all `F`: the FOLD export had no mountain).
#[test]
fn the_flat_primary_alone_keeps_its_fold_direction() {
    use curvefold_engine::model::{Assignment, EdgeKind};
    let mut d = fig10d();
    d.creases.clear();
    let folded = build(&d, 0.0).unwrap();
    let flat = build(&d, -1.0).unwrap();
    let of = |m: &curvefold_engine::Model| {
        let mut v: Vec<Assignment> = (m.edges.iter())
            .filter(|e| e.kind == EdgeKind::Crease)
            .map(|e| e.assignment)
            .collect();
        v.sort_by_key(|a| *a as u8);
        v
    };
    assert!(flat.edges.iter().all(|e| e.fold_angle == 0.0));
    assert!(
        of(&flat).iter().all(|a| *a != Assignment::Flat),
        "{:?}",
        of(&flat)
    );
    assert_eq!(of(&flat), of(&folded));
}

/// A trimmed design near and at the flat sheet, where its far sides tear: every boundary
/// edge lies on the sheet's outline or on the trim (the torn rulings' copies used to be cut
/// lines from the crease to the trim), and the flat sheet has no doubled vertices.
#[test]
fn a_torn_trimmed_design_has_cuts_only_along_its_outline_and_trim() {
    use curvefold_engine::DVec2;
    use curvefold_engine::bspline::BSpline;
    use curvefold_engine::model::EdgeKind;
    let d: Design =
        serde_json::from_str(include_str!("../../../examples/fig10d-trimmed.json")).unwrap();
    let trim = BSpline::new(d.trims[0].control_points.map(DVec2::from));
    let line: Vec<DVec2> = (0..=4000)
        .map(|i| trim.point(3.0 * i as f64 / 4000.0))
        .collect();
    let near_trim = |p: DVec2| {
        line.windows(2).any(|w| {
            let (a, b) = (w[0], w[1]);
            let t = ((p - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
            (a + t * (b - a) - p).length() < 1e-3
        })
    };
    for t in [-1.0, -0.999] {
        let m = build(&d, t).unwrap();
        let ok = |v: u32| {
            let p = m.vertices_2d[v as usize];
            m.sheet.on_boundary(p) || near_trim(p)
        };
        let bad: Vec<_> = (m.edges.iter())
            .filter(|e| e.kind == EdgeKind::Boundary && !(ok(e.v[0]) && ok(e.v[1])))
            .map(|e| {
                (
                    m.vertices_2d[e.v[0] as usize],
                    m.vertices_2d[e.v[1] as usize],
                )
            })
            .collect();
        assert!(bad.is_empty(), "T = {t}: {bad:?}");
    }
    assert_eq!(duplicated_vertices(&build(&d, -1.0).unwrap()), 0);
}

/// A finely sampled fig10d (0.1 mm, 1 565 vertices on L1): Gauss–Newton's noise floor rises
/// as the crease vertices close up (3e-9 on L1 here), and the far side used to be called
/// open, falling back to a mesh torn by 4.9e-3 mm. It closes, and the mesh holds together
/// within the weld tolerance.
#[test]
fn a_finely_sampled_far_side_closes() {
    let mut d = fig10d();
    d.sampling.spacing = 0.1;
    let m = build(&d, 0.0).unwrap();
    assert!(m.creases.iter().all(|c| c.closed), "far sides closed");
    assert!(
        m.tear_mm <= curvefold_engine::region::WELD,
        "tear {}",
        m.tear_mm
    );
    let mt = evaluate(&d, &m);
    assert!(mt.plane_deviation_max_mm < 1e-6, "{mt:?}");
    assert!(mt.isometry_max_mm < 1e-9, "{mt:?}");
}

/// Near the flat sheet the far side's two-cone solves are conditioned like 1/(κh·θ) (κh the
/// crease's turn per edge, θ the fold angle): a folded crease edge that is not the near
/// face's image of the flat one (the difference of two points of a hundred millimetres)
/// held Gauss–Newton above its acceptance there, and fig10d sampled at 1.25 mm stopped
/// unfolding at T = −0.9981. Each crease edge is now its face's image: the design closes
/// exactly up to T = −0.999, and its range reaches the flat sheet.
#[test]
fn a_finely_sampled_design_closes_near_the_flat_sheet() {
    let mut d = fig10d();
    d.sampling.spacing = 1.25;
    for t in [-0.99, -0.999] {
        let m = curvefold_engine::motion::check(&d, t)
            .unwrap_or_else(|l| panic!("T = {t}: {}", l.describe()));
        let mt = evaluate(&d, &m);
        assert!(
            mt.plane_deviation_max_mm < 1e-7 && mt.tear_mm < 1e-7,
            "T = {t}: {mt:?}"
        );
        assert!(
            m.diagnostics
                .iter()
                .filter(|g| g.code == "far_side_closed")
                .count()
                == 2,
            "T = {t}: {:?}",
            m.diagnostics
        );
    }
    let r = curvefold_engine::motion::foldable_range(&d, curvefold_engine::motion::RANGE_TOL);
    assert!(r.unfolds_to_flat(), "{r:?}");
}

/// fig10d with R1's control point `cp` moved to x = `x` mm.
fn fig10d_with_r1_point_at(cp: usize, x: f64) -> Design {
    let mut d = fig10d();
    let r1 = d.creases.iter().position(|c| c.id == "R1").unwrap();
    d.creases[r1].control_points[cp][0] = x;
    d
}

/// A two-cone miss on an additional crease's far side is named by that crease: fig10d with
/// R1's point 4 dragged to x = 105 mm misses at R1's vertex near (122.3, 165.8) mm, without
/// R1 crossing the primary; such misses used to be reported as the primary's.
#[test]
fn a_far_side_miss_names_its_crease() {
    let d = fig10d_with_r1_point_at(4, 105.0);
    let limit = curvefold_engine::motion::check(&d, 0.0).expect_err("premise: not valid");
    assert_eq!(limit.reason, "no_folded_form", "{limit:?}");
    assert_eq!(limit.crease, "R1", "{limit:?}");
    // (The place the build recorded is none of the primary crease's vertices.)
    let m = build(&d, 0.0).unwrap();
    let p = m.closure_miss_at.unwrap();
    assert!(
        m.primary.points_2d.iter().all(|q| (*q - p).length() > 1.0),
        "premise: the miss is not at a primary vertex"
    );
}

/// An additional crease drawn across the primary says so in place of the failure that
/// follows: fig10d with R1's point 3 at x = 80 mm crosses P, and the two-cone miss was
/// reported as "crease R1 has no folded form near (114.6, 150.2) mm".
#[test]
fn a_crease_across_the_primary_is_named_as_crossing_it() {
    let d = fig10d_with_r1_point_at(3, 80.0);
    let r1 = d.creases.iter().position(|c| c.id == "R1").unwrap();
    let limit = curvefold_engine::motion::check(&d, 0.0).expect_err("premise: not valid");
    assert_eq!(
        (limit.crease.as_str(), limit.reason.as_str()),
        ("R1", "crease_crossing: P"),
        "{limit:?}"
    );
    let text = limit.describe();
    assert!(
        text.starts_with("crease R1 crosses crease P near (") && text.contains("one side of P"),
        "{text}"
    );
    // The place is on both: on P's polyline and on R1's curve.
    let m = build(&d, 0.0).unwrap();
    let [x, y] = limit.at.unwrap();
    let at = curvefold_engine::DVec2::new(x, y);
    let to_segment = |a: curvefold_engine::DVec2, b: curvefold_engine::DVec2| {
        let u = ((at - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
        (a + u * (b - a) - at).length()
    };
    let off_p = m
        .primary
        .points_2d
        .windows(2)
        .map(|w| to_segment(w[0], w[1]));
    assert!(off_p.fold(f64::INFINITY, f64::min) < 1e-9);
    let curve = curvefold_engine::bspline::BSpline::new(
        d.creases[r1]
            .control_points
            .map(|p| curvefold_engine::DVec2::new(p[0], p[1])),
    );
    let off_r1 = (0..=30_000)
        .map(|i| (curve.point(i as f64 * 1e-4) - at).length())
        .fold(f64::INFINITY, f64::min);
    assert!(off_r1 < 0.01, "{off_r1}");
    // Designs whose creases do not cross keep their own reasons.
    let fig10e: Design =
        serde_json::from_str(include_str!("../../../examples/fig10e.json")).unwrap();
    let fig10e = curvefold_engine::motion::check(&fig10e, 0.0).unwrap_err();
    assert_eq!(fig10e.reason, "open_far_side", "{fig10e:?}");
}

/// Every vertex of a model is a face's: a sheet corner no face reaches (fig12's hole beyond
/// L2) used to stay in the model, and in FOLD and OBJ, at a made-up folded position.
#[test]
fn every_vertex_belongs_to_a_face() {
    let dir = format!("{}/../../examples", env!("CARGO_MANIFEST_DIR"));
    let mut checked = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let d: Design = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        for t in [0.0, -0.5] {
            let Ok(m) = build(&d, t) else { continue };
            let mut used = vec![false; m.vertices_2d.len()];
            for f in &m.faces {
                for &v in &f.vertices {
                    used[v as usize] = true;
                }
            }
            let unused: Vec<usize> = (0..used.len()).filter(|&v| !used[v]).collect();
            assert!(
                unused.is_empty(),
                "{} at T = {t}: {unused:?}",
                path.display()
            );
            assert!(
                m.edges
                    .iter()
                    .all(|e| e.v.iter().all(|&v| (v as usize) < used.len()))
            );
            checked += 1;
        }
    }
    assert!(checked >= 20, "{checked}");
}

/// A crease or a trim whose curve leaves the sheet and comes back (three pieces on the
/// sheet) is refused, naming the pieces: only the longest piece used to be folded or cut,
/// and the others were dropped without a word (a trim along the top edge cut only its
/// middle bump; a crease folded one of its two pieces).
#[test]
fn a_curve_that_crosses_the_sheet_more_than_once_is_refused() {
    let wave = [
        [-5.0, 185.0],
        [30.0, 225.0],
        [70.0, 165.0],
        [130.0, 225.0],
        [170.0, 165.0],
        [205.0, 185.0],
    ];
    let mut d = fig10d();
    d.trims.push(curvefold_engine::design::Trim {
        control_points: wave,
    });
    let e = build(&d, 0.0).unwrap_err().to_string();
    assert!(
        e.contains("trims[0]") && e.contains("crosses the sheet 3 times") && !e.contains('\n'),
        "{e}"
    );
    let mut d = fig10d();
    d.creases[1].control_points = [
        [150.0, -5.0],
        [240.0, 40.0],
        [150.0, 70.0],
        [150.0, 130.0],
        [240.0, 160.0],
        [150.0, 205.0],
    ];
    let e = build(&d, 0.0).unwrap_err().to_string();
    assert!(
        e.contains("R1") && e.contains("crosses the sheet") && !e.contains('\n'),
        "{e}"
    );
}

/// `d` scaled by `f`: every length times f, every curvature and torsion divided by it.
fn scaled(d: &Design, f: f64) -> Design {
    let mut s = d.clone();
    s.sheet.width *= f;
    s.sheet.height *= f;
    s.primary.length *= f;
    s.primary.start = s.primary.start.map(|x| x * f);
    for cp in &mut s.primary.control_points {
        cp.k /= f;
        cp.k2d /= f;
        cp.tau /= f;
    }
    for c in &mut s.creases {
        c.control_points = c.control_points.map(|p| p.map(|x| x * f));
    }
    for t in &mut s.trims {
        t.control_points = t.control_points.map(|p| p.map(|x| x * f));
    }
    s.sampling.spacing *= f;
    s.sampling.smoothing *= f;
    s
}

/// The same design at another size folds to the same shape at that size (the far sides'
/// solve weighed slides in absolute millimetres: fig10d five times larger folded up to
/// 15.9 mm (scaled back) from fig10d, eight times larger tore).
#[test]
fn a_design_scaled_up_or_down_folds_to_the_same_shape_scaled() {
    let d = fig10d();
    let m = build(&d, 0.0).unwrap();
    for f in [0.25, 5.0, 8.0] {
        let s = scaled(&d, f);
        let ms = build(&s, 0.0).unwrap();
        assert_eq!(ms.vertices_3d.len(), m.vertices_3d.len(), "×{f}");
        let worst = (m.vertices_3d.iter().zip(&ms.vertices_3d))
            .map(|(a, b)| (*a - *b / f).length())
            .fold(0.0_f64, f64::max);
        assert!(worst < 1e-6, "×{f}: {worst} mm apart, scaled back");
        assert_eq!(ms.tear_mm, 0.0, "×{f}");
        assert!(curvefold_engine::motion::validate(&ms, 0.0).is_ok(), "×{f}");
    }
}

/// The default design (File ▸ New) is valid with room to edit: heading along the top edge,
/// its cone's apex lay on the sheet's left edge, and k = 0.004 at control point 0 made its
/// rulings cross there (317 mm²).
#[test]
fn the_default_design_is_valid_and_survives_a_small_edit() {
    let d = Design::default();
    let m = build(&d, 0.0).unwrap();
    assert!(curvefold_engine::motion::validate(&m, 0.0).is_ok());
    let mut e = d.clone();
    e.primary.control_points[0].k = 0.004;
    e.primary.normalize();
    let m = build(&e, 0.0).unwrap();
    assert!(
        curvefold_engine::motion::validate(&m, 0.0).is_ok(),
        "{:?}",
        curvefold_engine::motion::validate(&m, 0.0)
    );
}

/// A crease that few rulings reach, drawn across fig10d's top right corner (a GUI session's
/// R2): its model is valid, but the far ruling at its first vertex runs nearly along it and
/// the sliver face beyond folds by 84° at that ruling, which the crease pattern draws as a
/// ruling (and FOLD as `F`). A note says where; fig10d's own rulings bend by at most 7.6°.
#[test]
fn a_ruling_folded_like_a_crease_is_reported() {
    let mut d = fig10d();
    assert!(
        (build(&d, 0.0).unwrap().diagnostics.iter()).all(|x| x.code != "ruling_folded"),
        "fig10d's rulings only bend"
    );
    d.creases.push(AdditionalCrease {
        id: "R2".into(),
        side: Side::Right,
        control_points: [
            [168.42, -18.0],
            [172.16, 5.23],
            [166.62, 28.47],
            [176.75, 55.56],
            [199.16, 76.76],
            [209.31, 88.89],
        ],
    });
    let m = build(&d, 0.0).unwrap();
    let r2 = m.crease_ids.iter().position(|id| id == "R2").unwrap() as u16;
    let worst = (m.edges.iter())
        .filter(|e| matches!(e.kind, curvefold_engine::model::EdgeKind::Ruling(_)))
        .filter(|e| e.crease == r2)
        .map(|e| e.fold_angle.abs().to_degrees())
        .fold(0.0, f64::max);
    assert!(worst > 45.0, "test premise: a ruling folded by {worst}°");
    let notes: Vec<_> = (m.diagnostics.iter())
        .filter(|x| x.code == "ruling_folded")
        .collect();
    assert_eq!(notes.len(), 1, "{notes:?}");
    assert!(
        notes[0]
            .message
            .starts_with("crease R2: a ruling of its far side near (")
            && notes[0]
                .message
                .contains(&format!("is folded by {worst:.1}°")),
        "{}",
        notes[0].message
    );
    assert!(
        curvefold_engine::motion::validate(&m, 0.0).is_ok(),
        "otherwise a valid model"
    );
    // Not where the folded form is not whole: fig10e's mirrored strip bends a ruling beside
    // it by 86°, and that is reported as a strip with no folded form.
    let fig10e: Design =
        serde_json::from_str(include_str!("../../../examples/fig10e.json")).unwrap();
    let m = build(&fig10e, 0.0).unwrap();
    let most = (m.edges.iter())
        .filter(|e| matches!(e.kind, curvefold_engine::model::EdgeKind::Ruling(_)))
        .map(|e| e.fold_angle.abs().to_degrees())
        .fold(0.0, f64::max);
    assert!(
        most > 45.0 && m.creases.iter().any(|c| !c.far_mirrored.is_empty()),
        "test premise"
    );
    assert!(m.diagnostics.iter().all(|x| x.code != "ruling_folded"));
}
