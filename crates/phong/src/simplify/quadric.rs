//! Error quadrics (Garland & Heckbert 1997, "Surface Simplification Using Quadric Error
//! Metrics", SIGGRAPH '97): the squared distance to a set of planes as a symmetric 4×4 form,
//! and the placement that minimises it.
//!
//! A plane `n·x + d = 0` (unit `n`) with weight `w` contributes `w·(n·x + d)²`; summing planes
//! sums their coefficients. Everything is in `f64`: the optimal placement solves a 3×3 system
//! whose matrix is often nearly singular (flat and cylindrical regions), and the error values
//! of interest are far below `f32`'s resolution of the coordinates squared.

use glam::{DVec3, Vec3};
use std::ops::AddAssign;

/// A quadric `Q(x) = xᵀAx + 2bᵀx + c` with `A` symmetric, plus the total weight of its planes
/// (so `Q(x) / weight` is a weighted mean squared distance).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Quadric {
    /// `A` as `[a00, a01, a02, a11, a12, a22]`.
    a: [f64; 6],
    b: [f64; 3],
    c: f64,
    /// The sum of the plane weights.
    pub weight: f64,
}

impl AddAssign for Quadric {
    fn add_assign(&mut self, o: Quadric) {
        for i in 0..6 {
            self.a[i] += o.a[i];
        }
        for i in 0..3 {
            self.b[i] += o.b[i];
        }
        self.c += o.c;
        self.weight += o.weight;
    }
}

impl Quadric {
    /// `weight · (n·x + d)²` for the plane through `point` with unit normal `n`.
    pub fn from_plane(n: DVec3, point: DVec3, weight: f64) -> Quadric {
        Quadric::from_nd(n, -n.dot(point), weight)
    }

    /// `weight · (n·x + d)²`.
    #[inline]
    pub fn from_nd(n: DVec3, d: f64, weight: f64) -> Quadric {
        let w = weight;
        Quadric {
            a: [
                w * n.x * n.x,
                w * n.x * n.y,
                w * n.x * n.z,
                w * n.y * n.y,
                w * n.y * n.z,
                w * n.z * n.z,
            ],
            b: [w * n.x * d, w * n.y * d, w * n.z * d],
            c: w * d * d,
            weight: w,
        }
    }

    /// The coefficients `[a00, a01, a02, a11, a12, a22, b0, b1, b2, c, weight]`.
    #[inline(always)]
    pub fn to_array(self) -> [f64; 11] {
        let (a, b) = (self.a, self.b);
        [
            a[0],
            a[1],
            a[2],
            a[3],
            a[4],
            a[5],
            b[0],
            b[1],
            b[2],
            self.c,
            self.weight,
        ]
    }

    /// The quadric of [`Quadric::to_array`]'s coefficients.
    #[inline(always)]
    pub fn from_array(k: [f64; 11]) -> Quadric {
        Quadric {
            a: [k[0], k[1], k[2], k[3], k[4], k[5]],
            b: [k[6], k[7], k[8]],
            c: k[9],
            weight: k[10],
        }
    }

    /// The sum of two quadrics.
    #[inline(always)]
    pub fn sum(mut self, o: Quadric) -> Quadric {
        self += o;
        self
    }

    /// `A·x`.
    #[inline(always)]
    fn mul_a(&self, x: DVec3) -> DVec3 {
        let a = &self.a;
        DVec3::new(
            a[0] * x.x + a[1] * x.y + a[2] * x.z,
            a[1] * x.x + a[3] * x.y + a[4] * x.z,
            a[2] * x.x + a[4] * x.y + a[5] * x.z,
        )
    }

    /// `Q(x)`, clamped at 0 (rounding can make it slightly negative).
    #[inline(always)]
    pub fn eval(&self, x: DVec3) -> f64 {
        let b = DVec3::from_array(self.b);
        (x.dot(self.mul_a(x)) + 2.0 * b.dot(x) + self.c).max(0.0)
    }

