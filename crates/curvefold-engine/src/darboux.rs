//! Differential geometry of an additional crease on its near surface (Darboux frame), and the
//! far-side ruling angles that follow from it — without differentiating the folded polyline.
//!
//! The paper (section 3.2.2) takes the folded crease's curvature, torsion and frame from its
//! discrete 3D vertices (eqs 3.8–3.12) and then applies eqs 3.4–3.5. Torsion is a third
//! derivative of position: on vertices spaced by wherever the incoming rulings happen to hit
//! (2–20 mm apart on fig10d), and above all near the crease's ends, where one-sided differences
//! are all there is, it swings by more than the torsion itself, and the far rulings fan across
//! each other (fig10d's R1: 4 800 mm² of crossed area from its first and last three vertices).
//!
//! Here the same quantities come from the near surface, which is known exactly:
//!
//! - the **geodesic curvature** κ_g of the crease is its curvature in the flat sheet (isometry),
//!   taken analytically from the B-spline (signed, positive towards the left, +90° from the
//!   tangent);
//! - the near surface is developable, so its second fundamental form vanishes along the ruling
//!   `r`. With φ the flat angle from the crease tangent `T` to the ruling and κ_⊥ the surface's
//!   curvature across the ruling, the **normal curvature** along the crease is
//!   κ_n = κ_⊥ sin²φ and its **geodesic torsion** τ_g = −κ_n cot φ;
//! - κ_⊥ at the crease vertex on ruling `j` is the (signed) dihedral angle of the two near faces
//!   meeting at ruling `j`, over the distance between those faces' mid-lines at the vertex: for
//!   a cone this is exact to second order, and it is the curvature of exactly the faces the
//!   model has;
//! - the crease's curvature k = √(κ_g² + κ_n²) and the signed angle ψ = atan2(κ_n, κ_g) of its
//!   principal normal out of the near tangent plane (|ψ| folded into [0, π/2] is the paper's
//!   fold angle α, k_2D = k cos α, eq. 3.3); its torsion τ = τ_g + ψ′ (the Darboux relation);
//! - on the far side the surface meets the osculating plane at −ψ with the same κ_g and τ, so
//!   κ_n,far = −κ_n and τ_g,far = τ + ψ′, and the far ruling makes the flat angle φ_far with
//!   cot φ_far = −τ_g,far / κ_n,far = (τ + ψ′) / κ_n: eqs 3.4–3.5 (κ_n = k sin α up to sign),
//!   and in flat terms **cot φ_far + cot φ_near = 2 ψ′ / κ_n**. With ψ′ = 0 this is the
//!   reflection principle: the far ruling is the mirror image of the near one in the crease
//!   tangent.
//!
//! Only ψ′ is a derivative, of a slowly varying angle, taken on the arc length of the flat
//! crease by a local least-squares parabola over a window (`Sampling::smoothing`, default
//! 20 mm): the exact ψ′ jumps at the B-spline's knots, because κ_g′ does.

use crate::bspline::BSpline;
use crate::region::Source;
use glam::DVec2;

/// The crease's differential geometry at one of its vertices.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CreasePoint {
    /// Geodesic (flat) curvature, 1/mm, positive towards +90° from the tangent.
    pub kappa_g: f64,
    /// Normal curvature of the near surface along the crease, 1/mm.
    pub kappa_n: f64,
    /// Geodesic torsion of the near surface along the crease, 1/mm.
    pub tau_g: f64,
    /// Signed angle of the principal normal out of the near tangent plane, radians.
    pub psi: f64,
    /// dψ/ds, radians/mm.
    pub dpsi: f64,
    /// Torsion of the folded crease, τ = τ_g + ψ′, 1/mm.
    pub tau: f64,
    /// Fold angle in the paper's sense (between the osculating and the tangent plane),
    /// in [0, π/2], radians.
    pub alpha: f64,
    /// Unit flat direction of the far ruling, on the far side of the crease.
    pub far_dir: DVec2,
    /// Unit flat tangent of the crease (along increasing spline parameter).
    pub tangent: DVec2,
    /// Whether the far side is to the left of `tangent` (the near ruling comes from the
    /// right).
    pub far_left: bool,
}

/// The smallest |κ_⊥| (1/mm) that counts as a fold: below it the near surface is flat along
/// the crease and the far ruling is the mirror image of the near one.
const FLAT_KAPPA: f64 = 1e-9;

