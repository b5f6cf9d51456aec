//! RESTRICT and OPTIMIZE on the paper's Fig. 10 (d) with its two additional creases.

use curvefold_engine::adjust::{
    self, CostKind, Method, Options, cost, costs, optimize, optimize_with, restrict_move,
};
use curvefold_engine::metrics::evaluate;
use curvefold_engine::{Design, Side, build};

fn fig10d() -> Design {
    let text = include_str!("../../../examples/fig10d.json");
    serde_json::from_str(text).unwrap()
}

/// The paper's Fig. 12: two additional creases on the left, L2's rulings crossing.
fn fig12() -> Design {
    serde_json::from_str(include_str!(
        "../../../examples/fig12-two-creases-one-side.json"
    ))
    .unwrap()
}

/// fig10d with R1's control point 3 moved −20 mm in x (the original cycles at crossing
/// cost 0.154 from here).
fn perturbed() -> Design {
    let mut d = fig10d();
    let r1 = d.creases.iter().position(|c| c.id == "R1").unwrap();
    d.creases[r1].control_points[3][0] -= 20.0;
    d
}

#[test]
fn costs_are_reported_along_each_crease() {
    let d = fig10d();
    let m = build(&d, 0.0).unwrap();
    for k in 0..d.creases.len() {
        let c = costs(&m, k).unwrap();
        assert!(c.along.len() > 10);
        // The mean of |Δτ| over the crease's length: each vertex weighted by half its two
        // crease edges (a whole one at the ends), here from the arc lengths reported.
        let s: Vec<f64> = c.along.iter().map(|a| a[0]).collect();
        let n = s.len();
        let w = |i: usize| match i {
            0 => s[1] - s[0],
            i if i + 1 == n => s[n - 1] - s[n - 2],
            i => 0.5 * (s[i + 1] - s[i - 1]),
        };
        let total: f64 = (0..n).map(w).sum();
        let mean_dtau = (0..n).map(|i| w(i) * c.along[i][1]).sum::<f64>() / total;
        // (The weights are those of the crease as drawn, before the far side's closing
        // slides its vertices by ≤ 0.1 mm.)
        assert!(
            (mean_dtau - c.torsion).abs() < 1e-3 * c.torsion,
            "{mean_dtau} {}",
            c.torsion
        );
        assert!(c.torsion.is_finite() && c.angle.is_finite() && c.area >= 0.0);
        // Arc length increases along the crease.
        assert!(c.along.windows(2).all(|w| w[1][0] > w[0][0]));
    }
}

#[test]
fn restrict_refuses_a_move_that_raises_the_cost() {
    let d = fig10d();
    let r1 = d.creases.iter().position(|c| c.id == "R1").unwrap();
    let p = d.creases[r1].control_points[3];
    let to = [p[0] - 20.0, p[1]];
    let mut moved = d.clone();
    moved.creases[r1].control_points[3] = to;
    let (before, after) = (
        cost(&d, r1, CostKind::Torsion),
        cost(&moved, r1, CostKind::Torsion),
    );
    assert!(
        after > before,
        "test premise: the move raises the torsion cost ({before} → {after})"
    );
    let (out, ok) = restrict_move(&d, r1, 3, to, CostKind::Torsion).unwrap();
    assert!(!ok);
    assert_eq!(out, d);
    // Knowing the current cost gives the same answer with one build.
    let (out, ok) =
        curvefold_engine::adjust::restrict_move_from(&d, before, r1, 3, to, CostKind::Torsion)
            .unwrap();
    assert!(!ok);
    assert_eq!(out, d);
    // The reverse move lowers it and is applied.
    let back = d.creases[r1].control_points[3];
    let (out, ok) = restrict_move(&moved, r1, 3, back, CostKind::Torsion).unwrap();
    assert!(ok);
    assert_eq!(out, d);
}

#[test]
fn optimize_removes_the_crossings_of_the_perturbed_design() {
    let d = perturbed();
    let r1 = d.creases.iter().position(|c| c.id == "R1").unwrap();
    for method in [Method::Search, Method::Best] {
        let (out, report) = optimize(&d, r1, CostKind::Area, Options::new(method, 3000));
        let before = report.before.as_ref().unwrap().area;
        let after = report.after.as_ref().unwrap().area;
        assert!(before > 1000.0, "{method:?}: premise {before}");
        assert_eq!(
            after, 0.0,
            "{method:?}: {before} → {after} in {} evaluations",
            report.evaluations
        );
        // The result is an intact, exact model.
        let m = build(&out, 0.0).unwrap();
        let mt = evaluate(&out, &m);
        assert_eq!(mt.crossed_area_mm2, 0.0);
        assert_eq!(mt.tear_mm, 0.0);
        assert!(
            mt.flatness_max_mm < 1e-9 && mt.isometry_max_mm < 1e-9,
            "{mt:?}"
        );
        assert!(m.creases.iter().all(|c| c.closed));
    }
}

