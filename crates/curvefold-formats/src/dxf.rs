//! DXF crease pattern at true size (mm), for cutters, plotters and CAD, on the layers `CUT`
//! (the sheet's boundary, or the design's outline, [`to_string_with`]), `MOUNTAIN`, `VALLEY`
//! and `RULINGS`, with the same assignment as the SVG ([`crate::fold::assignment`]: a crease
//! edge is `VALLEY` when it is folded as a valley as seen in the drawing, the sheet's front,
//! `MOUNTAIN` otherwise). Each layer's edges are written as the SVG's chains
//! ([`crate::svg::chains`]): a chain of one edge as a `LINE`, a longer one as a `POLYLINE`
//! (closed where the chain is), so the sheet's outline is one closed polyline that a laser
//! cutter's software can offset for the kerf and order inside-first, and a crease is one
//! path (the file used to hold one `LINE` per edge: 244 loose segments for the outline of
//! fig10d-trimmed).
//!
//! DXF's y axis points up, the sheet's down: a point (x, y) of the sheet is written as
//! (x, height − y), so the drawing looks like the SVG and its origin is the sheet's
//! bottom-left corner.
//!
//! # Version: AutoCAD R12 (`AC1009`), written here as text
//!
//! R12 is the DXF that laser-cutter, plotter and CNC software accepts most widely, and
//! every CAD reader still reads it. It needs no handles, owners, `BLOCK_RECORD`s or
//! `OBJECTS` dictionaries, where an R2000 file is only valid with all of them consistent
//! (the `dxf` crate's R2000 output had table heads without handles and no `BLOCKS`; its R12
//! output had R2000 tables and an entry ezdxf could not read), so the file is written here
//! directly: group code / value line pairs, CRLF. A crease pattern needs nothing that R12
//! lacks (only `LINE`s and `POLYLINE`s on coloured layers) but an official unit, see
//! `$INSUNITS` below.
//!
//! The file has the sections and tables of an R12 file as ezdxf writes one, in their order
//! (ezdxf's audit of it finds nothing to fix):
//! - `HEADER`: `$ACADVER` AC1009; `$EXTMIN`/`$EXTMAX` the bounds of the lines drawn (the
//!   sheet, or what its trims leave), `$LIMMIN`/`$LIMMAX` the sheet, (0, 0)–(width,
//!   height); `$HANDLING` 0 (no handles);
//!   decimal units (`$LUNITS` 2). R12 has no unit variable: `$MEASUREMENT` 1 (metric) and
//!   `$INSUNITS` 4 (mm) are R2000 variables, written anyway for the readers that look for
//!   them in any version (ezdxf and the `dxf` crate do); readers skip header variables they
//!   do not know.
//! - `TABLES`: `VPORT` (`*ACTIVE`, viewing the sheet), `LTYPE` (`CONTINUOUS`), `LAYER`
//!   (`0` and the four layers with their colours, [`LAYERS`]), `STYLE` (`STANDARD`),
//!   `VIEW`, `UCS` (empty), `APPID` (`ACAD`), `DIMSTYLE` (empty).
//! - `BLOCKS`: the empty `$MODEL_SPACE` and `$PAPER_SPACE` blocks of an R12 file.
//! - `ENTITIES`: the `LINE`s and `POLYLINE`s (each with its `VERTEX`es and `SEQEND`),
//!   colour by layer; then `EOF`.
//!
//! Coordinates are written with 9 decimals (no exponent); a non-finite one is an error.

use crate::FormatError;
use crate::fold::assignment;
use curvefold_engine::DVec2;
use curvefold_engine::model::{Edge, EdgeKind, Model};
use std::fmt::Write as _;

/// The layers: name and AutoCAD colour index (7 white/black, 1 red, 5 blue, 8 grey).
pub const LAYERS: [(&str, u8); 4] = [("CUT", 7), ("MOUNTAIN", 1), ("VALLEY", 5), ("RULINGS", 8)];

/// The DXF version written (`$ACADVER`): R12.
pub const VERSION: &str = "AC1009";

