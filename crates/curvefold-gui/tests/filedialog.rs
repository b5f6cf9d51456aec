//! The built-in file dialog (used where the system's is not available), driven through the
//! real widgets with egui_kittest: Save As, the unsaved-changes prompt's Save, Open, the
//! replace question and an export.

mod common;

use curvefold_engine::Design;
use curvefold_gui::CurvefoldApp;
use curvefold_gui::app::{FileDialogs, FilePurpose};
use curvefold_gui::filedialog::{
    CANCEL, DONT_REPLACE, FILE_NAME, FOLDER, NOT_AVAILABLE, OK, REPLACE, UP,
};
use curvefold_gui::files::{ExportItem, ExportKind};
use curvefold_gui::portal::Probe;
use curvefold_gui::state::{self, PendingAction};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use std::path::{Path, PathBuf};

type H = Harness<'static, CurvefoldApp>;

/// The app on `design` with the built-in file dialog.
fn harness(design: Design) -> H {
    let mut h = common::harness_with(design, false);
    h.state_mut().dialogs = FileDialogs::Builtin;
    h
}

/// A fresh scratch folder.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("cf-gui-dlg-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

/// Clicks the menu entries `path` (File, then Save As…, …).
fn menu(h: &mut H, path: &[&str]) {
    for item in path {
        h.get_by_label(item).click();
        h.run();
    }
}

/// The title of the open built-in dialog (panics if none is open).
fn dialog_title(h: &H) -> String {
    let (_, d) = h
        .state()
        .file_dialog()
        .expect("the built-in dialog is open");
    d.title.clone()
}

/// Replaces the text of the field labelled `label` by typing: focus, select all, type.
fn type_into(h: &mut H, label: &str, text: &str) {
    h.get_by_label(label).focus();
    h.run();
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
    h.run();
    h.get_by_label(label).type_text(text);
    h.run();
}

/// Goes to `dir` by typing it in the folder field and pressing Enter.
fn go_to(h: &mut H, dir: &Path) {
    type_into(h, FOLDER, &dir.display().to_string());
    h.key_press(egui::Key::Enter);
    h.run();
    let (_, d) = h.state().file_dialog().expect("open");
    assert_eq!(d.dir, dir, "in the typed folder");
    assert_eq!(d.error, None);
}

fn read_design(p: &Path) -> Design {
    curvefold_formats::design_json::read(p).expect("a design JSON")
}

fn edited() -> H {
    let mut h = harness(state::default_design());
    h.state_mut().state.test_edit();
    h.run();
    assert!(h.state().state.dirty);
    h
}

