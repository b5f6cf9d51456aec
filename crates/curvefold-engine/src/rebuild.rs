//! Rebuilding a design after an edit from what the last builds computed.
//!
//! A build ([`crate::build`]) runs in three parts: the *stage* — the primary crease on the
//! sheet, its rulings and its rigid folding, and the mesh of its vertices and crease edges —
//! then each *side* of the primary crease (its strip, its additional creases and their far
//! sides, outwards), then the join of the two sides with the trims and the edges. The stage
//! depends only on the primary crease, the sheet, the sampling and the fold position T; a
//! side only on the stage and on that side's additional creases (with their indices in the
//! design). An edit of one additional crease (a RESTRICT drag step, an OPTIMIZE trial)
//! therefore leaves the stage and the other side as they were.
//!
//! (With `sampling.refine`, an edit that changes where the primary crease needs extra
//! vertices changes the stage too.)
//!
//! [`Rebuilder::build`] keeps the last few stages and sides it computed and reuses those
//! whose inputs are the same numbers, bit for bit (−0.0 is not 0.0 here: it can reach the
//! output's signs of zero). Parts are deterministic functions of their inputs, so a rebuilt
//! model is identical to a fresh [`crate::build`] of the same design — the tests compare
//! every field.
//!
//! A cost of one crease (RESTRICT, OPTIMIZE; module [`crate::adjust`]) needs only that
//! crease's side: where it is above the bound that decides the move, the move is refused
//! from the side alone, without joining the two sides (`Rebuilder::build_unless`); most
//! of a drag's and an optimisation's steps are refused.

use crate::Side;
use crate::bspline::CONTROL_POINTS;
use crate::design::{Design, PrimaryCrease, Sampling, Sheet};
use crate::model::{
    BuildError, CreaseView, Model, Outcome, Prepared, PrimaryPrep, SideOutput, Stage,
};
use std::sync::{Arc, Mutex};

/// Stages kept: T = 0 and the GUI's T, each with up to three passes of the primary's
/// refinement ([`crate::model::REFINE_GAP`]).
const STAGES: usize = 6;
/// Sides kept: two per stage kept.
const SIDES: usize = 2 * STAGES;

/// Builds designs one after another, reusing the parts of earlier builds that an edit did
/// not change (module docs). Use one per stream of related builds: a drag, an optimisation,
/// an editor session.
#[derive(Debug, Default)]
pub struct Rebuilder {
    prim: Option<(PrimaryKey, Arc<PrimaryPrep>)>,
    cache: Mutex<StageCache>,
    /// Primary creases prepared since the start (the stage and side counts are the cache's).
    primaries: usize,
}

/// How often a [`Rebuilder`] computed a part and how often it reused one.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counts {
    /// Primary creases prepared.
    pub primaries: usize,
    /// Stages computed / reused.
    pub stages: [usize; 2],
    /// Sides computed / reused.
    pub sides: [usize; 2],
}

impl Rebuilder {
    /// A rebuilder with nothing kept yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// The model of `design` at folding-motion position `fold` ∈ [−1, 1]: what
    /// [`crate::build`] returns, made from the kept parts where their inputs are unchanged.
    pub fn build(&mut self, design: &Design, fold: f64) -> Result<Model, BuildError> {
        self.prepared(design, fold)?.build(fold)
    }

    /// [`Rebuilder::build`], unless `early` answers first (see [`Prepared::build_unless`]).
    pub(crate) fn build_unless<R: From<f64>>(
        &mut self,
        design: &Design,
        fold: f64,
        k: usize,
        stop_above: Option<f64>,
        early: impl FnOnce(&CreaseView<'_>) -> Option<R>,
    ) -> Result<Outcome<R>, BuildError> {
        self.prepared(design, fold)?
            .build_unless(fold, k, stop_above, early)
    }

    /// `design` (checked, with the fold position `fold`) prepared with the kept primary
    /// crease where it is the same, and this rebuilder's kept parts.
    fn prepared<'s>(
        &'s mut self,
        design: &'s Design,
        fold: f64,
    ) -> Result<Prepared<'s>, BuildError> {
        design.validate()?;
        crate::model::check_fold(fold)?;
        let key = PrimaryKey::of(design);
        let prim = match &self.prim {
            Some((k, p)) if *k == key => Arc::clone(p),
            _ => {
                // A new primary crease: nothing kept applies any more (the counts go on).
                self.prim = None;
                if let Ok(mut c) = self.cache.lock() {
                    let (stages, sides) = (c.stage_counts, c.side_counts);
                    *c = StageCache {
                        stage_counts: stages,
                        side_counts: sides,
                        ..StageCache::default()
                    };
                }
                let p = Arc::new(PrimaryPrep::new(design)?);
                self.primaries += 1;
                self.prim = Some((key, Arc::clone(&p)));
                p
            }
        };
        Ok(Prepared::with_primary(design, prim, Some(&self.cache)))
    }

    /// Parts computed and reused since the start.
    pub fn counts(&self) -> Counts {
        let (stages, sides) = match self.cache.lock() {
            Ok(c) => (c.stage_counts, c.side_counts),
            Err(_) => ([0; 2], [0; 2]),
        };
        Counts {
            primaries: self.primaries,
            stages,
            sides,
        }
    }
}

