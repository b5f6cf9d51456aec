//! The primary crease as smooth functions of arc length: control-value interpolation,
//! eq. 3.3, the ruling angles of eqs 3.4–3.5, the ruling vectors of eqs 3.6–3.7, and the
//! integration of the 2D crease (from k2D) and of the 3D Frenet–Serret crease (eq. 3.2).
//!
//! # Sides
//! curvefold names the two sides of a crease as the original program does:
//! **[`Side::Left`] is the side towards +N2d**, the 2D normal (the tangent turned +90°,
//! towards +y for a crease heading +x on our y-down sheet), which is the side the crease
//! bends towards when k2D > 0. Its rulings satisfy
//! `cot β = (α' + τ) / (k sin α)` and `r = cos β T + sin β (cos α N + sin α B)`, which the
//! paper prints as eqs 3.5 and 3.7 (its "right"). [`Side::Right`], towards −N2d, uses
//! `cot β = (τ − α') / (k sin α)` and `r = cos β T + sin β (−cos α N + sin α B)`, the
//! paper's eqs 3.4 and 3.6. Both follow from the developability condition
//! `det(X', r, r') = 0`; the signs were re-derived and are checked by the tests.
//!
//! # Singular places and their fallbacks
//! - eq. 3.3 with cos α → 0 (mode [`ControlMode::DeriveK`], or α → π/2 in the folding
//!   motion): cos α is kept at least [`COS_ALPHA_MIN`] in magnitude, so k stays finite.
//! - eq. 3.3 with k → 0 in mode [`ControlMode::DeriveAlpha`]: α = 0 (flat). A design
//!   whose control points have |k2D| > |k|, or k2D and k of opposite signs (α beyond 90°),
//!   is refused ([`crate::design::Design::validate`]); between them, where the interpolated
//!   k2D / k leaves [0, 1], it is clamped.
//! - eqs 3.4–3.5: β is computed as `atan2(|k sin α|, ±num)`, which is finite for every
//!   input; when numerator and denominator both vanish (a straight unfolded or a constant-α
//!   crease with no torsion) β = π/2; β is kept in `[BETA_MIN, π − BETA_MIN]` so that a
//!   ruling never lies along the crease. Every clamp is counted in [`RulingAngles::clamped`].

use crate::design::{ControlMode, PrimaryCrease};
use crate::spline::CubicSpline;
use glam::{DVec2, DVec3};
use std::f64::consts::{FRAC_PI_2, PI};

/// Smallest |cos α| used when eq. 3.3 divides by it.
pub const COS_ALPHA_MIN: f64 = 1e-6;
/// Smallest angle between a ruling and the crease tangent, radians.
pub const BETA_MIN: f64 = 1e-3;

/// The side of a crease.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Side {
    /// Towards +N2d (the side the crease bends to when k2D > 0); the original's "left".
    Left,
    /// Towards −N2d.
    Right,
}

impl Side {
    /// Both sides.
    pub const BOTH: [Side; 2] = [Side::Left, Side::Right];

    /// "left" or "right", as messages say it.
    pub fn word(self) -> &'static str {
        match self {
            Side::Left => "left",
            Side::Right => "right",
        }
    }

    /// +1 for Left (+N2d), −1 for Right.
    pub fn sign(self) -> f64 {
        match self {
            Side::Left => 1.0,
            Side::Right => -1.0,
        }
    }

    /// The other side.
    pub fn opposite(self) -> Side {
        match self {
            Side::Left => Side::Right,
            Side::Right => Side::Left,
        }
    }

    /// One letter, `L` or `R`.
    pub fn letter(self) -> char {
        match self {
            Side::Left => 'L',
            Side::Right => 'R',
        }
    }
}