/// The layer of an edge: none for a line inside a face ([`EdgeKind::Flat`]), which is
/// neither cut nor folded.
pub fn layer(e: &Edge) -> Option<&'static str> {
    match (e.kind, assignment(e)) {
        (EdgeKind::Boundary, _) => Some("CUT"),
        (EdgeKind::Ruling(_), _) => Some("RULINGS"),
        (EdgeKind::Crease, "V") => Some("VALLEY"),
        (EdgeKind::Crease, _) => Some("MOUNTAIN"),
        (EdgeKind::Flat, _) => None,
    }
}

/// A real number as DXF text: 9 decimals at most, at least one, no exponent, no `-0`.
fn real(v: f64) -> String {
    let s = format!("{v:.9}");
    let s = s.trim_end_matches('0');
    let s = if s.ends_with('.') {
        format!("{s}0")
    } else {
        s.to_owned()
    };
    if s == "-0.0" { "0.0".to_owned() } else { s }
}

/// DXF text being written: one group code / value pair per two lines.
struct Out(String);

impl Out {
    fn pair(&mut self, code: u16, value: impl std::fmt::Display) {
        let _ = write!(self.0, "{code:>3}\r\n{value}\r\n");
    }

    fn pairs(&mut self, pairs: &[(u16, &str)]) {
        for &(code, value) in pairs {
            self.pair(code, value);
        }
    }

    /// A point: x with `code`, y with `code + 10`, and z = 0 with `code + 20` if `z`.
    fn point(&mut self, code: u16, x: f64, y: f64, z: bool) {
        self.pair(code, real(x));
        self.pair(code + 10, real(y));
        if z {
            self.pair(code + 20, "0.0");
        }
    }

    fn section(&mut self, name: &str) {
        self.pairs(&[(0, "SECTION"), (2, name)]);
    }

    /// A table with `entries` entries; its entries follow, then [`Out::end_table`].
    fn table(&mut self, name: &str, entries: usize) {
        self.pairs(&[(0, "TABLE"), (2, name)]);
        self.pair(70, entries);
    }

    fn end_table(&mut self) {
        self.pair(0, "ENDTAB");
    }
}

/// The DXF text (R12, ASCII, CRLF) of the crease pattern, the `CUT` layer made of the
/// model's boundary edges ([`to_string_with`] with no outline).
pub fn to_string(model: &Model) -> Result<String, FormatError> {
    to_string_with(model, None)
}

/// The DXF text of the crease pattern with the `CUT` layer `outline` when given: that
/// closed polygon of the sheet as one closed `POLYLINE` ([`crate::cut_outline`]: the sheet
/// minus its trims, from the design); without it the model's boundary edges, chained.
pub fn to_string_with(model: &Model, outline: Option<&[DVec2]>) -> Result<String, FormatError> {
    to_string_with_rulings(model, outline, true)
}

