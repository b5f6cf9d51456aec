//! Resolving crossings (paper §3.2.3, §3.3): the three costs of an additional crease,
//! RESTRICT (a control-point move applied only if the cost does not rise) and OPTIMIZE.

use crate::design::Design;
use crate::model::{AdditionalCreaseData, BuildError, CreaseView, Model, Outcome};
use crate::rebuild::Rebuilder;
use glam::DVec2;
use std::cell::RefCell;
use std::time::Instant;

/// Which cost drives RESTRICT and OPTIMIZE.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CostKind {
    /// eq. 3.13: mean |τ of the primary crease (where the ruling chain to each vertex starts)
    /// − τ of this crease| (over the vertices a trim leaves, as the other two), weighted by
    /// the vertices' shares of the crease ([`crate::region::vertex_weights`]: the paper's
    /// plain mean where they are evenly spaced).
    Torsion,
    /// eq. 3.14: mean |β near − β far| (difference of the ruling angles on its two sides),
    /// weighted as the torsion cost.
    Angle,
    /// §3.3 iii: crossed area of this crease's far strip, mm².
    Area,
}

/// The three costs of one additional crease, and their values along it.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Costs {
    /// eq. 3.13, 1/mm.
    pub torsion: f64,
    /// eq. 3.14, radians.
    pub angle: f64,
    /// Crossed area of the crease's far strip, mm².
    pub area: f64,
    /// Arc length (mm), |Δτ| (1/mm) and |Δβ| (radians) at each crease vertex.
    pub along: Vec<[f64; 3]>,
}

impl Costs {
    /// The value of one cost.
    pub fn get(&self, kind: CostKind) -> f64 {
        match kind {
            CostKind::Torsion => self.torsion,
            CostKind::Angle => self.angle,
            CostKind::Area => self.area,
        }
    }
}

/// The costs of `design.creases[k]` in `model`; `None` where it is not in the model, or
/// where the trims cut all its vertices away (it has no torsion or angle to measure: they
/// read 0, a perfect crease).
pub fn costs(model: &Model, k: usize) -> Option<Costs> {
    let c = model.creases.iter().find(|c| c.index as usize == k + 1)?;
    let (along, weight) = along(c)?;
    let polys = strip_of(model, k);
    Some(Costs {
        torsion: mean_of(&along, &weight, 1),
        angle: mean_of(&along, &weight, 2),
        area: crate::overlap::crossed_area(polys.iter().map(Vec::as_slice)),
        along,
    })
}

/// Arc length (mm), |Δτ| (1/mm) and |Δβ| (radians) at each vertex of crease `c` that a trim
/// has not cut away, and those vertices' weights (their shares of the crease, mm); `None`
/// where the trims cut them all away (no torsion or angle to measure).
fn along(c: &AdditionalCreaseData) -> Option<(Vec<[f64; 3]>, Vec<f64>)> {
    let kept = |i: usize| {
        c.vertex_ids
            .get(i)
            .is_none_or(|&v| v != crate::model::VertexId::MAX)
    };
    let (rows, weight): (Vec<[f64; 3]>, Vec<f64>) = (0..c.tau.len())
        .filter(|&i| kept(i))
        .map(|i| {
            let row = [
                c.s[i],
                (c.tau_primary[i] - c.tau[i]).abs(),
                (c.beta_near[i] - c.beta_far[i]).abs(),
            ];
            // (A vertex without a weight, which a model does not have, does not count.)
            (row, c.weight.get(i).copied().unwrap_or(0.0))
        })
        .unzip();
    (!rows.is_empty()).then_some((rows, weight))
}

/// The mean of column `col` of [`along`]'s rows weighted by `weight` (the vertices' shares
/// of the crease; [`crate::region::weighted_mean`], as [`crate::region::torsion_cost`]).
fn mean_of(along: &[[f64; 3]], weight: &[f64], col: usize) -> f64 {
    crate::region::weighted_mean(along.iter().zip(weight).map(|(a, w)| (a[col], *w)))
}

/// What OPTIMIZE and RESTRICT with the torsion or angle cost must not make worse on the way
/// to a lower cost, on the side of the primary crease its crease lies on (a move of the
/// crease changes its own far strip and those of the creases beyond it): the strips'
/// crossed area, their mirrored strips and far sides left open, as they were at its start.
/// With the area cost, the same of the side's other creases ([`area_guard`]; the crease's
/// own crossed area is the cost). Without it the search
/// traded a valid design for a lower torsion cost with 11 813 mm² of crossings (fig10d's
/// L1), and on fig12 L1's torsion for 1 240 mm² of crossings and a 55 mm tear in L2.
/// The crease's own far strip may not cross more than it did either: on fig12, whose L2
/// crossed over 32 mm², L1's angle cost was lowered by moving those crossings into L1's
/// strip (the side's total fell from 31.99 to 31.92 mm²).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Guard {
    /// The creases of the side, as bits of their indices in [`Model::crease_ids`].
    pub creases: u64,
    /// The crossed area of their far strips allowed, mm².
    pub area: f64,
    /// The crease moved (its index in [`Model::crease_ids`]).
    pub own: u16,
    /// The crossed area of its own far strip allowed, mm².
    pub own_area: f64,
    /// Whether far strips placed as mirror images are allowed.
    pub mirrored: bool,
    /// Whether a far side that is not closed is allowed.
    pub open: bool,
}

impl Guard {
    /// Whether crease index `index` ([`Model::crease_ids`]) is one of the guard's.
    fn holds(&self, index: u16) -> bool {
        index < 64 && self.creases >> index & 1 == 1
    }

    /// Whether a side's figures ([`side_figures`]) break the guard: more crossed area, or a
    /// mirrored strip or open far side where none was allowed.
    fn broken_by(&self, (area, own, mirrored, open): Figures) -> bool {
        area > self.area + 1e-9
            || own > self.own_area + 1e-9
            || (mirrored && !self.mirrored)
            || (open && !self.open)
    }
}

/// A side's figures for its [`Guard`] ([`side_figures`]): the crossed area of its creases'
/// strips, that of the moved crease's own strip (mm²), whether any has mirrored strips,
/// whether any far side is open.
type Figures = (f64, f64, bool, bool);

/// The guard's figures of a side whose creases' strips are `polygons`, the moved crease's
/// own among them `own`.
fn side_figures<'a>(
    g: &Guard,
    polygons: Vec<Vec<DVec2>>,
    own: Vec<Vec<DVec2>>,
    creases: impl IntoIterator<Item = &'a AdditionalCreaseData>,
) -> Figures {
    let area = crate::overlap::crossed_area(polygons.iter().map(Vec::as_slice));
    // (No crossing on the side: none on the strip either. The area cost's guard allows its
    // own strip anything: it is the cost.)
    let own = if area > 0.0 && g.own_area.is_finite() {
        crate::overlap::crossed_area(own.iter().map(Vec::as_slice))
    } else {
        0.0
    };
    let (mut mirrored, mut open) = (false, false);
    for c in creases.into_iter().filter(|c| g.holds(c.index)) {
        mirrored |= !c.far_mirrored.is_empty();
        open |= !c.closed;
    }
    (area, own, mirrored, open)
}

/// The [`Guard`] of crease `k`'s side of `design`, with the figures of its model `start`
/// (everything allowed without one).
fn side_guard(design: &Design, k: usize, start: Option<&Model>) -> Guard {
    let side = design.creases.get(k).map(|c| c.side);
    let creases = (design.creases.iter().enumerate())
        .filter(|(i, c)| Some(c.side) == side && *i < 63)
        .fold(0u64, |m, (i, _)| m | 1 << (i + 1));
    let mut g = Guard {
        creases,
        area: f64::INFINITY,
        own: (k + 1).min(u16::MAX as usize) as u16,
        own_area: f64::INFINITY,
        mirrored: true,
        open: true,
    };
    if let Some(m) = start {
        (g.area, g.own_area, g.mirrored, g.open) = figures_of(&g, m);
    }
    g
}

/// The guard of the area cost of crease `k` of `design`, with the figures of its model
/// `start`: the other creases of its side (those a move of it can change, as their
/// rulings come through it, and those before it), whose far strips may not cross more
/// than at the start, nor gain a mirrored strip or an open far side; `None` where the
/// crease is alone on its side. The crease's own strip is the cost. Without it OPTIMIZE
/// lowered a first crease's crossed area from 2 006 to 115 mm² by moving the crossings
/// into the strip beyond it (3 653 → 7 780 mm²).
fn area_guard(design: &Design, k: usize, start: Option<&Model>) -> Option<Guard> {
    let mut g = side_guard(design, k, None);
    // (The guard holds creases below index 63 only: see `side_guard`.)
    if k + 1 < 64 {
        g.creases &= !(1u64 << (k + 1));
    }
    if g.creases == 0 {
        return None;
    }
    if let Some(m) = start {
        (g.area, _, g.mirrored, g.open) = figures_of(&g, m);
    }
    Some(g)
}