#[test]
fn two_creases_on_one_side_build_exactly_and_optimise() {
    let d = fig12();
    let l2 = d.creases.iter().position(|c| c.id == "L2").unwrap();
    assert_eq!(
        d.creases
            .iter()
            .filter(|c| c.side == d.creases[l2].side)
            .count(),
        2
    );
    let m = build(&d, 0.0).unwrap();
    let mt = evaluate(&d, &m);
    assert!(
        mt.flatness_max_mm < 1e-9 && mt.isometry_max_mm < 1e-9,
        "{mt:?}"
    );
    // L2's vertices come from L1's far rulings, which come from L1's vertices on the
    // primary's rulings: eq. 3.13 compares L2's torsion with the primary's where each chain
    // starts, as L1's.
    let l1 = m.creases.iter().find(|c| c.id == "L1").unwrap();
    let c2 = m.creases.iter().find(|c| c.id == "L2").unwrap();
    for (t, o) in c2.tau_primary.iter().zip(&c2.origin_s) {
        let j = m.primary.s.iter().position(|s| s == o).unwrap();
        assert_eq!(*t, m.primary.samples[j].tau);
        let i = l1.origin_s.iter().position(|s| s == o).unwrap();
        assert_eq!(*t, l1.tau_primary[i]);
    }
    assert!(
        c2.tau_primary.iter().zip(&c2.origin_s).any(|(t, o)| {
            let i = l1.origin_s.iter().position(|s| s == o).unwrap();
            (t - l1.tau[i]).abs() > 1e-6
        }),
        "premise: L1's own torsion differs from the primary's"
    );
    let before = costs(&m, l2).unwrap().area;
    assert!(before > 0.0, "premise: L2's far rulings cross as drawn");
    let (out, report) = optimize(&d, l2, CostKind::Area, Options::new(Method::Best, 3000));
    assert_eq!(report.after.unwrap().area, 0.0);
    let m = build(&out, 0.0).unwrap();
    let mt = evaluate(&out, &m);
    assert_eq!(mt.crossed_area_mm2, 0.0);
    assert_eq!(mt.tear_mm, 0.0);
    assert!(m.creases.iter().all(|c| c.closed), "every far side closed");
    assert!(
        mt.flatness_max_mm < 1e-9 && mt.isometry_max_mm < 1e-9,
        "{mt:?}"
    );
}

#[test]
fn crossings_are_located_vertex_by_vertex() {
    let d = perturbed();
    let m = build(&d, 0.0).unwrap();
    let r1 = d.creases.iter().position(|c| c.id == "R1").unwrap();
    let data = m.creases.iter().find(|c| c.id == "R1").unwrap();
    assert_eq!(data.crossing.len(), data.points_2d.len());
    let area = costs(&m, r1).unwrap().area;
    assert!(
        area > 0.0 && data.crossing.iter().any(|&x| x),
        "R1 crosses once perturbed"
    );
    let (out, _) = optimize(&d, r1, CostKind::Area, Options::new(Method::Best, 3000));
    let m = build(&out, 0.0).unwrap();
    let data = m.creases.iter().find(|c| c.id == "R1").unwrap();
    assert!(
        data.crossing.iter().all(|&x| !x),
        "no crossing vertex once the area is 0"
    );
    assert!(
        m.primary
            .crossing
            .iter()
            .all(|side| side.iter().all(|&x| !x))
    );
}

/// Fig. 10 (e) as the original's files give it: both creases end in far strips that close
/// only as mirror images (L1 also crosses). OPTIMIZE on the crossed area (which counts a
/// far side that cannot be closed as a penalty) clears R1 and then L1; the result is an
/// intact, exact model (the example `fig10e-optimized`).
#[test]
fn optimize_clears_fig10e() {
    let mut d: Design =
        serde_json::from_str(include_str!("../../../examples/fig10e.json")).unwrap();
    let m = build(&d, 0.0).unwrap();
    assert!(
        m.creases.iter().all(|c| !c.closed),
        "premise: neither closes"
    );
    for id in ["R1", "L1"] {
        let k = d.creases.iter().position(|c| c.id == id).unwrap();
        let (out, report) = optimize(&d, k, CostKind::Area, Options::new(Method::Best, 3000));
        assert_eq!(report.after.as_ref().unwrap().area, 0.0, "{id}: {report:?}");
        d = out;
    }
    let m = build(&d, 0.0).unwrap();
    let mt = evaluate(&d, &m);
    assert!(m.creases.iter().all(|c| c.closed), "{:?}", m.diagnostics);
    assert_eq!(mt.crossed_area_mm2, 0.0);
    assert_eq!(mt.tear_mm, 0.0);
    assert!(
        mt.flatness_max_mm < 1e-9 && mt.isometry_max_mm < 1e-9,
        "{mt:?}"
    );
    // The example was made by the same two runs of `curvefold optimize`; it stays within
    // 1 mm of this result (the same on any machine whose libm agrees).
    let example: Design =
        serde_json::from_str(include_str!("../../../examples/fig10e-optimized.json")).unwrap();
    for (a, b) in d.creases.iter().zip(&example.creases) {
        for (p, q) in a.control_points.iter().zip(&b.control_points) {
            assert!(
                (p[0] - q[0]).hypot(p[1] - q[1]) < 1.0,
                "{}: {p:?} vs {q:?}",
                a.id
            );
        }
    }
}

