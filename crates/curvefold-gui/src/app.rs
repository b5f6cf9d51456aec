//! The app: menus, panels, prompts, files, autosave and the screenshot mode, around an
//! [`AppState`].

use crate::filedialog::{self, FileDialog, Outcome};
use crate::files::{self, Autosave, ExportItem, ExportKind};
use crate::portal;
use crate::state::{
    AppState, NOT_APPLIED, PendingAction, ViewPreset, mode_label, param_label, param_limit,
    param_range, param_unit,
};
use curvefold_engine::design::limits;
use curvefold_engine::{ControlMode, Design, Param};
use egui::{Color32, RichText};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::time::Duration;

/// Label of the control-mode combo box.
pub const CONTROL_MODE: &str = "CONTROL MODE";
/// Label of the control-point slider.
pub const CONTROL_POINT_INDEX: &str = "CONTROL POINT INDEX";
/// Label of the parameter-value slider.
pub const PARAMETER_VALUE: &str = "PARAMETER VALUE";
/// Label of the folding-motion slider.
pub const FOLDING_MOTION: &str = "FOLDING MOTION";
/// Label of the FOLD mode toggle.
pub const FOLD: &str = "FOLD";
/// Label of the TRIM mode toggle (exclusive with FOLD).
pub const TRIM: &str = "TRIM";
/// Label of the button that removes the last trim.
pub const REMOVE_TRIM: &str = "REMOVE TRIM";
/// Label of the RESTRICT toggle.
pub const RESTRICT: &str = "RESTRICT";
/// Label of the crease combo box.
pub const CREASE_INDEX: &str = "CREASE INDEX";
/// Label of the cost combo box.
pub const COST_FUNCTION: &str = "COST FUNCTION";
/// Label of the OPTIMIZE button.
pub const OPTIMIZE: &str = "OPTIMIZE";
/// Label of the Export menu's toggle of the rulings in SVG and DXF.
pub const EXPORT_RULINGS: &str = "rulings in SVG / DXF";
/// Label of the Export menu's window screenshot item.
pub const SCREENSHOT_ITEM: &str = "PNG screenshot of the window…";
/// The screenshot's file type in the file dialog.
const SCREENSHOT: &str = "PNG screenshot";
/// Label of the Export menu's toggle of dashed creases in SVG.
pub const EXPORT_DASHED: &str = "dashed creases in SVG";
/// Label of the Export menu's SVG line width.
pub const EXPORT_STROKE: &str = "line width in SVG";
/// Label of the Export menu's paper thickness (OBJ, STL and glTF solids).
pub const EXPORT_THICKNESS: &str = "paper thickness (OBJ, STL, glTF)";
/// What the foldable range's text adds where the design does not unfold to the flat sheet.
pub const NOT_FROM_FLAT: &str = "does not unfold to the flat sheet";
/// Label of OPTIMIZE's toggle that keeps the foldable range.
pub const KEEP_RANGE: &str = "keep foldable range";
/// Label of the button that stops OPTIMIZE.
pub const STOP: &str = "STOP";
/// Label of the button that enters FOLD mode.
pub const ADD: &str = "ADD";
/// Label of the button that removes the selected crease.
pub const REMOVE: &str = "REMOVE";
/// Label of the button that resets the selected crease.
pub const RESET: &str = "RESET";
/// Height of the graphs panel, points.
pub const GRAPHS_HEIGHT: f32 = 240.0;
/// Seconds between autosaves while the design is dirty.
pub const AUTOSAVE_INTERVAL: Duration = Duration::from_secs(5);

/// A file shortcut waiting for a number field to apply its typed value
/// ([`CurvefoldApp`]'s `deferred_shortcut`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum DeferredShortcut {
    Save,
    Open,
    Quit,
}

/// Screenshot mode: render, save a PNG of the window, close.
#[derive(Debug)]
struct ScreenshotJob {
    path: PathBuf,
    frames: u32,
    requested: bool,
    done: Arc<Mutex<Option<Result<(), String>>>>,
}

/// A PNG export waiting for its screenshot.
type PngResult = Arc<Mutex<Option<Result<PathBuf, String>>>>;

/// Which file dialogs the app shows.
#[derive(Debug)]
pub enum FileDialogs {
    /// The system's file dialog if the portal check ([`portal::Probe`]) says it is usable,
    /// else the built-in one; decided when the first dialog is needed.
    Auto(portal::Probe),
    /// The system's file dialog (rfd through xdg-desktop-portal), modal and synchronous.
    System,
    /// The app's own dialog ([`crate::filedialog`]), drawn in the window; the file action
    /// completes once a file is chosen.
    Builtin,
    /// No dialog, for tests and scripts: an open is cancelled, a save takes
    /// [`CurvefoldApp::next_save_path`].
    Scripted,
}

impl FileDialogs {
    /// What the app uses: as [`portal::ENV`] forces, else [`FileDialogs::Auto`] with the
    /// portal check started now (on a thread).
    pub fn from_env() -> Self {
        match portal::forced_from_env() {
            Some(portal::Forced::Builtin) => FileDialogs::Builtin,
            Some(portal::Forced::System) => FileDialogs::System,
            None => FileDialogs::Auto(portal::Probe::spawn()),
        }
    }
}

/// What a file is asked for; the request completes when the file is chosen.
#[derive(Clone, Debug, PartialEq)]
pub enum FilePurpose {
    /// File > Open (after the unsaved-changes prompt).
    Open,
    /// File > Import P.txt (the unsaved-changes prompt follows).
    ImportPrimary,
    /// File > Import bspline.txt.
    ImportCreases,
    /// Save As (or Save of a design without a file), then `then` if it was saved (the
    /// unsaved-changes prompt's Save).
    SaveDesign {
        /// The action that waited for the save.
        then: Option<PendingAction>,
    },
    /// File > Export.
    Export(ExportKind),
    /// File > Export > the window's screenshot (PNG).
    Screenshot,
}

impl FilePurpose {
    /// The dialog's title.
    pub fn title(&self) -> String {
        match self {
            FilePurpose::Open => "Open design".into(),
            FilePurpose::ImportPrimary => "Import P.txt".into(),
            FilePurpose::ImportCreases => "Import bspline.txt".into(),
            FilePurpose::SaveDesign { .. } => "Save design as".into(),
            FilePurpose::Export(k) => format!("Export {}", k.name()),
            FilePurpose::Screenshot => "Save a screenshot of the window".into(),
        }
    }

    /// Whether the file is written (else read).
    pub fn saves(&self) -> bool {
        matches!(
            self,
            FilePurpose::SaveDesign { .. } | FilePurpose::Export(_) | FilePurpose::Screenshot
        )
    }

    /// The files offered: (name, extensions), the first for the built-in dialog, all as
    /// the system dialog's filters.
    fn filters(&self) -> Vec<(&'static str, Vec<&'static str>)> {
        match self {
            FilePurpose::Open => vec![
                ("designs (.json, .fold, P.txt)", vec!["json", "fold", "txt"]),
                ("curvefold design", vec!["json"]),
                ("FOLD written by curvefold", vec!["fold"]),
                ("original system P.txt", vec!["txt"]),
            ],
            FilePurpose::ImportPrimary => vec![("original system P.txt", vec!["txt"])],
            FilePurpose::ImportCreases => vec![("original system bspline.txt", vec!["txt"])],
            FilePurpose::SaveDesign { .. } => vec![("curvefold design", vec!["json"])],
            FilePurpose::Export(k) => vec![(k.label(), vec![k.extension()])],
            FilePurpose::Screenshot => vec![(SCREENSHOT, vec!["png"])],
        }
    }
}

/// The curvefold app. Construct with [`CurvefoldApp::new`] and call [`CurvefoldApp::ui`]
/// every frame (eframe does this through [`eframe::App`]; tests through egui_kittest).
pub struct CurvefoldApp {
    /// The document and view state.
    pub state: AppState,
    autosave: Option<Autosave>,
    /// The lock of the autosave's slot, held while the app runs.
    autosave_lock: Option<std::fs::File>,
    last_autosave: Option<f64>,
    autosaved: Option<Design>,
    recover: Option<PathBuf>,
    /// Autosaves of other windows that did not close cleanly, with their slots' locks
    /// ([`Autosave::orphans`]), offered once this window's own is answered.
    orphans: Vec<(Autosave, std::fs::File)>,
    /// Opens a new window recovering autosave slot k (`curvefold-gui --recover-slot k`;
    /// tests replace it).
    pub spawn_recovery: fn(usize) -> std::io::Result<()>,
    screenshot: Option<ScreenshotJob>,
    png_export: PngResult,
    png_pending: Option<PathBuf>,
    allow_close: bool,
    quit_ctx_pending: bool,
    title: String,
    /// The file dialogs ([`FileDialogs::Scripted`] from [`CurvefoldApp::new`]; the binary
    /// sets [`FileDialogs::from_env`]).
    pub dialogs: FileDialogs,
    /// With [`FileDialogs::Scripted`]: the answer of the next save dialog (taken once; for
    /// tests and scripts).
    pub next_save_path: Option<PathBuf>,
    /// The folder of the last export, where the next export's dialog starts (it started in
    /// the document's folder every time).
    pub last_export_dir: Option<PathBuf>,
    /// The folder of the last file opened, saved or exported, where a dialog starts when the
    /// document has no file (after File → New it started in the working directory).
    pub last_dir: Option<PathBuf>,
    /// The built-in file dialog while it is open, and what it is for.
    file_dialog: Option<(FilePurpose, FileDialog)>,
    /// Whether the built-in file dialog was drawn this frame (a PNG export waits for a
    /// frame without it).
    dialog_drawn: bool,
    /// Save, Open or Quit pressed while a number field had the keyboard, with the frames
    /// still to wait: the field is let go first, which applies its typed value (egui's
    /// fields take it when they lose focus), and the action follows once the panel has.
    deferred_shortcut: Option<(DeferredShortcut, u8)>,
    /// The (design, T) at the start of the last frame.
    last_input: Option<(Design, f64)>,
    /// The design and the messages at the end of the last frame ([`CurvefoldApp::ui`]
    /// clears the messages a new edit makes stale).
    messages_seen: Option<MessagesSeen>,
}

/// What [`CurvefoldApp::clear_stale_messages`] compares with.
struct MessagesSeen {
    design: Design,
    /// Whether the design changed in that frame (an edit under way).
    changed: bool,
    info: Option<String>,
    error: Option<String>,
}

impl CurvefoldApp {
    /// An app editing `design`, without autosave, dialogs or screenshot mode.
    pub fn new(design: Design) -> Self {
        Self {
            state: AppState::new(design),
            autosave: None,
            autosave_lock: None,
            last_autosave: None,
            autosaved: None,
            recover: None,
            orphans: Vec::new(),
            spawn_recovery: spawn_recovery_window,
            screenshot: None,
            png_export: Arc::new(Mutex::new(None)),
            png_pending: None,
            allow_close: false,
            quit_ctx_pending: false,
            title: String::new(),
            dialogs: FileDialogs::Scripted,
            next_save_path: None,
            last_export_dir: None,
            last_dir: None,
            file_dialog: None,
            dialog_drawn: false,
            deferred_shortcut: None,
            last_input: None,
            messages_seen: None,
        }
    }

