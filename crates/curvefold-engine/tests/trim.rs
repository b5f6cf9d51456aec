//! Trimming the sheet by a drawn curve (paper Fig. 8).

use curvefold_engine::design::Trim;
use curvefold_engine::metrics::evaluate;
use curvefold_engine::model::EdgeKind;
use curvefold_engine::{Design, build};

fn primary() -> Design {
    serde_json::from_str(include_str!("../../../examples/fig10d-primary.json")).unwrap()
}

#[test]
fn a_trim_cuts_off_a_corner_exactly() {
    let mut d = primary();
    let untrimmed = build(&d, 0.0).unwrap();
    d.trims = vec![Trim {
        control_points: [
            [140.0, -5.0],
            [150.0, 10.0],
            [165.0, 25.0],
            [180.0, 38.0],
            [195.0, 50.0],
            [205.0, 58.0],
        ],
    }];
    let m = build(&d, 0.0).unwrap();
    let mt = evaluate(&d, &m);
    assert!(
        mt.flatness_max_mm < 1e-9 && mt.isometry_max_mm < 1e-9,
        "{mt:?}"
    );
    assert_eq!(mt.crossed_area_mm2, 0.0);
    assert!(mt.gap_area_mm2 < 1.0, "{mt:?}");
    // Nothing of the model is left beyond the cut (the top-right corner).
    for f in &m.faces {
        for &v in &f.vertices {
            let p = m.vertices_2d[v as usize];
            assert!(
                !(p.x > 199.0 && p.y < 1.0),
                "face vertex {p} is beyond the cut"
            );
        }
    }
    let area = |m: &curvefold_engine::Model| -> f64 {
        (0..m.faces.len())
            .map(|i| curvefold_engine::model::signed_area(&m.face_polygon(i)))
            .sum()
    };
    let (a0, a1) = (area(&untrimmed), area(&m));
    assert!(a1 < a0 - 500.0 && a1 > a0 - 2500.0, "{a0} → {a1}");
    // The cut is sheet boundary: boundary edges that do not lie on the sheet's edge.
    let on_edge = |i: u32| {
        let p = m.vertices_2d[i as usize];
        p.x.abs() < 1e-9
            || p.y.abs() < 1e-9
            || (p.x - 200.0).abs() < 1e-9
            || (p.y - 200.0).abs() < 1e-9
    };
    let cut = m
        .edges
        .iter()
        .filter(|e| e.kind == EdgeKind::Boundary && !(on_edge(e.v[0]) && on_edge(e.v[1])))
        .count();
    assert!(cut >= 5, "only {cut} boundary edges along the cut");
    // Rulings that the cut shortened are still rulings.
    let rulings = |m: &curvefold_engine::Model| {
        m.edges
            .iter()
            .filter(|e| matches!(e.kind, EdgeKind::Ruling(_)))
            .count()
    };
    assert_eq!(rulings(&m), rulings(&untrimmed));
}

/// The build error of fig10d's primary crease trimmed by the curve with `control_points`.
fn trim_error(control_points: [[f64; 2]; 6]) -> String {
    let mut d = primary();
    d.trims = vec![Trim { control_points }];
    build(&d, 0.0).unwrap_err().to_string()
}

#[test]
fn a_trim_that_does_not_cross_the_sheet_is_an_error() {
    let e = trim_error([
        [50.0, 50.0],
        [60.0, 55.0],
        [70.0, 60.0],
        [80.0, 65.0],
        [90.0, 70.0],
        [100.0, 75.0],
    ]);
    assert!(
        e.contains("trims[0]") && e.contains("inside the sheet"),
        "{e}"
    );
}