/// The guard of crease `k`'s `kind` cost ([`side_guard`], [`area_guard`]).
fn guard_of(design: &Design, k: usize, kind: CostKind, start: Option<&Model>) -> Option<Guard> {
    match kind {
        CostKind::Area => area_guard(design, k, start),
        _ => Some(side_guard(design, k, start)),
    }
}

/// The guard's figures of `model` ([`side_figures`]).
fn figures_of(g: &Guard, model: &Model) -> Figures {
    let of = |pick: &dyn Fn(u16) -> bool| -> Vec<Vec<DVec2>> {
        (0..model.faces.len())
            .filter(|&i| pick(model.faces[i].crease))
            .map(|i| model.face_polygon(i))
            .collect()
    };
    let polygons = of(&|c| g.holds(c));
    let own = of(&|c| c == g.own);
    side_figures(g, polygons, own, &model.creases)
}

/// Whether RESTRICT's move of crease `k` from `design` to the model `moved` keeps its
/// [`Guard`] ([`guard_of`]): for the torsion and angle costs no more crossed area on the far
/// strips of its side, no mirrored strip or open far side that was not there; for the area
/// cost the same of the side's other creases. Without it a drag lowering L1's torsion cost
/// on fig10d-bottom-cut was taken into 826 mm² of crossings, a 19.5 mm tear and a sheet
/// through itself.
fn keeps_guard(
    rebuilder: &mut Rebuilder,
    design: &Design,
    moved: &Model,
    k: usize,
    kind: CostKind,
) -> bool {
    // (Nothing to guard: no build of the unmoved design.)
    if guard_of(design, k, kind, None).is_none() {
        return true;
    }
    let Ok(now) = rebuilder.build(design, 0.0) else {
        return true;
    };
    guard_of(design, k, kind, Some(&now)).is_none_or(|g| !g.broken_by(figures_of(&g, moved)))
}

/// Added to a cost (with the crossed area) where it breaks its [`Guard`].
pub const GUARD_PENALTY: f64 = 1e4;

/// What OPTIMIZE's objective adds to the chosen cost (RESTRICT and the reported costs use
/// none of it).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Terms {
    /// The guard of the cost ([`guard_of`]).
    guard: Option<Guard>,
    /// The area cost measured as the union of the strip's turned-over fan triangles
    /// ([`crate::overlap::turned_over_area`]): an upper bound of the crossed area with the
    /// same zero set, which falls steadily as rulings uncross where the exact area (of the
    /// bow ties' turned-over lobes) is nearly flat; the pattern search stalled at 27.5 mm²
    /// on the exact area from fig10d-perturbed, and reaches 0 on this one.
    steer: bool,
}

/// The area measure of `terms` over the polygons `strip`.
fn area_of(terms: Terms, strip: &[Vec<DVec2>]) -> f64 {
    let faces = strip.iter().map(Vec::as_slice);
    if terms.steer {
        crate::overlap::turned_over_area(faces)
    } else {
        crate::overlap::crossed_area(faces)
    }
}

/// The penalty of `guard` for a side with the figures `figures` ([`side_figures`], taken
/// only with a guard); 0 without a guard. For the area cost a broken guard is infinite: a
/// penalty of the size of the other costs' can be smaller than the area it would trade
/// (the steering measure of a crossed strip runs to the sheet's area).
fn guard_penalty(
    guard: Option<Guard>,
    kind: CostKind,
    figures: impl FnOnce(&Guard) -> Figures,
) -> f64 {
    let Some(g) = guard else {
        return 0.0;
    };
    let f = figures(&g);
    match (g.broken_by(f), kind) {
        (false, _) => 0.0,
        (true, CostKind::Area) => f64::INFINITY,
        (true, _) => GUARD_PENALTY + f.0,
    }
}

/// Whether the far side of `design.creases[k]` is left open in `model` (not closed exactly:
/// the mesh tears there).
fn far_side_open(model: &Model, k: usize) -> bool {
    (model.creases.iter()).any(|c| c.index as usize == k + 1 && !c.closed)
}

/// The polygons of crease `k`'s far strip in `model`.
fn strip_of(model: &Model, k: usize) -> Vec<Vec<DVec2>> {
    (0..model.faces.len())
        .filter(|&i| model.faces[i].crease as usize == k + 1)
        .map(|i| model.face_polygon(i))
        .collect()
}

/// The chosen cost of a crease seen before the join of the sides, with [`OPEN_PENALTY`]
/// where its far side is not closed (and the penalty of `guard`): what [`assess`] finds as
/// its base cost in the joined model, where that model builds (the join's checks can still
/// reject it).
fn side_cost(view: &CreaseView<'_>, kind: CostKind, terms: Terms) -> f64 {
    let c = view.data;
    // (No vertex left: no cost, as [`assess`] finds in the joined model.)
    let Some((rows, weight)) = along(c) else {
        return f64::INFINITY;
    };
    let cost = match kind {
        CostKind::Torsion => mean_of(&rows, &weight, 1),
        CostKind::Angle => mean_of(&rows, &weight, 2),
        CostKind::Area => area_of(terms, &view.strip_polygons()),
    };
    let guarded = guard_penalty(terms.guard, kind, |g| {
        side_figures(
            g,
            view.side_polygons(|i| g.holds(i)),
            view.strip_polygons(),
            view.side_creases(),
        )
    });
    cost + if c.closed { 0.0 } else { OPEN_PENALTY } + guarded
}

/// The cost of crease `k` of `design` at T = 0 where its side of the build alone shows it
/// above `bound` ([`Rebuilder::build_unless`]: not with trims, nor where the primary crease
/// needs extra vertices), else the model to assess. That early cost is the whole cost, as
/// the joined model has it.
fn above_or_model(
    rebuilder: &mut Rebuilder,
    design: &Design,
    goal: (usize, CostKind, Terms),
    bound: f64,
) -> Result<Outcome<f64>, BuildError> {
    above_or_model_with(rebuilder, design, goal, bound, None)
}

/// [`above_or_model`] for a RESTRICT step or an OPTIMIZE trial, which only need to know
/// whether the cost is above `bound` (both reject such a move whatever its exact cost):
/// with the torsion cost, the crease's side stops as soon as its torsion (which the far
/// side does not change) puts the cost above it, before the far side is solved, and the
/// answer is the torsion cost alone (the penalties would only add to it). A refused step
/// of a torsion drag on fig10d's R1 so skips about half its work.
fn above_or_model_for_step(
    rebuilder: &mut Rebuilder,
    design: &Design,
    goal: (usize, CostKind, Terms),
    bound: f64,
) -> Result<Outcome<f64>, BuildError> {
    let stop = (goal.1 == CostKind::Torsion).then_some(bound);
    above_or_model_with(rebuilder, design, goal, bound, stop)
}

/// [`above_or_model`], the crease's side stopping where its torsion cost is above
/// `stop_above` ([`Rebuilder::build_unless`]).
fn above_or_model_with(
    rebuilder: &mut Rebuilder,
    design: &Design,
    (k, kind, terms): (usize, CostKind, Terms),
    bound: f64,
    stop_above: Option<f64>,
) -> Result<Outcome<f64>, BuildError> {
    rebuilder.build_unless(design, 0.0, k, stop_above, |view| {
        let base = side_cost(view, kind, terms);
        (base > bound).then_some(base)
    })
}

/// Added to a cost while the crease's far side cannot be closed exactly, so that
/// RESTRICT and OPTIMIZE never trade exactness for a lower cost.
pub const OPEN_PENALTY: f64 = 1e4;

/// Added to a cost while a face that a move of the crease places anew (its far strip and the
/// strips beyond it on its side: `collide::piercing_of_move`) and the rest of the folded
/// sheet pass through each other, so that RESTRICT never trades a crossing for a piercing,
/// and OPTIMIZE does not end in one.
pub const THROUGH_PENALTY: f64 = 1e4;

/// The chosen cost of `design.creases[k]`: its cost in the model at T = 0 with the
/// penalties of [`model_cost`]; infinite where the model cannot be built.
pub fn cost(design: &Design, k: usize, kind: CostKind) -> f64 {
    cost_within(design, k, kind, f64::INFINITY)
}

