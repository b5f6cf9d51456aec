//! Additional creases as clamped cubic B-splines (paper §3.2.2): six control points and the
//! knot vector {0,0,0,0,1,2,3,3,3,3} (the paper's "degree four" is the order), parameter
//! t ∈ [0, 3]; the curve starts at the first control point and ends at the last.
//!
//! Each of the three knot spans is converted to a cubic polynomial in power form, so that
//! intersections with lines are found exactly as roots of cubics.

use glam::DVec2;

/// Number of control points of an additional crease.
pub const CONTROL_POINTS: usize = 6;
const KNOTS: [f64; 10] = [0.0, 0.0, 0.0, 0.0, 1.0, 2.0, 3.0, 3.0, 3.0, 3.0];

/// A clamped cubic B-spline curve with six control points (mm).
#[derive(Clone, Debug, PartialEq)]
pub struct BSpline {
    /// Control points, mm.
    pub points: [DVec2; CONTROL_POINTS],
    /// Power-form coefficients of span `i` (t ∈ [i, i+1], u = t − i): `c0 + c1 u + c2 u² + c3 u³`.
    spans: [[DVec2; 4]; 3],
}

/// All six basis values N_{i,3}(t), i = 0..5 (zero outside [0, 3]; t = 3 belongs to the
/// last span): the four non-zero ones by the Cox–de Boor triangle (Piegl & Tiller, The NURBS
/// Book, algorithm A2.2).
fn basis_all(t: f64) -> [f64; CONTROL_POINTS] {
    let mut out = [0.0; CONTROL_POINTS];
    if !(0.0..=3.0).contains(&t) {
        return out;
    }
    // Knot span s: KNOTS[s] <= t < KNOTS[s + 1], s = 3, 4, 5.
    let s = 3 + (t.floor() as usize).min(2);
    let mut n = [1.0, 0.0, 0.0, 0.0];
    let (mut left, mut right) = ([0.0; 4], [0.0; 4]);
    for j in 1..4 {
        left[j] = t - KNOTS[s + 1 - j];
        right[j] = KNOTS[s + j] - t;
        let mut saved = 0.0;
        for r in 0..j {
            let temp = n[r] / (right[r + 1] + left[j - r]);
            n[r] = saved + right[r + 1] * temp;
            saved = left[j - r] * temp;
        }
        n[j] = saved;
    }
    out[s - 3..=s].copy_from_slice(&n);
    out
}

impl BSpline {
    /// The spline with these control points.
    pub fn new(points: [DVec2; CONTROL_POINTS]) -> Self {
        // Sample each span at 4 points and solve the 4×4 Vandermonde system for power form.
        let mut spans = [[DVec2::ZERO; 4]; 3];
        let us = [0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0];
        for (si, span) in spans.iter_mut().enumerate() {
            let vals: Vec<DVec2> = us
                .iter()
                .map(|&u| {
                    let t = si as f64 + u;
                    let nb = basis_all(t);
                    (0..CONTROL_POINTS).map(|k| nb[k] * points[k]).sum()
                })
                .collect();
            // Newton divided differences on equally spaced nodes, then expand.
            let h = 1.0 / 3.0;
            let d1: Vec<DVec2> = (0..3).map(|k| (vals[k + 1] - vals[k]) / h).collect();
            let d2: Vec<DVec2> = (0..2).map(|k| (d1[k + 1] - d1[k]) / (2.0 * h)).collect();
            let d3 = (d2[1] - d2[0]) / (3.0 * h);
            // p(u) = v0 + d1 u + d2 u (u − h) + d3 u (u − h)(u − 2h)
            let c0 = vals[0];
            let c1 = d1[0] - d2[0] * h + d3 * 2.0 * h * h;
            let c2 = d2[0] - d3 * 3.0 * h;
            let c3 = d3;
            *span = [c0, c1, c2, c3];
        }
        Self { points, spans }
    }

    /// Point at parameter t ∈ [0, 3] (clamped).
    pub fn point(&self, t: f64) -> DVec2 {
        let (i, u) = Self::span_of(t);
        let c = &self.spans[i];
        c[0] + u * (c[1] + u * (c[2] + u * c[3]))
    }