    /// Enables autosave into `dir`; if an autosave newer than the last clean exit is there,
    /// the app offers to recover it.
    pub fn with_autosave(self, dir: PathBuf) -> Self {
        self.with_autosave_slot(dir, None)
    }

    /// [`CurvefoldApp::with_autosave`] in slot `slot` where it is free (a window opened to
    /// recover that slot's work), else in the first free one. Other windows' work left by
    /// a crash is offered too ([`Autosave::orphans`]): each opens in a window of its own.
    pub fn with_autosave_slot(mut self, dir: PathBuf, slot: Option<usize>) -> Self {
        // A slot of its own while it runs ([`Autosave::claim`]).
        let (a, lock) = match slot {
            Some(k) => Autosave::claim_slot(dir, k),
            None => Autosave::claim(dir),
        };
        self.recover = a.recoverable();
        self.orphans = if slot.is_some() {
            Vec::new()
        } else {
            a.orphans()
        };
        self.autosave = Some(a);
        self.autosave_lock = lock;
        self
    }

    /// Screenshot mode: after the window settles, save a PNG of it to `path` and close.
    pub fn with_screenshot(mut self, path: PathBuf) -> Self {
        self.screenshot = Some(ScreenshotJob {
            path,
            frames: 0,
            requested: false,
            done: Arc::new(Mutex::new(None)),
        });
        self.recover = None;
        self
    }

    /// Records a clean exit (the autosave is then not offered for recovery).
    /// Not while the offer to recover an autosave is unanswered: closing the window then
    /// keeps the autosave for the next start.
    pub fn on_clean_exit(&mut self) {
        if self.recover.is_some() {
            return;
        }
        if let Some(a) = &self.autosave
            && let Err(e) = a.mark_clean_exit()
        {
            eprintln!("curvefold-gui: {e:#}");
        }
    }

    /// Draws the whole app into `ui` (the root ui of the window) and handles its input.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        self.dialog_drawn = false;
        self.shortcuts(&ctx);
        self.close_request(&ctx);
        let dropped: Vec<PathBuf> = ctx.input(|i| {
            (i.raw.dropped_files.iter())
                .map(|f| f.path().to_path_buf())
                .filter(|p| !p.as_os_str().is_empty())
                .collect()
        });
        self.drop_files(dropped);
        self.state
            .animate(ctx.input(|i| i.stable_dt).min(0.1) as f64);
        if self.state.playing {
            ctx.request_repaint();
        }
        // A drag or the animation that changes the model every frame: only the model is
        // rebuilt; metrics and costs follow once it pauses or ends.
        let pointer_down = ctx.input(|i| i.pointer.any_down()) || ctx.dragged_id().is_some();
        let input = (self.state.design.clone(), self.state.fold_t);
        let changing = self.last_input.as_ref() != Some(&input);
        self.state.defer_analysis = changing && (pointer_down || self.state.playing);
        self.last_input = Some(input);
        self.state.refresh();