/// [`cost`] for a caller that only asks whether it is at most `bound`: the cost where it is
/// at most `bound`, else some value above `bound` (where the crease's own figures already
/// put it above, they are returned without joining the two sides of the build, its
/// self-intersection test nor its checks: a finite value even where the joined model would
/// not build; see [`model_cost`]).
pub fn cost_within(design: &Design, k: usize, kind: CostKind, bound: f64) -> f64 {
    cost_with(&mut Rebuilder::new(), design, k, kind, bound)
}

/// [`cost_within`] built with `rebuilder` (module [`crate::rebuild`]): a RESTRICT drag
/// rebuilds only the side of the crease it moves.
pub fn cost_with(
    rebuilder: &mut Rebuilder,
    design: &Design,
    k: usize,
    kind: CostKind,
    bound: f64,
) -> f64 {
    match above_or_model(rebuilder, design, (k, kind, Terms::default()), bound) {
        Ok(Outcome::Early(base)) => base,
        Ok(Outcome::Model(m)) => model_cost(&m, k, kind, bound),
        Err(_) => f64::INFINITY,
    }
}

/// The chosen cost of crease `k` in `model` (built at T = 0), [`OPEN_PENALTY`] more where
/// its far side is not closed, [`THROUGH_PENALTY`] more where the faces a move of it places
/// anew and the rest of the folded sheet pass through each other (not tested on a torn mesh,
/// which has no folded form to pass through itself, nor where the cost is already above
/// `bound`: the answer to "at most `bound`?" is then the same, and the test is saved).
/// Infinite where the crease is not in the model.
pub fn model_cost(model: &Model, k: usize, kind: CostKind, bound: f64) -> f64 {
    model_cost_with(model, (k, kind, Terms::default()), bound)
}

/// [`model_cost`] with OPTIMIZE's `terms`.
fn model_cost_with(model: &Model, goal: (usize, CostKind, Terms), bound: f64) -> f64 {
    match assess(model, goal, bound) {
        (base, Some(true)) => base + THROUGH_PENALTY,
        (base, _) => base,
    }
}

/// The cost of crease `k` in `model` without the self-intersection penalty, and whether
/// the faces a move of it places anew and the sheet pass through each other (`None`: not
/// tested, the cost being above `bound`; `Some(false)` on a torn mesh).
fn assess(
    model: &Model,
    (k, kind, terms): (usize, CostKind, Terms),
    bound: f64,
) -> (f64, Option<bool>) {
    let open = far_side_open(model, k);
    let Some(c) = costs(model, k) else {
        return (f64::INFINITY, None);
    };
    let guarded = guard_penalty(terms.guard, kind, |g| figures_of(g, model));
    let measure = match kind {
        CostKind::Area if terms.steer => area_of(terms, &strip_of(model, k)),
        _ => c.get(kind),
    };
    let base = measure + if open { OPEN_PENALTY } else { 0.0 } + guarded;
    if base > bound {
        return (base, None);
    }
    let torn = model.tear_mm > crate::region::WELD;
    (
        base,
        Some(!torn && crate::collide::piercing_of_move(model, (k + 1) as u16).is_some()),
    )
}

/// A trial design's cost for OPTIMIZE, with the self-intersection penalty only if
/// `through`, and whether it passes through itself (tested where the cost is at most
/// `bound`; see [`assess`]).
fn trial_cost(
    rebuilder: &RefCell<Rebuilder>,
    design: &Design,
    goal: (usize, CostKind, Terms),
    bound: f64,
    through: bool,
) -> (f64, Option<bool>) {
    // (Every trial is rejected above its bound whatever its exact cost, as a RESTRICT step.)
    let built = above_or_model_for_step(&mut rebuilder.borrow_mut(), design, goal, bound);
    match built {
        // Above the bound: not tested for self-intersection, as in [`assess`].
        Ok(Outcome::Early(base)) => (base, None),
        Ok(Outcome::Model(m)) => {
            let (base, pierced) = assess(&m, goal, bound);
            let penalty = if through && pierced == Some(true) {
                THROUGH_PENALTY
            } else {
                0.0
            };
            (base + penalty, pierced)
        }
        Err(_) => (f64::INFINITY, None),
    }
}

/// RESTRICT: moves control point `cp` of `design.creases[k]` to `to` (mm) only if the
/// chosen cost does not rise (no margin: repeated moves cannot drift upwards) and the move
/// adds no crossing, mirrored strip or open far side on the crease's side (for the area
/// cost, on the side's other creases: OPTIMIZE's guard, [`guard_of`]). Returns the
/// new design, or the design unchanged and `false`.
pub fn restrict_move(
    design: &Design,
    k: usize,
    cp: usize,
    to: [f64; 2],
    kind: CostKind,
) -> Result<(Design, bool), BuildError> {
    let mut rebuilder = Rebuilder::new();
    let before = cost_with(&mut rebuilder, design, k, kind, f64::INFINITY);
    restrict_move_with(&mut rebuilder, design, before, k, cp, to, kind).map(|(d, ok, _)| (d, ok))
}

/// [`restrict_move`] when the current cost is already known (an interactive drag knows it
/// from the last accepted step): one evaluation per move instead of two.
pub fn restrict_move_from(
    design: &Design,
    before: f64,
    k: usize,
    cp: usize,
    to: [f64; 2],
    kind: CostKind,
) -> Result<(Design, bool), BuildError> {
    restrict_move_with(&mut Rebuilder::new(), design, before, k, cp, to, kind)
        .map(|(d, ok, _)| (d, ok))
}

/// [`restrict_move_from`] built with `rebuilder` (module [`crate::rebuild`]): the stage and
/// the other side of the primary crease are those of the last build, so a drag step costs
/// about one side of a build; keep the same rebuilder for the drag and the editor's builds.
/// Also returns the chosen cost of the design it returns (the moved one's, when it moved):
/// the reference for the drag's next step.
pub fn restrict_move_with(
    rebuilder: &mut Rebuilder,
    design: &Design,
    before: f64,
    k: usize,
    cp: usize,
    to: [f64; 2],
    kind: CostKind,
) -> Result<(Design, bool, f64), BuildError> {
    restrict_move_keeping(rebuilder, design, before, (k, cp, to), kind, None)
}

/// [`restrict_move_with`] that also refuses a move where the moved design does not keep
/// the foldable range `keep` holds (a drag's start's: see [`RangeKeeper`]).
pub fn restrict_move_keeping(
    rebuilder: &mut Rebuilder,
    design: &Design,
    before: f64,
    (k, cp, to): (usize, usize, [f64; 2]),
    kind: CostKind,
    keep: Option<&RangeKeeper>,
) -> Result<(Design, bool, f64), BuildError> {
    Ok(
        match restrict_step(rebuilder, design, before, (k, cp, to), kind, keep)? {
            Ok((moved, after)) => (moved, true, after),
            Err(_) => (design.clone(), false, before),
        },
    )
}

/// Why RESTRICT refused a move ([`restrict_step`]). A cost at or above [`OPEN_PENALTY`] /
/// [`THROUGH_PENALTY`] carries the penalty of an open far side or a folded sheet passing
/// through itself.
#[derive(Clone, Debug, PartialEq)]
pub enum Refusal {
    /// The chosen cost would rise: to this value, or (decided from the moved crease's side
    /// alone, before the join) to at least it.
    CostRises(f64),
    /// The moved design does not build (the build's error).
    NoModel(String),
    /// Rulings would cross, the crease's far side (or a strip beyond it) would open or pass
    /// through the folded sheet (OPTIMIZE's guard: see [`optimize_with`]).
    Guard,
    /// The moved design would not fold or unfold as far as the drag's start.
    Range,
}

/// One RESTRICT step: the moved design and its chosen cost, or why the move is refused
/// (see [`restrict_move_keeping`]). `Err` only for a control point that does not exist.
pub fn restrict_step(
    rebuilder: &mut Rebuilder,
    design: &Design,
    before: f64,
    (k, cp, to): (usize, usize, [f64; 2]),
    kind: CostKind,
    keep: Option<&RangeKeeper>,
) -> Result<Result<(Design, f64), Refusal>, BuildError> {
    if k >= design.creases.len() || cp >= crate::bspline::CONTROL_POINTS {
        return Err(BuildError::Geometry(format!(
            "no control point {cp} on crease {k}"
        )));
    }
    let mut moved = design.clone();
    moved.creases[k].control_points[cp] = to;
    // The moved design's cost, and its model where the cost is not decided before the join
    // (the guard's figures are taken from it: no second build of the moved design).
    let (after, model) =
        match above_or_model_for_step(rebuilder, &moved, (k, kind, Terms::default()), before) {
            Ok(Outcome::Early(base)) => (base, None),
            Ok(Outcome::Model(m)) => (model_cost(&m, k, kind, before), Some(m)),
            Err(e) => return Ok(Err(Refusal::NoModel(e.to_string()))),
        };
    if !(after.is_finite() && after <= before) {
        return Ok(Err(Refusal::CostRises(after)));
    }
    if !model.is_some_and(|m| keeps_guard(rebuilder, design, &m, k, kind)) {
        return Ok(Err(Refusal::Guard));
    }
    if !keep.is_none_or(|r| r.keep.keeps(&moved, moved.creases[k].side)) {
        return Ok(Err(Refusal::Range));
    }
    Ok(Ok((moved, after)))
}

