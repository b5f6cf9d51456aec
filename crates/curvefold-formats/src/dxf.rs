//! DXF crease pattern at true size (mm), for cutters, plotters and CAD: one `LINE` per edge
//! on the layers `CUT` (the sheet's boundary), `MOUNTAIN`, `VALLEY` and `RULINGS`, with the
//! same assignment as the SVG ([`crate::fold::assignment`]: a crease edge is `VALLEY` when
//! it is folded as a valley as seen in the drawing, the sheet's front, `MOUNTAIN`
//! otherwise). Written with the `dxf` crate as an
//! ASCII DXF of AutoCAD 2000 (the first version with `$INSUNITS`, set to millimetres).
//!
//! DXF's y axis points up, the sheet's down: a point (x, y) of the sheet is written as
//! (x, height − y), so the drawing looks like the SVG and its origin is the sheet's
//! bottom-left corner.

use crate::FormatError;
use crate::fold::assignment;
use ::dxf::entities::{Entity, EntityType, Line};
use ::dxf::enums::{AcadVersion, DrawingUnits, Units};
use ::dxf::tables::Layer;
use ::dxf::{Color, Drawing, Point};
use curvefold_engine::model::{Edge, EdgeKind, Model};

/// The layers: name and AutoCAD colour index (7 white/black, 1 red, 5 blue, 8 grey).
pub const LAYERS: [(&str, u8); 4] = [("CUT", 7), ("MOUNTAIN", 1), ("VALLEY", 5), ("RULINGS", 8)];

/// The layer of an edge.
pub fn layer(e: &Edge) -> &'static str {
    match (e.kind, assignment(e)) {
        (EdgeKind::Boundary, _) => "CUT",
        (EdgeKind::Ruling(_), _) => "RULINGS",
        (EdgeKind::Crease, "V") => "VALLEY",
        (EdgeKind::Crease, _) => "MOUNTAIN",
    }
}

/// The DXF drawing of the crease pattern.
pub fn drawing(model: &Model) -> Drawing {
    let mut d = Drawing::new();
    d.header.version = AcadVersion::R2000;
    d.header.default_drawing_units = Units::Millimeters;
    d.header.drawing_units = DrawingUnits::Metric;
    for (name, colour) in LAYERS {
        d.add_layer(Layer {
            name: name.into(),
            color: Color::from_index(colour),
            ..Default::default()
        });
    }
    let h = model.sheet.h;
    for e in &model.edges {
        let (Some(p), Some(q)) = (
            model.vertices_2d.get(e.v[0] as usize),
            model.vertices_2d.get(e.v[1] as usize),
        ) else {
            continue;
        };
        let mut ent = Entity::new(EntityType::Line(Line::new(
            Point::new(p.x, h - p.y, 0.0),
            Point::new(q.x, h - q.y, 0.0),
        )));
        ent.common.layer = layer(e).into();
        d.add_entity(ent);
    }
    d
}

/// The DXF file bytes (ASCII) of the crease pattern.
pub fn to_bytes(model: &Model) -> Result<Vec<u8>, FormatError> {
    let mut out = Vec::new();
    drawing(model)
        .save(&mut out)
        .map_err(|e| FormatError::new("DXF export", "", e.to_string()))?;
    Ok(out)
}