        egui::Panel::top("menu").show(ui, |ui| self.menu_bar(ui));
        self.banners(ui);
        // At the smallest window (800 × 500) the views keep most of the room.
        let screen = ctx.content_rect().size();
        egui::Panel::left("controls")
            .resizable(true)
            .default_size((0.3 * screen.x).clamp(230.0, 300.0))
            .min_size(230.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| self.controls(ui));
            });
        if let Some((field, text)) = not_a_number() {
            self.state.last_error = Some(format!(
                "{NOT_APPLIED}: {field}: {text:?} is not a finite number (the field keeps its value)"
            ));
        }
        self.state.refresh();
        egui::Panel::bottom("graphs")
            .resizable(false)
            .exact_size(GRAPHS_HEIGHT.min((0.3 * screen.y).max(120.0)))
            .show(ui, |ui| crate::plots::show(ui, &self.state));
        egui::CentralPanel::default().show(ui, |ui| {
            let w = ui.available_width();
            let h = ui.available_height();
            let gap = ui.spacing().item_spacing.x;
            let half = ((w - gap) / 2.0).max(10.0);
            let down = egui::Layout::top_down(egui::Align::Min);
            ui.horizontal(|ui| {
                ui.allocate_ui_with_layout(egui::vec2(half, h), down, |ui| {
                    crate::view3d::show(ui, &mut self.state)
                });
                ui.allocate_ui_with_layout(egui::vec2(half, h), down, |ui| {
                    crate::view2d::show(ui, &mut self.state)
                });
            });
        });
        self.state.refresh();

        self.prompts(&ctx);

        let editing = ctx.input(|i| i.pointer.any_down()) || ctx.dragged_id().is_some();
        if !editing {
            self.state.commit();
        }
        if self.state.poll_jobs(editing) {
            ctx.request_repaint_after(Duration::from_millis(30));
        }
        if self.state.analysis_pending() {
            // Another frame evaluates them if the edit has paused by then.
            ctx.request_repaint();
        }
        self.clear_stale_messages();
        self.update_title(&ctx);
        self.autosave_tick(&ctx);
        self.png_tick(&ctx);
        self.screenshot_tick(&ctx);
    }

    /// A message or an error shown before an edit began (OPTIMIZE's result, a stroke that
    /// was not added, …) is about the design before it: the first frame that changes the
    /// design clears them, unless they were set in that frame (by the action that made the
    /// change, as an OPTIMIZE applying its result or a file opened). They used to stay up
    /// through any number of later edits.
    fn clear_stale_messages(&mut self) {
        let st = &mut self.state;
        let changed = self
            .messages_seen
            .as_ref()
            .is_some_and(|seen| seen.design != st.design);
        if let Some(seen) = &self.messages_seen
            && changed
            && !seen.changed
        {
            if st.last_info == seen.info {
                st.last_info = None;
            }
            if st.last_error == seen.error {
                st.last_error = None;
            }
        }
        let (info, error) = (st.last_info.clone(), st.last_error.clone());
        match &mut self.messages_seen {
            // The design is the one seen already: no copy of it each frame.
            Some(seen) if !changed => (seen.changed, seen.info, seen.error) = (false, info, error),
            slot => {
                *slot = Some(MessagesSeen {
                    design: st.design.clone(),
                    changed,
                    info,
                    error,
                })
            }
        }
    }

    /// The file name shown in the title and menu bar.
    pub fn document_name(&self) -> String {
        let name = |p: &PathBuf| p.file_name().map(|n| n.to_string_lossy().into_owned());
        match (self.state.path.as_ref(), self.state.source.as_ref()) {
            (Some(p), _) => name(p).unwrap_or_else(|| "untitled".into()),
            // Read from a FOLD export or the original's files, which Save does not write
            // back to: named, and marked so (it read "untitled").
            (None, Some(s)) => match name(s) {
                Some(n) => format!("{n} (imported)"),
                None => "untitled".into(),
            },
            (None, None) => "untitled".into(),
        }
    }

    fn update_title(&mut self, ctx: &egui::Context) {
        let dirty = if self.state.dirty { "*" } else { "" };
        let title = format!("{}{dirty} - curvefold", self.document_name());
        if title != self.title {
            ctx.send_viewport_cmd(egui::ViewportCommand::Title(title.clone()));
            self.title = title;
        }
    }

    fn shortcuts(&mut self, ctx: &egui::Context) {
        use egui::{Key, KeyboardShortcut, Modifiers};
        let redo = KeyboardShortcut::new(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z);
        let redo_y = KeyboardShortcut::new(Modifiers::COMMAND, Key::Y);
        let undo = KeyboardShortcut::new(Modifiers::COMMAND, Key::Z);
        let save = KeyboardShortcut::new(Modifiers::COMMAND, Key::S);
        let open = KeyboardShortcut::new(Modifiers::COMMAND, Key::O);
        let quit = KeyboardShortcut::new(Modifiers::COMMAND, Key::Q);
        if self.file_dialog.is_some()
            || self.state.pending.is_some()
            || self.state.mode_confirm.is_some()
            || self.recover.is_some()
            || !self.orphans.is_empty()
        {
            // The built-in file dialog and the prompts (unsaved changes, recovery) are
            // modal: no edit and no other file action until they are answered (Ctrl+Z undid
            // the design behind "Unsaved changes", and Ctrl+O there turned New into Open).
            self.deferred_shortcut = None;
            return;
        }
        match self.deferred_shortcut.take() {
            Some((action, 0)) => match action {
                DeferredShortcut::Save => {
                    self.save(false);
                }
                DeferredShortcut::Open => self.request(PendingAction::Open),
                DeferredShortcut::Quit => ctx.send_viewport_cmd(egui::ViewportCommand::Close),
            },
            Some((action, frames)) => {
                self.deferred_shortcut = Some((action, frames - 1));
                ctx.request_repaint();
            }
            None => {}
        }
        if ctx.egui_wants_keyboard_input() {
            // A text field has the keyboard: its own Ctrl+Z etc. win. Save, Open and Quit
            // let it go first, so that they act on the value typed (Ctrl+S did nothing
            // there, and Ctrl+Q quit without asking, the typed value lost).
            for (shortcut, action) in [
                (save, DeferredShortcut::Save),
                (open, DeferredShortcut::Open),
                (quit, DeferredShortcut::Quit),
            ] {
                if ctx.input_mut(|i| i.consume_shortcut(&shortcut)) {
                    if let Some(id) = ctx.memory(|m| m.focused()) {
                        ctx.memory_mut(|m| m.surrender_focus(id));
                    }
                    // This frame lets the field go; the next applies its value; the one
                    // after acts.
                    self.deferred_shortcut = Some((action, 1));
                    ctx.request_repaint();
                }
            }
            return;
        }
        if ctx.input_mut(|i| i.consume_shortcut(&redo) || i.consume_shortcut(&redo_y)) {
            self.state.redo();
        } else if ctx.input_mut(|i| i.consume_shortcut(&undo)) {
            self.state.undo();
        }
        if ctx.input_mut(|i| i.consume_shortcut(&save)) {
            self.save(false);
        }
        if ctx.input_mut(|i| i.consume_shortcut(&open)) {
            self.request(PendingAction::Open);
        }
        if ctx.input_mut(|i| i.consume_shortcut(&quit)) {
            // As File → Quit: the window's close, which asks first where it must.
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        }
    }

    fn close_request(&mut self, ctx: &egui::Context) {
        if ctx.input(|i| i.viewport().close_requested()) && !self.allow_close {
            if self.asks_before(&PendingAction::Quit) && self.screenshot.is_none() {
                ctx.send_viewport_cmd(egui::ViewportCommand::CancelClose);
                self.state.pending = Some(PendingAction::Quit);
            } else {
                self.allow_close = true;
            }
        }
    }

    /// Whether `action` must ask first: it would discard unsaved changes, or quit while
    /// OPTIMIZE runs (its result would be lost; New and Open stop it and say so).
    fn asks_before(&self, action: &PendingAction) -> bool {
        self.state.dirty || (*action == PendingAction::Quit && self.state.crease_ui.optimizing())
    }

    /// Asks before discarding unsaved changes (or a running OPTIMIZE's result, when
    /// quitting), then does `action`.
    pub fn request(&mut self, action: PendingAction) {
        if self.asks_before(&action) {
            self.state.pending = Some(action);
        } else {
            self.perform(action);
        }
    }

    fn perform(&mut self, action: PendingAction) {
        match action {
            PendingAction::New => {
                self.state
                    .load(Design::default(), None, "New design".into());
            }
            PendingAction::Open => {
                self.ask_file(FilePurpose::Open);
            }
            PendingAction::OpenPath(p) => self.open_path(p),
            PendingAction::OpenWithCreases(p, b) => self.open_with_creases(p, b),
            PendingAction::Quit => {
                self.allow_close = true;
                self.quit_ctx_pending = true;
            }
        }
    }

    /// Opens a design (JSON, a FOLD written by curvefold, or P.txt) from `path`, reporting
    /// errors in the banner. Save writes back only to a design JSON: a design read from a
    /// FOLD or P.txt file is saved with Save As.
    pub fn open_path(&mut self, path: PathBuf) {
        // The original system's P.txt opens with the bspline.txt beside it, as its folder
        // does (opened alone, its additional creases were left out without a word).
        let beside = (path
            .file_name()
            .is_some_and(|n| n.eq_ignore_ascii_case("P.txt")))
        .then(|| path.with_file_name("bspline.txt"))
        .filter(|b| b.is_file());
        if let Some(b) = beside {
            return self.open_with_creases(path, b);
        }
        match files::load_design_with(&path, None) {
            Ok((d, fold)) => self.opened(d, fold, path, None),
            Err(e) => self.state.last_error = Some(format!("{e:#}")),
        }
    }

    /// Opens the design at `path` with the additional creases of the original system's
    /// `bspline.txt` at `creases` (as `curvefold import P.txt bspline.txt`). Nothing is
    /// opened if either file is bad.
    pub fn open_with_creases(&mut self, path: PathBuf, creases: PathBuf) {
        match files::load_design_with(&path, Some(&creases)) {
            Ok((d, fold)) => self.opened(d, fold, path, Some(&creases)),
            Err(e) => self.state.last_error = Some(format!("{e:#}")),
        }
    }

    /// Makes `d`, read from `path` (with the additional creases of `creases`), the document:
    /// its file for Save only when that is a design JSON ([`files::saves_back`]).
    ///
    /// With `creases` the document is no longer that file's design: it gets no file, and
    /// when the file was a design JSON it starts as unsaved work (so quitting asks first).
    ///
    /// A FOLD export opens at the folding position T `fold` it was written at, so that it
    /// shows what the file holds; anything else at T = 0 (a FOLD animation says so: it
    /// holds many positions).
    pub fn opened(
        &mut self,
        d: Design,
        written: curvefold_formats::fold::WrittenAt,
        path: PathBuf,
        creases: Option<&Path>,
    ) {
        let json = files::saves_back(&path);
        let own = (json && creases.is_none()).then(|| path.clone());
        let mut info = match creases {
            Some(b) => format!("Opened {} with {}", path.display(), b.display()),
            None => format!("Opened {}", path.display()),
        };
        let fold = written.position().filter(|&t| t != 0.0);
        if let Some(t) = fold {
            info += &format!(" at T = {t:.4}, where it was exported");
        }
        if let curvefold_formats::fold::WrittenAt::Motion {
            frames,
            first,
            last,
        } = written
        {
            info += &format!(
                ", a folding motion of {frames} frames (T = {first:.4} .. {last:.4}): its design, at T = 0"
            );
        }
        self.state.load(d, own, info);
        if let Some(t) = fold {
            self.state.fold_t = t;
            self.state.refresh();
        }
        self.state.source = Some(path.clone());
        self.remember_folder(&path);
        if json && creases.is_some() {
            self.state.mark_unsaved();
        }
    }

    /// Replaces the additional creases with those of the original system's `bspline.txt`
    /// at `path` (one undoable edit); a bad file is reported and changes nothing.
    pub fn import_creases(&mut self, path: &Path) {
        match curvefold_formats::with_bspline(self.state.design.clone(), path) {
            Ok(d) => {
                let n = d.creases.len();
                self.state.commit();
                for c in &d.creases {
                    // An imported crease is its own "as loaded" state (undo restores the
                    // originals of before).
                    (self.state.crease_ui.originals).insert(c.id.clone(), c.control_points);
                }
                self.state.design = d;
                self.state.fix_selection();
                self.state.commit();
                self.state.refresh();
                self.state.last_info =
                    Some(format!("Imported {n} crease(s) from {}", path.display()));
            }
            Err(e) => self.state.last_error = Some(e.to_string()),
        }
    }

    /// Files dropped on the window: one design (JSON, FOLD, P.txt), optionally with a
    /// `bspline.txt`, opens (after the unsaved-changes prompt); a `bspline.txt` alone
    /// replaces the additional creases.
    /// Ignored while the built-in file dialog is open (it is modal).
    pub fn drop_files(&mut self, paths: Vec<PathBuf>) {
        if paths.is_empty() || self.file_dialog.is_some() {
            return;
        }
        let (mut docs, mut creases, mut bad) = (Vec::new(), Vec::new(), None);
        for p in paths {
            let txt = p.extension().is_some_and(|e| e.eq_ignore_ascii_case("txt"));
            match txt.then(|| files::original_kind(&p)) {
                None | Some(Ok(files::OriginalFile::PrimaryCrease)) => docs.push(p),
                Some(Ok(files::OriginalFile::Creases)) => creases.push(p),
                Some(Err(e)) => bad = bad.or(Some(e)),
            }
        }
        match (docs.len(), creases.len(), bad) {
            (_, _, Some(e)) => self.state.last_error = Some(e.to_string()),
            (1, 0, None) => self.request(PendingAction::OpenPath(docs.remove(0))),
            (1, 1, None) => self.request(PendingAction::OpenWithCreases(
                docs.remove(0),
                creases.remove(0),
            )),
            (0, 1, None) => self.import_creases(&creases[0]),
            _ => {
                self.state.last_error = Some(
                    "drop one design (.json, .fold or P.txt), with at most one bspline.txt, or a bspline.txt alone".into(),
                )
            }
        }
    }

    /// The built-in file dialog if it is open: its purpose and state.
    pub fn file_dialog(&self) -> Option<(&FilePurpose, &FileDialog)> {
        self.file_dialog.as_ref().map(|(p, d)| (p, d))
    }

    /// Settles [`FileDialogs::Auto`] into the system or built-in dialog, waiting for the
    /// portal check if it has not answered yet (at most [`portal::WAIT`]).
    fn settle_dialogs(&mut self) {
        if let FileDialogs::Auto(probe) = &mut self.dialogs {
            self.dialogs = if probe.usable() {
                FileDialogs::System
            } else {
                eprintln!(
                    "curvefold-gui: no file chooser portal on the session bus; using the built-in file dialog ({}=system forces the system's)",
                    portal::ENV
                );
                FileDialogs::Builtin
            };
        }
    }

    /// Keeps `path`'s folder as [`CurvefoldApp::last_dir`] (a bare file name has none).
    fn remember_folder(&mut self, path: &Path) {
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            self.last_dir = Some(dir.to_path_buf());
        }
    }

    /// Asks for the file of `purpose` and completes the request with it: at once with the
    /// system dialog or in scripted mode (`Some(completed)`: false when none was chosen or
    /// the action failed), later with the built-in dialog (`None`; see [`Self::complete`]).
    fn ask_file(&mut self, purpose: FilePurpose) -> Option<bool> {
        self.settle_dialogs();
        let from = self.state.path.as_ref().or(self.state.source.as_ref());
        let (dir, stem) = files::suggested_name(from.map(PathBuf::as_path));
        let dir = match (&purpose, &self.last_export_dir) {
            (FilePurpose::Export(_) | FilePurpose::Screenshot, Some(last)) if last.is_dir() => {
                Some(last.clone())
            }
            _ => dir.or_else(|| self.last_dir.clone().filter(|d| d.is_dir())),
        };
        let filters = purpose.filters();
        let path = match &self.dialogs {
            FileDialogs::Scripted if purpose.saves() => self.next_save_path.take(),
            FileDialogs::Scripted => None,
            FileDialogs::System | FileDialogs::Auto(_) if purpose.saves() => {
                let (name, ext) = (filters[0].0, filters[0].1[0]);
                let mut d = rfd::FileDialog::new()
                    .add_filter(name, &[ext])
                    .set_file_name(format!("{stem}.{ext}"));
                if let Some(dir) = dir {
                    d = d.set_directory(dir);
                }
                d.save_file()
            }
            FileDialogs::System | FileDialogs::Auto(_) => {
                let mut d = rfd::FileDialog::new();
                for (name, ext) in &filters {
                    d = d.add_filter(*name, ext);
                }
                // (The document's folder, or the last one used, as the built-in dialog's.)
                if let Some(dir) = dir {
                    d = d.set_directory(dir);
                }
                d.pick_file()
            }
            FileDialogs::Builtin => {
                let start = filedialog::start_dir(dir.as_deref());
                let (name, ext) = (filters[0].0, &filters[0].1);
                // The menu's "SVG crease pattern…" without its ellipsis; the extensions
                // unless the name says them ("designs (.json, .fold, P.txt) (.json, .fold,
                // .txt)"), by a "(." in it (the PNG's "(crease pattern and folded form)"
                // says none).
                let name = name.trim_end_matches('…');
                let filter = if name.contains("(.") {
                    name.to_string()
                } else {
                    format!(
                        "{name} ({})",
                        (ext.iter().map(|e| format!(".{e}")))
                            .collect::<Vec<_>>()
                            .join(", ")
                    )
                };
                let title = purpose.title();
                let d = if purpose.saves() {
                    let file = format!("{stem}.{}", ext[0]);
                    FileDialog::save(&title, &filter, ext[0], start, &file)
                } else {
                    FileDialog::open(&title, &filter, ext, start)
                };
                self.file_dialog = Some((purpose, d));
                return None;
            }
        };
        Some(match path {
            Some(p) => self.complete(purpose, p),
            None => false,
        })
    }

    /// Completes the request for `purpose` with the chosen `path`; whether it worked (a
    /// save followed by its action only if it was saved).
    fn complete(&mut self, purpose: FilePurpose, path: PathBuf) -> bool {
        self.remember_folder(&path);
        match purpose {
            FilePurpose::Open => {
                self.open_path(path);
                true
            }
            FilePurpose::ImportPrimary => {
                self.request(PendingAction::OpenPath(path));
                true
            }
            FilePurpose::ImportCreases => {
                self.import_creases(&path);
                true
            }
            FilePurpose::SaveDesign { then } => {
                let saved = self.save_to(path);
                if saved && let Some(action) = then {
                    self.perform(action);
                }
                saved
            }
            FilePurpose::Export(kind) => {
                self.last_export_dir = path.parent().map(Path::to_path_buf);
                self.export_to(kind, path)
            }
            FilePurpose::Screenshot => {
                self.last_export_dir = path.parent().map(Path::to_path_buf);
                // Taken of the next frame, without the built-in file dialog.
                self.png_pending = Some(path);
                true
            }
        }
    }

    /// Saves the design (to its file, or asks where if `as_new` or it has none).
    /// Returns whether it was saved now: with the built-in dialog, a save that asks where
    /// completes later (false here).
    pub fn save(&mut self, as_new: bool) -> bool {
        self.save_then(as_new, None)
    }

    /// [`Self::save`], then `then` once the design is saved (never if the save is
    /// cancelled or fails).
    fn save_then(&mut self, as_new: bool, then: Option<PendingAction>) -> bool {
        match (&self.state.path, as_new) {
            (Some(p), false) => {
                let p = p.clone();
                self.complete(FilePurpose::SaveDesign { then }, p)
            }
            _ => self.ask_file(FilePurpose::SaveDesign { then }) == Some(true),
        }
    }

    /// Saves the design to `path`; returns whether it worked.
    pub fn save_to(&mut self, path: PathBuf) -> bool {
        match files::save_design(&path, &self.state.design) {
            Ok(()) => {
                // (An error of an earlier save or open no longer applies.)
                self.state.last_error = None;
                self.state.last_info = Some(format!("Saved {}", path.display()));
                self.state.mark_saved(path);
                // The saved file supersedes the autosave: after a crash, the autosave is
                // offered only if it was written after this save. (Not when an offer to
                // recover one is still open.)
                self.on_clean_exit();
                true
            }
            Err(e) => {
                self.state.last_error = Some(format!("{e:#}"));
                false
            }
        }
    }

    fn export(&mut self, kind: ExportKind) {
        self.ask_file(FilePurpose::Export(kind));
    }

    /// Writes the export `kind` of the model shown to `path` (a PNG on the next frame
    /// without the dialog) and says so in the banner, with the export's notes; whether it
    /// worked (or was scheduled).
    pub fn export_to(&mut self, kind: ExportKind, path: PathBuf) -> bool {
        let Some(model) = &self.state.model else {
            self.state.last_error = Some("There is no model to export".into());
            return false;
        };
        match files::export(kind, &path, &self.state.design, model, &self.state.export) {
            Ok(notes) => {
                // The model shown is exported: say so when it is not the design's own
                // position (the rulings of a crease pattern move with T).
                let at = if model.fold == 0.0 {
                    String::new()
                } else {
                    format!(
                        " (the folding motion's position T = {:.3}; Reset T exports the design at T = 0)",
                        model.fold
                    )
                };
                let notes: String = notes.iter().map(|n| format!("; note: {n}")).collect();
                self.state.last_error = None;
                self.state.last_info = Some(format!("Exported {}{at}{notes}", path.display()));
                true
            }
            Err(e) => {
                self.state.last_error = Some(format!("{e:#}"));
                false
            }
        }
    }

    /// Draws the built-in file dialog, if open, and completes its request once a file is
    /// chosen (nothing happens if it is cancelled).
    fn file_dialog_frame(&mut self, ctx: &egui::Context) {
        let Some((_, d)) = &mut self.file_dialog else {
            return;
        };
        self.dialog_drawn = true;
        match filedialog::show(ctx, d) {
            Some(Outcome::Chosen(path)) => {
                if let Some((purpose, _)) = self.file_dialog.take() {
                    self.complete(purpose, path);
                }
                ctx.request_repaint();
            }
            Some(Outcome::Cancelled) => {
                self.file_dialog = None;
                ctx.request_repaint();
            }
            None => {}
        }
    }

    fn menu_bar(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        egui::MenuBar::new().ui(ui, |ui| {
            ui.menu_button("File", |ui| {
                if ui.button("New").clicked() {
                    self.request(PendingAction::New);
                }
                if ui
                    .add(egui::Button::new("Open…").shortcut_text("Ctrl+O"))
                    .clicked()
                {
                    self.request(PendingAction::Open);
                }
                if ui
                    .add(egui::Button::new("Save").shortcut_text("Ctrl+S"))
                    .clicked()
                {
                    self.save(false);
                }
                if ui.button("Save As…").clicked() {
                    self.save(true);
                }
                ui.separator();
                if ui.button("Import P.txt…").clicked() {
                    self.ask_file(FilePurpose::ImportPrimary);
                }
                if ui
                    .button("Import bspline.txt…")
                    .on_hover_text(
                        "Replace the additional creases with those of the original system's bspline.txt",
                    )
                    .clicked()
                {
                    self.ask_file(FilePurpose::ImportCreases);
                }
                // The options stay open while they are set (the thickness field closed
                // the menu when clicked to type in); an export closes it.
                let options_stay = egui::containers::menu::MenuConfig::new()
                    .close_behavior(egui::PopupCloseBehavior::CloseOnClickOutside);
                egui::containers::menu::SubMenuButton::new("Export")
                    .config(options_stay)
                    .ui(ui, |ui| {
                        // Nothing to export without a model (but the window's screenshot):
                        // the items say so instead of an error after the file dialog.
                        let built = self.state.model.is_some();
                        for kind in ExportKind::ALL {
                            if ui
                                .add_enabled(built, egui::Button::new(kind.label()))
                                .on_disabled_hover_text(
                                    "No model to export: the design does not build (see the error)",
                                )
                                .clicked()
                            {
                                ui.close();
                                self.export(kind);
                            }
                        }
                        if ui
                            .button(SCREENSHOT_ITEM)
                            .on_hover_text("The window as it is, panels and messages included")
                            .clicked()
                        {
                            ui.close();
                            self.ask_file(FilePurpose::Screenshot);
                        }
                        ui.separator();
                        let o = &mut self.state.export;
                        ui.checkbox(&mut o.rulings, EXPORT_RULINGS)
                            .on_hover_text("Off: the cutter gets only the outline and the creases");
                        ui.checkbox(&mut o.dashed, EXPORT_DASHED).on_hover_text(
                            "Valleys dashed, mountains dash-dot (3 mm dashes, 2 mm gaps), as origami diagrams draw them",
                        );
                        export_mm_row(
                            ui,
                            EXPORT_THICKNESS,
                            &mut o.thickness_mm,
                            0.0..=curvefold_formats::mesh::MAX_THICKNESS_MM,
                            0.01,
                            "0: the sheet as a surface. More: OBJ, STL and glTF a closed solid this thick (for 3D printing)",
                        );
                        export_mm_row(
                            ui,
                            EXPORT_STROKE,
                            &mut o.stroke_mm,
                            0.001..=curvefold_formats::export::MAX_STROKE_MM,
                            0.005,
                            "0.3 mm by default; a laser cutter's driver may cut or score only hairlines (0.025 mm)",
                        );
                    });
                ui.separator();
                if ui
                    .add(egui::Button::new("Quit").shortcut_text("Ctrl+Q"))
                    .clicked()
                {
                    ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                }
            });
            ui.menu_button("Edit", |ui| {
                if ui
                    .add_enabled(
                        self.state.can_undo(),
                        egui::Button::new("Undo").shortcut_text("Ctrl+Z"),
                    )
                    .clicked()
                {
                    self.state.undo();
                }
                if ui
                    .add_enabled(
                        self.state.can_redo(),
                        egui::Button::new("Redo").shortcut_text("Ctrl+Shift+Z"),
                    )
                    .clicked()
                {
                    self.state.redo();
                }
            });
            ui.menu_button("View", |ui| {
                for (name, p) in [
                    ("Top view", ViewPreset::Top),
                    ("Front view", ViewPreset::Front),
                    ("Iso view", ViewPreset::Iso),
                ] {
                    if ui.button(name).clicked() {
                        self.set_preset(p);
                    }
                }
                if ui.button("Fit 3D view").clicked() {
                    self.state.view.fit_pending = true;
                }
                ui.checkbox(&mut self.state.view.show_rulings, "Show rulings");
            });
            ui.separator();
            let name = self.document_name();
            let dirty = if self.state.dirty { " •" } else { "" };
            ui.label(RichText::new(format!("{name}{dirty}")).strong());
        });
    }

    fn set_preset(&mut self, p: ViewPreset) {
        let (yaw, pitch) = p.angles();
        self.state.view.yaw = yaw;
        self.state.view.pitch = pitch;
        self.state.view.fit_pending = true;
    }

    /// The message line under the menu: the last error and the last message, each with its
    /// Dismiss button, on one row that is there (empty) when there is neither, so that a
    /// message coming or going never moves the panels under the pointer (a click meant for
    /// STOP as OPTIMIZE ended used to land on OPTIMIZE).
    fn banners(&mut self, ui: &mut egui::Ui) {
        egui::Panel::top("banner").show(ui, |ui| {
            ui.horizontal(|ui| {
                let err = self.state.last_error.clone();
                let info = self.state.last_info.clone();
                // Each message gets its share of the row and is cut to it (in full on
                // hover), its Dismiss button first: a long message used to run off the
                // window and take its button with it.
                let row = ui.available_width();
                let share = if err.is_some() && info.is_some() {
                    0.5
                } else {
                    1.0
                };
                let message = |ui: &mut egui::Ui, text: RichText, end: f32| {
                    let w = (ui.available_width() - (1.0 - end) * row).max(40.0);
                    ui.allocate_ui_with_layout(
                        egui::vec2(w, ui.spacing().interact_size.y),
                        egui::Layout::left_to_right(egui::Align::Center),
                        |ui| {
                            ui.set_max_width(w);
                            // A truncated label shows its full text on hover itself.
                            ui.add(egui::Label::new(text).truncate());
                        },
                    );
                };
                if let Some(err) = err {
                    if ui.small_button("Dismiss error").clicked() {
                        self.state.last_error = None;
                    }
                    let text = format!("Error: {}", crate::state::gui_words(&err));
                    message(
                        ui,
                        RichText::new(text).color(Color32::from_rgb(255, 110, 110)),
                        share,
                    );
                }
                if let Some(info) = info {
                    if ui.small_button("Dismiss").clicked() {
                        self.state.last_info = None;
                    }
                    message(ui, RichText::new(crate::state::gui_words(&info)), 1.0);
                }
                if self.state.last_error.is_none() && self.state.last_info.is_none() {
                    // The row's height without a message: a button's, not drawn.
                    ui.add_visible(false, egui::Button::new("Dismiss").small());
                }
            });
        });
    }

    fn controls(&mut self, ui: &mut egui::Ui) {
        let st = &mut self.state;
        // Narrow windows: shorter sliders, so the panel leaves the views their room.
        if ui.ctx().content_rect().width() < 1100.0 {
            ui.spacing_mut().slider_width = 70.0;
        }
        ui.horizontal(|ui| {
            if ui
                .add_enabled(st.can_undo(), egui::Button::new("Undo"))
                .clicked()
            {
                st.undo();
            }
            if ui
                .add_enabled(st.can_redo(), egui::Button::new("Redo"))
                .clicked()
            {
                st.redo();
            }
        });
        ui.separator();
        ui.heading("Primary crease");

        let mut mode = st.design.primary.control_mode;
        egui::ComboBox::from_label(CONTROL_MODE)
            .selected_text(mode_label(mode))
            .show_ui(ui, |ui| {
                for m in ControlMode::ALL {
                    ui.selectable_value(&mut mode, m, mode_label(m));
                }
            });
        if mode != st.design.primary.control_mode {
            st.set_control_mode(mode);
        }

        ui.label("PARAMETER");
        ui.horizontal(|ui| {
            let derived = st.design.primary.control_mode.derived();
            for p in Param::ALL {
                let enabled = p != derived;
                let text = if enabled {
                    param_label(p).to_string()
                } else {
                    format!("{} (derived)", param_label(p))
                };
                let r = ui.add_enabled(
                    enabled,
                    egui::Button::selectable(st.selected_param == p, text),
                );
                if r.clicked() {
                    st.selected_param = p;
                }
            }
        });

        let n = st.design.primary.control_points.len();
        let mut idx = st.selected_cp;
        ui.add(
            egui::Slider::new(&mut idx, 0..=n.saturating_sub(1))
                .text(CONTROL_POINT_INDEX)
                .custom_parser(finite_number),
        );
        st.selected_cp = idx.min(n.saturating_sub(1));

        let p = st.selected_param;
        let mut v = st.param_ui_value();
        let before = v;
        let (speed, decimals) = if p == Param::Alpha {
            (0.1, 2)
        } else {
            (0.0001, 5)
        };
        // The two number fields of each (control point, parameter) are widgets of their own:
        // egui keeps a text field's undo history by widget, and Ctrl+Z in the field brought
        // back the text typed for another control point (Enter then applied it to this one).
        // The name an unreadable entry is reported under.
        let field = format!("{} of control point {}", param_label(p), st.selected_cp);
        ui.push_id(("parameter value", st.selected_cp, param_label(p)), |ui| {
            ui.add(
                egui::Slider::new(&mut v, param_range(p))
                    .text(PARAMETER_VALUE)
                    .clamping(egui::SliderClamping::Never)
                    .custom_parser(noted_number(&field))
                    .fixed_decimals(decimals)
                    // (α, in degrees to 2 decimals, is never wider than "-90.00".)
                    .custom_formatter(move |v, _| match p {
                        Param::Alpha => format!("{v:.decimals$}"),
                        _ => in_width(v, decimals),
                    })
                    // A typed value is one edit, applied on Enter (not every keystroke: "0.02"
                    // built k = 0 on the way, and undo stepped through "0", "0.0", …).
                    .update_while_editing(false),
            );
            ui.horizontal(|ui| {
                let l = ui.label(format!("{} =", param_label(p)));
                ui.add(
                    egui::DragValue::new(&mut v)
                        .speed(speed)
                        // The design's limits (|k|, |k2D|, |τ| ≤ 1000 1/mm, |α| ≤ 90°): a typed
                        // 1e9 set k to it, and the model failed on it.
                        .range(param_limit(p))
                        .clamp_existing_to_range(false)
                        .custom_parser(noted_number(&field))
                        .max_decimals(6)
                        .update_while_editing(false)
                        .suffix(format!(" {}", param_unit(p))),
                )
                .labelled_by(l.id);
            });
        });
        if v != before && v.is_finite() {
            // Within the design's limits, from the slider's own number field too (it takes
            // any value: the slider does not clamp, so that a file's value shows as it is).
            // A value that lands on a limit says so (1e6 typed for k became 1000 silently).
            let (lo, hi) = param_limit(p).into_inner();
            let kept = v.clamp(lo, hi);
            st.set_param_ui_value(kept);
            if kept == lo || kept == hi {
                let suffix = match param_unit(p) {
                    "°" => "°".to_string(),
                    u => format!(" {u}"),
                };
                st.last_info = Some(limit_note(&field, kept, (lo, hi), &suffix));
            }
        }
        if let Some(cp) = st.design.primary.control_points.get(st.selected_cp) {
            ui.label(
                RichText::new(format!(
                    "k {:.5}  k2D {:.5}\nτ {:.5}  α {:.2}°",
                    cp.k,
                    cp.k2d,
                    cp.tau,
                    cp.alpha.to_degrees()
                ))
                .small()
                .monospace(),
            );
        }

        ui.separator();
        ui.heading("Folding motion");
        ui.horizontal(|ui| {
            let label = if st.playing { "Pause" } else { "Play" };
            if ui.button(label).clicked() {
                st.playing = !st.playing;
            }
            if ui.button("Reset T").clicked() {
                st.fold_t = 0.0;
                st.playing = false;
            }
        });
        ui.add(
            egui::Slider::new(&mut st.fold_t, -1.0..=1.0)
                .text(FOLDING_MOTION)
                .custom_parser(finite_number),
        );
        foldable_range_bar(ui, st);

        ui.separator();
        crease_controls(ui, st);

        ui.separator();
        // What an edit clamped to its field's range, said after the panel.
        let mut notes = Vec::new();
        egui::CollapsingHeader::new("Sheet, start and sampling")
            .default_open(true)
            .show(ui, |ui| {
                let d = &mut st.design;
                // Ten sheet diagonals (the design's limit): 1e9 typed was clamped to 250 km
                // and then refused as longer than that.
                let longest = (10.0 * d.sheet.width.hypot(d.sheet.height))
                    .min(limits::MAX_CREASE_LENGTH_MM);
                egui::Grid::new("geometry").num_columns(2).show(ui, |ui| {
                    drag_row(
                        ui,
                        &mut notes,
                        "sampling spacing",
                        &mut d.sampling.spacing,
                        0.05,
                        " mm",
                        limits::MIN_SPACING_MM..=50.0,
                    );
                    ui.label("refine where rulings fan");
                    ui.checkbox(&mut d.sampling.refine, "").on_hover_text(
                        "Sample the primary crease more densely where an additional crease lies in a fan of rulings \
                         (its vertices more than 2 spacings apart), so that it folds as a finer polygon; kept only \
                         where the refined model is a valid folded form",
                    );
                    ui.end_row();
                    drag_row(
                        ui,
                        &mut notes,
                        "fold-angle smoothing",
                        &mut d.sampling.smoothing,
                        0.1,
                        " mm",
                        0.0..=limits::MAX_SMOOTHING_MM,
                    );
                    drag_row(
                        ui,
                        &mut notes,
                        "crease length",
                        &mut d.primary.length,
                        0.5,
                        " mm",
                        1.0..=longest.max(1.0),
                    );
                    let (w, h) = (d.sheet.width, d.sheet.height);
                    drag_row(ui, &mut notes, "start x", &mut d.primary.start[0], 0.5, " mm", 0.0..=w);
                    drag_row(ui, &mut notes, "start y", &mut d.primary.start[1], 0.5, " mm", 0.0..=h);
                    let mut deg = d.primary.direction.to_degrees();
                    let before = deg;
                    drag_row(ui, &mut notes, "start direction", &mut deg, 0.5, "°", -360.0..=360.0);
                    if deg != before {
                        d.primary.direction = deg.to_radians();
                    }
                    drag_row(
                        ui,
                        &mut notes,
                        "sheet width",
                        &mut d.sheet.width,
                        1.0,
                        " mm",
                        1.0..=limits::MAX_SHEET_MM,
                    );
                    drag_row(
                        ui,
                        &mut notes,
                        "sheet height",
                        &mut d.sheet.height,
                        1.0,
                        " mm",
                        1.0..=limits::MAX_SHEET_MM,
                    );
                });
                // On the sheet (after it shrank), beyond the tolerance a file may use.
                let (w, h) = (d.sheet.width, d.sheet.height);
                for (x, to) in d.primary.start.iter_mut().zip([w, h]) {
                    if !(-1e-9..=to + 1e-9).contains(x) {
                        *x = x.clamp(0.0, to);
                    }
                }
            });
        if !notes.is_empty() {
            st.last_info = Some(notes.join("; "));
        }

        ui.separator();
        let metrics_top = ui.cursor().top();
        ui.heading("Metrics");
        if st.analysis_pending() {
            ui.label(RichText::new("metrics and costs: updating when the edit pauses").small());
        }
        if let Some(m) = &st.metrics {
            // The additional creases whose far sides are not closed exactly (their warnings
            // say where).
            let open: Vec<&str> = (st.model.iter())
                .flat_map(|model| &model.creases)
                .filter(|c| !c.closed)
                .map(|c| c.id.as_str())
                .collect();
            let far_sides = match (open.is_empty(), st.model.as_ref()) {
                (_, None) => "—".to_string(),
                (_, Some(model)) if model.creases.is_empty() => "no additional crease".into(),
                (true, _) => "all closed exactly".into(),
                (false, _) => format!("open: {}", open.join(", ")),
            };
            egui::Grid::new("metrics")
                .num_columns(2)
                .striped(true)
                .show(ui, |ui| {
                    let rows = [
                        ("angle-sum max", format!("{:.3e}°", m.angle_sum_max_deg)),
                        ("flatness max", format!("{:.3e} mm", m.flatness_max_mm)),
                        ("isometry max", format!("{:.3e} mm", m.isometry_max_mm)),
                        ("crossed area", format!("{:.2} mm²", m.crossed_area_mm2)),
                        (
                            "gap area",
                            if m.gap_measured {
                                format!("{:.2} mm²", m.gap_area_mm2)
                            } else {
                                "not measured".into()
                            },
                        ),
                        (
                            "plane deviation",
                            format!("{:.3e} mm", m.plane_deviation_max_mm),
                        ),
                        (
                            "crease deviation",
                            format!("{:.3e} mm", m.crease_deviation_mm),
                        ),
                        // (The primary crease's: "closure miss 0°" beside the warning that
                        // an additional crease's far side cannot be closed read as a
                        // contradiction.)
                        (
                            "primary closure miss",
                            format!("{:.3e}°", m.closure_miss_rad.to_degrees()),
                        ),
                        ("far sides", far_sides.clone()),
                        (
                            "self-intersection",
                            match m.self_intersection_at {
                                Some([x, y]) => format!("at ({x:.1}, {y:.1}) mm"),
                                None => "none".to_string(),
                            },
                        ),
                        (
                            "mesh",
                            format!("{} V, {} E, {} F", m.vertices, m.edges, m.faces),
                        ),
                    ];
                    for (k, v) in rows {
                        ui.label(k);
                        let warn = (k == "crossed area" && m.crossed_area_mm2 > 1e-3)
                            || (k == "far sides" && !open.is_empty())
                            || (k == "self-intersection" && m.self_intersection_at.is_some());
                        if warn {
                            ui.colored_label(Color32::from_rgb(255, 140, 60), v);
                        } else {
                            ui.monospace(v);
                        }
                        ui.end_row();
                    }
                });
        }
        if let Some(e) = &st.build_error {
            ui.colored_label(Color32::from_rgb(255, 110, 110), crate::state::gui_words(e));
        }
        if let Some(model) = &st.model {
            if model.diagnostics.is_empty() {
                ui.label(RichText::new("No diagnostics.").small());
            } else {
                egui::CollapsingHeader::new(format!("Diagnostics ({})", model.diagnostics.len()))
                    .default_open(true)
                    .show(ui, |ui| {
                        // In the GUI's words, wrapped to the panel; the code (for scripts and
                        // the CLI's JSON) on hover.
                        for d in &model.diagnostics {
                            let text =
                                crate::state::gui_words(&crate::view2d::upper_first(&d.message));
                            ui.add(egui::Label::new(RichText::new(text).small()).wrap())
                                .on_hover_text(format!("code: {}", d.code));
                        }
                    });
            }
        }
        // The section is the panel's last: where an edit breaks the model it shrinks to one
        // line, the scroll area's end moves up, and everything above slid down under the
        // pointer (the next click at the same place hit another field). It keeps its height
        // while the model does not build.
        // (It never shrinks: an undo that shortened the diagnostics moved the panel by a
        // line; what is left below the last line is empty panel.)
        let height = ui.cursor().top() - metrics_top;
        if height < st.metrics_height {
            ui.add_space(st.metrics_height - height);
        } else {
            st.metrics_height = height;
        }
        // The panel's last line: the program's version (a count of model rebuilds, a
        // developer's figure, used to be shown here).
        ui.label(
            RichText::new(concat!("curvefold ", env!("CARGO_PKG_VERSION")))
                .small()
                .weak(),
        );
    }

    fn prompts(&mut self, ctx: &egui::Context) {
        if let Some(path) = self.recover.clone() {
            let mut choice = None;
            let document = self.autosave.as_ref().and_then(Autosave::document);
            // Or the file an imported document was read from.
            let source = (document.is_none())
                .then(|| self.autosave.as_ref().and_then(Autosave::source))
                .flatten();
            egui::Modal::new(egui::Id::unique("recover")).show(ctx, |ui| {
                ui.heading("Recover unsaved work?");
                ui.label(format!(
                    "An autosave newer than the last clean exit exists:\n{}",
                    path.display()
                ));
                if let Some(doc) = &document {
                    ui.label(format!("It is unsaved work on {}", doc.display()));
                } else if let Some(src) = &source {
                    ui.label(format!(
                        "It is unsaved work on {} (imported)",
                        src.display()
                    ));
                }
                ui.horizontal(|ui| {
                    if ui.button("Recover").clicked() {
                        choice = Some(true);
                    }
                    if ui.button("Discard autosave").clicked() {
                        choice = Some(false);
                    }
                });
            });
            match choice {
                Some(true) => {
                    self.recover = None;
                    match files::load_design(&path) {
                        Ok(d) => {
                            // Back on its document (Save writes there), as unsaved work.
                            let doc = document.filter(|p| files::saves_back(p));
                            let info = match (&doc, &source) {
                                (Some(p), _) => {
                                    format!("Recovered the autosave of {}", p.display())
                                }
                                (None, Some(s)) => {
                                    format!("Recovered the autosave of {} (imported)", s.display())
                                }
                                (None, None) => "Recovered the autosave".into(),
                            };
                            // On the document as last saved, the recovered work one undoable
                            // edit on top: Undo goes back to the saved version.
                            let saved = (doc.as_deref())
                                .and_then(|p| files::load_design(p).ok())
                                .filter(|s| *s != d);
                            match saved {
                                Some(saved) => {
                                    // (Dirty against the saved design, clean again when
                                    // undone to it.)
                                    self.state.load(saved, doc, info);
                                    self.state.design = d;
                                    self.state.crease_ui.remember(&self.state.design);
                                    self.state.fix_selection();
                                    self.state.commit();
                                    self.state.refresh();
                                }
                                None => {
                                    let imported = doc.is_none();
                                    self.state.load(d, doc, info);
                                    if imported {
                                        // Named as it was ("NAME (imported)"); Save asks
                                        // for a file, as for the document imported.
                                        self.state.source = source.clone();
                                    }
                                    self.state.mark_unsaved();
                                }
                            }
                        }
                        Err(e) => self.state.last_error = Some(format!("{e:#}")),
                    }
                }
                Some(false) => {
                    self.recover = None;
                    self.on_clean_exit();
                }
                None => {}
            }
        }

        if self.recover.is_none() && !self.orphans.is_empty() {
            self.orphans_prompt(ctx);
        }

        // The built-in file dialog under the unsaved-changes prompt when both are open (the
        // window's close asked for while the dialog was open); one opened by the prompt's
        // Save is drawn at once.
        let drawn = self.file_dialog.is_some();
        self.file_dialog_frame(ctx);
        self.unsaved_prompt(ctx);
        self.mode_prompt(ctx);
        if !drawn {
            self.file_dialog_frame(ctx);
        }
        if self.quit_ctx_pending {
            self.quit_ctx_pending = false;
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        }
    }

    /// The offer of other windows' autosaves left by a crash ([`Autosave::orphans`]): each
    /// opens in a new window (which recovers it as its own), or they are discarded, or
    /// left for the next start.
    fn orphans_prompt(&mut self, ctx: &egui::Context) {
        let mut choice = None;
        let n = self.orphans.len();
        egui::Modal::new(egui::Id::unique("orphans")).show(ctx, |ui| {
            ui.heading(ORPHANS_HEADING);
            ui.label(if n == 1 {
                "Another window did not close cleanly; its autosave holds work not saved:"
                    .to_string()
            } else {
                format!(
                    "{n} other windows did not close cleanly; their autosaves hold work not saved:"
                )
            });
            for (a, _) in &self.orphans {
                ui.label(match a.document() {
                    Some(doc) => format!("• unsaved work on {}", doc.display()),
                    None => format!("• untitled work ({})", a.file().display()),
                });
            }
            ui.horizontal(|ui| {
                if ui.button(ORPHANS_OPEN).clicked() {
                    choice = Some(0);
                }
                if ui.button(ORPHANS_DISCARD).clicked() {
                    choice = Some(1);
                }
                if ui.button("Later").clicked() {
                    choice = Some(2);
                }
            });
        });
        let Some(choice) = choice else {
            return;
        };
        let orphans = std::mem::take(&mut self.orphans);
        match choice {
            0 => {
                // Each slot's lock let go just before the window that takes it starts.
                let failed: Vec<String> = (orphans.into_iter())
                    .filter_map(|(a, lock)| {
                        drop(lock);
                        (self.spawn_recovery)(a.slot).err().map(|e| e.to_string())
                    })
                    .collect();
                if let Some(e) = failed.first() {
                    self.state.last_error = Some(format!("cannot open a window to recover: {e}"));
                }
            }
            1 => {
                for (a, _lock) in &orphans {
                    if let Err(e) = a.mark_clean_exit() {
                        self.state.last_error = Some(format!("{e:#}"));
                    }
                }
            }
            // Offered again at the next start.
            _ => {}
        }
    }

    /// The question of a CONTROL MODE switch that would leave the design without a valid
    /// folded form ([`AppState::mode_confirm`]): switch anyway, or keep the mode.
    fn mode_prompt(&mut self, ctx: &egui::Context) {
        let Some(c) = self.state.mode_confirm.clone() else {
            return;
        };
        let mut choice = None;
        let modal = egui::Modal::new(egui::Id::unique("control-mode")).show(ctx, |ui| {
            ui.set_max_width(480.0);
            ui.heading(format!(
                "Switch to \"{}\"?",
                crate::state::mode_label(c.mode)
            ));
            ui.label(format!(
                "The design would no longer be a valid folded form: {}.",
                c.why
            ));
            ui.label(&c.info);
            ui.horizontal(|ui| {
                if ui.button("Switch anyway").clicked() {
                    choice = Some(true);
                }
                let keep = format!("Keep \"{}\"", crate::state::mode_label(c.from));
                if ui.button(keep).clicked() {
                    choice = Some(false);
                }
            });
        });
        if choice.is_none() && modal.should_close() {
            choice = Some(false);
        }
        match choice {
            Some(true) => self.state.confirm_control_mode(),
            Some(false) => {
                self.state.mode_confirm = None;
                self.state.last_info = Some(format!(
                    "CONTROL MODE: kept \"{}\"; the design is unchanged",
                    crate::state::mode_label(c.from)
                ));
            }
            None => {}
        }
    }

    /// The "Unsaved changes" prompt of a pending action: Save (then the action, once
    /// saved), Discard changes (the action), Cancel.
    fn unsaved_prompt(&mut self, ctx: &egui::Context) {
        let Some(action) = self.state.pending.clone() else {
            return;
        };
        // Nothing to ask about any more (OPTIMIZE ended while the prompt was up, its
        // result the design as it was): done.
        if !self.asks_before(&action) {
            self.state.pending = None;
            self.perform(action);
            return;
        }
        let mut choice = None;
        let (dirty, optimizing) = (self.state.dirty, self.state.crease_ui.optimizing());
        let modal = egui::Modal::new(egui::Id::unique("unsaved")).show(ctx, |ui| {
            if dirty {
                ui.heading("Unsaved changes");
                // What happens after the choice (the three prompts read alike).
                let then = match &action {
                    PendingAction::New => "before a new design is started",
                    PendingAction::Quit => "before quitting",
                    _ => "before another design is opened",
                };
                ui.label(format!(
                    "The design has changes that are not saved. Save them {then}?"
                ));
            } else {
                ui.heading("OPTIMIZE is running");
            }
            if optimizing && action == PendingAction::Quit {
                ui.label("Quitting stops OPTIMIZE: its result is lost.");
            }
            ui.horizontal(|ui| {
                if dirty && ui.button("Save").clicked() {
                    choice = Some(0);
                }
                let go = if dirty { "Discard changes" } else { "Quit" };
                if ui.button(go).clicked() {
                    choice = Some(1);
                }
                if ui.button("Cancel").clicked() {
                    choice = Some(2);
                }
            });
        });
        if choice.is_none() && modal.should_close() {
            choice = Some(2);
        }
        match choice {
            Some(0) => {
                self.state.pending = None;
                // With the built-in dialog the save, and so the action, may complete later.
                self.save_then(false, Some(action));
            }
            Some(1) => {
                self.state.pending = None;
                self.perform(action);
            }
            Some(2) => self.state.pending = None,
            _ => {}
        }
    }

    fn autosave_tick(&mut self, ctx: &egui::Context) {
        let Some(a) = &self.autosave else {
            return;
        };
        if self.screenshot.is_some() {
            return;
        }
        let now = ctx.input(|i| i.time);
        if !self.state.dirty {
            // Back to what is saved (an undo, RESET) after an autosave: the autosave is no
            // work to recover after a crash any more (it was offered, of a design the same
            // as its file).
            if self.autosaved.take().is_some() {
                self.on_clean_exit();
            }
            return;
        }
        if self.autosaved.as_ref() == Some(&self.state.design) {
            return;
        }
        let due = self
            .last_autosave
            .is_none_or(|t| now - t >= AUTOSAVE_INTERVAL.as_secs_f64());
        if due {
            self.last_autosave = Some(now);
            let (path, source) = (self.state.path.as_deref(), self.state.source.as_deref());
            match a.write(&self.state.design, path, source) {
                Ok(()) => self.autosaved = Some(self.state.design.clone()),
                Err(e) => self.state.last_error = Some(format!("autosave failed: {e:#}")),
            }
        } else {
            ctx.request_repaint_after(AUTOSAVE_INTERVAL);
        }
    }

    fn png_tick(&mut self, ctx: &egui::Context) {
        if self.dialog_drawn && self.png_pending.is_some() {
            // The screenshot is of the next frame, without the built-in file dialog.
            ctx.request_repaint();
        } else if let Some(path) = self.png_pending.take() {
            ctx.request_repaint();
            let slot = self.png_export.clone();
            let c = ctx.clone();
            ctx.request_screenshot(move |img| {
                let r = files::save_png(&path, &img)
                    .map(|()| path.clone())
                    .map_err(|e| format!("{e:#}"));
                if let Ok(mut s) = slot.lock() {
                    *s = Some(r);
                }
                c.request_repaint();
            });
        }
        let done = self.png_export.lock().ok().and_then(|mut s| s.take());
        match done {
            Some(Ok(p)) => {
                self.state.last_error = None;
                self.state.last_info = Some(format!(
                    "Saved a screenshot of the window as {}",
                    p.display()
                ));
            }
            Some(Err(e)) => self.state.last_error = Some(e),
            None => {}
        }
    }

    fn screenshot_tick(&mut self, ctx: &egui::Context) {
        let Some(job) = &mut self.screenshot else {
            return;
        };
        ctx.request_repaint();
        job.frames += 1;
        if !job.requested && job.frames >= 10 && ctx.input(|i| i.time) > 0.5 {
            job.requested = true;
            let slot = job.done.clone();
            let path = job.path.clone();
            let c = ctx.clone();
            ctx.request_screenshot(move |img| {
                let r = files::save_png(&path, &img).map_err(|e| format!("{e:#}"));
                if let Ok(mut s) = slot.lock() {
                    *s = Some(r);
                }
                c.request_repaint();
            });
        }
        let done = job.done.lock().ok().and_then(|mut s| s.take());
        if let Some(r) = done {
            match r {
                Ok(()) => eprintln!("curvefold-gui: saved screenshot {}", job.path.display()),
                Err(e) => eprintln!("curvefold-gui: screenshot failed: {e}"),
            }
            self.allow_close = true;
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        }
    }
}

