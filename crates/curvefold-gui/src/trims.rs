//! Trimming (paper §3.2.3, Fig. 8): in TRIM mode a free-hand stroke across the crease
//! pattern is fitted with a B-spline and added to the design's trims; the engine removes
//! the part of the sheet on the far side of the curve from the primary crease's middle.

use crate::state::AppState;
use curvefold_engine::bspline::BSpline;
use curvefold_engine::design::Trim;
use curvefold_engine::{DVec2, Model};

/// Note shown when a TRIM stroke is too short to fit.
pub const TRIM_TOO_SHORT: &str = "TRIM: stroke too short to fit a trim curve";

/// Prefix of the banner shown when a new trim does not build (added to a design that does
/// not build either: nothing tells whether the trim is at fault).
pub const TRIM_FAILED: &str = "The new trim does not build";

/// Prefix of the banner shown when a stroke is not added as a trim: the design builds
/// without it and not with it.
pub const TRIM_NOT_ADDED: &str = "TRIM: the stroke was not added";

/// Label of the button that removes trim `i` (shown 1-based, as in the trim list).
pub fn remove_trim_label(i: usize) -> String {
    format!("Remove trim {}", i + 1)
}

/// One line describing trim `i` in the trim list: its end points, mm.
pub fn trim_summary(i: usize, trim: &Trim) -> String {
    let [a, .., b] = trim.control_points;
    format!(
        "trim {}: ({:.0}, {:.0}) to ({:.0}, {:.0}) mm",
        i + 1,
        a[0],
        a[1],
        b[0],
        b[1]
    )
}

/// The sheet left after trimming, mm² ([`Model::kept_area`]).
pub fn sheet_left(model: &Model) -> f64 {
    model.kept_area
}

/// Area of the model's faces in the crease pattern, mm² (what they cover twice where rulings
/// cross counts twice).
pub fn faces_area(model: &Model) -> f64 {
    model
        .faces
        .iter()
        .map(|f| {
            let pts: Vec<DVec2> = f
                .vertices
                .iter()
                .map(|&v| model.vertices_2d[v as usize])
                .collect();
            curvefold_engine::model::signed_area(&pts).abs()
        })
        .sum()
}

/// Points along a trim curve (mm), `n + 1` of them, for drawing.
pub fn trim_polyline(trim: &Trim, n: usize) -> Vec<[f64; 2]> {
    let c = BSpline::new(trim.control_points.map(DVec2::from));
    (0..=n)
        .map(|i| {
            let q = c.point(3.0 * i as f64 / n.max(1) as f64);
            [q.x, q.y]
        })
        .collect()
}

impl AppState {
    /// Switches TRIM mode on or off; TRIM and FOLD exclude each other.
    pub fn set_trim_mode(&mut self, on: bool) {
        self.crease_ui.trim_mode = on;
        if on {
            self.crease_ui.fold_mode = false;
        }
        self.crease_ui.stroke.clear();
    }

    /// Switches FOLD mode on or off; FOLD and TRIM exclude each other.
    pub fn set_fold_mode(&mut self, on: bool) {
        self.crease_ui.fold_mode = on;
        if on {
            self.crease_ui.trim_mode = false;
        }
        self.crease_ui.stroke.clear();
    }

    /// Finishes a TRIM stroke (mm): fits a B-spline and appends it to the design's trims
    /// (one undo step). A stroke with which the design no longer builds (the curve must
    /// cross the sheet from edge to edge) is not added, and the engine's error is shown in
    /// the banner, as for a FOLD stroke (it used to be added, leaving the design without a
    /// model until undone); on a design that does not build anyway it is added, with the
    /// error. Returns whether a trim was added.
    pub fn finish_trim(&mut self, stroke: &[[f64; 2]]) -> bool {
        let pts: Vec<DVec2> = stroke.iter().map(|&p| DVec2::from(p)).collect();
        let Some(curve) = BSpline::fit(&pts) else {
            self.crease_ui.note = Some(TRIM_TOO_SHORT.into());
            return false;
        };
        let trim = Trim {
            control_points: curve.points.map(|p| [p.x, p.y]),
        };
        if self.model.is_some() {
            let mut with = self.design.clone();
            with.trims.push(trim.clone());
            if let Err(e) = self.rebuilder.build(&with, self.fold_t) {
                // (The engine names it trims[N], a trim that was not added.)
                let e = e.to_string();
                let why = match e.split_once("]: ") {
                    Some((head, rest)) if head.starts_with("trims[") => rest,
                    _ => e.as_str(),
                };
                self.last_error = Some(format!("{TRIM_NOT_ADDED}: {why}"));
                return false;
            }
        }
        self.commit();
        self.design.trims.push(trim);
        self.commit();
        self.crease_ui.note = None;
        self.refresh();
        if let Some(e) = &self.build_error {
            self.last_error = Some(format!("{TRIM_FAILED}: {e} (Undo removes it)"));
        } else {
            // (As a FOLD stroke says what it added; a trim said nothing.)
            self.last_info = Some(format!(
                "TRIM: trim {} added; the part of the sheet away from the primary crease's middle is cut off",
                self.design.trims.len()
            ));
        }
        true
    }

    /// REMOVE TRIM: deletes the last trim (one undo step).
    pub fn remove_last_trim(&mut self) {
        if let Some(i) = self.design.trims.len().checked_sub(1) {
            self.remove_trim(i);
        }
    }

    /// Deletes trim `i` (one undo step); the other trims keep their order.
    pub fn remove_trim(&mut self, i: usize) {
        if i < self.design.trims.len() {
            self.commit();
            self.design.trims.remove(i);
            self.commit();
            self.refresh();
            self.last_info = Some(format!("Trim {} removed (Undo puts it back)", i + 1));
        }
    }
}