/// fig10d with R1 where OPTIMIZE (area) put it in an earlier version: no crossed area, but
/// the folded sheet passes through itself (at (200.0, 54.6) mm), which that version's costs
/// did not see.
fn passes_through() -> Design {
    let mut d = fig10d();
    let r1 = d.creases.iter().position(|c| c.id == "R1").unwrap();
    d.creases[r1].control_points = [
        [106.153337, -6.645766],
        [142.53402, 6.47256],
        [156.259426, 57.069233],
        [147.409092, 119.062085],
        [140.904226, 190.225447],
        [129.738726, 200.0],
    ];
    d
}

/// The self-intersection test of one side's faces (what the foldable range's check of a
/// move runs: the other side is the start's) finds what the whole sweep finds where the
/// piercing involves that side: between them, the two sides cover every pair of faces.
#[test]
fn the_piercing_of_a_side_is_the_sweeps() {
    use curvefold_engine::collide::{first_piercing, piercing_on_side};
    let fig11a: Design = serde_json::from_str(include_str!(
        "../../../examples/fig11a-constant-alpha-zero-torsion.json"
    ))
    .unwrap();
    let r1 = passes_through()
        .creases
        .iter()
        .position(|c| c.id == "R1")
        .unwrap();
    for (name, d, t) in [
        ("fig10d", fig10d(), 0.0),
        ("R1 through the sheet", passes_through(), 0.0),
        ("fig11a rolled past its range", fig11a, 0.8),
    ] {
        let m = build(&d, t).unwrap();
        let whole = first_piercing(&m).is_some();
        let sides = [Side::Left, Side::Right].map(|s| piercing_on_side(&m, s).is_some());
        assert_eq!(whole, sides[0] || sides[1], "{name}: {whole} vs {sides:?}");
        if name != "fig10d" {
            assert!(whole, "premise: {name} passes through itself");
        }
    }
    let m = build(&passes_through(), 0.0).unwrap();
    let side = passes_through().creases[r1].side;
    assert!(piercing_on_side(&m, side).is_some(), "R1's side");
}

#[test]
fn a_sheet_that_passes_through_itself_costs_the_penalty_and_restrict_will_not_go_back() {
    use curvefold_engine::adjust::THROUGH_PENALTY;
    use curvefold_engine::collide::first_piercing;
    let d = passes_through();
    let r1 = d.creases.iter().position(|c| c.id == "R1").unwrap();
    let m = build(&d, 0.0).unwrap();
    assert!(first_piercing(&m).is_some());
    let area = costs(&m, r1).unwrap().area;
    assert_eq!(area, 0.0, "no crossing: only the piercing is wrong");
    assert_eq!(cost(&d, r1, CostKind::Area), area + THROUGH_PENALTY);
    // Moving control point 3 by 1 mm in x clears it (the area stays 0): RESTRICT takes it.
    let p = d.creases[r1].control_points[3];
    let (cleared, ok) = restrict_move(&d, r1, 3, [p[0] + 1.0, p[1]], CostKind::Area).unwrap();
    assert!(ok);
    assert!(first_piercing(&build(&cleared, 0.0).unwrap()).is_none());
    assert_eq!(cost(&cleared, r1, CostKind::Area), 0.0);
    // The way back costs nothing in crossed area but passes through: refused.
    let (kept, ok) = restrict_move(&cleared, r1, 3, p, CostKind::Area).unwrap();
    assert!(!ok);
    assert_eq!(kept, cleared);
}

#[test]
fn optimize_clears_a_sheet_that_passes_through_itself() {
    let d = passes_through();
    let r1 = d.creases.iter().position(|c| c.id == "R1").unwrap();
    let mut shown = Vec::new();
    let (out, report) = optimize_with(
        &d,
        r1,
        CostKind::Area,
        Options::new(Method::Best, 2000),
        &mut |e, c| {
            shown.push((e, c));
            true
        },
    );
    assert_eq!(report.passes_through, [true, false], "{report:?}");
    // The progress shows the chosen cost (mm² here), never the penalty that steers the
    // second search (first (0, ∞): nothing evaluated yet).
    assert!(shown.len() > 2, "{shown:?}");
    assert_eq!(shown[0], (0, f64::INFINITY));
    assert!(
        shown[1..]
            .iter()
            .all(|&(_, c)| c < 0.1 * adjust::THROUGH_PENALTY),
        "{shown:?}"
    );
    let m = build(&out, 0.0).unwrap();
    assert!(curvefold_engine::collide::first_piercing(&m).is_none());
    assert_eq!(costs(&m, r1).unwrap().area, 0.0);
    assert!(report.evaluations > 1);
}