/// What the primary crease's preparation depends on: the primary crease, the sheet and
/// the sampling, with their numbers as bits.
#[derive(Debug, PartialEq)]
struct PrimaryKey {
    primary: PrimaryCrease,
    sheet: Sheet,
    sampling: Sampling,
    bits: Vec<u64>,
}

impl PrimaryKey {
    fn of(design: &Design) -> Self {
        let (p, sh, sa) = (&design.primary, &design.sheet, &design.sampling);
        let mut bits = vec![p.start[0], p.start[1], p.direction, p.length];
        for c in &p.control_points {
            bits.extend([c.k, c.k2d, c.tau, c.alpha]);
        }
        bits.extend([sh.width, sh.height, sa.spacing, sa.smoothing]);
        Self {
            primary: p.clone(),
            sheet: *sh,
            sampling: *sa,
            bits: bits.into_iter().map(f64::to_bits).collect(),
        }
    }
}

/// What a stage depends on besides the primary crease's preparation: T and the extra
/// vertices of the primary, as bits.
#[derive(Debug, PartialEq)]
pub(crate) struct StageKey {
    pub(crate) fold: u64,
    pub(crate) extra: Vec<u64>,
}

/// What a side depends on besides its stage: the side's additional creases (their indices
/// in the design, ids and control points as bits), the smoothing (bits), whether it makes
/// its edges, and the trims (bits).
#[derive(Debug, PartialEq)]
pub(crate) struct SideKey {
    pub(crate) side: Side,
    pub(crate) creases: Vec<(usize, String, [[u64; 2]; CONTROL_POINTS])>,
    pub(crate) smoothing: u64,
    pub(crate) with_edges: bool,
    /// The trims' control points: a far side is closed only where they keep it.
    pub(crate) trims: Vec<[[u64; 2]; CONTROL_POINTS]>,
}

impl SideKey {
    /// The key of `side` of `design`'s build.
    pub(crate) fn of(design: &Design, side: Side, with_edges: bool) -> Self {
        Self {
            side,
            creases: (design.creases.iter().enumerate())
                .filter(|(_, c)| c.side == side)
                .map(|(k, c)| {
                    (
                        k,
                        c.id.clone(),
                        c.control_points.map(|p| p.map(f64::to_bits)),
                    )
                })
                .collect(),
            smoothing: design.sampling.smoothing.to_bits(),
            with_edges,
            trims: (design.trims.iter())
                .map(|t| t.control_points.map(|p| p.map(f64::to_bits)))
                .collect(),
        }
    }
}

/// The kept stages and sides, most recently used first.
#[derive(Debug, Default)]
pub(crate) struct StageCache {
    stages: Vec<(StageKey, Arc<Stage>)>,
    sides: Vec<(Arc<Stage>, SideKey, Arc<SideOutput>)>,
    stage_counts: [usize; 2],
    side_counts: [usize; 2],
}

impl StageCache {
    /// The kept stage for `key`, if any.
    pub(crate) fn stage(&mut self, key: &StageKey) -> Option<Arc<Stage>> {
        let i = self.stages.iter().position(|(k, _)| k == key)?;
        let e = self.stages.remove(i);
        let st = Arc::clone(&e.1);
        self.stages.insert(0, e);
        self.stage_counts[1] += 1;
        Some(st)
    }

    /// Keeps a stage just computed.
    pub(crate) fn put_stage(&mut self, key: StageKey, stage: Arc<Stage>) {
        self.stage_counts[0] += 1;
        self.stages.insert(0, (key, stage));
        self.stages.truncate(STAGES);
        // Sides of stages no longer kept cannot be found again.
        let kept = &self.stages;
        self.sides
            .retain(|(st, _, _)| kept.iter().any(|(_, k)| Arc::ptr_eq(k, st)));
    }

    /// The kept side of `stage` for `key`, if any.
    pub(crate) fn side(&mut self, stage: &Arc<Stage>, key: &SideKey) -> Option<Arc<SideOutput>> {
        let i = self
            .sides
            .iter()
            .position(|(st, k, _)| Arc::ptr_eq(st, stage) && k == key)?;
        let e = self.sides.remove(i);
        let out = Arc::clone(&e.2);
        self.sides.insert(0, e);
        Some(out)
    }

    /// Keeps a side (just computed, or found: then it moves to the front).
    pub(crate) fn put_side(&mut self, stage: &Arc<Stage>, key: SideKey, out: Arc<SideOutput>) {
        match self
            .sides
            .iter()
            .position(|(st, k, _)| Arc::ptr_eq(st, stage) && *k == key)
        {
            Some(i) => {
                self.side_counts[1] += 1;
                let e = self.sides.remove(i);
                self.sides.insert(0, e);
            }
            None => {
                self.side_counts[0] += 1;
                self.sides.insert(0, (Arc::clone(stage), key, out));
                self.sides.truncate(SIDES);
            }
        }
    }
}
