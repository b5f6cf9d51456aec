//! FOLD 1.2 export: frame 0 is the crease pattern (2D, mm), `file_frames[0]` the folded
//! form (3D) over the same vertices, edges and faces.
//!
//! # Orientation
//!
//! The front of the sheet is the side its crease pattern shows: with the sheet's y axis
//! down (as on a page, in the SVG and in the original system) that is the −z side of the
//! model's folded form. FOLD wants `faces_vertices` counter-clockwise, with y up: its
//! coordinates are the model's turned by 180° about the x axis and moved up by the sheet's
//! height H, (x, y, z) → (x, H − y, −z) ([`fold_xy`], [`fold_xyz`]), in every frame (the
//! crease pattern, the folded form, an animation's frames). That is a rotation plus a
//! translation, so nothing is mirrored: the crease pattern still shows the front, now the
//! +z side; the sheet's top-left corner is at (0, H); and the faces, counter-clockwise as
//! seen from the front, have positive signed area in `vertices_coords`, their normals
//! (right-hand rule) pointing to +z on the flat sheet. `M` / `V` are the folds as seen
//! from the front: the same as the SVG, DXF and GUI show, and FOLD's own (the normals of a
//! valley's two faces point into each other).
//!
//! Edges: `B` the sheet's boundary, `M` / `V` crease segments (`edges_foldAngle` in degrees,
//! positive for valleys, negative for mountains, as FOLD defines them for these normals), `F` rulings (FOLD wants
//! 0 there: the small bend of the discrete surface at a ruling, in degrees with the same
//! sign, is in `edges_curvefold:bend`). On the flat sheet (T = −1) every fold angle is 0
//! and the creases keep `M` / `V`. curvefold's own data lives under `curvefold:` keys: the
//! design that made the model (so the file re-opens as the same editable design), the
//! folding position, each edge's crease or ruling id and the per-vertex crease values
//! (these are in the design's own coordinates, y down, as the design is).
//!
//! A folded frame whose sheet passes through itself has `selfIntersecting` in its
//! `frame_attributes` (FOLD's attribute); one that is not a valid folded form (rulings
//! cross, the mesh tears, a far side is open, no folded form) or whose faces leave part of
//! the sheet uncovered carries what is wrong, in words, in `curvefold:notes`
//! ([`crate::model_notes`]); a valid frame has neither. The top level's `curvefold:valid`
//! says the same in one boolean, for a script that checks a file before it goes to a cutter.
//! (A torn mesh is written as faces that each fold exactly, with the tear as a slit, and an
//! independent checker of isometry and flatness passes it: only these keys say it is not a
//! folded form.)

use crate::FormatError;
use curvefold_engine::crease::Side;
use curvefold_engine::design::Design;
use curvefold_engine::model::{Assignment, Edge, EdgeKind, Model};
use curvefold_engine::{DVec2, DVec3};
use serde_json::{Value, json};

fn round(v: f64) -> f64 {
    // Keep files stable and readable: 1e-12 mm is far below any meaningful length.
    let r = (v * 1e12).round() / 1e12;
    if r == 0.0 { 0.0 } else { r }
}

/// A crease-pattern point (mm, the sheet's y down) in FOLD's coordinates: (x, H − y) for a
/// sheet of height `h` (module docs, "Orientation").
pub fn fold_xy(p: DVec2, h: f64) -> [f64; 2] {
    [round(p.x), round(h - p.y)]
}

/// A folded point (mm) in FOLD's coordinates: (x, H − y, −z), the model turned by 180°
/// about the x axis (module docs, "Orientation").
pub fn fold_xyz(p: DVec3, h: f64) -> [f64; 3] {
    // `+ 0.0`: no "-0.0" for z = 0.
    [p.x, h - p.y, -p.z + 0.0]
}

/// The FOLD assignment letter of an edge ([`Edge::assignment`]).
pub fn assignment(e: &Edge) -> &'static str {
    match e.assignment {
        Assignment::Boundary => "B",
        Assignment::Mountain => "M",
        Assignment::Valley => "V",
        Assignment::Flat => "F",
    }
}

