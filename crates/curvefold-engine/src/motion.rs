//! The folding motion (§3.2.4) and its foldable range.
//!
//! The motion parameter T ∈ [−1, 1]: T = 0 is the design; T > 0 moves the primary crease's
//! α linearly to π/2 at T = 1 (τ kept); T < 0 moves α and τ linearly to 0 at T = −1 (flat).
//! k2D is kept, so the creases stay where they are on the sheet while the rulings are
//! recomputed at every T ([`crate::crease::CreaseFunctions::sample`]).

use crate::design::Design;
use crate::model::{BuildError, Model, Prepared};
use glam::DVec2;

/// Why a folding position is not valid.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Limit {
    /// The crease whose geometry fails (`P` for the primary).
    pub crease: String,
    /// `crossing` (rulings cross: crossed area > 0), `no_folded_form` (the degree-4
    /// vertices cannot close in space), `open_far_side` (an additional crease's far side
    /// cannot be closed exactly), `self_intersection` (the folded sheet passes through
    /// itself, [`crate::collide`]), `tear` (the mesh tears: faces disagree about a shared
    /// vertex by more than [`crate::region::WELD`]), `no_geometry` (the model cannot be built),
    /// `crease_crossing: ID` (the crease crosses crease ID on the paper: named instead of
    /// the `no_folded_form`, `open_far_side`, `crossing` or `tear` that follows from it) or
    /// `end` (the motion's end, T = ±1, is reached and valid).
    pub reason: String,
    /// Where on the sheet (mm), when known.
    pub at: Option<[f64; 2]>,
    /// The first invalid T found (or ±1 for `end`).
    pub fold: f64,
}

impl Limit {
    /// What ends the motion here, in words, with where and at which T: "rulings of crease
    /// R1 cross near (140.2, 12.0) mm at T = 0.0048".
    pub fn describe(&self) -> String {
        let c = &self.crease;
        let what = match self.reason.split_once(": ") {
            _ if self.reason == "end" => return "the end of the motion".to_string(),
            Some(("no_geometry", why)) => format!("the model cannot be built ({why})"),
            Some(("crease_crossing", other)) => {
                let (what, advice) = (
                    format!("crease {c} crosses crease {other}"),
                    format!(
                        ": draw it on one side of {other} (past the crossing it has no strip of rulings to fold in)"
                    ),
                );
                return match self.at {
                    Some([x, y]) => format!(
                        "{what} near ({x:.1}, {y:.1}) mm at T = {:.4}{advice}",
                        self.fold
                    ),
                    None => format!("{what} at T = {:.4}{advice}", self.fold),
                };
            }
            _ => match &self.reason[..] {
                "crossing" => format!("rulings of crease {c} cross"),
                "no_folded_form" => format!("crease {c} has no folded form"),
                "open_far_side" => format!("the far side of crease {c} cannot be closed"),
                "self_intersection" => "the folded sheet passes through itself".to_string(),
                "tear" => "the mesh tears (faces disagree about a shared vertex)".to_string(),
                "no_geometry" => format!("crease {c} cannot be built"),
                other => format!("{other} on crease {c}"),
            },
        };
        match self.at {
            Some([x, y]) => format!("{what} near ({x:.1}, {y:.1}) mm at T = {:.4}", self.fold),
            None => format!("{what} at T = {:.4}", self.fold),
        }
    }
}

/// The largest interval around T = 0 where the model exists, no rulings cross and the folded
/// sheet does not pass through itself.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct FoldRange {
    /// Smallest valid T (≥ −1).
    pub fold_min: f64,
    /// Largest valid T (≤ 1).
    pub fold_max: f64,
    /// What ends the range on the unfolding side.
    pub limited_min: Limit,
    /// What ends the range on the folding side.
    pub limited_max: Limit,
}

impl FoldRange {
    /// The range's ends rounded inwards to `decimals` places, so that both printed values
    /// are valid positions (fig10d-bottom-cut's 0.18988 printed as 0.1899 was past the end).
    pub fn rounded(&self, decimals: i32) -> (f64, f64) {
        let f = 10f64.powi(decimals);
        // (+ 0.0 turns −0 into 0.)
        (
            (self.fold_min * f - 1e-9).ceil() / f + 0.0,
            (self.fold_max * f + 1e-9).floor() / f + 0.0,
        )
    }

