//! The model: the crease pattern (2D), the folded mesh (3D) over the same vertices, edges
//! and faces, and diagnostics. Built from a [`Design`] by [`build`].
//!
//! # Construction (exactly developable by design)
//! The paper computes the 3D crease by integrating the Frenet–Serret equations and attaches
//! the rulings of eqs 3.6–3.7 to it; the quads between consecutive rulings are then only
//! nearly planar (its Table 2). curvefold instead builds the **crease pattern first** and
//! **folds it rigidly**:
//! 1. the 2D crease is integrated from k2D (eq. 3.3 keeps it fixed during the motion), and
//!    sampled at vertices `P_i` evenly spaced in arc length, no further apart than
//!    `sampling.spacing`;
//! 2. the flat rulings at every `P_i` make the paper's angles β (eqs 3.4–3.5) with the
//!    crease tangent, and are cut where they leave the sheet; the crease is continued
//!    straight along its end tangents to the sheet's edge;
//! 3. at the first vertex the two rulings are placed in space by eqs 3.6–3.7 in the start
//!    Frenet frame; then, vertex by vertex, the next crease edge is the direction that makes
//!    the *flat* sector angles with the two rulings already placed (the intersection of two
//!    cones, [`meet_cones`]), and each face is placed as a rigid copy of its flat polygon
//!    ([`Rigid`]), which also places the next pair of rulings.
//!
//! Every face is then planar and congruent to its flat polygon to floating-point precision,
//! every crease vertex is a degree-4 vertex whose angles add up to 2π, and as the sampling
//! is refined the folded crease converges to the Frenet–Serret crease and the rulings to
//! eqs 3.6–3.7 (second order in the spacing; see the tests).

use crate::crease::{
    CreaseFunctions, Frame3, Point2, RulingAngles, Sample, Side, integrate_2d, integrate_frenet,
    ruling_2d,
};
use crate::design::{Design, DesignError};
use crate::rigid::{ConeSolution, Rigid, meet_cones};
use crate::sheet::{ON_BOUNDARY_TOL, Rect};
use glam::{DVec2, DVec3};

/// How close to T = −1 the ruling angles are taken from the limit of eqs 3.4–3.5.
const FLAT_END: f64 = 1e-9;

/// Ruling ends closer than this (mm) to a sheet corner or to the previous ruling's end are
/// aimed exactly at it.
const SNAP_DIST: f64 = 1e-3;
/// Largest turn (radians) of a ruling by that snap.
const SNAP_ANGLE: f64 = 1e-5;

/// Index of a vertex of a model.
pub type VertexId = u32;

/// What an edge of the model is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EdgeKind {
    /// The sheet's boundary.
    Boundary,
    /// A segment of a crease (including its straight continuation to the sheet's edge).
    Crease,
    /// A ruling on the given side of the primary crease.
    Ruling(Side),
}

/// An edge between two vertices.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Edge {
    /// End vertices.
    pub v: [VertexId; 2],
    /// Boundary, crease or ruling.
    pub kind: EdgeKind,
    /// Signed fold angle, radians, in the FOLD convention (positive = valley as seen from
    /// the side the counter-clockwise faces face, +z of the sheet); 0 on the boundary.
    pub fold_angle: f64,
}

/// Where a face lies.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FaceKind {
    /// Between rulings `i` and `i + 1` on `side`.
    Strip(Side, u32),
    /// Between the crease's straight continuation before its first vertex and ruling 0.
    StartCap(Side),
    /// Between the last ruling and the crease's straight continuation after its last vertex.
    EndCap(Side),
}

/// A planar face: its vertices counter-clockwise in the crease pattern (positive signed
/// area in the sheet's coordinates) and its rigid placement.
#[derive(Clone, Debug, PartialEq)]
pub struct Face {
    /// Vertex ids, counter-clockwise.
    pub vertices: Vec<VertexId>,
    /// Which part of the strip it is.
    pub kind: FaceKind,
    /// The isometry that folds it.
    pub placement: Rigid,
}

