//! Additional creases (paper §3.2.2–3.2.3): drawing them in FOLD mode, moving their
//! B-spline control points (optionally under RESTRICT), REMOVE / RESET, OPTIMIZE on a
//! background thread, their costs, and the foldable range of the design (also computed
//! on a background thread).

use crate::state::AppState;
use curvefold_engine::adjust::{self, CostKind, Costs, Method, Report};
use curvefold_engine::bspline::{BSpline, CONTROL_POINTS};
use curvefold_engine::design::AdditionalCrease;
use curvefold_engine::motion::{self, FoldRange};
use curvefold_engine::{DVec2, Design, Model};
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;

/// The 6 control points of an additional crease, mm.
pub type ControlPolygon = [[f64; 2]; CONTROL_POINTS];

/// Each crease's control points as drawn or loaded, by id (what RESET restores).
pub type Originals = BTreeMap<String, ControlPolygon>;

/// Note shown when RESTRICT refuses a move.
/// The start of RESTRICT's note where a move is refused (the reason follows): the point
/// stays where the drag's last allowed step left it.
pub const RESTRICT_REFUSED: &str = "RESTRICT: the point stops here, the move is refused";

/// Default evaluation budget of OPTIMIZE.
pub const DEFAULT_MAX_EVALS: usize = 4000;

/// Tolerance in T of the foldable range (the engine's, as the CLI finds it).
pub use curvefold_engine::motion::RANGE_TOL;

/// Label of a cost in the UI.
pub fn cost_label(k: CostKind) -> &'static str {
    match k {
        CostKind::Torsion => "torsion",
        CostKind::Angle => "angle",
        CostKind::Area => "area",
    }
}

/// A cost's value in UI units (angle in degrees) with its unit.
pub fn cost_ui(k: CostKind, v: f64) -> String {
    // A value that prints as zero is shown as 0, not "-0.000e0" or "-0.000°".
    let zero = |x: f64, below: f64| if x.abs() < below { 0.0 } else { x };
    match k {
        CostKind::Torsion => format!("{:.3e} 1/mm", v + 0.0),
        CostKind::Angle => format!("{:.3}°", zero(v.to_degrees(), 5e-4)),
        CostKind::Area => format!("{:.2} mm²", zero(v, 5e-3)),
    }
}

/// Why RESTRICT refused a step of crease cost `kind` from a design whose cost (with
/// OPTIMIZE's penalties) is `before`, in one line.
pub fn refusal_text(why: &adjust::Refusal, kind: CostKind, before: f64) -> String {
    use adjust::{OPEN_PENALTY, Refusal, THROUGH_PENALTY};
    let penalty = OPEN_PENALTY.min(THROUGH_PENALTY);
    match why {
        // Open or through the sheet before as after (fig10e as drawn): only the cost rose.
        Refusal::CostRises(c) if *c >= penalty && before >= penalty && *c - before < penalty => {
            format!(
                "the {} cost would rise by {} or more (the crease's far side stays open or through the folded sheet, as it is now)",
                cost_label(kind),
                cost_ui(kind, *c - before)
            )
        }
        Refusal::CostRises(c) if *c >= penalty => {
            "the crease's far side would open, or it would pass through the folded sheet".into()
        }
        Refusal::CostRises(c) => format!(
            "the {} cost would rise (to {} or more)",
            cost_label(kind),
            cost_ui(kind, *c)
        ),
        Refusal::NoModel(e) => format!("the moved design does not build ({e})"),
        Refusal::Guard if kind == CostKind::Area => {
            "another crease on its side would cross more, or its far side would open or lose its folded form".into()
        }
        Refusal::Guard => {
            "rulings would cross, or a far side would open or pass through the folded sheet".into()
        }
        Refusal::Range => {
            "the design would no longer fold or unfold as far as where the drag started".into()
        }
    }
}

/// Label of an optimiser in the UI.
pub fn method_label(m: Method) -> &'static str {
    match m {
        Method::Search => "search (paper)",
        Method::Best => "best (paper + pattern)",
    }
}

