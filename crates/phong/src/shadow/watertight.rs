//! The watertight ray/triangle test of Woop, Benthin and Wald (2013, "Watertight Ray/Triangle
//! Intersection", JCGT 2(1)).
//!
//! The ray is transformed so that it runs along +z from the origin (a permutation of the axes
//! and a shear); the triangle's 2D edge functions at the origin are then evaluated from its
//! sheared vertices. Two triangles sharing an edge compute that edge's function from the same
//! two sheared vertices with the same operations, so the value is bitwise the same for both,
//! with opposite signs: a ray through a shared edge or vertex hits at least one of them, and
//! no light leaks between the triangles of a closed mesh. An edge function that rounds to zero
//! is recomputed in double precision, as the paper does.

use glam::Vec3;

/// A ray prepared for the test: the axis permutation and the shear.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ShearedRay {
    origin: Vec3,
    /// The axes: `kz` the largest component of the direction, `kx`, `ky` the others (swapped
    /// when the direction's `kz` component is negative, to keep the winding).
    k: [usize; 3],
    /// `(dx/dz, dy/dz, 1/dz)` in the permuted axes.
    shear: Vec3,
}

impl ShearedRay {
    /// The ray from `origin` along `direction` (not necessarily unit; t is in its units).
    pub fn new(origin: Vec3, direction: Vec3) -> Self {
        let a = direction.abs();
        let kz = if a.x >= a.y && a.x >= a.z {
            0
        } else if a.y >= a.z {
            1
        } else {
            2
        };
        let mut kx = (kz + 1) % 3;
        let mut ky = (kx + 1) % 3;
        if direction[kz] < 0.0 {
            std::mem::swap(&mut kx, &mut ky);
        }
        let dz = direction[kz];
        ShearedRay {
            origin,
            k: [kx, ky, kz],
            shear: Vec3::new(direction[kx] / dz, direction[ky] / dz, 1.0 / dz),
        }
    }

    /// Whether the ray meets the triangle `[a, b, c]` at a parameter t with `0 < t < t_max`.
    #[inline]
    pub fn hits(&self, [a, b, c]: [Vec3; 3], t_max: f32) -> bool {
        let [kx, ky, kz] = self.k;
        let s = self.shear;
        let (a, b, c) = (a - self.origin, b - self.origin, c - self.origin);
        let (ax, ay) = (a[kx] - s.x * a[kz], a[ky] - s.y * a[kz]);
        let (bx, by) = (b[kx] - s.x * b[kz], b[ky] - s.y * b[kz]);
        let (cx, cy) = (c[kx] - s.x * c[kz], c[ky] - s.y * c[kz]);
        let mut u = cx * by - cy * bx;
        let mut v = ax * cy - ay * cx;
        let mut w = bx * ay - by * ax;
        if u == 0.0 || v == 0.0 || w == 0.0 {
            let d =
                |p: f32, q: f32, r: f32, t: f32| (p as f64 * q as f64 - r as f64 * t as f64) as f32;
            u = d(cx, by, cy, bx);
            v = d(ax, cy, ay, cx);
            w = d(bx, ay, by, ax);
        }
        if (u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0) {
            return false;
        }
        let det = u + v + w;
        if det == 0.0 {
            return false;
        }
        let (az, bz, cz) = (s.z * a[kz], s.z * b[kz], s.z * c[kz]);
        let t_scaled = u * az + v * bz + w * cz;
        // t = t_scaled / det, compared without the division (det's sign flips the inequalities).
        if det > 0.0 {
            t_scaled > 0.0 && t_scaled < t_max * det
        } else {
            t_scaled < 0.0 && t_scaled > t_max * det
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hits_inside_misses_outside_and_respects_the_segment() {
        let tri = [
            Vec3::new(-1.0, -1.0, 0.0),
            Vec3::new(1.0, -1.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
        ];
        let down = ShearedRay::new(Vec3::new(0.0, 0.0, 2.0), Vec3::NEG_Z);
        assert!(down.hits(tri, 10.0));
        assert!(
            !down.hits(tri, 2.0),
            "t = 2 is the end of the segment, excluded"
        );
        assert!(down.hits(tri, 2.001));
        let away = ShearedRay::new(Vec3::new(0.0, 0.0, 2.0), Vec3::Z);
        assert!(!away.hits(tri, 10.0), "behind the origin");
        let beside = ShearedRay::new(Vec3::new(1.5, 0.0, 2.0), Vec3::NEG_Z);
        assert!(!beside.hits(tri, 10.0));
        // Both windings are hit.
        let flipped = [tri[0], tri[2], tri[1]];
        assert!(down.hits(flipped, 10.0));
    }

    /// Rays through the shared edge and the shared vertices of a fan of triangles hit at least
    /// one of them: nothing leaks through the seams.
    #[test]
    fn no_ray_leaks_through_shared_edges_and_vertices() {
        // A fan of 7 triangles around an off-axis centre, in a tilted plane.
        let centre = Vec3::new(0.013, -0.021, 0.37);
        let ring: Vec<Vec3> = (0..7)
            .map(|k| {
                let a = k as f32 * std::f32::consts::TAU / 7.0 + 0.1;
                Vec3::new(a.cos(), a.sin(), 0.3 * a.cos() + 0.2 * a.sin())
            })
            .collect();
        let tris: Vec<[Vec3; 3]> = (0..7)
            .map(|k| [centre, ring[k], ring[(k + 1) % 7]])
            .collect();
        let mut leaks = 0;
        let mut rays = 0;
        for &spoke in &ring {
            // Points on the spoke from the centre to a ring point (an edge two triangles share),
            // the centre (shared by all) first.
            for j in 0..=64 {
                let target = centre + (spoke - centre) * (j as f32 / 80.0);
                for o in [Vec3::new(0.3, 0.7, 3.0), Vec3::new(-2.0, 0.1, -1.5)] {
                    let ray = ShearedRay::new(o, target - o);
                    rays += 1;
                    if !tris.iter().any(|&t| ray.hits(t, 2.0)) {
                        leaks += 1;
                    }
                }
            }
        }
        assert_eq!(
            leaks, 0,
            "{leaks} of {rays} rays through shared edges missed every triangle"
        );
    }
}
