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

use crate::bspline::BSpline;
use crate::crease::{
    CreaseFunctions, Frame3, Point2, RulingAngles, Sample, Side, integrate_2d, integrate_frenet,
    ruling_2d,
};
use crate::design::{Design, DesignError};
use crate::fasthash::FastMap;
use crate::rebuild::{SideKey, StageCache, StageKey};
use crate::region::{Mesh, NextCrease, Source, clip_to_sheet, far_source};
use crate::rigid::{ConeSolution, Rigid, meet_cones};
use crate::sheet::{ON_BOUNDARY_TOL, Rect};
use glam::{DVec2, DVec3};
use std::sync::{Arc, Mutex};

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
    /// A line inside one planar face, neither folded nor a ruling: where a trim's cut
    /// follows its curve, the face it cuts is split into pieces along lines from one of its
    /// corners (module [`crate::trim`]). Not drawn or cut; `F` in FOLD.
    Flat,
}

/// How an edge is folded, as seen from the front of the sheet: its −z side, the side the
/// crease pattern shows (the sheet's y axis points down, as on a page and in the original
/// system, so a printed crease pattern shows the −z side). A user who folds a printed
/// pattern's valleys towards themselves gets the model, not its mirror image.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Assignment {
    /// The sheet's boundary (or a trim's cut).
    Boundary,
    /// A crease folded as a mountain, seen from the front (positive [`Edge::fold_angle`]).
    Mountain,
    /// A crease folded as a valley, seen from the front (negative [`Edge::fold_angle`]).
    Valley,
    /// Not folded: a ruling (whose small bend is the discrete surface's, not a fold), or a
    /// crease with no fold angle.
    Flat,
}

/// Fold angles below this (radians; 1e-9°) count as unfolded.
pub const FLAT_FOLD_ANGLE: f64 = 1e-9 * std::f64::consts::PI / 180.0;

impl Assignment {
    /// The assignment of an edge of kind `kind` folded by `fold_angle` (radians).
    pub fn of(kind: EdgeKind, fold_angle: f64) -> Self {
        match kind {
            EdgeKind::Boundary => Self::Boundary,
            EdgeKind::Ruling(_) | EdgeKind::Flat => Self::Flat,
            EdgeKind::Crease if fold_angle < -FLAT_FOLD_ANGLE => Self::Valley,
            EdgeKind::Crease if fold_angle > FLAT_FOLD_ANGLE => Self::Mountain,
            EdgeKind::Crease => Self::Flat,
        }
    }
}

/// An edge between two vertices.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Edge {
    /// End vertices.
    pub v: [VertexId; 2],
    /// Boundary, crease or ruling.
    pub kind: EdgeKind,
    /// Signed fold angle, radians: positive = valley as seen from +z of the sheet (the side
    /// the faces, counter-clockwise in the sheet's coordinates, face), so a mountain as seen
    /// from the front ([`Assignment`]); 0 on the boundary.
    pub fold_angle: f64,
    /// Mountain, valley, flat or boundary: from the fold angle's sign
    /// ([`Assignment::of`]), except on the flat sheet (T = −1), whose creases keep the
    /// direction they fold in as the motion starts.
    pub assignment: Assignment,
    /// The crease it belongs to (a crease segment) or comes from (a ruling): an index into
    /// [`Model::crease_ids`].
    pub crease: u16,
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
    /// The crease whose rulings bound it (an index into [`Model::crease_ids`]).
    pub crease: u16,
}

/// Per-vertex data of an additional crease, as built (paper §3.2.2, §3.3).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct AdditionalCreaseData {
    /// Its id.
    pub id: String,
    /// Index into [`Model::crease_ids`].
    pub index: u16,
    /// Crease vertices (where the incoming rulings meet it), flat, mm.
    pub points_2d: Vec<DVec2>,
    /// The same, folded, mm.
    pub points_3d: Vec<DVec3>,
    /// Its B-spline's control points, mm, and the parameter interval of its part on the
    /// sheet (both ends on the sheet's edge): the drawn crease, also where no ruling meets
    /// it (where it crosses the crease before it, say).
    pub curve: ([DVec2; crate::bspline::CONTROL_POINTS], (f64, f64)),
    /// Vertex ids.
    pub vertex_ids: Vec<VertexId>,
    /// Torsion of the folded crease, 1/mm: τ = τ_g + α′ from the near surface's Darboux
    /// frame (module [`crate::darboux`]; the paper takes it from eqs 3.8–3.12).
    pub tau: Vec<f64>,
    /// Torsion of the primary crease at the vertex the ruling chain that meets each vertex
    /// starts from (at `origin_s`), 1/mm: the first term of eq. 3.13, "the difference of
    /// torsion between the primary crease curve and the additional crease curve". For the
    /// first additional crease on a side that is the crease its incoming rulings come from;
    /// for a second one (whose rulings come from the first's far side) still the primary's.
    pub tau_primary: Vec<f64>,
    /// Each vertex's share of the crease's length as drawn, mm, the weights of the costs'
    /// means (eqs 3.13–3.14; [`crate::region::vertex_weights`]).
    pub weight: Vec<f64>,
    /// Fold angle α at each vertex, radians.
    pub alpha: Vec<f64>,
    /// Angle between the crease tangent and the incoming ruling, radians (β on the near
    /// side).
    pub beta_near: Vec<f64>,
    /// Angle between the crease tangent and the far ruling, radians.
    pub beta_far: Vec<f64>,
    /// Arc length along the flat crease, mm.
    pub s: Vec<f64>,
    /// Whether its far side was closed exactly (planar far strips, no tear).
    pub closed: bool,
    /// The largest distance of its drawn curve from its flat polygon (its ends on the
    /// sheet's edge, its vertices), mm, and where on the curve: measured along the chords
    /// longer than 8 mm (`None` where there are none), at 7 points of the curve each, those
    /// in the part of the sheet the trims keep.
    pub chord_deviation: Option<(f64, DVec2)>,
    /// Whether the chord of [`AdditionalCreaseData::chord_deviation`] runs from an end of
    /// the crease on the sheet's edge to its first or last vertex: a stretch of the crease
    /// that no ruling reaches, which a finer sampling of the crease before it does not
    /// change (it has no ruling there to add).
    pub chord_at_end: bool,
    /// The far strips (between the far rulings of vertices j and j + 1) that the closing
    /// made planar but mirrored in space: no folded form there (the rest is exact).
    pub far_mirrored: Vec<usize>,
    /// Where on the sheet the far side has no folded form (the first mirrored strip, else
    /// where the closing failed), mm: on the crease, moved along it into the part the trims
    /// keep when they cut that vertex away. `None` when the far side is closed.
    pub far_problem_at: Option<DVec2>,
    /// Crease vertices whose far faces the trims cut away, left out of the closing (their
    /// far rulings are eqs 3.4–3.7's; 0 without trims).
    pub far_left_open: usize,
    /// When closed: the largest slide of a crease vertex along its incoming ruling, mm.
    pub far_slide: f64,
    /// When closed: the largest turn of a far ruling from eqs 3.4–3.7, radians.
    pub far_turn: f64,
    /// Arc length on the primary crease of the ruling each vertex descends from, mm (through
    /// the creases in between); where to refine the primary's sampling.
    pub origin_s: Vec<f64>,
    /// Whether the far ruling at each vertex crosses another far ruling of this crease on
    /// the sheet (where the crossings are, vertex by vertex).
    pub crossing: Vec<bool>,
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
    /// Vertex ids of the crease vertices (`VertexId::MAX` where a trim cut the vertex off).
    pub vertex_ids: Vec<VertexId>,
    /// Where the crease's straight continuations meet the sheet's edge (equal to the first
    /// / last vertex when the crease itself ends on the edge).
    pub ends_2d: [DVec2; 2],
    /// Whether the ruling at each vertex crosses another ruling on the same side (left,
    /// right).
    pub crossing: [Vec<bool>; 2],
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
    /// Crease ids: `P`, then the design's additional creases in order.
    pub crease_ids: Vec<String>,
    /// Largest disagreement between faces about a shared vertex, mm (0 for an intact mesh).
    pub tear_mm: f64,
    /// Where on the sheet the largest disagreement is (the vertex), when there is one.
    pub tear_at: Option<DVec2>,
    /// The additional creases, as built, in design order.
    pub creases: Vec<AdditionalCreaseData>,
    /// Area of the sheet left after trimming, mm²: the sheet's without trims, the kept
    /// region's with one, with several the first's kept region cut by the others
    /// ([`crate::trim::cut_polygon`]); where they cannot be cut so (a trim that cuts the
    /// region into three or more pieces; [`Model::kept_area_of_outline`] false) the faces'
    /// signed area, |Σ signed areas|, which is the kept part where the faces cover it
    /// (crossed rulings do not count twice: the faces wind once around every point of it).
    pub kept_area: f64,
    /// Whether [`Model::kept_area`] is the kept region's area (made from the design), not
    /// the faces'.
    pub kept_area_of_outline: bool,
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

/// How far from the flat end (T = −1) the flat pattern of a design with additional creases
/// is taken (see [`build`]).
pub const FLAT_PROBE: f64 = 1e-4;

/// Builds the model of `design` at folding-motion position `fold` ∈ [−1, 1] (0 = the design).
///
/// At T = −1 the sheet is flat and every ruling pattern is exact; the creases stay where they
/// are and the pattern is the motion's limit: the primary's rulings are the limit of eqs
/// 3.4–3.5, and with additional creases (whose far rulings are 0/0 there) the pattern is
/// that of T = −1 + [`FLAT_PROBE`], laid flat — for every T within [`FLAT_PROBE`] of −1.
pub fn build(design: &Design, fold: f64) -> Result<Model, BuildError> {
    design.validate()?;
    check_fold(fold)?;
    Prepared::prepare(design)?.build(fold)
}

/// The fold position must lie in [−1, 1] (checked before the geometry, as it is the
/// caller's argument, not the design's).
pub(crate) fn check_fold(fold: f64) -> Result<(), BuildError> {
    if (-1.0..=1.0).contains(&fold) {
        Ok(())
    } else {
        Err(BuildError::Geometry(format!(
            "fold position {fold} is outside [-1, 1]"
        )))
    }
}

/// The part of a build that does not depend on the fold position T: the validated design,
/// the 2D primary crease on the sheet (eq. 3.3 keeps k2D, so the crease pattern's crease
/// is the same at every T; its sample points at the uniform sampling are integrated once),
/// and the additional creases' curves clipped to the sheet. A folding motion builds many
/// frames of one design: [`Prepared::build`] at each T gives exactly what [`build`] gives.
#[derive(Clone, Debug)]
pub struct Prepared<'a> {
    design: &'a Design,
    sheet: Rect,
    /// The primary crease on the sheet (shared by the builds of a [`Rebuilder`] while the
    /// primary crease, the sheet and the sampling stay the same).
    prim: Arc<PrimaryPrep>,
    /// The additional creases, shared with the thread that builds a side.
    creases: Arc<CreaseSet>,
    /// The stages and sides of earlier builds ([`Rebuilder`]), if any.
    cache: Option<&'a Mutex<StageCache>>,
}

/// The T-independent part of the primary crease: its functions along the arc length and its
/// uniform samples on the sheet.
#[derive(Debug)]
pub(crate) struct PrimaryPrep {
    f: CreaseFunctions,
    /// The in-sheet arc-length interval of the primary crease, mm.
    s_a: f64,
    s_b: f64,
    /// The uniform sampling's arc lengths and their 2D points.
    s: Vec<f64>,
    pts: Vec<Point2>,
}

impl PrimaryPrep {
    /// The primary crease of a validated `design` on its sheet.
    pub(crate) fn new(design: &Design) -> Result<Self, BuildError> {
        let sheet = Rect::of(&design.sheet);
        let p = &design.primary;
        let f = CreaseFunctions::new(p);
        let start = DVec2::from(p.start);
        let spacing = design.sampling.spacing;
        let (s_a, s_b, whole) = in_sheet_interval(&f, &sheet, start, p.direction, spacing)?;
        let n_int = (((s_b - s_a) / spacing).ceil() as usize).max(1);
        let s: Vec<f64> = (0..=n_int)
            .map(|i| {
                if i == n_int {
                    s_b
                } else {
                    s_a + (s_b - s_a) * i as f64 / n_int as f64
                }
            })
            .collect();
        let pts = match whole {
            Some(pts) => pts,
            None => integrate_2d(&f, start, p.direction, &s),
        };
        Ok(Self {
            f,
            s_a,
            s_b,
            s,
            pts,
        })
    }
}

/// A trim's kept region (a polygon, counter-clockwise) and the polyline of its cut, mm.
type KeptRegion = (Vec<DVec2>, Vec<DVec2>);

