//! The application state: the design document, its history, the built model and the view
//! settings. No drawing happens here, so the state can be driven and inspected in tests.

use crate::creases::{CreaseTools, Originals};
use curvefold_engine::{ControlMode, Design, Metrics, Model, Param};
use std::path::PathBuf;

/// The design the app opens with when no file is given: the paper's Fig. 10(d).
pub const DEFAULT_DESIGN_JSON: &str = include_str!("../../../examples/fig10d.json");

/// Parses [`DEFAULT_DESIGN_JSON`]; falls back to the engine's default design if the
/// embedded file is ever unreadable.
pub fn default_design() -> Design {
    curvefold_formats::design_json::from_str("fig10d.json", DEFAULT_DESIGN_JSON).unwrap_or_default()
}

/// τ of control point 0 after [`AppState::test_edit`], 1/mm.
pub const TEST_EDIT_TAU: f64 = 0.0042;

/// Most undo steps kept.
pub const MAX_UNDO: usize = 500;

/// Orbit camera and display options of the views.
#[derive(Clone, Debug, PartialEq)]
pub struct ViewSettings {
    /// Rotation about the world z axis (the sheet's normal), radians.
    pub yaw: f32,
    /// Rotation about the camera's x axis, radians (0 = looking at the sheet from above).
    pub pitch: f32,
    /// Screen points per mm in the 3D view.
    pub zoom: f32,
    /// World point at the centre of the 3D view, mm.
    pub target: [f64; 3],
    /// Screen-space pan of the 3D view, points.
    pub pan: [f32; 2],
    /// Refit the 3D view on the next frame.
    pub fit_pending: bool,
    /// Draw the rulings (both views).
    pub show_rulings: bool,
    /// Size of the 3D canvas the zoom and pan were last set for, points: when the canvas
    /// is resized, both are scaled with it, so the model keeps its place in the view.
    pub canvas_size: Option<[f32; 2]>,
    /// Zoom of the crease-pattern view relative to the sheet fitted to it (1: the whole
    /// sheet fits, the default; see [`crate::view2d::SheetTransform::view`]).
    pub pattern_zoom: f64,
    /// The sheet point at the crease-pattern view's centre, relative to the sheet's centre
    /// (mm, y down): the view's pan.
    pub pattern_pan: [f64; 2],
}

impl Default for ViewSettings {
    fn default() -> Self {
        let (yaw, pitch) = ViewPreset::Iso.angles();
        Self {
            yaw,
            pitch,
            zoom: 1.0,
            target: [0.0; 3],
            pan: [0.0; 2],
            fit_pending: true,
            show_rulings: true,
            canvas_size: None,
            pattern_zoom: 1.0,
            pattern_pan: [0.0; 2],
        }
    }
}

/// Named camera orientations of the 3D view.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ViewPreset {
    /// Looking at the sheet from above, laid out as in the crease pattern.
    Top,
    /// Looking along the sheet from its bottom edge.
    Front,
    /// An isometric-like oblique view.
    Iso,
}

impl ViewPreset {
    /// (yaw, pitch) of the preset, radians.
    pub fn angles(self) -> (f32, f32) {
        match self {
            ViewPreset::Top => (0.0, 0.0),
            ViewPreset::Front => (0.0, std::f32::consts::FRAC_PI_2),
            ViewPreset::Iso => (-2.4, 1.0),
        }
    }
}

/// A CONTROL MODE switch waiting for the user's answer ([`AppState::mode_confirm`]).
#[derive(Clone, Debug, PartialEq)]
pub struct ModeConfirm {
    /// The mode asked for.
    pub mode: ControlMode,
    /// The mode the design keeps if the user says no.
    pub from: ControlMode,
    /// Why the design would not be a valid folded form.
    pub why: String,
    /// How the crease would change (as the switch's message says it).
    pub info: String,
}

/// What the unsaved-changes prompt is asking about.
#[derive(Clone, Debug, PartialEq)]
pub enum PendingAction {
    /// Start a new design.
    New,
    /// Open a design file (a dialog is shown after the prompt).
    Open,
    /// Open this file (given on the command line, recovered or dropped).
    OpenPath(PathBuf),
    /// Open this design with the additional creases of this `bspline.txt` (dropped
    /// together).
    OpenWithCreases(PathBuf, PathBuf),
    /// Quit the app.
    Quit,
}

/// What the banner says when an edit would leave the design invalid ([`AppState::refresh`]).
pub const NOT_APPLIED: &str = "Not applied";

