//! SVG crease pattern at true size (mm), for cutters and plotters: a group per layer
//! (`cut` = sheet outline, `mountain`, `valley`, `rulings`), Origami Simulator's colours
//! (black boundary, red mountain, blue valley, grey rulings). Mountain and valley are as
//! seen on the page (the sheet's front, [`curvefold_engine::model::Assignment`]): printed
//! and folded as marked, the sheet takes the model's shape, not its mirror image.

use crate::fold::assignment;
use curvefold_engine::model::{EdgeKind, Model};
use std::fmt::Write;

/// SVG export options.
#[derive(Clone, Debug, PartialEq)]
pub struct SvgOptions {
    /// Include the rulings layer.
    pub rulings: bool,
    /// Dash and gap lengths (mm) for crease lines; `None` draws them solid.
    pub dash: Option<(f64, f64)>,
    /// Stroke width, mm.
    pub stroke: f64,
}

impl Default for SvgOptions {
    fn default() -> Self {
        Self {
            rulings: true,
            dash: None,
            stroke: 0.3,
        }
    }
}

/// The SVG document of the crease pattern.
pub fn to_string(model: &Model, opt: &SvgOptions) -> String {
    let (w, h) = (model.sheet.w, model.sheet.h);
    let mut s = String::new();
    let _ = writeln!(
        s,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}mm\" height=\"{h}mm\" viewBox=\"0 0 {w} {h}\">"
    );
    type Pick = fn(EdgeKind, &str) -> bool;
    let layers: [(&str, &str, Pick); 4] = [
        ("rulings", "#999999", |k, _| {
            matches!(k, EdgeKind::Ruling(_))
        }),
        ("valley", "#0000ff", |k, a| {
            k == EdgeKind::Crease && a == "V"
        }),
        ("mountain", "#ff0000", |k, a| {
            k == EdgeKind::Crease && a != "V"
        }),
        ("cut", "#000000", |k, _| k == EdgeKind::Boundary),
    ];
    for (name, colour, pick) in layers {
        if name == "rulings" && !opt.rulings {
            continue;
        }
        let dash = match (name, opt.dash) {
            ("valley" | "mountain", Some((d, g))) => format!(" stroke-dasharray=\"{d} {g}\""),
            _ => String::new(),
        };
        let _ = writeln!(
            s,
            "  <g id=\"{name}\" inkscape:label=\"{name}\" inkscape:groupmode=\"layer\" xmlns:inkscape=\"http://www.inkscape.org/namespaces/inkscape\" stroke=\"{colour}\" stroke-width=\"{}\" fill=\"none\"{dash}>",
            opt.stroke
        );
        for e in &model.edges {
            let a = assignment(e);
            if !pick(e.kind, a) {
                continue;
            }
            let p = model.vertices_2d[e.v[0] as usize];
            let q = model.vertices_2d[e.v[1] as usize];
            let _ = writeln!(
                s,
                "    <line x1=\"{:.6}\" y1=\"{:.6}\" x2=\"{:.6}\" y2=\"{:.6}\"/>",
                p.x, p.y, q.x, q.y
            );
        }
        s.push_str("  </g>\n");
    }
    s.push_str("</svg>\n");
    s
}
