//! Built-in shapes (SPEC §5), before any object transform, wound counter-clockwise seen from
//! outside, with analytic normals:
//! `sphere` radius 1 at the origin; `plane` the square [−1, 1]² in y = 0 facing +y;
//! `cube` [−1, 1]³ with a normal per face; `torus` around the y axis, radii 1 and 0.25.
//!
//! Sphere and torus repeat their first column of vertices at the seam (and the sphere its pole
//! vertices) with positions and normals bitwise equal to the first's, so welding by position
//! closes them.
//!
//! Texture coordinates (SPEC §6): sphere and torus `u` around the y axis from +x towards −z,
//! the sphere's `v` from the bottom pole (0) to the top (1), the torus's `v` around the tube
//! from its bottom through its outer equator (¼ past) to its top (½ past); plane
//! `u = (x+1)/2`, `v = (1−z)/2`; each cube face the whole [0, 1]². The seam columns lie
//! where the vertices' own seam is (at +z), so sphere and torus coordinates run from −¼ to ¾
//! (and the torus's `v` from ¼ to 1¼): equal, under the default `repeat` wrap, to the values
//! above, and continuous across every triangle.

use super::Mesh;
use glam::{Vec2, Vec3};
use std::f32::consts::{PI, TAU};

/// A UV sphere of radius 1: `segments` around the y axis (≥ 3) and `segments / 2` bands (≥ 2).
pub fn sphere(segments: u32) -> Mesh {
    let seg = segments.max(3);
    let rings = (seg / 2).max(2);
    let mut mesh = Mesh::default();
    for r in 0..=rings {
        // The poles exactly on the axis (sin π is not 0 in f32).
        let (sin_t, cos_t) = match r {
            0 => (0.0, 1.0),
            _ if r == rings => (0.0, -1.0),
            _ => (PI * r as f32 / rings as f32).sin_cos(),
        };
        for s in 0..=seg {
            // The seam column repeats column 0 exactly.
            let (sin_p, cos_p) = (TAU * (s % seg) as f32 / seg as f32).sin_cos();
            let n = if sin_t == 0.0 {
                Vec3::new(0.0, cos_t, 0.0)
            } else {
                Vec3::new(sin_t * sin_p, cos_t, sin_t * cos_p)
            };
            mesh.positions.push(n);
            mesh.normals.push(n);
            // Column s sits at angle 2πs/seg from +z, which is ¼ turn before +x.
            let u = s as f32 / seg as f32 - 0.25;
            mesh.uvs.push(Vec2::new(u, 1.0 - r as f32 / rings as f32));
        }
    }
    let row = seg + 1;
    for r in 0..rings {
        for s in 0..seg {
            let a = r * row + s;
            let (b, c, d) = (a + row, a + row + 1, a + 1);
            if r != 0 {
                mesh.indices.push([a, b, d]);
            }
            if r != rings - 1 {
                mesh.indices.push([d, b, c]);
            }
        }
    }
    mesh
}

/// The square [−1, 1]² in the xz-plane facing +y, split into `divisions`² quads (≥ 1).
pub fn plane(divisions: u32) -> Mesh {
    let div = divisions.max(1);
    let mut mesh = Mesh::default();
    for j in 0..=div {
        for i in 0..=div {
            let x = -1.0 + 2.0 * i as f32 / div as f32;
            let z = -1.0 + 2.0 * j as f32 / div as f32;
            mesh.positions.push(Vec3::new(x, 0.0, z));
            mesh.normals.push(Vec3::Y);
            mesh.uvs.push(Vec2::new((x + 1.0) / 2.0, (1.0 - z) / 2.0));
        }
    }
    let row = div + 1;
    for j in 0..div {
        for i in 0..div {
            let a = j * row + i;
            // a (x, z), a+1 (x+, z), a+row (x, z+): (a+row, a+1, a) would face −y.
            mesh.indices.push([a, a + row, a + 1]);
            mesh.indices.push([a + 1, a + row, a + row + 1]);
        }
    }
    mesh
}

/// The cube [−1, 1]³: 6 faces of 2 triangles, 4 vertices each so every face has its own normal.
pub fn cube() -> Mesh {
    let mut mesh = Mesh::default();
    for axis in 0..3 {
        for sign in [1.0f32, -1.0] {
            let mut n = Vec3::ZERO;
            n[axis] = sign;
            // u × v = n, so (c + u·a + v·b) is counter-clockwise seen from outside.
            let u = tangent_for(axis, sign);
            let v = n.cross(u);
            let base = mesh.positions.len() as u32;
            for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                mesh.positions.push(n + u * a + v * b);
                mesh.normals.push(n);
                mesh.uvs.push(Vec2::new((a + 1.0) / 2.0, (b + 1.0) / 2.0));
            }
            mesh.indices.push([base, base + 1, base + 2]);
            mesh.indices.push([base, base + 2, base + 3]);
        }
    }
    mesh
}

/// A unit vector perpendicular to the face normal `sign · e_axis`.
fn tangent_for(axis: usize, sign: f32) -> Vec3 {
    let mut t = Vec3::ZERO;
    t[(axis + 1) % 3] = sign;
    t
}