/// The additional creases as the two sides of a build use them: ids, sides, curves and
/// their in-sheet parameter intervals (or why they have none, reported when the build
/// reaches that crease).
#[derive(Debug)]
struct CreaseSet {
    ids: Vec<String>,
    sides: Vec<Side>,
    curves: Vec<BSpline>,
    clips: Vec<Result<(f64, f64), String>>,
    /// `Sampling::smoothing`, mm.
    smoothing: f64,
    /// Each trim's kept region and its polyline ([`crate::trim::kept_region`], keeping the
    /// primary crease's middle), or why it has none (reported by the build's last part).
    trims: Vec<Result<KeptRegion, String>>,
    /// The kept regions of the trims that have one: a far side is closed only where its
    /// faces reach into all of them ([`crate::region::far_source`]).
    kept: Vec<Vec<DVec2>>,
    /// With two or more trims, the area of the sheet they leave, mm²: the first's kept
    /// region cut by the others ([`crate::trim::cut_polygon`]); `None` where a trim has no
    /// kept region or cuts the region into more than two pieces.
    kept_outline_area: Option<f64>,
}

impl<'a> Prepared<'a> {
    /// Validates `design` and computes its T-independent part.
    pub fn new(design: &'a Design) -> Result<Self, BuildError> {
        design.validate()?;
        Self::prepare(design)
    }

    /// [`Prepared::new`] of a design already validated.
    fn prepare(design: &'a Design) -> Result<Self, BuildError> {
        let prim = Arc::new(PrimaryPrep::new(design)?);
        Ok(Self::with_primary(design, prim, None))
    }

    /// A validated `design` whose primary crease is `prim` (made from this design's primary
    /// crease, sheet and sampling), building with `cache` if given.
    pub(crate) fn with_primary(
        design: &'a Design,
        prim: Arc<PrimaryPrep>,
        cache: Option<&'a Mutex<StageCache>>,
    ) -> Self {
        let sheet = Rect::of(&design.sheet);
        let curves: Vec<BSpline> = design
            .creases
            .iter()
            .map(|c| BSpline::new(c.control_points.map(DVec2::from)))
            .collect();
        let clips = curves.iter().map(|c| clip_to_sheet(c, &sheet)).collect();
        // The part of the sheet each trim keeps: the side of its curve that holds the
        // primary crease's middle (the same at every T: eq. 3.3 keeps k2D).
        let keep = prim.pts[prim.pts.len() / 2].pos;
        let trims: Vec<_> = (design.trims.iter())
            .map(|t| {
                let curve = BSpline::new(t.control_points.map(DVec2::from));
                crate::trim::kept_region(&curve, &sheet, keep)
            })
            .collect();
        let kept = (trims.iter().flatten()).map(|(r, _)| r.clone()).collect();
        let kept_outline_area = match trims.as_slice() {
            [Ok((first, _)), rest @ ..] if !rest.is_empty() => (rest.iter())
                .try_fold(first.clone(), |region, t| {
                    crate::trim::cut_by_trim(&region, t.as_ref().ok()?, keep)
                }),
            _ => None,
        }
        .map(|r| signed_area(&r).abs());
        let creases = Arc::new(CreaseSet {
            ids: design.creases.iter().map(|c| c.id.clone()).collect(),
            sides: design.creases.iter().map(|c| c.side).collect(),
            curves,
            clips,
            smoothing: design.sampling.smoothing,
            trims,
            kept,
            kept_outline_area,
        });
        Self {
            design,
            sheet,
            prim,
            creases,
            cache,
        }
    }

    /// The design it was prepared from.
    pub fn design(&self) -> &'a Design {
        self.design
    }

    /// The model at folding-motion position `fold` ∈ [−1, 1]; see [`build`].
    pub fn build(&self, fold: f64) -> Result<Model, BuildError> {
        check_fold(fold)?;
        if fold < -1.0 + FLAT_PROBE && !self.design.creases.is_empty() {
            let mut m = self.build_refined(-1.0 + FLAT_PROBE)?;
            lay_flat(&mut m);
            return Ok(m);
        }
        let mut m = self.build_refined(fold)?;
        if fold <= -1.0 {
            // The primary alone, flat: its exact limit pattern, whose creases have no fold
            // angle; they keep the direction they fold in as the motion starts.
            if let Ok(probe) = self.build_refined(-1.0 + FLAT_PROBE) {
                keep_directions(&mut m, &probe);
            }
        }
        Ok(m)
    }
}

/// The first pass `m` of a refined build, kept because the refined model is not a valid
/// folded form (`why`), with a diagnostic that says so.
fn unrefined(mut m: Model, why: &str) -> Model {
    m.diagnostics.push(Diagnostic {
        code: "refinement_not_applied",
        message: format!(
            "the denser primary sampling (sampling.refine) was not applied: the refined model is not a valid folded form ({why}), the uniform one is"
        ),
    });
    m
}

/// An additional crease whose vertices (where the incoming rulings meet it) are more than
/// this many sampling spacings apart is sampled more densely: the primary crease gets extra
/// vertices between the two whose rulings those were.
pub const REFINE_GAP: f64 = 2.0;

/// Most extra primary vertices, as a multiple of the uniform sampling's count.
const REFINE_CAP: usize = 4;

/// [`build_at`], then again with the primary crease sampled more densely where an additional
/// crease lies in a fan of rulings (the paper's Fig. 12 difficulty: a crease with only a few
/// vertices folds as a coarse polygon). Up to two refinement passes (a crease beyond an
/// additional crease sees the first pass's new rulings only through that crease).
impl Prepared<'_> {
    fn build_refined(&self, fold: f64) -> Result<Model, BuildError> {
        self.refine_from(fold, self.build_at(fold, &[])?)
    }

    /// [`Prepared::build_refined`] after its first pass `m` (the build without extra
    /// vertices). Where the first pass is a valid folded form and the refined model is not
    /// (or does not build), the first pass is kept and says why: refinement never makes a
    /// design worse (on fig10d it made L1's far rulings cross over 14.6 mm², and a design
    /// that folds would not have with the option on).
    fn refine_from(&self, fold: f64, m: Model) -> Result<Model, BuildError> {
        let design = self.design;
        if design.creases.is_empty() || !design.sampling.refine {
            return Ok(m);
        }
        let spacing = design.sampling.spacing;
        let base = m.primary.s.len();
        if refinement(&m.creases, spacing).is_empty() {
            return Ok(m);
        }
        let first_valid = crate::motion::validate(&m, fold).is_ok();
        let first = first_valid.then(|| m.clone());
        let mut m = m;
        let mut extra: Vec<f64> = Vec::new();
        for _ in 0..2 {
            let more = refinement(&m.creases, spacing);
            if more.is_empty() || extra.len() >= REFINE_CAP * base {
                break;
            }
            extra.extend(more);
            extra.truncate(REFINE_CAP * base);
            m = match (self.build_at(fold, &extra), &first) {
                (Ok(r), _) => r,
                (Err(e), Some(f)) => return Ok(unrefined(f.clone(), &e.to_string())),
                (Err(e), None) => return Err(e),
            };
        }
        if let (Some(f), Err(l)) = (first, crate::motion::validate(&m, fold)) {
            return Ok(unrefined(f, &l.describe()));
        }
        if !extra.is_empty() {
            m.diagnostics.push(Diagnostic {
            code: "refined",
            message: format!(
                "the primary crease was sampled more densely ({} vertices instead of {base}) where additional creases lie in fans of rulings",
                m.primary.s.len()
            ),
        });
        }
        Ok(m)
    }
}

/// The extra primary vertices (arc lengths, mm) that the additional creases `creases` ask
/// for: between two crease vertices more than [`REFINE_GAP`] spacings apart, vertices
/// evenly between the arc lengths of the two primary rulings they descend from.
fn refinement<'c>(
    creases: impl IntoIterator<Item = &'c AdditionalCreaseData>,
    spacing: f64,
) -> Vec<f64> {
    let mut more = Vec::new();
    for c in creases {
        for j in 1..c.points_2d.len() {
            let gap = (c.points_2d[j] - c.points_2d[j - 1]).length();
            let (o0, o1) = (c.origin_s[j - 1], c.origin_s[j]);
            if gap > REFINE_GAP * spacing && (o1 - o0).abs() > 1e-6 * spacing {
                let k = ((gap / spacing).ceil() as usize).clamp(2, 17) - 1;
                more.extend((1..=k).map(|i| o0 + (o1 - o0) * i as f64 / (k + 1) as f64));
            }
        }
    }
    more
}

/// Laid flat, the copies of a vertex that faces placed differently at the probe (a tear)
/// are at one point again: each is welded to its original, and the two copies of an edge
/// along the tear become one (creases keep their mountain or valley assignment).
fn weld_flat(m: &mut Model) {
    let canon = twins(&m.vertices_2d);
    if canon.iter().enumerate().all(|(i, &c)| c as usize == i) {
        return;
    }
    let to = |v: VertexId| canon.get(v as usize).copied().unwrap_or(v);
    for f in &mut m.faces {
        for v in &mut f.vertices {
            *v = to(*v);
        }
    }
    let mut seen: FastMap<(VertexId, VertexId), usize> = FastMap::default();
    let mut edges: Vec<Edge> = Vec::with_capacity(m.edges.len());
    for e in &m.edges {
        let mut e = *e;
        e.v = e.v.map(to);
        match seen.entry(crate::region::key(e.v[0], e.v[1])) {
            std::collections::hash_map::Entry::Vacant(slot) => {
                slot.insert(edges.len());
                edges.push(e);
            }
            // The other copy: a crease or ruling wins over a boundary edge (a seam the
            // probe did not mend).
            std::collections::hash_map::Entry::Occupied(slot) => {
                let kept = &mut edges[*slot.get()];
                if kept.kind == EdgeKind::Boundary && e.kind != EdgeKind::Boundary {
                    *kept = e;
                } else if kept.kind == EdgeKind::Boundary {
                    kept.kind = EdgeKind::Crease;
                    kept.assignment = Assignment::Flat;
                }
            }
        }
    }
    let mut chains: Vec<&mut Vec<VertexId>> = std::iter::once(&mut m.primary.vertex_ids)
        .chain(m.creases.iter_mut().map(|c| &mut c.vertex_ids))
        .collect();
    for c in chains.iter_mut() {
        for v in c.iter_mut() {
            if *v != VertexId::MAX {
                *v = to(*v);
            }
        }
    }
    drop_unused(
        &mut m.vertices_2d,
        &mut m.vertices_3d,
        &mut m.faces,
        &mut edges,
        &mut chains,
    );
    m.edges = edges;
}

/// The assignments of `probe`'s crease edges given to the unfolded crease edges of `flat`
/// between the same flat points (the creases do not move on the sheet as the motion goes).
fn keep_directions(flat: &mut Model, probe: &Model) {
    let at = |m: &Model, v: VertexId| grid_key(m.vertices_2d[v as usize]);
    let mut by_points: FastMap<[(i64, i64); 2], Assignment> = FastMap::default();
    for e in probe.edges.iter().filter(|e| e.kind == EdgeKind::Crease) {
        let (a, b) = (at(probe, e.v[0]), at(probe, e.v[1]));
        by_points.insert([a.min(b), a.max(b)], e.assignment);
    }
    let keys: Vec<Option<[(i64, i64); 2]>> = (flat.edges.iter())
        .map(|e| {
            (e.kind == EdgeKind::Crease && e.assignment == Assignment::Flat).then(|| {
                let (a, b) = (at(flat, e.v[0]), at(flat, e.v[1]));
                [a.min(b), a.max(b)]
            })
        })
        .collect();
    for (e, key) in flat.edges.iter_mut().zip(keys) {
        if let Some(&a) = key.and_then(|k| by_points.get(&k)) {
            e.assignment = a;
        }
    }
}

/// The model laid flat: every vertex at its crease-pattern position, every face in the plane.
fn lay_flat(m: &mut Model) {
    m.fold = -1.0;
    for (v3, v2) in m.vertices_3d.iter_mut().zip(&m.vertices_2d) {
        *v3 = DVec3::new(v2.x, v2.y, 0.0);
    }
    for f in &mut m.faces {
        f.placement = Rigid::identity();
    }
    for e in &mut m.edges {
        e.fold_angle = 0.0;
    }
    weld_flat(m);
    let c = &mut m.primary;
    for (p3, p2) in c.points_3d.iter_mut().zip(&c.points_2d) {
        *p3 = DVec3::new(p2.x, p2.y, 0.0);
    }
    for (r3, r2) in c.rulings_3d.iter_mut().zip(&c.rulings_2d) {
        for (a, b) in r3.iter_mut().zip(r2) {
            *a = b.extend(0.0);
        }
    }
    for q in &mut c.samples {
        q.alpha = 0.0;
        q.tau = 0.0;
        q.dalpha = 0.0;
        q.k = q.k2d;
    }
    for c in &mut m.creases {
        for (p3, p2) in c.points_3d.iter_mut().zip(&c.points_2d) {
            *p3 = DVec3::new(p2.x, p2.y, 0.0);
        }
        c.alpha.iter_mut().for_each(|a| *a = 0.0);
        c.tau.iter_mut().for_each(|t| *t = 0.0);
        c.tau_primary.iter_mut().for_each(|t| *t = 0.0);
        // Flat, every far side is exact, whether or not the probe's closed.
        c.closed = true;
        c.far_mirrored.clear();
        c.far_problem_at = None;
    }
    m.tear_mm = 0.0;
    m.tear_at = None;
    m.closure_miss = 0.0;
    m.closure_miss_at = None;
    m.diagnostics.retain(|d| {
        !matches!(
            d.code,
            "far_side_open"
                | "far_side_closed"
                | "far_side_mirrored"
                | "torn"
                | "welded"
                | "no_folded_form"
                // (Folded flat at the probe; every fold angle is 0 here.)
                | "folded_flat"
        )
    });
    m.diagnostics.push(Diagnostic {
        code: "flat",
        message: format!(
            "flat sheet (T = -1): the ruling pattern of T = -1 + {FLAT_PROBE:e}, laid flat"
        ),
    });
}

