//! Resolving crossings (paper §3.2.3, §3.3): the three costs of an additional crease,
//! RESTRICT (a control-point move applied only if the cost does not rise) and OPTIMIZE.

use crate::design::Design;
use crate::model::{BuildError, Model, build};
use glam::DVec2;
use std::time::Instant;

/// Which cost drives RESTRICT and OPTIMIZE.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CostKind {
    /// eq. 3.13: mean |τ of the incoming crease − τ of this crease|.
    Torsion,
    /// eq. 3.14: mean |β near − β far| (difference of the ruling angles on its two sides).
    Angle,
    /// §3.3 iii: crossed area of this crease's far strip, mm².
    Area,
}

/// The three costs of one additional crease, and their values along it.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Costs {
    /// eq. 3.13, 1/mm.
    pub torsion: f64,
    /// eq. 3.14, radians.
    pub angle: f64,
    /// Crossed area of the crease's far strip, mm².
    pub area: f64,
    /// Arc length (mm), |Δτ| (1/mm) and |Δβ| (radians) at each crease vertex.
    pub along: Vec<[f64; 3]>,
}

impl Costs {
    /// The value of one cost.
    pub fn get(&self, kind: CostKind) -> f64 {
        match kind {
            CostKind::Torsion => self.torsion,
            CostKind::Angle => self.angle,
            CostKind::Area => self.area,
        }
    }
}

/// The costs of `design.creases[k]` in `model`.
pub fn costs(model: &Model, k: usize) -> Option<Costs> {
    let c = model.creases.iter().find(|c| c.index as usize == k + 1)?;
    let n = c.tau.len().max(1) as f64;
    let along: Vec<[f64; 3]> = (0..c.tau.len())
        .map(|i| {
            [
                c.s[i],
                (c.tau_near[i] - c.tau[i]).abs(),
                (c.beta_near[i] - c.beta_far[i]).abs(),
            ]
        })
        .collect();
    let polys: Vec<Vec<DVec2>> = (0..model.faces.len())
        .filter(|&i| model.faces[i].crease as usize == k + 1)
        .map(|i| model.face_polygon(i))
        .collect();
    Some(Costs {
        torsion: along.iter().map(|a| a[1]).sum::<f64>() / n,
        angle: along.iter().map(|a| a[2]).sum::<f64>() / n,
        area: crate::overlap::crossed_area(polys.iter().map(Vec::as_slice)),
        along,
    })
}

/// Added to a cost while the crease's far side cannot be closed exactly, so that
/// RESTRICT and OPTIMIZE never trade exactness for a lower cost.
pub const OPEN_PENALTY: f64 = 1e4;

/// The chosen cost of `design.creases[k]` (infinite where the model cannot be built;
/// [`OPEN_PENALTY`] more where its far side is not closed).
pub fn cost(design: &Design, k: usize, kind: CostKind) -> f64 {
    match build(design, 0.0) {
        Ok(m) => {
            let open = m
                .creases
                .iter()
                .any(|c| c.index as usize == k + 1 && !c.closed);
            costs(&m, k).map_or(f64::INFINITY, |c| {
                c.get(kind) + if open { OPEN_PENALTY } else { 0.0 }
            })
        }
        Err(_) => f64::INFINITY,
    }
}

/// RESTRICT: moves control point `cp` of `design.creases[k]` to `to` (mm) only if the
/// chosen cost does not rise (no margin: repeated moves cannot drift upwards). Returns the
/// new design, or the design unchanged and `false`.
pub fn restrict_move(
    design: &Design,
    k: usize,
    cp: usize,
    to: [f64; 2],
    kind: CostKind,
) -> Result<(Design, bool), BuildError> {
    restrict_move_from(design, cost(design, k, kind), k, cp, to, kind)
}

/// [`restrict_move`] when the current cost is already known (an interactive drag knows it
/// from the last accepted step): one model build per move instead of two.
pub fn restrict_move_from(
    design: &Design,
    before: f64,
    k: usize,
    cp: usize,
    to: [f64; 2],
    kind: CostKind,
) -> Result<(Design, bool), BuildError> {
    if k >= design.creases.len() || cp >= crate::bspline::CONTROL_POINTS {
        return Err(BuildError::Geometry(format!(
            "no control point {cp} on crease {k}"
        )));
    }
    let mut moved = design.clone();
    moved.creases[k].control_points[cp] = to;
    let after = cost(&moved, k, kind);
    if after.is_finite() && after <= before {
        Ok((moved, true))
    } else {
        Ok((design.clone(), false))
    }
}

/// The optimiser.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// The paper's search, iterated to convergence: every control point tried in 8
    /// directions at the current step, the best move kept, the step halved when none
    /// improves, down to 0.01 mm.
    Search,
    /// Pattern search (Hooke–Jeeves) on all 12 coordinates at once: exploratory moves per
    /// coordinate, then a pattern step along the accumulated improvement; step halving;
    /// where it stalls above zero, the compass moves of [`Method::Search`] from there, and
    /// if that stalls too, the compass search from the start; the better result is kept.
    Best,
}