/// The optimiser.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// The paper's search, iterated to convergence: every control point tried in 8
    /// directions at the current step, the best move kept, the step halved when none
    /// improves, down to 0.01 mm.
    Search,
    /// Two searches from the start, the better result kept: [`Method::Search`], and a
    /// pattern search (Hooke–Jeeves) on all 12 coordinates at once (exploratory moves per
    /// coordinate, then a pattern step along the accumulated improvement; step halving)
    /// followed, where it stalls above zero, by compass moves of whole control points that
    /// repeat a move, twice as long each time, while it pays off. The costs have many local
    /// minima where the guard or the foldable range stops a search, and each search ends in
    /// its own: on fig10d (range kept) R1's torsion cost ends at 0.000482 1/mm by the
    /// paper's search and 0.000379 by this, fig10e-trimmed's L1 torsion cost at 0.002144
    /// and 0.001905 1/mm (30 000 evaluations).
    /// The paper's search runs first, so that the result is never worse than its, whatever
    /// the budget (with a small one, Best is the paper's search cut short: fig10d-perturbed's
    /// crossings took 93 evaluations when the pattern search ran first, the paper's search
    /// takes 289); for the crossed area the pattern search is skipped where the paper's
    /// leaves it nothing to better (no crossings, and a design that unfolds to the flat
    /// sheet). Of two ends equally good on the cost, one that unfolds to the flat sheet is
    /// kept, else the paper's.
    Best,
}

/// How OPTIMIZE searches.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Options {
    /// The search.
    pub method: Method,
    /// Most cost evaluations (at least one: the start's; the last round of trials is cut
    /// short to the budget).
    pub max_evals: usize,
    /// Keep the start's foldable range ([`crate::motion::foldable_range`], to
    /// [`RANGE_DECIMALS`] decimals of T): a move is taken only where the moved design is
    /// valid at 7 positions of that range, then at steps of 1/32 of T across it (where the
    /// start is valid at those positions; a position
    /// where a move fails is tried first from then on), and the design returned folds and
    /// unfolds at least as far as the start (its range searched whole; where the search's
    /// end does not, the last design on its way that does). Without it, lowering the
    /// torsion or angle cost of fig10d's creases left designs that no longer unfold to the
    /// flat sheet (rulings crossing at T = −0.0001 to −0.0081) in 6 runs of 8; with it, all
    /// 8 keep T = −1 .. 0.0047, at costs within 0.00019 1/mm or 0.32° of the loose
    /// search's, 4 of them lower (L1's torsion 0.00487 → 0.00348 1/mm by both methods,
    /// where the loose searches end at 0.00357 and 0.00353 unfolding only to T = −0.0081
    /// and −0.0001), at 2–7 times the time.
    pub keep_range: bool,
}

impl Options {
    /// `method` with at most `max_evals` evaluations, keeping the foldable range.
    pub fn new(method: Method, max_evals: usize) -> Self {
        Self {
            method,
            max_evals,
            keep_range: true,
        }
    }
}

/// The decimals of T to which [`Options::keep_range`] keeps the foldable range (with 3, as
/// the GUI shows it, a range ending at T = 0.0107 was "kept" ending at 0.0103).
pub const RANGE_DECIMALS: i32 = 4;

// The tolerance in T of the foldable ranges [`Options::keep_range`] compares: a tenth of
// the last decimal kept, as everywhere a range is reported.
use crate::motion::RANGE_TOL;

/// The foldable range OPTIMIZE kept ([`Options::keep_range`]).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct RangeKept {
    /// The start's range, rounded inwards to [`RANGE_DECIMALS`]: what was kept.
    pub before: [f64; 2],
    /// The returned design's range, rounded the same way.
    pub after: [f64; 2],
    /// Builds at other positions than T = 0 that the moves' checks made (not evaluations).
    pub builds: usize,
    /// Foldable ranges searched whole at the end (each ~150 builds more).
    pub whole_checks: usize,
    /// Moves taken back at the end: the search's end (or a design on its way) did not
    /// keep the range when checked whole.
    pub undone: usize,
}

/// What OPTIMIZE did.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Report {
    /// Cost evaluations (builds of the trial designs; one rejected because the crease's own
    /// figures are above the best cost so far stops before the join of the two sides).
    pub evaluations: usize,
    /// Wall time, ms.
    pub millis: f64,
    /// Costs before.
    pub before: Option<Costs>,
    /// Costs after.
    pub after: Option<Costs>,
    /// Accepted moves on the way from the start to the design returned (0: it is the start).
    pub moves: usize,
    /// Whether the folded sheet passed through itself before, and after.
    pub passes_through: [bool; 2],
    /// Whether the crease's far side was left open (not closed exactly: the mesh tears
    /// there) before, and after.
    pub open: [bool; 2],
    /// The foldable range kept, with [`Options::keep_range`] where the start has one (is
    /// valid at T = 0).
    pub range: Option<RangeKept>,
}

/// OPTIMIZE `design.creases[k]` for `kind` as `options` say.
pub fn optimize(design: &Design, k: usize, kind: CostKind, options: Options) -> (Design, Report) {
    optimize_with(design, k, kind, options, &mut |_, _| true)
}

