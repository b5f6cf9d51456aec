//! Rigid placements of flat faces in space, and the degree-4 vertex solve ("two cones").

use glam::{DVec2, DVec3};

/// An isometry of the sheet's plane into space: `p ↦ o3 + (p − o2).x · ex + (p − o2).y · ey`
/// with `ex`, `ey` orthonormal. Every face of a model is the image of its flat polygon under
/// one of these, which is what makes the model exactly developable.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rigid {
    /// A point of the flat face, mm.
    pub o2: DVec2,
    /// Its image, mm.
    pub o3: DVec3,
    /// Image of the sheet's +x direction.
    pub ex: DVec3,
    /// Image of the sheet's +y direction.
    pub ey: DVec3,
}

impl Rigid {
    /// The placement that sends `p2` to `p3`, the unit direction `a` to the unit vector `a3`,
    /// and puts the (non-parallel) direction `d` on the side of `a3` where `d3` lies, in the
    /// plane of `a3` and `d3`.
    pub fn from_frame(p2: DVec2, a: DVec2, d: DVec2, p3: DVec3, a3: DVec3, d3: DVec3) -> Self {
        let ap = a.perp();
        let side = if d.dot(ap) >= 0.0 { 1.0 } else { -1.0 };
        let f = d3 - d3.dot(a3) * a3;
        let g = side * f.normalize_or(a3.any_orthonormal_vector());
        Self {
            o2: p2,
            o3: p3,
            ex: a.x * a3 + ap.x * g,
            ey: a.y * a3 + ap.y * g,
        }
    }

    /// The flat placement `(x, y) ↦ (x, y, 0)`.
    pub fn identity() -> Self {
        Self {
            o2: DVec2::ZERO,
            o3: DVec3::ZERO,
            ex: DVec3::X,
            ey: DVec3::Y,
        }
    }

    /// Image of a point.
    pub fn apply(&self, p: DVec2) -> DVec3 {
        let q = p - self.o2;
        self.o3 + q.x * self.ex + q.y * self.ey
    }

    /// Image of a direction.
    pub fn dir(&self, d: DVec2) -> DVec3 {
        d.x * self.ex + d.y * self.ey
    }

    /// Unit normal of the placed face (image of the sheet's +z).
    pub fn normal(&self) -> DVec3 {
        self.ex.cross(self.ey)
    }
}

/// Result of the degree-4 vertex solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConeSolution {
    /// Unit direction at angle `acos(c1)` from `u1` and `acos(c2)` from `u2`.
    pub dir: DVec3,
    /// By how much (radians, approximately) the two cones miss each other; 0 when they
    /// meet. Positive means the flat sector angles cannot be closed in space here.
    pub miss: f64,
}

/// The unit vector `e` with `e·u1 = c1` and `e·u2 = c2` (the intersection of two circular
/// cones around the unit axes `u1`, `u2`), choosing of the two solutions the one nearer to
/// `hint`. When the cones do not meet, the direction in the plane of `u1` and `u2` that
/// comes closest is returned and the gap is reported in [`ConeSolution::miss`].
pub fn meet_cones(u1: DVec3, c1: f64, u2: DVec3, c2: f64, hint: DVec3) -> ConeSolution {
    // e = c1 u1 + s1 (cos φ w1 ± sin φ w2), with w1 the unit part of u2 normal to u1 and
    // w2 = u1 × w1; then e·u2 = c1 g + s1 m cos φ with g = u1·u2, m = |u2 − g u1|.
    let c1 = c1.clamp(-1.0, 1.0);
    let s1 = (1.0 - c1 * c1).sqrt();
    let g = u1.dot(u2);
    let perp = u2 - g * u1;
    let m = perp.length();
    let towards_hint = |miss: f64| {
        let w = hint - hint.dot(u1) * u1;
        let w = w.normalize_or(u1.any_orthonormal_vector());
        ConeSolution {
            dir: (c1 * u1 + s1 * w).normalize(),
            miss,
        }
    };
    if m < 1e-9 {
        // (Anti)parallel axes: the two rulings form one straight line, a free hinge; keep
        // the direction nearest the hint (the flat or fully folded limit).
        return towards_hint((c2 - c1 * g.signum()).abs());
    }
    let w1 = perp / m;
    let w2 = u1.cross(w1);
    if s1 * m < 1e-300 {
        return towards_hint((c2 - c1 * g).abs());
    }
    let cphi = (c2 - c1 * g) / (s1 * m);
    let miss = if cphi.abs() > 1.0 {
        (cphi.abs() - 1.0) * s1 * m
    } else {
        0.0
    };
    let cphi = cphi.clamp(-1.0, 1.0);
    let sphi = (1.0 - cphi * cphi).sqrt();
    let e1 = c1 * u1 + s1 * (cphi * w1 + sphi * w2);
    let e2 = c1 * u1 + s1 * (cphi * w1 - sphi * w2);
    let dir = if e1.dot(hint) >= e2.dot(hint) { e1 } else { e2 };
    ConeSolution {
        dir: dir.normalize(),
        miss,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rigid_preserves_distances_and_orientation() {
        let a = DVec2::new(0.6, 0.8);
        let d = DVec2::new(-0.8, 0.6);
        let a3 = DVec3::new(0.0, 0.0, 1.0);
        let d3 = DVec3::new(1.0, 1.0, 0.3);
        let m = Rigid::from_frame(DVec2::new(1.0, 2.0), a, d, DVec3::ONE, a3, d3);
        let p = [
            DVec2::new(3.0, -1.0),
            DVec2::new(-2.0, 5.0),
            DVec2::new(0.5, 0.5),
        ];
        for i in 0..3 {
            for j in 0..3 {
                let l2 = (p[i] - p[j]).length();
                let l3 = (m.apply(p[i]) - m.apply(p[j])).length();
                assert!((l2 - l3).abs() < 1e-13);
            }
        }
        assert!((m.dir(a) - a3).length() < 1e-15);
        assert!(m.dir(d).dot(d3 - d3.dot(a3) * a3) > 0.0);
    }

    #[test]
    fn cones_meet_where_they_should() {
        let u1 = DVec3::new(0.0, 1.0, 0.2).normalize();
        let u2 = DVec3::new(0.0, -1.0, 0.3).normalize();
        let want = DVec3::new(1.0, 0.1, 0.05).normalize();
        let s = meet_cones(u1, want.dot(u1), u2, want.dot(u2), DVec3::X);
        assert!((s.dir - want).length() < 1e-12, "{s:?}");
        assert_eq!(s.miss, 0.0);
        let s = meet_cones(u1, 1.0, u2, 1.0, DVec3::X);
        assert!(s.miss > 0.1);
        assert!(s.dir.is_finite());
    }
}