    /// Whether the design unfolds to the flat sheet: it is valid at T = 0 and its range
    /// reaches T = −1. A design that folds but does not cannot be folded from a flat sheet.
    pub fn unfolds_to_flat(&self) -> bool {
        self.design_invalid().is_none() && self.fold_min <= -1.0
    }

    /// Why the design itself (T = 0) is not valid, when it is not: the range is then empty
    /// (`fold_min = fold_max = 0`, [`foldable_range`]) and both limits are this one, at T = 0.
    pub fn design_invalid(&self) -> Option<&Limit> {
        let at_zero = |l: &Limit| l.fold == 0.0 && l.reason != "end";
        (self.fold_min == 0.0
            && self.fold_max == 0.0
            && at_zero(&self.limited_min)
            && at_zero(&self.limited_max))
        .then_some(&self.limited_max)
    }
}

/// Whether the model at `t` is valid; the limit when not.
pub fn check(design: &Design, t: f64) -> Result<Model, Limit> {
    match Prepared::new(design) {
        Ok(prep) => check_prepared(&prep, t),
        Err(e) => Err(no_geometry(design, e, t)),
    }
}

/// The limit a build error sets at `t`.
fn no_geometry(design: &Design, e: BuildError, t: f64) -> Limit {
    match e {
        BuildError::Design(e) => Limit {
            crease: "P".into(),
            reason: format!("no_geometry: {e}"),
            at: None,
            fold: t,
        },
        BuildError::Geometry(e) => Limit {
            crease: design
                .creases
                .iter()
                .find(|c| e.contains(&format!("({})", c.id)))
                .map_or_else(|| "P".to_string(), |c| c.id.clone()),
            reason: "no_geometry".into(),
            at: None,
            fold: t,
        },
    }
}

/// [`check`] of a design prepared once for many positions.
pub fn check_prepared(prep: &Prepared, t: f64) -> Result<Model, Limit> {
    match prep.build(t) {
        Err(e) => Err(no_geometry(prep.design(), e, t)),
        Ok(m) => validate(&m, t).map(|()| m),
    }
}

/// Whether a built model is a valid folded form, the one check of [`check`] (and so of
/// the foldable range, `export`'s note and every motion frame): its degree-4 vertices
/// close in space, every additional crease's far side is closed (no mirrored strip), no
/// rulings cross (crossed area 0), the mesh does not tear (faces agree about every shared
/// vertex to within [`crate::region::WELD`]) and the folded sheet does not pass through
/// itself. The limit, at `t` (the position the model was built at), when not.
pub fn validate(m: &Model, t: f64) -> Result<(), Limit> {
    validate_with(m, t, crate::collide::first_piercing)
}

/// [`validate`] with the self-intersection test `pierce` (for a design that differs from a
/// valid one on one side only: [`crate::collide::piercing_on_side`]).
pub(crate) fn validate_with(
    m: &Model,
    t: f64,
    pierce: impl FnOnce(&Model) -> Option<crate::collide::Piercing>,
) -> Result<(), Limit> {
    // Where creases cross, that causes the failures of CROSSING_CAUSES (an additional crease
    // is folded from the strip of rulings beyond the crease before it, and has none past
    // where it crosses that crease): say so. Looked for only once the model fails so.
    find_limit(m, t, pierce).map_err(|limit| {
        let crossing = (CROSSING_CAUSES.contains(&limit.reason.as_str()))
            .then(|| crossing_creases(m))
            .flatten();
        match crossing {
            Some((id, other, p)) => Limit {
                crease: id,
                reason: format!("crease_crossing: {other}"),
                at: Some([p.x, p.y]),
                fold: t,
            },
            None => limit,
        }
    })
}

/// The failures that creases crossing each other cause (a far side with no strip of
/// rulings to fold in past the crossing): where one of these ends a motion and creases
/// cross, the crossing is named instead. (A piercing is the folded sheet's, whatever the
/// pattern.)
const CROSSING_CAUSES: [&str; 4] = ["no_folded_form", "open_far_side", "crossing", "tear"];

