//! SVG crease pattern at true size (mm), for cutters and plotters: a group per layer
//! (`cut` = sheet outline, `mountain`, `valley`, `rulings`), Origami Simulator's colours
//! (black boundary, red mountain, blue valley, grey rulings). The `cut` layer is
//! [`SvgOptions::outline`] when given (the sheet minus its trims, [`crate::cut_outline`]:
//! what the CLI writes), else the model's boundary edges. Mountain and valley are as
//! seen on the page (the sheet's front, [`curvefold_engine::model::Assignment`]): printed
//! and folded as marked, the sheet takes the model's shape, not its mirror image.
//!
//! # Chains
//!
//! Each layer's edges are written as maximal chains, so a crease sampled every few mm is one
//! stroke (its dashes run on across its vertices, and a cutter starts and stops once), not
//! one `<line>` per edge: an open chain is a `<polyline>` (n edges, n + 1 points), a closed
//! one of three or more edges a `<polygon>` (n edges, n points, the last joined to the
//! first). Every edge of the layer is in exactly one chain, as it is in the model (same
//! end points, written with 6 decimals); none is added.
//!
//! The rule ([`chains`]): two edges of a layer are consecutive in a chain when they share a
//! vertex (the same vertex of the model: twin vertices at one point, a seam of the mesh,
//! are not joined), are of the same [`EdgeKind`] (a ruling's side included) and, except on
//! the `cut` layer, of the same crease ([`curvefold_engine::model::Edge::crease`]), and
//! that vertex has exactly these two edges of that kind and crease. A chain ends where a
//! vertex has one, or three or more, such edges: a chain never branches, and every chain
//! through a vertex of degree three or more ends there. The sheet's outline (and a trim's
//! cut) chains whatever crease its edges come from, so an untrimmed sheet's outline is one
//! polygon. Chains are written in the order of their lowest-numbered edge in the model,
//! each running in that edge's direction (a closed one starting at it): the model's order
//! decides, so the file is stable.

use crate::fold::assignment;
use curvefold_engine::model::{Edge, EdgeKind, Model, VertexId};
use curvefold_engine::{DVec2, Side};
use std::collections::HashMap;
use std::fmt::Write;

/// SVG export options.
#[derive(Clone, Debug, PartialEq)]
pub struct SvgOptions {
    /// Include the rulings layer.
    pub rulings: bool,
    /// Dash and gap lengths (mm) for crease lines, as origami diagrams draw them: valley
    /// folds dashed (dash, gap), mountain folds dash-dot (dash, gap, [`mountain_dot`], gap),
    /// so the two differ in black and white too; `None` draws them solid (told apart by
    /// colour only).
    pub dash: Option<(f64, f64)>,
    /// Stroke width, mm.
    pub stroke: f64,
    /// The `cut` layer: this closed polygon of the sheet (mm), one `<polygon>`
    /// ([`crate::cut_outline`]: the sheet minus its trims, from the design); `None`: the
    /// model's boundary edges, chained.
    pub outline: Option<Vec<DVec2>>,
}

impl Default for SvgOptions {
    fn default() -> Self {
        Self {
            rulings: true,
            dash: None,
            stroke: 0.3,
            outline: None,
        }
    }
}

/// The dot of a mountain fold's dash-dot pattern for dashes `dash` mm long: a fifth of the
/// dash, mm.
pub fn mountain_dot(dash: f64) -> f64 {
    dash / 5.0
}

/// A chain of edges: its vertices in order and whether its last vertex joins its first.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Chain {
    /// Vertex ids, in order: n + 1 for an open chain of n edges, n for a closed one.
    pub vertices: Vec<VertexId>,
    /// Closed: the last vertex is joined to the first (three or more edges).
    pub closed: bool,
}

/// What edges must share to be consecutive in a chain: kind (a ruling's side included)
/// and, but on the boundary, crease.
fn chain_key(e: &Edge) -> (u8, u16) {
    match e.kind {
        EdgeKind::Boundary => (0, 0),
        EdgeKind::Crease => (1, e.crease),
        EdgeKind::Ruling(Side::Left) => (2, e.crease),
        EdgeKind::Ruling(Side::Right) => (3, e.crease),
        EdgeKind::Flat => (4, e.crease),
    }
}