/// Everything the app knows, apart from widgets' own state.
#[derive(Debug)]
pub struct AppState {
    /// The design being edited.
    pub design: Design,
    /// The design as of the last undo step (edits in progress differ from it), with the
    /// creases' originals then.
    committed: Design,
    committed_originals: Originals,
    /// The design as last saved or opened (for the dirty flag); None when the design
    /// was never saved (recovered work).
    saved: Option<Design>,
    /// Earlier designs (with the creases' originals then), oldest first.
    pub undo_stack: Vec<(Design, Originals)>,
    /// Undone designs (with their originals), most recently undone last.
    pub redo_stack: Vec<(Design, Originals)>,
    /// The file the design was opened from or saved to.
    pub path: Option<PathBuf>,
    /// The file or folder the design was read from, also when Save does not write back to
    /// it (a FOLD export, the original system's files): names Save As's suggestion.
    pub source: Option<PathBuf>,
    /// The design differs from the saved one.
    pub dirty: bool,
    /// Folding-motion position T ∈ [−1, 1].
    pub fold_t: f64,
    /// Play the folding motion.
    pub playing: bool,
    /// Direction of the animation (+1 or −1).
    pub play_dir: f64,
    /// Selected control point.
    pub selected_cp: usize,
    /// Parameter edited by the PARAMETER VALUE slider.
    pub selected_param: Param,
    /// Camera and display options.
    pub view: ViewSettings,
    /// Options of the SVG and DXF exports (the File ▸ Export menu).
    pub export: crate::files::ExportOptions,
    /// The last error, shown in a banner until dismissed.
    pub last_error: Option<String>,
    /// The last informational message (saved, exported …).
    pub last_info: Option<String>,
    /// The model of `design` at `fold_t` (None if it could not be built).
    pub model: Option<Model>,
    /// Why the model could not be built.
    pub build_error: Option<String>,
    /// Metrics of `model`.
    pub metrics: Option<Metrics>,
    /// How many times the model has been rebuilt (for tests).
    pub rebuild_count: u64,
    built_for: Option<(Design, f64)>,
    /// The last design that passed [`Design::validate`]: an edit that leaves the design
    /// invalid (a derived k beyond ±1000 1/mm where α was set to 90°, a derived α where
    /// k2D > k, …) is taken back to it by [`AppState::refresh`]. Such a design used to be
    /// kept, saved and autosaved, and neither the GUI nor the CLI could read the file back.
    last_valid: Design,
    /// Builds the model, RESTRICT's trials and the costs, reusing the parts of earlier
    /// builds that an edit left unchanged (engine module `rebuild`): a drag of an
    /// additional crease rebuilds only its side of the primary crease.
    pub(crate) rebuilder: curvefold_engine::Rebuilder,
    /// The (design, T) that `metrics` were evaluated for.
    metrics_for: Option<(Design, f64)>,
    /// While the design or T changes every frame (a drag, the animation), the metrics and
    /// the crease costs wait until it settles: [`AppState::refresh`] then only rebuilds
    /// the model. Set by the app each frame.
    pub defer_analysis: bool,
    /// A question waiting for an answer in the unsaved-changes prompt.
    pub pending: Option<PendingAction>,
    /// A CONTROL MODE switch that would leave a valid design without a valid folded form,
    /// not applied: the app asks before it applies it ([`AppState::confirm_control_mode`]).
    pub mode_confirm: Option<ModeConfirm>,
    /// The additional-crease tools (FOLD, RESTRICT, OPTIMIZE …).
    pub crease_ui: CreaseTools,
    /// The height of the left panel's Metrics section when the model last built, points
    /// (kept while it does not build, so the panel does not scroll under the pointer).
    pub metrics_height: f32,
}

impl AppState {
    /// A state editing `design`, considered saved (not dirty).
    pub fn new(design: Design) -> Self {
        let last_valid = design.clone();
        let mut s = Self {
            committed: design.clone(),
            committed_originals: Originals::new(),
            saved: Some(design.clone()),
            design,
            undo_stack: Vec::new(),
            redo_stack: Vec::new(),
            path: None,
            source: None,
            dirty: false,
            fold_t: 0.0,
            playing: false,
            play_dir: 1.0,
            selected_cp: 0,
            selected_param: Param::K,
            view: ViewSettings::default(),
            export: Default::default(),
            last_error: None,
            last_info: None,
            model: None,
            build_error: None,
            metrics: None,
            rebuild_count: 0,
            built_for: None,
            last_valid,
            rebuilder: curvefold_engine::Rebuilder::new(),
            metrics_for: None,
            defer_analysis: false,
            pending: None,
            mode_confirm: None,
            metrics_height: 0.0,
            crease_ui: CreaseTools::default(),
        };
        s.crease_ui.remember(&s.design);
        s.committed_originals = s.crease_ui.originals.clone();
        s.fix_selection();
        s.refresh();
        s
    }

