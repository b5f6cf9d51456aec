//! The built-in file dialog, for desktops where the system's is not available
//! ([`crate::portal`]).
//!
//! A modal egui window that the app draws every frame while a file is being chosen
//! ([`show`]); its state, and everything it decides (the listing, where a typed name
//! points, whether a choice is acceptable), is the [`FileDialog`] value, apart from the
//! drawing. It shows the current folder (an editable path and an "Up" button), its
//! sub-folders and the files with the purpose's extensions (hidden files hidden, see
//! [`list_dir`]), and a file name field:
//!
//! - clicking a folder enters it; clicking a file puts its name in the name field;
//!   double-clicking a file chooses it (double-clicking a folder enters it, and only
//!   that);
//! - the name is taken relative to the current folder (an absolute path as it is; a name
//!   with separators, such as `sub/x.json` or `../x.json`, from the folder); a name that is
//!   a folder enters it;
//! - OK (or Enter) chooses, Cancel (or Escape) cancels;
//! - to open, the name must be an existing file; to save, its folder must exist, a name
//!   without an extension gets the dialog's, and an existing file is replaced only after
//!   "Replace" is answered to "Replace it?" in the dialog.
//!
//! Problems (a folder that cannot be read, a file that does not exist …) are shown in the
//! dialog, which stays open.

use egui::{Color32, RichText};
use std::ffi::OsString;
use std::path::{Component, Path, PathBuf};

/// The line under the title that says why this dialog is shown.
pub const NOT_AVAILABLE: &str =
    "The system file dialog is not available, so the file is chosen here.";
/// Label of the current-folder path field.
pub const FOLDER: &str = "Folder";
/// Label of the button that goes to the parent folder.
pub const UP: &str = "Up";
/// Label of the file name field.
pub const FILE_NAME: &str = "File name";
/// Label of the button that chooses the file.
pub const OK: &str = "OK";
/// Label of the button that closes the dialog without a file.
pub const CANCEL: &str = "Cancel";
/// Label of the button that confirms replacing an existing file.
pub const REPLACE: &str = "Replace";
/// Label of the button that declines replacing an existing file.
pub const DONT_REPLACE: &str = "Don't replace";

/// What the file is chosen for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// An existing file, to read.
    Open,
    /// A file to write (new, or replaced after confirmation).
    Save,
}

/// A folder or file in the listing.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Entry {
    /// Its name in the folder.
    pub name: OsString,
    /// Its name as shown (lossy where the name is not UTF-8).
    pub label: String,
    /// Whether it is a folder (or a link to one).
    pub is_dir: bool,
}

/// Whether `name` ends with one of `extensions` (without the dot, case-insensitive); any
/// name when `extensions` is empty.
pub fn has_extension(name: &Path, extensions: &[String]) -> bool {
    extensions.is_empty()
        || name
            .extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| extensions.iter().any(|x| x.eq_ignore_ascii_case(e)))
}

/// The sub-folders of `dir`, then its files whose names end with one of `extensions`
/// (all files when it is empty), each group sorted by name case-insensitively. Hidden
/// entries (names starting with `.`) are left out, and so are entries whose type cannot be
/// read.
pub fn list_dir(dir: &Path, extensions: &[String]) -> std::io::Result<Vec<Entry>> {
    let mut entries = Vec::new();
    for e in std::fs::read_dir(dir)? {
        let Ok(e) = e else { continue };
        let name = e.file_name();
        let label = name.to_string_lossy().into_owned();
        if label.starts_with('.') {
            continue;
        }
        // Through links: a link to a folder is entered like a folder.
        let Ok(meta) = std::fs::metadata(e.path()) else {
            continue;
        };
        let is_dir = meta.is_dir();
        if !is_dir && !has_extension(Path::new(&name), extensions) {
            continue;
        }
        entries.push(Entry {
            name,
            label,
            is_dir,
        });
    }
    entries.sort_by(|a, b| {
        (!a.is_dir, a.label.to_lowercase(), &a.label).cmp(&(
            !b.is_dir,
            b.label.to_lowercase(),
            &b.label,
        ))
    });
    Ok(entries)
}