/// The foldable range under the FOLDING MOTION slider: the valid interval of T in green
/// on a bar as wide as the slider's rail, the current T, and its bounds as text.
fn foldable_range_bar(ui: &mut egui::Ui, st: &AppState) {
    let w = ui.spacing().slider_width;
    let h = ui.spacing().interact_size.y;
    let (rect, bar) = ui.allocate_exact_size(egui::vec2(w, 8.0), egui::Sense::hover());
    // Same inset as the slider's handle travel.
    let inset = h / 2.5;
    let x = |t: f64| {
        let u = ((t.clamp(-1.0, 1.0) + 1.0) / 2.0) as f32;
        rect.left() + inset + u * (rect.width() - 2.0 * inset)
    };
    let p = ui.painter();
    p.rect_filled(rect, 2.0, Color32::from_rgb(120, 50, 50));
    let current = st.crease_ui.range_for(&st.design);
    if let Some(r) = current.or(st.crease_ui.last_range()) {
        let col = if current.is_some() {
            Color32::from_rgb(60, 190, 90)
        } else {
            Color32::from_rgb(90, 120, 95)
        };
        // At least 3 px wide: a range of a hundredth of T (fig10d folds to 0.005) was
        // narrower than a pixel, and the bar looked all red.
        let (lo, hi) = (x(r.fold_min), x(r.fold_max));
        let grow = ((3.0 - (hi - lo)) / 2.0).max(0.0);
        if r.fold_max > r.fold_min {
            let band = egui::Rect::from_x_y_ranges((lo - grow)..=(hi + grow), rect.y_range());
            p.rect_filled(band, 1.0, col);
        }
    }
    p.line_segment(
        [
            egui::pos2(x(st.fold_t), rect.top() - 2.0),
            egui::pos2(x(st.fold_t), rect.bottom() + 2.0),
        ],
        egui::Stroke::new(2.0, Color32::WHITE),
    );
    let text = match current {
        Some(r) if r.fold_min == r.fold_max => format!(
            "foldable T: none, the design is not valid: {}",
            r.limited_max.describe()
        ),
        Some(r) => {
            let (lo, hi) = r.rounded(3);
            format!("foldable T = {lo:.3} .. {hi:.3}")
        }
        None if st.crease_ui.range_running() => "foldable T: computing…".to_string(),
        None => "foldable T: not computed".to_string(),
    };
    // A design that folds but cannot be unfolded to the flat sheet cannot be made from one
    // (an edit, a RESTRICT drag or OPTIMIZE without its range kept can lead there).
    let not_flat = current.is_some_and(|r| r.design_invalid().is_none() && !r.unfolds_to_flat());
    let text = if not_flat {
        format!("{text} · {NOT_FROM_FLAT}")
    } else {
        text
    };
    // One line whatever it says (a long reason wrapped to more, and the controls below
    // moved as the range came and went); in full on hover. At the body's size: in the small
    // style (about 7 pixels high) the range the design folds over was hard to read.
    let rich = RichText::new(text.clone());
    let label = ui.add(
        egui::Label::new(if not_flat {
            rich.color(Color32::from_rgb(255, 170, 60))
        } else {
            rich
        })
        .truncate(),
    );
    let hover = match current {
        Some(r) => format!(
            "{text}\nunfolding ends at {}\nfolding ends at {}",
            r.limited_min.describe(),
            r.limited_max.describe()
        ),
        None => text,
    };
    // The bar and its line say the same on hover.
    bar.on_hover_text(hover.clone());
    label.on_hover_text(hover);
}