    /// The minimiser of `Q` when `A` is well conditioned: `A x = −b` by the adjugate, and
    /// whether `A` is (`det A` not small against `trace(A)³`; when it is, `A` is rank-deficient:
    /// flat or cylindrical neighbourhoods, where the minimum is a line or a plane, and the point
    /// is meaningless). Without branches, so that lanes of it vectorise.
    #[inline(always)]
    pub fn solve(&self) -> (DVec3, bool) {
        let [a00, a01, a02, a11, a12, a22] = self.a;
        let c00 = a11 * a22 - a12 * a12;
        let c01 = a02 * a12 - a01 * a22;
        let c02 = a01 * a12 - a02 * a11;
        let det = a00 * c00 + a01 * c01 + a02 * c02;
        let trace = a00 + a11 + a22;
        let conditioned = !(det.is_nan() || det <= 1e-9 * trace * trace * trace);
        let c11 = a00 * a22 - a02 * a02;
        let c12 = a01 * a02 - a00 * a12;
        let c22 = a00 * a11 - a01 * a01;
        let [b0, b1, b2] = self.b;
        let inv = -1.0 / det;
        let x = DVec3::new(
            inv * (c00 * b0 + c01 * b1 + c02 * b2),
            inv * (c01 * b0 + c11 * b1 + c12 * b2),
            inv * (c02 * b0 + c12 * b1 + c22 * b2),
        );
        (x, conditioned)
    }

    /// The minimiser of `Q` on the segment `p0 p1`, with its value: the stationary point of the
    /// quadratic `Q(p0 + t(p1 − p0))` clamped to [0, 1], compared with both ends and the midpoint.
    pub fn best_on_segment(&self, p0: DVec3, p1: DVec3) -> (DVec3, f64) {
        let d = p1 - p0;
        let g = self.mul_a(p0) + DVec3::from_array(self.b);
        let curv = d.dot(self.mul_a(d));
        let mut best = (p0, self.eval(p0));
        let mut consider = |t: f64| {
            let p = p0 + d * t;
            let e = self.eval(p);
            if e < best.1 {
                best = (p, e);
            }
        };
        consider(1.0);
        consider(0.5);
        if curv > 0.0 {
            let t = (-g.dot(d) / curv).clamp(0.0, 1.0);
            consider(t);
        }
        best
    }
}

/// Converts an `f32` point to `f64`.
pub(crate) fn dvec(p: Vec3) -> DVec3 {
    p.as_dvec3()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plane_quadric_measures_squared_distance() {
        let q = Quadric::from_plane(DVec3::Z, DVec3::new(0.0, 0.0, 1.0), 2.0);
        assert!((q.eval(DVec3::new(5.0, -3.0, 4.0)) - 2.0 * 9.0).abs() < 1e-12);
        assert_eq!(q.eval(DVec3::new(1.0, 2.0, 1.0)), 0.0);
    }

    #[test]
    fn three_planes_meet_at_the_optimum() {
        let p = DVec3::new(0.3, -0.7, 2.0);
        let q = Quadric::from_plane(DVec3::X, p, 1.0)
            .sum(Quadric::from_plane(DVec3::Y, p, 1.0))
            .sum(Quadric::from_plane(DVec3::Z, p, 1.0));
        let (x, conditioned) = q.solve();
        assert!(conditioned);
        assert!((x - p).length() < 1e-12);
    }

    #[test]
    fn rank_deficient_falls_back_to_the_segment() {
        // Two planes meet in a line: no unique optimum; the segment crosses the line at t = 0.25.
        let q = Quadric::from_plane(DVec3::X, DVec3::ZERO, 1.0).sum(Quadric::from_plane(
            DVec3::Y,
            DVec3::ZERO,
            1.0,
        ));
        assert!(!q.solve().1);
        let (p, e) = q.best_on_segment(DVec3::new(-1.0, -1.0, 0.0), DVec3::new(3.0, 3.0, 0.0));
        assert!(p.length() < 1e-12 && e < 1e-20, "{p} {e}");
    }
}
