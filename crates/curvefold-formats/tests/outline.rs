//! The SVG and DXF cut layers are the design's outline (the sheet minus its trims), whatever
//! the model's faces cover: fig12's faces miss a corner beyond L2, fig10d-perturbed's mesh
//! tears, and neither may show in what a cutter cuts.

use curvefold_engine::bspline::BSpline;
use curvefold_engine::{DVec2, Design, build};
use curvefold_formats::{cut_outline, design_json, dxf, svg};
use std::path::Path;

fn example(name: &str) -> Design {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name);
    design_json::read(&p).unwrap()
}

fn point(text: &str) -> DVec2 {
    let (x, y) = text.split_once(',').unwrap();
    DVec2::new(x.parse().unwrap(), y.parse().unwrap())
}

/// The segments of the SVG's `cut` layer (a polygon closed, a polyline open).
fn svg_cut(svg: &str) -> (usize, Vec<(DVec2, DVec2)>) {
    let start = svg.find("<g id=\"cut\"").unwrap();
    let layer = &svg[start..start + svg[start..].find("</g>").unwrap()];
    let mut segments = Vec::new();
    let mut elements = 0;
    for line in layer.lines().filter(|l| l.contains("points=")) {
        let closed = line.trim_start().starts_with("<polygon");
        let points: Vec<DVec2> = line
            .split('"')
            .nth(1)
            .unwrap()
            .split(' ')
            .map(point)
            .collect();
        elements += 1;
        for w in points.windows(2) {
            segments.push((w[0], w[1]));
        }
        if closed {
            segments.push((points[points.len() - 1], points[0]));
        }
    }
    (elements, segments)
}

/// The `LINE`s of the DXF's `CUT` layer, in the sheet's coordinates (y down).
fn dxf_cut(text: &str, height: f64) -> Vec<(DVec2, DVec2)> {
    dxf_cut_paths(text, height).into_iter().flatten().collect()
}

/// The segments of each `CUT` entity of a DXF text: a `LINE` one, a `POLYLINE` those between
/// its `VERTEX`es (and from the last to the first where it is closed).
fn dxf_cut_paths(text: &str, height: f64) -> Vec<Vec<(DVec2, DVec2)>> {
    let pairs: Vec<(&str, &str)> = text
        .split("\r\n")
        .collect::<Vec<_>>()
        .chunks(2)
        .filter(|c| c.len() == 2)
        .map(|c| (c[0].trim(), c[1]))
        .collect();
    let mut out = Vec::new();
    // The record's value of `want` (the pairs up to the next code 0).
    let get = |k: usize, want: &str| -> Option<&str> {
        pairs[k + 1..]
            .iter()
            .take_while(|p| p.0 != "0")
            .find(|p| p.0 == want)
            .map(|p| p.1)
    };
    let num = |k: usize, c: &str| get(k, c).unwrap().parse::<f64>().unwrap();
    let point = |k: usize, x: &str, y: &str| DVec2::new(num(k, x), height - num(k, y));
    for (k, &(code, value)) in pairs.iter().enumerate() {
        if code != "0" || get(k, "8") != Some("CUT") {
            continue;
        }
        match value {
            "LINE" => out.push(vec![(point(k, "10", "20"), point(k, "11", "21"))]),
            "POLYLINE" => {
                let closed = get(k, "70") == Some("1");
                let mut pts = Vec::new();
                for (j, &(c, v)) in pairs.iter().enumerate().skip(k + 1) {
                    match (c, v) {
                        ("0", "VERTEX") => pts.push(point(j, "10", "20")),
                        ("0", "SEQEND") => break,
                        ("0", other) => panic!("{other} inside a POLYLINE"),
                        _ => {}
                    }
                }
                let mut segs: Vec<_> = pts.windows(2).map(|w| (w[0], w[1])).collect();
                if closed {
                    segs.push((pts[pts.len() - 1], pts[0]));
                }
                out.push(segs);
            }
            _ => {}
        }
    }
    out
}

fn length(segments: &[(DVec2, DVec2)]) -> f64 {
    segments.iter().map(|(a, b)| (*b - *a).length()).sum()
}

fn perimeter(poly: &[DVec2]) -> f64 {
    (0..poly.len())
        .map(|i| (poly[(i + 1) % poly.len()] - poly[i]).length())
        .sum()
}

#[test]
fn the_cut_layer_is_the_whole_sheet_where_the_faces_miss_a_corner_or_tear() {
    // fig12: the faces leave ~1263 mm² beyond L2 uncovered (the boundary edges went straight
    // from (37.551, 200) to (0, 131.985)); fig10d-perturbed: the mesh tears (its boundary
    // edges made 23 elements, 1343 mm of line).
    for name in ["fig12-two-creases-one-side.json", "fig10d-perturbed.json"] {
        let d = example(name);
        let m = build(&d, 0.0).unwrap();
        let outline = cut_outline(&d, &m).unwrap();
        assert_eq!(perimeter(&outline), 800.0, "{name}");
        let opt = svg::SvgOptions {
            outline: Some(outline.clone()),
            ..Default::default()
        };
        let (elements, cut) = svg_cut(&svg::to_string(&m, &opt));
        assert_eq!(elements, 1, "{name}: one polygon");
        assert!(
            (length(&cut) - 800.0).abs() < 1e-6,
            "{name}: {}",
            length(&cut)
        );
        // The corner the faces miss is cut.
        assert!(cut.iter().any(|s| s.0 == DVec2::new(0.0, 200.0)), "{name}");
        let text = dxf::to_string_with(&m, Some(&outline)).unwrap();
        let lines = dxf_cut(&text, 200.0);
        assert_eq!(lines.len(), 4, "{name}");
        assert!(
            (length(&lines) - 800.0).abs() < 1e-6,
            "{name}: {}",
            length(&lines)
        );
        // The other layers are as before: only CUT changed.
        let old = dxf::to_string(&m).unwrap();
        let others = |t: &str| {
            t.matches("\r\n  8\r\nMOUNTAIN").count()
                + t.matches("\r\n  8\r\nVALLEY").count()
                + t.matches("\r\n  8\r\nRULINGS").count()
        };
        assert_eq!(others(&text), others(&old), "{name}");
        assert!(others(&text) > 0, "{name}");
    }
}

