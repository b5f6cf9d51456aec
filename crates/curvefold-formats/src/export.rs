//! One entry point for every export of a model, shared by the CLI's `export` and the GUI's
//! Export menu: the formats ([`Format`]), their options ([`ExportOptions`], the CLI's
//! `--no-rulings`, `--dash` and `--thickness`) and the file's bytes ([`to_bytes`]).

use crate::{FormatError, cut_outline, dxf, fold, gltf, mesh, render, svg};
use curvefold_engine::design::Design;
use curvefold_engine::model::Model;

/// The export formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Format {
    /// FOLD 1.2: the crease pattern and the folded form ([`fold`]).
    Fold,
    /// SVG crease pattern at true size ([`svg`]).
    Svg,
    /// DXF (R12) crease pattern in mm with CUT / MOUNTAIN / VALLEY / RULINGS layers
    /// ([`dxf`]).
    Dxf,
    /// Wavefront OBJ of the folded form ([`mesh::obj`]).
    Obj,
    /// Binary STL of the folded form ([`mesh::stl`]).
    Stl,
    /// glTF 2.0 of the folded form, one self-contained `.gltf` ([`gltf`]).
    Gltf,
    /// PNG picture: [`render`]'s (the GUI writes its window's instead).
    Png,
}

impl Format {
    /// Every format, in the GUI's menu order.
    pub const ALL: [Format; 7] = [
        Format::Fold,
        Format::Svg,
        Format::Dxf,
        Format::Obj,
        Format::Stl,
        Format::Gltf,
        Format::Png,
    ];

    /// File-name extension (lower case, without the dot).
    pub fn extension(self) -> &'static str {
        match self {
            Format::Fold => "fold",
            Format::Svg => "svg",
            Format::Dxf => "dxf",
            Format::Obj => "obj",
            Format::Stl => "stl",
            Format::Gltf => "gltf",
            Format::Png => "png",
        }
    }

    /// Short name ("SVG", "glTF" …), as in "Export SVG".
    pub fn name(self) -> &'static str {
        match self {
            Format::Fold => "FOLD",
            Format::Svg => "SVG",
            Format::Dxf => "DXF",
            Format::Obj => "OBJ",
            Format::Stl => "STL",
            Format::Gltf => "glTF",
            Format::Png => "PNG",
        }
    }

    /// What the file holds ("SVG crease pattern", "STL mesh" …).
    pub fn description(self) -> &'static str {
        match self {
            Format::Fold => "FOLD",
            Format::Svg => "SVG crease pattern",
            Format::Dxf => "DXF crease pattern",
            Format::Obj => "OBJ mesh",
            Format::Stl => "STL mesh",
            Format::Gltf => "glTF mesh",
            Format::Png => "PNG picture",
        }
    }

    /// The format of extension `ext` (any case, without the dot).
    pub fn from_extension(ext: &str) -> Option<Format> {
        Format::ALL
            .into_iter()
            .find(|f| f.extension().eq_ignore_ascii_case(ext))
    }

    /// The format a file name's extension says.
    pub fn of_path(path: &std::path::Path) -> Option<Format> {
        Format::from_extension(path.extension()?.to_str()?)
    }

    /// The extensions as a list for messages: ".fold, .svg, …, .gltf or .png".
    pub fn extensions_listed() -> String {
        Self::listed(".")
    }

    /// The formats' names as a list for messages: "fold, svg, …, gltf or png".
    pub fn names_listed() -> String {
        Self::listed("")
    }

    fn listed(prefix: &str) -> String {
        let all: Vec<String> = (Format::ALL.iter())
            .map(|f| format!("{prefix}{}", f.extension()))
            .collect();
        format!(
            "{} or {}",
            all[..all.len() - 1].join(", "),
            all[all.len() - 1]
        )
    }

    /// Whether [`ExportOptions::rulings`] applies (the crease patterns).
    pub fn takes_rulings_option(self) -> bool {
        matches!(self, Format::Svg | Format::Dxf)
    }

    /// Whether [`ExportOptions::dash`] applies.
    pub fn takes_dash(self) -> bool {
        self == Format::Svg
    }

    /// Whether [`ExportOptions::thickness_mm`] applies (the folded meshes).
    pub fn takes_thickness(self) -> bool {
        matches!(self, Format::Obj | Format::Stl | Format::Gltf)
    }
}

