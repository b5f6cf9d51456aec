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

#[test]
fn a_trim_that_does_not_cross_the_sheet_is_an_error() {
    let mut d = primary();
    d.trims = vec![Trim {
        control_points: [
            [50.0, 50.0],
            [60.0, 55.0],
            [70.0, 60.0],
            [80.0, 65.0],
            [90.0, 70.0],
            [100.0, 75.0],
        ],
    }];
    let e = build(&d, 0.0).unwrap_err().to_string();
    assert!(
        e.contains("trims[0]") && e.contains("inside the sheet"),
        "{e}"
    );
}