/// OPTIMIZE with the torsion or the angle cost lowers it without adding crossings, mirrored
/// strips or tears to a valid design: it used to end L1's torsion search at 11 813 mm² of
/// crossings, and R1's with a 10 mm tear.
#[test]
fn optimize_for_torsion_or_angle_keeps_a_valid_design_valid() {
    let d = fig10d();
    for (k, kind) in [
        (0, CostKind::Torsion),
        (0, CostKind::Angle),
        (1, CostKind::Torsion),
    ] {
        let (out, r) = optimize(&d, k, kind, Options::new(Method::Search, 4000));
        let (before, after) = (r.before.unwrap(), r.after.unwrap());
        assert!(
            after.get(kind) < 0.9 * before.get(kind),
            "{kind:?}: {before:?} → {after:?}"
        );
        let m = build(&out, 0.0).unwrap();
        assert_eq!(m.crossed_area(), 0.0, "crease {k} {kind:?}");
        assert_eq!(m.tear_mm, 0.0, "crease {k} {kind:?}");
        assert!(
            m.creases
                .iter()
                .all(|c| c.closed && c.far_mirrored.is_empty())
        );
        assert!(!r.passes_through[1], "crease {k} {kind:?}");
        // Exact: every vertex within 1e-9 mm of its faces' planes (the paper's Table 2
        // measure reads 1.4e-7 mm on L1's torsion result, from a sliver face whose two
        // vertices 0.01 mm apart make its three-point plane ill-conditioned).
        let mt = evaluate(&out, &m);
        assert!(
            mt.plane_deviation_max_mm < 1e-9,
            "crease {k} {kind:?}: {mt:?}"
        );
    }
}

/// OPTIMIZE keeps the foldable range unless told not to: lowering L1's torsion cost on
/// fig10d left a design that no longer unfolds to the flat sheet (its rulings crossed at
/// T = −0.002).
#[test]
fn optimize_keeps_the_foldable_range_unless_told_not_to() {
    use curvefold_engine::motion::foldable_range;
    let d = fig10d();
    let range = |d: &Design| {
        let (lo, hi) = foldable_range(d, 1e-5).rounded(adjust::RANGE_DECIMALS);
        [lo, hi]
    };
    let start = range(&d);
    assert_eq!(start[0], -1.0, "premise: fig10d unfolds to the flat sheet");
    let (out, r) = optimize(&d, 0, CostKind::Torsion, Options::new(Method::Search, 4000));
    let kept = r.range.clone().expect("a range to keep");
    assert_eq!(kept.before, start);
    let now = range(&out);
    assert_eq!(kept.after, now);
    assert!(
        now[0] <= start[0] && now[1] >= start[1],
        "{start:?} → {now:?}"
    );
    let (b, a) = (r.before.unwrap().torsion, r.after.unwrap().torsion);
    assert!(a < 0.75 * b, "torsion {b} → {a}");
    assert!(r.moves > 0 && kept.builds > 0);
    // Told not to: what the search finds alone, which here costs the unfolding.
    let loose = Options {
        keep_range: false,
        ..Options::new(Method::Search, 4000)
    };
    let (out, r) = optimize(&d, 0, CostKind::Torsion, loose);
    assert!(r.range.is_none());
    let now = range(&out);
    assert!(
        now[0] > -1.0,
        "premise: the loose search loses the unfolding: {now:?}"
    );
}

/// The better optimiser is never worse than the paper's search for the torsion and angle
/// costs (it runs that search first, then a pattern search from the start, and keeps the
/// better), whatever the budget, and better where the pattern search ends in a lower
/// minimum: fig10d's R1 torsion cost, 0.000379 against 0.000482 1/mm (the range kept by
/// both). (Where a search stops among the many local minima moves with the last digits of
/// the geometry: L1's angle cost was the better one's, 65.53° against 65.81°, until the costs
/// became means over the crease's length; both now end at 64.59°.) It used to run the
/// pattern search first and end R1's angle cost at 28.2° where the paper's search reached
/// 3.6°.
#[test]
fn best_is_never_worse_than_the_papers_search() {
    let d = fig10d();
    for (k, kind, budget) in [
        (0, CostKind::Torsion, 4000),
        (0, CostKind::Angle, 4000),
        (1, CostKind::Angle, 300),
        (1, CostKind::Torsion, 4000),
    ] {
        let (_, s) = optimize(&d, k, kind, Options::new(Method::Search, budget));
        let (out, b) = optimize(&d, k, kind, Options::new(Method::Best, budget));
        let (s, b_after) = (s.after.unwrap().get(kind), b.after.unwrap().get(kind));
        assert!(
            b_after <= s,
            "crease {k} {kind:?}: best {b_after} > search {s}"
        );
        if (k, kind) == (1, CostKind::Torsion) {
            assert!(b_after < 0.9 * s, "crease {k}: best {b_after}, search {s}");
        }
        let kept = b.range.expect("a range kept");
        assert!(kept.after[0] <= kept.before[0] && kept.after[1] >= kept.before[1]);
        assert_eq!(build(&out, 0.0).unwrap().crossed_area(), 0.0);
    }
}