/// A running OPTIMIZE.
#[derive(Debug)]
pub struct OptimizeJob {
    /// The design it started from.
    pub start: Design,
    /// Crease index being optimised.
    pub crease: usize,
    /// Cost being lowered.
    pub kind: CostKind,
    /// (evaluations, best cost) so far.
    pub progress: Arc<Mutex<(usize, f64)>>,
    /// Set to stop the search (the callback then returns false).
    pub stop: Arc<AtomicBool>,
    handle: Option<JoinHandle<(Design, Report)>>,
}

impl OptimizeJob {
    /// (evaluations, best cost) so far.
    pub fn progress(&self) -> (usize, f64) {
        self.progress
            .lock()
            .map(|p| *p)
            .unwrap_or((0, f64::INFINITY))
    }

    /// Whether the thread has finished.
    pub fn is_finished(&self) -> bool {
        self.handle.as_ref().is_none_or(|h| h.is_finished())
    }
}

/// A foldable-range computation running for `design`.
#[derive(Debug)]
struct RangeJob {
    design: Design,
    handle: JoinHandle<FoldRange>,
}

/// The additional-crease tools' state (a part of [`AppState`]).
#[derive(Debug)]
pub struct CreaseTools {
    /// FOLD mode: a drag on the crease pattern draws a new crease.
    pub fold_mode: bool,
    /// TRIM mode: a drag on the crease pattern draws a trim curve (exclusive with FOLD).
    pub trim_mode: bool,
    /// RESTRICT: control-point moves that would raise the cost are refused.
    pub restrict: bool,
    /// Selected crease (index into `design.creases`).
    pub selected: usize,
    /// Cost used by RESTRICT, OPTIMIZE and the graph.
    pub cost_kind: CostKind,
    /// Optimiser used by OPTIMIZE.
    pub method: Method,
    /// Evaluation budget of OPTIMIZE.
    pub max_evals: usize,
    /// RESTRICT and OPTIMIZE keep the foldable range ([`adjust::Options::keep_range`],
    /// [`adjust::RangeKeeper`]).
    pub keep_range: bool,
    /// The free-hand stroke being drawn (FOLD or TRIM), mm.
    pub stroke: Vec<[f64; 2]>,
    /// Control points of each crease as drawn or loaded (for RESET), by id.
    /// Part of each undo step: undo and redo restore it with the design.
    pub originals: Originals,
    /// A short note about the last crease edit (RESTRICT refusals).
    pub note: Option<String>,
    /// Costs of each crease of the design at T = 0 (None where not built).
    pub costs: Vec<Option<Costs>>,
    costs_for: Option<Design>,
    /// RESTRICT's cost of the design after its last step (the design, crease, cost kind,
    /// cost), which RESTRICT computed anyway: the next drag step's reference.
    restrict_cost: Option<(Design, usize, CostKind, f64)>,
    /// The foldable range a RESTRICT drag keeps (its start's; `None` inside where the start
    /// is not valid at T = 0), and the design after the drag's last step. Dropped when the
    /// drag ends.
    pub(crate) range_keeper: Option<(Design, Option<Arc<adjust::RangeKeeper>>)>,
    /// The running OPTIMIZE.
    pub optimize: Option<OptimizeJob>,
    /// The last foldable range computed, and the design it is for.
    pub range: Option<(Design, FoldRange)>,
    range_job: Option<RangeJob>,
    /// Compute the foldable range in the background (off in tests that do not need it).
    pub range_enabled: bool,
    /// After OPTIMIZE: its result, the foldable range of the design it started from (if it
    /// was known) and its message, to tell how the range changed once the result's range
    /// comes in (a lower cost can cost the unfolding).
    range_note: Option<(Design, Option<FoldRange>, String)>,
}

impl Default for CreaseTools {
    fn default() -> Self {
        Self {
            fold_mode: false,
            trim_mode: false,
            restrict: false,
            selected: 0,
            cost_kind: CostKind::Torsion,
            method: Method::Best,
            max_evals: DEFAULT_MAX_EVALS,
            keep_range: true,
            stroke: Vec::new(),
            originals: BTreeMap::new(),
            note: None,
            costs: Vec::new(),
            costs_for: None,
            restrict_cost: None,
            range_keeper: None,
            optimize: None,
            range: None,
            range_job: None,
            range_enabled: true,
            range_note: None,
        }
    }
}