    /// Replaces the whole document (New, Open, Import, Recover) and says so in the banner
    /// with `info`: clears the history and stops a running OPTIMIZE (its result would be for
    /// the old document; the banner then says that too).
    pub fn load(&mut self, design: Design, path: Option<PathBuf>, info: String) {
        // An error shown was about the last document or a file that did not open (a bad
        // file opened before a good one stayed beside "Opened …").
        self.last_error = None;
        self.last_info = Some(if self.cancel_optimize() {
            format!("{info} (OPTIMIZE stopped)")
        } else {
            info
        });
        self.design = design.clone();
        self.committed = design.clone();
        self.saved = Some(design);
        self.undo_stack.clear();
        self.redo_stack.clear();
        self.source = path.clone();
        self.path = path;
        self.view.fit_pending = true;
        (self.view.pattern_zoom, self.view.pattern_pan) = (1.0, [0.0; 2]);
        // A design opens as designed (T = 0): the last document's position in its folding
        // motion carried over, with warnings about it for a design that folds differently.
        self.fold_t = 0.0;
        self.playing = false;
        self.crease_ui.originals.clear();
        self.crease_ui.remember(&self.design);
        self.committed_originals = self.crease_ui.originals.clone();
        self.crease_ui.selected = 0;
        self.crease_ui.stroke.clear();
        self.crease_ui.note = None;
        // The new document's first control point (the last one's index 3 carried over).
        self.selected_cp = 0;
        self.mode_confirm = None;
        // Its own Metrics section's height (see `AppState::metrics_height`).
        self.metrics_height = 0.0;
        self.fix_selection();
        self.refresh();
    }

    /// What the state's rebuilder computed and reused so far (engine module `rebuild`).
    pub fn rebuild_counts(&self) -> curvefold_engine::rebuild::Counts {
        self.rebuilder.counts()
    }

    /// Marks the current design as never saved (recovered work): it stays dirty until
    /// saved.
    pub fn mark_unsaved(&mut self) {
        self.saved = None;
        self.dirty = true;
    }

    /// Marks the current design as saved (to `path`).
    pub fn mark_saved(&mut self, path: PathBuf) {
        self.path = Some(path);
        self.saved = Some(self.design.clone());
        self.dirty = false;
    }

    /// Rebuilds the model if the design or T changed since the last build, and (unless
    /// [`AppState::defer_analysis`]) its metrics and the crease costs; updates the dirty
    /// flag. Cheap when nothing changed.
    pub fn refresh(&mut self) {
        if self.design != self.last_valid {
            match self.design.validate() {
                Ok(()) => self.last_valid = self.design.clone(),
                Err(e) => {
                    self.last_error = Some(format!(
                        "{NOT_APPLIED}: {e} (a design cannot hold it; the edit is taken back)"
                    ));
                    self.design = self.last_valid.clone();
                }
            }
        }
        self.dirty = self.saved.as_ref() != Some(&self.design);
        let fresh =
            matches!(&self.built_for, Some((d, t)) if *t == self.fold_t && *d == self.design);
        if !fresh {
            self.rebuild_count += 1;
            match self.rebuilder.build(&self.design, self.fold_t) {
                Ok(model) => {
                    self.model = Some(model);
                    self.build_error = None;
                }
                Err(e) => {
                    self.model = None;
                    self.build_error = Some(e.to_string());
                }
            }
            self.built_for = Some((self.design.clone(), self.fold_t));
            if self.model.is_none() {
                self.metrics = None;
                self.metrics_for = self.built_for.clone();
            }
        }
        if !self.defer_analysis {
            self.refresh_analysis();
        }
    }

    /// Evaluates the metrics of the model and the crease costs if they are not up to date
    /// (the model must be: call after [`AppState::refresh`]).
    pub fn refresh_analysis(&mut self) {
        if self.metrics_for != self.built_for {
            self.metrics = self
                .model
                .as_ref()
                .map(|m| curvefold_engine::metrics::evaluate(&self.design, m));
            self.metrics_for = self.built_for.clone();
        }
        self.refresh_costs();
    }

    /// The metrics of the model shown, if they are up to date (not while a drag or Play
    /// defers them: see [`AppState::defer_analysis`]).
    pub fn current_metrics(&self) -> Option<&Metrics> {
        (self.metrics_for == self.built_for)
            .then_some(())
            .and(self.metrics.as_ref())
    }

    /// Whether the metrics or the crease costs are older than the model (deferred while
    /// the design or T keeps changing).
    pub fn analysis_pending(&self) -> bool {
        self.metrics_for != self.built_for || !self.costs_fresh()
    }