/// A torus around the y axis, major radius 1 and minor radius 0.25: `segments` around the axis
/// (≥ 3) and `segments / 2` around the tube (≥ 3).
pub fn torus(segments: u32) -> Mesh {
    let (major, minor) = (1.0f32, 0.25f32);
    let seg = segments.max(3);
    let tube = (seg / 2).max(3);
    let mut mesh = Mesh::default();
    for i in 0..=seg {
        // The seam rings repeat ring 0 (and each ring's last vertex its first) exactly.
        let (sin_p, cos_p) = (TAU * (i % seg) as f32 / seg as f32).sin_cos();
        let radial = Vec3::new(sin_p, 0.0, cos_p);
        for j in 0..=tube {
            let (sin_q, cos_q) = (TAU * (j % tube) as f32 / tube as f32).sin_cos();
            let n = radial * cos_q + Vec3::Y * sin_q;
            mesh.positions.push(radial * major + n * minor);
            mesh.normals.push(n);
            let u = i as f32 / seg as f32 - 0.25;
            mesh.uvs.push(Vec2::new(u, j as f32 / tube as f32 + 0.25));
        }
    }
    let row = tube + 1;
    for i in 0..seg {
        for j in 0..tube {
            let a = i * row + j;
            let (b, c, d) = (a + row, a + row + 1, a + 1);
            mesh.indices.push([a, b, c]);
            mesh.indices.push([a, c, d]);
        }
    }
    mesh
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::normals::face_normal_weighted;

    /// Every face normal agrees with the stored vertex normals (outward winding).
    fn assert_outward(mesh: &Mesh) {
        for tri in &mesh.indices {
            let p = tri.map(|i| mesh.positions[i as usize]);
            let f = face_normal_weighted(p);
            if f.length() < 1e-9 {
                continue;
            }
            let n: Vec3 = tri.iter().map(|&i| mesh.normals[i as usize]).sum();
            assert!(f.dot(n) > 0.0, "inward face {tri:?}");
        }
    }

    #[test]
    fn shapes_are_wound_outward() {
        for mesh in [sphere(16), plane(3), cube(), torus(12)] {
            assert!(!mesh.indices.is_empty());
            assert_outward(&mesh);
        }
    }

    /// Welded by position, the curved shapes are closed manifolds: their seam and pole
    /// vertices repeat the first ones bit for bit.
    #[test]
    fn sphere_and_torus_close_at_their_seams() {
        for mesh in [sphere(5), sphere(64), torus(7), torus(64)] {
            let info = crate::mesh::mesh_info(&mesh);
            assert!(info.closed && info.manifold, "{info:?}");
        }
    }

    #[test]
    fn sphere_has_unit_radius_and_no_degenerate_faces() {
        let m = sphere(24);
        assert!(m.positions.iter().all(|p| (p.length() - 1.0).abs() < 1e-6));
        for tri in &m.indices {
            let p = tri.map(|i| m.positions[i as usize]);
            assert!(face_normal_weighted(p).length() > 1e-6);
        }
        assert_eq!(m.indices.len(), 24 * 12 * 2 - 2 * 24);
    }

    /// Each shape's coordinates are SPEC §6's (modulo 1 for the periodic ones).
    #[test]
    fn texture_coordinates_follow_the_spec() {
        let frac = |x: f32| x.rem_euclid(1.0);
        let close = |a: f32, b: f32| (a - b).abs() < 1e-5 || (a - b).abs() > 1.0 - 1e-5;
        let m = sphere(32);
        assert_eq!(m.uvs.len(), m.positions.len());
        for (p, uv) in m.positions.iter().zip(&m.uvs) {
            if p.x.abs() + p.z.abs() > 1e-3 {
                let u = frac((-p.z).atan2(p.x) / std::f32::consts::TAU);
                assert!(close(frac(uv.x), u), "{p} {uv}");
            }
            let v = 1.0 - p.y.clamp(-1.0, 1.0).acos() / std::f32::consts::PI;
            assert!((uv.y - v).abs() < 1e-5, "{p} {uv}");
        }
        for (p, uv) in plane(2).positions.iter().zip(&plane(2).uvs) {
            assert_eq!(*uv, Vec2::new((p.x + 1.0) / 2.0, (1.0 - p.z) / 2.0));
        }
        let t = torus(16);
        for (p, uv) in t.positions.iter().zip(&t.uvs) {
            let u = frac((-p.z).atan2(p.x) / std::f32::consts::TAU);
            assert!(close(frac(uv.x), u), "{p} {uv}");
        }
        let c = cube();
        assert!(
            c.uvs
                .iter()
                .all(|uv| uv.x.fract() == 0.0 && uv.y.fract() == 0.0)
        );
        // Along every edge the coordinates differ by less than a cell: no triangle spans
        // the wrap.
        for m in [sphere(16), torus(16)] {
            for tri in &m.indices {
                for k in 0..3 {
                    let (a, b) = (m.uvs[tri[k] as usize], m.uvs[tri[(k + 1) % 3] as usize]);
                    assert!((a - b).abs().max_element() <= 0.13, "{a} {b}");
                }
            }
        }
    }

    #[test]
    fn cube_spans_minus_one_to_one() {
        let m = cube();
        assert_eq!(m.indices.len(), 12);
        for p in &m.positions {
            assert!(p.abs().max_element() == 1.0 && p.abs().min_element() == 1.0);
        }
    }
}