impl CreaseTools {
    /// Remembers the control points of every crease of `design` not yet known (for RESET).
    pub fn remember(&mut self, design: &Design) {
        for c in &design.creases {
            self.originals
                .entry(c.id.clone())
                .or_insert(c.control_points);
        }
    }

    /// The foldable range of `design` if it has been computed.
    pub fn range_for(&self, design: &Design) -> Option<&FoldRange> {
        self.range
            .as_ref()
            .filter(|(d, _)| d == design)
            .map(|(_, r)| r)
    }

    /// The last foldable range computed (maybe for an earlier design).
    pub fn last_range(&self) -> Option<&FoldRange> {
        self.range.as_ref().map(|(_, r)| r)
    }

    /// Whether the foldable range is being computed.
    pub fn range_running(&self) -> bool {
        self.range_job.is_some()
    }

    /// Whether OPTIMIZE is running.
    pub fn optimizing(&self) -> bool {
        self.optimize.is_some()
    }

    /// Costs of crease `k` at T = 0.
    pub fn costs_of(&self, k: usize) -> Option<&Costs> {
        self.costs.get(k).and_then(Option::as_ref)
    }
}

impl AppState {
    /// Keeps the selected crease valid.
    pub fn fix_crease_selection(&mut self) {
        let n = self.design.creases.len();
        let t = &mut self.crease_ui;
        t.selected = t.selected.min(n.saturating_sub(1));
    }

    /// Whether the per-crease costs are those of the current design.
    pub(crate) fn costs_fresh(&self) -> bool {
        self.crease_ui.costs_for.as_ref() == Some(&self.design)
    }

    /// Recomputes the per-crease costs (at T = 0) if the design changed.
    pub(crate) fn refresh_costs(&mut self) {
        if self.costs_fresh() {
            return;
        }
        let n = self.design.creases.len();
        let of =
            |m: &Model| -> Vec<Option<Costs>> { (0..n).map(|k| adjust::costs(m, k)).collect() };
        let costs = if n == 0 {
            Vec::new()
        } else if self.fold_t == 0.0
            && let Some(m) = &self.model
        {
            of(m)
        } else {
            match self.rebuilder.build(&self.design, 0.0) {
                Ok(m) => of(&m),
                Err(_) => vec![None; n],
            }
        };
        self.crease_ui.costs = costs;
        self.crease_ui.costs_for = Some(self.design.clone());
    }

    /// RESTRICT's current cost of crease `k` (what [`adjust::cost`] returns), from the
    /// model of the last build when it is at T = 0 (else built at T = 0): infinite where the
    /// model does not build, with [`adjust::model_cost`]'s penalties. Kept for the design it
    /// was computed for, and taken from RESTRICT after a step it accepts (it computed the
    /// moved design's cost), so a drag evaluates each design once.
    pub fn current_cost(&mut self, k: usize, kind: CostKind) -> f64 {
        // Even mid-drag: RESTRICT compares against the cost of the design as it is.
        self.refresh();
        if let Some((d, kk, kd, cost)) = &self.crease_ui.restrict_cost
            && (*kk, *kd) == (k, kind)
            && *d == self.design
        {
            return *cost;
        }
        let cost = match &self.model {
            Some(m) if self.fold_t == 0.0 => adjust::model_cost(m, k, kind, f64::INFINITY),
            _ => adjust::cost_with(&mut self.rebuilder, &self.design, k, kind, f64::INFINITY),
        };
        self.crease_ui.restrict_cost = Some((self.design.clone(), k, kind, cost));
        cost
    }

