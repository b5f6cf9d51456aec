//! Natural cubic spline interpolation of control values along arc length.
//!
//! The paper (§3.2.1) interpolates the parameter values given at the control points "by the
//! spline curve of degree three" to every vertex of the crease. We use the *natural* cubic
//! spline (second derivative zero at both ends), solved with the Thomas algorithm, on
//! arbitrary increasing knots. With two knots it is the straight line between them, with one
//! it is a constant.

/// A natural cubic spline `f(s)` through `(knots[i], values[i])`.
#[derive(Clone, Debug, PartialEq)]
pub struct CubicSpline {
    knots: Vec<f64>,
    values: Vec<f64>,
    /// Second derivatives at the knots (`M_i` in the usual notation).
    second: Vec<f64>,
}

impl CubicSpline {
    /// Builds the natural spline. `knots` must be strictly increasing and as long as
    /// `values`, with at least one point (checked by the design validation before this).
    pub fn natural(knots: &[f64], values: &[f64]) -> Self {
        assert_eq!(
            knots.len(),
            values.len(),
            "spline: knots and values differ in length"
        );
        assert!(!knots.is_empty(), "spline: no knots");
        let n = knots.len();
        let mut second = vec![0.0; n];
        if n > 2 {
            // Tridiagonal system for M_1..M_{n-2}, M_0 = M_{n-1} = 0.
            let m = n - 2;
            let mut diag = vec![0.0; m];
            let mut upper = vec![0.0; m];
            let mut rhs = vec![0.0; m];
            for i in 0..m {
                let h0 = knots[i + 1] - knots[i];
                let h1 = knots[i + 2] - knots[i + 1];
                diag[i] = 2.0 * (h0 + h1);
                upper[i] = h1;
                rhs[i] =
                    6.0 * ((values[i + 2] - values[i + 1]) / h1 - (values[i + 1] - values[i]) / h0);
            }
            // Forward sweep (the sub-diagonal entry of row i is h0 of row i, = upper[i-1]).
            for i in 1..m {
                let w = upper[i - 1] / diag[i - 1];
                diag[i] -= w * upper[i - 1];
                rhs[i] -= w * rhs[i - 1];
            }
            second[m] = rhs[m - 1] / diag[m - 1];
            for i in (0..m - 1).rev() {
                second[i + 1] = (rhs[i] - upper[i] * second[i + 2]) / diag[i];
            }
        }
        Self {
            knots: knots.to_vec(),
            values: values.to_vec(),
            second,
        }
    }

    /// The interval `i` with `knots[i] <= s <= knots[i+1]` (clamped to the ends).
    fn interval(&self, s: f64) -> usize {
        let n = self.knots.len();
        if n < 2 {
            return 0;
        }
        match self.knots.partition_point(|&k| k <= s) {
            0 => 0,
            p if p >= n => n - 2,
            p => p - 1,
        }
    }

    /// Value and first and second derivative at `s`. Outside the knots the end cubic is
    /// continued (for a natural spline that is the end tangent line plus a small cubic term).
    pub fn eval(&self, s: f64) -> (f64, f64, f64) {
        let n = self.knots.len();
        if n == 1 {
            return (self.values[0], 0.0, 0.0);
        }
        let i = self.interval(s);
        let (x0, x1) = (self.knots[i], self.knots[i + 1]);
        let (y0, y1) = (self.values[i], self.values[i + 1]);
        let (m0, m1) = (self.second[i], self.second[i + 1]);
        let h = x1 - x0;
        let a = (x1 - s) / h;
        let b = (s - x0) / h;
        let v = a * y0 + b * y1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0;
        let d = (y1 - y0) / h + ((1.0 - 3.0 * a * a) * m0 + (3.0 * b * b - 1.0) * m1) * h / 6.0;
        let dd = a * m0 + b * m1;
        (v, d, dd)
    }

    /// Value at `s`.
    pub fn value(&self, s: f64) -> f64 {
        self.eval(s).0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_and_is_natural() {
        let knots = [0.0, 1.0, 2.5, 4.0, 5.0];
        let values = [1.0, -2.0, 0.5, 3.0, 2.0];
        let s = CubicSpline::natural(&knots, &values);
        for (k, v) in knots.iter().zip(values) {
            assert!((s.value(*k) - v).abs() < 1e-12);
        }
        assert!(s.eval(0.0).2.abs() < 1e-12);
        assert!(s.eval(5.0).2.abs() < 1e-12);
        // C2 continuity at an interior knot.
        let l = s.eval(2.5 - 1e-9);
        let r = s.eval(2.5 + 1e-9);
        assert!((l.1 - r.1).abs() < 1e-6 && (l.2 - r.2).abs() < 1e-6);
    }

    #[test]
    fn reproduces_linear_data_exactly() {
        let knots: Vec<f64> = (0..7).map(|i| i as f64 * 32.5).collect();
        let values: Vec<f64> = knots.iter().map(|s| 0.7 - 0.002 * s).collect();
        let sp = CubicSpline::natural(&knots, &values);
        for i in 0..100 {
            let x = i as f64 * 1.95;
            let (v, d, dd) = sp.eval(x);
            assert!((v - (0.7 - 0.002 * x)).abs() < 1e-13);
            assert!((d + 0.002).abs() < 1e-13);
            assert!(dd.abs() < 1e-13);
        }
    }

    #[test]
    fn derivative_matches_finite_difference() {
        let knots = [0.0, 1.0, 2.0, 3.0];
        let values = [0.0, 1.0, 0.0, 2.0];
        let sp = CubicSpline::natural(&knots, &values);
        for x in [0.3, 1.2, 2.7] {
            let e = 1e-6;
            let fd = (sp.value(x + e) - sp.value(x - e)) / (2.0 * e);
            assert!((sp.eval(x).1 - fd).abs() < 1e-8);
        }
    }
}