/// What [`Prepared::build_unless`] ends with.
pub(crate) enum Outcome<R> {
    /// The caller's early answer, given before the two sides were joined.
    Early(R),
    /// The model, as [`Prepared::build`] makes it.
    Model(Box<Model>),
}

/// One additional crease of a build as its model would have it, seen from the crease's side
/// of the primary crease before the two sides are joined.
pub(crate) struct CreaseView<'s> {
    /// The crease's data, as in [`Model::creases`].
    pub(crate) data: &'s AdditionalCreaseData,
    side: &'s SideOutput,
}

impl CreaseView<'_> {
    /// The flat outlines of the faces of this side whose crease index (in
    /// [`Model::crease_ids`]) passes `pick`, in the model's order.
    pub(crate) fn side_polygons(&self, pick: impl Fn(u16) -> bool) -> Vec<Vec<DVec2>> {
        let mesh = &self.side.mesh;
        (mesh.faces.iter())
            .filter(|f| pick(f.crease))
            .map(|f| f.vertices.iter().map(|&v| mesh.v2[v as usize]).collect())
            .collect()
    }

    /// The additional creases of this side, as the model would have them.
    pub(crate) fn side_creases(&self) -> &[AdditionalCreaseData] {
        &self.side.crease_data
    }

    /// The flat outlines of the crease's strip (its faces, in the model's order), as
    /// [`Model::face_polygon`] gives them.
    pub(crate) fn strip_polygons(&self) -> Vec<Vec<DVec2>> {
        let mesh = &self.side.mesh;
        (mesh.faces.iter())
            .filter(|f| f.crease == self.data.index)
            .map(|f| f.vertices.iter().map(|&v| mesh.v2[v as usize]).collect())
            .collect()
    }
}

impl Prepared<'_> {
    /// [`Prepared::build`], unless `early`, shown additional crease `k` (`design.creases[k]`)
    /// as the model would have it, answers before the two sides are joined: a caller that
    /// only needs the figures of one crease when they pass a test (a cost above a bound)
    /// is spared the join, its edges and checks (which can still reject the model: the early
    /// answer may be given for a design whose model would not build). Only with a cache,
    /// without trims (which cut the faces after the join), at T above the flat probe, and
    /// where the primary needs no extra vertices (a refined build's sides are those of its
    /// last pass); otherwise `early` is not asked. Where it declines, the sides it was shown
    /// are joined into the model.
    ///
    /// With `stop_above`, the crease's side stops as soon as the crease's torsion cost
    /// (eq. 3.13, [`crate::region::torsion_cost`]) is known to be above it, before its far
    /// side is solved: the early answer is then that cost, and `early` is not asked.
    pub(crate) fn build_unless<R: From<f64>>(
        &self,
        fold: f64,
        k: usize,
        stop_above: Option<f64>,
        early: impl FnOnce(&CreaseView<'_>) -> Option<R>,
    ) -> Result<Outcome<R>, BuildError> {
        check_fold(fold)?;
        let design = self.design;
        let Some(cache) = self.cache else {
            return self.build(fold).map(|m| Outcome::Model(Box::new(m)));
        };
        if !design.trims.is_empty() || k >= design.creases.len() || fold < -1.0 + FLAT_PROBE {
            return self.build(fold).map(|m| Outcome::Model(Box::new(m)));
        }
        let stop = stop_above.map(|bound| (k, bound));
        let (stage, left, right) = match self.sides_cached(cache, fold, &[], stop)? {
            Ok(parts) => parts,
            Err(cost) => return Ok(Outcome::Early(R::from(cost))),
        };
        // The first pass of [`Prepared::build_refined`]: where it asks for extra vertices, the
        // model is that of a later pass.
        let both = left.crease_data.iter().chain(&right.crease_data);
        let base = stage.rest.s.len();
        if design.sampling.refine
            && REFINE_CAP * base > 0
            && !refinement(both, design.sampling.spacing).is_empty()
        {
            let first = self.finish(stage.rest.clone(), left.joinable(&right), &right)?;
            return (self.refine_from(fold, first)).map(|m| Outcome::Model(Box::new(m)));
        }
        let side = match design.creases[k].side {
            Side::Left => &left,
            Side::Right => &right,
        };
        let answer = (side.crease_data.iter())
            .find(|c| c.index as usize == k + 1)
            .and_then(|data| early(&CreaseView { data, side }));
        match answer {
            Some(r) => Ok(Outcome::Early(r)),
            None => (self.finish(stage.rest.clone(), left.joinable(&right), &right))
                .map(|m| Outcome::Model(Box::new(m))),
        }
    }
}

