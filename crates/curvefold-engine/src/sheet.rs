//! The rectangular sheet: containment, ray exits, and the perimeter coordinate used to
//! walk its boundary.

use glam::DVec2;

/// Tolerance for "on the boundary", mm.
pub const ON_BOUNDARY_TOL: f64 = 1e-7;

/// The sheet `[0, w] × [0, h]`, mm.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rect {
    /// Width, mm.
    pub w: f64,
    /// Height, mm.
    pub h: f64,
}

impl Rect {
    /// The design's sheet.
    pub fn of(sheet: &crate::design::Sheet) -> Self {
        Self {
            w: sheet.width,
            h: sheet.height,
        }
    }

    /// Whether `p` is inside or on the boundary, within `tol`.
    pub fn contains(&self, p: DVec2, tol: f64) -> bool {
        p.x >= -tol && p.y >= -tol && p.x <= self.w + tol && p.y <= self.h + tol
    }

    /// Distance from the boundary (0 on it, negative outside).
    pub fn inset(&self, p: DVec2) -> f64 {
        p.x.min(p.y).min(self.w - p.x).min(self.h - p.y)
    }

    /// Whether `p` lies on the boundary within [`ON_BOUNDARY_TOL`].
    pub fn on_boundary(&self, p: DVec2) -> bool {
        self.contains(p, ON_BOUNDARY_TOL) && self.inset(p) <= ON_BOUNDARY_TOL
    }

    /// Distance `t ≥ 0` along the unit direction `d` from `p` (inside) to where the ray
    /// leaves the sheet; 0 when `p` is on the boundary and `d` points out.
    pub fn ray_exit(&self, p: DVec2, d: DVec2) -> f64 {
        let mut t = f64::INFINITY;
        if d.x > 0.0 {
            t = t.min((self.w - p.x) / d.x);
        } else if d.x < 0.0 {
            t = t.min(-p.x / d.x);
        }
        if d.y > 0.0 {
            t = t.min((self.h - p.y) / d.y);
        } else if d.y < 0.0 {
            t = t.min(-p.y / d.y);
        }
        if t.is_finite() { t.max(0.0) } else { 0.0 }
    }

    /// The point on the boundary nearest to `p`, exactly on it.
    pub fn snap(&self, p: DVec2) -> DVec2 {
        let q = p.clamp(DVec2::ZERO, DVec2::new(self.w, self.h));
        let d = [q.y, self.w - q.x, self.h - q.y, q.x];
        let m = (0..4).min_by(|&a, &b| d[a].total_cmp(&d[b])).unwrap_or(0);
        match m {
            0 => DVec2::new(q.x, 0.0),
            1 => DVec2::new(self.w, q.y),
            2 => DVec2::new(q.x, self.h),
            _ => DVec2::new(0.0, q.y),
        }
    }

    /// Perimeter length, mm.
    pub fn perimeter(&self) -> f64 {
        2.0 * (self.w + self.h)
    }

    /// Perimeter coordinate of a boundary point: 0 at (0, 0), increasing along
    /// (0,0) → (w,0) → (w,h) → (0,h) → (0,0), which is counter-clockwise in the sheet's own
    /// (x, y) coordinates (positive signed area).
    pub fn perimeter_u(&self, p: DVec2) -> f64 {
        let q = self.snap(p);
        let (w, h) = (self.w, self.h);
        let d = [q.y.abs(), (w - q.x).abs(), (h - q.y).abs(), q.x.abs()];
        let m = (0..4).min_by(|&a, &b| d[a].total_cmp(&d[b])).unwrap_or(0);
        let u = match m {
            0 => q.x,
            1 => w + q.y,
            2 => w + h + (w - q.x),
            _ => 2.0 * w + h + (h - q.y),
        };
        if u >= self.perimeter() - 1e-12 {
            0.0
        } else {
            u
        }
    }

    /// The four corners with their perimeter coordinates, in perimeter order.
    pub fn corners(&self) -> [(f64, DVec2); 4] {
        let (w, h) = (self.w, self.h);
        [
            (0.0, DVec2::ZERO),
            (w, DVec2::new(w, 0.0)),
            (w + h, DVec2::new(w, h)),
            (2.0 * w + h, DVec2::new(0.0, h)),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn perimeter_coordinate_runs_around() {
        let r = Rect { w: 200.0, h: 100.0 };
        assert_eq!(r.perimeter_u(DVec2::new(50.0, 0.0)), 50.0);
        assert_eq!(r.perimeter_u(DVec2::new(200.0, 30.0)), 230.0);
        assert_eq!(r.perimeter_u(DVec2::new(150.0, 100.0)), 350.0);
        assert_eq!(r.perimeter_u(DVec2::new(0.0, 90.0)), 510.0);
        assert_eq!(r.perimeter_u(DVec2::new(0.0, 0.0)), 0.0);
    }

    #[test]
    fn rays_leave_through_the_right_edge() {
        let r = Rect { w: 200.0, h: 200.0 };
        let t = r.ray_exit(DVec2::new(100.0, 100.0), DVec2::new(1.0, 1.0).normalize());
        assert!((t - 100.0 * 2f64.sqrt()).abs() < 1e-12);
        assert_eq!(r.ray_exit(DVec2::new(0.0, 0.0), DVec2::new(0.0, -1.0)), 0.0);
    }
}