/// The maximal chains of `model`'s edges `edges` (indices into [`Model::edges`], all of one
/// layer), by the rule of the [module documentation](self): every edge in exactly one
/// chain, chains in the order of their first edge in `edges`.
pub fn chains(model: &Model, edges: &[usize]) -> Vec<Chain> {
    let edge = |i: usize| &model.edges[edges[i]];
    // The edges (positions in `edges`) at each vertex, per key.
    let mut at: HashMap<((u8, u16), VertexId), Vec<usize>> = HashMap::new();
    for i in 0..edges.len() {
        let e = edge(i);
        for v in e.v {
            at.entry((chain_key(e), v)).or_default().push(i);
        }
    }
    let mut used = vec![false; edges.len()];
    // The unused edge that continues the chain from edge `from` through its vertex `v`.
    let next = |used: &[bool], from: usize, v: VertexId| -> Option<usize> {
        match at[&(chain_key(edge(from)), v)][..] {
            [a, b] => {
                let other = if a == from { b } else { a };
                (other != from && !used[other]).then_some(other)
            }
            _ => None,
        }
    };
    let far = |i: usize, v: VertexId| {
        let [a, b] = edge(i).v;
        if a == v { b } else { a }
    };
    // The vertices after `v` on the walk from edge `from` through `v`, marking the edges.
    let walk = |used: &mut [bool], from: usize, v: VertexId| {
        let (mut e, mut v, mut seen) = (from, v, Vec::new());
        while let Some(n) = next(used, e, v) {
            used[n] = true;
            v = far(n, v);
            e = n;
            seen.push(v);
        }
        seen
    };
    let mut out = Vec::new();
    for first in 0..edges.len() {
        if used[first] {
            continue;
        }
        used[first] = true;
        let [a, b] = edge(first).v;
        // Forward from the first edge's end (round a loop back to its start)...
        let mut forward = vec![a, b];
        forward.extend(walk(&mut used, first, b));
        // ... then backward from its start.
        let mut backward = walk(&mut used, first, a);
        let count = forward.len() - 1 + backward.len();
        backward.reverse();
        backward.extend(forward);
        let mut vertices = backward;
        let closed = count >= 3 && vertices.first() == vertices.last();
        if closed {
            vertices.pop();
        }
        out.push(Chain { vertices, closed });
    }
    out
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
            ("valley", Some((d, g))) => format!(" stroke-dasharray=\"{d} {g}\""),
            ("mountain", Some((d, g))) => {
                format!(" stroke-dasharray=\"{d} {g} {} {g}\"", mountain_dot(d))
            }
            _ => String::new(),
        };
        let _ = writeln!(
            s,
            "  <g id=\"{name}\" inkscape:label=\"{name}\" inkscape:groupmode=\"layer\" xmlns:inkscape=\"http://www.inkscape.org/namespaces/inkscape\" stroke=\"{colour}\" stroke-width=\"{}\" fill=\"none\"{dash}>",
            opt.stroke
        );
        if let (Some(outline), "cut") = (&opt.outline, name) {
            write_points(&mut s, "polygon", outline.iter().copied());
            s.push_str("  </g>\n");
            continue;
        }
        let edges: Vec<usize> = (0..model.edges.len())
            .filter(|&i| {
                let e = &model.edges[i];
                pick(e.kind, assignment(e))
            })
            .collect();
        for chain in chains(model, &edges) {
            let element = if chain.closed { "polygon" } else { "polyline" };
            let points = chain
                .vertices
                .iter()
                .map(|&v| model.vertices_2d[v as usize]);
            write_points(&mut s, element, points);
        }
        s.push_str("  </g>\n");
    }
    s.push_str("</svg>\n");
    s
}

