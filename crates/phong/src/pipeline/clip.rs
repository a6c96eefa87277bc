//! Homogeneous clipping (OpenGL 4.6 spec §13.7), Sutherland–Hodgman against one plane at a time.
//!
//! A clip-space point `(x, y, z, w)` is inside plane `k` when `dist_k = P_k · (x, y, z, w) ≥ 0`.
//! The planes are near (`z + w`), far (`w − z`) and a guard band `G·w ± x`, `G·w ± y` with
//! `G = GUARD_BAND`: inside the band, the rasteriser's bounding box and fixed-point arithmetic
//! handle the triangle, so only huge triangles are split at the sides. Each output vertex
//! carries its barycentric coordinates with respect to the input triangle, so every attribute is
//! interpolated later from the original three vertices.
//!
//! An edge crossing a plane is always cut from its inside end (`t = d_in / (d_in − d_out)`), so
//! two triangles sharing the edge compute bit-identical new vertices and stay crack-free.

use glam::{Vec3, Vec4};

/// Half-width of the guard band in NDC units (the viewport spans [−1, 1]).
pub const GUARD_BAND: f32 = 32.0;

/// The clip planes as `(a, b, c, d)` with `dist = a·x + b·y + c·z + d·w`.
const PLANES: [Vec4; 6] = [
    Vec4::new(0.0, 0.0, 1.0, 1.0),         // near: z ≥ −w
    Vec4::new(0.0, 0.0, -1.0, 1.0),        // far: z ≤ w
    Vec4::new(1.0, 0.0, 0.0, GUARD_BAND),  // x ≥ −G·w
    Vec4::new(-1.0, 0.0, 0.0, GUARD_BAND), // x ≤ G·w
    Vec4::new(0.0, 1.0, 0.0, GUARD_BAND),  // y ≥ −G·w
    Vec4::new(0.0, -1.0, 0.0, GUARD_BAND), // y ≤ G·w
];

/// A vertex of a clipped polygon: its clip-space position and its barycentric coordinates in
/// the original triangle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClipVertex {
    /// Homogeneous clip-space position.
    pub pos_clip: Vec4,
    /// Weights of the original triangle's vertices 0, 1, 2 (they sum to 1).
    pub bary: Vec3,
}

/// The outcome of clipping one triangle.
#[derive(Clone, Debug, PartialEq)]
pub enum Clipped {
    /// Entirely inside every plane: draw as is.
    Inside,
    /// Entirely outside (or clipped to nothing).
    Outside,
    /// Cut into a convex polygon (3 to 9 vertices), to be drawn as a fan.
    Polygon(Vec<ClipVertex>),
}

/// Per-vertex clip codes: bit k (0–5) is set when the point is strictly outside plane k, bit
/// 8 + k when it is not inside it (outside, or a NaN distance). For a triangle, a plane that all
/// three vertices are outside of means [`Clipped::Outside`], and no "not inside" bit at all
/// means [`Clipped::Inside`]: the same decisions as [`clip_triangle`], per vertex once.
#[inline(always)]
pub fn outcode(p: Vec4) -> u16 {
    let mut code = 0;
    for (k, plane) in PLANES.iter().enumerate() {
        let d = plane.dot(p);
        let inside = d >= 0.0; // false for NaN too
        code |= ((d < 0.0) as u16) << k | ((!inside) as u16) << (8 + k);
    }
    code
}

/// Clips the triangle `pos_clip` against the near, far and guard-band planes.
pub fn clip_triangle(pos_clip: [Vec4; 3]) -> Clipped {
    let mut all_inside = true;
    for plane in PLANES {
        let d = pos_clip.map(|p| plane.dot(p));
        if d.iter().all(|&x| x < 0.0) {
            return Clipped::Outside;
        }
        all_inside &= d.iter().all(|&x| x >= 0.0);
    }
    if all_inside {
        return Clipped::Inside;
    }
    let mut poly: Vec<ClipVertex> = (0..3)
        .map(|i| ClipVertex {
            pos_clip: pos_clip[i],
            bary: Vec3::AXES[i],
        })
        .collect();
    for plane in PLANES {
        poly = clip_polygon(&poly, plane);
        if poly.len() < 3 {
            return Clipped::Outside;
        }
    }
    Clipped::Polygon(poly)
}