/// Per-vertex data of the primary crease, as built.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CreaseData {
    /// Arc length of each crease vertex, mm.
    pub s: Vec<f64>,
    /// Parameters (at the model's folding position) at each vertex.
    pub samples: Vec<Sample>,
    /// Ruling angles β at each vertex.
    pub beta: Vec<RulingAngles>,
    /// 2D crease vertices, mm.
    pub points_2d: Vec<DVec2>,
    /// 2D unit tangents.
    pub tangents_2d: Vec<DVec2>,
    /// Folded crease vertices, mm.
    pub points_3d: Vec<DVec3>,
    /// 2D ruling directions (unit) on the left and right side.
    pub rulings_2d: [Vec<DVec2>; 2],
    /// Ruling lengths, mm (to the sheet's edge).
    pub ruling_len: [Vec<f64>; 2],
    /// 3D ruling directions (unit).
    pub rulings_3d: [Vec<DVec3>; 2],
    /// Vertex ids of the crease vertices.
    pub vertex_ids: Vec<VertexId>,
    /// Where the crease's straight continuations meet the sheet's edge (equal to the first
    /// / last vertex when the crease itself ends on the edge).
    pub ends_2d: [DVec2; 2],
}

/// Index of a side in `[left, right]` arrays.
pub fn side_index(side: Side) -> usize {
    match side {
        Side::Left => 0,
        Side::Right => 1,
    }
}

/// A note about something the engine had to do or could not do.
#[derive(Clone, Debug, PartialEq)]
pub struct Diagnostic {
    /// Stable machine-readable code.
    pub code: &'static str,
    /// Human-readable explanation.
    pub message: String,
}

/// The built model.
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    /// The sheet.
    pub sheet: Rect,
    /// Folding-motion position the model was built at.
    pub fold: f64,
    /// Crease-pattern coordinates, mm.
    pub vertices_2d: Vec<DVec2>,
    /// Folded coordinates, mm, for the same vertices.
    pub vertices_3d: Vec<DVec3>,
    /// Edges.
    pub edges: Vec<Edge>,
    /// Faces.
    pub faces: Vec<Face>,
    /// The primary crease as built.
    pub primary: CreaseData,
    /// Diagnostics (fallbacks, clipping, places where the geometry does not exist).
    pub diagnostics: Vec<Diagnostic>,
    /// Largest gap between two cones at a degree-4 vertex, radians: 0 when the folded
    /// form exists everywhere.
    pub closure_miss: f64,
    /// Where on the sheet the largest miss is (a crease vertex), when there is one.
    pub closure_miss_at: Option<DVec2>,
}

/// Why a model could not be built.
#[derive(Clone, Debug, PartialEq)]
pub enum BuildError {
    /// The design has an invalid field.
    Design(DesignError),
    /// The geometry cannot be built (for example the crease lies outside the sheet).
    Geometry(String),
}