/// A RESTRICT drag can keep the foldable range of its start: on fig10d, moving R1's last
/// control point 0.5 mm along +x lowers the torsion cost and crosses nothing at T = 0, but
/// the design then unfolds only to T = −0.078 (many such moves of 0.5–2 mm of R1's points
/// do). With a [`RangeKeeper`] the move is refused; a move that keeps the range is taken.
#[test]
fn restrict_can_keep_the_foldable_range() {
    use curvefold_engine::Rebuilder;
    use curvefold_engine::adjust::{RangeKeeper, cost_with, restrict_move_keeping};
    use curvefold_engine::motion::foldable_range;
    let d = fig10d();
    let k = d.creases.iter().position(|c| c.id == "R1").unwrap();
    let keeper = RangeKeeper::new(&d).expect("fig10d folds");
    assert_eq!(keeper.range(), [-1.0, 0.0047]);
    let mut rb = Rebuilder::new();
    let kind = CostKind::Torsion;
    let before = cost_with(&mut rb, &d, k, kind, f64::INFINITY);
    let p = d.creases[k].control_points[5];
    let to = [p[0] + 0.5, p[1]];
    let (moved, loose, cost) =
        restrict_move_keeping(&mut rb, &d, before, (k, 5, to), kind, None).unwrap();
    assert!(loose && cost <= before, "premise: the move lowers the cost");
    let lo = foldable_range(&moved, 1e-5).rounded(4).0;
    assert!(lo > -1.0, "premise: the move costs the unfolding ({lo})");
    let (same, kept, c) =
        restrict_move_keeping(&mut rb, &d, before, (k, 5, to), kind, Some(&keeper)).unwrap();
    assert!(!kept && same == d && c == before);
    // Small moves that lower the cost and keep the range are taken.
    let mut taken = 0;
    for step in [0.05, 0.1, 0.2] {
        for dx in [-step, step] {
            for dy in [-step, step] {
                let to = [p[0] + dx, p[1] + dy];
                let (m, ok, _) =
                    restrict_move_keeping(&mut rb, &d, before, (k, 5, to), kind, Some(&keeper))
                        .unwrap();
                if ok {
                    let r = foldable_range(&m, 1e-5).rounded(4);
                    assert!(r.0 <= -1.0 && r.1 >= 0.0047, "{to:?}: {r:?}");
                    taken += 1;
                }
            }
        }
    }
    assert!(taken > 0, "no small move taken");
}

/// The guard covers the crease's whole side: on fig12 (L1 and L2 on one side) OPTIMIZE of
/// L1's torsion used to leave L2 crossing over 1 240 mm², open and torn by 55 mm.
#[test]
fn optimize_for_torsion_does_not_break_a_later_crease_on_its_side() {
    let d = fig12();
    let start = build(&d, 0.0).unwrap();
    let l1 = d.creases.iter().position(|c| c.id == "L1").unwrap();
    for kind in [CostKind::Torsion, CostKind::Angle] {
        let (out, r) = optimize(&d, l1, kind, Options::new(Method::Search, 2000));
        let m = build(&out, 0.0).unwrap();
        assert!(
            m.crossed_area() <= start.crossed_area() + 1e-9,
            "{kind:?}: {}",
            m.crossed_area()
        );
        assert!(
            m.tear_mm <= start.tear_mm + 1e-9,
            "{kind:?}: tear {}",
            m.tear_mm
        );
        assert!(m.creases.iter().all(|c| c.closed), "{kind:?}");
        let (b, a) = (r.before.unwrap().get(kind), r.after.unwrap().get(kind));
        assert!(a <= b, "{kind:?}: {b} → {a}");
        // The moves reported are those to the design returned: none if it is the start.
        assert_eq!(r.moves == 0, out == d, "{kind:?}: {} moves", r.moves);
    }
}

/// The evaluation budget is a maximum: a round of trials is cut short to what is left (10
/// used to give 27 evaluations, 4000 gave 4033).
#[test]
fn optimize_keeps_to_its_evaluation_budget() {
    let d = perturbed();
    let r1 = d.creases.iter().position(|c| c.id == "R1").unwrap();
    for method in [Method::Search, Method::Best] {
        for budget in [1, 10, 50] {
            let (_, r) = optimize(&d, r1, CostKind::Area, Options::new(method, budget));
            assert!(
                r.evaluations <= budget,
                "{method:?} {budget}: {}",
                r.evaluations
            );
            assert!(
                r.evaluations >= budget.min(10),
                "{method:?} {budget}: {}",
                r.evaluations
            );
        }
    }
}