/// One `<polyline>` or `<polygon>` (`element`) through `points`, 6 decimals.
fn write_points(s: &mut String, element: &str, points: impl Iterator<Item = DVec2>) {
    let _ = write!(s, "    <{element} points=\"");
    for (k, p) in points.enumerate() {
        let sep = if k == 0 { "" } else { " " };
        let _ = write!(s, "{sep}{:.6},{:.6}", p.x, p.y);
    }
    s.push_str("\"/>\n");
}

#[cfg(test)]
mod tests {
    use super::*;
    use curvefold_engine::model::Assignment;
    use curvefold_engine::{Design, build};

    /// The edges of `model` for which `pick` holds.
    fn picked(model: &Model, pick: impl Fn(&Edge) -> bool) -> Vec<usize> {
        (0..model.edges.len())
            .filter(|&i| pick(&model.edges[i]))
            .collect()
    }

    fn edge_count(chains: &[Chain]) -> usize {
        chains
            .iter()
            .map(|c| c.vertices.len() - usize::from(!c.closed))
            .sum()
    }

    #[test]
    fn a_vertex_of_degree_three_ends_every_chain_through_it() {
        let mut m = build(&Design::default(), 0.0).unwrap();
        let mut p = picked(&m, |e| e.kind == EdgeKind::Crease && e.crease == 0);
        let one = chains(&m, &p);
        assert_eq!(one.len(), 1);
        assert!(!one[0].closed);
        assert_eq!(one[0].vertices.len(), p.len() + 1);
        // A spur of the same crease from its middle vertex to a vertex off it.
        let v = one[0].vertices[one[0].vertices.len() / 2];
        let other = (0..m.vertices_2d.len() as VertexId)
            .find(|&c| !one[0].vertices.contains(&c))
            .unwrap();
        m.edges.push(Edge {
            v: [v, other],
            kind: EdgeKind::Crease,
            fold_angle: 0.1,
            assignment: Assignment::Mountain,
            crease: 0,
        });
        p.push(m.edges.len() - 1);
        let three = chains(&m, &p);
        assert_eq!(three.len(), 3, "{three:?}");
        for c in &three {
            assert!(!c.closed);
            assert!(c.vertices.first() == Some(&v) || c.vertices.last() == Some(&v));
        }
        assert_eq!(edge_count(&three), p.len());
        assert_eq!(three, chains(&m, &p), "deterministic");
    }

    #[test]
    fn chains_join_only_edges_of_one_crease_and_kind() {
        let mut m = build(&Design::default(), 0.0).unwrap();
        let p = picked(&m, |e| e.kind == EdgeKind::Crease && e.crease == 0);
        // The second half of the crease's edges counted as another crease.
        let one = chains(&m, &p);
        let half = &one[0].vertices[one[0].vertices.len() / 2..];
        for &i in &p {
            if half.contains(&m.edges[i].v[0]) && half.contains(&m.edges[i].v[1]) {
                m.edges[i].crease = 1;
            }
        }
        let two = chains(&m, &p);
        assert_eq!(two.len(), 2, "{two:?}");
        assert_eq!(edge_count(&two), p.len());
        // Rulings of the two sides meet on the crease but are not joined.
        let rulings = picked(&m, |e| matches!(e.kind, EdgeKind::Ruling(_)));
        assert!(chains(&m, &rulings).iter().all(|c| c.vertices.len() == 2));
    }

    #[test]
    fn the_outline_is_one_closed_chain() {
        let m = build(&Design::default(), 0.0).unwrap();
        let b = picked(&m, |e| e.kind == EdgeKind::Boundary);
        let c = chains(&m, &b);
        assert_eq!(c.len(), 1);
        assert!(c[0].closed);
        assert_eq!(c[0].vertices.len(), b.len());
        let svg = to_string(&m, &SvgOptions::default());
        let cut = &svg[svg.find("id=\"cut\"").unwrap()..];
        assert_eq!(cut.matches("<polygon points=\"").count(), 1);
        assert_eq!(svg.matches("<line").count(), 0);
    }
}
