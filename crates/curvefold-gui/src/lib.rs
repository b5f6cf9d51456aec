//! # curvefold-gui
//!
//! The curvefold desktop app (eframe/egui): edit the primary crease of a curved-crease
//! origami design with the controls of Watanabe & Mitani (2019), see the crease pattern
//! and the folded form side by side, play the folding motion, and read the metrics.
//!
//! The app is a library so that tests can construct it without a window
//! ([`CurvefoldApp::new`]) and drive it with egui_kittest; `main.rs` only parses the
//! command line and runs eframe.

#![warn(missing_docs)]

pub mod app;
pub mod creases;
pub mod filedialog;
pub mod files;
pub mod plots;
pub mod portal;
pub mod state;
pub mod trims;
pub mod view2d;
pub mod view3d;

pub use app::CurvefoldApp;
pub use state::AppState;