/// The FOLD document of `model` (built from `design`).
pub fn to_value(design: &Design, model: &Model) -> Value {
    let h = model.sheet.h;
    let coords2: Vec<Value> = (model.vertices_2d.iter())
        .map(|&p| json!(fold_xy(p, h)))
        .collect();
    let coords3: Vec<Value> = (model.vertices_3d.iter())
        .map(|&p| json!(fold_xyz(p, h)))
        .collect();
    let mut ev = Vec::new();
    let mut ea = Vec::new();
    let mut fa = Vec::new();
    let mut bend = Vec::new();
    let mut ids = Vec::new();
    for e in &model.edges {
        // + valley as seen from the front ([`Assignment`]): the engine's angle negated (and
        // the flat sheet's 0 negated is 0, not "-0.0": 96 of fig10d's 317 angles at T = −1).
        let deg = -e.fold_angle.to_degrees() + 0.0;
        ev.push(json!([e.v[0], e.v[1]]));
        ea.push(json!(assignment(e)));
        // FOLD: "zero for flat, unassigned, and border folds": a ruling's small bend (the
        // discrete surface's, not a fold) is in `edges_curvefold:bend` instead.
        let fold = match e.assignment {
            Assignment::Mountain | Assignment::Valley => deg,
            Assignment::Flat | Assignment::Boundary => 0.0,
        };
        fa.push(json!(fold));
        bend.push(json!(if e.assignment == Assignment::Flat {
            deg
        } else {
            0.0
        }));
        let crease = model
            .crease_ids
            .get(e.crease as usize)
            .map(String::as_str)
            .unwrap_or("P");
        ids.push(match e.kind {
            EdgeKind::Boundary => Value::Null,
            EdgeKind::Crease => json!(crease),
            EdgeKind::Ruling(Side::Left) => json!(format!("{crease}:L")),
            EdgeKind::Ruling(Side::Right) => json!(format!("{crease}:R")),
            EdgeKind::Flat => json!(format!("{crease}:F")),
        });
    }
    // Counter-clockwise as seen from the front (the model's −z side, which the crease
    // pattern shows; +z in FOLD's coordinates): the engine's faces reversed.
    let faces: Vec<Value> = (model.faces.iter())
        .map(|f| json!(f.vertices.iter().rev().collect::<Vec<_>>()))
        .collect();
    let c = &model.primary;
    let col = |g: fn(&curvefold_engine::crease::Sample) -> f64| -> Vec<f64> {
        c.samples.iter().map(g).collect()
    };
    let mut creases = json!({
        "P": {
            "s": c.s,
            "vertices": c.vertex_ids.iter().map(|&v| if v == u32::MAX { Value::Null } else { json!(v) }).collect::<Vec<_>>(),
            "k": col(|s| s.k),
            "k2d": col(|s| s.k2d),
            "tau": col(|s| s.tau),
            "alpha": col(|s| s.alpha),
            "dalpha": col(|s| s.dalpha),
            "beta_left": c.beta.iter().map(|b| b.left).collect::<Vec<_>>(),
            "beta_right": c.beta.iter().map(|b| b.right).collect::<Vec<_>>(),
            "crossing_left": c.crossing[0],
            "crossing_right": c.crossing[1],
        }
    });
    for a in &model.creases {
        creases[a.id.as_str()] = json!({
            "s": a.s,
            "vertices": a.vertex_ids.iter().map(|&v| if v == u32::MAX { Value::Null } else { json!(v) }).collect::<Vec<_>>(),
            "tau": a.tau,
            "tau_primary": a.tau_primary,
            "alpha": a.alpha,
            "beta_near": a.beta_near,
            "beta_far": a.beta_far,
            "crossing": a.crossing,
            "far_side_closed": a.closed,
            "far_strips_mirrored": a.far_mirrored,
        });
    }
    // The folded frame: "selfIntersecting" (FOLD's frame attribute) where the folded sheet
    // passes through itself, and what is wrong with it as a folded form.
    // (Tested only where the sheet has a folded form: a torn mesh, or one whose sector
    // angles cannot close, has none to pass through itself, and testing one took seconds
    // on a fuzzed 1 mm coil.)
    let mut attributes = vec!["3D"];
    let has_form = model.closure_miss <= 1e-12 && model.tear_mm <= curvefold_engine::region::WELD;
    if has_form && curvefold_engine::collide::first_piercing(model).is_some() {
        attributes.push("selfIntersecting");
    }
    let pierced = attributes.len() > 1;
    let mut folded = json!({
        "frame_title": "folded form",
        "frame_classes": ["foldedForm"],
        "frame_attributes": attributes,
        "frame_unit": "mm",
        "frame_parent": 0,
        "frame_inherit": true,
        "vertices_coords": coords3,
    });
    let notes = crate::model_notes(design, model);
    let valid = notes.is_empty() && !pierced;
    if !notes.is_empty() {
        folded["curvefold:notes"] = json!(notes);
    }
    json!({
        "file_spec": 1.2,
        "file_creator": concat!("curvefold ", env!("CARGO_PKG_VERSION")),
        "file_classes": ["singleModel"],
        "frame_title": "crease pattern",
        "frame_classes": ["creasePattern"],
        "frame_attributes": ["2D"],
        "frame_unit": "mm",
        "vertices_coords": coords2,
        "edges_vertices": ev,
        "edges_assignment": ea,
        "edges_foldAngle": fa,
        "edges_curvefold:bend": bend,
        "faces_vertices": faces,
        "file_frames": [folded],
        "curvefold:fold": model.fold,
        "curvefold:valid": valid,
        "curvefold:edges_crease": ids,
        "curvefold:creases": creases,
        "curvefold:design": serde_json::to_value(design).unwrap_or(Value::Null),
    })
}