/// The "Additional creases" section of the control panel.
fn crease_controls(ui: &mut egui::Ui, st: &mut AppState) {
    use crate::creases::{cost_label, cost_ui, method_label};
    use curvefold_engine::adjust::{CostKind, Method};
    ui.heading("Additional creases");
    let running = st.crease_ui.optimizing();
    ui.horizontal(|ui| {
        let mut fold = st.crease_ui.fold_mode;
        if ui
            .checkbox(&mut fold, FOLD)
            .on_hover_text("Drag on the crease pattern to draw a new crease")
            .changed()
        {
            st.set_fold_mode(fold);
        }
        let mut trim = st.crease_ui.trim_mode;
        if ui
            .checkbox(&mut trim, TRIM)
            .on_hover_text("Drag across the crease pattern to cut the sheet (Fig. 8)")
            .changed()
        {
            st.set_trim_mode(trim);
        }
        if ui
            .checkbox(&mut st.crease_ui.restrict, RESTRICT)
            .on_hover_text("Refuse control-point moves that raise the selected cost")
            .changed()
        {
            // A refusal's note is about the drag it refused, under RESTRICT.
            st.crease_ui.note = None;
        }
    });
    let n = st.design.creases.len();
    let sel = st.crease_ui.selected;
    let name = |k: usize| {
        st.design
            .creases
            .get(k)
            .map_or("none".to_string(), |c| format!("{k}: {}", c.id))
    };
    let mut new_sel = sel;
    ui.add_enabled_ui(n > 0, |ui| {
        egui::ComboBox::from_label(CREASE_INDEX)
            .selected_text(name(sel))
            .show_ui(ui, |ui| {
                for k in 0..n {
                    ui.selectable_value(&mut new_sel, k, name(k));
                }
            });
    });
    st.crease_ui.selected = new_sel.min(n.saturating_sub(1));
    let mut kind = st.crease_ui.cost_kind;
    egui::ComboBox::from_label(COST_FUNCTION)
        .selected_text(cost_label(kind))
        .show_ui(ui, |ui| {
            for k in [CostKind::Torsion, CostKind::Angle, CostKind::Area] {
                ui.selectable_value(&mut kind, k, cost_label(k));
            }
        });
    st.crease_ui.cost_kind = kind;
    // Shared by RESTRICT and OPTIMIZE, as the cost is.
    ui.add_enabled(
        !running,
        egui::Checkbox::new(&mut st.crease_ui.keep_range, KEEP_RANGE),
    )
    .on_hover_text(
        "RESTRICT and OPTIMIZE take a move only where the design still folds and unfolds \
         at least as far as before (to 4 decimals of T; for a drag, as far as at its start). \
         Off, a lower torsion or angle cost often costs the unfolding to the flat sheet.",
    );

    let k = st.crease_ui.selected;
    let costs = st.crease_ui.costs_of(k);
    // The three rows stay while the model does not build ("—"): collapsed to one line, they
    // moved ADD, OPTIMIZE and everything below them by ~56 points under the pointer.
    if n > 0 {
        egui::Grid::new("crease_costs")
            .num_columns(2)
            .striped(true)
            .show(ui, |ui| {
                for ck in [CostKind::Torsion, CostKind::Angle, CostKind::Area] {
                    let name = match ck {
                        CostKind::Torsion => "torsion cost (3.13)",
                        CostKind::Angle => "angle cost (3.14)",
                        CostKind::Area => "crossed area (strip, T = 0)",
                    };
                    let text = RichText::new(
                        costs
                            .as_ref()
                            .map_or("—".into(), |c| cost_ui(ck, c.get(ck))),
                    )
                    .monospace();
                    let tip = match ck {
                        CostKind::Torsion => {
                            "|τ of the primary crease − τ of this crease| (eq. 3.13), its mean \
                             over the crease's length: each vertex weighs its share of the \
                             crease (the paper's mean over the vertices where they are evenly \
                             spaced)"
                        }
                        CostKind::Angle => {
                            "|β near − β far|, the difference of the ruling angles on the \
                             crease's two sides (eq. 3.14), its mean over the crease's length \
                             as for the torsion cost"
                        }
                        CostKind::Area => {
                            "the area of this crease's far strip that its rulings cover twice \
                             (where they cross) on the flat sheet"
                        }
                    };
                    let value = if ck == kind {
                        ui.label(RichText::new(name).strong()).on_hover_text(tip);
                        ui.label(text.strong())
                    } else {
                        ui.label(name).on_hover_text(tip);
                        ui.label(text)
                    };
                    if costs.is_none() {
                        value.on_hover_text("not available: the model does not build");
                    }
                    ui.end_row();
                }
            });
    } else {
        ui.label(RichText::new("No additional crease: ADD, then draw one.").small());
    }

    ui.horizontal(|ui| {
        if ui
            .add_enabled(!running, egui::Button::new(ADD))
            .on_hover_text("FOLD mode: draw a crease on the sheet")
            .clicked()
        {
            st.set_fold_mode(true);
        }
        if ui
            .add_enabled(!running && n > 0, egui::Button::new(REMOVE))
            .clicked()
        {
            st.remove_selected_crease();
        }
        let can_reset = st
            .design
            .creases
            .get(k)
            .and_then(|c| {
                st.crease_ui
                    .originals
                    .get(&c.id)
                    .map(|o| *o != c.control_points)
            })
            .unwrap_or(false);
        if ui
            .add_enabled(!running && can_reset, egui::Button::new(RESET))
            .on_hover_text("Restore the control points as drawn or loaded")
            .clicked()
        {
            st.reset_selected_crease();
        }
    });
    if ui
        .add_enabled(!running && n > 0, egui::Button::new(OPTIMIZE))
        .clicked()
    {
        st.start_optimize();
    }
    // The method on its own row: beside OPTIMIZE its label was cut to "metho".
    ui.horizontal(|ui| {
        let mut m = st.crease_ui.method;
        ui.add_enabled_ui(!running, |ui| {
            egui::ComboBox::from_label("method")
                .selected_text(method_label(m))
                .show_ui(ui, |ui| {
                    for mm in [Method::Search, Method::Best] {
                        ui.selectable_value(&mut m, mm, method_label(mm));
                    }
                });
        });
        st.crease_ui.method = m;
    });
    ui.horizontal(|ui| {
        let l = ui.label("max evaluations");
        let (before, limits) = (st.crease_ui.max_evals, (1, 100_000));
        let r = ui
            .add_enabled(
                !running,
                egui::DragValue::new(&mut st.crease_ui.max_evals)
                    .range(limits.0..=limits.1)
                    .custom_parser(finite_number),
            )
            .labelled_by(l.id);
        let now = st.crease_ui.max_evals;
        if r.changed() && now != before && (now == limits.0 || now == limits.1) {
            let lim = (limits.0 as f64, limits.1 as f64);
            st.last_info = Some(limit_note("max evaluations", now as f64, lim, ""));
        }
    });
    if let Some(job) = &st.crease_ui.optimize {
        let (evals, best) = job.progress();
        let mut stop = false;
        ui.horizontal(|ui| {
            // STOP first: it stays where it is while the text beside it changes width.
            stop = ui.button(STOP).clicked();
            ui.spinner();
            // (A cost with OPTIMIZE's penalty: the search has not yet found a design whose
            // far side closes and whose folded sheet does not pass through itself.)
            use curvefold_engine::adjust::{OPEN_PENALTY, THROUGH_PENALTY};
            let penalised = best >= OPEN_PENALTY.min(THROUGH_PENALTY);
            let best = if best.is_finite() {
                cost_ui(job.kind, best)
            } else {
                "—".into()
            };
            let evaluations = crate::creases::evaluations(evals);
            // One line, truncated to the panel (in full on hover): a longer label widened
            // the resizable panel to ~590 points, and it stayed so after the search.
            if job.kind == CostKind::Area {
                // The search steers by an upper bound of the crossed area (engine `adjust`).
                ui.add(egui::Label::new(format!("{evaluations}, search measure {best}")).truncate())
                    .on_hover_text(
                        "The area measure the search steers by: an upper bound of the crossed area, zero where it is. \
                         The design returned is the one on the search's way with the least exact crossed area \
                         (one whose far side closes and whose folded sheet does not pass through itself preferred).",
                    );
            } else {
                let text = if penalised {
                    format!("{evaluations}, no design yet whose far side closes and that does not pass through itself")
                } else {
                    format!("{evaluations}, search at {best}")
                };
                ui.add(egui::Label::new(text.clone()).truncate().show_tooltip_when_elided(false)).on_hover_text(format!("{text}. ") + 
                    "Where the search under way stands (\"best\": the paper's search, then the pattern search, each from the start). \
                     The design returned is chosen at the end: the better of the searches, keeping the foldable range where that is \
                     asked, one whose folded sheet does not pass through itself preferred; so it can differ from this.",
                );
            }
        });
        if stop {
            st.stop_optimize();
        }
    }
    // The note of a FOLD, TRIM or RESTRICT drag (shown over the crease pattern too, where
    // the drag is): always one line, empty without a note, in full on hover. Shown as it
    // came, it came and went with a drag's steps, wrapped to two or three lines, and moved
    // every control below it.
    let note = st.crease_ui.note.clone().unwrap_or_default();
    let label = ui.add(
        egui::Label::new(RichText::new(note.clone()).color(Color32::from_rgb(255, 170, 60)))
            .truncate(),
    );
    if !note.is_empty() {
        label.on_hover_text(note);
    }
    ui.horizontal(|ui| {
        let n = st.design.trims.len();
        if ui
            .add_enabled(!running && n > 0, egui::Button::new(REMOVE_TRIM))
            .on_hover_text("Remove the last trim curve")
            .clicked()
        {
            st.remove_last_trim();
        }
        let text = match (n, &st.model) {
            (0, _) => "no trim".to_string(),
            (n, Some(m)) => format!(
                "{n} trim{}, sheet left {:.0} mm²",
                if n == 1 { "" } else { "s" },
                crate::trims::sheet_left(m)
            ),
            (n, None) => format!("{n} trim{}", if n == 1 { "" } else { "s" }),
        };
        ui.label(RichText::new(text).small());
    });
    let mut remove = None;
    for (i, t) in st.design.trims.iter().enumerate() {
        ui.horizontal(|ui| {
            let label = crate::trims::remove_trim_label(i);
            if ui
                .add_enabled(!running, egui::Button::new(label).small())
                .on_hover_text("Remove this trim curve (undoable)")
                .clicked()
            {
                remove = Some(i);
            }
            ui.label(RichText::new(crate::trims::trim_summary(i, t)).small());
        });
    }
    if let Some(i) = remove {
        st.remove_trim(i);
    }
}

