//! Helpers shared by the CLI's test files.

use std::path::PathBuf;

/// `name` in this test process's own folder under the system's temporary folder
/// (`{prefix}-{process id}`), emptied the first time it is asked for: a folder left by an
/// earlier run whose process had the same id held its files, and a check that a refused
/// command wrote nothing found the old run's `wave.json`.
pub fn tmp_in(prefix: &str, name: &str) -> PathBuf {
    static DIRS: std::sync::Mutex<Vec<String>> = std::sync::Mutex::new(Vec::new());
    let d = std::env::temp_dir().join(format!("{prefix}-{}", std::process::id()));
    let mut fresh = DIRS.lock().unwrap_or_else(|e| e.into_inner());
    if !fresh.iter().any(|p| p == prefix) {
        let _ = std::fs::remove_dir_all(&d);
        fresh.push(prefix.to_string());
    }
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}