    /// Closes the current undo step if the design changed: call when no edit is in
    /// progress (no drag, no pointer button down), so that a drag is one step.
    pub fn commit(&mut self) {
        if self.design != self.committed {
            let prev = std::mem::replace(&mut self.committed, self.design.clone());
            let prev_originals = std::mem::replace(
                &mut self.committed_originals,
                self.crease_ui.originals.clone(),
            );
            self.undo_stack.push((prev, prev_originals));
            if self.undo_stack.len() > MAX_UNDO {
                self.undo_stack.remove(0);
            }
            self.redo_stack.clear();
        }
    }

    /// Whether there is an edit to undo.
    pub fn can_undo(&self) -> bool {
        !self.undo_stack.is_empty() || self.design != self.committed || self.crease_ui.optimizing()
    }

    /// Whether there is an undone edit to redo.
    pub fn can_redo(&self) -> bool {
        !self.redo_stack.is_empty()
    }

    /// Restores the design before the last edit; while OPTIMIZE runs, takes back the search
    /// instead (its result is not applied yet: the design is the one it started from). It
    /// used to undo the edit before the search too, silently.
    pub fn undo(&mut self) {
        // A CONTROL MODE question is about the design as it is: gone with it.
        self.mode_confirm = None;
        if self.design == self.committed && self.cancel_optimize() {
            self.last_info = Some(
                "OPTIMIZE cancelled by Undo: the design is as it was when the search started"
                    .into(),
            );
            return;
        }
        self.commit();
        if let Some(prev) = self.undo_stack.pop() {
            let cur = self.restore(prev);
            self.redo_stack.push(cur);
            // An error, a RESTRICT note or an edit's message (OPTIMIZE's) shown was about
            // the state left: it no longer applies.
            self.last_error = None;
            self.crease_ui.note = None;
            self.last_info = None;
            self.fix_selection();
            self.refresh();
        }
    }

    /// Re-applies the last undone edit.
    pub fn redo(&mut self) {
        self.mode_confirm = None;
        self.commit();
        if let Some(next) = self.redo_stack.pop() {
            let cur = self.restore(next);
            self.undo_stack.push(cur);
            // An error, a RESTRICT note or an edit's message (OPTIMIZE's) shown was about
            // the state left: it no longer applies.
            self.last_error = None;
            self.crease_ui.note = None;
            self.last_info = None;
            self.fix_selection();
            self.refresh();
        }
    }

    /// Makes `step` the current, committed design (with its originals); the step it
    /// replaces.
    fn restore(&mut self, (design, originals): (Design, Originals)) -> (Design, Originals) {
        let cur = (
            std::mem::replace(&mut self.design, design),
            std::mem::replace(&mut self.crease_ui.originals, originals),
        );
        self.committed = self.design.clone();
        self.committed_originals = self.crease_ui.originals.clone();
        cur
    }

    /// Keeps the selected control point and parameter valid.
    pub fn fix_selection(&mut self) {
        let n = self.design.primary.control_points.len();
        self.selected_cp = self.selected_cp.min(n.saturating_sub(1));
        if self.selected_param == self.design.primary.control_mode.derived() {
            self.selected_param = editable_params(self.design.primary.control_mode)[0];
        }
        self.fix_crease_selection();
    }

    /// Changes the control mode, re-deriving the dependent parameter.
    ///
    /// The control points keep their values (they satisfy eq. 3.3 in every mode), but
    /// between them the two parameters the mode sets are the ones interpolated, so the
    /// crease between the control points changes a little: how far it moves on the sheet is
    /// said in [`AppState::last_info`] (undo restores it). Where that would leave a valid
    /// design without a valid folded form (fig10d in "derive α": its rulings cross over
    /// 1553 mm²), the switch is not applied but put in [`AppState::mode_confirm`], for the
    /// user to confirm ([`AppState::confirm_control_mode`]) or not.
    pub fn set_control_mode(&mut self, mode: ControlMode) {
        self.switch_control_mode(mode, false);
    }

    /// Applies the CONTROL MODE switch [`AppState::set_control_mode`] asked about.
    pub fn confirm_control_mode(&mut self) {
        if let Some(c) = self.mode_confirm.take() {
            self.switch_control_mode(c.mode, true);
        }
    }