/// What OPTIMIZE did.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Report {
    /// Cost evaluations (model builds).
    pub evaluations: usize,
    /// Wall time, ms.
    pub millis: f64,
    /// Costs before.
    pub before: Option<Costs>,
    /// Costs after.
    pub after: Option<Costs>,
    /// Accepted moves.
    pub moves: usize,
}

/// OPTIMIZE `design.creases[k]` for `kind` with `method`, at most `max_evals` builds.
pub fn optimize(
    design: &Design,
    k: usize,
    kind: CostKind,
    method: Method,
    max_evals: usize,
) -> (Design, Report) {
    optimize_with(design, k, kind, method, max_evals, &mut |_, _| true)
}

/// [`optimize`] with a progress callback, called before every round with (evaluations so
/// far, best cost so far); returning `false` stops the search (the best design so far is
/// returned).
pub fn optimize_with(
    design: &Design,
    k: usize,
    kind: CostKind,
    method: Method,
    max_evals: usize,
    progress: &mut dyn FnMut(usize, f64) -> bool,
) -> (Design, Report) {
    let t0 = Instant::now();
    let before = build(design, 0.0).ok().and_then(|m| costs(&m, k));
    let mut d = design.clone();
    let mut evals = 0usize;
    let mut moves = 0usize;
    let eval = |d: &Design, evals: &mut usize| -> f64 {
        *evals += 1;
        cost(d, k, kind)
    };
    let mut best = eval(&d, &mut evals);
    let dirs: Vec<DVec2> = (0..8)
        .map(|i| DVec2::from_angle(i as f64 * std::f64::consts::FRAC_PI_4))
        .collect();
    // The paper's search, iterated: every control point in 8 directions, the best move kept.
    let compass = |d: &mut Design,
                   best: &mut f64,
                   mut step: f64,
                   evals: &mut usize,
                   moves: &mut usize,
                   progress: &mut dyn FnMut(usize, f64) -> bool| {
        while step >= 0.01 && *evals < max_evals && *best > 0.0 && progress(*evals, *best) {
            let mut cand: Option<(f64, Design)> = None;
            for cp in 0..crate::bspline::CONTROL_POINTS {
                for dir in &dirs {
                    let mut t = d.clone();
                    let p = t.creases[k].control_points[cp];
                    t.creases[k].control_points[cp] = [p[0] + step * dir.x, p[1] + step * dir.y];
                    let c = eval(&t, evals);
                    if c < *best && cand.as_ref().is_none_or(|(bc, _)| c < *bc) {
                        cand = Some((c, t));
                    }
                }
            }
            match cand {
                Some((c, t)) => {
                    *best = c;
                    *d = t;
                    *moves += 1;
                }
                None => step *= 0.5,
            }
        }
    };
    if k < d.creases.len() {
        match method {
            Method::Search => compass(&mut d, &mut best, 4.0, &mut evals, &mut moves, progress),
            Method::Best => {
                let get = |d: &Design, i: usize| d.creases[k].control_points[i / 2][i % 2];
                let set = |d: &mut Design, i: usize, v: f64| {
                    d.creases[k].control_points[i / 2][i % 2] = v
                };
                let n = 2 * crate::bspline::CONTROL_POINTS;
                let mut step = 4.0;
                while step >= 0.01 && evals < max_evals && best > 0.0 && progress(evals, best) {
                    let base = d.clone();
                    let mut improved = false;
                    for i in 0..n {
                        for sgn in [1.0, -1.0] {
                            let mut t = d.clone();
                            set(&mut t, i, get(&d, i) + sgn * step);
                            let c = eval(&t, &mut evals);
                            if c < best {
                                best = c;
                                d = t;
                                improved = true;
                                moves += 1;
                                break;
                            }
                        }
                    }
                    if improved {
                        // Pattern move: continue in the direction that just paid off.
                        let mut t = d.clone();
                        for i in 0..n {
                            set(&mut t, i, 2.0 * get(&d, i) - get(&base, i));
                        }
                        let c = eval(&t, &mut evals);
                        if c < best {
                            best = c;
                            d = t;
                            moves += 1;
                        }
                    } else {
                        step *= 0.5;
                    }
                }
                // Where the coordinate moves stall short of the goal, the compass moves of
                // whole control points (diagonals included) often still find a way down.
                compass(&mut d, &mut best, 2.0, &mut evals, &mut moves, progress);
                // And where both stall in the same valley, the compass search from the start
                // (a second start, not a second opinion): the better result is kept.
                if best > 0.0 {
                    let mut d2 = design.clone();
                    let mut best2 = cost(&d2, k, kind);
                    evals += 1;
                    compass(&mut d2, &mut best2, 4.0, &mut evals, &mut moves, progress);
                    if best2 < best {
                        d = d2;
                    }
                }
            }
        }
    }
    let after = build(&d, 0.0).ok().and_then(|m| costs(&m, k));
    (
        d,
        Report {
            evaluations: evals,
            millis: t0.elapsed().as_secs_f64() * 1e3,
            before,
            after,
            moves,
        },
    )
}