/// Options of the exports; each format uses those that apply to it
/// ([`Format::takes_rulings_option`], [`Format::takes_dash`], [`Format::takes_thickness`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExportOptions {
    /// SVG and DXF: write the rulings; off, a laser cutter gets only what it cuts and
    /// scores.
    pub rulings: bool,
    /// SVG: dash and gap of dashed creases, mm (valleys dashed, mountains dash-dot); `None`
    /// draws them solid.
    pub dash: Option<(f64, f64)>,
    /// OBJ, STL and glTF: paper thickness, mm: 0 writes the sheet as a surface, more the
    /// closed solid of [`mesh::solid`] (at most [`mesh::MAX_THICKNESS_MM`]).
    pub thickness_mm: f64,
    /// SVG: line width, mm (more than 0, at most [`MAX_STROKE_MM`]): 0.3 by default; a laser
    /// cutter's driver may want a hairline (0.025 mm, a thousandth of an inch) to cut or
    /// score a line, not engrave it.
    pub stroke_mm: f64,
}

/// Widest SVG line width the exports take, mm.
pub const MAX_STROKE_MM: f64 = 10.0;

impl Default for ExportOptions {
    fn default() -> Self {
        Self {
            rulings: true,
            dash: None,
            thickness_mm: 0.0,
            stroke_mm: svg::SvgOptions::default().stroke,
        }
    }
}

/// An export's file and what to tell its user about it.
#[derive(Clone, Debug, PartialEq)]
pub struct Exported {
    /// The file's bytes.
    pub bytes: Vec<u8>,
    /// Notes, one line each: a thick paper's solid that is not closed, where the model
    /// tears, or that is not a valid solid.
    pub notes: Vec<String>,
    /// Why a thick paper's solid is not a valid solid, where it is not: it is turned inside
    /// out somewhere ([`mesh::Solid::inverted`]) or passes through itself (one of
    /// `notes`; the CLI's `--require-valid` refuses it).
    pub solid_defect: Option<String>,
}

