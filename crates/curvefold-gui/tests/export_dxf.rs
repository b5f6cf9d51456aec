//! egui_kittest: File > Export > DXF writes the crease pattern with the cutter's layers.

mod common;

use curvefold_gui::files::ExportKind;
use curvefold_gui::state;

#[test]
fn dxf_export_from_the_menu_writes_layered_entities() {
    let dir = std::env::temp_dir().join(format!("cf-gui-dxf-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let path = dir.join("pattern.dxf");
    let mut h = common::harness_with(state::default_design(), false);
    common::export_via_menu(&mut h, ExportKind::Dxf, &path);
    let st = &h.state().state;
    assert_eq!(st.last_error, None);
    let text = std::fs::read_to_string(&path).expect("the DXF file is written");
    // Group code 8 is the layer name: the boundary is cut, creases mountain/valley.
    let layers: Vec<&str> = text
        .lines()
        .map(str::trim)
        .collect::<Vec<_>>()
        .windows(2)
        .filter(|w| w[0] == "8")
        .map(|w| w[1])
        .collect();
    for want in ["CUT", "MOUNTAIN", "VALLEY"] {
        assert!(
            layers.contains(&want),
            "no {want} entity in {:?}",
            &layers[..layers.len().min(20)]
        );
    }
    // As many crease segments as the model has crease edges.
    let model = st.model.as_ref().expect("model");
    let creases = model
        .edges
        .iter()
        .filter(|e| matches!(e.kind, curvefold_engine::model::EdgeKind::Crease))
        .count();
    let on_crease_layers = layers
        .iter()
        .filter(|l| **l == "MOUNTAIN" || **l == "VALLEY")
        .count();
    assert!(
        on_crease_layers >= creases,
        "{on_crease_layers} < {creases}"
    );
}

/// The GUI's SVG and DXF exports cut the design's outline, as the CLI's do: fig12's faces
/// miss a corner beyond L2, and the cut used to follow the faces (a chord across the sheet).
#[test]
fn svg_and_dxf_exports_from_the_menu_cut_the_sheets_outline() {
    let dir = std::env::temp_dir().join(format!("cf-gui-outline-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let design: curvefold_engine::Design = serde_json::from_str(include_str!(
        "../../../examples/fig12-two-creases-one-side.json"
    ))
    .unwrap();
    let mut h = common::harness_with(design, false);
    let svg_path = dir.join("fig12.svg");
    common::export_via_menu(&mut h, ExportKind::Svg, &svg_path);
    assert_eq!(h.state().state.last_error, None);
    let svg = std::fs::read_to_string(&svg_path).expect("the SVG is written");
    let start = svg.find("<g id=\"cut\"").expect("a cut layer");
    let layer = &svg[start..start + svg[start..].find("</g>").unwrap()];
    let shapes: Vec<&str> = layer.lines().filter(|l| l.contains("points=")).collect();
    assert_eq!(shapes.len(), 1, "one outline: {shapes:?}");
    let pts: Vec<(f64, f64)> = (shapes[0].split('"').nth(1).unwrap().split(' '))
        .map(|p| {
            let (x, y) = p.split_once(',').unwrap();
            (x.parse().unwrap(), y.parse().unwrap())
        })
        .collect();
    // The sheet's four corners, nothing across it.
    assert_eq!(pts.len(), 4, "{pts:?}");
    for (x, y) in &pts {
        assert!(
            (*x == 0.0 || *x == 200.0) && (*y == 0.0 || *y == 200.0),
            "{pts:?}"
        );
    }
    let dxf_path = dir.join("fig12.dxf");
    common::export_via_menu(&mut h, ExportKind::Dxf, &dxf_path);
    let dxf = std::fs::read_to_string(&dxf_path).expect("the DXF is written");
    let lines: Vec<&str> = dxf.lines().map(str::trim).collect();
    // One closed POLYLINE on CUT through the sheet's four corners (and nothing else).
    let cut: Vec<usize> = (0..lines.len().saturating_sub(2))
        .filter(|&i| lines[i + 1] == "8" && lines[i + 2] == "CUT")
        .collect();
    let kinds: Vec<&str> = cut.iter().map(|&i| lines[i]).collect();
    assert_eq!(
        kinds.iter().filter(|k| **k == "POLYLINE").count(),
        1,
        "{kinds:?}"
    );
    assert!(!kinds.contains(&"LINE"), "{kinds:?}");
    assert_eq!(
        kinds.iter().filter(|k| **k == "VERTEX").count(),
        4,
        "the DXF cuts the four sides: {kinds:?}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// The Export menu's toggles: rulings left out of the SVG and the DXF (a laser cutter gets
/// only what it cuts and scores), and dashed creases in the SVG, valleys dashed and
/// mountains dash-dot (as the CLI's `--no-rulings` and `--dash 3,2`).
#[test]
fn the_export_menu_leaves_the_rulings_out_and_dashes_the_creases() {
    let dir = std::env::temp_dir().join(format!("cf-gui-export-opts-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let mut h = common::harness_with(state::default_design(), false);
    let on_rulings = |t: &str| t.matches("\r\n  8\r\nRULINGS\r\n").count();
    let with = dir.join("with.dxf");
    common::export_via_menu(&mut h, ExportKind::Dxf, &with);
    assert!(on_rulings(&std::fs::read_to_string(&with).unwrap()) > 50);
    // Both toggles are in File ▸ Export.
    for label in [
        curvefold_gui::app::EXPORT_RULINGS,
        curvefold_gui::app::EXPORT_DASHED,
    ] {
        use egui_kittest::kittest::Queryable;
        h.get_by_label("File").click();
        h.run();
        h.get_by_label("Export").click();
        h.run();
        h.get_by_label(label).click();
        h.run();
        h.key_press(egui::Key::Escape);
        h.run();
    }
    let o = h.state().state.export;
    assert!(!o.rulings && o.dashed, "{o:?}");
    let without = dir.join("without.dxf");
    common::export_via_menu(&mut h, ExportKind::Dxf, &without);
    let text = std::fs::read_to_string(&without).unwrap();
    assert_eq!(on_rulings(&text), 0);
    assert!(text.contains("\r\nVALLEY\r\n"));
    let svg_path = dir.join("dashed.svg");
    common::export_via_menu(&mut h, ExportKind::Svg, &svg_path);
    let svg = std::fs::read_to_string(&svg_path).unwrap();
    assert!(!svg.contains("id=\"rulings\""), "rulings layer written");
    let layer = |id: &str| {
        let g = svg.find(&format!("<g id=\"{id}\"")).unwrap();
        svg[g..g + svg[g..].find('>').unwrap()].to_string()
    };
    assert!(layer("valley").contains("stroke-dasharray=\"3 2\""));
    assert!(layer("mountain").contains("stroke-dasharray=\"3 2 0.6 2\""));
    let _ = std::fs::remove_dir_all(&dir);
}