/// `p` without `.` and `..` components, resolved by the file system when it exists (a
/// `..` after a link is the link target's parent), else lexically.
fn clean(p: PathBuf) -> PathBuf {
    if !p
        .components()
        .any(|c| matches!(c, Component::CurDir | Component::ParentDir))
    {
        return p;
    }
    if let Ok(c) = std::fs::canonicalize(&p) {
        return c;
    }
    let mut out = PathBuf::new();
    for c in p.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                out.pop();
            }
            c => out.push(c),
        }
    }
    out
}

/// The folder a dialog starts in: `hint` (made absolute) when it is a folder, else the
/// current working directory.
pub fn start_dir(hint: Option<&Path>) -> PathBuf {
    let cwd = std::env::current_dir().unwrap_or_else(|_| PathBuf::from("/"));
    match hint {
        Some(h) if h.is_dir() => clean(cwd.join(h)),
        _ => cwd,
    }
}

/// How a dialog ended.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// This file was chosen.
    Chosen(PathBuf),
    /// The dialog was cancelled.
    Cancelled,
}

/// The state of a built-in file dialog.
#[derive(Clone, Debug)]
pub struct FileDialog {
    /// Open or save.
    pub mode: Mode,
    /// The title ("Open design", "Export SVG" …).
    pub title: String,
    /// What the listed files are ("curvefold design (.json)").
    pub filter: String,
    /// The extensions of the listed files, without the dot (empty: all files). The first
    /// is added to a saved name typed without an extension.
    pub extensions: Vec<String>,
    /// The current folder.
    pub dir: PathBuf,
    /// The folder field's text (the current folder until edited).
    pub dir_text: String,
    /// The file name field's text.
    pub name: String,
    /// The name put in the field by a click on a file, with its exact file name.
    picked: Option<(String, OsString)>,
    /// The current folder's entries, or why they cannot be read.
    pub listing: Result<Vec<Entry>, String>,
    /// The last problem, shown in the dialog.
    pub error: Option<String>,
    /// An existing file waiting for the answer to "Replace it?".
    pub replace: Option<PathBuf>,
    /// The name a save starts with, put back after a folder typed in the name field is
    /// entered.
    suggested: String,
    /// The name field takes the keyboard on the next frame.
    focus_name: bool,
}

impl FileDialog {
    fn new(mode: Mode, title: &str, filter: &str, extensions: &[&str], dir: PathBuf) -> Self {
        let mut d = Self {
            mode,
            title: title.into(),
            filter: filter.into(),
            extensions: extensions.iter().map(|e| e.to_string()).collect(),
            dir: PathBuf::new(),
            dir_text: String::new(),
            name: String::new(),
            picked: None,
            listing: Ok(Vec::new()),
            error: None,
            replace: None,
            suggested: String::new(),
            focus_name: true,
        };
        d.enter(&dir);
        d
    }

    /// A dialog that chooses an existing file among those with `extensions` (empty: any),
    /// starting in `dir`.
    pub fn open(title: &str, filter: &str, extensions: &[&str], dir: PathBuf) -> Self {
        Self::new(Mode::Open, title, filter, extensions, dir)
    }

    /// A dialog that chooses where to write a `.extension` file, starting in `dir` with
    /// `name` in the name field.
    pub fn save(title: &str, filter: &str, extension: &str, dir: PathBuf, name: &str) -> Self {
        let mut d = Self::new(Mode::Save, title, filter, &[extension], dir);
        d.name = name.into();
        d.suggested = name.into();
        d
    }

    /// Makes `dir` (relative: to the current folder) the current folder and lists it; a
    /// folder that cannot be read is shown with the reason.
    pub fn enter(&mut self, dir: &Path) {
        self.dir = clean(self.dir.join(dir));
        self.dir_text = self.dir.display().to_string();
        self.refresh();
    }