/// eq. 3.3 `k2D = k cos α`: derives the parameter `mode` names from the two others,
/// with the fallbacks listed in the module docs. Returns `(k, k2d, alpha)`.
pub fn derive_eq33(mode: ControlMode, k: f64, k2d: f64, alpha: f64) -> (f64, f64, f64) {
    match mode {
        ControlMode::DeriveK2d => (k, k * alpha.cos(), alpha),
        ControlMode::DeriveK => (k2d / guarded_cos(alpha), k2d, alpha),
        // α = ±acos(k2D / k), with the sign α had (both signs give the same k2D: the fold
        // one way or the other).
        ControlMode::DeriveAlpha => {
            if k.abs() < 1e-12 {
                (k, k2d, 0.0)
            } else {
                let a = (k2d / k).clamp(-1.0, 1.0).acos();
                (k, k2d, if alpha < 0.0 { -a } else { a })
            }
        }
    }
}

fn guarded_cos(alpha: f64) -> f64 {
    let c = alpha.cos();
    if c.abs() < COS_ALPHA_MIN {
        COS_ALPHA_MIN.copysign(if c == 0.0 { 1.0 } else { c })
    } else {
        c
    }
}

/// The crease parameters at one arc-length position.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// 3D curvature k, 1/mm.
    pub k: f64,
    /// 2D curvature k2D, 1/mm.
    pub k2d: f64,
    /// Torsion τ, 1/mm.
    pub tau: f64,
    /// Fold angle α, radians.
    pub alpha: f64,
    /// dα/ds, radians/mm.
    pub dalpha: f64,
}

/// Ruling angles at one crease point (eqs 3.4–3.5), radians in (0, π).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RulingAngles {
    /// β on the Left (+N2d) side.
    pub left: f64,
    /// β on the Right (−N2d) side.
    pub right: f64,
    /// How many of the two needed a fallback or clamp.
    pub clamped: u8,
}

impl RulingAngles {
    /// β on `side`.
    pub fn get(&self, side: Side) -> f64 {
        match side {
            Side::Left => self.left,
            Side::Right => self.right,
        }
    }
}

/// β ∈ [BETA_MIN, π − BETA_MIN] with cot β = num / den (the fallbacks of the module docs);
/// the flag says whether a fallback or clamp was needed.
pub fn beta_from_cot(num: f64, den: f64) -> (f64, bool) {
    if !(num.is_finite() && den.is_finite()) {
        return (FRAC_PI_2, true);
    }
    if den.abs() < 1e-300 && num.abs() < 1e-14 {
        return (FRAC_PI_2, false);
    }
    let b = den.abs().atan2(if den < 0.0 { -num } else { num });
    if b < BETA_MIN {
        (BETA_MIN, true)
    } else if b > PI - BETA_MIN {
        (PI - BETA_MIN, true)
    } else {
        (b, false)
    }
}

impl Sample {
    /// The ruling angles of eqs 3.4–3.5 (sides as in the module docs).
    pub fn ruling_angles(&self) -> RulingAngles {
        let den = self.k * self.alpha.sin();
        let (left, cl) = beta_from_cot(self.dalpha + self.tau, den);
        let (right, cr) = beta_from_cot(self.tau - self.dalpha, den);
        RulingAngles {
            left,
            right,
            clamped: cl as u8 + cr as u8,
        }
    }

    /// The 3D ruling direction on `side` for the Frenet frame `(t, n, b)` and angle `beta`
    /// (eqs 3.6–3.7).
    pub fn ruling_3d(&self, side: Side, beta: f64, t: DVec3, n: DVec3, b: DVec3) -> DVec3 {
        let (sb, cb) = beta.sin_cos();
        let (sa, ca) = self.alpha.sin_cos();
        cb * t + sb * (side.sign() * ca * n + sa * b)
    }
}

/// The 2D ruling direction on `side` at angle `beta` from the unit tangent `t` (n = t
/// turned +90°).
pub fn ruling_2d(side: Side, beta: f64, t: DVec2) -> DVec2 {
    let n = t.perp();
    let (sb, cb) = beta.sin_cos();
    cb * t + side.sign() * sb * n
}