/// Where an additional crease of `m` meets the primary or an additional crease before it
/// on the sheet: its id, the other's and the point. The additional crease is its drawn
/// B-spline ([`crate::model::AdditionalCreaseData::curve`]: it has no vertices where no
/// ruling meets it, which is where it has crossed the crease before it), the other its
/// flat polyline.
///
/// Only crossings on the paper the model keeps count (a trim may cut one away), and none
/// on the sheet's edge (where creases may end together).
fn crossing_creases(m: &Model) -> Option<(String, String, DVec2)> {
    // The primary with its straight continuations to the sheet's edge.
    let mut primary = vec![m.primary.ends_2d[0]];
    primary.extend(&m.primary.points_2d);
    primary.push(m.primary.ends_2d[1]);
    let lines: Vec<(&str, &[DVec2])> = std::iter::once(("P", &primary[..]))
        .chain(m.creases.iter().map(|c| (c.id.as_str(), &c.points_2d[..])))
        .collect();
    let (lo, hi) = (DVec2::ZERO, DVec2::new(m.sheet.w, m.sheet.h));
    let on_paper = |p: DVec2| {
        let inside = p.cmpgt(lo + 1e-6).all() && p.cmplt(hi - 1e-6).all();
        inside && (0..m.faces.len()).any(|i| crate::trim::point_in(p, &m.face_polygon(i)))
    };
    m.creases.iter().enumerate().find_map(|(k, c)| {
        let curve = crate::bspline::BSpline::new(c.curve.0);
        // The curve lies in its control points' hull: only the segments that reach its box.
        let hull = crate::trim::bounds(c.curve.0);
        lines[..=k].iter().find_map(|(other, line)| {
            line.windows(2)
                .filter(|w| crate::trim::segment_meets_box(w[0], w[1], hull))
                .find_map(|w| {
                    crate::region::curve_meets_polyline(&curve, c.curve.1, w)
                        .filter(|&p| on_paper(p))
                })
                .map(|p| (c.id.clone(), other.to_string(), p))
        })
    })
}

/// [`validate_with`] before it looks for crossing creases.
fn find_limit(
    m: &Model,
    t: f64,
    pierce: impl FnOnce(&Model) -> Option<crate::collide::Piercing>,
) -> Result<(), Limit> {
    let at = |p: Option<DVec2>| p.map(|p| [p.x, p.y]);
    if m.closure_miss > 1e-12 {
        return Err(Limit {
            crease: miss_crease(m),
            reason: "no_folded_form".into(),
            at: at(m.closure_miss_at),
            fold: t,
        });
    }
    if let Some(c) = m.creases.iter().find(|c| !c.closed) {
        return Err(Limit {
            crease: c.id.clone(),
            reason: "open_far_side".into(),
            // Where a strip came out mirrored, or the closing failed.
            at: at(c.far_problem_at),
            fold: t,
        });
    }
    if m.crossed_area() > 0.0 {
        let loc = m.crossing_location();
        return Err(Limit {
            crease: loc
                .and_then(|(_, k)| m.crease_ids.get(k as usize).cloned())
                .unwrap_or_else(|| "P".into()),
            reason: "crossing".into(),
            at: at(loc.map(|l| l.0)),
            fold: t,
        });
    }
    if m.tear_mm > crate::region::WELD {
        return Err(Limit {
            crease: "P".into(),
            reason: "tear".into(),
            at: at(m.tear_at),
            fold: t,
        });
    }
    if let Some(p) = pierce(m) {
        let crease = m.faces[p.edge_face].crease as usize;
        return Err(Limit {
            crease: m
                .crease_ids
                .get(crease)
                .cloned()
                .unwrap_or_else(|| "P".into()),
            reason: "self_intersection".into(),
            at: at(Some(p.at)),
            fold: t,
        });
    }
    Ok(())
}

/// The crease whose two-cone solve missed most ([`Model::closure_miss_at`]): the primary
/// where that is one of its vertices (a strip or a cap), else the additional crease with the
/// vertex nearest to it (a far side's vertex, recorded before the far side's closing slid it
/// by up to a few tenths of a millimetre). The build records the place only: the primary
/// used to be named for every miss, also one on R1's far side.
fn miss_crease(m: &Model) -> String {
    let Some(p) = m.closure_miss_at else {
        return "P".into();
    };
    let near = |pts: &[DVec2]| {
        pts.iter()
            .map(|q| (*q - p).length())
            .fold(f64::INFINITY, f64::min)
    };
    if near(&m.primary.points_2d) < 1e-9 {
        return "P".into();
    }
    (m.creases.iter())
        .map(|c| (near(&c.points_2d), &c.id))
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map_or_else(|| "P".into(), |(_, id)| id.clone())
}