    /// Lists the current folder again.
    pub fn refresh(&mut self) {
        self.error = None;
        self.replace = None;
        self.listing = list_dir(&self.dir, &self.extensions)
            .map_err(|e| format!("Cannot read the folder {}: {e}", self.dir.display()));
    }

    /// Goes to the parent folder (none above the root).
    pub fn up(&mut self) {
        if let Some(p) = self.dir.parent().map(Path::to_path_buf) {
            self.enter(&p);
        }
    }

    /// Goes to the folder typed in the folder field; one that is not a folder is an error
    /// (and the current folder stays).
    pub fn go_to_typed_folder(&mut self) {
        let text = self.dir_text.trim();
        let p = self.dir.join(text);
        if !text.is_empty() && p.is_dir() {
            self.enter(&p);
        } else {
            self.error = Some(format!("{text:?} is not a folder"));
        }
    }

    /// A click on the entry `i` of the listing: a folder is entered, a file's name goes to
    /// the name field.
    pub fn click(&mut self, i: usize) {
        let Some(e) = self.listing.as_ref().ok().and_then(|l| l.get(i)).cloned() else {
            return;
        };
        if e.is_dir {
            let p = self.dir.join(&e.name);
            self.enter(&p);
        } else {
            self.set_name(e.label.clone());
            self.picked = Some((e.label, e.name));
        }
    }

    /// The second click of a double click on the entry `i` (the first was a
    /// [`FileDialog::click`]): the file that the first click picked is chosen
    /// ([`FileDialog::accept`]). Anything else is ignored: after a first click that entered
    /// a folder, the second lands on whatever the new folder lists there.
    pub fn double_click(&mut self, i: usize) -> Option<PathBuf> {
        let entry = (self.listing.as_ref().ok()).and_then(|l| l.get(i));
        let picked = entry.is_some_and(|e| {
            !e.is_dir
                && self
                    .picked
                    .as_ref()
                    .is_some_and(|(label, name)| *name == e.name && *label == self.name)
        });
        if picked { self.accept() } else { None }
    }

    /// Sets the name field (as typing does: clears the error and the replace question).
    pub fn set_name(&mut self, name: String) {
        self.name = name;
        self.name_edited();
    }

    fn name_edited(&mut self) {
        self.error = None;
        self.replace = None;
        self.picked = None;
    }

    /// Where the name field points: relative to the current folder (an absolute path as
    /// it is); with the extension added when saving a name that has none. `None` for an
    /// empty name.
    pub fn target(&self) -> Option<PathBuf> {
        let text = self.name.trim();
        if text.is_empty() {
            return None;
        }
        let mut p = match &self.picked {
            // The exact (possibly not UTF-8) name of the file clicked.
            Some((label, name)) if label == &self.name => self.dir.join(name),
            _ => self.dir.join(text),
        };
        if self.mode == Mode::Save
            && p.extension().is_none()
            && !p.is_dir()
            && let Some(ext) = self.extensions.first()
        {
            p.set_extension(ext);
        }
        Some(p)
    }

    /// OK: the chosen file, or `None` with the dialog still open (a folder typed in the
    /// name field is entered; a problem is in [`FileDialog::error`]; an existing file to
    /// save over waits in [`FileDialog::replace`] for [`FileDialog::confirm_replace`]).
    pub fn accept(&mut self) -> Option<PathBuf> {
        // OK with no name in a folder of the original system's files opens the folder
        // (its P.txt with its bspline.txt), as the command line does: the folder could only
        // be entered, and its P.txt opened alone.
        if self.mode == Mode::Open
            && self.name.trim().is_empty()
            && self.dir.join("P.txt").is_file()
        {
            return Some(self.dir.clone());
        }
        let Some(p) = self.target() else {
            self.error = Some(match self.mode {
                Mode::Open => "Choose a file, or type its name".into(),
                Mode::Save => "Type a file name".into(),
            });
            return None;
        };
        if p.is_dir() {
            self.enter(&p);
            self.name = match self.mode {
                Mode::Open => String::new(),
                Mode::Save => self.suggested.clone(),
            };
            self.picked = None;
            return None;
        }
        match self.mode {
            Mode::Open if p.is_file() => Some(p),
            Mode::Open if p.exists() => {
                self.error = Some(format!("{} is not a file", p.display()));
                None
            }
            Mode::Open => {
                self.error = Some(format!("{} does not exist", p.display()));
                None
            }
            Mode::Save => {
                let folder = p.parent().filter(|f| !f.as_os_str().is_empty());
                if let Some(f) = folder.filter(|f| !f.is_dir()) {
                    self.error = Some(format!("The folder {} does not exist", f.display()));
                    return None;
                }
                if p.exists() {
                    // Replaced only with the answer to the question ([`confirm_replace`]).
                    self.replace = Some(p);
                    return None;
                }
                Some(p)
            }
        }
    }