/// The interpolated control values of a primary crease, evaluated anywhere along it.
#[derive(Clone, Debug)]
pub struct CreaseFunctions {
    mode: ControlMode,
    /// k, or k2D in [`ControlMode::DeriveK`].
    a: CubicSpline,
    /// α, or k2D in [`ControlMode::DeriveAlpha`].
    b: CubicSpline,
    /// In [`ControlMode::DeriveAlpha`], the control points' α (kept with their sign by
    /// [`derive_eq33`]): where it is negative, so is the derived α.
    sign: CubicSpline,
    tau: CubicSpline,
    length: f64,
}

impl CreaseFunctions {
    /// Interpolates the two given parameters and τ with natural cubic splines over the
    /// control points' arc-length positions (§3.2.1).
    pub fn new(p: &PrimaryCrease) -> Self {
        let knots: Vec<f64> = (0..p.control_points.len())
            .map(|i| p.control_s(i))
            .collect();
        let col = |f: fn(&crate::design::ControlPoint) -> f64| -> Vec<f64> {
            p.control_points.iter().map(f).collect()
        };
        let (a, b) = match p.control_mode {
            ControlMode::DeriveK2d => (col(|c| c.k), col(|c| c.alpha)),
            ControlMode::DeriveK => (col(|c| c.k2d), col(|c| c.alpha)),
            ControlMode::DeriveAlpha => (col(|c| c.k), col(|c| c.k2d)),
        };
        Self {
            mode: p.control_mode,
            a: CubicSpline::natural(&knots, &a),
            b: CubicSpline::natural(&knots, &b),
            sign: CubicSpline::natural(&knots, &col(|c| c.alpha)),
            tau: CubicSpline::natural(&knots, &col(|c| c.tau)),
            length: p.length,
        }
    }

    /// Arc length of the crease, mm.
    pub fn length(&self) -> f64 {
        self.length
    }

    /// k2D at `s` — the only parameter the 2D crease needs; it does not change during the
    /// folding motion.
    pub fn k2d(&self, s: f64) -> f64 {
        match self.mode {
            ControlMode::DeriveK2d => self.a.value(s) * self.b.value(s).cos(),
            ControlMode::DeriveK => self.a.value(s),
            ControlMode::DeriveAlpha => self.b.value(s),
        }
    }

    /// The design's parameters at `s`.
    pub fn design_sample(&self, s: f64) -> Sample {
        let tau = self.tau.value(s);
        match self.mode {
            ControlMode::DeriveK2d => {
                let k = self.a.value(s);
                let (alpha, dalpha, _) = self.b.eval(s);
                Sample {
                    k,
                    k2d: k * alpha.cos(),
                    tau,
                    alpha,
                    dalpha,
                }
            }
            ControlMode::DeriveK => {
                let k2d = self.a.value(s);
                let (alpha, dalpha, _) = self.b.eval(s);
                Sample {
                    k: k2d / guarded_cos(alpha),
                    k2d,
                    tau,
                    alpha,
                    dalpha,
                }
            }
            ControlMode::DeriveAlpha => {
                let (k, dk, _) = self.a.eval(s);
                let (k2d, dk2d, _) = self.b.eval(s);
                let sign = if self.sign.value(s) < 0.0 { -1.0 } else { 1.0 };
                let (_, _, alpha) = derive_eq33(self.mode, k, k2d, sign);
                let dalpha = if k.abs() < 1e-12 {
                    0.0
                } else {
                    let r = k2d / k;
                    let dr = (dk2d * k - k2d * dk) / (k * k);
                    let q = 1.0 - r * r;
                    if q < 1e-12 {
                        0.0
                    } else {
                        -sign * dr / q.sqrt()
                    }
                };
                Sample {
                    k,
                    k2d,
                    tau,
                    alpha,
                    dalpha,
                }
            }
        }
    }