/// The tolerance in T with which curvefold finds the foldable ranges it reports (the CLI's
/// `motion --range` and notes, the GUI's range, what OPTIMIZE keeps): a tenth of the last of
/// the 4 decimals they are printed with. (With 1e-4 in some places and 1e-5 in others, a
/// range OPTIMIZE kept to T = 0.0107 was printed as ending at 0.0106 by `motion --range`.)
pub const RANGE_TOL: f64 = 1e-5;

/// Positions probed between the last valid step of the range search's scan and the end its
/// bisection found (see [`foldable_range`]).
const VERIFY_POINTS: usize = 16;

/// Finds the foldable range to within `tol` in T: scans outwards from 0 in steps of 1/128,
/// bisects the first change from valid to invalid, and probes the last step up to the end
/// found ([`VERIFY_POINTS`] positions; an invalid one ends a new bisection). If the design itself (T = 0) is
/// invalid the range is empty (`fold_min = fold_max = 0`) and both limits say why.
pub fn foldable_range(design: &Design, tol: f64) -> FoldRange {
    let prep = match Prepared::new(design) {
        Ok(p) => p,
        Err(e) => {
            let l = no_geometry(design, e, 0.0);
            return FoldRange {
                fold_min: 0.0,
                fold_max: 0.0,
                limited_min: l.clone(),
                limited_max: l,
            };
        }
    };
    let check = |t: f64| check_prepared(&prep, t);
    if let Err(l) = check(0.0) {
        return FoldRange {
            fold_min: 0.0,
            fold_max: 0.0,
            limited_min: l.clone(),
            limited_max: l,
        };
    }
    let (fold_max, limited_max) = range_end(&check, 1.0, tol);
    let (fold_min, limited_min) = range_end(&check, -1.0, tol);
    FoldRange {
        fold_min,
        fold_max,
        limited_min,
        limited_max,
    }
}

/// Steps of [`foldable_range`]'s scan from T = 0 to either end.
const RANGE_STEPS: usize = 128;

/// Whether `design` unfolds to the flat sheet: valid at T = 0 and at the positions of
/// [`foldable_range`]'s scan towards T = −1 ([`FoldRange::unfolds_to_flat`]), in `steps`
/// steps (at least 2) instead of 128, so an invalid stretch shorter than a step may be
/// missed; it does not search the folding end, and stops at the first invalid position.
pub fn unfolds_to_flat(design: &Design, steps: usize) -> bool {
    let Ok(prep) = Prepared::new(design) else {
        return false;
    };
    let check = |t: f64| check_prepared(&prep, t).is_ok();
    check(0.0) && scan_positions(steps.max(2)).all(|t| check(-t))
}

/// The positions (in (0, 1], to be signed by the direction) of the scan from T = 0 to an
/// end in `steps` steps: evenly, then ever closer to the end, where near the flat and the
/// fully folded states the geometry degenerates and a short invalid stretch can sit inside
/// the last step.
fn scan_positions(steps: usize) -> impl Iterator<Item = f64> {
    let last = 1.0 - 1.0 / steps as f64;
    (1..steps).map(move |k| k as f64 / steps as f64).chain(
        [0.5, 0.25, 0.1, 0.03, 0.01, 0.003, 0.001, 0.0003, 0.0].map(|f| 1.0 - f * (1.0 - last)),
    )
}