/// Builds the model with the primary crease sampled uniformly at `sampling.spacing` plus
/// vertices at the arc lengths `extra` (mm).
impl Prepared<'_> {
    fn build_at(&self, fold: f64, extra: &[f64]) -> Result<Model, BuildError> {
        // Without trims (which cut faces after both sides are made) each side makes its own
        // edges.
        let with_edges = self.design.trims.is_empty();
        let Some(cache) = self.cache else {
            let Stage {
                mesh,
                sources: [left_src, right_src],
                miss,
                rest,
            } = self.stage(fold, extra)?;
            let right_mesh = mesh.clone();
            let creases = Arc::clone(&self.creases);
            let (left, right) = crate::par::join(
                || {
                    whole(build_side(
                        &self.creases,
                        Side::Left,
                        mesh,
                        left_src,
                        miss,
                        with_edges,
                        None,
                    ))
                },
                move || {
                    whole(build_side(
                        &creases,
                        Side::Right,
                        right_mesh,
                        right_src,
                        miss,
                        with_edges,
                        None,
                    ))
                },
            );
            return self.finish(rest, left?, &right?);
        };
        let (stage, left, right) = whole(self.sides_cached(cache, fold, extra, None))?;
        self.finish(stage.rest.clone(), left.joinable(&right), &right)
    }

    /// With a cache (module docs of [`Rebuilder`]): the stage and the two sides of the
    /// build at `fold` with the primary's extra vertices `extra`, as the last builds made
    /// them where their inputs are the same.
    ///
    /// With `stop` (crease index k, bound), a side stops where crease k's torsion cost is
    /// above the bound ([`crate::region::NextCrease::stop_above`]): `Ok(Err(cost))`, and
    /// that side is not kept.
    fn sides_cached(
        &self,
        cache: &Mutex<StageCache>,
        fold: f64,
        extra: &[f64],
        stop: Option<(usize, f64)>,
    ) -> Result<Result<StageAndSides, f64>, BuildError> {
        let with_edges = self.design.trims.is_empty();
        let key = StageKey {
            fold: fold.to_bits(),
            extra: extra.iter().map(|x| x.to_bits()).collect(),
        };
        let found = cache.lock().ok().and_then(|mut c| c.stage(&key));
        let stage = match found {
            Some(st) => st,
            None => {
                let st = Arc::new(self.stage(fold, extra)?);
                if let Ok(mut c) = cache.lock() {
                    c.put_stage(key, Arc::clone(&st));
                }
                st
            }
        };
        let side_key = |side: Side| SideKey::of(self.design, side, with_edges);
        let keys = [side_key(Side::Left), side_key(Side::Right)];
        let [hit_l, hit_r] = match cache.lock() {
            Ok(mut c) => [c.side(&stage, &keys[0]), c.side(&stage, &keys[1])],
            Err(_) => [None, None],
        };
        let make = move |creases: &CreaseSet, st: &Stage, side: Side| {
            let si = side_index(side);
            let (mesh, src) = (st.mesh.clone(), st.sources[si].clone());
            build_side(creases, side, mesh, src, st.miss, with_edges, stop).map(|r| r.map(Arc::new))
        };
        let built = |s: Arc<SideOutput>| Ok(Ok(s));
        let (left, right) = match (hit_l, hit_r) {
            (Some(l), Some(r)) => (built(l), built(r)),
            (Some(l), None) => (built(l), make(&self.creases, &stage, Side::Right)),
            (None, Some(r)) => (make(&self.creases, &stage, Side::Left), built(r)),
            (None, None) => {
                let (st, creases) = (Arc::clone(&stage), Arc::clone(&self.creases));
                crate::par::join(
                    || make(&self.creases, &stage, Side::Left),
                    move || make(&creases, &st, Side::Right),
                )
            }
        };
        let [kl, kr] = keys;
        let (left, right) = match (left?, right?) {
            (Ok(l), Ok(r)) => (l, r),
            // (A side that stopped is not kept; the other is.)
            (Err(cost), other) | (other, Err(cost)) => {
                if let (Ok(s), Ok(mut c)) = (other, cache.lock()) {
                    let key = if stop.is_some_and(|(k, _)| self.creases.sides[k] == Side::Left) {
                        kr
                    } else {
                        kl
                    };
                    c.put_side(&stage, key, s);
                }
                return Ok(Err(cost));
            }
        };
        if let Ok(mut c) = cache.lock() {
            c.put_side(&stage, kl, Arc::clone(&left));
            c.put_side(&stage, kr, Arc::clone(&right));
        }
        Ok(Ok((stage, left, right)))
    }

    /// A build's first, serial part: the primary crease on the sheet, its rulings, folded
    /// rigidly, and the mesh so far (its vertices and crease edges), from which both sides
    /// are built.
    fn stage(&self, fold: f64, extra: &[f64]) -> Result<Stage, BuildError> {
        let design = self.design;
        let sheet = self.sheet;
        let p = &design.primary;
        let f = &self.prim.f;
        let start = DVec2::from(p.start);
        let mut diagnostics = Vec::new();

        // 1. The in-sheet part of the 2D crease.
        let (s_a, s_b) = (self.prim.s_a, self.prim.s_b);
        if s_a > 0.0 || s_b < p.length {
            diagnostics.push(Diagnostic {
            code: "crease_clipped",
            message: format!(
                "the primary crease leaves the sheet; only s = {s_a:.3}..{s_b:.3} mm of its {:.3} mm is used",
                p.length
            ),
        });
        }
        let mut s = self.prim.s.clone();
        let refined = !extra.is_empty() && {
            // Extra vertices strictly inside, none within 1e-3 spacings of another vertex; the
            // uniform ones are never merged.
            let min_gap = 1e-3 * design.sampling.spacing;
            let mut add: Vec<f64> = extra
                .iter()
                .copied()
                .filter(|&x| x > s_a + min_gap && x < s_b - min_gap)
                .collect();
            add.sort_by(f64::total_cmp);
            add.dedup_by(|a, b| (*a - *b).abs() < min_gap);
            add.retain(|&x| {
                let i = s.partition_point(|&u| u < x);
                (i == 0 || x - s[i - 1] >= min_gap) && (i == s.len() || s[i] - x >= min_gap)
            });
            let any = !add.is_empty();
            s.extend(add);
            s.sort_by(f64::total_cmp);
            any
        };
        let pts: Vec<Point2> = if refined {
            integrate_2d(f, start, p.direction, &s)
        } else {
            self.prim.pts.clone()
        };
        let n = pts.len();
        let last = pts.len() - 1;
        let points_2d: Vec<DVec2> = pts
            .iter()
            .enumerate()
            .map(|(i, q)| {
                // Where the crease was clipped it ends on the edge exactly (the bisection found
                // the crossing; the resampled integration may land a hair's breadth away).
                let clipped = (i == 0 && s_a > 0.0) || (i == last && s_b < p.length);
                if clipped || sheet.inset(q.pos) < ON_BOUNDARY_TOL {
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
        let corners: [DVec2; 4] = sheet.corners().map(|c| c.1);
        let crease_ends_on_edge =
            [points_2d[0], points_2d[n - 1]].map(|q| sheet.on_boundary(q).then_some(q));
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
                let previous_end = (i > 0)
                    .then(|| points_2d[i - 1] + ruling_len[si][i - 1] * rulings_2d[si][i - 1]);
                let anchors = corners
                    .iter()
                    .copied()
                    .chain(previous_end)
                    // Crease vertices on the sheet's edge (where the crease is clipped).
                    .chain(crease_ends_on_edge.iter().flatten().copied());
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
            integrate_frenet(f, fold, Frame3::start(start, p.direction), &[s_a])[0]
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
            let sol = crease_edge_in_space(flat, a, (dl, rl), (dr, rr), hint);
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
            let sol = crease_edge_in_space(flat, c, (dl, rl), (dr, rr), hint);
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
        // 4. The mesh: per side, the primary's strip, cut by the side's first additional crease,
        // then that crease's far strip, cut by the next, and so on outwards.
        let mut mesh = Mesh::new(sheet);
        // (Each side sizes the table of edge kinds for its own edges, `build_side`: the table
        // is copied for every side, whole.)
        mesh.edge_info.reserve(n + 8);
        // About one vertex and one face per crease vertex and side, per strip.
        let vertex_guess = (2 + 2 * design.creases.len().min(8)) * n + 8;
        mesh.v2.reserve(vertex_guess);
        mesh.v3.reserve(vertex_guess);
        mesh.faces.reserve(vertex_guess);
        let crease_ids: Vec<VertexId> = points_2d
            .iter()
            .zip(&points_3d)
            .map(|(&q, &x)| {
                if sheet.on_boundary(q) {
                    // Shares the vertex of a sheet corner or another boundary point there.
                    let id = mesh.on_boundary(q);
                    mesh.v3[id as usize] = x;
                    id
                } else {
                    mesh.inner(q, x)
                }
            })
            .collect();
        let es = if ext_start == points_2d[0] {
            crease_ids[0]
        } else {
            mesh.on_boundary(ext_start)
        };
        let ee = if ext_end == points_2d[n - 1] {
            crease_ids[n - 1]
        } else {
            mesh.on_boundary(ext_end)
        };
        let mut chain = vec![es];
        chain.extend(&crease_ids);
        chain.push(ee);
        mesh.crease_edges(0, &chain);
        // (`miss` holds the strips' and the caps' two-cone misses so far.)
        // The two sides share only the primary crease's vertices (and the sheet's corners and
        // the crease's ends on the edge): each is meshed on its own copy of the mesh so far,
        // the right one on the helper thread when it is free (module `par`), and the two are
        // joined with the right side's new vertices numbered after the left side's — the
        // numbering of building them one after the other.
        let base_vertices = mesh.v2.len();
        let source = |side: Side| {
            let si = side_index(side);
            Source {
                crease: 0,
                id: "P".into(),
                ids: crease_ids.clone(),
                p2: points_2d.clone(),
                p3: points_3d.clone(),
                dir2: rulings_2d[si].clone(),
                dir3: rulings_3d[si].clone(),
                maps: strip_maps[si].clone(),
                caps: [start_caps[si], end_caps[si]],
                ends: [(es, ext_start), (ee, ext_end)],
                region_left: side == Side::Left,
                ruling_kind: EdgeKind::Ruling(side),
                far: None,
                tau: samples.iter().map(|q| q.tau).collect(),
                tau_primary: samples.iter().map(|q| q.tau).collect(),
                origin_s: s.clone(),
            }
        };
        // The kinds of the edges between the mesh's vertices before the sides (the primary
        // crease's), to tell what each side changed.
        let base_edge_info = mesh.edge_info.clone();
        Ok(Stage {
            sources: [source(Side::Left), source(Side::Right)],
            mesh,
            miss,
            rest: StageRest {
                fold,
                diagnostics,
                s,
                samples,
                beta,
                points_2d,
                tangents_2d,
                points_3d,
                rulings_2d,
                rulings_3d,
                crease_ids,
                ends_2d: [ext_start, ext_end],
                first_map: strip_maps[0][0],
                base_vertices,
                base_edge_info,
            },
        })
    }

    /// A build's last part: the two sides joined, trimmed, their edges made, the result
    /// checked.
    fn finish(
        &self,
        rest: StageRest,
        left: SideOutput,
        right: &SideOutput,
    ) -> Result<Model, BuildError> {
        let design = self.design;
        let sheet = self.sheet;
        let StageRest {
            fold,
            mut diagnostics,
            s,
            samples,
            beta,
            points_2d,
            tangents_2d,
            points_3d,
            rulings_2d,
            rulings_3d,
            crease_ids,
            ends_2d: [ext_start, ext_end],
            first_map,
            base_vertices,
            base_edge_info,
        } = rest;
        let mut crease_names = vec!["P".to_string()];
        crease_names.extend(design.creases.iter().map(|c| c.id.clone()));

        let miss = if right.miss.0 > left.miss.0 {
            right.miss
        } else {
            left.miss
        };
        diagnostics.extend(left.diagnostics);
        diagnostics.extend(right.diagnostics.iter().cloned());
        let ruling_len = [left.ruling_len, right.ruling_len.clone()];
        let mut primary_crossing = [left.crossing, right.crossing.clone()];
        let mut crease_data = left.crease_data;
        let mut mesh = left.mesh;
        let shift = mesh.v2.len() - base_vertices;
        let renumber = |v: VertexId| {
            if (v as usize) < base_vertices {
                v
            } else {
                v + shift as VertexId
            }
        };
        for c in &right.crease_data {
            let mut c = c.clone();
            for v in &mut c.vertex_ids {
                *v = renumber(*v);
            }
            crease_data.push(c);
        }
        let right_faces_from = mesh.faces.len();
        let copied = mesh.absorb(&right.mesh, base_vertices, renumber);
        // The sides' own edges serve unless a trim cuts faces afterwards, or a shared vertex
        // was placed differently by the two sides (a tear: the right side's faces then have
        // a copy of it, which its edges do not know).
        let sides_edges = match (left.edges, &right.edges) {
            (Some(l), Some(r)) if !copied => Some((l, r, right_faces_from)),
            _ => None,
        };
        if sides_edges.is_none() {
            let right_edge_info = &right.mesh.edge_info;
            mesh.merge_edge_info(right_edge_info, base_vertices, renumber, &base_edge_info);
        }
        let (closure_miss, miss_at) = miss;
        if closure_miss > 1e-9 {
            diagnostics.push(Diagnostic {
            code: "no_folded_form",
            message: format!(
                "the flat sector angles cannot be closed in space (cones miss by up to {closure_miss:.3e} rad): the folded form does not exist here"
            ),
        });
        }
        // Trims: cut the faces to the part of the sheet that holds the primary crease's middle.
        let mut kept_area = sheet.w * sheet.h;
        let mut kept_area_of_outline = true;
        for (i, t) in self.creases.trims.iter().enumerate() {
            let (region, line) =
                (t.as_ref()).map_err(|e| BuildError::Geometry(format!("trims[{i}]: {e}")))?;
            crate::trim::apply(&mut mesh, region, line);
            kept_area = signed_area(region).abs();
        }
        // What is cut away may have torn (a far side is closed only where it is kept): the
        // tear is that of the faces left.
        if !design.trims.is_empty() {
            (mesh.tear, mesh.tear_at) = mesh.tear_of_faces();
        }
        if mesh.tear > crate::region::WELD {
            diagnostics.push(Diagnostic {
            code: "torn",
            message: format!(
                "faces disagree about shared vertices by up to {:.3e} mm{} (crossed rulings or an open far side)",
                mesh.tear,
                match mesh.tear_at {
                    Some(p) => format!(" near ({:.1}, {:.1}) mm", p.x, p.y),
                    None => String::new(),
                }
            ),
        });
        } else if mesh.tear > 1e-9 {
            diagnostics.push(Diagnostic {
                code: "welded",
                message: format!(
                    "faces placed shared vertices up to {:.3e} mm apart (round-off of the far-side solve at this sampling): they share them, so the model is exact to that",
                    mesh.tear
                ),
            });
        }
        // Vertices no face uses are placed flat by the first strip.
        for (id, slot) in mesh.v3.iter_mut().enumerate() {
            if slot.is_nan() {
                *slot = first_map.apply(mesh.v2[id]);
            }
        }

        // 5. Edges from the faces (module docs of [`edge_slots`]): made by the two sides,
        // except those between two vertices of the mesh before them (the primary crease's
        // edges, which both sides' faces share), made here; after a trim all are made here.
        let mut edges: Vec<Edge> = match sides_edges {
            Some((left_edges, right_edges, right_faces_from)) => {
                let mut pending: Vec<(usize, EdgeSlot)> = Vec::new();
                let mut at: FastMap<(VertexId, VertexId), usize> = FastMap::default();
                let mut edges: Vec<Option<Edge>> =
                    Vec::with_capacity(left_edges.len() + right_edges.len());
                for e in left_edges {
                    if let SideEdge::Shared(slot, _) = &e {
                        at.insert(slot.key(), pending.len());
                        pending.push((edges.len(), *slot));
                    }
                    edges.push(match e {
                        SideEdge::Done(e) => Some(e),
                        SideEdge::Shared(..) => None,
                    });
                }
                for e in right_edges {
                    match *e {
                        SideEdge::Done(mut e) => {
                            e.v = e.v.map(&renumber);
                            edges.push(Some(e));
                        }
                        SideEdge::Shared(slot, info) => {
                            // A kind the right side gave an edge between two shared
                            // vertices (a ruling ending on a sheet corner) is the last word,
                            // as if it had been built after the left side.
                            if let Some(info) = info
                                && base_edge_info.get(&slot.key()) != Some(&info)
                            {
                                mesh.edge_info.insert(slot.key(), info);
                            }
                            let slot = slot.shifted(right_faces_from);
                            match at.get(&slot.key()) {
                                Some(&k) => pending[k].1.absorb(&slot),
                                None => {
                                    pending.push((edges.len(), slot));
                                    edges.push(None);
                                }
                            }
                        }
                    }
                }
                for (pos, slot) in pending {
                    edges[pos] = Some(finish_edge(&mesh, &slot));
                }
                edges.into_iter().flatten().collect()
            }
            None => edge_slots(&mesh.faces)
                .iter()
                .map(|slot| finish_edge(&mesh, slot))
                .collect(),
        };

        if mesh.tear > crate::region::WELD {
            mend_seams(&mesh, &mut edges);
        }
        settle_flat_folds(&mut edges, &mesh.v2, &crease_names, &mut diagnostics);
        // Only where the folded form is whole: a tear or a mirrored strip bends the
        // rulings beside it without limit, and is reported as what it is.
        if mesh.tear <= crate::region::WELD {
            let mut whole = vec![false; crease_names.len()];
            whole[0] = true;
            for c in &crease_data {
                if let Some(w) = whole.get_mut(c.index as usize) {
                    *w = c.closed && c.far_mirrored.is_empty();
                }
            }
            diagnostics.extend(ruling_fold_diagnostics(
                &edges,
                &mesh.v2,
                &crease_names,
                &whole,
            ));
        }

        // A trim leaves vertices that no face uses any more: drop them (crease vertices that
        // were cut off get `VertexId::MAX` in the crease data).
        let mut vertices_2d = mesh.v2;
        let mut vertices_3d = mesh.v3;
        let mut faces = mesh.faces;
        let mut crease_ids = crease_ids;
        // So does a sheet corner that no face reaches (a hole where a far ruling runs back
        // across its crease, as fig12's L2 leaves): it was written to FOLD and OBJ at a
        // made-up folded position.
        let dropped = {
            let mut chains: Vec<&mut Vec<VertexId>> = std::iter::once(&mut crease_ids)
                .chain(crease_data.iter_mut().map(|c| &mut c.vertex_ids))
                .collect();
            drop_unused(
                &mut vertices_2d,
                &mut vertices_3d,
                &mut faces,
                &mut edges,
                &mut chains,
            )
        };
        if !design.trims.is_empty() || dropped {
            // The rulings' crossings were found before the trims: a vertex they cut away has
            // no rulings left to cross, and where what is left of a strip does not cross, its
            // rulings crossed only in the part cut away.
            let polygon = |f: &Face| -> Vec<DVec2> {
                f.vertices
                    .iter()
                    .map(|&v| vertices_2d[v as usize])
                    .collect()
            };
            let strip_crosses = |crease: u16| {
                let polys: Vec<Vec<DVec2>> = (faces.iter())
                    .filter(|f| f.crease == crease)
                    .map(polygon)
                    .collect();
                crate::overlap::crossed_area(polys.iter().map(Vec::as_slice)) > 0.0
            };
            for c in &mut crease_data {
                for (x, &v) in c.crossing.iter_mut().zip(&c.vertex_ids) {
                    *x &= v != VertexId::MAX;
                }
                if c.crossing.contains(&true) && !strip_crosses(c.index) {
                    c.crossing.iter_mut().for_each(|x| *x = false);
                }
            }
            if design.trims.len() > 1 {
                kept_area_of_outline = self.creases.kept_outline_area.is_some();
                kept_area = self.creases.kept_outline_area.unwrap_or_else(|| {
                    let signed: f64 = faces.iter().map(|f| signed_area(&polygon(f))).sum();
                    signed.abs()
                });
            }
            if primary_crossing.iter().flatten().any(|&x| x) && !strip_crosses(0) {
                for side in &mut primary_crossing {
                    side.iter_mut().for_each(|x| *x = false);
                }
            }
        }

        // Folding keeps lengths, so any two points of the folded sheet are at most as far apart
        // as along a path in the flat sheet: well within 4 (w + h), trims and all. Where the
        // rigid folding ran into extreme values (k = k2D / cos α near α = ±π/2 with k2D at its
        // limit) it can place faces far beyond that (1e24 mm, found by fuzzing), or on degenerate
        // frames: that is no folded form, and an error, not a model.
        let reach = 4.0 * (sheet.w + sheet.h);
        let anchor = vertices_3d.iter().copied().find(|p| p.is_finite());
        let placed_badly = vertices_3d.iter().any(|p| {
            !p.is_finite() || anchor.is_some_and(|a| (*p - a).length() > reach * (1.0 + 1e-6))
        }) || faces.iter().any(|f| !f.placement.normal().is_finite())
            || edges.iter().any(|e| !e.fold_angle.is_finite());
        if placed_badly {
            return Err(BuildError::Geometry(format!(
                "no folded form at T = {fold}: the rigid folding places faces beyond the sheet's reach (the fold is too extreme for its curvature)"
            )));
        }
        Ok(Model {
            sheet,
            fold,
            vertices_2d,
            vertices_3d,
            edges,
            faces,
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
                crossing: primary_crossing,
            },
            crease_ids: crease_names,
            diagnostics,
            closure_miss,
            closure_miss_at: miss_at,
            tear_mm: mesh.tear,
            tear_at: mesh.tear_at,
            kept_area,
            kept_area_of_outline,
            creases: {
                let mut c = crease_data;
                c.sort_by_key(|c| c.index);
                c
            },
        })
    }
}

/// A build's first part ([`Prepared::stage`]): the mesh both sides start from, each side's
/// primary crease as a ruling source, the two-cone miss so far, and what the last part needs.
#[derive(Clone, Debug)]
pub(crate) struct Stage {
    mesh: Mesh,
    sources: [Source; 2],
    miss: (f64, Option<DVec2>),
    rest: StageRest,
}

/// What [`Prepared::finish`] takes from the stage.
#[derive(Clone, Debug)]
struct StageRest {
    fold: f64,
    diagnostics: Vec<Diagnostic>,
    s: Vec<f64>,
    samples: Vec<Sample>,
    beta: Vec<RulingAngles>,
    points_2d: Vec<DVec2>,
    tangents_2d: Vec<DVec2>,
    points_3d: Vec<DVec3>,
    rulings_2d: [Vec<DVec2>; 2],
    rulings_3d: [Vec<DVec3>; 2],
    crease_ids: Vec<VertexId>,
    ends_2d: [DVec2; 2],
    /// The placement of the first strip on the left (for vertices no face places).
    first_map: Rigid,
    /// Vertices of the mesh before the sides.
    base_vertices: usize,
    /// The kinds of the edges between them.
    base_edge_info: crate::region::EdgeKinds,
}

/// A stage and its left and right sides, as kept by a [`crate::Rebuilder`].
type StageAndSides = (Arc<Stage>, Arc<SideOutput>, Arc<SideOutput>);

/// What one side of the primary crease adds to a build: its mesh (the mesh before the side
/// plus the side's vertices, faces and edges), its additional creases and diagnostics.
#[derive(Clone, Debug)]
pub(crate) struct SideOutput {
    mesh: Mesh,
    crease_data: Vec<AdditionalCreaseData>,
    diagnostics: Vec<Diagnostic>,
    /// The primary crease's ruling lengths on this side, mm.
    ruling_len: Vec<f64>,
    /// Whether each of the primary crease's rulings on this side crosses a neighbour.
    crossing: Vec<bool>,
    /// The largest two-cone miss so far (rad) and where, starting from the primary's.
    miss: (f64, Option<DVec2>),
    /// The edges of the side's faces, in order of first appearance, when asked for.
    edges: Option<Vec<SideEdge>>,
}

impl SideOutput {
    /// A copy of this (left) side to join `right` to ([`Prepared::finish`]), its mesh with
    /// room for the right side's vertices and faces (a plain copy has none, and the join
    /// would move it).
    fn joinable(&self, right: &SideOutput) -> SideOutput {
        let other = &right.mesh;
        SideOutput {
            mesh: self.mesh.clone_with_room(other.v2.len(), other.faces.len()),
            crease_data: self.crease_data.clone(),
            diagnostics: self.diagnostics.clone(),
            ruling_len: self.ruling_len.clone(),
            crossing: self.crossing.clone(),
            miss: self.miss,
            edges: self.edges.clone(),
        }
    }
}

/// An edge made by one side, or one between two vertices of the mesh before the sides
/// (which the other side's faces may share), to be made when both sides are joined.
#[derive(Clone, Debug)]
enum SideEdge {
    Done(Edge),
    /// With the kind this side's mesh gives it.
    Shared(EdgeSlot, Option<(EdgeKind, u16)>),
}

/// A face edge: its vertices in the direction of its first appearance, the (last) face
/// that has it in that direction and the one that has it the other way round
/// ([`EdgeSlot::NONE`] for none).
#[derive(Clone, Copy, Debug, PartialEq)]
struct EdgeSlot {
    v: [VertexId; 2],
    f1: usize,
    f2: usize,
}

impl EdgeSlot {
    const NONE: usize = usize::MAX;

    fn key(&self) -> (VertexId, VertexId) {
        crate::region::key(self.v[0], self.v[1])
    }

    /// The slot with its face indices moved by `by`.
    fn shifted(self, by: usize) -> Self {
        let shift = |f: usize| if f == Self::NONE { f } else { f + by };
        Self {
            v: self.v,
            f1: shift(self.f1),
            f2: shift(self.f2),
        }
    }

    /// Takes in the faces of `later`, the same edge seen by faces that come after this
    /// slot's (as if they had been walked after them).
    fn absorb(&mut self, later: &EdgeSlot) {
        let (same, reverse) = if later.v == self.v {
            (later.f1, later.f2)
        } else {
            (later.f2, later.f1)
        };
        if same != Self::NONE {
            self.f1 = same;
        }
        if reverse != Self::NONE {
            self.f2 = reverse;
        }
    }
}

/// Every edge of `faces` once, in order of first appearance.
fn edge_slots(faces: &[Face]) -> Vec<EdgeSlot> {
    let corners: usize = faces.iter().map(|f| f.vertices.len()).sum();
    let mut index: FastMap<(VertexId, VertexId), usize> =
        FastMap::with_capacity_and_hasher(corners, Default::default());
    let mut slots: Vec<EdgeSlot> = Vec::with_capacity(corners);
    for (fi, f) in faces.iter().enumerate() {
        let m = f.vertices.len();
        for i in 0..m {
            let (a, b) = (f.vertices[i], f.vertices[(i + 1) % m]);
            match index.entry(crate::region::key(a, b)) {
                std::collections::hash_map::Entry::Vacant(e) => {
                    e.insert(slots.len());
                    let f2 = if a == b { fi } else { EdgeSlot::NONE };
                    slots.push(EdgeSlot {
                        v: [a, b],
                        f1: fi,
                        f2,
                    });
                }
                std::collections::hash_map::Entry::Occupied(e) => {
                    let slot = &mut slots[*e.get()];
                    if slot.v == [a, b] {
                        slot.f1 = fi;
                    }
                    if slot.v == [b, a] {
                        slot.f2 = fi;
                    }
                }
            }
        }
    }
    slots
}

/// For each vertex, the first vertex at the same flat position (to 1e-9 mm): its own id, or
/// the vertex it is a copy of (where two faces placed a shared vertex differently, a tear,
/// the later face got a copy: [`Mesh::face_with_crease`], [`Mesh::absorb`]). Distinct
/// vertices of a mesh never share a flat position.
fn twins(v2: &[DVec2]) -> Vec<VertexId> {
    // On a 1e-9 mm grid ([`crate::region`]'s merge distance): a trim cuts the two copies of
    // a torn edge at points that round differently (7e-15 mm apart).
    let mut first: FastMap<(i64, i64), VertexId> =
        FastMap::with_capacity_and_hasher(v2.len(), Default::default());
    (v2.iter().enumerate())
        .map(|(i, p)| *first.entry(grid_key(*p)).or_insert(i as VertexId))
        .collect()
}

/// A flat point on the 1e-9 mm grid on which [`twins`] and [`keep_directions`] match
/// points.
fn grid_key(p: DVec2) -> (i64, i64) {
    ((p.x * 1e9).round() as i64, (p.y * 1e9).round() as i64)
}

/// How close (radians) to ±π a crease edge's fold angle is folded flat: its two faces'
/// normals are opposite to rounding, and the sign of the angle between them is rounding too.
pub const FOLDED_FLAT: f64 = 1e-6;

/// Gives each run of a crease's edges folded flat (within [`FOLDED_FLAT`] of ±π: edges of
/// one crease joined end to end at shared flat points, so that the two copies of an edge
/// along a tear are one run) one sign: that of the folded edges of the crease that the run
/// meets at its ends, where their votes have a sign (each such edge voting once); else
/// (none at its ends, or ends that disagree) that of most of the crease's other folded
/// edges; + where it has none. Says which creases are folded flat. (A fold angle cannot
/// jump from +180° to −180° inside a run without the flap passing through the sheet, so a
/// run continues the stretch it lies in: a crease with mountain and valley stretches gives
/// each run the sign of its own stretch, not of most of the crease.) A crease straight
/// on the sheet across a bent surface can only fold flat (k2D = k cos α = 0 needs α = 90°: its far side
/// lies on the near side); the atan2 of the two opposite normals then came out +180° or
/// −180° edge by edge, and such a crease was written valley, mountain, valley along its
/// length, as if its flap passed through the sheet twice. `names`: the creases' ids by index.
fn settle_flat_folds(
    edges: &mut [Edge],
    v2: &[DVec2],
    names: &[String],
    diagnostics: &mut Vec<Diagnostic>,
) {
    use std::f64::consts::PI;
    let flat = |e: &Edge| e.kind == EdgeKind::Crease && PI - e.fold_angle.abs() < FOLDED_FLAT;
    // Per crease: flat-folded edges, all its folded edges, sign votes of the other folded
    // edges, and where the first flat-folded edge is; and its edges.
    let mut count = vec![(0usize, 0usize, 0i64, DVec2::ZERO); names.len()];
    let mut by_crease: Vec<Vec<usize>> = vec![Vec::new(); names.len()];
    for (k, e) in edges
        .iter()
        .enumerate()
        .filter(|(_, e)| e.kind == EdgeKind::Crease)
    {
        let Some(c) = count.get_mut(e.crease as usize) else {
            continue;
        };
        by_crease[e.crease as usize].push(k);
        c.1 += 1;
        if flat(e) {
            if c.0 == 0 {
                c.3 = 0.5 * (v2[e.v[0] as usize] + v2[e.v[1] as usize]);
            }
            c.0 += 1;
        } else if e.fold_angle > FLAT_FOLD_ANGLE {
            c.2 += 1;
        } else if e.fold_angle < -FLAT_FOLD_ANGLE {
            c.2 -= 1;
        }
    }
    if count.iter().all(|c| c.0 == 0) {
        return;
    }
    // Each vertex's first copy at its flat point (along a tear the two sides' faces hold
    // different copies).
    let canon = twins(v2);
    for (i, &(n, total, others, at)) in count.iter().enumerate() {
        if n == 0 {
            continue;
        }
        // A crease folded flat all along has no other edge to follow: +, whatever the
        // rounding of its own angles (their signs could come out differently at other T).
        let majority = match others.signum() {
            0 => 1.0,
            s => s as f64,
        };
        let mine = &by_crease[i];
        // The crease's edges at each flat point (a vertex and its copies along a tear).
        let mut at_point: FastMap<VertexId, Vec<usize>> = FastMap::default();
        for &k in mine {
            for v in edges[k].v {
                at_point.entry(canon[v as usize]).or_default().push(k);
            }
        }
        // The flat point pair of an edge: its copies along a tear have the same.
        let pair = |e: &Edge| crate::region::key(canon[e.v[0] as usize], canon[e.v[1] as usize]);
        // Each run of flat edges, walked over shared flat points; the votes of the folded
        // edges it meets, each once.
        let mut in_run: FastMap<usize, ()> = FastMap::default();
        for &k0 in mine {
            if in_run.contains_key(&k0) || !flat(&edges[k0]) {
                continue;
            }
            let (mut run, mut stack) = (Vec::new(), vec![k0]);
            let mut voted: FastMap<(VertexId, VertexId), i64> = FastMap::default();
            in_run.insert(k0, ());
            while let Some(k) = stack.pop() {
                run.push(k);
                for v in edges[k].v {
                    for &j in at_point.get(&canon[v as usize]).into_iter().flatten() {
                        let e = &edges[j];
                        if in_run.contains_key(&j) {
                            continue;
                        }
                        if flat(e) {
                            in_run.insert(j, ());
                            stack.push(j);
                        } else if e.fold_angle.abs() > FLAT_FOLD_ANGLE {
                            voted.insert(pair(e), e.fold_angle.signum() as i64);
                        }
                    }
                }
            }
            let votes: i64 = voted.values().sum();
            let sign = match votes.signum() {
                0 => majority,
                s => s as f64,
            };
            for k in run {
                let e = &mut edges[k];
                e.fold_angle = sign * e.fold_angle.abs();
                e.assignment = Assignment::of(e.kind, e.fold_angle);
            }
        }
        let why = if i == 0 {
            " (α = 90°: the sheet folded completely)"
        } else {
            ": its far side lies on the near side there (a crease straight on the sheet across a bent surface can only fold flat: k2D = k cos α = 0 needs α = 90°)"
        };
        diagnostics.push(Diagnostic {
            code: "folded_flat",
            message: format!(
                "crease {} is folded flat (180°) along {n} of its {total} edges, from near ({:.1}, {:.1}) mm{why}",
                names[i], at.x, at.y
            ),
        });
    }
}

/// The edges along a tear. There the faces on the two sides hold different copies of the
/// edge's vertices, so each copy of the edge has one face and was made a boundary edge: a
/// cut line in the crease pattern's exports, though the sheet is whole there. Each such edge
/// gets the kind and crease of its twin (the edge between the same flat points that is a
/// crease or ruling: in the mesh's kinds, or another of the model's edges), and the fold
/// angle between the two faces of a pair (or its twin's). The copies keep their own folded
/// positions: the tear stays in space, and is reported as such.
fn mend_seams(mesh: &Mesh, edges: &mut [Edge]) {
    let canon = twins(&mesh.v2);
    if canon.iter().enumerate().all(|(i, &c)| c as usize == i) {
        return;
    }
    let ckey = |[a, b]: [VertexId; 2]| crate::region::key(canon[a as usize], canon[b as usize]);
    let slots = edge_slots(&mesh.faces);
    let mut open: FastMap<(VertexId, VertexId), Vec<usize>> = FastMap::default();
    for (k, s) in slots.iter().enumerate() {
        if s.f2 == EdgeSlot::NONE && s.v[0] != s.v[1] {
            open.entry(ckey(s.v)).or_default().push(k);
        }
    }
    let at: FastMap<(VertexId, VertexId), usize> = (edges.iter().enumerate())
        .map(|(i, e)| (crate::region::key(e.v[0], e.v[1]), i))
        .collect();
    // A crease or ruling between the same flat points, by canonical key.
    let mut twin_of: FastMap<(VertexId, VertexId), Edge> = FastMap::default();
    for e in edges.iter() {
        if e.kind != EdgeKind::Boundary {
            twin_of.entry(ckey(e.v)).or_insert(*e);
        }
    }
    let outline = |v: VertexId| mesh.sheet.on_boundary(mesh.v2[v as usize]);
    for (key, ks) in &open {
        if outline(key.0) && outline(key.1) {
            // Along the sheet's outline an edge stays a boundary edge (as in [`finish_edge`]).
            continue;
        }
        let info = mesh.edge_info.get(key).copied();
        let twin = twin_of.get(key).copied();
        let Some((kind, crease)) = (twin.map(|t| (t.kind, t.crease))).or(info) else {
            continue;
        };
        // Two copies walked in opposite directions (both faces counter-clockwise): the fold
        // between their faces; otherwise the twin's.
        let pair = match &ks[..] {
            &[k1, k2] => {
                let (s1, s2) = (&slots[k1], &slots[k2]);
                let (c1, c2) = (
                    s1.v.map(|v| canon[v as usize]),
                    s2.v.map(|v| canon[v as usize]),
                );
                (c1 == [c2[1], c2[0]]).then(|| {
                    let n1 = mesh.faces[s1.f1].placement.normal();
                    let n2 = mesh.faces[s2.f1].placement.normal();
                    let [a, b] = s1.v;
                    let dir = (mesh.v3[b as usize] - mesh.v3[a as usize]).normalize_or_zero();
                    -(n1.cross(n2).dot(dir)).atan2(n1.dot(n2))
                })
            }
            _ => None,
        };
        let Some(fold_angle) = pair.or(twin.map(|t| t.fold_angle)) else {
            continue;
        };
        for &k in ks {
            if let Some(&i) = at.get(&slots[k].key()) {
                let e = &mut edges[i];
                e.kind = kind;
                e.fold_angle = fold_angle;
                e.assignment = Assignment::of(kind, fold_angle);
                e.crease = crease;
            }
        }
    }
}

/// Drops the vertices that no face uses and renumbers the rest in `faces`, `edges` and the
/// crease vertex lists `chains` (where a dropped vertex becomes `VertexId::MAX`); whether
/// it dropped any (where every vertex is used, nothing is touched).
fn drop_unused(
    v2: &mut Vec<DVec2>,
    v3: &mut Vec<DVec3>,
    faces: &mut [Face],
    edges: &mut [Edge],
    chains: &mut [&mut Vec<VertexId>],
) -> bool {
    let mut used = vec![false; v2.len()];
    for f in faces.iter() {
        for &v in &f.vertices {
            if let Some(u) = used.get_mut(v as usize) {
                *u = true;
            }
        }
    }
    if !used.contains(&false) {
        return false;
    }
    let mut remap = vec![VertexId::MAX; used.len()];
    let mut next = 0;
    for (i, u) in used.iter().enumerate() {
        if *u {
            remap[i] = next;
            next += 1;
        }
    }
    let map = |v: VertexId| remap.get(v as usize).copied().unwrap_or(VertexId::MAX);
    fn keep<T: Copy>(v: &mut Vec<T>, used: &[bool]) {
        let mut i = 0;
        v.retain(|_| {
            i += 1;
            used[i - 1]
        });
    }
    keep(v2, &used);
    keep(v3, &used);
    for f in faces.iter_mut() {
        for v in &mut f.vertices {
            *v = map(*v);
        }
    }
    for e in edges.iter_mut() {
        e.v = e.v.map(map);
    }
    for c in chains.iter_mut() {
        for v in c.iter_mut() {
            *v = map(*v);
        }
    }
    true
}

/// The edge of `slot` in `mesh`: with one face, on the sheet's boundary (or a cut); with
/// two, a crease or a ruling, with the fold angle between the two faces' placements.
fn finish_edge(mesh: &Mesh, slot: &EdgeSlot) -> Edge {
    let [a, b] = slot.v;
    let info = mesh.edge_info.get(&slot.key()).copied();
    let crease = info.map_or(0, |i| i.1);
    if slot.f2 != EdgeSlot::NONE {
        let n1 = mesh.faces[slot.f1].placement.normal();
        let n2 = mesh.faces[slot.f2].placement.normal();
        let dir = (mesh.v3[b as usize] - mesh.v3[a as usize]).normalize_or_zero();
        let fold_angle = -(n1.cross(n2).dot(dir)).atan2(n1.dot(n2));
        let kind = info.map_or(EdgeKind::Crease, |i| i.0);
        Edge {
            v: [a, b],
            kind,
            fold_angle,
            assignment: Assignment::of(kind, fold_angle),
            crease,
        }
    } else {
        let kind = match info.map(|i| i.0) {
            Some(EdgeKind::Crease | EdgeKind::Flat) | None => EdgeKind::Boundary,
            Some(k) => k,
        };
        let kind = if mesh.sheet.on_boundary(mesh.v2[a as usize])
            && mesh.sheet.on_boundary(mesh.v2[b as usize])
        {
            EdgeKind::Boundary
        } else {
            kind
        };
        Edge {
            v: [a, b],
            kind,
            fold_angle: 0.0,
            assignment: Assignment::of(kind, 0.0),
            crease,
        }
    }
}

/// Meshes one side of the primary crease: the primary's strip, cut by the side's first
/// additional crease, then that crease's far strip (eqs 3.4–3.7, closed exactly), cut by
/// the next, and so on outwards.
///
/// With trims, each far side is closed only where the trims keep its faces
/// ([`crate::region::far_source`]). A crease beyond another may then fail where its incoming
/// rulings are those of the first crease's part left open (its vertices lie there, though
/// its own far faces reach into the kept part): if a far side does not close that way, the
/// side is built again with every far side closed whole, as without trims, and that one is
/// taken if all its far sides close.
///
/// With `stop` (crease index k, bound): `Ok(Err(cost))` where crease k's torsion cost is
/// above the bound, found before its far side is solved
/// ([`crate::region::NextCrease::stop_above`]).
fn build_side(
    creases: &CreaseSet,
    side: Side,
    mesh: Mesh,
    primary: Source,
    miss: (f64, Option<DVec2>),
    with_edges: bool,
    stop: Option<(usize, f64)>,
) -> Result<Result<SideOutput, f64>, BuildError> {
    if creases.kept.is_empty() {
        return build_side_with(creases, side, mesh, primary, miss, with_edges, (&[], stop));
    }
    let trimmed = match build_side_with(
        creases,
        side,
        mesh.clone(),
        primary.clone(),
        miss,
        with_edges,
        (&creases.kept, stop),
    )? {
        Ok(s) => s,
        Err(cost) => return Ok(Err(cost)),
    };
    if trimmed.crease_data.iter().all(|c| c.closed) {
        return Ok(Ok(trimmed));
    }
    match build_side_with(creases, side, mesh, primary, miss, with_edges, (&[], stop)) {
        Ok(Ok(whole)) if whole.crease_data.iter().all(|c| c.closed) => Ok(Ok(whole)),
        _ => Ok(Ok(trimmed)),
    }
}

/// A side built without a stop ([`build_side`]), which has no cost to stop at.
fn whole<T>(side: Result<Result<T, f64>, BuildError>) -> Result<T, BuildError> {
    side?.map_err(|_| BuildError::Geometry("a side stopped without a bound".into()))
}

/// [`build_side`] with far sides closed only where their faces reach into the regions
/// `kept` (none: closed whole), stopping as [`build_side`] does with `stop`.
fn build_side_with(
    creases: &CreaseSet,
    side: Side,
    mut mesh: Mesh,
    primary: Source,
    miss: (f64, Option<DVec2>),
    with_edges: bool,
    (kept, stop): (&[Vec<DVec2>], Option<(usize, f64)>),
) -> Result<Result<SideOutput, f64>, BuildError> {
    let base = mesh.v2.len();
    let mut miss = miss;
    let mut diagnostics = Vec::new();
    let mut crease_data: Vec<AdditionalCreaseData> = Vec::new();
    let mut ruling_len = Vec::new();
    let mut crossing_out = Vec::new();
    let mut src = primary;
    let on_side: Vec<usize> = (0..creases.sides.len())
        .filter(|&k| creases.sides[k] == side)
        .collect();
    // About two ruling edges per crease vertex in the primary's strip and as many again in
    // each additional crease's far strip (sized once instead of rehashed as it grows).
    let edge_guess = (2 + 4 * on_side.len().min(8)) * src.ids.len();
    mesh.edge_info.reserve(edge_guess);
    // About one vertex and one face per crease vertex and strip (a copy of the mesh so far
    // has no spare room).
    let vertex_guess = (1 + 2 * on_side.len().min(8)) * src.ids.len() + 8;
    mesh.v2.reserve(vertex_guess);
    mesh.v3.reserve(vertex_guess);
    mesh.faces.reserve(vertex_guess);
    let mut level = 0;
    loop {
        let next = match on_side.get(level) {
            Some(&k) => {
                let t = creases.clips[k].clone().map_err(|e| {
                    BuildError::Geometry(format!("creases[{k}] ({}): {e}", creases.ids[k]))
                })?;
                Some((
                    k,
                    NextCrease {
                        id: &creases.ids[k],
                        curve: &creases.curves[k],
                        t,
                        smoothing: creases.smoothing,
                        kept,
                        stop_above: stop.filter(|s| s.0 == k).map(|s| s.1),
                    },
                ))
            }
            None => None,
        };
        let ends = mesh.region(&src, next.as_ref().map(|n| &n.1));
        let crossing = rulings_crossing(&src.p2, &ends);
        if level == 0 {
            ruling_len = ends.iter().map(|e| e.len).collect();
            crossing_out = crossing;
        } else if let Some(c) = crease_data.iter_mut().find(|c| c.index == src.crease) {
            c.crossing = crossing;
        }
        let Some((k, nc)) = next else { break };
        // A first crease on its side that meets too few rulings may have been given the
        // wrong side (a hand-edited design): say so where it lies on the other one.
        let wrong_side = |e: &str| -> String {
            let on = (level == 0 && e.starts_with("it meets"))
                .then(|| {
                    let c = nc.curve.point(0.5 * (nc.t.0 + nc.t.1));
                    side_of_polyline(&src.p2, c)
                })
                .flatten();
            match on {
                Some(s) if s != side => format!(
                    "; it lies on the primary crease's {} side: is its \"side\" right (\"{}\")?",
                    s.word(),
                    side_name(s)
                ),
                // (With sampling.spacing 1e300 mm the primary crease has its two ends only.)
                _ if level == 0 && e.starts_with("it meets") && src.ids.len() < 4 => format!(
                    "; the primary crease has {} vertices: is sampling.spacing too coarse?",
                    src.ids.len()
                ),
                _ => String::new(),
            }
        };
        let far = far_source(&mut mesh, &src, &ends, &nc, (k + 1) as u16, side, &mut miss)
            .map_err(|e| {
                let hint = wrong_side(&e);
                BuildError::Geometry(format!("creases[{k}] ({}): {e}{hint}", creases.ids[k]))
            })?;
        let (next_src, data) = match far {
            crate::region::FarOutcome::Built(built) => *built,
            crate::region::FarOutcome::Above(cost) => return Ok(Err(cost)),
        };
        src = next_src;
        let mut data = data;
        if let Some(st) = &src.far {
            data.far_slide = st.max_slide;
            data.far_turn = st.max_turn;
            data.far_mirrored = st.mirrored.clone();
        }
        diagnostics.push(far_side_diagnostic(&src, &data));
        diagnostics.extend(chord_diagnostic(&data));
        crease_data.push(data);
        level += 1;
    }
    let edges = with_edges.then(|| {
        edge_slots(&mesh.faces)
            .into_iter()
            .map(|slot| {
                if (slot.v[0] as usize) < base && (slot.v[1] as usize) < base {
                    SideEdge::Shared(slot, mesh.edge_info.get(&slot.key()).copied())
                } else {
                    SideEdge::Done(finish_edge(&mesh, &slot))
                }
            })
            .collect()
    });
    Ok(Ok(SideOutput {
        mesh,
        crease_data,
        diagnostics,
        ruling_len,
        crossing: crossing_out,
        miss,
        edges,
    }))
}

/// Chords of an additional crease longer than this (mm) are compared with its drawn curve
/// ([`AdditionalCreaseData::chord_deviation`]); at the default 5 mm spacing a crease's
/// chords are shorter unless it lies in a fan of rulings.
pub(crate) const CHORD_CHECK_MM: f64 = 8.0;

/// An additional crease whose folded polygon departs from its drawn curve by more than this
/// (mm) is reported ([`chord_diagnostic`]): what a cutter or a scoring tool would notice.
const CHORD_WARN_MM: f64 = 0.5;

/// The diagnostic `crease_chords` where the additional crease `data` folds as chords far
/// from its drawn B-spline ([`AdditionalCreaseData::chord_deviation`]): its vertices are
/// only where incoming rulings meet it, so a crease that lies in a fan of rulings (few of
/// them reach it) is folded, and exported, as a coarse polygon (the paper's Fig. 12
/// difficulty).
fn chord_diagnostic(data: &AdditionalCreaseData) -> Option<Diagnostic> {
    let (worst, at) = data.chord_deviation?;
    (worst > CHORD_WARN_MM).then(|| Diagnostic {
        code: "crease_chords",
        message: format!(
            "crease {}: folds as straight chords between the {} ruling(s) that reach it, up to {worst:.1} mm from its drawn curve near ({:.1}, {:.1}) mm: {}",
            data.id,
            data.points_2d.len(),
            at.x,
            at.y,
            // (A finer sampling gave 1 596 rulings and the same 3.7 mm on a crease drawn
            // past the end of the primary crease's rulings on the left: it adds none there.)
            if data.chord_at_end {
                "no ruling reaches it from there to the sheet's edge; move it across more rulings"
            } else {
                "move it across more rulings, or sample finer (sampling.spacing, sampling.refine)"
            }
        ),
    })
}

/// A ruling folded by more than this (radians, 45°) is reported ([`ruling_fold_diagnostics`]).
/// The rulings of a smooth developable surface bend its discrete faces a little (fig10d:
/// up to 7.6°, fig10d-perturbed-optimized 28°); a crease that few rulings reach can leave a
/// far ruling nearly along the crease and a sliver face folded like a crease (84° on a
/// crease drawn across fig10d's top right corner), on a model that is otherwise valid.
pub const RULING_FOLD_WARN: f64 = std::f64::consts::FRAC_PI_4;

/// For each crease whose rulings (those of its far side; the primary's for `P`) include one
/// folded by more than [`RULING_FOLD_WARN`], the most folded: where on the sheet and by how
/// much; of the creases (indices into `names`) marked in `whole`. The FOLD export writes
/// such a ruling as flat (`F`, with its bend in `edges_curvefold:bend`), as the crease
/// pattern draws it: a sheet folded from the pattern would need a crease there.
fn ruling_fold_diagnostics<'a>(
    edges: &'a [Edge],
    v2: &'a [DVec2],
    names: &'a [String],
    whole: &[bool],
) -> impl Iterator<Item = Diagnostic> + 'a {
    let mut worst: Vec<Option<(f64, DVec2)>> = vec![None; names.len().max(1)];
    for e in edges.iter().filter(|e| {
        matches!(e.kind, EdgeKind::Ruling(_)) && whole.get(e.crease as usize) == Some(&true)
    }) {
        let a = e.fold_angle.abs();
        let Some(slot) = worst.get_mut(e.crease as usize) else {
            continue;
        };
        if a > RULING_FOLD_WARN && slot.is_none_or(|(w, _)| a > w) {
            let mid = 0.5 * (v2[e.v[0] as usize] + v2[e.v[1] as usize]);
            *slot = Some((a, mid));
        }
    }
    worst.into_iter().enumerate().filter_map(move |(k, w)| {
        let (a, at) = w?;
        let whose = match names.get(k) {
            Some(name) if k > 0 => format!("crease {name}: a ruling of its far side"),
            _ => "the primary crease: a ruling".to_string(),
        };
        Some(Diagnostic {
            code: "ruling_folded",
            message: format!(
                "{whose} near ({:.1}, {:.1}) mm is folded by {:.1}°, like a crease, where a ruling only bends a little (the crease pattern draws it as a ruling); it happens where a crease meets few rulings and its far rulings run nearly along it: move the crease across more rulings, or sample finer (sampling.spacing, sampling.refine)",
                at.x,
                at.y,
                a.to_degrees()
            ),
        })
    })
}