/// The FOLD file text.
pub fn to_string(design: &Design, model: &Model) -> String {
    let mut s = serde_json::to_string(&to_value(design, model)).unwrap_or_default();
    s.push('\n');
    s
}

/// Reads the editable design back from a FOLD file that curvefold wrote.
pub fn design_from_str(file: &str, text: &str) -> Result<Design, FormatError> {
    design_and_fold_from_str(file, text).map(|(d, _)| d)
}

/// Reads the editable design back from a FOLD file that curvefold wrote, with the folding
/// position T its model was written at (`curvefold:fold`, in [−1, 1]), or the positions of
/// an animation's frames.
pub fn design_and_fold_from_str(
    file: &str,
    text: &str,
) -> Result<(Design, WrittenAt), FormatError> {
    let v: Value = serde_json::from_str(text).map_err(|e| {
        FormatError::new(
            file,
            format!("line {} column {}", e.line(), e.column()),
            crate::json_reason(&e, text),
        )
    })?;
    let d = v.get("curvefold:design").ok_or_else(|| {
        FormatError::new(
            file,
            "field curvefold:design",
            "missing: this FOLD file was not written by curvefold, so it holds no editable design",
        )
    })?;
    if !d.is_object() {
        return Err(FormatError::new(
            file,
            "field curvefold:design",
            "is not a JSON object (it holds the design, as a design file does)",
        ));
    }
    // The design's fields are named as paths in this file: under `curvefold:design`.
    let design = crate::design_json::from_str(file, &d.to_string()).map_err(|mut e| {
        e.location = match e.location.strip_prefix("field ") {
            Some(field) => format!("field curvefold:design.{field}"),
            None if e.location.is_empty() => "field curvefold:design".into(),
            None => e.location,
        };
        e
    })?;
    // An animation's top level is its first frame: no one position of the file.
    let animation = (v.get("file_classes").and_then(Value::as_array))
        .is_some_and(|c| c.iter().any(|k| k == "animation"));
    if animation {
        let frames = v.get("file_frames").and_then(Value::as_array);
        let ts: Vec<f64> = (frames.into_iter().flatten())
            .filter_map(|f| f.get("curvefold:fold").and_then(Value::as_f64))
            .filter(|t| (-1.0..=1.0).contains(t))
            .collect();
        return Ok((
            design,
            match (ts.first(), ts.last()) {
                (Some(&first), Some(&last)) => WrittenAt::Motion {
                    frames: ts.len(),
                    first,
                    last,
                },
                _ => WrittenAt::Nowhere,
            },
        ));
    }
    let fold = match v.get("curvefold:fold") {
        None | Some(Value::Null) => WrittenAt::Nowhere,
        Some(t) => match t.as_f64() {
            Some(t) if (-1.0..=1.0).contains(&t) => WrittenAt::Position(t),
            _ => {
                return Err(FormatError::new(
                    file,
                    "field curvefold:fold",
                    format!("{t} is not a folding position in [-1, 1]"),
                ));
            }
        },
    };
    Ok((design, fold))
}

/// Where a file that holds a design says its model was folded ([`design_and_fold_from_str`],
/// [`crate::read_design_and_fold`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum WrittenAt {
    /// Nowhere: a design JSON or the original system's files hold a design only (or a FOLD
    /// file that does not say).
    Nowhere,
    /// A FOLD export of one model at the folding position T, in [−1, 1].
    Position(f64),
    /// A FOLD animation (`curvefold motion`): `frames` models, from T = `first` to `last`.
    Motion {
        /// How many frames say their position.
        frames: usize,
        /// The first frame's T.
        first: f64,
        /// The last frame's T.
        last: f64,
    },
}