/// Curvature of the near surface across ruling `j` at the flat point `c`, 1/mm, from the
/// dihedral angle of the strips on either side of the ruling; `None` for the first and last
/// rulings, which have a strip on one side only.
fn kappa_perp(near: &Source, j: usize, c: DVec2) -> Option<f64> {
    let n = near.p2.len();
    if j == 0 || j + 1 >= n || near.maps.len() < j + 1 {
        return None;
    }
    let (n0, n1) = (near.maps[j - 1].normal(), near.maps[j].normal());
    let r3 = near.dir3[j];
    let theta = n0.cross(n1).dot(r3).atan2(n0.dot(n1));
    let u2 = near.dir2[j].perp();
    let side = (near.p2[j + 1] - near.p2[j]).dot(u2).signum();
    let dist = |k: usize| (c - near.p2[k]).perp_dot(near.dir2[k]).abs();
    let eps = 0.5 * (dist(j - 1) + dist(j + 1));
    (eps > 1e-9).then(|| side * theta / eps)
}

/// The derivative on fewer than three points: 0 on one, the chord's slope on two.
fn derivative(s: &[f64], f: &[f64]) -> Vec<f64> {
    match s.len() {
        2 => {
            let d = (f[1] - f[0]) / (s[1] - s[0]).max(1e-12);
            vec![d, d]
        }
        m => vec![0.0; m],
    }
}

/// Half-width of the window over which α′ is taken, mm (see [`smoothed_derivative`]).
pub const SMOOTHING_MM: f64 = 20.0;

/// dƒ/ds at every abscissa from a weighted least-squares parabola over the points within
/// `h` mm (at least the two neighbours), weights (1 − (d/1.5h)²)².
///
/// Why smooth: the creases are cubic B-splines, whose flat curvature has a kink at each knot,
/// so the exact far rulings of a smooth surface jump there by up to ~20° (α′ depends on
/// κ_g′). Paper cannot follow a jump that makes rulings converge; it spreads the turn over a
/// few millimetres, which is what the window does. With `h` → 0 this is the exact derivative.
pub fn smoothed_derivative(s: &[f64], f: &[f64], h: f64) -> Vec<f64> {
    let m = s.len();
    if m < 3 {
        return derivative(s, f);
    }
    (0..m)
        .map(|i| {
            let (mut lo, mut hi) = (i, i);
            while lo > 0 && (s[i] - s[lo - 1] <= h || i - lo < 1) {
                lo -= 1;
            }
            while hi + 1 < m && (s[hi + 1] - s[i] <= h || hi - i < 1) {
                hi += 1;
            }
            while hi - lo < 2 {
                if lo > 0 {
                    lo -= 1;
                } else {
                    hi += 1;
                }
            }
            let reach = (lo..=hi).map(|k| (s[k] - s[i]).abs()).fold(h, f64::max) * 1.5;
            // Normal equations of the 3-parameter fit, in the local abscissa x = s − s_i.
            let mut a = [[0.0f64; 3]; 3];
            let mut b = [0.0f64; 3];
            for k in lo..=hi {
                let x = s[k] - s[i];
                let q = 1.0 - (x / reach).powi(2);
                let w = q * q;
                let basis = [1.0, x, x * x];
                for r in 0..3 {
                    b[r] += w * basis[r] * f[k];
                    for c in 0..3 {
                        a[r][c] += w * basis[r] * basis[c];
                    }
                }
            }
            solve3(a, b).map_or(0.0, |x| x[1])
        })
        .collect()
}

/// Solves a 3×3 system by Cramer's rule.
fn solve3(a: [[f64; 3]; 3], b: [f64; 3]) -> Option<[f64; 3]> {
    let det = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(a);
    if d.abs() <= 1e-300 || d.is_nan() {
        return None;
    }
    let mut out = [0.0; 3];
    for (c, o) in out.iter_mut().enumerate() {
        let mut m = a;
        for r in 0..3 {
            m[r][c] = b[r];
        }
        *o = det(m) / d;
    }
    out.iter().all(|v| v.is_finite()).then_some(out)
}