    /// Finishes a FOLD stroke (mm): fits a B-spline and adds it as a new crease (one undo
    /// step) on the side of the primary crease where the stroke lies. Returns the new
    /// crease's id, or None if the stroke could not be fitted.
    pub fn finish_stroke(&mut self, stroke: &[[f64; 2]]) -> Option<String> {
        let pts: Vec<DVec2> = stroke.iter().map(|p| DVec2::new(p[0], p[1])).collect();
        let Some(curve) = BSpline::fit(&pts) else {
            self.crease_ui.note = Some("FOLD: stroke too short to fit a crease".into());
            return None;
        };
        let Some(model) = &self.model else {
            self.last_error =
                Some("FOLD: the primary crease must build before a crease can be added".into());
            return None;
        };
        // A crease runs from the sheet's edge to its edge on one side of the primary crease,
        // crossing no other: a stroke that does not is not added (it would leave the design
        // without a model until undone). It goes among its side's creases where it lies.
        let (side, at) = match model.place_crease(&self.design, &curve) {
            Ok(place) => place,
            Err(e) => {
                self.last_error = Some(format!("FOLD: the stroke was not added: {e}"));
                return None;
            }
        };
        let originals = &self.crease_ui.originals;
        let id = self
            .design
            .fresh_crease_id(side, |id| originals.contains_key(id));
        let control_points = curve.points.map(|p| [p.x, p.y]);
        let crease = AdditionalCrease {
            id: id.clone(),
            side,
            control_points,
        };
        // A crease with which the design no longer builds (one that meets a single ruling,
        // say) is not added either, as for a TRIM stroke: it used to be added and leave the
        // design without a folded form until undone.
        let mut with = self.design.clone();
        with.creases.insert(at, crease.clone());
        if let Err(e) = self.rebuilder.build(&with, self.fold_t) {
            // (The reason can be another crease's, one beyond it whose rulings now come
            // through it: say that the design is what fails.)
            self.last_error = Some(format!(
                "FOLD: the stroke was not added: with it the design has no folded form ({e}); draw it elsewhere"
            ));
            return None;
        }
        self.commit();
        self.design.creases.insert(at, crease);
        self.crease_ui.originals.insert(id.clone(), control_points);
        self.commit();
        self.crease_ui.selected = at;
        self.crease_ui.note = None;
        // An earlier stroke's failure is no longer the news.
        if self
            .last_error
            .as_deref()
            .is_some_and(|e| e.starts_with("FOLD:"))
        {
            self.last_error = None;
        }
        self.refresh();
        if let Some(e) = &self.build_error {
            self.last_error = Some(format!("The new crease {id} does not build: {e}"));
        } else {
            self.last_info = Some(format!(
                "FOLD: crease {id} added on the {} side of the primary crease",
                side.word()
            ));
        }
        Some(id)
    }

    /// Moves control point `cp` of crease `k` to `to` (mm). With RESTRICT on the move goes
    /// through `restrict_move_with` with the current cost cached from the last build (one
    /// model build per drag step, of the moved crease's side only: the state's rebuilder
    /// keeps the rest; at T = 0 the editor's build of the accepted design then reuses both
    /// sides) and is refused when the selected cost would rise.
    /// Returns whether the point moved.
    pub fn move_crease_point(&mut self, k: usize, cp: usize, to: [f64; 2]) -> bool {
        if k >= self.design.creases.len() || cp >= CONTROL_POINTS {
            return false;
        }
        if !(to[0].is_finite() && to[1].is_finite()) {
            return false;
        }
        if !self.crease_ui.restrict {
            self.design.creases[k].control_points[cp] = to;
            self.crease_ui.note = None;
            return true;
        }
        let kind = self.crease_ui.cost_kind;
        let before = self.current_cost(k, kind);
        let keeper = self.crease_ui.keep_range.then(|| self.range_keeper());
        let keep = keeper.as_ref().and_then(|k| k.as_deref());
        match adjust::restrict_step(
            &mut self.rebuilder,
            &self.design,
            before,
            (k, cp, to),
            kind,
            keep,
        ) {
            Ok(Ok((d, cost))) => {
                self.crease_ui.restrict_cost = Some((d.clone(), k, kind, cost));
                if let Some(kp) = keeper {
                    self.crease_ui.range_keeper = Some((d.clone(), kp));
                }
                self.design = d;
                // A step that takes a penalty off (the far side closes, or the faces the move
                // places no longer pass through the folded sheet) is taken even where the
                // cost shown rises with it: said, or RESTRICT seemed to raise its own cost
                // (fig10d-perturbed's R1, whose far side closes: crossed area 6 098 →
                // 8 720 mm² in one step).
                let penalty = adjust::OPEN_PENALTY.min(adjust::THROUGH_PENALTY);
                self.crease_ui.note = (before >= penalty && cost < before - 0.5 * penalty).then(|| {
                    format!(
                        "RESTRICT: moved — the crease's far side now closes, or the faces it places no longer pass through the folded sheet (RESTRICT counts either as a penalty far above any {} cost); the {} cost shown may rise with it",
                        cost_label(kind),
                        cost_label(kind)
                    )
                });
                true
            }
            Ok(Err(why)) => {
                self.crease_ui.note = Some(format!(
                    "{RESTRICT_REFUSED}: {}",
                    refusal_text(&why, kind, before)
                ));
                false
            }
            Err(e) => {
                self.crease_ui.note = Some(format!("RESTRICT: {e}"));
                false
            }
        }
    }

