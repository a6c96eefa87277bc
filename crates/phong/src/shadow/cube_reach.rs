//! Which triangles can reach each face of a cube map, decided before any face's front end
//! runs, so that a face transforms, clips and sets up only its own share of the world instead
//! of all of it six times.
//!
//! Face `(a, s)` (axis `a`, sign `s`) covers the directions `d = p − eye` with `|d_b| ≤ t · s ·
//! d_a` for both other axes `b`, `t` the tangent of its half-angle: a pyramid bounded by four
//! planes through the eye. A triangle whose three vertices all lie outside one of those planes
//! lies outside it entirely (a half-space is convex), so it covers no texel centre of the face:
//! its clipped remains are beyond the face's edge. Dropping such triangles leaves every texel's
//! nearest depth, hence the map's bytes, as they were.
//!
//! The test is conservative against rounding: a vertex counts as outside only when it is past
//! the plane by [`SLACK`] times the scene's scale, far more than the rounding of `d` and of the
//! face's projection, and far less than the [`super::projection::MARGIN`] texels by which the
//! face already reaches past what it must answer for.

use super::projection::Bounds;
use glam::Vec3;
use rayon::prelude::*;

/// How far past a face's plane (relative to the scene's largest coordinate) a vertex must lie
/// to count as outside it.
const SLACK: f32 = 1e-5;

/// One cube face's share of the world: the triangles that can reach it, over the vertices they
/// use (renumbered in order of first use; the triangles keep their order).
#[derive(Default)]
pub(crate) struct FaceShare {
    /// World-space positions of the vertices the triangles use.
    pub positions: Vec<Vec3>,
    /// The triangles, as indices into `positions`.
    pub triangles: Vec<[u32; 3]>,
}

/// Per vertex, bit `4 · face + plane` set when the vertex lies outside that plane of that face
/// (faces in [`super::projection::cube`]'s order +x, −x, +y, −y, +z, −z; planes `+b`, `−b`,
/// `+c`, `−c` for the face's two other axes `b < c`).
fn outside_codes(positions: &[Vec3], eye: Vec3, tan_half: f32, slack: f32) -> Vec<u32> {
    positions
        .par_iter()
        .with_min_len(4096)
        .map(|&p| {
            let d = (p - eye).to_array();
            let mut code = 0;
            for face in 0..6 {
                let (axis, sign) = (face / 2, if face % 2 == 0 { 1.0 } else { -1.0 });
                // How far inside the pyramid the point is along its axis, in plane units.
                let reach = tan_half * sign * d[axis];
                let others = [(axis + 1) % 3, (axis + 2) % 3];
                let (b, c) = (others[0].min(others[1]), others[0].max(others[1]));
                let past = [d[b] - reach, -d[b] - reach, d[c] - reach, -d[c] - reach];
                for (plane, past) in past.into_iter().enumerate() {
                    code |= u32::from(past > slack) << (4 * face + plane);
                }
            }
            code
        })
        .collect()
}

/// Per triangle, bit `face` set when the triangle can reach that face: no plane of the face has
/// all three vertices outside it.
fn reached_faces(triangles: &[[u32; 3]], codes: &[u32]) -> Vec<u8> {
    triangles
        .par_iter()
        .with_min_len(4096)
        .map(|t| {
            let outside_all = codes[t[0] as usize] & codes[t[1] as usize] & codes[t[2] as usize];
            let mut faces = 0u8;
            for face in 0..6 {
                faces |= u8::from((outside_all >> (4 * face)) & 0xf == 0) << face;
            }
            faces
        })
        .collect()
}

/// Which faces each triangle of a world can reach, for a cube map around one eye; each face's
/// [`FaceShare`] is gathered when it is drawn, so one share at a time is held.
pub(crate) struct CubeReach<'a> {
    positions: &'a [Vec3],
    triangles: &'a [[u32; 3]],
    /// Per triangle, bit `face` set when it can reach that face.
    faces: Vec<u8>,
    /// Per vertex, its index in the share being gathered, or [`UNUSED`] (every entry is
    /// `UNUSED` between two gatherings).
    renumbered: Vec<u32>,
}

/// A vertex not (yet) in the share being gathered.
const UNUSED: u32 = u32::MAX;