/// [`optimize`] with a progress callback, called first with (0, ∞) before anything is
/// evaluated (a stop asked for then is honoured before the foldable range is searched), then
/// before every round with (evaluations so
/// far, best cost so far — the chosen cost, without the self-intersection penalty that steers
/// the search on where its first result passed through itself); returning `false` stops the
/// search (the best design so far is returned).
pub fn optimize_with(
    design: &Design,
    k: usize,
    kind: CostKind,
    options: Options,
    progress: &mut dyn FnMut(usize, f64) -> bool,
) -> (Design, Report) {
    let t0 = Instant::now();
    // The callback is shown the best cost so far over all the searches (a second search from
    // the start, the pattern search's, began by showing the start's cost again).
    let mut best_shown = f64::INFINITY;
    let progress = &mut |evals: usize, cost: f64| {
        best_shown = best_shown.min(cost);
        progress(evals, best_shown)
    };
    let Options {
        method,
        max_evals,
        keep_range,
    } = options;
    // The range to keep: none where the start is not valid at T = 0 (nothing folds yet). Its
    // search takes tens of builds: a stop asked for before it is honoured first.
    let go_on = progress(0, f64::INFINITY);
    let range = (keep_range && go_on)
        .then(|| crate::motion::foldable_range(design, RANGE_TOL))
        .filter(|r| r.design_invalid().is_none())
        .map(|r| {
            let (lo, hi) = r.rounded(RANGE_DECIMALS);
            Keep::new(design, lo, hi)
        });
    // One rebuilder for every trial: they all differ from the start in crease k only.
    let rebuilder = RefCell::new(Rebuilder::new());
    let start = rebuilder.borrow_mut().build(design, 0.0).ok();
    let before = start.as_ref().and_then(|m| costs(m, k));
    let through = |m: &Option<Model>| {
        m.as_ref()
            .is_some_and(|m| crate::collide::first_piercing(m).is_some())
    };
    let through_before = through(&start);
    let open = |m: &Option<Model>| m.as_ref().is_some_and(|m| far_side_open(m, k));
    // The torsion and angle costs are lowered without adding crossings or mirrored strips
    // to the crease's side, the area cost (the crease's own crossings) without adding any
    // to the side's other creases.
    let guard = guard_of(design, k, kind, start.as_ref());
    let terms = Terms { guard, steer: true };
    let mut evals = 0usize;
    let mut trail = Vec::new();
    // Best is the paper's search whole (both its passes below), then the pattern search
    // whole with what is left of the budget, the better kept: the result is never worse
    // than the paper's search's, whatever the budget. (With the pattern search inside the
    // first pass, a start that passes through itself left the second pass no budget:
    // fig10d-perturbed's R1 ended at 0.000664 1/mm, passing through itself, against the
    // paper's search's 0.000343 1/mm.) The pattern search is skipped where the paper's
    // leaves it nothing to better: no crossings, and a design that unfolds to the flat
    // sheet.
    // (Best's search alone is the pattern search: see [`search`].)
    let plans: &[Method] = match method {
        Method::Best => &[Method::Search, Method::Best],
        Method::Search => &[Method::Search],
    };
    // (Whether a search's end unfolds only decides which of two ends to keep, or whether a
    // second search may find a better one: a scan in 8 steps, where the range's own takes
    // 128 (a design that unfolds is checked at 16 positions, 9 of them near the flat end;
    // 3.6 ms for fig10d-perturbed's R1 optimised, 8.0 ms in 16 steps).
    let unfolds = |d: &Design| crate::motion::unfolds_to_flat(d, 8);
    // Each search's design, its part of the trail, and (for the area cost, once found) the
    // design with the least exact crossed area on its way and the moves to it.
    type Found = (Design, std::ops::Range<usize>, Option<(Design, usize)>);
    let mut found: Vec<Found> = Vec::new();
    for &plan in plans {
        // (A stop asked for in the first plan ends the search: `progress` answers it again,
        // its best cost unchanged by an infinite one.)
        if !found.is_empty() && (evals >= max_evals || !progress(evals, f64::INFINITY)) {
            break;
        }
        // The area cost: nothing left to better after the paper's search when its end has
        // no crossings and unfolds (the torsion and angle costs are never that low).
        if kind == CostKind::Area
            && let Some((_, way, least)) = found.first_mut()
        {
            let end = least_exact_area(&mut rebuilder.borrow_mut(), k, design, &trail[way.clone()]);
            let done = reported_cost(&mut rebuilder.borrow_mut(), &end.0, k, kind) == 0.0
                && unfolds(&end.0);
            *least = Some(end);
            if done {
                break;
            }
        }
        let from = trail.len();
        let d = two_passes(
            &rebuilder,
            design,
            (k, kind, plan, terms),
            (max_evals, &mut *progress),
            (start.as_ref(), range.as_ref()),
            (&mut evals, &mut trail),
        );
        found.push((d, from..trail.len(), None));
    }
    // The design a search found, settled: the moves on the way to it, for the area cost
    // the least exact area on that search's way, and with the range kept the last design
    // on the way that keeps it whole (or the start).
    // (Each search's way is its own part of the trail: a design both searches reached is
    // followed back along the search that returned it.)
    let settle = |(found, way, least): &Found| -> (Design, usize, Option<RangeKept>) {
        let trail = &trail[way.clone()];
        let mut d = found.clone();
        debug_assert!(d == *design || trail.iter().any(|s| s.design == d));
        // The moves reported are those on the way to the design returned (a search that
        // ends back at its start, or at a design on its way, made others too).
        let mut moves = (trail.iter().rposition(|s| s.design == d)).map_or(0, |i| trail[i].depth);
        if kind == CostKind::Area {
            (d, moves) = match least {
                Some(end) => end.clone(),
                None => least_exact_area(&mut rebuilder.borrow_mut(), k, design, trail),
            };
        }
        // The range checked whole: where the design found does not keep it, the last design
        // on the way to it that does (or the start).
        let kept = range.as_ref().map(|keep| {
            let mut undone = 0;
            let mut after = [keep.lo, keep.hi];
            if d != *design {
                let mut found = None;
                for s in way_to(trail, &d).into_iter().take(MAX_WHOLE_CHECKS) {
                    if let Some(r) = keep.whole(&s.design) {
                        found = Some((s.design.clone(), s.depth, r));
                        break;
                    }
                }
                match found {
                    Some((ok, depth, r)) => {
                        undone = moves.saturating_sub(depth);
                        (d, moves, after) = (ok, depth, r);
                    }
                    None => {
                        undone = moves;
                        (d, moves) = (design.clone(), 0);
                    }
                }
            }
            RangeKept {
                before: [keep.lo, keep.hi],
                after,
                builds: keep.builds.get(),
                whole_checks: keep.whole_checks.get(),
                undone,
            }
        });
        (d, moves, kept)
    };
    let (d, moves, kept) = match &found[..] {
        [one] => settle(one),
        [paper, other] => {
            // Each settled (with the range kept, what is left of it once the range is checked
            // whole), then the lower cost as reported: the chosen cost, with the penalties of
            // an open far side and of a sheet that passes through itself anywhere; of equals
            // (two ends without crossings) one that unfolds to the flat sheet, else the
            // paper's. (From fig10d-perturbed the pattern search removed R1's crossings with
            // a design that unfolds only to T = -0.5006, the paper's search with one that
            // unfolds whole.)
            let score = |d: &Design| reported_cost(&mut rebuilder.borrow_mut(), d, k, kind);
            let (paper, other) = (settle(paper), settle(other));
            let (sp, so) = (score(&paper.0), score(&other.0));
            let ends = [&paper.0, &other.0];
            if second_is_better(sp, so, |i| unfolds(ends[i])) {
                other
            } else {
                paper
            }
        }
        _ => settle(&(design.clone(), 0..0, None)),
    };
    let end = rebuilder.borrow_mut().build(&d, 0.0).ok();
    let after = end.as_ref().and_then(|m| costs(m, k));
    (
        d,
        Report {
            evaluations: evals,
            millis: t0.elapsed().as_secs_f64() * 1e3,
            before,
            after,
            moves,
            passes_through: [through_before, through(&end)],
            open: [open(&start), open(&end)],
            range: kept,
        },
    )
}

/// Whether OPTIMIZE's second search's end (the pattern search's) is kept over the first's
/// (the paper's), of reported costs `first` and `second`: a lower cost, or an equal one where
/// only it unfolds to the flat sheet (`unfolds(0)` of the first end, `unfolds(1)` of the
/// second; asked only of equal costs, the first's first).
fn second_is_better(first: f64, second: f64, mut unfolds: impl FnMut(usize) -> bool) -> bool {
    second < first || (second == first && !unfolds(0) && unfolds(1))
}

/// The designs on the way from OPTIMIZE's start to `d` (one of `trail`'s), `d` first, back
/// to the first move (the start not included; none where `d` is not on the trail). Each
/// move follows the design one move nearer the start that was moved to last before it: a
/// second search from the start (the pattern search's) begins a new way on the trail.
fn way_to<'t>(trail: &'t [Step], d: &Design) -> Vec<&'t Step> {
    let Some(mut i) = trail.iter().rposition(|s| s.design == *d) else {
        return Vec::new();
    };
    let mut way = vec![&trail[i]];
    while let Some(j) = trail[..i]
        .iter()
        .rposition(|s| s.depth + 1 == trail[i].depth)
    {
        way.push(&trail[j]);
        i = j;
    }
    way
}

/// Most designs on OPTIMIZE's way whose foldable range is checked whole at its end (each
/// check is a range search, ~150 builds), from the search's end backwards.
const MAX_WHOLE_CHECKS: usize = 8;

/// The positions T ≠ 0 at which every move is first checked to keep the foldable range
/// [`lo`, `hi`] ([`Options::keep_range`]), the nearest to T = 0 first (where the unfolding
/// of a design lowered to its guard's edge ended, at T = −0.0004 and beyond): `lo` times
/// 1/256, 1/32, 1/4, 3/4 and 1, and `hi` times 1/4 and 1.
fn range_samples(lo: f64, hi: f64) -> Vec<f64> {
    let mut ts: Vec<f64> = [1.0 / 256.0, 1.0 / 32.0, 0.25, 0.75, 1.0]
        .iter()
        .map(|f| f * lo)
        .chain([0.25, 1.0].iter().map(|f| f * hi))
        .filter(|t| *t != 0.0)
        .collect();
    ts.sort_by(|a, b| a.abs().total_cmp(&b.abs()));
    ts.dedup();
    ts
}

/// The steps per unit of T at which a move that passed the samples is checked.
const GRID: usize = 32;

/// The positions at which a move that passed the samples is checked before it is taken:
/// steps of 1 / [`GRID`] from T = 0 outwards, both ways in turn, within [`lo`, `hi`], and
/// its ends. (A quarter of the foldable range's scan, [`crate::motion::foldable_range`]:
/// on fig10d's creases the designs taken at this spacing kept the range when it was
/// searched whole at the end, in 8 runs of 8, at half the time of the full scan's spacing.)
fn range_grid(lo: f64, hi: f64) -> Vec<f64> {
    let mut ts = Vec::new();
    for k in 1..GRID {
        let t = k as f64 / GRID as f64;
        ts.extend([-t, t].into_iter().filter(|t| (lo..=hi).contains(t)));
    }
    ts.extend([lo, hi].into_iter().filter(|t| *t != 0.0));
    ts
}

/// Most positions a [`Keep`] learns (where a move that passed the samples failed).
const MAX_LEARNED: usize = 16;