    /// The foldable range the RESTRICT drag under way keeps: its start's, found when its
    /// first step is tried (the design not as the drag's last step left it: a new drag).
    fn range_keeper(&mut self) -> Option<Arc<adjust::RangeKeeper>> {
        if let Some((d, kp)) = &self.crease_ui.range_keeper
            && *d == self.design
        {
            return kp.clone();
        }
        let kp = adjust::RangeKeeper::new(&self.design).map(Arc::new);
        self.crease_ui.range_keeper = Some((self.design.clone(), kp.clone()));
        kp
    }

    /// A control-point drag ended: the next drag keeps its own start's foldable range.
    pub fn end_crease_drag(&mut self) {
        self.crease_ui.range_keeper = None;
    }

    /// REMOVE: deletes the selected crease (one undo step).
    pub fn remove_selected_crease(&mut self) {
        self.crease_ui.note = None;
        let k = self.crease_ui.selected;
        if k < self.design.creases.len() {
            self.commit();
            let id = self.design.creases.remove(k).id;
            self.commit();
            self.fix_crease_selection();
            self.last_info = Some(format!("REMOVE: crease {id} removed (Undo puts it back)"));
        }
    }

    /// RESET: restores the selected crease's control points as drawn or loaded (one undo
    /// step).
    pub fn reset_selected_crease(&mut self) {
        self.crease_ui.note = None;
        let k = self.crease_ui.selected;
        let Some(c) = self.design.creases.get(k) else {
            return;
        };
        if let Some(orig) = self.crease_ui.originals.get(&c.id).copied() {
            let id = c.id.clone();
            self.commit();
            self.design.creases[k].control_points = orig;
            self.commit();
            // The message of the OPTIMIZE (or anything else) before it no longer describes
            // the design shown.
            self.crease_ui.range_note = None;
            self.last_info = Some(format!("RESET: crease {id} is as drawn or loaded again"));
        }
    }

    /// OPTIMIZE: starts `optimize_with` on a background thread on a copy of the design.
    pub fn start_optimize(&mut self) {
        if self.crease_ui.optimize.is_some() {
            return;
        }
        self.crease_ui.note = None;
        let k = self.crease_ui.selected;
        if k >= self.design.creases.len() {
            return;
        }
        self.commit();
        let start = self.design.clone();
        let d = start.clone();
        let kind = self.crease_ui.cost_kind;
        let options = adjust::Options {
            keep_range: self.crease_ui.keep_range,
            ..adjust::Options::new(self.crease_ui.method, self.crease_ui.max_evals)
        };
        let progress = Arc::new(Mutex::new((0usize, f64::INFINITY)));
        let stop = Arc::new(AtomicBool::new(false));
        let (p, s) = (progress.clone(), stop.clone());
        let spawned = std::thread::Builder::new()
            .name("curvefold-optimize".into())
            .spawn(move || {
                adjust::optimize_with(&d, k, kind, options, &mut |evals, best| {
                    if let Ok(mut g) = p.lock() {
                        *g = (evals, best);
                    }
                    !s.load(Ordering::Relaxed)
                })
            });
        match spawned {
            Ok(handle) => {
                self.crease_ui.optimize = Some(OptimizeJob {
                    start,
                    crease: k,
                    kind,
                    progress,
                    stop,
                    handle: Some(handle),
                })
            }
            Err(e) => self.last_error = Some(format!("OPTIMIZE could not start: {e}")),
        }
    }