/// Heading of the offer of other windows' autosaves ([`Autosave::orphans`]).
pub const ORPHANS_HEADING: &str = "Recover the work of other windows?";
/// Its button that opens each in a new window.
pub const ORPHANS_OPEN: &str = "Open each in a new window";
/// Its button that discards them.
pub const ORPHANS_DISCARD: &str = "Discard their autosaves";

/// Starts `curvefold-gui --recover-slot slot`: a new window that recovers that autosave.
fn spawn_recovery_window(slot: usize) -> std::io::Result<()> {
    let mut child = std::process::Command::new(std::env::current_exe()?)
        .arg("--recover-slot")
        .arg(slot.to_string())
        .spawn()?;
    // Reaped when it ends (no zombie while this window runs).
    std::thread::spawn(move || child.wait());
    Ok(())
}

/// A typed number, as egui reads it (spaces ignored, "−" for "-"), if it is finite: "nan"
/// and "inf" are no edit (a bounded field clamped NaN to its maximum: T became 1, the
/// spacing 50 mm).
pub fn finite_number(text: &str) -> Option<f64> {
    let text: String = (text.chars())
        .filter(|c| !c.is_whitespace())
        .map(|c| if c == '−' { '-' } else { c })
        .collect();
    text.parse::<f64>().ok().filter(|v| v.is_finite())
}