/// [`to_string_with`], with the `RULINGS` layer's lines or without them (`rulings` false:
/// the layer stays in the table, empty; a laser cutter is sent only what it cuts and
/// scores).
pub fn to_string_with_rulings(
    model: &Model,
    outline: Option<&[DVec2]>,
    rulings: bool,
) -> Result<String, FormatError> {
    let (w, h) = (model.sheet.w, model.sheet.h);
    if !(w.is_finite() && h.is_finite()) {
        return Err(FormatError::new(
            "DXF export",
            "",
            format!("sheet {w} × {h} mm"),
        ));
    }
    // The paths drawn: (layer, points on the drawing, closed).
    let mut paths: Vec<(&str, Vec<[f64; 2]>, bool)> = Vec::new();
    let on_drawing = |what: &dyn Fn() -> String, p: DVec2| {
        let a = [p.x, h - p.y];
        if a.iter().all(|c| c.is_finite()) {
            Ok(a)
        } else {
            Err(FormatError::new(
                "DXF export",
                what(),
                "a vertex is not finite",
            ))
        }
    };
    for (name, _) in LAYERS {
        if (outline.is_some() && name == "CUT") || (!rulings && name == "RULINGS") {
            continue;
        }
        let edges: Vec<usize> = (0..model.edges.len())
            .filter(|&i| layer(&model.edges[i]) == Some(name))
            .filter(|&i| {
                let v = model.edges[i].v;
                v.iter().all(|&v| (v as usize) < model.vertices_2d.len())
            })
            .collect();
        for c in crate::svg::chains(model, &edges) {
            let points = (c.vertices.iter())
                .map(|&v| on_drawing(&|| format!("vertex {v}"), model.vertices_2d[v as usize]))
                .collect::<Result<Vec<_>, _>>()?;
            paths.push((name, points, c.closed));
        }
    }
    if let Some(o) = outline {
        let points = (o.iter().enumerate())
            .map(|(i, &p)| on_drawing(&|| format!("outline point {i}"), p))
            .collect::<Result<Vec<_>, _>>()?;
        paths.push(("CUT", points, true));
    }

    // The drawing's extents: the bounds of its lines (the sheet with nothing drawn).
    let ends = paths.iter().flat_map(|(_, points, _)| points);
    let (lo, hi) = ends.fold(
        ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]),
        |(lo, hi), p| {
            (
                [lo[0].min(p[0]), lo[1].min(p[1])],
                [hi[0].max(p[0]), hi[1].max(p[1])],
            )
        },
    );
    let (lo, hi) = if lo[0] <= hi[0] {
        (lo, hi)
    } else {
        ([0.0, 0.0], [w, h])
    };
    let mut o = Out(String::with_capacity(4096 + 120 * model.edges.len()));
    o.section("HEADER");
    o.pairs(&[(9, "$ACADVER"), (1, VERSION), (9, "$INSBASE")]);
    o.point(10, 0.0, 0.0, true);
    o.pair(9, "$EXTMIN");
    o.point(10, lo[0], lo[1], true);
    o.pair(9, "$EXTMAX");
    o.point(10, hi[0], hi[1], true);
    o.pair(9, "$LIMMIN");
    o.point(10, 0.0, 0.0, false);
    o.pair(9, "$LIMMAX");
    o.point(10, w, h, false);
    o.pairs(&[
        (9, "$LUNITS"),
        (70, "2"),
        (9, "$HANDLING"),
        (70, "0"),
        (9, "$MEASUREMENT"),
        (70, "1"),
        (9, "$INSUNITS"),
        (70, "4"),
        (0, "ENDSEC"),
    ]);

    o.section("TABLES");
    // The view at opening: the sheet, with a margin of 5 % of its height.
    o.table("VPORT", 1);
    o.pairs(&[(0, "VPORT"), (2, "*ACTIVE"), (70, "0")]);
    o.point(10, 0.0, 0.0, false); // lower-left and upper-right corners on the screen
    o.point(11, 1.0, 1.0, false);
    o.point(12, 0.5 * w, 0.5 * h, false); // view centre
    o.point(13, 0.0, 0.0, false); // snap base, snap spacing, grid spacing
    o.point(14, 1.0, 1.0, false);
    o.point(15, 10.0, 10.0, false);
    o.pairs(&[(16, "0.0"), (26, "0.0"), (36, "1.0")]); // view direction: from +z
    o.point(17, 0.0, 0.0, true); // target
    o.pair(40, real(1.05 * h.max(f64::MIN_POSITIVE))); // view height
    o.pair(41, real(if h > 0.0 { w / h } else { 1.0 })); // aspect ratio
    o.pairs(&[
        (42, "50.0"), // lens, front and back clip, snap rotation, view twist
        (43, "0.0"),
        (44, "0.0"),
        (50, "0.0"),
        (51, "0.0"),
        (71, "0"),   // view mode
        (72, "100"), // circle zoom
        (73, "1"),   // fast zoom
        (74, "1"),   // UCS icon
        (75, "0"),   // snap, grid, snap style, isometric pair
        (76, "0"),
        (77, "0"),
        (78, "0"),
    ]);
    o.end_table();
    o.table("LTYPE", 1);
    o.pairs(&[
        (0, "LTYPE"),
        (2, "CONTINUOUS"),
        (70, "0"),
        (3, "Solid line"),
        (72, "65"),
        (73, "0"),
        (40, "0.0"),
    ]);
    o.end_table();
    o.table("LAYER", 1 + LAYERS.len());
    for (name, colour) in [("0", 7)].into_iter().chain(LAYERS) {
        o.pairs(&[(0, "LAYER"), (2, name), (70, "0")]);
        o.pair(62, colour);
        o.pair(6, "CONTINUOUS");
    }
    o.end_table();
    o.table("STYLE", 1);
    o.pairs(&[
        (0, "STYLE"),
        (2, "STANDARD"),
        (70, "0"),
        (40, "0.0"),
        (41, "1.0"),
        (50, "0.0"),
        (71, "0"),
        (42, "2.5"),
        (3, "txt"),
        (4, ""),
    ]);
    o.end_table();
    for name in ["VIEW", "UCS"] {
        o.table(name, 0);
        o.end_table();
    }
    o.table("APPID", 1);
    o.pairs(&[(0, "APPID"), (2, "ACAD"), (70, "0")]);
    o.end_table();
    o.table("DIMSTYLE", 0);
    o.end_table();
    o.pair(0, "ENDSEC");

    o.section("BLOCKS");
    for name in ["$MODEL_SPACE", "$PAPER_SPACE"] {
        o.pairs(&[(0, "BLOCK"), (8, "0"), (2, name), (70, "0")]);
        o.point(10, 0.0, 0.0, true);
        o.pairs(&[(3, name), (1, ""), (0, "ENDBLK"), (8, "0")]);
    }
    o.pair(0, "ENDSEC");

    o.section("ENTITIES");
    for (layer, points, closed) in paths {
        match &points[..] {
            [a, b] if !closed => {
                o.pairs(&[(0, "LINE"), (8, layer)]);
                o.point(10, a[0], a[1], true);
                o.point(11, b[0], b[1], true);
            }
            _ => {
                // (66: vertices follow; 10/20/30: the polyline's elevation point, zero;
                // 70: 1 closed, 0 open.)
                o.pairs(&[(0, "POLYLINE"), (8, layer), (66, "1")]);
                o.point(10, 0.0, 0.0, true);
                o.pair(70, if closed { "1" } else { "0" });
                for p in &points {
                    o.pairs(&[(0, "VERTEX"), (8, layer)]);
                    o.point(10, p[0], p[1], true);
                }
                o.pairs(&[(0, "SEQEND"), (8, layer)]);
            }
        }
    }
    o.pairs(&[(0, "ENDSEC"), (0, "EOF")]);
    Ok(o.0)
}