/// OPTIMIZE steers the area cost by an upper bound of the crossed area, which can fall while
/// the exact area rises; it returns the design on its way with the least exact crossed area
/// (the pattern search cut short at 40 evaluations used to end at 1 843 mm² of the start's
/// 6 098, with a design of 19 mm² on its way), and never one that is worse than the start on
/// the figures it reports: the crossed area, a far side left open, a folded sheet that
/// passes through itself. Best, which runs the paper's search first, is never worse than it
/// at the same budget.
#[test]
fn optimize_for_area_returns_the_least_crossed_area_on_its_way() {
    let d = perturbed();
    let r1 = d.creases.iter().position(|c| c.id == "R1").unwrap();
    let score = |area: f64, open: bool, through: bool| {
        area + if open { 1e4 } else { 0.0 } + if through { 1e4 } else { 0.0 }
    };
    let mut paper = Vec::new();
    for method in [Method::Search, Method::Best] {
        for (i, budget) in [5, 20, 40, 60, 400].into_iter().enumerate() {
            let (out, r) = optimize(&d, r1, CostKind::Area, Options::new(method, budget));
            let (before, after) = (r.before.unwrap().area, r.after.unwrap().area);
            let (b, a) = (
                score(before, r.open[0], r.passes_through[0]),
                score(after, r.open[1], r.passes_through[1]),
            );
            assert!(a <= b, "{method:?} {budget}: {b} → {a}");
            // The report is of the design returned.
            let m = build(&out, 0.0).unwrap();
            assert_eq!(costs(&m, r1).unwrap().area, after);
            assert_eq!(
                r.open[1],
                m.creases.iter().any(|c| c.id == "R1" && !c.closed)
            );
            assert_eq!(
                r.moves == 0,
                out == d,
                "{method:?} {budget}: {} moves",
                r.moves
            );
            match method {
                Method::Search => paper.push(a),
                Method::Best => assert!(a <= paper[i], "{budget}: {a} against {}", paper[i]),
            }
            if budget >= 400 {
                assert_eq!(after, 0.0, "{method:?} {budget}: {before} → {after}");
            }
        }
    }
}

#[test]
fn restrict_refuses_a_torsion_move_that_makes_the_rulings_cross() {
    // A GUI session: fig10d-bottom-cut with τ = 0.0012 at the first control point, L1's
    // point 3 dragged 12 mm with RESTRICT on the torsion cost. The cost falls, but the
    // rulings then cross over 826 mm² and the mesh tears.
    let mut d: Design =
        serde_json::from_str(include_str!("../../../examples/fig10d-bottom-cut.json")).unwrap();
    d.primary.control_points[0].tau = 0.0012;
    let k = d.creases.iter().position(|c| c.id == "L1").unwrap();
    let before = build(&d, 0.0).unwrap();
    assert_eq!(before.crossed_area(), 0.0, "premise: valid before");
    let to = [69.71, 98.17];
    let mut moved = d.clone();
    moved.creases[k].control_points[3] = to;
    assert!(
        cost(&moved, k, CostKind::Torsion) < cost(&d, k, CostKind::Torsion),
        "premise: the move lowers the torsion cost"
    );
    assert!(
        build(&moved, 0.0).unwrap().crossed_area() > 100.0,
        "premise: and crosses"
    );
    let (out, taken) = restrict_move(&d, k, 3, to, CostKind::Torsion).unwrap();
    assert!(!taken);
    assert_eq!(out, d);
    // A small move that keeps the design valid is still taken.
    let near = [59.6, 91.8];
    let (_, taken) = restrict_move(&d, k, 3, near, CostKind::Torsion).unwrap();
    let mut small = d.clone();
    small.creases[k].control_points[3] = near;
    let valid = build(&small, 0.0).unwrap().crossed_area() == 0.0;
    assert_eq!(
        taken,
        valid && cost(&small, k, CostKind::Torsion) <= cost(&d, k, CostKind::Torsion)
    );
}

/// A RESTRICT step on the torsion cost decides from the moved crease's torsion before its
/// far side is solved where that already puts the cost above the bound: the same decisions
/// as the whole cost (`cost`) takes, and a refusal's figure is the moved crease's torsion
/// cost in its model, to the bit.
#[test]
fn restrict_on_torsion_decides_as_the_whole_cost_does() {
    let d = fig10d();
    let mut rb = curvefold_engine::Rebuilder::new();
    // (The stage and both sides of the design kept, as in a drag.)
    rb.build(&d, 0.0).unwrap();
    let (mut refused_early, mut taken) = (0, 0);
    for (k, cp) in [(0usize, 2usize), (1, 2), (1, 4)] {
        let before = cost(&d, k, CostKind::Torsion);
        for (dx, dy) in [
            (0.5, 0.0),
            (-0.5, 0.0),
            (0.0, 0.7),
            (3.0, -2.0),
            (-4.0, 1.0),
        ] {
            let p = d.creases[k].control_points[cp];
            let to = [p[0] + dx, p[1] + dy];
            let computed = rb.counts().sides[0];
            let step =
                adjust::restrict_step(&mut rb, &d, before, (k, cp, to), CostKind::Torsion, None)
                    .unwrap();
            let mut moved = d.clone();
            moved.creases[k].control_points[cp] = to;
            let whole = cost(&moved, k, CostKind::Torsion);
            match step {
                Ok((_, after)) => {
                    assert_eq!(after, whole, "{k} {cp} {dx} {dy}");
                    assert!(after <= before);
                    taken += 1;
                }
                Err(adjust::Refusal::CostRises(after)) => {
                    assert!(whole > before, "{k} {cp} {dx} {dy}: {whole} ≤ {before}");
                    // Decided early (the torsion already above): the torsion cost of the
                    // moved crease in its model; else the whole cost, its penalties with it.
                    let m = build(&moved, 0.0).unwrap();
                    let c = m
                        .creases
                        .iter()
                        .find(|c| c.index as usize == k + 1)
                        .unwrap();
                    let torsion =
                        curvefold_engine::region::torsion_cost(&c.tau_primary, &c.tau, &c.weight);
                    if torsion > before {
                        assert_eq!(after, torsion, "{k} {cp} {dx} {dy}");
                        // Its side stopped before its far side: not made whole, not kept.
                        assert_eq!(rb.counts().sides[0], computed, "{k} {cp} {dx} {dy}");
                        refused_early += 1;
                    } else {
                        assert_eq!(after, whole, "{k} {cp} {dx} {dy}");
                    }
                }
                // (A move that lowers the cost but crosses rulings, say.)
                Err(adjust::Refusal::Guard) => assert!(whole <= before, "{k} {cp} {dx} {dy}"),
                Err(other) => panic!("{k} {cp} {dx} {dy}: {other:?}"),
            }
        }
    }
    assert!(
        refused_early > 3 && taken > 0,
        "{refused_early} refused, {taken} taken"
    );
}