/// The end of the foldable range in the direction `dir` (+1: folding, −1: unfolding) of a
/// design valid at T = 0, to within `tol`, scanned in [`RANGE_STEPS`] steps, and what
/// limits it ([`foldable_range`]); `check` validates the design at a position.
fn range_end(check: &dyn Fn(f64) -> Result<Model, Limit>, dir: f64, tol: f64) -> (f64, Limit) {
    let mut good = 0.0;
    for t in scan_positions(RANGE_STEPS) {
        let t = dir * t;
        if let Err(mut bad_limit) = check(t) {
            let mut bad = t;
            loop {
                let (mut lo, mut hi) = (good, bad);
                while (hi - lo).abs() > tol {
                    let mid = 0.5 * (lo + hi);
                    match check(mid) {
                        Ok(_) => lo = mid,
                        Err(l) => {
                            hi = mid;
                            bad_limit = l;
                        }
                    }
                }
                // The bisection finds a change from valid to invalid, not the first one:
                // validity can flicker just before the end (fig11b was valid at
                // T = −0.0755 and invalid at −0.0750, by 5e-6 mm² of crossed rulings,
                // inside its range then). The stretch from the last valid step to the
                // end found is probed at VERIFY_POINTS positions; an invalid one becomes
                // the invalid end of a new bisection.
                if (lo - good).abs() <= tol {
                    return (lo, bad_limit);
                }
                let probe = (1..=VERIFY_POINTS)
                    .map(|k| good + (lo - good) * k as f64 / (VERIFY_POINTS + 1) as f64)
                    .find_map(|p| check(p).err().map(|l| (p, l)));
                match probe {
                    Some((p, l)) => (bad, bad_limit) = (p, l),
                    None => return (lo, bad_limit),
                }
            }
        }
        good = t;
    }
    (
        dir,
        Limit {
            crease: "P".into(),
            reason: "end".into(),
            at: None,
            fold: dir,
        },
    )
}