    /// [`AppState::set_control_mode`]; with `force`, also where it breaks the folded form.
    fn switch_control_mode(&mut self, mode: ControlMode, force: bool) {
        self.mode_confirm = None;
        let before = crate::view2d::primary_from_design(&self.design);
        let old = self.design.primary.clone();
        self.design.primary.control_mode = mode;
        self.design.primary.normalize();
        self.fix_selection();
        let after = crate::view2d::primary_from_design(&self.design);
        let moved = (before.iter().zip(&after))
            .map(|((_, a), (_, b))| (a[0] - b[0]).hypot(a[1] - b[1]))
            .fold(0.0_f64, f64::max);
        // What the additional creases see: the fold angle and its rate along the crease
        // (their far rulings follow α′): a crease that barely moves can fold differently.
        let (f0, f1) = (
            curvefold_engine::crease::CreaseFunctions::new(&old),
            curvefold_engine::crease::CreaseFunctions::new(&self.design.primary),
        );
        let (mut d_alpha, mut d_rate, mut rate) = (0.0_f64, 0.0_f64, 0.0_f64);
        for (s, _) in &after {
            let (a, b) = (f0.design_sample(*s), f1.design_sample(*s));
            d_alpha = d_alpha.max((a.alpha - b.alpha).abs());
            d_rate = d_rate.max((a.dalpha - b.dalpha).abs());
            rate = rate.max(a.dalpha.abs());
        }
        let rate_pct = if rate > 0.0 {
            100.0 * d_rate / rate
        } else {
            0.0
        };
        self.last_info = Some(format!(
            "CONTROL MODE: {} is now derived; the control points keep their values, and between them the crease \
             follows the interpolation of the other two: it moved by up to {moved:.2} mm on the sheet, α changed by up to \
             {:.2}° and dα/ds by up to {rate_pct:.0} % of its largest value (additional creases fold by dα/ds). Undo restores it.",
            param_label(mode.derived()),
            d_alpha.to_degrees(),
        ));
        // What that does to the folded form, first where it breaks it (fig10d in "derive α"
        // crossed over 1553 mm² while the message led with "moved by up to 0.01 mm").
        let valid = |st: &Self| {
            (st.model.as_ref()).map(|m| curvefold_engine::motion::validate(m, st.fold_t))
        };
        let was_valid = matches!(valid(self), Some(Ok(())));
        self.refresh();
        if self.design.primary.control_mode != mode {
            // Taken back as a design cannot hold it: the banner's error says why.
            self.last_info = None;
            return;
        }
        let now = match valid(self) {
            Some(Ok(())) => None,
            Some(Err(limit)) => Some(limit.describe()),
            None => self.build_error.clone(),
        };
        if let (true, Some(why)) = (was_valid, now) {
            let info = self.last_info.take().unwrap_or_default();
            let info = info.trim_start_matches("CONTROL MODE: ");
            if !force {
                // Taken back, to be asked about.
                let from = old.control_mode;
                self.design.primary = old;
                self.fix_selection();
                self.refresh();
                self.mode_confirm = Some(ModeConfirm {
                    mode,
                    from,
                    why,
                    info: info.to_string(),
                });
                return;
            }
            self.last_info = Some(format!(
                "CONTROL MODE: the design is no longer a valid folded form ({why}). {info}"
            ));
        }
    }

    /// The selected parameter's value at the selected control point, in UI units
    /// (degrees for α, 1/mm otherwise).
    pub fn param_ui_value(&self) -> f64 {
        let cp = self.design.primary.control_points.get(self.selected_cp);
        let v = cp.map(|c| c.get(self.selected_param)).unwrap_or(0.0);
        to_ui(self.selected_param, v)
    }

    /// Sets the selected parameter at the selected control point from a UI value and
    /// normalises the crease.
    pub fn set_param_ui_value(&mut self, ui_value: f64) {
        let p = self.selected_param;
        if let Some(cp) = self.design.primary.control_points.get_mut(self.selected_cp) {
            cp.set(p, from_ui(p, ui_value));
            self.design.primary.normalize();
        }
    }

    /// The edit made by the hidden `--test-edit` flag (for the crash-recovery test): sets
    /// τ of control point 0 to [`TEST_EDIT_TAU`] as one undo step, so the design becomes
    /// dirty and is autosaved. Harmless: an ordinary parameter edit, undoable.
    pub fn test_edit(&mut self) {
        self.commit();
        if let Some(cp) = self.design.primary.control_points.get_mut(0) {
            cp.set(Param::Tau, TEST_EDIT_TAU);
            self.design.primary.normalize();
        }
        self.commit();
        self.refresh();
    }