    /// STOP: asks the running OPTIMIZE to stop (it returns its best design so far).
    pub fn stop_optimize(&mut self) {
        if let Some(j) = &self.crease_ui.optimize {
            j.stop.store(true, Ordering::Relaxed);
        }
    }

    /// Ends the running OPTIMIZE without taking its result (a new document replaces the one
    /// it searches): asks it to stop and lets its thread finish on its own. Returns whether
    /// one was running.
    pub fn cancel_optimize(&mut self) -> bool {
        let Some(job) = self.crease_ui.optimize.take() else {
            return false;
        };
        job.stop.store(true, Ordering::Relaxed);
        true
    }

    /// Takes the result of a finished OPTIMIZE (one undo step), and of a finished
    /// foldable-range computation; starts the latter when the design changed and no edit
    /// is in progress. Returns whether another frame is wanted soon: a background job is
    /// still running, one has just finished (the panels this frame were drawn before its
    /// result came in), or a range computation waits for the edit to end.
    pub fn poll_jobs(&mut self, editing: bool) -> bool {
        let mut finished = false;
        // An edit while OPTIMIZE runs (of anything: the search's result is for the design it
        // started from) stops it at once; the edit stays.
        if (self.crease_ui.optimize.as_ref()).is_some_and(|j| j.start != self.design)
            && self.cancel_optimize()
        {
            self.last_info = Some(
                "OPTIMIZE stopped: the design was edited while it ran (the edit is kept)".into(),
            );
        }
        if self
            .crease_ui
            .optimize
            .as_ref()
            .is_some_and(OptimizeJob::is_finished)
            && let Some(mut job) = self.crease_ui.optimize.take()
            && let Some(h) = job.handle.take()
        {
            finished = true;
            match h.join() {
                Ok((d, report)) => self.apply_optimized(&job, d, &report),
                Err(_) => self.last_error = Some("OPTIMIZE failed (the search panicked)".into()),
            }
        }

        if let Some(j) = &self.crease_ui.range_job
            && j.handle.is_finished()
            && let Some(j) = self.crease_ui.range_job.take()
        {
            finished = true;
            match j.handle.join() {
                Ok(r) => {
                    self.note_range_change(&j.design, &r);
                    self.crease_ui.range = Some((j.design, r));
                }
                Err(_) => self.last_error = Some("The foldable range could not be found".into()),
            }
        }
        let stale = self.crease_ui.range_for(&self.design).is_none();
        let deferred = self.crease_ui.range_enabled && stale && editing;
        if self.crease_ui.range_enabled && stale && !editing && self.crease_ui.range_job.is_none() {
            let design = self.design.clone();
            let d = design.clone();
            if let Ok(handle) = std::thread::Builder::new()
                .name("curvefold-range".into())
                .spawn(move || motion::foldable_range(&d, RANGE_TOL))
            {
                self.crease_ui.range_job = Some(RangeJob { design, handle });
            }
        }
        finished
            || deferred
            || self.crease_ui.optimize.is_some()
            || self.crease_ui.range_job.is_some()
    }

    /// Appends to OPTIMIZE's message how the foldable range changed, when the range of its
    /// result `design` comes in and the message is still shown.
    fn note_range_change(&mut self, design: &Design, after: &FoldRange) {
        let Some((d, before, message)) = self.crease_ui.range_note.take() else {
            return;
        };
        if d != *design || self.last_info.as_deref() != Some(message.as_str()) {
            return;
        }
        let show = |r: &FoldRange| match r.design_invalid() {
            Some(_) => "none".to_string(),
            None => {
                let (lo, hi) = r.rounded(3);
                format!("{lo:.3} .. {hi:.3}")
            }
        };
        let mut text = format!("{message}; foldable T = {}", show(after));
        if let Some(b) = &before {
            text.push_str(&format!(" (was {})", show(b)));
        }
        if after.design_invalid().is_none() && !after.unfolds_to_flat() {
            // A design that folds but not from the flat sheet cannot be made from one.
            text.push_str(if before.as_ref().is_some_and(FoldRange::unfolds_to_flat) {
                ": it no longer unfolds to the flat sheet"
            } else {
                ": it does not unfold to the flat sheet"
            });
        }
        self.last_info = Some(text);
    }