/// How the far side of the additional crease `src` came out.
fn far_side_diagnostic(src: &Source, data: &AdditionalCreaseData) -> Diagnostic {
    let trimmed = match data.far_left_open {
        0 => String::new(),
        k => format!(
            " ({k} of its {} vertices left open: the trims cut their far faces away)",
            data.points_2d.len()
        ),
    };
    match &src.far {
        Some(_) if data.far_left_open == data.points_2d.len() => Diagnostic {
            code: "far_side_closed",
            message: format!(
                "crease {}: its far side is cut away by the trims (nothing to close)",
                src.id
            ),
        },
        Some(st) if !st.mirrored.is_empty() => Diagnostic {
            code: "far_side_mirrored",
            message: {
                let at = data.far_problem_at.unwrap_or(src.p2[st.mirrored[0]]);
                format!(
                    "crease {}: far side closed exactly except {} strip(s) near ({:.1}, {:.1}) mm, which come out as mirror images in space (the far rulings eqs 3.4–3.5 ask for there are nearly tangent and cross): no folded form there, the mesh tears{trimmed}",
                    src.id,
                    st.mirrored.len(),
                    at.x,
                    at.y,
                )
            },
        },
        Some(st) => Diagnostic {
            code: "far_side_closed",
            message: format!(
                "crease {}: far side closed exactly in {} Gauss–Newton step(s), vertices slid ≤ {:.2e} mm along their rulings, far rulings turned ≤ {:.3}° from eqs 3.4–3.7{trimmed}",
                src.id,
                st.iterations,
                st.max_slide,
                st.max_turn.to_degrees()
            ),
        },
        None => Diagnostic {
            code: "far_side_open",
            message: format!(
                "crease {}: its far side could not be closed exactly{}; the far rulings follow eqs 3.4–3.7 and the mesh tears{trimmed}",
                src.id,
                match data.far_problem_at {
                    Some(p) => format!(" (least planar near ({:.1}, {:.1}) mm)", p.x, p.y),
                    None => String::new(),
                }
            ),
        },
    }
}