/// The crease's geometry at its vertices: vertex `i` is where near ruling `hits[i].1` meets the
/// crease at spline parameter `hits[i].0`, at the flat point `pts[i]`; α′ is taken over
/// `smoothing` mm (see [`smoothed_derivative`]).
pub fn crease_points(
    near: &Source,
    hits: &[(f64, usize)],
    curve: &BSpline,
    pts: &[DVec2],
    smoothing: f64,
) -> Vec<CreasePoint> {
    let m = hits.len();
    let mut s = vec![0.0; m];
    for i in 1..m {
        s[i] = s[i - 1] + (pts[i] - pts[i - 1]).length();
    }
    let mut t2 = Vec::with_capacity(m);
    let mut kappa_g = Vec::with_capacity(m);
    let mut cot_near = Vec::with_capacity(m);
    let mut sin2 = Vec::with_capacity(m);
    let mut kperp: Vec<Option<f64>> = Vec::with_capacity(m);
    for (i, &(t, j)) in hits.iter().enumerate() {
        let d1 = curve.derivative(t);
        let d2 = curve.second_derivative(t);
        let speed = d1.length().max(1e-12);
        let tan = d1.normalize_or(DVec2::X);
        t2.push(tan);
        kappa_g.push(d1.perp_dot(d2) / (speed * speed * speed));
        let r = near.dir2[j];
        let (c, sn) = (tan.dot(r), tan.perp_dot(r));
        cot_near.push(c / if sn.abs() < 1e-12 { 1e-12 } else { sn });
        sin2.push(sn * sn);
        kperp.push(kappa_perp(near, j, pts[i]));
    }
    // Fill the rulings without a strip on both sides from their neighbours: interpolated
    // between the known values that bracket them, extrapolated linearly (never changing
    // sign) beyond the first and last.
    let known: Vec<usize> = (0..m).filter(|&i| kperp[i].is_some()).collect();
    let val = |i: usize| kperp[i].unwrap_or(0.0);
    let kp: Vec<f64> = (0..m)
        .map(|i| {
            if let Some(v) = kperp[i] {
                return v;
            }
            let at = known.partition_point(|&k| k < i);
            let (a, b) = match (at, known.len()) {
                (_, 0) => return 0.0,
                (_, 1) => return val(known[0]),
                (0, _) => (known[0], known[1]),
                (n, len) if n == len => (known[len - 2], known[len - 1]),
                (n, _) => (known[n - 1], known[n]),
            };
            let w = (s[i] - s[a]) / (s[b] - s[a]).max(1e-12);
            let v = val(a) + w * (val(b) - val(a));
            let nearest = if i < a { val(a) } else { val(b) };
            if (a..=b).contains(&i) || v.signum() == nearest.signum() {
                v
            } else {
                nearest
            }
        })
        .collect();
    let kappa_n: Vec<f64> = (0..m).map(|i| kp[i] * sin2[i]).collect();
    let mut psi: Vec<f64> = (0..m).map(|i| kappa_n[i].atan2(kappa_g[i])).collect();
    for i in 1..m {
        let d = psi[i] - psi[i - 1];
        psi[i] -= (d / std::f64::consts::TAU).round() * std::f64::consts::TAU;
    }
    let dpsi = smoothed_derivative(&s, &psi, smoothing);
    (0..m)
        .map(|i| {
            let (kn, kg) = (kappa_n[i], kappa_g[i]);
            let tau_g = -kn * cot_near[i];
            let tau = tau_g + dpsi[i];
            let tan = t2[i];
            // The far side is the side the near ruling does not come from.
            let near_from = -near.dir2[hits[i].1];
            let far_left = tan.perp_dot(near_from) < 0.0;
            let far_dir = if kp[i].abs() < FLAT_KAPPA {
                // Flat near surface: mirror the near ruling in the tangent.
                (2.0 * near_from.dot(tan) * tan - near_from).normalize_or(tan.perp())
            } else {
                // cot φ_far = (τ + ψ′) / κ_n, φ_far measured anticlockwise from T.
                let (b, _) = crate::crease::beta_from_cot(tau + dpsi[i], kn);
                let phi = if far_left {
                    b
                } else {
                    b - std::f64::consts::PI
                };
                DVec2::from_angle(phi).rotate(tan)
            };
            CreasePoint {
                kappa_g: kg,
                kappa_n: kn,
                tau_g,
                psi: psi[i],
                dpsi: dpsi[i],
                tau,
                alpha: kn.abs().atan2(kg.abs()),
                far_dir,
                tangent: tan,
                far_left,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn smoothed_derivative_keeps_parabolas_and_spreads_a_kink() {
        let s: Vec<f64> = (0..60)
            .map(|i| i as f64 * 1.3 + 0.2 * (i as f64).sin())
            .collect();
        let f: Vec<f64> = s.iter().map(|x| 0.5 * x * x - x).collect();
        for h in [0.0, 5.0, 20.0] {
            for (x, dx) in s.iter().zip(smoothed_derivative(&s, &f, h)) {
                assert!((dx - (x - 1.0)).abs() < 1e-9, "h {h}, {x}: {dx}");
            }
        }
        // |x − 30|: the slope jumps from −1 to 1; the window turns it over ±h.
        let f: Vec<f64> = s.iter().map(|x| (x - 30.0).abs()).collect();
        let d = smoothed_derivative(&s, &f, 10.0);
        for (x, dx) in s.iter().zip(&d) {
            if (x - 30.0).abs() > 12.0 {
                assert!((dx.abs() - 1.0).abs() < 1e-9, "{x}: {dx}");
            }
            assert!(dx.abs() <= 1.0 + 1e-9);
        }
        assert!(
            d.windows(2).all(|w| w[1] >= w[0] - 1e-12),
            "monotone across the kink"
        );
    }
}