thread_local! {
    /// The field (its label) and the text a [`noted_number`] parser could not read, until
    /// the frame says so.
    static NOT_A_NUMBER: std::cell::RefCell<Option<(String, String)>> = const { std::cell::RefCell::new(None) };
}

/// [`finite_number`] for the field labelled `field`, for the fields that read their text
/// once, when it is entered (`update_while_editing(false)`): text that is no finite number is
/// kept with the field's label for [`not_a_number`] to report (the field keeps its value;
/// "abc" or "nan" typed was dropped without a word, and then reported without saying which
/// field).
pub fn noted_number(field: &str) -> impl Fn(&str) -> Option<f64> + '_ {
    move |text: &str| {
        let v = finite_number(text);
        if v.is_none() && !text.trim().is_empty() {
            NOT_A_NUMBER
                .with(|n| *n.borrow_mut() = Some((field.to_string(), text.trim().to_string())));
        }
        v
    }
}

/// The field and the text a [`noted_number`] parser could not read since the last call,
/// if any.
pub fn not_a_number() -> Option<(String, String)> {
    NOT_A_NUMBER.with(|n| n.borrow_mut().take())
}

/// A length (mm) of the Export menu: `label`, then its field within `range`, `hover` on it.
fn export_mm_row(
    ui: &mut egui::Ui,
    label: &str,
    v: &mut f64,
    range: std::ops::RangeInclusive<f64>,
    speed: f64,
    hover: &str,
) {
    ui.horizontal(|ui| {
        let l = ui.label(label);
        ui.add(
            egui::DragValue::new(v)
                .range(range)
                .speed(speed)
                .max_decimals(3)
                .custom_parser(finite_number)
                .suffix(" mm"),
        )
        .labelled_by(l.id)
        .on_hover_text(hover);
    });
}