/// The export of `model` in `format` (`design` is the document it was built from: FOLD
/// keeps it, SVG and DXF cut along its outline, the sheet minus its trims, whatever the
/// model's faces cover).
pub fn to_bytes(
    format: Format,
    design: &Design,
    model: &Model,
    opt: &ExportOptions,
) -> Result<Exported, FormatError> {
    let thick = opt.thickness_mm > 0.0;
    if !(opt.thickness_mm >= 0.0 && opt.thickness_mm <= mesh::MAX_THICKNESS_MM) {
        return Err(FormatError::new(
            format!("{} export", format.name()),
            "thickness",
            format!(
                "{} mm is not from 0 to {} mm",
                opt.thickness_mm,
                mesh::MAX_THICKNESS_MM
            ),
        ));
    }
    if !(opt.stroke_mm > 0.0 && opt.stroke_mm <= MAX_STROKE_MM) {
        return Err(FormatError::new(
            format!("{} export", format.name()),
            "line width",
            format!(
                "{} mm is not more than 0 and at most {MAX_STROKE_MM} mm",
                opt.stroke_mm
            ),
        ));
    }
    // The thick paper's solid, made once for the file and its note.
    let solid = (thick && format.takes_thickness()).then(|| mesh::solid(model, opt.thickness_mm));
    let mut notes: Vec<String> = (solid.iter())
        .filter(|s| s.open_edges > 0)
        .map(|s| {
            format!(
                "the solid is not closed: {} edge(s) open, where the model's faces do not meet edge to edge (it tears)",
                s.open_edges
            )
        })
        .collect();
    // (A solid that passes through itself, or is inside out near a sheet corner of fig10d at
    // 0.3 mm, was written without a word: 3D printing and CAD need it to be told.)
    let defects: Vec<String> = solid.iter().flat_map(|s| {
        let inverted = s.inverted.map(|x| {
            format!(
                "the {} mm solid is turned inside out near ({:.1}, {:.1}, {:.1}) mm (a face narrower than the thickness meets a sharp fold, and the offsets of its two sides cross over it): use thinner paper, or let the slicer or CAD program repair it",
                opt.thickness_mm, x.x, x.y, x.z
            )
        });
        let through = s.self_piercing().map(|x| {
            format!(
                "the {} mm solid passes through itself near ({:.1}, {:.1}, {:.1}) mm (its two sides cross where faces narrower than the thickness meet at a sharp fold, or the folded sheet itself does): use thinner paper, or let the slicer or CAD program repair it",
                opt.thickness_mm, x.x, x.y, x.z
            )
        });
        inverted.into_iter().chain(through)
    }).collect();
    let solid_defect = defects.first().cloned();
    notes.extend(defects);
    let bytes = match (format, &solid) {
        (Format::Obj, Some(s)) => s.obj(model).into_bytes(),
        (Format::Stl, Some(s)) => s.stl(),
        (Format::Fold, _) => fold::to_string(design, model).into_bytes(),
        (Format::Svg, _) => svg::to_string(
            model,
            &svg::SvgOptions {
                rulings: opt.rulings,
                dash: opt.dash,
                stroke: opt.stroke_mm,
                outline: cut_outline(design, model),
            },
        )
        .into_bytes(),
        (Format::Dxf, _) => {
            dxf::to_bytes_with_rulings(model, cut_outline(design, model).as_deref(), opt.rulings)?
        }
        (Format::Obj, None) => mesh::obj(model).into_bytes(),
        (Format::Stl, None) => mesh::stl(model),
        (Format::Gltf, s) => gltf::to_string_with(
            model,
            &gltf::GltfOptions {
                thickness_mm: opt.thickness_mm,
            },
            s.as_ref(),
        )?
        .into_bytes(),
        (Format::Png, _) => render::png(model, render::View::Both, 1600)
            .map_err(|e| FormatError::new("PNG export", "", format!("cannot render: {e}")))?,
    };
    Ok(Exported {
        bytes,
        notes,
        solid_defect,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn extensions_name_their_format_in_any_case() {
        for f in Format::ALL {
            assert_eq!(Format::from_extension(f.extension()), Some(f));
            let upper = f.extension().to_ascii_uppercase();
            assert_eq!(Format::from_extension(&upper), Some(f));
            let p = std::path::PathBuf::from(format!("a/b.{upper}"));
            assert_eq!(Format::of_path(&p), Some(f));
        }
        assert_eq!(Format::from_extension("json"), None);
        assert_eq!(Format::of_path(std::path::Path::new("noext")), None);
        assert_eq!(
            Format::extensions_listed(),
            ".fold, .svg, .dxf, .obj, .stl, .gltf or .png"
        );
        assert_eq!(
            Format::names_listed(),
            "fold, svg, dxf, obj, stl, gltf or png"
        );
    }

    /// A thick export of a torn model says its solid is not closed, with the solid's own
    /// count (made once, for the file and the note); a closed one and a sheet say nothing.
    #[test]
    fn a_torn_model_s_solid_is_noted_open() {
        let read = |text: &str| crate::design_json::from_str("x.json", text).unwrap();
        // fig12 folded on to T = 0.3, past its foldable range: its faces part.
        let torn = read(include_str!(
            "../../../examples/fig12-two-creases-one-side.json"
        ));
        let m = curvefold_engine::build(&torn, 0.3).unwrap();
        let open = mesh::solid(&m, 0.3).open_edges;
        assert!(open > 0);
        let thick = ExportOptions {
            thickness_mm: 0.3,
            ..Default::default()
        };
        for f in [Format::Stl, Format::Obj, Format::Gltf] {
            let e = to_bytes(f, &torn, &m, &thick).unwrap();
            // (Then the note that the solid passes through itself, where the faces part.)
            assert!(!e.notes.is_empty(), "{f:?}");
            assert!(
                e.notes[0].contains(&format!("{open} edge(s) open")),
                "{:?}",
                e.notes
            );
            let sheet = to_bytes(f, &torn, &m, &ExportOptions::default()).unwrap();
            assert!(sheet.notes.is_empty());
        }
        let closed = read(include_str!("../../../examples/fig10d.json"));
        let m = curvefold_engine::build(&closed, 0.0).unwrap();
        // (At 0.3 mm two faces at the crease's start are turned over: see the readback
        // tests.)
        let thick = ExportOptions {
            thickness_mm: 0.1,
            ..Default::default()
        };
        assert!(
            to_bytes(Format::Stl, &closed, &m, &thick)
                .unwrap()
                .notes
                .is_empty()
        );
    }

    #[test]
    fn a_thickness_out_of_range_is_refused_by_name() {
        let d = Design::default();
        let m = curvefold_engine::build(&d, 0.0).unwrap();
        for t in [-1.0, f64::NAN, 1e9] {
            let opt = ExportOptions {
                thickness_mm: t,
                ..Default::default()
            };
            let e = to_bytes(Format::Stl, &d, &m, &opt).unwrap_err();
            assert_eq!(e.location, "thickness", "{e}");
        }
        let opt = ExportOptions {
            thickness_mm: 0.3,
            ..Default::default()
        };
        let stl = to_bytes(Format::Stl, &d, &m, &opt).unwrap().bytes;
        assert_eq!(stl, mesh::solid(&m, 0.3).stl());
        assert_eq!(
            to_bytes(Format::Stl, &d, &m, &ExportOptions::default())
                .unwrap()
                .bytes,
            mesh::stl(&m)
        );
    }
}