impl<'a> CubeReach<'a> {
    /// The faces reached by `triangles` over `positions` (inside `bounds`) for a cube map
    /// around `eye` whose faces cover the half-angle of tangent `tan_half`.
    pub fn new(
        positions: &'a [Vec3],
        triangles: &'a [[u32; 3]],
        bounds: Bounds,
        eye: Vec3,
        tan_half: f32,
    ) -> CubeReach<'a> {
        let scale = (bounds.lo.abs().max(bounds.hi.abs()).max(eye.abs())).max_element();
        let slack = SLACK * scale.max(f32::MIN_POSITIVE);
        let codes = outside_codes(positions, eye, tan_half, slack);
        CubeReach {
            positions,
            triangles,
            faces: reached_faces(triangles, &codes),
            renumbered: vec![UNUSED; positions.len()],
        }
    }

    /// The triangles that can reach `face` (in [`super::projection::cube`]'s order), in their
    /// order, over the vertices they use.
    pub fn share(&mut self, face: usize) -> FaceShare {
        let mut share = FaceShare::default();
        let mut used = Vec::new();
        let reaching =
            (self.triangles.iter().zip(&self.faces)).filter(|(_, f)| (*f >> face) & 1 == 1);
        for (t, _) in reaching {
            share.triangles.push(t.map(|v| {
                let slot = &mut self.renumbered[v as usize];
                if *slot == UNUSED {
                    *slot = share.positions.len() as u32;
                    share.positions.push(self.positions[v as usize]);
                    used.push(v);
                }
                *slot
            }));
        }
        // Only the entries this share set need resetting.
        for v in used {
            self.renumbered[v as usize] = UNUSED;
        }
        share
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::shapes;
    use crate::shadow::depth_map::{DepthMap, MapScratch};
    use crate::shadow::projection::{self, cube_tan_half};
    use crate::simd::SimdLevel;

    /// A unit sphere over a large plane, with a small torus inside the sphere's reach: enough
    /// triangles on every side of most eyes.
    fn scene() -> (Vec<Vec3>, Vec<[u32; 3]>) {
        let mut positions = Vec::new();
        let mut triangles = Vec::new();
        let parts = [
            (shapes::sphere(20), 1.0, Vec3::ZERO),
            (shapes::plane(6), 5.0, Vec3::new(0.0, -1.2, 0.0)),
            (shapes::torus(16), 0.4, Vec3::new(1.6, 0.3, -0.4)),
        ];
        for (mesh, scale, at) in parts {
            let first = positions.len() as u32;
            positions.extend(mesh.positions.iter().map(|p| *p * scale + at));
            triangles.extend(mesh.indices.iter().map(|t| t.map(|i| i + first)));
        }
        (positions, triangles)
    }

    /// Every face drawn from its share has the same depth, bit for bit, at every texel as the
    /// face drawn from the whole world, for eyes above and beside the scene, inside the sphere,
    /// on one of its vertices and between the parts; and the shares drop triangles (the six
    /// together hold under twice the world, a face that draws nothing holds under a quarter of
    /// it, and the face of a far eye that looks away from the scene holds none).
    #[test]
    fn faces_drawn_from_their_shares_keep_every_texel() {
        let (positions, triangles) = scene();
        let (lo, hi) = positions
            .iter()
            .fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), &p| {
                (lo.min(p), hi.max(p))
            });
        let bounds = Bounds { lo, hi };
        let size = 128;
        let eyes = [
            Vec3::new(0.3, 3.0, 0.2),
            Vec3::new(9.0, 0.5, 0.0),
            Vec3::new(0.0, 0.0, 0.0),
            positions[7],
            Vec3::new(1.6, 1.6, 0.5),
            Vec3::new(-1.5, 0.4, 1.5),
        ];
        for eye in eyes {
            let mut reach =
                CubeReach::new(&positions, &triangles, bounds, eye, cube_tan_half(size));
            let shares: Vec<FaceShare> = (0..6).map(|face| reach.share(face)).collect();
            let projections = projection::cube(eye, bounds, size);
            let mut scratch = MapScratch::default();
            for (face, (share, p)) in shares.iter().zip(&projections).enumerate() {
                let simd = SimdLevel::Best;
                let whole = DepthMap::draw(&positions, &triangles, p, size, simd, &mut scratch);
                let from_share = DepthMap::draw(
                    &share.positions,
                    &share.triangles,
                    p,
                    size,
                    simd,
                    &mut scratch,
                );
                let mut drawn = 0;
                for y in 0..size as i32 {
                    for x in 0..size as i32 {
                        let (a, b) = (whole.at(x, y), from_share.at(x, y));
                        assert_eq!(a.to_bits(), b.to_bits(), "eye {eye} face {face} ({x}, {y})");
                        drawn += usize::from(a < 1.0);
                    }
                }
                if drawn == 0 {
                    assert!(
                        share.triangles.len() < triangles.len() / 4,
                        "eye {eye} face {face}"
                    );
                }
                // The share's vertices are exactly those its triangles use.
                let mut used = vec![false; share.positions.len()];
                share
                    .triangles
                    .iter()
                    .flatten()
                    .for_each(|&v| used[v as usize] = true);
                assert!(used.iter().all(|&u| u));
            }
            // Together the faces draw little more than the world once (six times before).
            let drawn: usize = shares.iter().map(|s| s.triangles.len()).sum();
            assert!(drawn < 2 * triangles.len(), "eye {eye}: {drawn}");
            if eye.x > hi.x {
                // Looking away from the whole scene: the +x face.
                assert!(shares[0].triangles.is_empty(), "eye {eye}");
            }
        }
    }
}