/// Best is never worse than the paper's search for the torsion and angle costs, whatever
/// the budget: it runs the paper's search whole first. From the perturbed fig10d, whose
/// start passes through itself, Best with the pattern search inside the paper's first pass
/// left the second pass no budget and ended at 0.000664 1/mm passing through itself, where
/// the paper's search ended at 0.000343 1/mm (both with the costs then plain means over
/// the vertices).
#[test]
fn best_is_never_worse_than_the_paper_s_search() {
    let d = perturbed();
    let r1 = d.creases.iter().position(|c| c.id == "R1").unwrap();
    let fig12 = fig12();
    for (design, k, kind, budget) in [
        (&d, r1, CostKind::Torsion, 4000),
        (&d, r1, CostKind::Torsion, 600),
        (&fig12, 0, CostKind::Torsion, 4000),
    ] {
        let run = |method| optimize(design, k, kind, Options::new(method, budget)).1;
        let (paper, best) = (run(Method::Search), run(Method::Best));
        let (p, b) = (paper.after.unwrap(), best.after.unwrap());
        assert!(
            b.get(kind) <= p.get(kind) + 1e-12 && best.passes_through[1] <= paper.passes_through[1],
            "k {k} {kind:?} at {budget}: best {} (through {}) against the paper's {} (through {})",
            b.get(kind),
            best.passes_through[1],
            p.get(kind),
            paper.passes_through[1]
        );
        assert!(best.evaluations <= budget);
    }
}

/// The torsion and angle costs are lowered without crossings on the crease's own strip,
/// also where another crease of its side crosses: on fig12 (L2 crossing over 32 mm²) L1's
/// angle cost was lowered by moving those crossings into L1's strip (31.9 mm², the side's
/// total a little lower than at the start).
#[test]
fn optimize_adds_no_crossing_to_its_own_strip_where_the_side_already_crosses() {
    let d = fig12();
    let l1 = d.creases.iter().position(|c| c.id == "L1").unwrap();
    let start = build(&d, 0.0).unwrap();
    assert_eq!(costs(&start, l1).unwrap().area, 0.0);
    assert!(
        start
            .creases
            .iter()
            .any(|c| c.id == "L2" && c.crossing.contains(&true))
    );
    for kind in [CostKind::Angle, CostKind::Torsion] {
        let (out, r) = optimize(&d, l1, kind, Options::new(Method::Best, 4000));
        let after = r.after.unwrap();
        assert!(
            after.get(kind) < r.before.unwrap().get(kind),
            "{kind:?}: lowered"
        );
        let m = build(&out, 0.0).unwrap();
        assert_eq!(costs(&m, l1).unwrap().area, 0.0, "{kind:?}: L1 crosses");
    }
}

/// The costs are means over the crease's length, not over wherever its vertices happen to
/// be: the primary's denser sampling (`sampling.refine`) adds vertices to fig12's creases
/// where the primary bends most (R1: 24 → 39), and with the paper's plain mean over the
/// vertices R1's angle cost went from 44.0° to 56.5° and L1's from 74.3° to 81.6°.
#[test]
fn refined_sampling_leaves_the_costs_nearly_where_they_were() {
    let d = fig12();
    let mut refined = d.clone();
    refined.sampling.refine = true;
    let (m, mr) = (build(&d, 0.0).unwrap(), build(&refined, 0.0).unwrap());
    for id in ["L1", "R1"] {
        let k = d.creases.iter().position(|c| c.id == id).unwrap();
        let (c, cr) = (costs(&m, k).unwrap(), costs(&mr, k).unwrap());
        assert!(
            cr.along.len() > c.along.len() + 5,
            "test premise: refinement adds vertices to {id}"
        );
        for (kind, a, b) in [
            ("angle", c.angle, cr.angle),
            ("torsion", c.torsion, cr.torsion),
        ] {
            assert!((b - a).abs() < 0.05 * a, "{id} {kind}: {a} → {b}");
        }
    }
}