    /// First derivative dB/dt.
    pub fn derivative(&self, t: f64) -> DVec2 {
        let (i, u) = Self::span_of(t);
        let c = &self.spans[i];
        c[1] + u * (2.0 * c[2] + u * 3.0 * c[3])
    }

    /// Second derivative d²B/dt².
    pub fn second_derivative(&self, t: f64) -> DVec2 {
        let (i, u) = Self::span_of(t);
        let c = &self.spans[i];
        2.0 * c[2] + 6.0 * u * c[3]
    }

    fn span_of(t: f64) -> (usize, f64) {
        let t = t.clamp(0.0, 3.0);
        let i = (t.floor() as usize).min(2);
        (i, t - i as f64)
    }

    /// All parameters t ∈ [0, 3] where the curve meets the line through `p` with direction
    /// `d` (exact roots of the span cubics), increasing.
    pub fn line_hits(&self, p: DVec2, d: DVec2) -> Vec<f64> {
        let n = d.perp();
        let mut out = Vec::new();
        for (si, c) in self.spans.iter().enumerate() {
            let coef = [n.dot(c[0] - p), n.dot(c[1]), n.dot(c[2]), n.dot(c[3])];
            // Bernstein coefficients on [0, 1]: all of one sign means no root in this span.
            let b = [
                coef[0],
                coef[0] + coef[1] / 3.0,
                coef[0] + (2.0 * coef[1] + coef[2]) / 3.0,
                coef[0] + coef[1] + coef[2] + coef[3],
            ];
            if b.iter().all(|&x| x > 0.0) || b.iter().all(|&x| x < 0.0) {
                continue;
            }
            for u in cubic_roots_in_unit(coef) {
                let t = si as f64 + u;
                if out.last().is_none_or(|&l: &f64| (t - l).abs() > 1e-12) {
                    out.push(t);
                }
            }
        }
        out
    }

    /// Arc length from t = 0 to t = 3 by 8-point Gauss–Legendre per quarter span, mm.
    pub fn length(&self) -> f64 {
        let mut l = 0.0;
        let n = 12;
        for k in 0..n {
            let (a, b) = (3.0 * k as f64 / n as f64, 3.0 * (k + 1) as f64 / n as f64);
            l += gauss5(|t| self.derivative(t).length(), a, b);
        }
        l
    }

    /// Least-squares fit of a free-hand stroke (mm), end points fixed at the stroke's ends,
    /// chord-length parametrisation, a few rounds of parameter correction. `None` when the
    /// stroke has fewer than two distinct points, ends where it starts, or is too large for
    /// its length to be finite.
    pub fn fit(stroke: &[DVec2]) -> Option<Self> {
        let pts: Vec<DVec2> = stroke.iter().copied().filter(|p| p.is_finite()).collect();
        // (Coordinates so large that the stroke's length is not finite make no curve.)
        let length: f64 = pts.windows(2).map(|w| (w[1] - w[0]).length()).sum();
        if pts.len() < 2 || !length.is_finite() {
            return None;
        }
        // A stroke of a few points (typed, or a quick flick) leaves the four free control
        // points underdetermined: fit the smooth curve through them instead.
        let pts = if pts.len() < FIT_MIN_POINTS {
            through_points(&pts, FIT_MIN_POINTS)
        } else {
            pts
        };
        let (a, b) = (pts[0], pts[pts.len() - 1]);
        let total: f64 = pts.windows(2).map(|w| (w[1] - w[0]).length()).sum();
        if total <= 1e-9 || (b - a).length() <= 1e-9 {
            return None;
        }
        let mut ts = Vec::with_capacity(pts.len());
        let mut acc = 0.0;
        ts.push(0.0);
        for w in pts.windows(2) {
            acc += (w[1] - w[0]).length();
            ts.push(3.0 * acc / total);
        }
        let mut ctrl = [DVec2::ZERO; CONTROL_POINTS];
        for (k, c) in ctrl.iter_mut().enumerate() {
            *c = a.lerp(b, k as f64 / 5.0);
        }
        let mut curve = Self::new(ctrl);
        for _round in 0..4 {
            // Normal equations for the 4 interior points (ends fixed).
            let mut m = [[0.0f64; 4]; 4];
            let mut rx = [0.0f64; 4];
            let mut ry = [0.0f64; 4];
            for (p, &t) in pts.iter().zip(&ts) {
                let nb = basis_all(t);
                let r = *p - nb[0] * a - nb[5] * b;
                for i in 0..4 {
                    for j in 0..4 {
                        m[i][j] += nb[i + 1] * nb[j + 1];
                    }
                    rx[i] += nb[i + 1] * r.x;
                    ry[i] += nb[i + 1] * r.y;
                }
            }
            for (i, row) in m.iter_mut().enumerate() {
                row[i] += 1e-9; // keeps short strokes solvable
            }
            let sx = solve_dense(m, rx)?;
            let sy = solve_dense(m, ry)?;
            ctrl = [
                a,
                DVec2::new(sx[0], sy[0]),
                DVec2::new(sx[1], sy[1]),
                DVec2::new(sx[2], sy[2]),
                DVec2::new(sx[3], sy[3]),
                b,
            ];
            curve = Self::new(ctrl);
            // Parameter correction: one Newton step towards the nearest curve point.
            for (p, t) in pts.iter().zip(ts.iter_mut()) {
                let q = curve.point(*t) - *p;
                let d1 = curve.derivative(*t);
                let d2 = curve.second_derivative(*t);
                let den = d1.length_squared() + q.dot(d2);
                if den.abs() > 1e-12 {
                    *t = (*t - q.dot(d1) / den).clamp(0.0, 3.0);
                }
            }
        }
        // The refinement minimises each point's distance to the nearest part of the curve,
        // which leaves stretches of curve with no point near them free: on a stroke that six
        // control points cannot follow (a spiral, a scribble) it can wander off. It is kept
        // only where the curve stays as close to the stroke as the first fit.
        let refined = refine_fit(curve.clone(), &pts, &mut ts);
        let curve = if off_polyline(&refined, &pts) <= off_polyline(&curve, &pts) + 1e-9 {
            refined
        } else {
            curve
        };
        curve.points.iter().all(|p| p.is_finite()).then_some(curve)
    }
}