/// A number field of the geometry grid: `label`, then its field within `range` (said on
/// hover). An edit beyond the range is clamped to it (0.01 mm typed as the spacing becomes
/// 0.1 mm, 1e9 as the crease length ten sheet diagonals): an edit that lands on an end of
/// the range adds a line saying so to `notes`, for the message bar (a clamp was silent).
fn drag_row(
    ui: &mut egui::Ui,
    notes: &mut Vec<String>,
    label: &str,
    v: &mut f64,
    speed: f64,
    suffix: &str,
    range: std::ops::RangeInclusive<f64>,
) {
    let l = ui.label(label);
    let (lo, hi) = (*range.start(), *range.end());
    let said = format!("{} to {}{suffix}", short_number(lo), short_number(hi));
    let before = *v;
    let r = ui
        .add(
            egui::DragValue::new(v)
                .speed(speed)
                .range(range)
                // A value outside the range comes from a file: shown as it is (clamping it here
                // would change the design just by showing it); only edits are clamped.
                .clamp_existing_to_range(false)
                .custom_parser(noted_number(label))
                .max_decimals(4)
                .update_while_editing(false)
                .suffix(suffix),
        )
        .labelled_by(l.id)
        .on_hover_text(&said);
    if r.changed() && *v != before && (*v == lo || *v == hi) {
        notes.push(limit_note(label, *v, (lo, hi), suffix));
    }
    ui.end_row();
}

/// `v` with `decimals` decimals below 10 in magnitude, and one fewer for each further digit
/// before the point and for a minus sign there (at least one): no wider than a value below
/// 10, so that the control panel keeps its width ("1000.00000" for k = 1000 1/mm widened it
/// by 24 points for good, and cut its labels at its edge).
fn in_width(v: f64, decimals: usize) -> String {
    let digits = if v.abs() >= 10.0 {
        v.abs().log10().floor() as usize + usize::from(v < 0.0)
    } else {
        0
    };
    let d = decimals.saturating_sub(digits).max(decimals.min(1));
    format!("{v:.d$}")
}

/// The message for an edit of the field `field` that landed on an end of its limits
/// `(lo, hi)`: `v` with the field's `suffix` (its unit, with the space before it).
fn limit_note(field: &str, v: f64, (lo, hi): (f64, f64), suffix: &str) -> String {
    let end = if v == lo { "least" } else { "most" };
    format!(
        "{field}: {}{suffix}, the {end} it can be ({} to {}{suffix})",
        short_number(v),
        short_number(lo),
        short_number(hi)
    )
}

/// `v` as the geometry grid shows it: up to 4 decimals, without trailing zeros.
fn short_number(v: f64) -> String {
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_string()
}

impl eframe::App for CurvefoldApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        CurvefoldApp::ui(self, ui);
    }

    fn on_exit(&mut self, _gl: Option<&eframe::glow::Context>) {
        self.on_clean_exit();
    }
}