    /// Advances the folding animation by `dt` seconds at 0.5 T per second, back and forth
    /// within the design's foldable range once it is known (the motion stops where the
    /// folded form ends, paper §3.2.4), else within −1 … 1.
    pub fn animate(&mut self, dt: f64) {
        if !self.playing {
            return;
        }
        let (lo, hi) = match self.crease_ui.range_for(&self.design) {
            Some(r) if r.fold_min < r.fold_max => (r.fold_min, r.fold_max),
            Some(r) => {
                // Nothing to play: say why instead of sitting still.
                self.playing = false;
                self.last_info = Some(format!(
                    "Nothing to play: the design has no foldable range ({})",
                    r.limited_max.describe()
                ));
                return;
            }
            None => (-1.0, 1.0),
        };
        let mut t = self.fold_t.clamp(lo, hi) + self.play_dir * dt * 0.5;
        // Bounce off the ends (a step longer than the range stays inside it).
        for _ in 0..4 {
            if t > hi {
                t = 2.0 * hi - t;
                self.play_dir = -1.0;
            } else if t < lo {
                t = 2.0 * lo - t;
                self.play_dir = 1.0;
            } else {
                break;
            }
        }
        self.fold_t = t.clamp(lo, hi);
    }

    /// Arc length of control point `i` along the crease, mm.
    pub fn control_s(&self, i: usize) -> f64 {
        self.design.primary.control_s(i)
    }
}

/// The three parameters the user edits in `mode` (all but the derived one).
pub fn editable_params(mode: ControlMode) -> Vec<Param> {
    Param::ALL
        .into_iter()
        .filter(|&p| p != mode.derived())
        .collect()
}

/// A parameter's value in UI units (α in degrees).
pub fn to_ui(p: Param, v: f64) -> f64 {
    if p == Param::Alpha { v.to_degrees() } else { v }
}

/// A parameter's value from UI units to the engine's (α to radians).
pub fn from_ui(p: Param, v: f64) -> f64 {
    if p == Param::Alpha { v.to_radians() } else { v }
}

/// Label of a parameter in the UI.
pub fn param_label(p: Param) -> &'static str {
    match p {
        Param::K => "k",
        Param::K2d => "k2D",
        Param::Tau => "τ",
        Param::Alpha => "α",
    }
}

/// Unit of a parameter in the UI.
pub fn param_unit(p: Param) -> &'static str {
    if p == Param::Alpha { "°" } else { "1/mm" }
}

/// The values a parameter may take in the UI's units (the design's limits: |k|, |k2D|,
/// |τ| ≤ 1000 1/mm, |α| ≤ 90°); [`param_range`] is the slider's usual span within them.
pub fn param_limit(p: Param) -> std::ops::RangeInclusive<f64> {
    let c = curvefold_engine::design::limits::MAX_CURVATURE;
    match p {
        Param::Alpha => -90.0..=90.0,
        _ => -c..=c,
    }
}

/// Slider range of a parameter in UI units.
pub fn param_range(p: Param) -> std::ops::RangeInclusive<f64> {
    match p {
        Param::K => 0.0..=0.05,
        Param::K2d => -0.05..=0.05,
        Param::Tau => -0.02..=0.02,
        Param::Alpha => -89.0..=89.0,
    }
}

/// Label of a control mode in the UI.
pub fn mode_label(m: ControlMode) -> &'static str {
    match m {
        ControlMode::DeriveK2d => "derive k2D",
        ControlMode::DeriveK => "derive k",
        ControlMode::DeriveAlpha => "derive α",
    }
}

/// Position along the built crease at arc length `s` (linear interpolation of the crease
/// vertices, clamped to the built range), mm.
pub fn crease_point_at(model: &Model, s: f64) -> Option<[f64; 2]> {
    let ss = &model.primary.s;
    let pts = &model.primary.points_2d;
    if ss.is_empty() || pts.len() != ss.len() {
        return None;
    }
    let i = ss.partition_point(|&x| x < s);
    let p = if i == 0 {
        pts[0]
    } else if i >= ss.len() {
        pts[ss.len() - 1]
    } else {
        let (s0, s1) = (ss[i - 1], ss[i]);
        let u = if s1 > s0 { (s - s0) / (s1 - s0) } else { 0.0 };
        pts[i - 1].lerp(pts[i], u)
    };
    Some([p.x, p.y])
}