/// The foldable range of a design that a sequence of moves keeps (a RESTRICT drag, with
/// [`restrict_move_keeping`]), as [`Options::keep_range`] keeps it for OPTIMIZE: a move is
/// taken only where the moved design is valid at 7 positions of the range, then at steps of
/// 1/32 of T across it. Making one finds the range (~20–40 builds) and checks the start at
/// those positions; a move that passes the cost costs 7 builds of one side and up to 32
/// builds more (~2–6 ms on fig10d).
pub struct RangeKeeper {
    keep: Keep,
}

impl RangeKeeper {
    /// The keeper of `design`'s foldable range (rounded inwards to [`RANGE_DECIMALS`]);
    /// `None` where the design is not valid at T = 0 (nothing folds yet: nothing to keep).
    pub fn new(design: &Design) -> Option<Self> {
        let r = crate::motion::foldable_range(design, RANGE_TOL);
        if r.design_invalid().is_some() {
            return None;
        }
        let (lo, hi) = r.rounded(RANGE_DECIMALS);
        Some(Self {
            keep: Keep::new(design, lo, hi),
        })
    }

    /// The range kept, [lo, hi] in T.
    pub fn range(&self) -> [f64; 2] {
        [self.keep.lo, self.keep.hi]
    }
}

impl std::fmt::Debug for RangeKeeper {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RangeKeeper")
            .field("range", &self.range())
            .finish_non_exhaustive()
    }
}

/// OPTIMIZE's check of the foldable range it keeps: a move is taken where the moved design
/// is valid at the samples (each with a rebuilder of its own, which keeps that position's
/// stage and the unmoved side), then at every position of the scan; a position where the
/// scan finds it invalid becomes a sample, so that the next trials failing there are
/// rejected at once.
struct Keep {
    lo: f64,
    hi: f64,
    samples: RefCell<Vec<(f64, Rebuilder)>>,
    /// The positions of the scan ([`range_grid`]) at which the start is valid, each with a
    /// rebuilder of its own (a move rebuilds one side there, as at the samples: a RESTRICT
    /// step that kept the range took 16.5 ms with full builds on the scan, ~3 ms with these).
    grid: RefCell<Vec<(f64, Rebuilder)>>,
    learned: std::cell::Cell<usize>,
    /// Builds made by the checks.
    builds: std::cell::Cell<usize>,
    /// Ranges searched whole.
    whole_checks: std::cell::Cell<usize>,
}

impl Keep {
    /// The check of the range [`lo`, `hi`] of `start`: only at positions where the start
    /// itself is valid (its range, found by the range search's scan, bisections and probes,
    /// can still hold a position where it is not between the scan's steps: fig11b, invalid
    /// at T = −0.075 by 5e-6 mm² of crossed rulings, was inside its range −0.0755 .. 0.6677
    /// before the probes, and every move failed there).
    fn new(start: &Design, lo: f64, hi: f64) -> Self {
        let prep = crate::model::Prepared::new(start).ok();
        let builds = std::cell::Cell::new(0);
        let valid_counted = |t: f64| {
            builds.set(builds.get() + 1);
            (prep.as_ref()).is_some_and(|p| crate::motion::check_prepared(p, t).is_ok())
        };
        let samples = (range_samples(lo, hi).into_iter())
            .filter(|&t| valid_counted(t))
            .map(|t| (t, Rebuilder::new()))
            .collect();
        let grid = (range_grid(lo, hi).into_iter())
            .filter(|&t| valid_counted(t))
            .map(|t| (t, Rebuilder::new()))
            .collect();
        Self {
            lo,
            hi,
            samples: RefCell::new(samples),
            grid: RefCell::new(grid),
            learned: Default::default(),
            builds,
            whole_checks: Default::default(),
        }
    }

    fn count(&self) {
        self.builds.set(self.builds.get() + 1);
    }

    /// Whether a move to `design` keeps the range: valid at every sample, then at every
    /// position of the scan. `design` differs from the start only in creases on side
    /// `side` (at every position the start is valid: so only that side's faces are tested
    /// for passing through the sheet, [`crate::collide::piercing_on_side`]).
    fn keeps(&self, design: &Design, side: crate::crease::Side) -> bool {
        let valid_at = |rb: &mut Rebuilder, t: f64| {
            rb.build(design, t).is_ok_and(|m| {
                crate::motion::validate_with(&m, t, |m| crate::collide::piercing_on_side(m, side))
                    .is_ok()
            })
        };
        let mut samples = self.samples.borrow_mut();
        for (t, rb) in samples.iter_mut() {
            self.count();
            let valid = valid_at(rb, *t);
            if !valid {
                return false;
            }
        }
        for (t, rb) in self.grid.borrow_mut().iter_mut() {
            let t = *t;
            if samples.iter().any(|(s, _)| *s == t) {
                continue;
            }
            self.count();
            if !valid_at(rb, t) {
                if self.learned.get() < MAX_LEARNED {
                    self.learned.set(self.learned.get() + 1);
                    // Tried first from now on.
                    samples.insert(0, (t, Rebuilder::new()));
                }
                return false;
            }
        }
        true
    }

    /// `design`'s foldable range rounded as the kept one, where it holds the kept one.
    fn whole(&self, design: &Design) -> Option<[f64; 2]> {
        let r = crate::motion::foldable_range(design, RANGE_TOL);
        self.whole_checks.set(self.whole_checks.get() + 1);
        let (lo, hi) = r.rounded(RANGE_DECIMALS);
        (r.design_invalid().is_none() && lo <= self.lo && hi >= self.hi).then_some([lo, hi])
    }
}

/// OPTIMIZE's two passes with one plan (`method`; see [`search`]): a search on the costs
/// without the self-intersection test (its penalty walls off paths that pass through
/// piercing designs on the way to ones that do not), then, where the faces the crease's moves place anew and the
/// sheet pass through each other, on from there with it. Returns the design it ends at;
/// counts into `evals` and appends every design it moves to onto `trail`.
fn two_passes(
    rebuilder: &RefCell<Rebuilder>,
    design: &Design,
    (k, kind, method, terms): (usize, CostKind, Method, Terms),
    (max_evals, progress): (usize, &mut dyn FnMut(usize, f64) -> bool),
    (start, range): (Option<&Model>, Option<&Keep>),
    (evals, trail): (&mut usize, &mut Vec<Step>),
) -> Design {
    let from = trail.len();
    let first = search(
        rebuilder,
        (design, 0),
        (k, kind, method, terms),
        (max_evals, &mut *progress),
        (false, range),
        (&mut *evals, &mut *trail),
    );
    // (`first.pierced` is tested wherever the search ends, the start included.)
    if first.pierced != Some(true) {
        return first.design;
    }
    // The best design on this pass's way that does not pierce (or the start), against what
    // the search with the penalty finds on from the end of the way: the lower full cost wins.
    let fallback = trail[from..]
        .iter()
        .filter(|s| s.pierced == Some(false))
        .min_by(|a, b| a.cost.total_cmp(&b.cost))
        .map(|s| (s.design.clone(), s.cost))
        .unwrap_or_else(|| {
            let full = start.map_or(f64::INFINITY, |m| {
                model_cost_with(m, (k, kind, terms), f64::INFINITY)
            });
            (design.clone(), full)
        });
    // (With the budget spent, the fallback: the evaluation count stays within it.)
    if *evals >= max_evals {
        return fallback.0;
    }
    let onwards = search(
        rebuilder,
        (&first.design, first.depth),
        (k, kind, method, terms),
        (max_evals, progress),
        (true, range),
        (evals, trail),
    );
    if onwards.cost <= fallback.1 {
        onwards.design
    } else {
        fallback.0
    }
}

/// The cost of crease `k` of `d` as OPTIMIZE's report has it: the chosen cost ([`costs`]:
/// exact), with [`OPEN_PENALTY`] where its far side is open and [`THROUGH_PENALTY`] where
/// the folded sheet passes through itself anywhere; infinite where `d` does not build.
fn reported_cost(rebuilder: &mut Rebuilder, d: &Design, k: usize, kind: CostKind) -> f64 {
    let Ok(m) = rebuilder.build(d, 0.0) else {
        return f64::INFINITY;
    };
    let open = far_side_open(&m, k);
    let through = crate::collide::first_piercing(&m).is_some();
    costs(&m, k).map_or(f64::INFINITY, |c| c.get(kind))
        + if open { OPEN_PENALTY } else { 0.0 }
        + if through { THROUGH_PENALTY } else { 0.0 }
}

