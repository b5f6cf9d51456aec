//! Crash recovery for real: the `curvefold-gui` binary runs under Xvfb with a private
//! `XDG_STATE_HOME`, makes an edit (`--test-edit`), autosaves it, and is killed with
//! SIGKILL; the autosave must be a complete design JSON with the edit, no temporary file may
//! be left behind, and the next start must offer to recover it. Skipped (with a message)
//! where Xvfb is not installed.

use curvefold_gui::CurvefoldApp;
use curvefold_gui::files::{self, Autosave};
use curvefold_gui::state::{self, AppState, TEST_EDIT_TAU};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// `name` on the PATH.
fn which(name: &str) -> Option<PathBuf> {
    std::env::var_os("PATH").and_then(|paths| {
        std::env::split_paths(&paths)
            .map(|d| d.join(name))
            .find(|p| p.is_file())
    })
}

/// Kills and reaps a child on drop (so a failed assertion leaves no process behind).
struct Reap(Child);

impl Drop for Reap {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// Starts Xvfb on a free display (`-displayfd`) and returns it with the display name.
fn start_xvfb(xvfb: &Path) -> (Reap, String) {
    let mut child = Command::new(xvfb)
        .args([
            "-displayfd",
            "1",
            "-screen",
            "0",
            "1280x800x24",
            "-nolisten",
            "tcp",
        ])
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("start Xvfb");
    let mut out = child.stdout.take().expect("Xvfb stdout");
    let xvfb = Reap(child);
    // Xvfb writes the display number and a newline once it accepts connections.
    let mut num = String::new();
    let mut byte = [0u8; 1];
    while out.read(&mut byte).expect("read Xvfb display") == 1 && byte[0] != b'\n' {
        num.push(byte[0] as char);
    }
    let num = num.trim().to_string();
    assert!(!num.is_empty(), "Xvfb did not report a display");
    (xvfb, format!(":{num}"))
}

#[test]
fn a_killed_app_leaves_a_complete_autosave_that_the_next_start_offers() {
    // The real app needs an X server; xvfb-run is how the project runs it (its Xvfb is
    // started directly here so that SIGKILL reaches the app itself, not a wrapper script).
    let (Some(_), Some(xvfb)) = (which("xvfb-run"), which("Xvfb")) else {
        println!("skipped: xvfb-run / Xvfb not installed (apt-get install xvfb)");
        return;
    };
    let root = std::env::temp_dir().join(format!("cf-gui-crash-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    let state_home = root.join("state");
    let runtime = root.join("runtime");
    std::fs::create_dir_all(&state_home).expect("state dir");
    std::fs::create_dir_all(&runtime).expect("runtime dir");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&runtime, std::fs::Permissions::from_mode(0o700))
            .expect("chmod runtime dir");
    }
    let dir = state_home.join("curvefold");
    let autosave = Autosave::new(dir.clone());

    let (_xvfb, display) = start_xvfb(&xvfb);
    let child = Command::new(env!("CARGO_BIN_EXE_curvefold-gui"))
        .arg("--test-edit")
        .env("DISPLAY", &display)
        .env("XDG_STATE_HOME", &state_home)
        .env("XDG_RUNTIME_DIR", &runtime)
        .env_remove("WAYLAND_DISPLAY")
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start curvefold-gui");
    let mut app = Reap(child);

    // The app autosaves a dirty design within a few seconds of starting.
    let t0 = Instant::now();
    while !autosave.file().exists() {
        if let Some(status) = app.0.try_wait().expect("try_wait") {
            let mut err = String::new();
            if let Some(mut e) = app.0.stderr.take() {
                let _ = e.read_to_string(&mut err);
            }
            panic!("curvefold-gui exited before autosaving ({status}): {err}");
        }
        assert!(
            t0.elapsed() < Duration::from_secs(120),
            "no autosave after {:?}",
            t0.elapsed()
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    // A crash: SIGKILL, no chance to record a clean exit.
    assert!(
        app.0.try_wait().expect("try_wait").is_none(),
        "still running"
    );
    app.0.kill().expect("SIGKILL");
    let status = app.0.wait().expect("wait");
    assert!(!status.success(), "killed, not exited: {status}");
    drop(app);

    // The autosave is a complete design JSON holding the edit.
    let saved = files::load_design(&autosave.file()).expect("autosave is a valid design");
    assert_eq!(saved.primary.control_points[0].tau, TEST_EDIT_TAU);
    let mut want = AppState::new(state::default_design());
    want.test_edit();
    assert_eq!(saved, want.design);
    assert_ne!(saved, state::default_design());
    // Atomic writes: nothing but the autosave (no `.autosave.json.tmp-…`, no clean-exit
    // marker, since the app was killed).
    let names: Vec<String> = std::fs::read_dir(&dir)
        .expect("state dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    assert!(
        names.iter().all(|n| !n.contains(".tmp-")),
        "temporary file left behind: {names:?}"
    );
    // (And the lock file of the slot the app held, free again now.)
    let mut names = names;
    names.sort();
    assert_eq!(names, ["autosave.json", "slot-0.lock"], "{names:?}");

    // The next start offers recovery, and recovering gives the edited design, unsaved.
    assert_eq!(autosave.recoverable(), Some(autosave.file()));
    let app = CurvefoldApp::new(state::default_design()).with_autosave(dir.clone());
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .build_ui_state(|ui, app: &mut CurvefoldApp| app.ui(ui), app);
    h.run();
    h.get_by_label("Recover unsaved work?");
    h.get_by_label("Recover").click();
    h.run();
    assert_eq!(h.state().state.design, saved);
    assert!(h.state().state.dirty, "recovered work is not saved yet");
    drop(h);
    let _ = std::fs::remove_dir_all(&root);
}