/// The largest distance (mm) of `curve`, sampled at 201 points, from the polyline `pts`.
fn off_polyline(curve: &BSpline, pts: &[DVec2]) -> f64 {
    (0..=200)
        .map(|k| {
            let q = curve.point(3.0 * k as f64 / 200.0);
            pts.windows(2)
                .map(|w| {
                    let d = w[1] - w[0];
                    let u = ((q - w[0]).dot(d) / d.length_squared().max(1e-300)).clamp(0.0, 1.0);
                    (w[0] + u * d - q).length_squared()
                })
                .fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max)
        .sqrt()
}

/// Sum of squared distances (mm²) of the stroke points `pts` from `curve` at parameters `ts`.
fn fit_error(curve: &BSpline, pts: &[DVec2], ts: &[f64]) -> f64 {
    pts.iter()
        .zip(ts)
        .map(|(p, &t)| (curve.point(t) - *p).length_squared())
        .sum()
}

/// The orthogonal-distance fit of `curve` (ends fixed) to `pts` from the parameters `ts`:
/// Levenberg–Marquardt on the four interior control points and every point's parameter
/// together (the parameters eliminated by their Schur complement, one 8 × 8 solve a step).
/// Alternating the control points' least squares with parameter corrections stalls a
/// fraction of a millimetre off a curve that passes through every point exactly; this
/// converges to it. Only steps that lower the error are taken.
fn refine_fit(mut curve: BSpline, pts: &[DVec2], ts: &mut [f64]) -> BSpline {
    let n = pts.len();
    let mut err = fit_error(&curve, pts, ts);
    let mut mu = 1e-6;
    for _ in 0..30 {
        // Done at 1 µm RMS (the control points' slide along the curve, which barely moves
        // it, converges slowly beyond that).
        if err <= 1e-6 * n as f64 {
            break;
        }
        // Normal equations in (x₁…x₄, y₁…y₄) with each interior t eliminated.
        let mut s = [[0.0f64; 8]; 8];
        let mut rhs = [0.0f64; 8];
        let mut rows = Vec::with_capacity(n);
        for (i, (p, &t)) in pts.iter().zip(ts.iter()).enumerate() {
            let nb = basis_all(t);
            let r = curve.point(t) - *p;
            let mut jc = [[0.0f64; 8]; 2];
            jc[0][..4].copy_from_slice(&nb[1..5]);
            jc[1][4..].copy_from_slice(&nb[1..5]);
            for (row, rv) in jc.iter().zip([r.x, r.y]) {
                for a in 0..8 {
                    rhs[a] -= row[a] * rv;
                    for b in 0..8 {
                        s[a][b] += row[a] * row[b];
                    }
                }
            }
            // The ends stay at the curve's ends.
            if i == 0 || i + 1 == n {
                rows.push(None);
                continue;
            }
            let d = curve.derivative(t);
            let dd = d.length_squared() * (1.0 + mu);
            if dd <= 1e-18 {
                rows.push(None);
                continue;
            }
            // B = J_cᵀ J_t, g_t = J_tᵀ r.
            let mut bv = [0.0f64; 8];
            for k in 0..8 {
                bv[k] = jc[0][k] * d.x + jc[1][k] * d.y;
            }
            let gt = d.dot(r);
            for a in 0..8 {
                rhs[a] += bv[a] * gt / dd;
                for b in 0..8 {
                    s[a][b] -= bv[a] * bv[b] / dd;
                }
            }
            rows.push(Some((bv, gt, dd)));
        }
        for (a, row) in s.iter_mut().enumerate() {
            row[a] += mu * row[a].abs().max(1e-12);
        }
        let Some(dc) = solve_dense(s, rhs) else {
            break;
        };
        let mut moved = curve.points;
        for k in 0..4 {
            moved[k + 1] += DVec2::new(dc[k], dc[k + 4]);
        }
        let trial = BSpline::new(moved);
        let mut tt = ts.to_vec();
        for (t, row) in tt.iter_mut().zip(&rows) {
            if let Some((bv, gt, dd)) = row {
                let bdc: f64 = bv.iter().zip(&dc).map(|(b, c)| b * c).sum();
                *t = (*t - (gt + bdc) / dd).clamp(0.0, 3.0);
            }
        }
        let e = fit_error(&trial, pts, &tt);
        if e.is_finite() && e < err {
            curve = trial;
            ts.copy_from_slice(&tt);
            let gain = err - e;
            err = e;
            mu = (mu * 0.3).max(1e-12);
            if gain <= 1e-12 * err {
                break;
            }
        } else {
            mu *= 10.0;
            if mu > 1e6 {
                break;
            }
        }
    }
    curve
}

fn gauss5(f: impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    const X: [f64; 5] = [
        0.0,
        0.538_469_310_105_683,
        -0.538_469_310_105_683,
        0.906_179_845_938_664,
        -0.906_179_845_938_664,
    ];
    const W: [f64; 5] = [
        0.568_888_888_888_889,
        0.478_628_670_499_366,
        0.478_628_670_499_366,
        0.236_926_885_056_189,
        0.236_926_885_056_189,
    ];
    let (m, h) = (0.5 * (a + b), 0.5 * (b - a));
    X.iter().zip(W).map(|(x, w)| w * f(m + h * x)).sum::<f64>() * h
}

/// Solves the `N × N` system `m x = r` by Gaussian elimination with partial pivoting;
/// `None` when it is singular.
fn solve_dense<const N: usize>(mut m: [[f64; N]; N], mut r: [f64; N]) -> Option<[f64; N]> {
    for c in 0..N {
        let piv = (c..N).max_by(|&a, &b| m[a][c].abs().total_cmp(&m[b][c].abs()))?;
        if m[piv][c].abs() < 1e-300 {
            return None;
        }
        m.swap(c, piv);
        r.swap(c, piv);
        for row in c + 1..N {
            let f = m[row][c] / m[c][c];
            let pivot_row = m[c];
            for (x, p) in m[row][c..].iter_mut().zip(&pivot_row[c..]) {
                *x -= f * p;
            }
            r[row] -= f * r[c];
        }
    }
    let mut x = [0.0; N];
    for c in (0..N).rev() {
        let s: f64 = (c + 1..N).map(|k| m[c][k] * x[k]).sum();
        x[c] = (r[c] - s) / m[c][c];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// Real roots in [0, 1] of `c0 + c1 u + c2 u² + c3 u³`, by sign changes on a fine grid of
/// the cubic's monotone pieces and bisection polished with Newton steps.
fn cubic_roots_in_unit(c: [f64; 4]) -> Vec<f64> {
    let f = |u: f64| c[0] + u * (c[1] + u * (c[2] + u * c[3]));
    let df = |u: f64| c[1] + u * (2.0 * c[2] + u * 3.0 * c[3]);
    // Split [0, 1] at the critical points, so each piece is monotone.
    let mut cuts = vec![0.0, 1.0];
    let (a, b, cc) = (3.0 * c[3], 2.0 * c[2], c[1]);
    if a.abs() > 1e-300 {
        let disc = b * b - 4.0 * a * cc;
        if disc >= 0.0 {
            let s = disc.sqrt();
            for u in [(-b - s) / (2.0 * a), (-b + s) / (2.0 * a)] {
                if u > 0.0 && u < 1.0 {
                    cuts.push(u);
                }
            }
        }
    } else if b.abs() > 1e-300 {
        let u = -cc / b;
        if u > 0.0 && u < 1.0 {
            cuts.push(u);
        }
    }
    cuts.sort_by(f64::total_cmp);
    let mut out = Vec::new();
    for w in cuts.windows(2) {
        let (mut lo, mut hi) = (w[0], w[1]);
        let (flo, fhi) = (f(lo), f(hi));
        if flo == 0.0 {
            out.push(lo);
            continue;
        }
        if flo.signum() == fhi.signum() {
            continue;
        }
        // Safeguarded Newton: a Newton step when it stays inside the bracket, else bisection.
        let mut u = 0.5 * (lo + hi);
        for _ in 0..100 {
            let fu = f(u);
            if fu == 0.0 {
                break;
            }
            if fu.signum() == flo.signum() {
                lo = u;
            } else {
                hi = u;
            }
            let d = df(u);
            let newton = if d != 0.0 { u - fu / d } else { f64::NAN };
            let next = if newton > lo && newton < hi {
                newton
            } else {
                0.5 * (lo + hi)
            };
            if (next - u).abs() <= 1e-16 * (1.0 + u.abs()) || hi - lo <= f64::EPSILON {
                u = next;
                break;
            }
            u = next;
        }
        let d = df(u);
        if d.abs() > 1e-300 {
            let v = u - f(u) / d;
            if v >= w[0] && v <= w[1] {
                u = v;
            }
        }
        out.push(u);
    }
    if f(1.0) == 0.0 {
        out.push(1.0);
    }
    out.sort_by(f64::total_cmp);
    out.dedup_by(|a, b| (*a - *b).abs() < 1e-13);
    out
}

/// Strokes of fewer points are fitted as the smooth curve through them, sampled at this many
/// points ([`BSpline::fit`], [`through_points`]).
pub const FIT_MIN_POINTS: usize = 64;

/// About `n` points along the centripetal Catmull–Rom curve through `pts` (at least two
/// points): a smooth curve that passes through every point, without cusps or loops between
/// unevenly spaced ones; the ends are extended by reflecting their neighbours. Segments get
/// points in proportion to their chord lengths; coincident points are dropped.
pub fn through_points(pts: &[DVec2], n: usize) -> Vec<DVec2> {
    let mut p: Vec<DVec2> = Vec::with_capacity(pts.len() + 2);
    for &q in pts {
        if p.last().is_none_or(|l: &DVec2| (*l - q).length() > 1e-9) {
            p.push(q);
        }
    }
    if p.len() < 2 {
        return p;
    }
    let (first, last) = (2.0 * p[0] - p[1], 2.0 * p[p.len() - 1] - p[p.len() - 2]);
    p.insert(0, first);
    p.push(last);
    let total: f64 = p[1..p.len() - 1]
        .windows(2)
        .map(|w| (w[1] - w[0]).length())
        .sum();
    let mut out = vec![p[1]];
    for i in 1..p.len() - 2 {
        let [p0, p1, p2, p3] = [p[i - 1], p[i], p[i + 1], p[i + 2]];
        // Knots spaced by the square roots of the chord lengths (centripetal).
        let step = |a: DVec2, b: DVec2| (b - a).length().sqrt().max(1e-12);
        let t1 = step(p0, p1);
        let t2 = t1 + step(p1, p2);
        let t3 = t2 + step(p2, p3);
        let k = (((p2 - p1).length() / total * n as f64).ceil() as usize).max(1);
        for j in 1..=k {
            let t = t1 + (t2 - t1) * j as f64 / k as f64;
            let lerp = |a: DVec2, b: DVec2, ta: f64, tb: f64| {
                a * ((tb - t) / (tb - ta)) + b * ((t - ta) / (tb - ta))
            };
            let a1 = lerp(p0, p1, 0.0, t1);
            let a2 = lerp(p1, p2, t1, t2);
            let a3 = lerp(p2, p3, t2, t3);
            let b1 = lerp(a1, a2, 0.0, t2);
            let b2 = lerp(a2, a3, t1, t3);
            out.push(if j == k { p2 } else { lerp(b1, b2, t1, t2) });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The basis by its defining recursion, as the reference for `basis_all`.
    fn cox_de_boor(i: usize, p: usize, t: f64) -> f64 {
        if p == 0 {
            let (a, b) = (KNOTS[i], KNOTS[i + 1]);
            // Closed at the right end so that t = 3 is on the last span.
            return if (a <= t && t < b) || (t == 3.0 && b == 3.0 && a < b) {
                1.0
            } else {
                0.0
            };
        }
        let mut v = 0.0;
        let d1 = KNOTS[i + p] - KNOTS[i];
        if d1 > 0.0 {
            v += (t - KNOTS[i]) / d1 * cox_de_boor(i, p - 1, t);
        }
        let d2 = KNOTS[i + p + 1] - KNOTS[i + 1];
        if d2 > 0.0 {
            v += (KNOTS[i + p + 1] - t) / d2 * cox_de_boor(i + 1, p - 1, t);
        }
        v
    }

    fn sample() -> BSpline {
        BSpline::new([
            DVec2::new(122.15, -10.65),
            DVec2::new(134.53, 10.47),
            DVec2::new(152.26, 57.07),
            DVec2::new(155.41, 131.06),
            DVec2::new(140.90, 178.23),
            DVec2::new(129.74, 200.0),
        ])
    }

    #[test]
    fn clamped_ends_and_partition_of_unity() {
        let b = sample();
        assert!((b.point(0.0) - b.points[0]).length() < 1e-12);
        assert!((b.point(3.0) - b.points[5]).length() < 1e-12);
        for k in 0..=30 {
            let t = k as f64 * 0.1;
            let nb = basis_all(t);
            let s: f64 = nb.iter().sum();
            assert!((s - 1.0).abs() < 1e-12, "t = {t}: {s}");
            for (i, v) in nb.iter().enumerate() {
                let r = cox_de_boor(i, 3, t);
                assert!((v - r).abs() < 1e-14, "N_{i}({t}) = {v}, recursion {r}");
            }
            let direct: DVec2 = (0..6).map(|i| nb[i] * b.points[i]).sum();
            assert!((direct - b.point(t)).length() < 1e-10);
        }
        // C2 at the inner knots.
        for t in [1.0, 2.0] {
            let l = b.second_derivative(t - 1e-12);
            let r = b.second_derivative(t + 1e-12);
            assert!((l - r).length() < 1e-6);
        }
    }

    #[test]
    fn line_hits_are_on_the_curve_and_the_line() {
        let b = sample();
        let p = DVec2::new(0.0, 100.0);
        let d = DVec2::new(1.0, 0.05).normalize();
        let hits = b.line_hits(p, d);
        assert_eq!(hits.len(), 1);
        let q = b.point(hits[0]);
        assert!((q - p).perp_dot(d).abs() < 1e-10, "{q}");
    }

    /// The largest distance (mm) of `f`, sampled at 301 points, from the nearest of `dense`.
    fn worst_off(f: &BSpline, dense: &[DVec2]) -> f64 {
        (0..=300)
            .map(|k| {
                let q = f.point(k as f64 * 0.01);
                dense
                    .iter()
                    .map(|p| (*p - q).length())
                    .fold(f64::INFINITY, f64::min)
            })
            .fold(0.0, f64::max)
    }

    /// Points exactly on a spline give it back to micrometres: the orthogonal-distance
    /// refinement ([`refine_fit`]; alternating least squares and parameter corrections alone
    /// stalled 0.2 mm off, which moved fig10d's L1 from no crossing to 14 556 mm²).
    #[test]
    fn points_on_a_spline_give_it_back() {
        // fig10d's L1, which turns through 130°.
        let b = BSpline::new(
            [
                [68.235258, 200.0],
                [72.797919, 181.046499],
                [77.710633, 138.565608],
                [59.553091, 91.717353],
                [22.724742, 86.290662],
                [-5.691032, 93.744955],
            ]
            .map(DVec2::from),
        );
        let dense: Vec<DVec2> = (0..=30_000).map(|k| b.point(k as f64 * 1e-4)).collect();
        for n in [100, 1000] {
            let pts: Vec<DVec2> = (0..n)
                .map(|k| b.point(3.0 * k as f64 / (n - 1) as f64))
                .collect();
            let worst = worst_off(&BSpline::fit(&pts).unwrap(), &dense);
            // (The dense samples are under 0.01 mm apart: the measure's floor is half that.)
            assert!(worst < 0.012, "{n} points: {worst} mm off");
        }
    }

    /// A stroke six control points cannot follow (a spiral) is fitted no worse than by the
    /// first least-squares fit: the orthogonal refinement, free where no point is near the
    /// curve, once sent it 386 mm off the stroke.
    #[test]
    fn a_stroke_the_spline_cannot_follow_does_not_send_it_away() {
        let spiral: Vec<DVec2> = (0..2000)
            .map(|k| {
                let th = 20.0 * k as f64 / 1999.0;
                DVec2::new(100.0, 100.0) + (5.0 + 4.0 * th) * DVec2::from_angle(th)
            })
            .collect();
        let f = BSpline::fit(&spiral).unwrap();
        let off = off_polyline(&f, &spiral);
        assert!(off < 40.0, "{off} mm off the spiral");
    }

    #[test]
    fn fit_reproduces_a_spline() {
        let b = sample();
        let stroke: Vec<DVec2> = (0..=3000).map(|k| b.point(k as f64 * 0.001)).collect();
        let worst = worst_off(&BSpline::fit(&stroke).unwrap(), &stroke);
        assert!(worst < 0.05, "fit is {worst} mm off the stroke");
        assert!(BSpline::fit(&[DVec2::ONE]).is_none());
        assert!(BSpline::fit(&[DVec2::ONE, DVec2::ONE]).is_none());
        // A stroke whose length overflows (it made a curve with interior points at 0).
        let huge = [
            DVec2::new(-5.0, 93.0),
            DVec2::new(1e160, 90.0),
            DVec2::new(68.0, 200.0),
        ];
        assert!(BSpline::fit(&huge).is_none());
    }

    /// A stroke of a few points is fitted as the smooth curve through them: points taken on
    /// a spline give back that spline within a fraction of a millimetre (an underdetermined
    /// fit of three points once swung its control points 120 mm away), and a straight
    /// stroke a straight curve; the ends are the stroke's ends.
    #[test]
    fn a_stroke_of_few_points_follows_the_curve_through_them() {
        let b = sample();
        let on_b: Vec<DVec2> = (0..=6).map(|k| b.point(0.5 * k as f64)).collect();
        let line = vec![DVec2::new(0.0, 0.0), DVec2::new(100.0, 50.0)];
        let three = vec![
            DVec2::new(-5.0, 150.0),
            DVec2::new(40.0, 175.0),
            DVec2::new(95.0, 205.0),
        ];
        for (stroke, want, tol) in [(on_b, Some(b), 0.3), (line, None, 1e-6), (three, None, 0.2)] {
            let f = BSpline::fit(&stroke).unwrap();
            assert_eq!(f.points[0], stroke[0]);
            assert_eq!(f.points[5], stroke[stroke.len() - 1]);
            // Distance of the fit from the wanted curve (or from the stroke's polyline).
            let dense: Vec<DVec2> = match want {
                Some(w) => (0..=3000).map(|k| w.point(k as f64 * 0.001)).collect(),
                None => (0..=3000)
                    .flat_map(|k| {
                        let u = k as f64 / 3000.0;
                        stroke.windows(2).map(move |w| w[0].lerp(w[1], u))
                    })
                    .collect(),
            };
            let worst = worst_off(&f, &dense);
            assert!(worst < tol, "{stroke:?}: {worst} mm off");
        }
    }
}