impl WrittenAt {
    /// The one folding position the file was written at, where there is one.
    pub fn position(self) -> Option<f64> {
        match self {
            WrittenAt::Position(t) => Some(t),
            _ => None,
        }
    }
}

/// A FOLD animation (`file_classes: ["animation"]`) of the models at successive folding
/// positions: the top level is the crease pattern of the first model, and each model is one
/// `foldedForm` frame. A frame over the same vertices, edges and faces as the first model
/// inherits them (`frame_inherit`) and carries its own flat coordinates under
/// `curvefold:vertices_coords_2d` (the rulings slide across the sheet as T changes); a frame
/// whose mesh differs carries its whole mesh.
pub fn animation(design: &Design, models: &[Model]) -> Value {
    let Some(first) = models.first() else {
        return Value::Null;
    };
    let mut top = to_value(design, first);
    let same_mesh = |m: &Model| {
        m.vertices_2d.len() == first.vertices_2d.len()
            && m.faces.len() == first.faces.len()
            && m.faces
                .iter()
                .zip(&first.faces)
                .all(|(a, b)| a.vertices == b.vertices)
            && m.edges.len() == first.edges.len()
            && m.edges.iter().zip(&first.edges).all(|(a, b)| a.v == b.v)
    };
    let frames: Vec<Value> = models
        .iter()
        .map(|m| {
            let v = to_value(design, m);
            let folded = &v["file_frames"][0];
            let coords3 = folded["vertices_coords"].clone();
            let mut f = json!({
                "frame_title": format!("T = {:.4}", m.fold),
                "frame_classes": ["foldedForm"],
                "frame_attributes": folded["frame_attributes"],
                "frame_unit": "mm",
                "vertices_coords": coords3,
                "edges_foldAngle": v["edges_foldAngle"],
                "curvefold:fold": m.fold,
                "curvefold:vertices_coords_2d": v["vertices_coords"],
            });
            if let Some(notes) = folded.get("curvefold:notes") {
                f["curvefold:notes"] = notes.clone();
            }
            if same_mesh(m) {
                f["frame_parent"] = json!(0);
                f["frame_inherit"] = json!(true);
            } else {
                for key in ["edges_vertices", "edges_assignment", "faces_vertices"] {
                    f[key] = v[key].clone();
                }
            }
            f
        })
        .collect();
    top["file_classes"] = json!(["animation"]);
    top["file_frames"] = Value::Array(frames);
    top
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The flat sheet's fold angles are written 0, not "-0.0" (the engine's 0 negated: 96
    /// of fig10d's 317 at T = −1).
    #[test]
    fn flat_fold_angles_are_written_as_zero() {
        let d: Design = crate::design_json::from_str(
            "fig10d.json",
            include_str!("../../../examples/fig10d.json"),
        )
        .unwrap();
        let m = curvefold_engine::build(&d, -1.0).unwrap();
        let text = to_string(&d, &m);
        let v: Value = serde_json::from_str(&text).unwrap();
        let angles = v["edges_foldAngle"].as_array().unwrap();
        assert!(
            (angles.iter()).all(|a| a.as_f64().is_some_and(|x| x == 0.0 && x.is_sign_positive())),
            "a negative zero is written"
        );
    }

    /// The design's fields are named by their path in the FOLD file, under
    /// `curvefold:design`, as a design JSON's are in that file.
    #[test]
    fn design_errors_name_the_field_under_curvefold_design() {
        let mut design = serde_json::to_value(Design::default()).unwrap();
        design["sheet"]["width"] = serde_json::json!(-5.0);
        let fold = serde_json::json!({"file_spec": 1.2, "curvefold:design": design});
        let e = design_from_str("m.fold", &fold.to_string()).unwrap_err();
        assert_eq!(e.location, "field curvefold:design.sheet.width", "{e}");
        let fold = serde_json::json!({"file_spec": 1.2, "curvefold:design": {"format": "x"}});
        let e = design_from_str("m.fold", &fold.to_string()).unwrap_err();
        assert_eq!(e.location, "field curvefold:design.format", "{e}");
        let fold = serde_json::json!({"file_spec": 1.2, "curvefold:design": "x"});
        let e = design_from_str("m.fold", &fold.to_string()).unwrap_err();
        assert_eq!(e.location, "field curvefold:design", "{e}");
    }
}