/// The DXF file bytes (R12, ASCII) of the crease pattern.
pub fn to_bytes(model: &Model) -> Result<Vec<u8>, FormatError> {
    to_string(model).map(String::into_bytes)
}

/// The DXF file bytes of [`to_string_with`].
pub fn to_bytes_with(model: &Model, outline: Option<&[DVec2]>) -> Result<Vec<u8>, FormatError> {
    to_string_with(model, outline).map(String::into_bytes)
}

/// The DXF file bytes of [`to_string_with_rulings`].
pub fn to_bytes_with_rulings(
    model: &Model,
    outline: Option<&[DVec2]>,
    rulings: bool,
) -> Result<Vec<u8>, FormatError> {
    to_string_with_rulings(model, outline, rulings).map(String::into_bytes)
}

#[cfg(test)]
mod tests {
    use super::real;

    #[test]
    fn reals_are_plain_decimals() {
        assert_eq!(real(200.0), "200.0");
        assert_eq!(real(0.0), "0.0");
        assert_eq!(real(-0.0), "0.0");
        assert_eq!(real(-1e-12), "0.0");
        assert_eq!(real(4.998767233383), "4.998767233");
        assert_eq!(real(1.8e-9), "0.000000002");
        assert_eq!(real(-12.5), "-12.5");
        assert_eq!(real(1e20), "100000000000000000000.0");
    }
}