/// The side of the flat polyline `pts` (the primary crease's vertices, in order) that `p`
/// lies on, as seen from its nearest vertex (the tangent there from its neighbours): left
/// towards the tangent's left normal. `None` for fewer than two points.
fn side_of_polyline(pts: &[DVec2], p: DVec2) -> Option<Side> {
    if pts.len() < 2 {
        return None;
    }
    let (i, q) = pts
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.distance_squared(p).total_cmp(&b.1.distance_squared(p)))?;
    let tangent = pts[(i + 1).min(pts.len() - 1)] - pts[i.saturating_sub(1)];
    Some(if tangent.perp_dot(p - *q) >= 0.0 {
        Side::Left
    } else {
        Side::Right
    })
}

/// The design JSON's spelling of a side.
fn side_name(s: Side) -> &'static str {
    match s {
        Side::Left => "Left",
        Side::Right => "Right",
    }
}

impl Model {
    /// The side of the primary crease that the flat point `p` (mm) lies on, as seen from the
    /// crease's nearest vertex: left where `p` is to the left of the crease's tangent there
    /// (towards +N2d), right otherwise. `None` for a model without crease vertices. This is
    /// how a crease drawn through `p` is assigned a side.
    pub fn side_of(&self, p: DVec2) -> Option<Side> {
        let pts = &self.primary.points_2d;
        let (i, q) = pts
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.distance_squared(p).total_cmp(&b.1.distance_squared(p)))?;
        let tangent = self.primary.tangents_2d.get(i).copied().unwrap_or_else(|| {
            let a = pts[i.saturating_sub(1)];
            let b = pts[(i + 1).min(pts.len() - 1)];
            (b - a).normalize_or(DVec2::X)
        });
        Some(if tangent.perp_dot(p - *q) >= 0.0 {
            Side::Left
        } else {
            Side::Right
        })
    }

    /// The side of the primary crease that a crease along `curve` lies on: [`Model::side_of`]
    /// the middle (in its parameter) of its part on the sheet, or of the whole curve where it
    /// does not cross the sheet. The middle of the whole curve would not do: a stroke drawn
    /// far past the sheet's edge has it off the sheet, beyond the primary crease's end.
    pub fn side_of_curve(&self, curve: &BSpline) -> Option<Side> {
        let mid = crate::region::clip_to_sheet(curve, &self.sheet)
            .map_or(1.5, |(t0, t1)| 0.5 * (t0 + t1));
        self.side_of(curve.point(mid))
    }

    /// Where a new additional crease along `curve` goes in `design` (the design this model
    /// was built from): its side of the primary crease and its place in `design.creases`,
    /// before the first crease of that side that it lies between the primary crease and
    /// (creases are built from the primary outwards in that order, so a crease drawn
    /// between the primary and L1 goes before L1, not after it: at the end of the list it
    /// met none of the rulings it crosses, L1's far ones being beyond it); at the end where
    /// there is none. `Err` says why it cannot be added: it does not run from the sheet's
    /// edge to its edge, or it crosses the primary crease or another crease (which leaves
    /// it no strip of rulings to fold in).
    pub fn place_crease(&self, design: &Design, curve: &BSpline) -> Result<(Side, usize), String> {
        let t = clip_to_sheet(curve, &self.sheet)?;
        // Where `curve` crosses the polyline `line` inside the sheet: two creases that meet
        // on its edge (a stroke from the primary crease's start at a corner) do not cross.
        const EDGE_TOUCH_MM: f64 = 0.5;
        let crosses = |line: &[DVec2]| {
            line.windows(2).find_map(|w| {
                let (d, len2) = (w[1] - w[0], (w[1] - w[0]).length_squared());
                (curve.line_hits(w[0], d).into_iter())
                    .filter(|u| (t.0..=t.1).contains(u))
                    .map(|u| curve.point(u))
                    .find(|&p| {
                        let along = (p - w[0]).dot(d) / len2;
                        len2 > 0.0
                            && (0.0..=1.0).contains(&along)
                            && self.sheet.inset(p) > EDGE_TOUCH_MM
                    })
            })
        };
        let mut primary = vec![self.primary.ends_2d[0]];
        primary.extend(&self.primary.points_2d);
        primary.push(self.primary.ends_2d[1]);
        if let Some(p) = crosses(&primary) {
            return Err(format!(
                "it crosses the primary crease near ({:.1}, {:.1}) mm: an additional crease lies on one side of it",
                p.x, p.y
            ));
        }
        let mid = curve.point(0.5 * (t.0 + t.1));
        let side = self
            .side_of(mid)
            .ok_or_else(|| "the primary crease has no vertices".to_string())?;
        // Whether `p` and the primary crease's vertex nearest it lie on opposite sides of the
        // polyline `line` (a crease from edge to edge of the convex sheet): the segment
        // between them crosses it an odd number of times.
        let beyond = |p: DVec2, line: &[DVec2]| {
            let anchor = (self.primary.points_2d.iter())
                .min_by(|a, b| a.distance_squared(p).total_cmp(&b.distance_squared(p)))
                .copied()
                .unwrap_or(p);
            let crossings = line
                .windows(2)
                // (Half-open along the line: a crossing at one of its vertices counts once.)
                .filter(|w| {
                    crate::overlap::segment_params((p, anchor), (w[0], w[1]))
                        .is_some_and(|(a, b)| (0.0..=1.0).contains(&a) && (0.0..1.0).contains(&b))
                })
                .count();
            crossings % 2 == 1
        };
        const SEGMENTS: usize = 256;
        let polyline = |c: &BSpline, (u0, u1): (f64, f64)| -> Vec<DVec2> {
            (0..=SEGMENTS)
                .map(|i| c.point(u0 + (u1 - u0) * i as f64 / SEGMENTS as f64))
                .collect()
        };
        let own = polyline(curve, t);
        let mut at = design.creases.len();
        for (k, c) in design.creases.iter().enumerate() {
            let other = BSpline::new(c.control_points.map(DVec2::from));
            let Ok(u) = clip_to_sheet(&other, &self.sheet) else {
                continue;
            };
            let line = polyline(&other, u);
            if let Some(p) = crosses(&line) {
                return Err(format!(
                    "it crosses crease {} near ({:.1}, {:.1}) mm: creases may not cross",
                    c.id, p.x, p.y
                ));
            }
            // Between the primary and C: on the primary's side of C, and C beyond it (a
            // crease beside C, not nested inside it, is on the primary's side of C too,
            // but C is not beyond it: it goes after C).
            if c.side == side
                && at == design.creases.len()
                && !beyond(mid, &line)
                && beyond(line[SEGMENTS / 2], &own)
            {
                at = k;
            }
        }
        Ok((side, at))
    }

    /// The flat polygon of face `i`.
    pub fn face_polygon(&self, i: usize) -> Vec<DVec2> {
        self.faces[i]
            .vertices
            .iter()
            .map(|&v| self.vertices_2d[v as usize])
            .collect()
    }

    /// Centroid of the turned-over (crossed) parts of the crease pattern's faces
    /// ([`crate::overlap::turned_over_loops`]), weighted by area, and the crease whose strip
    /// holds most of them: where on the sheet the rulings cross, if they do.
    pub fn crossing_location(&self) -> Option<(DVec2, u16)> {
        let (mut a, mut c) = (0.0, DVec2::ZERO);
        let mut per_crease = vec![0.0; self.crease_ids.len().max(1)];
        for i in 0..self.faces.len() {
            let poly = self.face_polygon(i);
            for lobe in crate::overlap::turned_over_loops(&poly) {
                for t in crate::overlap::fan(&lobe) {
                    let ar = t.signed_area();
                    a += -ar;
                    c += -ar * (t.0[0] + t.0[1] + t.0[2]) / 3.0;
                    if let Some(slot) = per_crease.get_mut(self.faces[i].crease as usize) {
                        *slot += -ar;
                    }
                }
            }
        }
        let worst = (0..per_crease.len())
            .max_by(|&x, &y| per_crease[x].total_cmp(&per_crease[y]))
            .unwrap_or(0) as u16;
        (a > 0.0).then(|| (c / a, worst))
    }

    /// Crease-pattern area covered more than once (crossed rulings), mm² (§3.3 cost iii).
    pub fn crossed_area(&self) -> f64 {
        // No flipped fan triangle, no crossed area (module `overlap`): checked in place,
        // before gathering the face polygons for the exact union.
        let p = &self.vertices_2d;
        let flipped = self.faces.iter().any(|f| {
            let v = &f.vertices;
            (1..v.len().saturating_sub(1)).any(|i| {
                crate::overlap::Tri([p[v[0] as usize], p[v[i] as usize], p[v[i + 1] as usize]])
                    .is_flipped()
            })
        });
        if !flipped {
            return 0.0;
        }
        let polys: Vec<Vec<DVec2>> = (0..self.faces.len())
            .map(|i| self.face_polygon(i))
            .collect();
        crate::overlap::crossed_area(polys.iter().map(Vec::as_slice))
    }
}

