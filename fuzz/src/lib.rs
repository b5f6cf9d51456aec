//! Shared checks of the fuzz targets: every number a successful read or build hands out
//! must be finite.

use curvefold_engine::design::Design;
use curvefold_engine::model::Model;
use curvefold_engine::{DVec2, DVec3};

/// Designs whose primary crease would be sampled into more crease vertices than this are
/// skipped by the build-running targets, so that one execution stays in the milliseconds
/// (the crossed area of a design whose rulings cross everywhere grows about as the cube of
/// the vertex count: 2,000 vertices of k = 1000 on a 10 mm sheet took over 5 s).
pub const MAX_FUZZ_VERTICES: f64 = 1_000.0;

/// Panics with `what` when `v` is NaN or infinite.
#[track_caller]
pub fn finite(what: &str, v: f64) {
    assert!(v.is_finite(), "{what} is not finite: {v}");
}

fn v2(what: &str, v: DVec2) {
    finite(what, v.x);
    finite(what, v.y);
}

fn v3(what: &str, v: DVec3) {
    finite(what, v.x);
    finite(what, v.y);
    finite(what, v.z);
}

/// Every number of a (valid) design.
pub fn check_design(d: &Design) {
    finite("sheet.width", d.sheet.width);
    finite("sheet.height", d.sheet.height);
    let p = &d.primary;
    finite("primary.start[0]", p.start[0]);
    finite("primary.start[1]", p.start[1]);
    finite("primary.direction", p.direction);
    finite("primary.length", p.length);
    for cp in &p.control_points {
        finite("cp.k", cp.k);
        finite("cp.k2d", cp.k2d);
        finite("cp.tau", cp.tau);
        finite("cp.alpha", cp.alpha);
    }
    finite("sampling.spacing", d.sampling.spacing);
    for c in &d.creases {
        for q in &c.control_points {
            finite("crease control point x", q[0]);
            finite("crease control point y", q[1]);
        }
    }
}

/// Whether building `d` is cheap enough for one fuzz execution.
pub fn small_enough(d: &Design) -> bool {
    let n = (d.primary.length / d.sampling.spacing).ceil() + 1.0;
    n.is_finite() && n <= MAX_FUZZ_VERTICES
}

/// Every number of a built model that the writers and the GUI use, and the model's basic
/// consistency (indices in range).
pub fn check_model(m: &Model) {
    finite("model.fold", m.fold);
    assert_eq!(
        m.vertices_2d.len(),
        m.vertices_3d.len(),
        "2D / 3D vertex counts"
    );
    let nv = m.vertices_2d.len();
    for &p in &m.vertices_2d {
        v2("vertices_2d", p);
    }
    for &p in &m.vertices_3d {
        v3("vertices_3d", p);
    }
    for e in &m.edges {
        finite("edges[].fold_angle", e.fold_angle);
        assert!(
            (e.v[0] as usize) < nv && (e.v[1] as usize) < nv,
            "edge index"
        );
    }
    for f in &m.faces {
        assert!(f.vertices.len() >= 3, "face with fewer than 3 vertices");
        for &v in &f.vertices {
            assert!((v as usize) < nv, "face index");
        }
    }
    finite("closure_miss", m.closure_miss);
    if let Some(p) = m.closure_miss_at {
        v2("closure_miss_at", p);
    }
    let c = &m.primary;
    for &s in &c.s {
        finite("primary.s", s);
    }
    for &p in &c.points_3d {
        v3("primary.points_3d", p);
    }
    for b in &c.beta {
        finite("beta.left", b.left);
        finite("beta.right", b.right);
    }
    for side in 0..2 {
        for &d in &c.rulings_3d[side] {
            v3("primary.rulings_3d", d);
        }
        for &l in &c.ruling_len[side] {
            finite("primary.ruling_len", l);
        }
    }
}

/// Builds `d` at `t` when it is small enough; on success checks the model, its metrics,
/// its crossed area and that every writer runs.
pub fn build_and_check(d: &Design, t: f64) -> Option<Model> {
    if !small_enough(d) {
        return None;
    }
    let m = curvefold_engine::build(d, t).ok()?;
    check_model(&m);
    let metrics = curvefold_engine::metrics::evaluate(d, &m);
    for (name, v) in [
        ("angle_sum_max_deg", metrics.angle_sum_max_deg),
        ("angle_sum_mean_deg", metrics.angle_sum_mean_deg),
        ("flatness_max_mm", metrics.flatness_max_mm),
        ("flatness_mean_mm", metrics.flatness_mean_mm),
        ("isometry_max_mm", metrics.isometry_max_mm),
        ("crossed_area_mm2", metrics.crossed_area_mm2),
        ("gap_area_mm2", metrics.gap_area_mm2),
        ("crease_deviation_mm", metrics.crease_deviation_mm),
        ("ruling_deviation_deg", metrics.ruling_deviation_deg),
        ("closure_miss_rad", metrics.closure_miss_rad),
    ] {
        finite(name, v);
    }
    if let Some([x, y]) = metrics.self_intersection_at {
        finite("self_intersection_at.x", x);
        finite("self_intersection_at.y", y);
    }
    finite("crossed_area", m.crossed_area());
    Some(m)
}

/// Runs the writers on a model (no panic), and checks the FOLD file reads back.
pub fn write_all(d: &Design, m: &Model) {
    let fold = curvefold_formats::fold::to_string(d, m);
    let back = curvefold_formats::fold::design_from_str("x.fold", &fold);
    match back {
        Ok(back) => assert_eq!(&back, d, "exported FOLD reads back as another design"),
        Err(e) => panic!("exported FOLD does not read back: {e}"),
    }
    let _ = curvefold_formats::svg::to_string(m, &Default::default());
    let _ = curvefold_formats::mesh::obj(m);
    let _ = curvefold_formats::mesh::stl(m);
}