    /// The parameters at `s` at folding-motion position `fold` ∈ [−1, 1] (§3.2.4):
    /// `fold = 0` is the design exactly; `fold > 0` moves α linearly towards ±π/2 (τ kept);
    /// `fold < 0` moves α and τ linearly towards 0. k2D is kept and k follows from eq. 3.3.
    pub fn sample(&self, s: f64, fold: f64) -> Sample {
        let d = self.design_sample(s);
        if fold == 0.0 {
            return d;
        }
        let (alpha, dalpha, tau) = if fold > 0.0 {
            let target = FRAC_PI_2.copysign(if d.alpha == 0.0 { 1.0 } else { d.alpha });
            (
                d.alpha + fold * (target - d.alpha),
                (1.0 - fold) * d.dalpha,
                d.tau,
            )
        } else {
            let l = 1.0 + fold;
            (l * d.alpha, l * d.dalpha, l * d.tau)
        };
        Sample {
            k: d.k2d / guarded_cos(alpha),
            k2d: d.k2d,
            tau,
            alpha,
            dalpha,
        }
    }
}

/// A point of the 2D crease: position (mm) and tangent angle θ (radians from +x towards +y).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Point2 {
    /// Arc length, mm.
    pub s: f64,
    /// Position on the sheet, mm.
    pub pos: DVec2,
    /// Tangent angle, radians.
    pub theta: f64,
}

impl Point2 {
    /// Unit tangent.
    pub fn tangent(&self) -> DVec2 {
        DVec2::from_angle(self.theta)
    }
}

/// Largest RK4 step of the 2D crease integration, mm.
pub const STEP_2D: f64 = 2.5;
/// Largest RK4 step of the 3D Frenet–Serret integration, mm.
pub const STEP_3D: f64 = 0.25;

/// Integrates the 2D crease `θ' = k2D(s)`, `x' = (cos θ, sin θ)` from `s = 0` at `start`
/// heading `theta0`, in steps of at most [`STEP_2D`], and returns it at each of the
/// increasing arc lengths `at`. In each step k2D is replaced by its quadratic interpolant
/// through the step's ends and middle (so θ is a cubic, integrated exactly), and the
/// position by 3-point Gauss–Legendre quadrature of (cos θ, sin θ): the error is below
/// 1e-10 mm over a 200 mm crease of radius 60 mm.
pub fn integrate_2d(f: &CreaseFunctions, start: DVec2, theta0: f64, at: &[f64]) -> Vec<Point2> {
    integrate_2d_from(
        f,
        Point2 {
            s: 0.0,
            pos: start,
            theta: theta0,
        },
        at,
    )
}

/// [`integrate_2d`] from a known point of the crease (arc lengths in `at` at or after it).
pub fn integrate_2d_from(f: &CreaseFunctions, from: Point2, at: &[f64]) -> Vec<Point2> {
    const G: f64 = 0.387_298_334_620_741_7; // sqrt(3/5) / 2
    let mut out = Vec::with_capacity(at.len());
    let (mut s, mut th, mut p) = (from.s, from.theta, from.pos);
    let mut k0 = f.k2d(s);
    for &target in at {
        while s < target {
            let h = (target - s).min(STEP_2D);
            let km = f.k2d(s + 0.5 * h);
            let k1 = f.k2d(s + h);
            // θ(s + u) = θ + k0 u + b u² + c u³ for κ quadratic through (k0, km, k1).
            let b = (-3.0 * k0 + 4.0 * km - k1) / (2.0 * h);
            let c = (2.0 * k0 - 4.0 * km + 2.0 * k1) / (3.0 * h * h);
            let theta = |u: f64| th + u * (k0 + u * (b + u * c));
            let (ua, ub) = ((0.5 - G) * h, (0.5 + G) * h);
            let d = 5.0 * DVec2::from_angle(theta(ua))
                + 8.0 * DVec2::from_angle(theta(0.5 * h))
                + 5.0 * DVec2::from_angle(theta(ub));
            p += h / 18.0 * d;
            th += h / 6.0 * (k0 + 4.0 * km + k1);
            k0 = k1;
            s += h;
        }
        out.push(Point2 {
            s,
            pos: p,
            theta: th,
        });
    }
    out
}