fn example(name: &str) -> Design {
    let path = format!("{}/../../examples/{name}.json", env!("CARGO_MANIFEST_DIR"));
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// A straight trim across the sheet at height `y` (mm), keeping the part above it.
fn cut_below(y: f64) -> Trim {
    Trim {
        control_points: [
            [-5.0, y],
            [40.0, y],
            [80.0, y],
            [120.0, y],
            [160.0, y],
            [205.0, y],
        ],
    }
}

#[test]
fn a_trim_that_cuts_away_what_cannot_fold_lets_the_rest_fold() {
    use curvefold_engine::motion::{check, foldable_range};
    // fig10d stops folding at T = 0.0048, where L1's far rulings near its end on the
    // bottom edge turn onto the crease. Cut the sheet's bottom 50 mm away.
    let whole = example("fig10d");
    let before = foldable_range(&whole, 1e-4);
    assert!(before.fold_max < 0.01, "{before:?}");
    let mut d = whole.clone();
    d.trims = vec![cut_below(150.0)];
    let after = foldable_range(&d, 1e-4);
    assert!(after.fold_max > 0.1, "{after:?}");
    assert_eq!(after.fold_min, -1.0, "{after:?}");
    // Folded well past the untrimmed sheet's end: exact where it is kept ...
    let t = 0.1;
    assert!(check(&whole, t).is_err());
    let m = check(&d, t).unwrap();
    let l1 = m.creases.iter().find(|c| c.id == "L1").unwrap();
    assert!(l1.closed && l1.far_left_open > 0, "{l1:?}");
    assert!(m.tear_mm <= 1e-9, "{}", m.tear_mm);
    let e = evaluate(&d, &m);
    assert!(e.plane_deviation_max_mm < 1e-9, "{e:?}");
    assert!(e.isometry_max_mm < 1e-9, "{e:?}");
    assert_eq!(e.crossed_area_mm2, 0.0);
    // ... and nothing is left below the cut.
    assert!(m.vertices_2d.iter().all(|p| p.y <= 150.0 + 1e-9));
    // The costs are those of the crease that is left.
    let k = d.creases.iter().position(|c| c.id == "L1").unwrap();
    let costs = curvefold_engine::adjust::costs(&m, k).unwrap();
    let kept = l1.vertex_ids.iter().filter(|&&v| v != u32::MAX).count();
    assert!(kept < l1.vertex_ids.len());
    assert_eq!(costs.along.len(), kept);
}

#[test]
fn fig10e_folds_once_its_bottom_edge_is_cut_away() {
    use curvefold_engine::motion::{check, validate};
    // As drawn, L1's and R1's far sides have no folded form near the bottom edge (y ≈ 186).
    let whole = example("fig10e");
    let l = validate(&build(&whole, 0.0).unwrap(), 0.0).unwrap_err();
    assert_eq!(l.reason, "open_far_side", "{l:?}");
    let at = l.at.unwrap();
    assert!(at[1] > 180.0, "{l:?}");
    let mut d = whole;
    d.trims = vec![cut_below(180.0)];
    let m = check(&d, 0.0).unwrap();
    assert!(m.creases.iter().all(|c| c.closed && c.far_left_open > 0));
    assert!(m.tear_mm <= 1e-9, "{}", m.tear_mm);
}

#[test]
fn a_trim_away_from_a_tear_leaves_it_as_it_was() {
    // fig10e tears near its bottom edge; a trim of the top-right corner does not touch
    // that, and the tear measured after the trim is the tear made while meshing.
    let whole = example("fig10e");
    let torn = build(&whole, 0.0).unwrap();
    assert!(torn.tear_mm > 0.1, "{}", torn.tear_mm);
    let mut d = whole;
    d.trims = vec![Trim {
        control_points: [
            [150.0, -5.0],
            [165.0, 10.0],
            [180.0, 20.0],
            [190.0, 30.0],
            [200.0, 40.0],
            [210.0, 45.0],
        ],
    }];
    let m = build(&d, 0.0).unwrap();
    assert!(
        (m.tear_mm - torn.tear_mm).abs() < 1e-12,
        "{} {}",
        m.tear_mm,
        torn.tear_mm
    );
    assert_eq!(m.tear_at, torn.tear_at);
    assert!(m.creases.iter().all(|c| c.far_left_open == 0));
}

#[test]
fn a_crease_the_trims_cut_away_whole_has_nothing_to_close() {
    // A trim between the primary crease and fig10d's L1 takes L1 and its far side.
    let mut d = example("fig10d");
    d.trims = vec![Trim {
        control_points: [
            [-5.0, 75.0],
            [3.7, 76.3],
            [52.3, 72.6],
            [94.6, 127.6],
            [83.4, 207.0],
            [85.0, 205.0],
        ],
    }];
    let m = curvefold_engine::motion::check(&d, 0.0).unwrap();
    let l1 = m.creases.iter().find(|c| c.id == "L1").unwrap();
    assert!(l1.closed);
    assert_eq!(l1.far_left_open, l1.points_2d.len());
    assert!(
        l1.vertex_ids.iter().all(|&v| v == u32::MAX),
        "L1 is cut away"
    );
    let note = m
        .diagnostics
        .iter()
        .find(|g| g.message.contains("L1"))
        .unwrap();
    assert!(note.message.contains("cut away by the trims"), "{note:?}");
    assert_eq!(m.tear_mm, 0.0);
}

#[test]
fn a_trim_curve_that_loops_is_an_error() {
    let e = trim_error([
        [-5.0, 100.0],
        [250.0, 40.0],
        [60.0, -40.0],
        [40.0, 240.0],
        [150.0, 60.0],
        [205.0, 100.0],
    ]);
    assert!(
        e.contains("trims[0]") && e.contains("crosses itself near"),
        "{e}"
    );
}

#[test]
fn two_trims_keep_the_area_their_faces_cover() {
    let mut d = example("fig10d");
    d.trims = vec![cut_below(150.0)];
    let one = build(&d, 0.0).unwrap().kept_area;
    assert!((one - 200.0 * 150.0).abs() < 1e-6, "{one}");
    // A second cut of the right 20 mm.
    d.trims.push(Trim {
        control_points: [
            [180.0, -5.0],
            [180.0, 40.0],
            [180.0, 80.0],
            [180.0, 120.0],
            [180.0, 160.0],
            [180.0, 205.0],
        ],
    });
    let m = build(&d, 0.0).unwrap();
    let two = m.kept_area;
    // The kept region is the two cuts' intersection, made from the design.
    assert!(m.kept_area_of_outline);
    assert!((two - 180.0 * 150.0).abs() < 1e-6, "{two}");
    // The faces past the cuts are measured with two trims as with one.
    assert!(evaluate(&d, &m).beyond_cut_mm2.is_some_and(|a| a < 1e-6));
    d.trims.pop();
    let m = build(&d, 0.0).unwrap();
    assert!(evaluate(&d, &m).beyond_cut_mm2.is_some_and(|a| a < 1e-6));
}

/// Two trims' outline is the sheet less what either cuts away, also where the cuts cross
/// each other and where the model tears (its boundary edges, which the cut layer used to
/// follow with two trims, then run through the sheet): against the kept area sampled on a
/// 0.25 mm grid, a point kept where both single trims keep it.
#[test]
fn two_trims_outline_is_the_intersection_of_what_each_keeps() {
    use curvefold_engine::bspline::BSpline;
    use curvefold_engine::trim::{kept_region, outline, point_in};
    let corner = |a: [f64; 2], b: [f64; 2]| Trim {
        control_points: std::array::from_fn(|i| {
            let t = i as f64 / 5.0;
            [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]
        }),
    };
    for (name, trims) in [
        // Two corners apart, on the valid fig10d.
        (
            "fig10d",
            vec![
                corner([150.0, -5.0], [205.0, 50.0]),
                corner([-5.0, 160.0], [40.0, 205.0]),
            ],
        ),
        // Cuts that cross each other near one corner.
        (
            "fig10d",
            vec![
                corner([120.0, -5.0], [205.0, 60.0]),
                corner([170.0, -5.0], [205.0, 110.0]),
            ],
        ),
        // Straight cuts crossing at a sample of both polylines (a crossing at a vertex
        // of either, whose parameters rounding may put just outside both segments).
        (
            "fig10d",
            vec![
                corner([-5.0, 150.0], [205.0, 150.0]),
                corner([100.0, -5.0], [100.0, 205.0]),
            ],
        ),
        // The perturbed design, whose mesh tears.
        (
            "fig10d-perturbed",
            vec![
                corner([150.0, -5.0], [205.0, 50.0]),
                corner([-5.0, 160.0], [40.0, 205.0]),
            ],
        ),
    ] {
        let mut d = example(name);
        d.trims = trims;
        let m = build(&d, 0.0).unwrap();
        let sheet = m.sheet;
        let p = &m.primary.points_2d;
        let keep = p[p.len() / 2];
        let curves: Vec<BSpline> = (d.trims.iter())
            .map(|t| BSpline::new(t.control_points.map(Into::into)))
            .collect();
        let region = outline(&sheet, &curves, keep).unwrap().expect("an outline");
        let singles: Vec<Vec<_>> = (curves.iter())
            .map(|c| kept_region(c, &sheet, keep).unwrap().0)
            .collect();
        let h = 0.25;
        let mut sampled = 0.0;
        for i in 0..(200.0 / h) as usize {
            for j in 0..(200.0 / h) as usize {
                let q = glam::DVec2::new((i as f64 + 0.5) * h, (j as f64 + 0.5) * h);
                if singles.iter().all(|r| point_in(q, r)) {
                    sampled += h * h;
                }
            }
        }
        let area = curvefold_engine::model::signed_area(&region);
        assert!(area > 0.0, "{name}: counter-clockwise");
        assert!(
            (area - sampled).abs() < 60.0,
            "{name}: {area} mm² for {sampled}"
        );
        assert!(m.kept_area_of_outline, "{name}");
        assert!(
            (m.kept_area - area).abs() < 1e-6 * area,
            "{name}: {}",
            m.kept_area
        );
    }
}

/// fig10d with a third crease L2 drawn in L1's far fan (a GUI stroke), exact as drawn.
fn with_l2() -> Design {
    let mut d = example("fig10d");
    let mut l2 = d.creases[0].clone();
    assert_eq!(l2.id, "L1");
    l2.id = "L2".into();
    l2.control_points = [
        [34.725849, 205.221939],
        [34.450003, 192.171145],
        [45.844274, 155.461211],
        [17.490631, 141.787843],
        [0.248505, 136.648554],
        [-6.005222, 136.292435],
    ];
    d.creases.push(l2);
    d
}

#[test]
fn a_trim_does_not_break_a_crease_beyond_another_that_closed() {
    // L2's vertices lie on L1's far rulings near L1's end; a cut at y ≈ 170 leaves those
    // of L1 open (their faces are cut away), and L2's far side, part of which is kept,
    // could then not close. The side is built again with L1 closed whole.
    let whole = with_l2();
    let m = curvefold_engine::motion::check(&whole, 0.0).unwrap();
    assert!(m.creases.iter().all(|c| c.closed));
    let mut d = whole;
    d.trims = vec![Trim {
        control_points: [
            [-10.0, 168.0],
            [31.3, 171.1],
            [48.7, 173.8],
            [151.3, 166.2],
            [168.7, 168.9],
            [210.0, 172.0],
        ],
    }];
    let m = curvefold_engine::motion::check(&d, 0.0).unwrap();
    assert!(m.creases.iter().all(|c| c.closed), "{:?}", m.diagnostics);
    assert!(m.tear_mm <= 1e-9, "{}", m.tear_mm);
}

#[test]
fn a_trimmed_design_unfolds_to_the_flat_sheet() {
    // fig10d-bottom-cut with τ raised at the first control point and L1's point 3 moved
    // (a GUI session's OPTIMIZE result): its unfolding used to stop at T = −0.124, where the
    // part solved had a fixed end inside the crease and tore by 1e-4 mm.
    let mut d = example("fig10d-bottom-cut");
    d.primary.control_points[0].tau = 0.0012;
    d.creases[0].control_points[3] = [60.055937193378725, 92.51547088478497];
    let r = curvefold_engine::motion::foldable_range(&d, 1e-3);
    assert_eq!(r.fold_min, -1.0, "{r:?}");
    assert!(r.fold_max > 0.18, "{r:?}");
}

/// The cut follows the trim curve, not the chords between where it crosses the faces'
/// edges: fig10d-trimmed's faces cover its kept sheet to 1e-3 mm² (they left 2.8 mm²
/// uncovered), every cut vertex lies on the curve, and the faces the cut splits stay
/// exact, with the paper's flatness measure as without the split. The lines they are split
/// along are neither folds nor rulings: flat edges inside one face's plane.
#[test]
fn a_curved_cut_follows_its_curve() {
    let d = example("fig10d-trimmed");
    let m = build(&d, 0.0).unwrap();
    let mt = evaluate(&d, &m);
    assert!(mt.gap_area_mm2 < 1e-3, "uncovered {} mm²", mt.gap_area_mm2);
    assert!(
        mt.beyond_cut_mm2.is_some_and(|a| a < 1e-3),
        "beyond the cut {:?} mm²",
        mt.beyond_cut_mm2
    );
    assert!(
        mt.flatness_max_mm < 1e-9 && mt.isometry_max_mm < 1e-9 && mt.tear_mm == 0.0,
        "{mt:?}"
    );
    assert_eq!(mt.crossed_area_mm2, 0.0);
    // The cut's vertices, off the sheet's edge, on the trim curve (to 1e-3 mm: the cut
    // follows the curve's polyline within CURVE_TOL).
    let curve = curvefold_engine::bspline::BSpline::new(
        d.trims[0]
            .control_points
            .map(|p| curvefold_engine::DVec2::new(p[0], p[1])),
    );
    let dense: Vec<curvefold_engine::DVec2> =
        (0..=60_000).map(|i| curve.point(i as f64 * 5e-5)).collect();
    let off_sheet_edge =
        |p: curvefold_engine::DVec2| p.x.min(p.y).min(200.0 - p.x).min(200.0 - p.y) > 1e-9;
    let mut on_cut = 0;
    for e in m.edges.iter().filter(|e| e.kind == EdgeKind::Boundary) {
        for &v in &e.v {
            let p = m.vertices_2d[v as usize];
            if off_sheet_edge(p) {
                let d = dense
                    .iter()
                    .map(|q| (*q - p).length())
                    .fold(f64::INFINITY, f64::min);
                assert!(d < 2e-3, "cut vertex {p} is {d} mm off the curve");
                on_cut += 1;
            }
        }
    }
    assert!(on_cut > 60, "{on_cut} cut vertices");
    // The split lines: inside the sheet, between two faces of one plane.
    let flat: Vec<_> = m
        .edges
        .iter()
        .filter(|e| e.kind == EdgeKind::Flat)
        .collect();
    assert!(!flat.is_empty());
    for e in flat {
        assert!(e.fold_angle.abs() < 1e-12, "{e:?}");
        let faces = m
            .faces
            .iter()
            .filter(|f| e.v.iter().all(|v| f.vertices.contains(v)));
        assert_eq!(faces.count(), 2, "{e:?}");
    }
    // A straight cut adds no vertex: fig10d-bottom-cut's faces are the chord-cut ones.
    let straight = build(&example("fig10d-bottom-cut"), 0.0).unwrap();
    assert!(straight.edges.iter().all(|e| e.kind != EdgeKind::Flat));
}

/// A curve through a face from which no corner sees all of the cut (here the wide fan of
/// rulings between the primary crease's end and R1 on fig10d, which the curve bulges deep
/// into) is cut along the curve by ear clipping, not along the chord between its two
/// crossings: the faces then cover the kept region (the cutter's outline) and nothing past
/// it. Along the chord they covered 84 mm² beyond the cut, and the mesh exports held a
/// point of the sheet the cutter removes.
#[test]
fn a_curve_bulging_deep_into_a_face_cuts_it_along_the_curve() {
    let mut d = example("fig10d");
    d.trims = vec![Trim {
        control_points: [
            [81.0, -11.0],
            [82.002_731, 22.136_697],
            [116.737_401, 53.495_855],
            [142.161_382, 59.327_852],
            [177.828_766, 62.388_785],
            [209.0, 59.0],
        ],
    }];
    let m = build(&d, 0.0).unwrap();
    let mt = evaluate(&d, &m);
    assert!(mt.gap_measured);
    // The cut follows the curve's polyline to within 1 µm (CURVE_TOL): about 150 mm of cut.
    assert!(mt.beyond_cut_mm2.is_some_and(|a| a < 0.03), "{mt:?}");
    assert!(mt.gap_area_mm2 < 0.03, "{mt:?}");
    let kept = m.kept_area;
    let faces: f64 = (0..m.faces.len())
        .map(|i| curvefold_engine::model::signed_area(&m.face_polygon(i)))
        .sum();
    assert!(
        (faces - kept).abs() < 0.03,
        "faces {faces} mm², kept {kept} mm²"
    );
    assert!(
        mt.flatness_max_mm < 1e-9 && mt.isometry_max_mm < 1e-9 && mt.tear_mm == 0.0,
        "{mt:?}"
    );
    // The split lines are flat edges between two faces; no face is turned over.
    for e in m.edges.iter().filter(|e| e.kind == EdgeKind::Flat) {
        let n = (m.faces.iter())
            .filter(|f| e.v.iter().all(|v| f.vertices.contains(v)))
            .count();
        assert_eq!(n, 2, "{e:?}");
    }
    for i in 0..m.faces.len() {
        assert!(curvefold_engine::model::signed_area(&m.face_polygon(i)) > 0.0);
    }
}

/// A crease the trims cut away whole has no costs (they read 0: a perfect crease, to the
/// metrics, the GUI and OPTIMIZE): fig10d cut along x = 80 mm keeps the part with the
/// primary crease's middle, none of L1's vertices.
#[test]
fn a_crease_cut_away_whole_has_no_costs() {
    let mut d: Design =
        serde_json::from_str(include_str!("../../../examples/fig10d.json")).unwrap();
    d.trims = vec![Trim {
        control_points: [
            [80.0, -10.0],
            [80.0, 14.4],
            [80.0, 63.3],
            [80.0, 136.7],
            [80.0, 185.6],
            [80.0, 210.0],
        ],
    }];
    let m = build(&d, 0.0).unwrap();
    let l1 = d.creases.iter().position(|c| c.id == "L1").unwrap();
    let r1 = d.creases.iter().position(|c| c.id == "R1").unwrap();
    let data = m.creases.iter().find(|c| c.id == "L1").unwrap();
    assert!(
        data.vertex_ids
            .iter()
            .all(|&v| v == curvefold_engine::model::VertexId::MAX),
        "test premise: L1 is cut away"
    );
    assert_eq!(curvefold_engine::adjust::costs(&m, l1), None);
    let kept = curvefold_engine::adjust::costs(&m, r1).expect("R1 is kept");
    assert!(kept.torsion > 0.0 && kept.angle > 0.0);
}