/// OPTIMIZE for the crossed area of a crease lowers its own strip's without raising that of
/// the side's other creases: with a crease drawn on fig10d between the primary and L1 (so
/// built first, and L1's rulings come through it), both crossed, the search lowered the new
/// crease's crossed area from 2 006 to 115 mm² by moving the crossings into L1's strip
/// (3 653 → 7 780 mm²).
#[test]
fn optimize_for_area_does_not_move_the_crossings_into_the_next_crease() {
    let d = fig10d_with_a_crease_before_l1();
    let (l2, l1) = (0, 1);
    let start = build(&d, 0.0).unwrap();
    let (own0, next0) = (
        costs(&start, l2).unwrap().area,
        costs(&start, l1).unwrap().area,
    );
    assert!(
        own0 > 1000.0 && next0 > 1000.0,
        "test premise: both cross ({own0}, {next0} mm²)"
    );
    let (out, r) = optimize(&d, l2, CostKind::Area, Options::new(Method::Best, 4000));
    let m = build(&out, 0.0).unwrap();
    let (own, next) = (costs(&m, l2).unwrap().area, costs(&m, l1).unwrap().area);
    assert_eq!(r.after.unwrap().area, own);
    assert!(own < 0.5 * own0, "L2: {own0} → {own} mm²");
    assert!(next <= next0 + 1e-9, "L1: {next0} → {next} mm²");
}

/// RESTRICT on the crossed area refuses a move that lowers the crease's own crossings and
/// raises those of another crease of its side: on the design above, moving the new
/// crease's point 3 by 4 mm in −x takes its crossings from 2 006 to 1 373 mm² and L1's from
/// 3 653 to 11 548 mm².
#[test]
fn restrict_on_area_refuses_a_move_that_crosses_the_next_crease_more() {
    let d = fig10d_with_a_crease_before_l1();
    let (l2, l1) = (0, 1);
    let p = d.creases[l2].control_points[3];
    let to = [p[0] - 4.0, p[1]];
    let mut moved = d.clone();
    moved.creases[l2].control_points[3] = to;
    let (start, m) = (build(&d, 0.0).unwrap(), build(&moved, 0.0).unwrap());
    assert!(
        costs(&m, l2).unwrap().area < costs(&start, l2).unwrap().area
            && costs(&m, l1).unwrap().area > costs(&start, l1).unwrap().area + 1000.0,
        "test premise: own crossings fall, L1's rise"
    );
    let (out, taken) = restrict_move(&d, l2, 3, to, CostKind::Area).unwrap();
    assert!(!taken);
    assert_eq!(out, d);
}

/// fig10d with a crease drawn between the primary and L1, "L2" (a GUI session's), built
/// before L1 (L1's rulings come through it); both cross.
fn fig10d_with_a_crease_before_l1() -> Design {
    let mut d = fig10d();
    let mut first = d.creases[0].clone();
    first.id = "L2".into();
    first.control_points = [
        [-9.028, 58.333],
        [29.940295756526602, 56.76882604550674],
        [60.24085103754832, 83.5677812409302],
        [74.98923508808792, 116.37857972701394],
        [87.81965099630085, 172.63774927016323],
        [88.75, 208.333],
    ];
    d.creases.insert(0, first);
    d
}

/// Of two ends without crossings, Best keeps one that unfolds to the flat sheet: from
/// fig10d-perturbed the pattern search removes R1's crossings with a design that unfolds
/// only to T = −0.5006, the paper's search with one that unfolds whole (Best kept the
/// former, which ran first, before).
#[test]
fn optimize_best_for_area_keeps_an_end_that_unfolds() {
    use curvefold_engine::motion::{RANGE_TOL, foldable_range, unfolds_to_flat};
    let d = perturbed();
    let r1 = d.creases.iter().position(|c| c.id == "R1").unwrap();
    let (out, r) = optimize(&d, r1, CostKind::Area, Options::new(Method::Best, 4000));
    assert_eq!(r.after.unwrap().area, 0.0);
    let range = foldable_range(&out, RANGE_TOL);
    assert!(range.unfolds_to_flat(), "{range:?}");
    // The example made by the pattern search does not. The coarse check Best makes says
    // the same of both.
    let pattern: Design = serde_json::from_str(include_str!(
        "../../../examples/fig10d-perturbed-optimized.json"
    ))
    .unwrap();
    assert!(!foldable_range(&pattern, RANGE_TOL).unfolds_to_flat());
    assert!(unfolds_to_flat(&out, 8));
    assert!(!unfolds_to_flat(&pattern, 8));
    // And of a design not valid at T = 0, and of one that unfolds whole.
    assert!(!unfolds_to_flat(&d, 8));
    let fig10d: Design =
        serde_json::from_str(include_str!("../../../examples/fig10d.json")).unwrap();
    assert!(unfolds_to_flat(&fig10d, 8));
}