/// One Sutherland–Hodgman pass: keeps the part of the convex polygon `poly` with `dist ≥ 0`.
fn clip_polygon(poly: &[ClipVertex], plane: Vec4) -> Vec<ClipVertex> {
    let mut out = Vec::with_capacity(poly.len() + 1);
    for (i, &a) in poly.iter().enumerate() {
        let b = poly[(i + 1) % poly.len()];
        let (da, db) = (plane.dot(a.pos_clip), plane.dot(b.pos_clip));
        if da >= 0.0 {
            out.push(a);
        }
        if (da >= 0.0) != (db >= 0.0) {
            // Cut from the inside end so a shared edge gives the same point in both triangles.
            let (inside, outside, d_in, d_out) = if da >= 0.0 {
                (a, b, da, db)
            } else {
                (b, a, db, da)
            };
            let t = d_in / (d_in - d_out);
            out.push(ClipVertex {
                pos_clip: inside.pos_clip + (outside.pos_clip - inside.pos_clip) * t,
                bary: inside.bary + (outside.bary - inside.bary) * t,
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn triangle_inside_is_untouched_and_outside_is_dropped() {
        let inside = [
            Vec4::new(0.0, 0.0, 0.0, 1.0),
            Vec4::new(0.5, 0.0, 0.0, 1.0),
            Vec4::new(0.0, 0.5, 0.0, 1.0),
        ];
        assert_eq!(clip_triangle(inside), Clipped::Inside);
        let behind = inside.map(|p| Vec4::new(p.x, p.y, -2.0, 1.0));
        assert_eq!(clip_triangle(behind), Clipped::Outside);
    }

    #[test]
    fn near_plane_cut_keeps_visible_part_with_consistent_barycentrics() {
        // One vertex behind the near plane (z < −w).
        let tri = [
            Vec4::new(0.0, 0.0, 0.0, 1.0),
            Vec4::new(1.0, 0.0, 0.0, 1.0),
            Vec4::new(0.0, 0.0, -3.0, 1.0),
        ];
        let Clipped::Polygon(poly) = clip_triangle(tri) else {
            panic!("expected a polygon");
        };
        assert_eq!(poly.len(), 4);
        for v in &poly {
            assert!(v.pos_clip.z + v.pos_clip.w >= -1e-6);
            assert!((v.bary.element_sum() - 1.0).abs() < 1e-6);
            let from_bary = tri[0] * v.bary.x + tri[1] * v.bary.y + tri[2] * v.bary.z;
            assert!((from_bary - v.pos_clip).length() < 1e-5);
        }
    }

    #[test]
    fn shared_edge_cut_is_bit_identical_from_both_sides() {
        let a = Vec4::new(0.3, 0.1, 0.2, 1.0);
        let b = Vec4::new(-0.7, 0.4, -5.0, 1.1);
        let c1 = Vec4::new(0.9, -0.2, 0.1, 1.0);
        let c2 = Vec4::new(-0.5, -0.9, 0.3, 1.0);
        let cut = |tri: [Vec4; 3]| match clip_triangle(tri) {
            Clipped::Polygon(p) => p.into_iter().map(|v| v.pos_clip).collect::<Vec<_>>(),
            other => panic!("{other:?}"),
        };
        let first = cut([a, b, c1]);
        let second = cut([b, a, c2]);
        let shared: Vec<_> = first.iter().filter(|p| second.contains(p)).collect();
        // a itself and the cut point on edge ab appear bit-identically in both.
        assert!(shared.len() >= 2, "{first:?} vs {second:?}");
    }
}
