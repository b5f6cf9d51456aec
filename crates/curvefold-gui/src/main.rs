//! `curvefold-gui [DESIGN | P.txt [bspline.txt]] [--fold T] [--screenshot PATH]`: the
//! curvefold desktop app. DESIGN is a design JSON or a FOLD file written by curvefold.
//!
//! Hidden flag for tests: `--test-edit` makes one ordinary, undoable parameter edit right
//! after start (`AppState::test_edit`: τ of control point 0 := 0.0042), so that the design
//! is dirty and gets autosaved; the crash-recovery test (tests/crash.rs) uses it. It is not
//! in the usage text.
//!
//! File dialogs: the system's (xdg-desktop-portal) when its FileChooser answers on the
//! session bus, else the app's own; `CURVEFOLD_FILE_DIALOG=builtin|system` forces one
//! (`curvefold_gui::portal`).

use anyhow::{Context as _, Result, bail};
use curvefold_gui::app::FileDialogs;
use curvefold_gui::state::ViewPreset;
use curvefold_gui::{CurvefoldApp, files, state};
use std::path::PathBuf;

/// mimalloc: a model build makes many small allocations (see the workspace's Cargo.toml).
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// Parsed command line.
#[derive(Debug, Default)]
struct Args {
    design: Option<PathBuf>,
    /// The original system's bspline.txt, after its P.txt.
    creases: Option<PathBuf>,
    fold: Option<f64>,
    screenshot: Option<PathBuf>,
    view: Option<ViewPreset>,
    test_edit: bool,
    /// Hidden: the autosave slot to recover (a window opened for another's work).
    recover_slot: Option<usize>,
}

const USAGE: &str = "usage: curvefold-gui [DESIGN.json | DESIGN.fold | P.txt [bspline.txt]] [--fold T] [--view top|front|iso] [--screenshot PATH.png]";

/// The environment variables, shown by `--help` after the usage.
const ENVIRONMENT: &str = "environment:
  CURVEFOLD_FILE_DIALOG=builtin|system
      the file dialog: builtin = the app's own, system = the desktop's (xdg-desktop-portal);
      unset: the desktop's if its file chooser portal answers on the session bus, else
      the app's own";

fn parse_args() -> Result<Args> {
    let mut args = Args::default();
    let mut it = std::env::args_os().skip(1);
    while let Some(a) = it.next() {
        match a.to_str() {
            Some("--help" | "-h") => {
                println!("{USAGE}\n\n{ENVIRONMENT}");
                std::process::exit(0);
            }
            Some("--fold") => {
                let v = it.next().context("--fold needs a value T in [-1, 1]")?;
                let t: f64 = v
                    .to_string_lossy()
                    .parse()
                    .with_context(|| format!("--fold {:?} is not a number", v))?;
                if !(-1.0..=1.0).contains(&t) {
                    bail!("--fold {t} is outside [-1, 1]");
                }
                args.fold = Some(t);
            }
            Some("--view") => {
                let v = it.next().context("--view needs top, front or iso")?;
                args.view = Some(match v.to_str() {
                    Some("top") => ViewPreset::Top,
                    Some("front") => ViewPreset::Front,
                    Some("iso") => ViewPreset::Iso,
                    _ => bail!("--view {v:?}: expected top, front or iso"),
                });
            }
            // Hidden, for tests (see the module docs).
            Some("--test-edit") => args.test_edit = true,
            // Hidden: opened by a window offering another window's autosave.
            Some("--recover-slot") => {
                let v = it.next().context("--recover-slot needs a slot number")?;
                args.recover_slot = Some(
                    v.to_string_lossy()
                        .parse()
                        .with_context(|| format!("--recover-slot {v:?} is not a number"))?,
                );
            }
            Some("--screenshot") => {
                let v = it.next().context("--screenshot needs a PNG path")?;
                args.screenshot = Some(PathBuf::from(v));
            }
            Some(s) if s.starts_with('-') => bail!("unknown option {s}\n{USAGE}"),
            _ => {
                if args.design.is_none() {
                    args.design = Some(PathBuf::from(a));
                } else if args.creases.is_none() {
                    args.creases = Some(PathBuf::from(a));
                } else {
                    bail!("more than a design file and a bspline.txt given\n{USAGE}");
                }
            }
        }
    }
    // The original's two files in either order.
    if let (Some(a), Some(b)) = (&args.design, &args.creases)
        && files::original_kind(a).is_ok_and(|k| k == files::OriginalFile::Creases)
    {
        (args.design, args.creases) = (Some(b.clone()), Some(a.clone()));
    }
    Ok(args)
}

fn main() -> Result<()> {
    let args = parse_args()?;
    let mut app = CurvefoldApp::new(state::default_design());
    // The portal check runs on a thread while the window starts.
    app.dialogs = FileDialogs::from_env();
    if let Some(p) = &args.design {
        match files::load_design_with(p, args.creases.as_deref()) {
            Ok((d, fold)) => app.opened(d, fold, p.clone(), args.creases.as_deref()),
            Err(e) if args.screenshot.is_some() => return Err(e),
            // The window shows the paper's example, untitled: say so, as it looks like the
            // file's (and "a new design" read as File → New's, which is another).
            Err(e) => {
                app.state.last_error = Some(format!(
                    "{e:#}; it was not opened: this is the paper's example (Fig. 10 d), untitled"
                ))
            }
        }
    }
    if let Some(t) = args.fold {
        app.state.fold_t = t;
        app.state.refresh();
    }
    if args.test_edit {
        app.state.test_edit();
    }
    if let Some(v) = args.view {
        (app.state.view.yaw, app.state.view.pitch) = v.angles();
    }
    app = match args.screenshot {
        Some(p) => app.with_screenshot(p),
        None => match files::state_dir() {
            Some(dir) => app.with_autosave_slot(dir, args.recover_slot),
            None => app,
        },
    };
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("curvefold")
            // The window's class (X11 WM_CLASS, Wayland app id): it was empty.
            .with_app_id("curvefold")
            .with_inner_size([1280.0, 800.0])
            .with_min_inner_size([800.0, 500.0]),
        ..Default::default()
    };
    eframe::run_native("curvefold", options, Box::new(move |_cc| Ok(Box::new(app))))
        .map_err(|e| anyhow::anyhow!("cannot start the window: {e}"))
}