    fn apply_optimized(&mut self, job: &OptimizeJob, d: Design, report: &Report) {
        if self.design != job.start {
            self.last_info =
                Some("OPTIMIZE result discarded: the design changed while it ran".into());
            return;
        }
        let kind = job.kind;
        let before = report.before.as_ref().map(|c| c.get(kind));
        let after = report.after.as_ref().map(|c| c.get(kind));
        self.commit();
        self.design = d;
        self.commit();
        self.crease_ui.selected = job.crease;
        self.fix_crease_selection();
        self.refresh();
        let fmt = |v: Option<f64>| v.map_or("—".to_string(), |v| cost_ui(kind, v));
        let through = match report.passes_through {
            [true, false] => "; it no longer passes through itself",
            [_, true] => "; the folded sheet passes through itself",
            _ => "",
        };
        let open = match report.open {
            [true, false] => "; its far side now closes",
            [_, true] => "; its far side is open (the mesh tears there)",
            _ => "",
        };
        // With the foldable range kept: so, and the moves it took back at the end.
        let kept = match &report.range {
            None => String::new(),
            Some(r) if r.undone > 0 => format!(
                "; foldable range kept ({} move{} of the search taken back for it)",
                r.undone,
                if r.undone == 1 { "" } else { "s" }
            ),
            Some(_) => "; foldable range kept".into(),
        };
        // How it ended: STOP, the evaluation budget, or converged.
        let ended = if job.stop.load(Ordering::Relaxed) {
            " (stopped)"
        } else if report.evaluations >= self.crease_ui.max_evals {
            " (stopped at max evaluations)"
        } else {
            ""
        };
        let message = if report.moves == 0 && before == Some(0.0) {
            // (Nothing a move could lower: "no move lowered 0 mm²" read as a search that
            // failed.)
            format!(
                "OPTIMIZE ({}): the cost is already 0; the design is unchanged{open}{through}",
                cost_label(kind)
            )
        } else if report.moves == 0 {
            let with = if report.range.is_some() {
                " and kept the foldable range"
            } else {
                ""
            };
            format!(
                "OPTIMIZE ({}){ended}: no move lowered {}{with} in {}; the design is unchanged{kept}{open}{through}",
                cost_label(kind),
                fmt(before),
                evaluations(report.evaluations),
            )
        } else {
            format!(
                "OPTIMIZE ({}){ended}: {} to {} in {}, {} move{}{kept}{open}{through}",
                cost_label(kind),
                fmt(before),
                fmt(after),
                evaluations(report.evaluations),
                report.moves,
                if report.moves == 1 { "" } else { "s" }
            )
        };
        if report.moves > 0 {
            let before = self.crease_ui.range_for(&job.start).cloned();
            self.crease_ui.range_note = Some((self.design.clone(), before, message.clone()));
        }
        self.last_info = Some(message);
    }

    /// Blocks until OPTIMIZE finishes and applies its result (for tests and scripts; the
    /// app itself polls with [`AppState::poll_jobs`]). Returns whether a job was run.
    pub fn wait_optimize(&mut self) -> bool {
        if self.crease_ui.optimize.is_none() {
            return false;
        }
        while self
            .crease_ui
            .optimize
            .as_ref()
            .is_some_and(|j| !j.is_finished())
        {
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
        let range = self.crease_ui.range_enabled;
        self.crease_ui.range_enabled = false;
        self.poll_jobs(true);
        self.crease_ui.range_enabled = range;
        true
    }
}

/// "1 evaluation", "n evaluations".
pub fn evaluations(n: usize) -> String {
    if n == 1 {
        "1 evaluation".into()
    } else {
        format!("{n} evaluations")
    }
}