/// The design OPTIMIZE for the area cost returns, and the number of moves that led to it
/// ([`Step::depth`]):
/// of the start and the designs on the search's way (`trail`, in order; where it ended is
/// one of them), the one with the least crossed area as reported ([`costs`]: exact), with
/// [`OPEN_PENALTY`] where its far side is open and [`THROUGH_PENALTY`] where the folded
/// sheet passes through itself anywhere (as the report says); the later one of equals.
///
/// The search steers by an upper bound of the crossed area ([`Terms::steer`]) that can fall
/// while the exact area rises: on fig10d-perturbed, the pattern search cut short at 40
/// evaluations ended at 1 843 mm² with a design of 19 mm² on its way. (One more build per
/// move, not counted as an evaluation.)
fn least_exact_area(
    rebuilder: &mut Rebuilder,
    k: usize,
    start: &Design,
    trail: &[Step],
) -> (Design, usize) {
    let mut score = |d: &Design| reported_cost(rebuilder, d, k, CostKind::Area);
    let ways = std::iter::once(start).chain(trail.iter().map(|s| &s.design));
    let (mut best, mut at) = (f64::INFINITY, 0);
    for (i, d) in ways.enumerate() {
        let c = score(d);
        if c <= best {
            (best, at) = (c, i);
        }
    }
    match at {
        0 => (start.clone(), 0),
        i => (trail[i - 1].design.clone(), trail[i - 1].depth),
    }
}

/// The first step of the paper's search ([`Method::Search`]), mm: each control point tried
/// this far in 8 directions.
const COMPASS_STEP: f64 = 4.0;

/// A design on OPTIMIZE's way: its cost (in the search's terms) and whether it passes
/// through itself (`None`: not tested).
#[derive(Clone)]
struct Step {
    design: Design,
    cost: f64,
    pierced: Option<bool>,
    /// Moves from OPTIMIZE's start to it.
    depth: usize,
}