/// Linear interpolation of `ys` sampled at `xs` (increasing) at `x`, clamped.
pub fn interp(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    if xs.is_empty() || ys.len() != xs.len() {
        return 0.0;
    }
    let i = xs.partition_point(|&v| v < x);
    if i == 0 {
        ys[0]
    } else if i >= xs.len() {
        ys[xs.len() - 1]
    } else {
        let (x0, x1) = (xs[i - 1], xs[i]);
        let u = if x1 > x0 { (x - x0) / (x1 - x0) } else { 0.0 };
        ys[i - 1] + (ys[i] - ys[i - 1]) * u
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embedded_default_is_fig10d() {
        let d = default_design();
        assert_eq!(d.primary.control_points.len(), 7);
        assert_ne!(d, Design::default());
    }

    #[test]
    fn animation_bounces_inside_the_range() {
        let mut s = AppState::new(default_design());
        s.playing = true;
        s.fold_t = 0.9;
        s.animate(0.4); // +0.2 → bounces off 1 to 0.9
        assert!((s.fold_t - 0.9).abs() < 1e-12);
        assert_eq!(s.play_dir, -1.0);
        for _ in 0..1000 {
            s.animate(0.1);
            assert!((-1.0..=1.0).contains(&s.fold_t));
        }
    }

    /// Once the foldable range is known, the animation stays inside it (it used to sweep
    /// −1 … 1, through models with crossings and no folded form).
    #[test]
    fn animation_stays_in_the_foldable_range() {
        use curvefold_engine::motion::{FoldRange, Limit};
        let end = |fold| Limit {
            crease: "P".into(),
            reason: "end".into(),
            at: None,
            fold,
        };
        let mut s = AppState::new(default_design());
        let range = FoldRange {
            fold_min: -0.8,
            fold_max: 0.2,
            limited_min: end(-1.0),
            limited_max: end(1.0),
        };
        s.crease_ui.range = Some((s.design.clone(), range));
        s.playing = true;
        s.fold_t = 0.9;
        let (mut seen_lo, mut seen_hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for _ in 0..200 {
            s.animate(0.1);
            assert!((-0.8..=0.2).contains(&s.fold_t), "{}", s.fold_t);
            seen_lo = seen_lo.min(s.fold_t);
            seen_hi = seen_hi.max(s.fold_t);
        }
        assert!(
            seen_lo < -0.75 && seen_hi > 0.15,
            "sweeps the range: {seen_lo} … {seen_hi}"
        );
        // An empty range: Play stops and says why (it used to sit at T = 0 as "Pause").
        let empty = FoldRange {
            fold_min: 0.0,
            fold_max: 0.0,
            limited_min: end(0.0),
            limited_max: Limit {
                crease: "R1".into(),
                reason: "crossing".into(),
                at: None,
                fold: 0.0,
            },
        };
        s.crease_ui.range = Some((s.design.clone(), empty));
        s.fold_t = 0.0;
        s.animate(0.1);
        assert!(!s.playing && s.fold_t == 0.0);
        let info = s.last_info.clone().unwrap_or_default();
        assert!(
            info.contains("no foldable range") && info.contains("R1 cross"),
            "{info}"
        );
    }

    #[test]
    fn ui_units_are_degrees_for_alpha_only() {
        assert!((to_ui(Param::Alpha, std::f64::consts::PI) - 180.0).abs() < 1e-12);
        assert_eq!(to_ui(Param::K, 0.01), 0.01);
        assert!((from_ui(Param::Alpha, 90.0) - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    }

    #[test]
    fn interpolation_clamps_and_interpolates() {
        let xs = [0.0, 1.0, 2.0];
        let ys = [0.0, 10.0, 30.0];
        assert_eq!(interp(&xs, &ys, -1.0), 0.0);
        assert_eq!(interp(&xs, &ys, 1.5), 20.0);
        assert_eq!(interp(&xs, &ys, 5.0), 30.0);
    }

    #[test]
    fn control_points_lie_on_the_built_crease() {
        let s = AppState::new(default_design());
        let m = s.model.as_ref().expect("model");
        let p0 = crease_point_at(m, 0.0).expect("point");
        assert_eq!(p0, s.design.primary.start);
        let last = crease_point_at(m, s.design.primary.length).expect("point");
        let d = ((last[0] - p0[0]).powi(2) + (last[1] - p0[1]).powi(2)).sqrt();
        assert!(d > 50.0, "end point {last:?}");
    }

    #[test]
    fn commit_makes_one_step_per_edit_and_new_edits_clear_redo() {
        let mut s = AppState::new(default_design());
        let d0 = s.design.clone();
        s.design.primary.start = [1.0, 1.0];
        s.design.primary.start = [2.0, 2.0];
        s.commit();
        assert_eq!(s.undo_stack.len(), 1);
        s.undo();
        assert_eq!(s.design, d0);
        assert!(s.can_redo());
        s.design.primary.direction = 0.1;
        s.commit();
        assert!(!s.can_redo());
    }
}

/// The design file's field names in an engine or CLI message, said as the GUI's fields
/// are labelled ("sampling.spacing" → "sampling spacing", "creases[0] (L1)" → "crease L1",
/// "crease P" → "the primary crease"): the messages are shared with the CLI, whose users
/// edit the JSON.
pub fn gui_words(message: &str) -> String {
    const FIELDS: [(&str, &str); 8] = [
        ("sampling.spacing", "sampling spacing"),
        ("sampling.refine", "refine where rulings fan"),
        ("sampling.smoothing", "fold-angle smoothing"),
        ("primary.length", "crease length"),
        ("primary.start", "start"),
        ("primary.direction", "start direction"),
        ("sheet.width", "sheet width"),
        ("sheet.height", "sheet height"),
    ];
    // "field sheet.width: …" → "sheet width: …" (only there: "the field keeps its value"
    // lost its "field").
    let mut s = message
        .strip_prefix("field ")
        .unwrap_or(message)
        .to_string();
    s = s.replace(": field ", ": ");
    for (json, gui) in FIELDS {
        s = s.replace(json, gui);
    }
    // creases[k] (ID) → crease ID; creases[k].… → crease k + 1's …
    let mut out = String::with_capacity(s.len());
    let mut rest = s.as_str();
    while let Some(at) = rest.find("creases[") {
        out.push_str(&rest[..at]);
        let after = &rest[at + "creases[".len()..];
        let digits = after.chars().take_while(char::is_ascii_digit).count();
        let tail = &after[digits..];
        match (after[..digits].parse::<usize>(), tail.strip_prefix("] (")) {
            (Ok(_), Some(named)) if named.contains(')') => {
                let end = named.find(')').unwrap_or(0);
                out.push_str("crease ");
                out.push_str(&named[..end]);
                rest = &named[end + 1..];
            }
            (Ok(k), None) if tail.starts_with(']') => {
                out.push_str(&format!("additional crease {}", k.saturating_add(1)));
                rest = &tail[1..];
                // .control_points[i][a] → 's control point i + 1 (x or y)
                if let Some(cp) = rest.strip_prefix(".control_points") {
                    let index = |t: &str| -> Option<(usize, usize)> {
                        let t = t.strip_prefix('[')?;
                        let n = t.chars().take_while(char::is_ascii_digit).count();
                        let v = t[..n].parse().ok()?;
                        t[n..].starts_with(']').then_some((v, n + 2))
                    };
                    match index(cp) {
                        Some((i, used)) => {
                            out.push_str(&format!("'s control point {}", i.saturating_add(1)));
                            rest = &cp[used..];
                            if let Some((a, used)) = index(rest) {
                                out.push_str(if a == 0 { " (x)" } else { " (y)" });
                                rest = &rest[used..];
                            }
                        }
                        None => {
                            out.push_str("'s control points");
                            rest = cp;
                        }
                    }
                } else if let Some(field) = rest.strip_prefix('.') {
                    out.push_str("'s ");
                    rest = field;
                }
            }
            _ => {
                out.push_str("creases[");
                rest = after;
            }
        }
    }
    out.push_str(rest);
    out.replace("crease P ", "the primary crease ")
        .replace("crease P:", "the primary crease:")
        .replace("crease P)", "the primary crease)")
}

#[cfg(test)]
mod words_tests {
    use super::gui_words;

    #[test]
    fn messages_name_the_gui_s_fields() {
        assert_eq!(
            gui_words("or sample finer (sampling.spacing, sampling.refine)"),
            "or sample finer (sampling spacing, refine where rulings fan)"
        );
        assert_eq!(
            gui_words("creases[0] (L1): it crosses crease P near (1.0, 2.0) mm"),
            "crease L1: it crosses the primary crease near (1.0, 2.0) mm"
        );
        assert_eq!(
            gui_words("field creases[1].control_points[2][0]: not finite"),
            "additional crease 2's control point 3 (x): not finite"
        );
        assert_eq!(
            gui_words("creases[0].control_points: too few"),
            "additional crease 1's control points: too few"
        );
        assert_eq!(
            gui_words("creases[3].side: bad"),
            "additional crease 4's side: bad"
        );
        assert_eq!(gui_words("crease PL1 stays"), "crease PL1 stays");
        assert_eq!(gui_words("creases[x"), "creases[x");
        assert_eq!(gui_words("creases["), "creases[");
        let huge = format!("creases[{}]", usize::MAX);
        assert_eq!(
            gui_words(&huge),
            format!("additional crease {}", usize::MAX)
        );
        assert_eq!(gui_words("crease Ł1 é"), "crease Ł1 é");
        assert_eq!(
            gui_words("Not applied: \"nan\" is not a number (the field keeps its value)"),
            "Not applied: \"nan\" is not a number (the field keeps its value)"
        );
        assert_eq!(
            gui_words("Not applied: field sheet.width: must be in [1, 100000] mm"),
            "Not applied: sheet width: must be in [1, 100000] mm"
        );
    }
}
