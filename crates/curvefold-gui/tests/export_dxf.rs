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