#[test]
fn the_cut_layer_of_a_trimmed_design_follows_the_trim() {
    let d = example("fig10d-trimmed.json");
    assert_eq!(d.trims.len(), 1);
    let m = build(&d, 0.0).unwrap();
    let outline = cut_outline(&d, &m).unwrap();
    let trim = BSpline::new(d.trims[0].control_points.map(DVec2::from));
    let p = &m.primary.points_2d;
    let (region, line) =
        curvefold_engine::trim::kept_region(&trim, &m.sheet, p[p.len() / 2]).unwrap();
    assert_eq!(outline, region);
    // Counter-clockwise in the sheet's coordinates, the area the build keeps.
    let area = curvefold_engine::model::signed_area(&outline);
    assert!(
        (area - m.kept_area).abs() < 1e-9 && area < 40000.0 - 100.0,
        "{area}"
    );
    let opt = svg::SvgOptions {
        outline: Some(outline.clone()),
        ..Default::default()
    };
    let (elements, cut) = svg_cut(&svg::to_string(&m, &opt));
    assert_eq!(elements, 1);
    // Every cut point off the sheet's edge is a point of the trim's polyline (6 decimals).
    let on_edge = |q: DVec2| {
        q.x.abs() < 1e-9
            || q.y.abs() < 1e-9
            || (q.x - 200.0).abs() < 1e-9
            || (q.y - 200.0).abs() < 1e-9
    };
    let mut on_trim = 0;
    for (a, _) in &cut {
        if !on_edge(*a) {
            assert!(
                line.iter().any(|l| (*l - *a).length() < 1e-6),
                "{a} is not on the trim"
            );
            on_trim += 1;
        }
    }
    assert!(
        on_trim >= line.len() - 2,
        "{on_trim} of {} trim points",
        line.len()
    );
    assert!((length(&cut) - perimeter(&outline)).abs() < 1e-4);
    let paths = dxf_cut_paths(&dxf::to_string_with(&m, Some(&outline)).unwrap(), 200.0);
    assert_eq!(
        paths.len(),
        1,
        "one closed POLYLINE for a laser cutter's offset"
    );
    assert_eq!(paths[0].len(), outline.len());
}

/// Two trims cut the sheet one after the other: one outline, the kept area's; a second
/// trim that would cut the first's region into more than two pieces falls back to the
/// model's boundary edges (`None`).
#[test]
fn two_trims_cut_one_outline_or_fall_back_to_the_boundary_edges() {
    let mut d = example("fig10d-trimmed.json");
    let one = build(&d, 0.0).unwrap().kept_area;
    let mut second = d.trims[0].clone();
    for p in &mut second.control_points {
        p[0] = 200.0 - p[0];
    }
    d.trims.push(second);
    let m = build(&d, 0.0).unwrap();
    let outline = cut_outline(&d, &m).expect("one outline");
    let area = 0.5
        * (0..outline.len())
            .map(|k| outline[k].perp_dot(outline[(k + 1) % outline.len()]))
            .sum::<f64>();
    // Less than the first trim leaves, at least the sheet less both cuts' caps.
    let cap = 200.0 * 200.0 - one;
    assert!(
        area < one - 1.0 && area >= 200.0 * 200.0 - 2.0 * cap - 1e-6,
        "{area}"
    );
    assert!(
        (m.kept_area - area).abs() < 1e-6,
        "{} for {area}",
        m.kept_area
    );
    // A wavy cut across the first one (a straight cut below y = 150) crosses it four times.
    let mut d = example("fig10d.json");
    let row = |y: [f64; 6]| curvefold_engine::design::Trim {
        control_points: std::array::from_fn(|i| [-5.0 + 42.0 * i as f64, y[i]]),
    };
    d.trims = vec![
        row([150.0; 6]),
        row([140.0, 175.0, 120.0, 175.0, 120.0, 140.0]),
    ];
    let m = build(&d, 0.0).unwrap();
    assert_eq!(cut_outline(&d, &m), None);
    assert!(!m.kept_area_of_outline);
    let d = example("fig10d.json");
    let m = build(&d, 0.0).unwrap();
    let square = [[0.0, 0.0], [200.0, 0.0], [200.0, 200.0], [0.0, 200.0]].map(DVec2::from);
    assert_eq!(cut_outline(&d, &m).unwrap(), square);
}