/// For each ruling (from `from[j]` to `ends[j]`), whether it properly crosses another one.
/// Rulings run from one crease to the region's outer boundary, so if two cross, some two
/// consecutive ones cross too (the ruling between them cannot get out otherwise): the
/// quadratic all-pairs test runs only when a consecutive pair crosses.
fn rulings_crossing(from: &[DVec2], ends: &[crate::region::RulingEnd]) -> Vec<bool> {
    let m = from.len().min(ends.len());
    let mut out = vec![false; m];
    let seg = |j: usize| (from[j], ends[j].p2);
    let inside = |t: f64| t > 1e-9 && t < 1.0 - 1e-9;
    let cross = |i: usize, j: usize| -> bool {
        crate::overlap::segment_params(seg(i), seg(j)).is_some_and(|(t, u)| inside(t) && inside(u))
    };
    if !(1..m).any(|j| cross(j - 1, j)) {
        return out;
    }
    for i in 0..m {
        for j in i + 1..m {
            if cross(i, j) {
                out[i] = true;
                out[j] = true;
            }
        }
    }
    out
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

/// The folded direction of the crease edge along the flat unit direction `a` from a vertex
/// whose two rulings are `left` and `right` (flat, folded): the degree-4 vertex solve, the
/// direction making the flat sector angles with both folded rulings ([`meet_cones`]). At the
/// flat end of the motion (`flat`) every edge stays in the sheet's plane exactly (the cone
/// solve is ill-conditioned there, √ of a rounding error).
fn crease_edge_in_space(
    flat: bool,
    a: DVec2,
    (dl, rl): (DVec2, DVec3),
    (dr, rr): (DVec2, DVec3),
    hint: DVec3,
) -> ConeSolution {
    if flat {
        ConeSolution {
            dir: a.extend(0.0),
            miss: 0.0,
        }
    } else {
        meet_cones(rl, a.dot(dl), rr, a.dot(dr), hint)
    }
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
    let crossing = |from: Point2, hi: f64, lo_inside: bool| -> f64 {
        let (mut a, mut b) = (from.s, hi);
        for _ in 0..60 {
            let m = 0.5 * (a + b);
            let q = crate::crease::integrate_2d_from(f, from, &[m])[0];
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
        crossing(pts[ja - 1], s[ja], false)
    };
    let s_b = if jb == inside.len() {
        l
    } else {
        crossing(pts[jb - 1], s[jb], true)
    };
    Ok((s_a, s_b, None))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// The note that a crease folds as long chords advises a finer sampling only where that
    /// adds rulings: not on a stretch from the crease's end on the sheet's edge that no
    /// ruling reaches (a crease down the left of File → New's design, past the end of the
    /// primary crease's left rulings: 1 596 rulings at 0.1 mm left its 3.7 mm chord), but on
    /// fig12's L1, whose long chord lies between two rulings.
    #[test]
    fn the_chord_note_advises_finer_sampling_only_where_it_adds_rulings() {
        let chords = |d: &Design| -> Option<String> {
            build(d, 0.0)
                .unwrap()
                .diagnostics
                .into_iter()
                .find(|x| x.code == "crease_chords")
                .map(|x| x.message)
        };
        let mut d = Design::default();
        d.creases.push(crate::design::AdditionalCrease {
            id: "L1".into(),
            side: Side::Left,
            control_points: [
                [-5.0, 40.0],
                [3.881233, 54.903174],
                [30.297949, 78.051352],
                [21.055037, 169.238660],
                [21.886307, 159.896550],
                [20.0, 205.0],
            ],
        });
        let end = chords(&d).expect("a chord note");
        assert!(
            end.contains("no ruling reaches it from there to the sheet's edge")
                && !end.contains("sample finer"),
            "{end}"
        );
        let fig12 = crate::test_util::example("fig12-two-creases-one-side");
        let mid = chords(&fig12).expect("fig12's chord note");
        assert!(mid.contains("or sample finer"), "{mid}");
    }

    /// A crease chain 0–1–…–n of edges with the fold angles `angles` (radians).
    fn chain(angles: &[f64]) -> (Vec<Edge>, Vec<DVec2>) {
        let edges = (angles.iter().enumerate())
            .map(|(k, &a)| Edge {
                v: [k as VertexId, k as VertexId + 1],
                kind: EdgeKind::Crease,
                fold_angle: a,
                assignment: Assignment::of(EdgeKind::Crease, a),
                crease: 1,
            })
            .collect();
        let v2 = (0..=angles.len())
            .map(|k| DVec2::new(k as f64, 0.0))
            .collect();
        (edges, v2)
    }

    fn signs(edges: &[Edge]) -> Vec<i8> {
        edges.iter().map(|e| e.fold_angle.signum() as i8).collect()
    }

    /// A flat-folded run takes the sign of the stretch it lies in: here a mountain stretch
    /// of two edges, next to a valley stretch of five (most of the crease), keeps its run
    /// (whose rounding gave −, +) mountain; the crease's majority used to make it valley.
    #[test]
    fn a_flat_folded_run_follows_its_own_stretch() {
        let flat = PI - 1e-9;
        let names = ["P".to_string(), "L1".to_string()];
        let (mut edges, v2) = chain(&[-1.0, -1.2, -1.1, -0.9, -0.8, 1.0, -flat, flat, 1.2]);
        let mut notes = Vec::new();
        settle_flat_folds(&mut edges, &v2, &names, &mut notes);
        assert_eq!(signs(&edges), [-1, -1, -1, -1, -1, 1, 1, 1, 1]);
        assert!(
            edges[6..8]
                .iter()
                .all(|e| e.assignment == Assignment::Mountain)
        );
        assert_eq!(notes.len(), 1, "{notes:?}");
        assert!(notes[0].message.contains("L1"), "{}", notes[0].message);
        // Where the run's two ends disagree (the crease turns from valley to mountain inside
        // the run), the crease's majority decides, as before.
        let (mut edges, v2) = chain(&[-1.0, -1.2, -1.1, flat, -flat, 1.2]);
        settle_flat_folds(&mut edges, &v2, &names, &mut Vec::new());
        assert_eq!(signs(&edges), [-1, -1, -1, -1, -1, 1]);
        // Folded flat all along: +.
        let (mut edges, v2) = chain(&[-flat, flat, -flat]);
        settle_flat_folds(&mut edges, &v2, &names, &mut Vec::new());
        assert_eq!(signs(&edges), [1, 1, 1]);
        // Two runs in stretches of opposite signs each follow their own.
        let (mut edges, v2) = chain(&[-1.0, flat, -1.0, -1.0, 1.0, -flat, 1.0]);
        settle_flat_folds(&mut edges, &v2, &names, &mut Vec::new());
        assert_eq!(signs(&edges), [-1, -1, -1, -1, 1, 1, 1]);
    }

    /// Along a tear the two sides' faces hold copies of the crease's vertices: a run is
    /// walked over flat points, not vertex ids (its two halves, on vertex 2 and on its copy
    /// 9, took opposite signs from their own ends), and the two copies of a folded edge at
    /// its end vote once (they outweighed the run's other end).
    #[test]
    fn a_flat_folded_run_is_one_across_a_tear() {
        let flat = PI - 1e-9;
        let names = ["P".to_string(), "L1".to_string()];
        // 0 —(+)— 1 —(flat)— 2 | 9 —(flat)— 3 —(−)— 4 —(−)— 5 —(−)— 6, with 9 a copy of
        // 2 and 0 —(+)— 8 a copy of the first edge (8 a copy of 1).
        let (mut edges, mut v2) = chain(&[1.0, -flat, flat, -1.0, -1.0, -1.0]);
        v2.extend([v2[1], v2[1], v2[2]]); // 7 (unused), 8 = copy of 1, 9 = copy of 2
        edges[2].v = [9, 3];
        edges.push(Edge {
            v: [0, 8],
            ..edges[0]
        });
        settle_flat_folds(&mut edges, &v2, &names, &mut Vec::new());
        // The run's ends vote + (once) and −: no sign, so the crease's majority (−3 against
        // +2) decides, for both halves.
        assert_eq!(edges[1].fold_angle.signum(), -1.0);
        assert_eq!(edges[2].fold_angle.signum(), -1.0);
    }
}