/// `n` evenly spaced positions from `t0` to `t1` (both included; one position when n = 1).
pub fn frames(t0: f64, t1: f64, n: usize) -> Vec<f64> {
    match n {
        0 => Vec::new(),
        1 => vec![t0],
        _ => (0..n)
            .map(|k| {
                if k == n - 1 {
                    t1
                } else {
                    t0 + (t1 - t0) * k as f64 / (n - 1) as f64
                }
            })
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::build;

    #[test]
    fn a_range_is_rounded_inwards() {
        let end = Limit {
            crease: "P".into(),
            reason: "end".into(),
            at: None,
            fold: 1.0,
        };
        let r = |lo: f64, hi: f64| FoldRange {
            fold_min: lo,
            fold_max: hi,
            limited_min: end.clone(),
            limited_max: end.clone(),
        };
        assert_eq!(r(-0.50057, 0.18988).rounded(4), (-0.5005, 0.1898));
        assert_eq!(r(-1.0, 1.0).rounded(3), (-1.0, 1.0));
        assert_eq!(r(-0.5, 0.0048).rounded(4), (-0.5, 0.0048));
        let (lo, hi) = r(-0.00001, 0.00001).rounded(3);
        assert_eq!(
            (lo.to_bits(), hi.to_bits()),
            (0.0f64.to_bits(), 0.0f64.to_bits())
        );
    }

    #[test]
    fn limits_are_described_in_words_with_where_and_when() {
        let limit = |reason: &str, at| Limit {
            crease: "R1".into(),
            reason: reason.into(),
            at,
            fold: 0.0048,
        };
        assert_eq!(
            limit("crossing", Some([140.21, 12.0])).describe(),
            "rulings of crease R1 cross near (140.2, 12.0) mm at T = 0.0048"
        );
        assert_eq!(limit("end", None).describe(), "the end of the motion");
        assert_eq!(
            limit("no_geometry: sheet.width: must be > 0", None).describe(),
            "the model cannot be built (sheet.width: must be > 0) at T = 0.0048"
        );
        for r in [
            "no_folded_form",
            "open_far_side",
            "self_intersection",
            "no_geometry",
        ] {
            let d = limit(r, None).describe();
            assert!(!d.contains('_') && d.ends_with("at T = 0.0048"), "{d}");
        }
    }

    fn fig10d() -> Design {
        serde_json::from_str(include_str!("../../../examples/fig10d-primary.json")).unwrap()
    }

    #[test]
    fn range_is_tight_on_both_sides() {
        let with_creases: Design =
            serde_json::from_str(include_str!("../../../examples/fig10d.json")).unwrap();
        range_is_tight(&fig10d());
        range_is_tight(&with_creases);
    }

    /// The range is valid up to its ends, also where validity flickers just before them:
    /// fig11b was found valid at T = −0.0755 with −0.0750 … −0.0746 invalid (rulings of P
    /// crossing by 5e-6 mm²), and fig10d-trimmed at 0.0020 with 0.0017 … 0.0018 invalid (R1's
    /// far side open). Each range's last scan step (1/128) is checked at 64 positions.
    #[test]
    fn the_range_is_valid_through_its_last_step() {
        for name in ["fig11b-torsion-varying-alpha", "fig10d-trimmed"] {
            let path = format!("{}/../../examples/{name}.json", env!("CARGO_MANIFEST_DIR"));
            let d: Design = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
            let r = foldable_range(&d, RANGE_TOL);
            for (end, dir) in [(r.fold_min, -1.0), (r.fold_max, 1.0)] {
                if end.abs() == 1.0 {
                    continue;
                }
                for k in 0..=64 {
                    let t = end - dir * (k as f64 / 64.0) / 128.0;
                    assert!(check(&d, t).is_ok(), "{name}: invalid at T = {t} in {r:?}");
                }
            }
        }
    }

    fn range_is_tight(d: &Design) {
        let d = d.clone();
        let r = foldable_range(&d, 1e-4);
        eprintln!("{r:?}");
        assert!(r.fold_min < 0.0 && r.fold_max > 0.0, "{r:?}");
        for (edge, lim, dir) in [
            (r.fold_max, &r.limited_max, 1.0),
            (r.fold_min, &r.limited_min, -1.0),
        ] {
            assert!(check(&d, edge).is_ok(), "just inside {edge} must be valid");
            if lim.reason != "end" {
                // The invalid position the range stopped at is within the tolerance.
                let out = lim.fold;
                assert!(
                    (out - edge) * dir > 0.0 && (out - edge).abs() <= 1e-4,
                    "{r:?}"
                );
                let bad = check(&d, out);
                assert!(bad.is_err(), "just outside {out} must be invalid: {r:?}");
                if lim.reason == "crossing" {
                    let m = build(&d, out).unwrap();
                    assert!(m.crossed_area() > 0.0);
                    assert!(lim.at.is_some());
                }
            } else {
                assert_eq!(edge, dir);
            }
        }
    }

    #[test]
    fn one_preparation_serves_every_frame() {
        // Frames built from one `Prepared`, in any order, are the models `build` makes from
        // the design (the flat end's probe, a refined and a trimmed design included).
        // fig11b's primary crease leaves the sheet (the clipped, re-integrated path).
        for name in [
            "fig10d",
            "fig10d-trimmed",
            "fig12-two-creases-one-side",
            "fig11b-torsion-varying-alpha",
        ] {
            let d = example(name);
            let prep = Prepared::new(&d).unwrap();
            for t in [0.0, -1.0, 0.004, -0.5, -0.9999, 0.0] {
                assert_eq!(
                    prep.build(t).unwrap(),
                    build(&d, t).unwrap(),
                    "{name} at {t}"
                );
            }
            assert!(prep.build(1.5).is_err());
        }
    }

    use crate::test_util::example;

    #[test]
    fn a_torn_mesh_is_not_a_valid_folded_form() {
        let d = example("fig10d");
        let mut m = build(&d, 0.0).unwrap();
        assert_eq!(validate(&m, 0.0), Ok(()));
        m.tear_mm = 0.22;
        let l = validate(&m, 0.0).unwrap_err();
        assert_eq!(l.reason, "tear");
        assert!(l.describe().contains("the mesh tears"), "{}", l.describe());
        // Welded round-off is no tear.
        m.tear_mm = 0.5 * crate::region::WELD;
        assert_eq!(validate(&m, 0.0), Ok(()));
    }

    #[test]
    fn a_design_invalid_at_zero_has_no_range_and_says_why() {
        for (name, reason) in [
            ("fig10e", "open_far_side"),
            ("fig12-two-creases-one-side", "crossing"),
            ("fig10d-perturbed", "open_far_side"),
        ] {
            let d = example(name);
            let r = foldable_range(&d, 1e-4);
            let l = r
                .design_invalid()
                .unwrap_or_else(|| panic!("{name}: {r:?}"));
            assert_eq!(l.reason, reason, "{name}");
            assert_eq!(Some(l.clone()), check(&d, 0.0).err(), "{name}");
        }
        assert_eq!(
            foldable_range(&example("fig10d"), 1e-4).design_invalid(),
            None
        );
    }

    #[test]
    fn frames_are_evenly_spaced_and_hit_the_ends() {
        assert_eq!(frames(-1.0, 0.5, 4), vec![-1.0, -0.5, 0.0, 0.5]);
        assert_eq!(frames(0.2, 0.9, 1), vec![0.2]);
    }
}