/// One search of [`optimize_with`] from `design`, with the self-intersection penalty or
/// without (`through`): the design it ends at. `design` is `depth` moves from OPTIMIZE's
/// start. Counts into `evals`, and appends every design it moves to onto `trail`.
fn search(
    rebuilder: &RefCell<Rebuilder>,
    (design, depth): (&Design, usize),
    (k, kind, method, terms): (usize, CostKind, Method, Terms),
    (max_evals, progress): (usize, &mut dyn FnMut(usize, f64) -> bool),
    (through, range): (bool, Option<&Keep>),
    (evals, trail): (&mut usize, &mut Vec<Step>),
) -> Step {
    // Whether a move to `d` keeps the foldable range (at its samples).
    let keeps = |d: &Design| range.is_none_or(|r| r.keeps(d, d.creases[k].side));
    // A trial's cost, exact where it is at most `bound` (the best so far: above it, it is
    // rejected whatever its exact value).
    let eval = |d: &Design, evals: &mut usize, bound: f64| {
        *evals += 1;
        trial_cost(rebuilder, d, (k, kind, terms), bound, through)
    };
    let (cost, pierced) = eval(design, evals, f64::INFINITY);
    let mut at = Step {
        design: design.clone(),
        cost,
        pierced,
        depth,
    };
    let dirs: Vec<DVec2> = (0..8)
        .map(|i| DVec2::from_angle(i as f64 * std::f64::consts::FRAC_PI_4))
        .collect();
    let accept = |at: &mut Step, mut next: Step, trail: &mut Vec<Step>| {
        next.depth = at.depth + 1;
        trail.push(next.clone());
        *at = next;
    };
    // Moves to `t` if it costs less than `at`; whether it did.
    let try_move = |at: &mut Step, t: Design, evals: &mut usize, trail: &mut Vec<Step>| {
        let (cost, pierced) = eval(&t, evals, at.cost);
        let better = cost < at.cost && keeps(&t);
        if better {
            let next = Step {
                design: t,
                cost,
                pierced,
                depth: 0,
            };
            accept(at, next, trail);
        }
        better
    };
    // What the progress callback is shown: the cost without the self-intersection penalty
    // (the penalty steers the search; the user chose the cost).
    let shown = |at: &Step| {
        if through && at.pierced == Some(true) {
            at.cost - THROUGH_PENALTY
        } else {
            at.cost
        }
    };
    // The helper thread's rebuilder, kept from one round of the compass moves to the next.
    let mut helper_rebuilder: Option<Rebuilder> = None;
    // The paper's search, iterated: every control point in 8 directions, the best move kept.
    let mut compass = |at: &mut Step,
                       mut step: f64,
                       accelerate: bool,
                       evals: &mut usize,
                       trail: &mut Vec<Step>,
                       progress: &mut dyn FnMut(usize, f64) -> bool| {
        let helper_rebuilder = &mut helper_rebuilder;
        while step >= 0.01 && *evals < max_evals && at.cost > 0.0 && progress(*evals, shown(at)) {
            let mut trials = Vec::with_capacity(crate::bspline::CONTROL_POINTS * dirs.len());
            for cp in 0..crate::bspline::CONTROL_POINTS {
                for dir in &dirs {
                    let mut t = at.design.clone();
                    let p = t.creases[k].control_points[cp];
                    t.creases[k].control_points[cp] = [p[0] + step * dir.x, p[1] + step * dir.y];
                    trials.push(t);
                }
            }
            // No more trials than the budget has left (the last round is cut short).
            trials.truncate(max_evals - *evals);
            // The round's trials are independent (each against the round's start): half on
            // the helper thread with a rebuilder of its own (module `par`), and the best
            // taken in the order of the trials, as one after the other would.
            *evals += trials.len();
            let bound = at.cost;
            let costs = {
                let second = trials.split_off(trials.len() / 2);
                let theirs = helper_rebuilder.take().unwrap_or_default();
                let (mine, (theirs_costs, second, theirs)) = crate::par::join(
                    || {
                        (trials.iter())
                            .map(|t| trial_cost(rebuilder, t, (k, kind, terms), bound, through))
                            .collect::<Vec<_>>()
                    },
                    move || {
                        let rb = RefCell::new(theirs);
                        let costs: Vec<_> = (second.iter())
                            .map(|t| trial_cost(&rb, t, (k, kind, terms), bound, through))
                            .collect();
                        (costs, second, rb.into_inner())
                    },
                );
                *helper_rebuilder = Some(theirs);
                trials.extend(second);
                mine.into_iter().chain(theirs_costs).collect::<Vec<_>>()
            };
            // The best of the trials that lower the cost (the first of equals, in the
            // trials' order) whose move keeps the foldable range.
            let mut better: Vec<(usize, Design, f64, Option<bool>)> = (trials.into_iter())
                .zip(costs)
                .enumerate()
                .filter(|(_, (_, (c, _)))| *c < at.cost)
                .map(|(i, (t, (c, pierced)))| (i, t, c, pierced))
                .collect();
            better.sort_by(|a, b| a.2.total_cmp(&b.2).then(a.0.cmp(&b.0)));
            let cand = (better.into_iter()).find(|(_, t, _, _)| keeps(t)).map(
                |(i, design, cost, pierced)| {
                    let step = Step {
                        design,
                        cost,
                        pierced,
                        depth: 0,
                    };
                    (i, step)
                },
            );
            let Some((i, next)) = cand else {
                step *= 0.5;
                continue;
            };
            accept(at, next, trail);
            if accelerate {
                // The same move again, twice as long each time, while it pays off (one
                // evaluation each, against a round of 48); where it did, the next round
                // tries twice the step.
                let (cp, dir) = (i / dirs.len(), dirs[i % dirs.len()]);
                let (mut len, mut grew) = (2.0 * step, false);
                while *evals < max_evals {
                    let mut t = at.design.clone();
                    let p = t.creases[k].control_points[cp];
                    t.creases[k].control_points[cp] = [p[0] + len * dir.x, p[1] + len * dir.y];
                    if !try_move(at, t, evals, trail) {
                        break;
                    }
                    (len, grew) = (2.0 * len, true);
                }
                if grew {
                    step = (2.0 * step).min(COMPASS_STEP);
                }
            }
        }
    };
    if k < design.creases.len() {
        match method {
            Method::Search => compass(&mut at, COMPASS_STEP, false, evals, trail, progress),
            Method::Best => {
                let get = |d: &Design, i: usize| d.creases[k].control_points[i / 2][i % 2];
                let set = |d: &mut Design, i: usize, v: f64| {
                    d.creases[k].control_points[i / 2][i % 2] = v
                };
                let n = 2 * crate::bspline::CONTROL_POINTS;
                // Pattern search (Hooke–Jeeves): exploratory moves per coordinate, then a
                // pattern step along the accumulated improvement.
                let pattern =
                    |at: &mut Step,
                     evals: &mut usize,
                     trail: &mut Vec<Step>,
                     progress: &mut dyn FnMut(usize, f64) -> bool| {
                        let mut step = COMPASS_STEP;
                        while step >= 0.01
                            && *evals < max_evals
                            && at.cost > 0.0
                            && progress(*evals, shown(at))
                        {
                            let base = at.design.clone();
                            let mut improved = false;
                            for i in 0..n {
                                for sgn in [1.0, -1.0] {
                                    if *evals >= max_evals {
                                        break;
                                    }
                                    let mut t = at.design.clone();
                                    set(&mut t, i, get(&at.design, i) + sgn * step);
                                    if try_move(at, t, evals, trail) {
                                        improved = true;
                                        break;
                                    }
                                }
                            }
                            if improved && *evals < max_evals {
                                // Pattern move: continue in the direction that just paid off.
                                let mut t = at.design.clone();
                                for i in 0..n {
                                    set(&mut t, i, 2.0 * get(&at.design, i) - get(&base, i));
                                }
                                try_move(at, t, evals, trail);
                            } else {
                                step *= 0.5;
                            }
                        }
                    };
                // The pattern search followed by compass moves of whole control points
                // (diagonals included, each move repeated while it pays off), which often
                // still find a way down where the coordinate moves stall. The costs have
                // many local minima where the guard or the foldable range stops a search,
                // and each search ends in its own (fig10d R1's angle cost: 0.93° by the
                // paper's search, 1.39° by the pattern search; L1's torsion cost the other
                // way round): `optimize_with` runs the
                // paper's search whole first and this after it, the better kept.
                pattern(&mut at, evals, trail, progress);
                compass(&mut at, 0.5 * COMPASS_STEP, true, evals, trail, progress);
            }
        }
    }
    at
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    use crate::test_util::example;

    const KINDS: [CostKind; 3] = [CostKind::Torsion, CostKind::Angle, CostKind::Area];

    /// Best's choice of end: the lower cost; of equal ones, the second only where it alone
    /// unfolds, which is asked only of equal costs.
    #[test]
    fn the_second_end_is_kept_where_lower_or_where_only_it_unfolds() {
        let never = |_: usize| -> bool { panic!("asked of unequal costs") };
        assert!(second_is_better(2.0, 1.0, never));
        assert!(!second_is_better(1.0, 2.0, never));
        let unfolds = |first: bool, second: bool| move |i: usize| [first, second][i];
        assert!(second_is_better(0.0, 0.0, unfolds(false, true)));
        assert!(!second_is_better(0.0, 0.0, unfolds(true, true)));
        assert!(!second_is_better(0.0, 0.0, unfolds(true, false)));
        assert!(!second_is_better(0.0, 0.0, unfolds(false, false)));
    }

    /// Crease `k`'s cost seen before the join, where the rebuilder lets it be seen there.
    fn early_cost(
        rb: &mut Rebuilder,
        d: &Design,
        k: usize,
        kind: CostKind,
        terms: Terms,
    ) -> Option<f64> {
        match rb.build_unless(d, 0.0, k, None, |v| Some(side_cost(v, kind, terms))) {
            Ok(Outcome::Early(c)) => Some(c),
            _ => None,
        }
    }

    /// The cost before the join equals, bit for bit, the base cost that [`assess`] finds
    /// in the joined model (where it builds), and `cost_with` decides every bound as the
    /// model does.
    fn check(d: &Design, rb: &mut Rebuilder) -> Result<usize, TestCaseError> {
        let model = crate::build(d, 0.0);
        let mut seen = 0;
        for k in 0..d.creases.len() {
            for kind in KINDS {
                let full = match &model {
                    Ok(m) => assess(m, (k, kind, Terms::default()), f64::INFINITY).0,
                    Err(_) => f64::INFINITY,
                };
                // OPTIMIZE's terms (a strict guard: no crossings, no mirrored strips; the
                // steering area measure) are decided alike.
                let side = d.creases[k].side;
                let strict = Terms {
                    guard: Some(Guard {
                        creases: (d.creases.iter().enumerate())
                            .filter(|(_, c)| c.side == side)
                            .fold(0, |m, (i, _)| m | 1 << (i + 1)),
                        area: 0.0,
                        own: (k + 1) as u16,
                        own_area: 0.0,
                        mirrored: false,
                        open: false,
                    }),
                    steer: true,
                };
                if let (Ok(m), Some(early)) = (&model, early_cost(rb, d, k, kind, strict)) {
                    let full = assess(m, (k, kind, strict), f64::INFINITY).0;
                    prop_assert_eq!(early.to_bits(), full.to_bits(), "guarded {} {:?}", k, kind);
                }
                if let Some(early) = early_cost(rb, d, k, kind, Terms::default()) {
                    if model.is_ok() {
                        prop_assert_eq!(early.to_bits(), full.to_bits(), "crease {} {:?}", k, kind);
                    } else {
                        // The join would reject the model; the early figure is still a cost.
                        prop_assert!(early >= 0.0, "crease {} {:?}: {}", k, kind, early);
                    }
                    seen += 1;
                }
                let exact = match &model {
                    Ok(m) => model_cost(m, k, kind, f64::INFINITY),
                    Err(_) => f64::INFINITY,
                };
                for bound in [f64::INFINITY, full, full * (1.0 - 1e-12) - 1e-300, 0.0] {
                    let got = cost_with(rb, d, k, kind, bound);
                    if exact <= bound {
                        prop_assert_eq!(got.to_bits(), exact.to_bits(), "bound {}", bound);
                    } else {
                        prop_assert!(
                            got > bound,
                            "{:?} at bound {}: {} (exact {})",
                            kind,
                            bound,
                            got,
                            exact
                        );
                    }
                }
            }
        }
        Ok(seen)
    }

    #[test]
    fn a_cost_before_the_join_is_the_models_cost_on_every_example() {
        for name in [
            "fig10d",
            "fig10e",
            "fig10d-perturbed",
            "fig12-two-creases-one-side",
        ] {
            let d = example(name);
            let seen = check(&d, &mut Rebuilder::new()).unwrap();
            // The examples need no refinement at T = 0 and have no trims: every crease's
            // every cost is seen before the join.
            assert_eq!(seen, 3 * d.creases.len(), "{name}");
        }
        // With a trim the faces are cut after the join: never decided before it.
        let d = example("fig10d-trimmed");
        assert_eq!(check(&d, &mut Rebuilder::new()).unwrap(), 0);
        // With refinement the model is that of a later pass than the sides first built (each
        // of these asks for extra primary vertices at T = 0).
        for name in [
            "fig10d",
            "fig10e",
            "fig10d-perturbed",
            "fig12-two-creases-one-side",
        ] {
            let mut d = example(name);
            d.sampling.refine = true;
            check(&d, &mut Rebuilder::new()).unwrap();
        }
    }

    /// Where the join rejects the model (a crease ending on a primary ruling's end on the
    /// sheet's edge places a face beyond the sheet's reach), a bound below the crease's own
    /// figures is still answered from its side: above the bound, as the contract says.
    #[test]
    fn a_cost_above_the_bound_is_answered_even_where_the_join_fails() {
        let good = example("fig10d");
        let to = [-1e-10, 70.318_550_668_701_58];
        let mut d = good.clone();
        d.creases[0].control_points[5] = to;
        assert!(crate::build(&d, 0.0).is_err());
        assert_eq!(
            cost_within(&d, 0, CostKind::Torsion, f64::INFINITY),
            f64::INFINITY
        );
        let c = cost_within(&d, 0, CostKind::Torsion, 1.0);
        assert!(c > 1.0 && c.is_finite(), "{c}");
        // RESTRICT never moves into it, whichever way the cost is decided.
        for kind in KINDS {
            assert!(!restrict_move(&good, 0, 5, to, kind).unwrap().1, "{kind:?}");
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 16, ..ProptestConfig::default() })]

        /// Random walks of control-point moves (crossings come and go, far sides open).
        #[test]
        fn a_cost_before_the_join_is_the_models_cost_after_random_moves(
            name in prop::sample::select(vec!["fig10d", "fig10e", "fig12-two-creases-one-side"]),
            refine in prop::bool::weighted(0.25),
            moves in prop::collection::vec((0usize..6, 0usize..6, -8.0..8.0f64, -8.0..8.0f64), 1..4),
        ) {
            let mut d = example(name);
            d.sampling.refine = refine;
            let mut rb = Rebuilder::new();
            for (k, cp, dx, dy) in moves {
                let k = k % d.creases.len();
                let p = &mut d.creases[k].control_points[cp];
                p[0] += dx;
                p[1] += dy;
                check(&d, &mut rb)?;
            }
        }
    }
}