    /// "Replace": the existing file waiting for the answer, now chosen.
    pub fn confirm_replace(&mut self) -> Option<PathBuf> {
        self.replace.take()
    }
}

/// Draws `d` as a modal window and handles its input; the outcome once the user has chosen
/// a file or cancelled (the caller then stops drawing it).
pub fn show(ctx: &egui::Context, d: &mut FileDialog) -> Option<Outcome> {
    let red = Color32::from_rgb(255, 110, 110);
    let enter = ctx.input(|i| i.key_pressed(egui::Key::Enter));
    let escape = ctx.input(|i| i.key_pressed(egui::Key::Escape));
    let mut out = None;
    // Enter in the folder field goes to the folder, not OK.
    let mut enter_used = false;
    egui::Modal::new(egui::Id::unique("curvefold-file-dialog")).show(ctx, |ui| {
        ui.set_width(560.0);
        ui.heading(&d.title);
        ui.label(RichText::new(NOT_AVAILABLE).small().weak());
        ui.add_space(4.0);

        ui.horizontal(|ui| {
            let l = ui.label(FOLDER);
            if ui
                .button(UP)
                .on_hover_text("Go to the parent folder")
                .clicked()
            {
                d.up();
            }
            let r = ui
                .add(egui::TextEdit::singleline(&mut d.dir_text).desired_width(f32::INFINITY))
                .labelled_by(l.id);
            if r.lost_focus() && enter {
                d.go_to_typed_folder();
                enter_used = true;
            }
        });

        let mut clicked = None;
        let mut double = None;
        egui::Frame::group(ui.style()).show(ui, |ui| {
            egui::ScrollArea::vertical()
                .id_salt("file-dialog-list")
                .auto_shrink([false, false])
                .min_scrolled_height(240.0)
                .max_height(240.0)
                .show(ui, |ui| match &d.listing {
                    Err(e) => {
                        ui.colored_label(red, e);
                    }
                    Ok(entries) if entries.is_empty() => {
                        ui.label(RichText::new("No folder or matching file here.").weak());
                    }
                    Ok(entries) => {
                        for (i, e) in entries.iter().enumerate() {
                            let (text, selected) = if e.is_dir {
                                (format!("{}/", e.label), false)
                            } else {
                                (e.label.clone(), d.name == e.label)
                            };
                            let r = ui.add(
                                egui::Button::selectable(selected, text).frame_when_inactive(false),
                            );
                            if r.double_clicked() {
                                double = Some(i);
                            } else if r.clicked() {
                                clicked = Some(i);
                            }
                        }
                    }
                });
        });
        ui.label(
            RichText::new(format!("Showing folders and {}", d.filter))
                .small()
                .weak(),
        );

        ui.horizontal(|ui| {
            let l = ui.label(FILE_NAME);
            let r = ui
                .add(egui::TextEdit::singleline(&mut d.name).desired_width(f32::INFINITY))
                .labelled_by(l.id);
            if d.focus_name {
                d.focus_name = false;
                r.request_focus();
            }
            if r.changed() {
                d.name_edited();
            }
        });
        if let Some(e) = &d.error {
            ui.colored_label(red, e);
        }
        let mut replace = None;
        if let Some(p) = &d.replace {
            let name = p
                .file_name()
                .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
            ui.colored_label(
                Color32::from_rgb(255, 170, 60),
                format!("{name} already exists in this folder. Replace it?"),
            );
            ui.horizontal(|ui| {
                if ui.button(REPLACE).clicked() {
                    replace = Some(true);
                }
                if ui.button(DONT_REPLACE).clicked() {
                    replace = Some(false);
                }
            });
        }
        ui.separator();
        let mut ok = false;
        let mut cancel = false;
        ui.horizontal(|ui| {
            ok = ui.button(OK).clicked();
            cancel = ui.button(CANCEL).clicked();
        });

        // One action per frame, clicks first.
        if cancel {
            out = Some(Outcome::Cancelled);
        } else if let Some(yes) = replace {
            if yes {
                out = d.confirm_replace().map(Outcome::Chosen);
            } else {
                d.replace = None;
            }
        } else if let Some(i) = double {
            out = d.double_click(i).map(Outcome::Chosen);
        } else if let Some(i) = clicked {
            d.click(i);
        } else if ok || (enter && !enter_used && d.replace.is_none()) {
            if d.replace.is_none() {
                out = d.accept().map(Outcome::Chosen);
                // Back to the name field, to correct it.
                d.focus_name = out.is_none();
            }
        } else if escape {
            // Escape first closes the replace question, then the dialog.
            if d.replace.is_some() {
                d.replace = None;
            } else {
                out = Some(Outcome::Cancelled);
            }
        }
    });
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("cf-filedialog-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("dir");
        dir
    }

    /// OK with no name in a folder holding the original system's P.txt chooses the folder
    /// (opened as P.txt with its bspline.txt); elsewhere it asks for a file, and a name
    /// typed there is chosen as before.
    #[test]
    fn ok_in_a_folder_of_the_originals_files_chooses_the_folder() {
        let dir = scratch("original");
        let mut d = FileDialog::open("Open design", "designs", &[], dir.clone());
        assert_eq!(d.accept(), None, "an empty folder: choose a file");
        std::fs::write(dir.join("P.txt"), "10 0\n2\n0.01 0 0.5 0.0088\n").unwrap();
        std::fs::write(dir.join("other.json"), "{}").unwrap();
        d.refresh();
        assert_eq!(d.accept(), Some(dir.clone()));
        d.set_name("other.json".into());
        assert_eq!(d.accept(), Some(dir.join("other.json")));
        let _ = std::fs::remove_dir_all(&dir);
    }

    fn labels(entries: &[Entry]) -> Vec<String> {
        entries
            .iter()
            .map(|e| {
                if e.is_dir {
                    format!("{}/", e.label)
                } else {
                    e.label.clone()
                }
            })
            .collect()
    }

    #[test]
    fn the_listing_has_folders_first_matching_files_and_no_hidden_ones() {
        let dir = scratch("list");
        for f in [
            "b.json",
            "A.JSON",
            "c.txt",
            "d.fold",
            ".hidden.json",
            "noext",
        ] {
            std::fs::write(dir.join(f), "x").expect("file");
        }
        for d in ["zeta", "Alpha", ".git", "beta.json"] {
            std::fs::create_dir(dir.join(d)).expect("folder");
        }
        let json = vec!["json".to_string()];
        let got = labels(&list_dir(&dir, &json).expect("list"));
        assert_eq!(
            got,
            ["Alpha/", "beta.json/", "zeta/", "A.JSON", "b.json"],
            "folders first (whatever their names), then .json files; by name, case-insensitively"
        );
        let two = vec!["fold".to_string(), "txt".to_string()];
        let got = labels(&list_dir(&dir, &two).expect("list"));
        assert_eq!(got, ["Alpha/", "beta.json/", "zeta/", "c.txt", "d.fold"]);
        let got = labels(&list_dir(&dir, &[]).expect("list"));
        assert_eq!(
            got,
            [
                "Alpha/",
                "beta.json/",
                "zeta/",
                "A.JSON",
                "b.json",
                "c.txt",
                "d.fold",
                "noext"
            ]
        );
        assert!(list_dir(&dir.join("missing"), &json).is_err());
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn names_are_taken_relative_to_the_folder() {
        let dir = scratch("names");
        std::fs::create_dir(dir.join("sub")).expect("folder");
        std::fs::write(dir.join("sub/x.json"), "{}").expect("file");
        let mut d = FileDialog::save("Save", "designs", "json", dir.clone(), "design.json");
        assert_eq!(d.target(), Some(dir.join("design.json")));
        d.set_name("plain".into());
        assert_eq!(d.target(), Some(dir.join("plain.json")), "extension added");
        d.set_name("sub/new".into());
        assert_eq!(d.target(), Some(dir.join("sub/new.json")));
        d.set_name("/abs/y.json".into());
        assert_eq!(d.target(), Some(PathBuf::from("/abs/y.json")));
        d.set_name("  ".into());
        assert_eq!(d.target(), None);
        assert_eq!(d.accept(), None);
        assert!(d.error.is_some());

        // Save: a missing folder is an error; an existing file waits for "Replace".
        d.set_name("nowhere/z".into());
        assert_eq!(d.accept(), None);
        assert!(
            d.error
                .as_deref()
                .is_some_and(|e| e.contains("does not exist"))
        );
        d.set_name("sub/x".into());
        assert_eq!(d.accept(), None);
        assert_eq!(d.replace, Some(dir.join("sub/x.json")));
        assert_eq!(d.accept(), None, "still waiting for the answer");
        assert_eq!(d.confirm_replace(), Some(dir.join("sub/x.json")));

        // Open: a folder typed is entered; a missing file is an error.
        let mut o = FileDialog::open("Open", "designs", &["json"], dir.clone());
        o.set_name("sub".into());
        assert_eq!(o.accept(), None);
        assert_eq!(o.dir, dir.join("sub"));
        assert_eq!(labels(o.listing.as_ref().expect("listed")), ["x.json"]);
        o.set_name("y.json".into());
        assert_eq!(o.accept(), None);
        assert!(
            o.error
                .as_deref()
                .is_some_and(|e| e.contains("does not exist"))
        );
        o.click(0);
        assert_eq!(o.name, "x.json");
        assert_eq!(o.accept(), Some(dir.join("sub/x.json")));
        assert_eq!(o.double_click(0), Some(dir.join("sub/x.json")));
        o.set_name("typed".into());
        assert_eq!(
            o.double_click(0),
            None,
            "not the file picked by the first click"
        );
        assert_eq!(o.name, "typed");
        // A double click on a folder: the first click enters it, the second is ignored
        // (it lands on the new folder's entry at that place).
        let mut o = FileDialog::open("Open", "designs", &["json"], dir.clone());
        o.click(0);
        assert_eq!(o.dir, dir.join("sub"));
        assert_eq!(o.double_click(0), None);
        assert_eq!(o.name, "", "x.json not even picked");
        o.up();
        assert_eq!(o.dir, dir);
        o.dir_text = "sub/../sub".into();
        o.go_to_typed_folder();
        assert_eq!(
            o.dir,
            std::fs::canonicalize(dir.join("sub")).expect("canonical")
        );
        o.dir_text = "missing".into();
        o.go_to_typed_folder();
        assert!(o.error.is_some());
        let _ = std::fs::remove_dir_all(&dir);
    }

    /// A folder that cannot be listed (a missing one: tests may run as root, who reads
    /// every folder) is an error in the dialog.
    #[test]
    fn an_unreadable_folder_is_reported_not_a_panic() {
        let dir = scratch("unreadable");
        let d = FileDialog::open("Open", "designs", &["json"], dir.join("gone"));
        let e = d.listing.expect_err("no such folder");
        assert!(e.contains("Cannot read"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