/// (a) File > Save As…, a name typed in a temp folder, OK: the file holds the design, the
/// title and the banner say it is saved.
#[test]
fn save_as_with_the_builtin_dialog_writes_the_design() {
    let dir = scratch("save-as");
    let mut h = edited();
    menu(&mut h, &["File", "Save As…"]);
    assert_eq!(dialog_title(&h), "Save design as");
    assert!(h.query_by_label(NOT_AVAILABLE).is_some());
    assert!(h.query_by_label("Save design as").is_some());
    // Pre-filled with the suggested name.
    assert_eq!(
        h.get_by_label(FILE_NAME).value().as_deref(),
        Some("design.json")
    );
    go_to(&mut h, &dir);
    type_into(&mut h, FILE_NAME, "my design");
    h.get_by_label(OK).click();
    h.run();
    let path = dir.join("my design.json");
    assert!(h.state().file_dialog().is_none(), "closed");
    let st = &h.state().state;
    assert_eq!(st.last_error, None);
    assert_eq!(read_design(&path), st.design, "the file holds the design");
    assert_eq!(st.path.as_deref(), Some(path.as_path()));
    assert!(!st.dirty);
    assert_eq!(
        st.last_info.as_deref(),
        Some(format!("Saved {}", path.display()).as_str())
    );
    assert_eq!(h.state().document_name(), "my design.json");
    h.run();
    assert!(
        h.query_by_label("my design.json").is_some(),
        "menu bar name"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// (b) The unsaved-changes prompt's Save opens the dialog; Cancel there saves nothing and
/// does not do New; Save again, OK: saved, then New.
#[test]
fn the_prompts_save_then_new_waits_for_the_dialog() {
    let dir = scratch("prompt");
    let mut h = edited();
    let edit = h.state().state.design.clone();
    menu(&mut h, &["File", "New"]);
    assert_eq!(h.state().state.pending, Some(PendingAction::New));
    h.get_by_label("Save").click();
    h.run();
    assert!(h.state().state.pending.is_none(), "the prompt is answered");
    assert_eq!(
        h.state().file_dialog().map(|(p, _)| p.clone()),
        Some(FilePurpose::SaveDesign {
            then: Some(PendingAction::New)
        })
    );
    assert!(h.query_by_label("Unsaved changes").is_none());
    h.get_by_label(CANCEL).click();
    h.run();
    assert!(h.state().file_dialog().is_none());
    let st = &h.state().state;
    assert_eq!(st.design, edit, "New did not happen");
    assert!(st.dirty && st.path.is_none(), "nothing saved");
    assert_eq!(std::fs::read_dir(&dir).expect("dir").count(), 0);

    menu(&mut h, &["File", "New"]);
    h.get_by_label("Save").click();
    h.run();
    go_to(&mut h, &dir);
    type_into(&mut h, FILE_NAME, "before-new.json");
    h.key_press(egui::Key::Enter);
    h.run();
    assert!(h.state().file_dialog().is_none());
    let path = dir.join("before-new.json");
    assert_eq!(read_design(&path), edit, "saved the edit");
    let st = &h.state().state;
    assert_eq!(st.last_error, None);
    assert_eq!(st.design, Design::default(), "then New");
    assert!(st.path.is_none() && !st.dirty);
    let _ = std::fs::remove_dir_all(&dir);
}

fn close_window(h: &mut H) {
    h.event(egui::Event::WindowFocused(true));
    h.input_mut()
        .viewports
        .entry(egui::ViewportId::ROOT)
        .or_default()
        .events
        .push(egui::ViewportEvent::Close);
}

fn sent_close(h: &H) -> bool {
    h.output()
        .viewport_output
        .get(&egui::ViewportId::ROOT)
        .is_some_and(|v| {
            v.commands
                .iter()
                .any(|c| matches!(c, egui::ViewportCommand::Close))
        })
}

/// Quitting with unsaved changes, Save: the window closes only once the dialog has saved.
#[test]
fn the_prompts_save_then_quit_closes_after_the_save() {
    let dir = scratch("quit");
    let mut h = edited();
    close_window(&mut h);
    h.step();
    assert_eq!(h.state().state.pending, Some(PendingAction::Quit));
    h.run();
    h.get_by_label("Save").click();
    h.step();
    assert!(!sent_close(&h), "not before the file is chosen");
    h.run();
    go_to(&mut h, &dir);
    type_into(&mut h, FILE_NAME, "quit");
    h.get_by_label(OK).click();
    h.step();
    assert!(sent_close(&h), "closes once saved");
    assert!(dir.join("quit.json").is_file());
    let _ = std::fs::remove_dir_all(&dir);
}

/// (c) File > Open…, navigating to the repository's examples by the folder field, Up and
/// the list, fig10d.json clicked, OK: opened.
#[test]
fn open_navigates_to_an_example() {
    let mut primary = state::default_design();
    primary.creases.clear();
    let mut h = harness(primary);
    menu(&mut h, &["File", "Open… Ctrl+O"]);
    assert_eq!(dialog_title(&h), "Open design");
    let crate_dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    go_to(&mut h, &crate_dir);
    h.get_by_label(UP).click();
    h.run();
    h.get_by_label(UP).click();
    h.run();
    let root = crate_dir
        .parent()
        .and_then(Path::parent)
        .expect("repo root");
    assert_eq!(h.state().file_dialog().expect("open").1.dir, root);
    // Folders first, with a slash; README.md is not a design.
    assert!(h.query_by_label("README.md").is_none());
    h.get_by_label("examples/").click();
    h.run();
    let examples = root.join("examples");
    assert_eq!(h.state().file_dialog().expect("open").1.dir, examples);
    let file = h.get_by_label("fig10d.json");
    file.scroll_to_me();
    h.run();
    h.get_by_label("fig10d.json").click();
    h.run();
    assert_eq!(
        h.get_by_label(FILE_NAME).value().as_deref(),
        Some("fig10d.json")
    );
    h.get_by_label(OK).click();
    h.run();
    assert!(h.state().file_dialog().is_none());
    let st = &h.state().state;
    assert_eq!(st.last_error, None);
    let path = examples.join("fig10d.json");
    assert_eq!(st.design, read_design(&path));
    assert_eq!(st.design.creases.len(), 2, "fig10d's L1 and R1");
    assert_eq!(st.path.as_deref(), Some(path.as_path()));
}

/// A design typed by name (Enter) opens too; the next Open starts in its folder.
#[test]
fn open_by_typed_name_then_from_the_documents_folder() {
    let mut primary = state::default_design();
    primary.creases.clear();
    let examples = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples"));
    let examples = std::fs::canonicalize(examples).expect("examples");
    let mut h = harness(primary.clone());
    menu(&mut h, &["File", "Open… Ctrl+O"]);
    go_to(&mut h, &examples);
    type_into(&mut h, FILE_NAME, "fig10e.json");
    h.key_press(egui::Key::Enter);
    h.run();
    assert!(h.state().file_dialog().is_none());
    assert_eq!(
        h.state().state.path.as_deref(),
        Some(examples.join("fig10e.json").as_path())
    );

    // The dialog starts in the current document's folder, where the file is listed.
    menu(&mut h, &["File", "Open… Ctrl+O"]);
    assert_eq!(h.state().file_dialog().expect("open").1.dir, examples);
    h.get_by_label("fig10d.json").scroll_to_me();
    h.run();
    h.get_by_label("fig10d.json").click();
    h.run();
    h.get_by_label(OK).click();
    h.run();
    assert!(h.state().file_dialog().is_none());
    assert_eq!(
        h.state().state.path.as_deref(),
        Some(examples.join("fig10d.json").as_path())
    );

    // After File → New (no file) the dialog starts in the folder last used, not in the
    // working directory.
    menu(&mut h, &["File", "New"]);
    assert_eq!(h.state().state.path, None);
    menu(&mut h, &["File", "Open… Ctrl+O"]);
    assert_eq!(h.state().file_dialog().expect("open").1.dir, examples);
}

/// (d) A file that does not exist: an error in the dialog, which stays open; nothing opens.
#[test]
fn opening_a_missing_file_is_an_error_in_the_dialog() {
    let dir = scratch("missing");
    let mut h = harness(state::default_design());
    let before = h.state().state.design.clone();
    menu(&mut h, &["File", "Open… Ctrl+O"]);
    go_to(&mut h, &dir);
    type_into(&mut h, FILE_NAME, "nothing-here.json");
    h.get_by_label(OK).click();
    h.run();
    let (_, d) = h.state().file_dialog().expect("still open");
    let e = d.error.clone().expect("an error");
    assert!(
        e.contains("nothing-here.json") && e.contains("does not exist"),
        "{e}"
    );
    assert!(h.query_by_label(&e).is_some(), "shown in the dialog");
    let st = &h.state().state;
    assert_eq!(st.design, before);
    assert_eq!(st.last_error, None, "not a banner: the dialog says it");
    // An empty folder says so; Escape cancels.
    assert!(
        h.query_by_label("No folder or matching file here.")
            .is_some()
    );
    h.key_press(egui::Key::Escape);
    h.run();
    assert!(h.state().file_dialog().is_none());
    let _ = std::fs::remove_dir_all(&dir);
}

/// (e) Saving onto an existing file asks "Replace it?" and writes nothing before "Replace".
#[test]
fn saving_onto_an_existing_file_asks_first() {
    let dir = scratch("replace");
    let existing = dir.join("existing.json");
    std::fs::write(&existing, "keep me").expect("write");
    let mut h = edited();
    menu(&mut h, &["File", "Save As…"]);
    go_to(&mut h, &dir);
    // Clicking the file puts its name in the field.
    h.get_by_label("existing.json").click();
    h.run();
    assert_eq!(
        h.get_by_label(FILE_NAME).value().as_deref(),
        Some("existing.json")
    );
    h.get_by_label(OK).click();
    h.run();
    let question = "existing.json already exists in this folder. Replace it?";
    assert!(h.query_by_label(question).is_some());
    assert_eq!(std::fs::read_to_string(&existing).expect("read"), "keep me");
    // OK and Enter do not answer it.
    h.get_by_label(OK).click();
    h.run();
    h.key_press(egui::Key::Enter);
    h.run();
    assert_eq!(std::fs::read_to_string(&existing).expect("read"), "keep me");
    h.get_by_label(DONT_REPLACE).click();
    h.run();
    assert!(h.query_by_label(question).is_none());
    assert!(h.state().file_dialog().is_some(), "still open");
    assert_eq!(std::fs::read_to_string(&existing).expect("read"), "keep me");
    // Typed without the extension: the same file, the same question.
    type_into(&mut h, FILE_NAME, "existing");
    h.get_by_label(OK).click();
    h.run();
    assert!(h.query_by_label(question).is_some());
    h.get_by_label(REPLACE).click();
    h.run();
    assert!(h.state().file_dialog().is_none());
    let st = &h.state().state;
    assert_eq!(read_design(&existing), st.design, "replaced");
    assert_eq!(st.path.as_deref(), Some(existing.as_path()));
    let _ = std::fs::remove_dir_all(&dir);
}

/// (f) File > Export > SVG through the dialog writes an SVG file.
#[test]
fn export_svg_through_the_builtin_dialog() {
    let dir = scratch("svg");
    let mut h = harness(state::default_design());
    menu(&mut h, &["File", "Export", ExportKind::Svg.label()]);
    assert_eq!(dialog_title(&h), "Export SVG");
    assert_eq!(
        h.get_by_label(FILE_NAME).value().as_deref(),
        Some("design.svg")
    );
    go_to(&mut h, &dir);
    h.get_by_label(OK).click();
    h.run();
    assert!(h.state().file_dialog().is_none());
    let path = dir.join("design.svg");
    let st = &h.state().state;
    assert_eq!(st.last_error, None);
    assert_eq!(
        st.last_info.as_deref(),
        Some(format!("Exported {}", path.display()).as_str())
    );
    let text = std::fs::read_to_string(&path).expect("the SVG is written");
    assert!(
        text.starts_with("<?xml") || text.starts_with("<svg"),
        "{}",
        &text[..text.len().min(80)]
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Ctrl+S on a design without a file asks where (the built-in dialog); with a file it
/// saves there at once.
#[test]
fn ctrl_s_without_a_file_asks_where() {
    let dir = scratch("ctrl-s");
    let mut h = edited();
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::S);
    h.run();
    assert_eq!(dialog_title(&h), "Save design as");
    // Shortcuts wait while the dialog is open.
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::O);
    h.run();
    assert_eq!(dialog_title(&h), "Save design as");
    go_to(&mut h, &dir);
    h.get_by_label(OK).click();
    h.run();
    let path = dir.join("design.json");
    assert_eq!(h.state().state.path.as_deref(), Some(path.as_path()));
    h.state_mut().state.test_edit();
    h.state_mut().state.design.primary.length += 1.0;
    h.run();
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::S);
    h.run();
    assert!(
        h.state().file_dialog().is_none(),
        "saved to its file, no dialog"
    );
    assert_eq!(read_design(&path), h.state().state.design);
    let _ = std::fs::remove_dir_all(&dir);
}

/// With no portal (the check answered no), the app's dialogs are the built-in ones; the
/// import menus use them too.
#[test]
fn no_portal_means_the_builtin_dialog() {
    let mut h = common::harness_with(state::default_design(), false);
    h.state_mut().dialogs = FileDialogs::Auto(Probe::answered(false));
    menu(&mut h, &["File", "Import bspline.txt…"]);
    assert_eq!(dialog_title(&h), "Import bspline.txt");
    assert!(matches!(h.state().dialogs, FileDialogs::Builtin));
    h.get_by_label(CANCEL).click();
    h.run();
    menu(&mut h, &["File", "Import P.txt…"]);
    assert_eq!(dialog_title(&h), "Import P.txt");
    let (_, d) = h.state().file_dialog().expect("open");
    assert_eq!(d.extensions, ["txt"]);
}