/// A Frenet frame at a point of the 3D crease.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame3 {
    /// Arc length, mm.
    pub s: f64,
    /// Position, mm.
    pub x: DVec3,
    /// Unit tangent T.
    pub t: DVec3,
    /// Unit principal normal N.
    pub n: DVec3,
    /// Unit binormal B.
    pub b: DVec3,
}

impl Frame3 {
    /// The start frame that makes the flat state coincide with the crease pattern: the
    /// crease starts at the 2D start point (z = 0) with T, N the 2D tangent and normal and
    /// B = +z.
    pub fn start(start: DVec2, theta0: f64) -> Self {
        let t = DVec2::from_angle(theta0);
        let n = t.perp();
        Self {
            s: 0.0,
            x: start.extend(0.0),
            t: t.extend(0.0),
            n: n.extend(0.0),
            b: DVec3::Z,
        }
    }
}

/// Integrates the Frenet–Serret equations (eq. 3.2) with RK4 (steps ≤ [`STEP_3D`], or
/// 1/40 000 of the crease's length when that is longer,
/// re-orthonormalised every step) from `frame0` at s = 0, with k and τ of the folding
/// position `fold`, and returns the frames at the increasing arc lengths `at`.
pub fn integrate_frenet(f: &CreaseFunctions, fold: f64, frame0: Frame3, at: &[f64]) -> Vec<Frame3> {
    type State = [DVec3; 4];
    let deriv = |s: f64, y: &State| -> State {
        let p = f.sample(s, fold);
        [y[1], p.k * y[2], -p.k * y[1] + p.tau * y[3], -p.tau * y[2]]
    };
    let add = |y: &State, d: &State, h: f64| -> State {
        [
            y[0] + h * d[0],
            y[1] + h * d[1],
            y[2] + h * d[2],
            y[3] + h * d[3],
        ]
    };
    let mut out = Vec::with_capacity(at.len());
    let mut s = 0.0;
    let mut y: State = [frame0.x, frame0.t, frame0.n, frame0.b];
    // At most ~40 000 steps, however long the crease (a reference, not the model).
    let step = STEP_3D.max(f.length() / 40_000.0);
    for &target in at {
        while s < target {
            let h = (target - s).min(step);
            let k1 = deriv(s, &y);
            let k2 = deriv(s + 0.5 * h, &add(&y, &k1, 0.5 * h));
            let k3 = deriv(s + 0.5 * h, &add(&y, &k2, 0.5 * h));
            let k4 = deriv(s + h, &add(&y, &k3, h));
            for i in 0..4 {
                y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
            let t = y[1].normalize();
            let n = (y[2] - y[2].dot(t) * t).normalize();
            y[1] = t;
            y[2] = n;
            y[3] = t.cross(n);
            s += h;
        }
        out.push(Frame3 {
            s,
            x: y[0],
            t: y[1],
            n: y[2],
            b: y[3],
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::ControlPoint;

    fn constant(k: f64, tau: f64, alpha: f64) -> PrimaryCrease {
        PrimaryCrease {
            control_points: vec![
                ControlPoint {
                    k,
                    k2d: k * alpha.cos(),
                    tau,
                    alpha
                };
                7
            ],
            ..PrimaryCrease::default()
        }
    }

    #[test]
    fn circle_in_2d_has_radius_one_over_k_cos_alpha() {
        let p = constant(0.02, 0.0, 0.6);
        let f = CreaseFunctions::new(&p);
        let r = 1.0 / (0.02 * 0.6_f64.cos());
        let at: Vec<f64> = (0..=39).map(|i| i as f64 * 5.0).collect();
        let pts = integrate_2d(&f, DVec2::ZERO, 0.0, &at);
        let centre = DVec2::new(0.0, r);
        for p in pts {
            assert!(
                ((p.pos - centre).length() - r).abs() < 1e-10,
                "{p:?} {}",
                (p.pos - centre).length() - r
            );
            assert!((p.theta - p.s / r).abs() < 1e-12);
        }
    }

    #[test]
    fn frenet_constant_k_zero_tau_is_planar_circle() {
        let p = constant(0.02, 0.0, 0.6);
        let f = CreaseFunctions::new(&p);
        let at: Vec<f64> = (0..=39).map(|i| i as f64 * 5.0).collect();
        let fr = integrate_frenet(&f, 0.0, Frame3::start(DVec2::ZERO, 0.0), &at);
        let centre = DVec3::new(0.0, 50.0, 0.0);
        for q in fr {
            assert!(q.x.z.abs() < 1e-12);
            assert!(((q.x - centre).length() - 50.0).abs() < 1e-9);
        }
    }

    #[test]
    fn eq33_holds_in_every_mode() {
        for mode in ControlMode::ALL {
            let mut p = constant(0.01, 0.002, 0.5);
            p.control_mode = mode;
            for (i, cp) in p.control_points.iter_mut().enumerate() {
                cp.alpha = 0.3 + 0.05 * i as f64;
                cp.k = 0.01 + 0.001 * i as f64;
                cp.k2d = cp.k * cp.alpha.cos();
            }
            let f = CreaseFunctions::new(&p);
            for i in 0..50 {
                let smp = f.design_sample(i as f64 * 3.9);
                assert!(
                    (smp.k2d - smp.k * smp.alpha.cos()).abs() < 1e-12,
                    "{mode:?}"
                );
            }
        }
    }

    #[test]
    fn constant_alpha_zero_tau_gives_perpendicular_rulings() {
        let s = Sample {
            k: 0.01,
            k2d: 0.01 * 0.7_f64.cos(),
            tau: 0.0,
            alpha: 0.7,
            dalpha: 0.0,
        };
        let b = s.ruling_angles();
        assert!((b.left - FRAC_PI_2).abs() < 1e-15 && (b.right - FRAC_PI_2).abs() < 1e-15);
    }

    #[test]
    fn developability_condition_holds_for_both_sides() {
        // det(X', r, r') = 0 along an analytic helix-like crease, by finite differences.
        let mut p = constant(0.012, 0.003, 0.5);
        for (i, cp) in p.control_points.iter_mut().enumerate() {
            cp.alpha = 0.4 + 0.03 * i as f64;
            cp.k2d = cp.k * cp.alpha.cos();
        }
        let f = CreaseFunctions::new(&p);
        let fr0 = Frame3::start(DVec2::ZERO, 0.0);
        for side in Side::BOTH {
            let s0 = 80.0;
            let e = 1e-3;
            let frames = integrate_frenet(&f, 0.0, fr0, &[s0 - e, s0, s0 + e]);
            let r: Vec<DVec3> = frames
                .iter()
                .map(|q| {
                    let smp = f.design_sample(q.s);
                    let b = smp.ruling_angles().get(side);
                    smp.ruling_3d(side, b, q.t, q.n, q.b)
                })
                .collect();
            let dr = (r[2] - r[0]) / (2.0 * e);
            let det = frames[1].t.dot(r[1].cross(dr));
            assert!(det.abs() < 1e-7, "{side:?}: det = {det}");
        }
    }

    #[test]
    fn singular_inputs_stay_finite() {
        for (k, tau, alpha, dalpha) in [
            (0.0, 0.0, 0.0, 0.0),
            (0.0, 0.01, 0.5, 0.0),
            (0.01, 0.01, 0.0, 0.0),
            (0.01, 0.0, FRAC_PI_2, 0.1),
            (1e-300, 1e300, 1e-300, -1e300),
        ] {
            let s = Sample {
                k,
                k2d: 0.0,
                tau,
                alpha,
                dalpha,
            };
            let b = s.ruling_angles();
            assert!(b.left.is_finite() && b.right.is_finite());
            assert!(b.left >= BETA_MIN && b.left <= PI - BETA_MIN);
        }
        for mode in ControlMode::ALL {
            let (a, b, c) = derive_eq33(mode, 0.0, 0.01, FRAC_PI_2);
            assert!(a.is_finite() && b.is_finite() && c.is_finite());
        }
    }
}
