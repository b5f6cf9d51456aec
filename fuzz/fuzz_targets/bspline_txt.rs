#![no_main]
//! Arbitrary bytes (lossy UTF-8) as a bspline.txt: no panic, finite control points, and
//! the creases evaluate to finite curves.

use curvefold_engine::DVec2;
use curvefold_engine::bspline::BSpline;
use curvefold_fuzz::finite;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let Ok(creases) = curvefold_formats::original::parse_bspline_txt("bspline.txt", &text) else {
        return;
    };
    assert!(creases.len() <= curvefold_engine::design::limits::MAX_CREASES);
    for c in &creases {
        assert!(!c.id.is_empty());
        for p in &c.control_points {
            finite("x", p[0]);
            finite("y", p[1]);
        }
        // The reader accepts any finite coordinate (1e259 too); a design's validation
        // bounds them by 10 sheet sides, within which the curve must be finite.
        let reach = 10.0 * curvefold_engine::design::limits::MAX_SHEET_MM;
        if c.control_points.iter().flatten().any(|v| v.abs() > reach) {
            continue;
        }
        let b = BSpline::new(c.control_points.map(DVec2::from));
        for i in 0..=6 {
            let t = 3.0 * i as f64 / 6.0;
            let p = b.point(t);
            finite("point.x", p.x);
            finite("point.y", p.y);
        }
        finite("length", b.length());
    }
    // The creases in a default design: validation must not panic either.
    let d = curvefold_engine::Design {
        creases,
        ..Default::default()
    };
    let _ = d.validate();
    let _ = curvefold_engine::build(&d, 0.0);
});
