//! Perspective-correct attribute planes (OpenGL 4.6 §14.6.1, eq. 14.9).
//!
//! Over a screen triangle, `λ_i / w_i` is an affine function of the pixel position, and so is
//! `Σ_i a_i · λ_i / w_i` for any per-vertex attribute `a`. Setup writes both as planes
//! `c0 + cx·dx + cy·dy` in whole pixels `(dx, dy)` from the centre of the triangle's first
//! bounding-box pixel; a pixel's attribute is then the ratio of two plane values, one division
//! for all attributes. The plane coefficients come from the exact integer edge functions, in f64.

use super::SUBPIXEL_ONE;
use super::setup::ScreenTri;

/// Planes for `N` attributes of one screen triangle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Planes<const N: usize> {
    /// The pixel `(dx, dy) = (0, 0)` refers to.
    pub origin: [i32; 2],
    /// `Σ λ_i / w_i` as `[c0, cx, cy]`.
    pub q: [f32; 3],
    /// `Σ a_i · λ_i / w_i` per attribute, as `[c0, cx, cy]`.
    pub a: [[f32; 3]; N],
}

impl<const N: usize> Planes<N> {
    /// The planes of `attrs` (the attributes at the triangle's vertices 0, 1, 2).
    pub fn new(t: &ScreenTri, attrs: [[f32; N]; 3]) -> Self {
        let origin = [t.bbox[0], t.bbox[1]];
        let e = t.edges_at(ScreenTri::pixel_centre(origin[0], origin[1]));
        let [a, b, c] = t.v;
        let edges = [(b, c), (c, a), (a, b)];
        let sx = edges.map(|(p, q)| -((q.y - p.y) as i64 * SUBPIXEL_ONE) as f64);
        let sy = edges.map(|(p, q)| ((q.x - p.x) as i64 * SUBPIXEL_ONE) as f64);
        // q_i = λ_i / w_i with λ_i = E_i / area, as a plane in (dx, dy).
        let qi: [[f64; 3]; 3] = std::array::from_fn(|i| {
            let k = t.inv_w[i] as f64 / t.area as f64;
            [e[i] as f64 * k, sx[i] * k, sy[i] * k]
        });
        let plane = |w: [f64; 3]| -> [f32; 3] {
            std::array::from_fn(|j| (w[0] * qi[0][j] + w[1] * qi[1][j] + w[2] * qi[2][j]) as f32)
        };
        Planes {
            origin,
            q: plane([1.0; 3]),
            a: std::array::from_fn(|k| {
                plane([attrs[0][k] as f64, attrs[1][k] as f64, attrs[2][k] as f64])
            }),
        }
    }

    /// The attributes at the centre of pixel (x, y).
    #[cfg(test)]
    pub fn eval(&self, x: i32, y: i32) -> [f32; N] {
        let (dx, dy) = ((x - self.origin[0]) as f32, (y - self.origin[1]) as f32);
        let inv = 1.0 / (self.q[0] + self.q[1] * dx + self.q[2] * dy);
        self.a.map(|c| (c[0] + c[1] * dx + c[2] * dy) * inv)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::clip::ClipVertex;
    use crate::pipeline::samples::Samples;
    use crate::pipeline::setup::{Viewport, setup_triangle};
    use glam::{Vec3, Vec4};

    #[test]
    fn planes_match_perspective_correct_barycentrics() {
        let vp = Viewport {
            width: 64,
            height: 64,
        };
        let pos = [
            Vec4::new(-0.9, -0.8, 0.1, 1.0),
            Vec4::new(2.0, -1.0, 2.5, 3.0),
            Vec4::new(0.1, 4.0, 3.5, 4.5),
        ];
        let verts = [0, 1, 2].map(|i| ClipVertex {
            pos_clip: pos[i],
            bary: Vec3::AXES[i],
        });
        let t = setup_triangle(0, verts, vp, &Samples::default()).unwrap();
        let attrs = [0, 1, 2].map(|i| t.bary[i].to_array());
        let planes = Planes::new(&t, attrs);
        for (x, y) in [(10, 10), (20, 30), (40, 12), (5, 50)] {
            let want = t.source_bary(t.edges_at(ScreenTri::pixel_centre(x, y)));
            let got = planes.eval(x, y);
            for k in 0..3 {
                assert!(
                    (got[k] - want[k]).abs() < 1e-5,
                    "({x}, {y}): {got:?} vs {want:?}"
                );
            }
        }
    }
}