impl std::fmt::Display for BuildError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            BuildError::Design(e) => e.fmt(f),
            BuildError::Geometry(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for BuildError {}

impl From<DesignError> for BuildError {
    fn from(e: DesignError) -> Self {
        BuildError::Design(e)
    }
}

/// Builds the model of `design` at folding-motion position `fold` ∈ [−1, 1] (0 = the design).
pub fn build(design: &Design, fold: f64) -> Result<Model, BuildError> {
    design.validate()?;
    if let Some(c) = design.creases.first() {
        return Err(BuildError::Geometry(format!(
            "creases[0] ({}): additional creases are stored in the design but not built by this version yet",
            c.id
        )));
    }
    if !(-1.0..=1.0).contains(&fold) {
        return Err(BuildError::Geometry(format!(
            "fold position {fold} is outside [-1, 1]"
        )));
    }
    let sheet = Rect {
        w: design.sheet.width,
        h: design.sheet.height,
    };
    let p = &design.primary;
    let f = CreaseFunctions::new(p);
    let start = DVec2::from(p.start);
    let mut diagnostics = Vec::new();

    // 1. The in-sheet part of the 2D crease.
    let (s_a, s_b, whole) =
        in_sheet_interval(&f, &sheet, start, p.direction, design.sampling.spacing)?;
    if s_a > 0.0 || s_b < p.length {
        diagnostics.push(Diagnostic {
            code: "crease_clipped",
            message: format!(
                "the primary crease leaves the sheet; only s = {s_a:.3}..{s_b:.3} mm of its {:.3} mm is used",
                p.length
            ),
        });
    }
    let n_int = (((s_b - s_a) / design.sampling.spacing).ceil() as usize).max(1);
    let s: Vec<f64> = (0..=n_int)
        .map(|i| {
            if i == n_int {
                s_b
            } else {
                s_a + (s_b - s_a) * i as f64 / n_int as f64
            }
        })
        .collect();
    let pts: Vec<Point2> = match whole {
        Some(pts) => pts,
        None => integrate_2d(&f, start, p.direction, &s),
    };
    let n = pts.len();
    let points_2d: Vec<DVec2> = pts
        .iter()
        .map(|q| {
            if sheet.inset(q.pos) < ON_BOUNDARY_TOL {
                sheet.snap(q.pos)
            } else {
                q.pos
            }
        })
        .collect();
    // Crease vertices closer together than the boundary tolerance (a crease, or its part
    // on the sheet, shorter than that, or two vertices snapped onto the same edge point)
    // give no direction to fold along.
    if points_2d.windows(2).any(|w| {
        let l = (w[1] - w[0]).length();
        l.is_nan() || l < ON_BOUNDARY_TOL
    }) {
        return Err(BuildError::Geometry(format!(
            "the primary crease's part on the sheet (s = {s_a:.3e}..{s_b:.3e} mm) is too short to sample: lengthen it or move its start point"
        )));
    }
    let tangents_2d: Vec<DVec2> = pts.iter().map(Point2::tangent).collect();

    // 2. Parameters, ruling angles and flat rulings.
    let samples: Vec<Sample> = s.iter().map(|&si| f.sample(si, fold)).collect();
    // At the flat end of the motion (T = −1) eqs 3.4–3.5 are 0/0; their limit as T → −1
    // (α, τ and α′ all scale with 1 + T) is finite, and is what the rulings slide to.
    let beta: Vec<RulingAngles> = if fold < -1.0 + FLAT_END {
        s.iter()
            .map(|&si| f.sample(si, -1.0 + FLAT_END).ruling_angles())
            .collect()
    } else {
        samples.iter().map(Sample::ruling_angles).collect()
    };
    let clamped: u32 = beta.iter().map(|b| b.clamped as u32).sum();
    if clamped > 0 {
        diagnostics.push(Diagnostic {
            code: "beta_clamped",
            message: format!(
                "{clamped} ruling angle(s) needed a fallback (k sin α ≈ 0 or a ruling along the crease)"
            ),
        });
    }
    let mut rulings_2d = [Vec::with_capacity(n), Vec::with_capacity(n)];
    let mut ruling_len = [Vec::with_capacity(n), Vec::with_capacity(n)];
    for side in Side::BOTH {
        let si = side_index(side);
        for i in 0..n {
            let d = ruling_2d(side, beta[i].get(side), tangents_2d[i]);
            let mut d = d;
            let mut len = sheet.ray_exit(points_2d[i], d);
            // A ruling ending a hair's breadth from a sheet corner or from the previous
            // ruling's end would make a sliver face; aim it exactly at that point instead
            // (a turn of at most SNAP_ANGLE), so the sliver becomes a clean triangle.
            let end = points_2d[i] + len * d;
            let mut anchors: Vec<DVec2> = sheet.corners().iter().map(|c| c.1).collect();
            if i > 0 {
                anchors.push(points_2d[i - 1] + ruling_len[si][i - 1] * rulings_2d[si][i - 1]);
            }
            for a in anchors {
                let gap = (a - end).length();
                if gap > 0.0 && gap < SNAP_DIST && len > 0.0 && gap / len < SNAP_ANGLE {
                    let v = a - points_2d[i];
                    d = v / v.length();
                    len = v.length();
                    break;
                }
            }
            rulings_2d[si].push(d);
            ruling_len[si].push(len);
        }
    }
    let ext_start = if sheet.on_boundary(points_2d[0]) {
        points_2d[0]
    } else {
        let d = -tangents_2d[0];
        sheet.snap(points_2d[0] + sheet.ray_exit(points_2d[0], d) * d)
    };
    let ext_end = if sheet.on_boundary(points_2d[n - 1]) {
        points_2d[n - 1]
    } else {
        let d = tangents_2d[n - 1];
        sheet.snap(points_2d[n - 1] + sheet.ray_exit(points_2d[n - 1], d) * d)
    };

    // 3. Fold rigidly, vertex by vertex.
    let frame0 = if s_a == 0.0 {
        Frame3::start(start, p.direction)
    } else {
        integrate_frenet(&f, fold, Frame3::start(start, p.direction), &[s_a])[0]
    };
    let mut points_3d = Vec::with_capacity(n);
    let mut rulings_3d = [Vec::with_capacity(n), Vec::with_capacity(n)];
    for side in Side::BOTH {
        let b = beta[0].get(side);
        rulings_3d[side_index(side)]
            .push(samples[0].ruling_3d(side, b, frame0.t, frame0.n, frame0.b));
    }
    points_3d.push(frame0.x);
    let mut strip_maps: [Vec<Rigid>; 2] = [Vec::with_capacity(n), Vec::with_capacity(n)];
    let mut edge_dirs = Vec::with_capacity(n);
    let mut hint = frame0.t;
    let flat = fold <= -1.0;
    let mut closure_miss = 0.0_f64;
    let mut miss_at: Option<DVec2> = None;
    for i in 0..n - 1 {
        let chord = points_2d[i + 1] - points_2d[i];
        let len = chord.length();
        let a = chord / len;
        let (dl, dr) = (rulings_2d[0][i], rulings_2d[1][i]);
        let (rl, rr) = (rulings_3d[0][i], rulings_3d[1][i]);
        let sol = if flat {
            // The flat end of the motion: every edge stays in the sheet's plane exactly
            // (the cone solve is ill-conditioned there, √ of a rounding error).
            ConeSolution {
                dir: a.extend(0.0),
                miss: 0.0,
            }
        } else {
            meet_cones(rl, a.dot(dl), rr, a.dot(dr), hint)
        };
        if sol.miss > closure_miss {
            closure_miss = sol.miss;
            miss_at = Some(points_2d[i]);
        }
        let e = sol.dir;
        let x = points_3d[i];
        let ml = Rigid::from_frame(points_2d[i], a, dl, x, e, rl);
        let mr = Rigid::from_frame(points_2d[i], a, dr, x, e, rr);
        points_3d.push(x + len * e);
        rulings_3d[0].push(ml.dir(rulings_2d[0][i + 1]));
        rulings_3d[1].push(mr.dir(rulings_2d[1][i + 1]));
        strip_maps[0].push(ml);
        strip_maps[1].push(mr);
        edge_dirs.push(e);
        hint = e;
    }
    // The caps: planes through the first / last rulings that meet along the crease's
    // straight continuation (another degree-4 vertex), or the first / last strip's plane
    // when the crease ends on the sheet's edge.
    let cap = |i: usize,
               c: DVec2,
               hint: DVec3,
               fallback: [Rigid; 2],
               miss: &mut (f64, Option<DVec2>)|
     -> [Rigid; 2] {
        let (dl, dr) = (rulings_2d[0][i], rulings_2d[1][i]);
        let (rl, rr) = (rulings_3d[0][i], rulings_3d[1][i]);
        let sol = if flat {
            ConeSolution {
                dir: c.extend(0.0),
                miss: 0.0,
            }
        } else {
            meet_cones(rl, c.dot(dl), rr, c.dot(dr), hint)
        };
        if sol.miss > 0.0 {
            if sol.miss > miss.0 {
                *miss = (sol.miss, Some(points_2d[i]));
            }
            return fallback;
        }
        [
            Rigid::from_frame(points_2d[i], c, dl, points_3d[i], sol.dir, rl),
            Rigid::from_frame(points_2d[i], c, dr, points_3d[i], sol.dir, rr),
        ]
    };
    let first = [strip_maps[0][0], strip_maps[1][0]];
    let last = [strip_maps[0][n - 2], strip_maps[1][n - 2]];
    let mut miss = (closure_miss, miss_at);
    let start_caps = if ext_start == points_2d[0] {
        first
    } else {
        cap(0, -tangents_2d[0], -edge_dirs[0], first, &mut miss)
    };
    let end_caps = if ext_end == points_2d[n - 1] {
        last
    } else {
        cap(n - 1, tangents_2d[n - 1], edge_dirs[n - 2], last, &mut miss)
    };
    let (closure_miss, miss_at) = miss;
    if closure_miss > 1e-9 {
        diagnostics.push(Diagnostic {
            code: "no_folded_form",
            message: format!(
                "the flat sector angles cannot be closed in space (cones miss by up to {:.3e} rad): the folded form does not exist here",
                closure_miss
            ),
        });
    }

    // 4. Vertices, boundary and faces.
    let mut mesh = MeshBuilder::new(sheet);
    let crease_ids: Vec<VertexId> = points_2d.iter().map(|&q| mesh.add_inner(q)).collect();
    // Crease vertices on the boundary take part in the boundary walk.
    let mut tags: Vec<(Tag, DVec2)> = Vec::new();
    for (i, &q) in points_2d.iter().enumerate() {
        if sheet.on_boundary(q) {
            tags.push((Tag::Crease(i), q));
        }
    }
    let idx_es = tags.len();
    tags.push((Tag::ExtStart, ext_start));
    let idx_ee = tags.len();
    tags.push((Tag::ExtEnd, ext_end));
    let idx_rulings = tags.len();
    for side in Side::BOTH {
        let si = side_index(side);
        for i in 0..n {
            let q = points_2d[i] + ruling_len[si][i] * rulings_2d[si][i];
            tags.push((Tag::Ruling(si, i), sheet.snap(q)));
        }
    }
    for (c, (_, q)) in sheet.corners().iter().enumerate() {
        tags.push((Tag::Corner(c), *q));
    }
    let bnd = mesh.boundary(&tags, &crease_ids);
    let u_s = sheet.perimeter_u(ext_start);
    let u_e = sheet.perimeter_u(ext_end);
    let per = sheet.perimeter();
    // Left (+N2d) arc runs from the end to the start in increasing u, right from start to end.
    let arc = |side: Side| -> (f64, f64) {
        let (a, b) = match side {
            Side::Left => (u_e, u_s),
            Side::Right => (u_s, u_e),
        };
        let mut len = (b - a).rem_euclid(per);
        if len == 0.0 {
            len = per;
        }
        (a, len)
    };
    let ruling_end = |si: usize, i: usize| bnd.ids[idx_rulings + si * n + i];
    let mut faces = Vec::new();
    for side in Side::BOTH {
        let si = side_index(side);
        let (a0, alen) = arc(side);
        let walk = |from: VertexId, to: VertexId| bnd.walk(from, to, a0, alen, per);
        let (es, ee) = (bnd.ids[idx_es], bnd.ids[idx_ee]);
        for i in 0..n - 1 {
            let (p0, p1) = (crease_ids[i], crease_ids[i + 1]);
            let (q0, q1) = (ruling_end(si, i), ruling_end(si, i + 1));
            let mut v = Vec::with_capacity(6);
            match side {
                Side::Left => {
                    v.extend([p0, p1, q1]);
                    v.extend(walk(q1, q0));
                    v.push(q0);
                }
                Side::Right => {
                    v.extend([p1, p0, q0]);
                    v.extend(walk(q0, q1));
                    v.push(q1);
                }
            }
            faces.push((v, FaceKind::Strip(side, i as u32), strip_maps[si][i]));
        }
        let (p0, pn) = (crease_ids[0], crease_ids[n - 1]);
        let (q0, qn) = (ruling_end(si, 0), ruling_end(si, n - 1));
        let (start_v, end_v) = match side {
            Side::Left => {
                let mut s = vec![es, p0, q0];
                s.extend(walk(q0, es));
                let mut e = vec![pn, ee];
                e.extend(walk(ee, qn));
                e.push(qn);
                (s, e)
            }
            Side::Right => {
                let mut s = vec![p0, es];
                s.extend(walk(es, q0));
                s.push(q0);
                let mut e = vec![ee, pn, qn];
                e.extend(walk(qn, ee));
                (s, e)
            }
        };
        faces.push((start_v, FaceKind::StartCap(side), start_caps[si]));
        faces.push((end_v, FaceKind::EndCap(side), end_caps[si]));
    }

    let mut vertices_2d = mesh.points;
    let mut vertices_3d = vec![DVec3::NAN; vertices_2d.len()];
    for (i, &id) in crease_ids.iter().enumerate() {
        vertices_3d[id as usize] = points_3d[i];
    }
    let mut out_faces = Vec::with_capacity(faces.len());
    for (mut v, kind, placement) in faces {
        v.dedup();
        while v.len() > 1 && v.first() == v.last() {
            v.pop();
        }
        if v.len() < 3 {
            continue;
        }
        let poly: Vec<DVec2> = v.iter().map(|&i| vertices_2d[i as usize]).collect();
        if signed_area(&poly).abs() < 1e-9 {
            continue;
        }
        for id in &mut v {
            let p2 = vertices_2d[*id as usize];
            let p3 = placement.apply(p2);
            let slot = &mut vertices_3d[*id as usize];
            if slot.is_nan() {
                *slot = p3;
            } else if (*slot - p3).length() > 1e-9 {
                // Only where rulings cross (or the folded form does not exist) can two
                // faces disagree about a shared sheet corner: give this face its own copy,
                // so that every face stays a rigid copy of its flat polygon.
                vertices_2d.push(p2);
                vertices_3d.push(p3);
                *id = (vertices_2d.len() - 1) as VertexId;
            }
        }
        out_faces.push(Face {
            vertices: v,
            kind,
            placement,
        });
    }
    // Vertices no face uses (ruling ends of zero-area faces) are placed by the nearest map.
    for (id, slot) in vertices_3d.iter_mut().enumerate() {
        if slot.is_nan() {
            *slot = strip_maps[0][0].apply(vertices_2d[id]);
        }
    }

    // 5. Edges with fold angles from the faces on their two sides.
    let placement_of = |kind: FaceKind| -> Rigid {
        match kind {
            FaceKind::Strip(side, i) => strip_maps[side_index(side)][i as usize],
            FaceKind::StartCap(side) => start_caps[side_index(side)],
            FaceKind::EndCap(side) => end_caps[side_index(side)],
        }
    };
    let fold_between = |left: FaceKind, right: FaceKind, dir: DVec3| -> f64 {
        let n1 = placement_of(left).normal();
        let n2 = placement_of(right).normal();
        -(n1.cross(n2).dot(dir)).atan2(n1.dot(n2))
    };
    let mut edges = Vec::new();
    let mut push_edge = |a: VertexId, b: VertexId, kind: EdgeKind, fold_angle: f64| {
        if a != b {
            edges.push(Edge {
                v: [a, b],
                kind,
                fold_angle,
            });
        }
    };
    let (es, ee) = (bnd.ids[idx_es], bnd.ids[idx_ee]);
    let x_es = vertices_3d[es as usize];
    let x_ee = vertices_3d[ee as usize];
    push_edge(
        es,
        crease_ids[0],
        EdgeKind::Crease,
        fold_between(
            FaceKind::StartCap(Side::Left),
            FaceKind::StartCap(Side::Right),
            points_3d[0] - x_es,
        ),
    );
    for i in 0..n - 1 {
        push_edge(
            crease_ids[i],
            crease_ids[i + 1],
            EdgeKind::Crease,
            fold_between(
                FaceKind::Strip(Side::Left, i as u32),
                FaceKind::Strip(Side::Right, i as u32),
                edge_dirs[i],
            ),
        );
    }
    push_edge(
        crease_ids[n - 1],
        ee,
        EdgeKind::Crease,
        fold_between(
            FaceKind::EndCap(Side::Left),
            FaceKind::EndCap(Side::Right),
            x_ee - points_3d[n - 1],
        ),
    );
    for side in Side::BOTH {
        let si = side_index(side);
        for i in 0..n {
            let before = if i == 0 {
                FaceKind::StartCap(side)
            } else {
                FaceKind::Strip(side, i as u32 - 1)
            };
            let after = if i == n - 1 {
                FaceKind::EndCap(side)
            } else {
                FaceKind::Strip(side, i as u32)
            };
            let (l, r) = match side {
                Side::Left => (before, after),
                Side::Right => (after, before),
            };
            let fa = fold_between(l, r, rulings_3d[si][i]);
            push_edge(crease_ids[i], ruling_end(si, i), EdgeKind::Ruling(side), fa);
        }
    }
    for w in 0..bnd.order.len() {
        let a = bnd.order[w];
        let b = bnd.order[(w + 1) % bnd.order.len()];
        push_edge(a, b, EdgeKind::Boundary, 0.0);
    }

    Ok(Model {
        sheet,
        fold,
        vertices_2d,
        vertices_3d,
        edges,
        faces: out_faces,
        primary: CreaseData {
            s,
            samples,
            beta,
            points_2d,
            tangents_2d,
            points_3d,
            rulings_2d,
            ruling_len,
            rulings_3d,
            vertex_ids: crease_ids,
            ends_2d: [ext_start, ext_end],
        },
        diagnostics,
        closure_miss,
        closure_miss_at: miss_at,
    })
}

impl Model {
    /// The flat polygon of face `i`.
    pub fn face_polygon(&self, i: usize) -> Vec<DVec2> {
        self.faces[i]
            .vertices
            .iter()
            .map(|&v| self.vertices_2d[v as usize])
            .collect()
    }

    /// Centroid of the flipped (crossed) fan triangles of the crease pattern, weighted by
    /// area: where on the sheet the rulings cross, if they do.
    pub fn crossing_location(&self) -> Option<DVec2> {
        let (mut a, mut c) = (0.0, DVec2::ZERO);
        for i in 0..self.faces.len() {
            let poly = self.face_polygon(i);
            for t in crate::overlap::fan(&poly) {
                let ar = t.signed_area();
                if ar < -1e-12 {
                    a += -ar;
                    c += -ar * (t.0[0] + t.0[1] + t.0[2]) / 3.0;
                }
            }
        }
        (a > 0.0).then(|| c / a)
    }

    /// Crease-pattern area covered more than once (crossed rulings), mm² (§3.3 cost iii).
    pub fn crossed_area(&self) -> f64 {
        let polys: Vec<Vec<DVec2>> = (0..self.faces.len())
            .map(|i| self.face_polygon(i))
            .collect();
        crate::overlap::crossed_area(polys.iter().map(Vec::as_slice))
    }
}

/// Signed area of a polygon, mm² (positive counter-clockwise in the sheet's coordinates).
pub fn signed_area(poly: &[DVec2]) -> f64 {
    let n = poly.len();
    let mut a = 0.0;
    for i in 0..n {
        a += poly[i].perp_dot(poly[(i + 1) % n]);
    }
    0.5 * a
}

/// The arc-length interval of the crease that lies on the sheet: the longest run of sample
/// vertices inside, extended to where the curve crosses the edge. When the whole crease is
/// on the sheet, its sample points (at the model's own sampling) come back too.
fn in_sheet_interval(
    f: &CreaseFunctions,
    sheet: &Rect,
    start: DVec2,
    theta0: f64,
    spacing: f64,
) -> Result<(f64, f64, Option<Vec<Point2>>), BuildError> {
    let l = f.length();
    let n_int = ((l / spacing).ceil() as usize).max(1);
    let s: Vec<f64> = (0..=n_int)
        .map(|i| {
            if i == n_int {
                l
            } else {
                l * i as f64 / n_int as f64
            }
        })
        .collect();
    let pts = integrate_2d(f, start, theta0, &s);
    let inside: Vec<bool> = pts
        .iter()
        .map(|q| sheet.contains(q.pos, ON_BOUNDARY_TOL))
        .collect();
    if inside.iter().all(|&b| b) {
        return Ok((0.0, l, Some(pts)));
    }
    let (mut best, mut cur) = ((0usize, 0usize), None::<usize>);
    for (i, &b) in inside.iter().enumerate() {
        match (b, cur) {
            (true, None) => cur = Some(i),
            (false, Some(st)) => {
                if i - st > best.1 - best.0 {
                    best = (st, i);
                }
                cur = None;
            }
            _ => {}
        }
    }
    if let Some(st) = cur
        && inside.len() - st > best.1 - best.0
    {
        best = (st, inside.len());
    }
    let (ja, jb) = (best.0, best.1); // inside vertices ja..jb (exclusive)
    if jb < ja + 2 {
        return Err(BuildError::Geometry(
            "the primary crease leaves the sheet almost at once: move its start point or direction"
                .into(),
        ));
    }
    let crossing = |lo: f64, hi: f64, lo_inside: bool| -> f64 {
        let (mut a, mut b) = (lo, hi);
        for _ in 0..60 {
            let m = 0.5 * (a + b);
            let q = integrate_2d(f, start, theta0, &[m])[0];
            if sheet.contains(q.pos, 0.0) == lo_inside {
                a = m;
            } else {
                b = m;
            }
        }
        if lo_inside { a } else { b }
    };
    let s_a = if ja == 0 {
        0.0
    } else {
        crossing(s[ja - 1], s[ja], false)
    };
    let s_b = if jb == inside.len() {
        l
    } else {
        crossing(s[jb - 1], s[jb], true)
    };
    Ok((s_a, s_b, None))
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Tag {
    Crease(usize),
    ExtStart,
    ExtEnd,
    Ruling(usize, usize),
    Corner(usize),
}

struct MeshBuilder {
    sheet: Rect,
    points: Vec<DVec2>,
}

/// The boundary vertices in perimeter order, and the vertex each tagged point became.
struct Boundary {
    /// Vertex ids in increasing perimeter coordinate.
    order: Vec<VertexId>,
    /// Vertex of each tagged point, in the order the tags were given.
    ids: Vec<VertexId>,
    /// Perimeter coordinate of each boundary vertex (indexed by vertex id; NaN inside).
    u_of: Vec<f64>,
    /// The sheet corners: perimeter coordinate and vertex.
    corners: Vec<(f64, VertexId)>,
}

impl Boundary {
    /// The sheet corners met walking along the arc `[a0, a0 + alen]` (perimeter
    /// coordinates) from vertex `from` to vertex `to`, excluding both.
    fn walk(&self, from: VertexId, to: VertexId, a0: f64, alen: f64, per: f64) -> Vec<VertexId> {
        let w = |u: f64| -> f64 {
            let x = (u - a0).rem_euclid(per);
            if x > alen + 1e-9 { x - per } else { x }
        };
        let (wi, wj) = (w(self.u_of[from as usize]), w(self.u_of[to as usize]));
        let mut out: Vec<(f64, VertexId)> = self
            .corners
            .iter()
            .filter(|&&(_, v)| v != from && v != to)
            .filter_map(|&(u, v)| {
                let wk = w(u);
                let between = if wi <= wj {
                    wk > wi && wk < wj
                } else {
                    wk < wi && wk > wj
                };
                between.then_some((wk, v))
            })
            .collect();
        out.sort_by(|a, b| a.0.total_cmp(&b.0));
        if wi > wj {
            out.reverse();
        }
        out.into_iter().map(|x| x.1).collect()
    }
}

impl MeshBuilder {
    fn new(sheet: Rect) -> Self {
        Self {
            sheet,
            points: Vec::new(),
        }
    }

    fn add_inner(&mut self, p: DVec2) -> VertexId {
        self.points.push(p);
        (self.points.len() - 1) as VertexId
    }

    /// Merges the tagged boundary points that coincide (within 1e-9 mm), gives each a
    /// vertex (crease vertices keep theirs) and orders them along the perimeter.
    fn boundary(&mut self, tags: &[(Tag, DVec2)], crease_ids: &[VertexId]) -> Boundary {
        let per = self.sheet.perimeter();
        let mut items: Vec<(f64, Tag, DVec2, usize)> = tags
            .iter()
            .enumerate()
            .map(|(k, &(t, p))| (self.sheet.perimeter_u(p), t, p, k))
            .collect();
        items.sort_by(|a, b| a.0.total_cmp(&b.0));
        // Group coincident points (consecutive in u; also across the wrap at u = 0).
        let mut groups: Vec<Vec<usize>> = Vec::new();
        for k in 0..items.len() {
            match groups.last_mut() {
                Some(g) if (items[g[0]].2 - items[k].2).length() < 1e-9 => g.push(k),
                _ => groups.push(vec![k]),
            }
        }
        if groups.len() > 1 {
            let first = items[groups[0][0]].2;
            let last_g = groups.last().map(|g| items[g[0]].2).unwrap_or(first);
            if (first - last_g).length() < 1e-9 {
                let g = groups.pop().unwrap_or_default();
                groups[0].extend(g);
            }
        }
        let mut b = Boundary {
            order: Vec::with_capacity(groups.len()),
            ids: vec![0; tags.len()],
            u_of: Vec::new(),
            corners: Vec::with_capacity(4),
        };
        let mut u_list = Vec::with_capacity(groups.len());
        for g in &groups {
            let crease = g.iter().find_map(|&k| match items[k].1 {
                Tag::Crease(i) => Some(crease_ids[i]),
                _ => None,
            });
            let corner = g.iter().find(|&&k| matches!(items[k].1, Tag::Corner(_)));
            let id = match crease {
                Some(id) => id,
                None => {
                    let p = items[corner.copied().unwrap_or(g[0])].2;
                    self.add_inner(p)
                }
            };
            for &k in g {
                b.ids[items[k].3] = id;
            }
            let u = items[g[0]].0.rem_euclid(per);
            b.order.push(id);
            u_list.push((id, u));
            if corner.is_some() {
                b.corners.push((u, id));
            }
        }
        b.u_of = vec![f64::NAN; self.points.len()];
        for (id, u) in u_list {
            b.u_of[id as usize] = u;
        }
        b
    }
}
