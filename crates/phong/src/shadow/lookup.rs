//! Looking a point up in its light's shadow map (SPEC §7, `"map"`), with the bias derived from
//! the surface and the map and no setting.
//!
//! For a point `p` on a face of unit normal `n` (turned to the light), `L` the unit direction
//! to the light, `cos θ = n·L` (held at least `sin 2°`), and `w` the world size of one texel
//! at `p` ([`super::projection::Footprint`]):
//!
//! 1. Normal offset: the lookup starts from `p' = p + n · w · sin θ`, so a surface tilted away
//!    from the light looks its texels up from just above itself.
//! 2. Slope-scaled depth bias: `q = p' + L · w · (SLOPE_BIAS · tan θ + CONSTANT_BIAS)`. A plane
//!    tilted by θ changes depth by `tan θ` per unit across the light; the filter reads texels
//!    up to `2√2` texels from the lookup point, so `SLOPE_BIAS = 3` keeps a lit plane from
//!    shadowing itself at any tilt, and the small constant covers the rounding of window depth
//!    and of the rasteriser's sub-texel vertex positions.
//! 3. `q`'s texel coordinates and window depth through the map's projection; a texel shadows
//!    the point when its depth is less than `q`'s (the rasteriser's `GL_LESS`).
//! 4. Filter: `"hard"` compares the texel containing `q`; `"pcf"` is the mean of nine bilinear
//!    comparisons at `q` and at `q` ± one texel in x and y, which is one weighted sum over the
//!    4×4 texels around `q` with separable weights `[1 − f, 1, 1, f] / 3` (`f` the fraction of
//!    `q`'s position past the second texel centre).
//!
//! Moving `q` along `L` keeps it on the same texel of a perspective map (the ray through the
//! light) and of an orthographic one (`L` is the view axis), so the bias changes depth only.

use super::cube_reach::CubeReach;
use super::depth_map::{DepthMap, MapScratch};
use super::pcf::{PcfLanes, floored, pcf};
use super::projection::{self, Bounds, Footprint, MapProjection, cube_face};
use super::settings::ShadowFilter;
use crate::shading::lanes::{LANES, Lane, Lane3};
use crate::shading::{Light, LightKind};
use crate::simd::SimdLevel;
use glam::{Mat4, Vec3};

/// Depth bias per unit of `tan θ`, in texels.
pub(crate) const SLOPE_BIAS: f32 = 3.0;
/// Depth bias for a surface facing the light, in texels.
pub(crate) const CONSTANT_BIAS: f32 = 0.5;
/// The tilt is held below 88° (`cos θ ≥ sin 2°`): the bias stays finite at grazing light.
const MIN_COS: f32 = 0.034_899_496;

/// One map and its projection.
pub(crate) struct Map {
    /// Where the map looks from.
    pub projection: MapProjection,
    /// The depths.
    pub depth: DepthMap,
}

/// A light's maps: one (directional, spot) or six cube faces (point, wide spot).
pub(crate) struct LightMaps {
    /// The maps (six in [`projection::cube`]'s order when `cube`).
    pub maps: Vec<Map>,
    /// Whether `maps` are cube faces around the light's position.
    cube: Option<Vec3>,
    /// Texels per side.
    size: u32,
    /// The lookup.
    filter: ShadowFilter,
}

impl LightMaps {
    /// Draws `light`'s maps of the triangles `triangles` over `positions` (inside `bounds`).
    pub fn draw(
        light: &Light,
        positions: &[Vec3],
        triangles: &[[u32; 3]],
        bounds: Bounds,
        (size, filter): (u32, ShadowFilter),
        simd: SimdLevel,
    ) -> LightMaps {
        let mut scratch = MapScratch::default();
        let mut draw =
            |projection: MapProjection, positions: &[Vec3], triangles: &[[u32; 3]]| Map {
                depth: DepthMap::draw(positions, triangles, &projection, size, simd, &mut scratch),
                projection,
            };
        let (maps, cube) = match light.kind {
            LightKind::Directional { direction } => {
                let projection = projection::directional(direction, bounds, size);
                (vec![draw(projection, positions, triangles)], None)
            }
            LightKind::Spot {
                position,
                direction,
                cos_outer,
                ..
            } if !projection::spot_needs_cube(cos_outer) => {
                let projection = projection::spot(position, direction, cos_outer, bounds, size);
                (vec![draw(projection, positions, triangles)], None)
            }
            LightKind::Spot { position, .. } | LightKind::Point { position, .. } => {
                // Each face draws only the triangles that can reach it (the same bytes).
                let tan_half = projection::cube_tan_half(size);
                let mut reach = CubeReach::new(positions, triangles, bounds, position, tan_half);
                let faces = projection::cube(position, bounds, size)
                    .into_iter()
                    .enumerate();
                let maps = faces
                    .map(|(face, projection)| {
                        let share = reach.share(face);
                        draw(projection, &share.positions, &share.triangles)
                    })
                    .collect();
                (maps, Some(position))
            }
        };
        LightMaps {
            maps,
            cube,
            size,
            filter,
        }
    }

    /// The visibility in `[0, 1]` of this light, arriving from the unit direction `to_light`, at
    /// `p` on a face of unit geometric normal `face`.
    #[inline(always)]
    pub fn visibility(&self, p: Vec3, face: Vec3, to_light: Vec3) -> f32 {
        let cos_theta = face.dot(to_light);
        let n = if cos_theta >= 0.0 { face } else { -face };
        let cos_theta = cos_theta.abs().clamp(MIN_COS, 1.0);
        let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
        let tan_theta = sin_theta / cos_theta;
        let map = match self.cube {
            Some(eye) => &self.maps[cube_face(p - eye)],
            None => &self.maps[0],
        };
        let w = map.projection.footprint.at(p);
        let offset = p + n * (w * sin_theta);
        let q = offset + to_light * (w * (SLOPE_BIAS * tan_theta + CONSTANT_BIAS));
        self.filtered(map, map.projection.window(q, self.size))
    }

    /// [`LightMaps::visibility`] of the lanes in `lanes` (bit k: lane k) at once, bit for bit:
    /// each step of its arithmetic written out per component in lane loops that vectorise (the
    /// tilt, the footprint, the biased point and its projection, in the same operations and
    /// order as the glam code of the one-point path), then each lane's texels. Other lanes
    /// are 1.
    #[inline(always)]
    pub fn visibility_lanes(&self, p: &Lane3, face: &Lane3, to_light: &Lane3, lanes: u32) -> Lane {
        if lanes == 0 {
            return [1.0; LANES];
        }
        let mut n = [[0.0; LANES]; 3];
        let (mut sin_theta, mut tan_theta) = ([0.0; LANES], [0.0; LANES]);
        for k in 0..LANES {
            let cos_theta = face[0][k] * to_light[0][k]
                + face[1][k] * to_light[1][k]
                + face[2][k] * to_light[2][k];
            let towards = cos_theta >= 0.0;
            for c in 0..3 {
                n[c][k] = if towards { face[c][k] } else { -face[c][k] };
            }
            let cos_theta = cos_theta.abs().clamp(MIN_COS, 1.0);
            sin_theta[k] = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
            tan_theta[k] = sin_theta[k] / cos_theta;
        }
        let map_of = match self.cube {
            Some(eye) => cube_faces(p, eye),
            None => [0; LANES],
        };
        // Almost always every lane reads one map (a packet is a few neighbouring pixels): its
        // footprint and projection are then applied lane-parallel from its own numbers.
        let first = map_of[lanes.trailing_zeros() as usize];
        let mut one_map = true;
        for (k, &map) in map_of.iter().enumerate() {
            one_map &= (lanes >> k) & 1 == 0 || map == first;
        }
        let w = match one_map {
            true => footprints(&self.maps[first].projection.footprint, p),
            false => std::array::from_fn(|k| {
                let at = Vec3::new(p[0][k], p[1][k], p[2][k]);
                self.maps[map_of[k]].projection.footprint.at(at)
            }),
        };
        let mut q = [[0.0; LANES]; 3];
        for k in 0..LANES {
            let (along_n, along_l) = (
                w[k] * sin_theta[k],
                w[k] * (SLOPE_BIAS * tan_theta[k] + CONSTANT_BIAS),
            );
            for c in 0..3 {
                let offset = p[c][k] + n[c][k] * along_n;
                q[c][k] = offset + to_light[c][k] * along_l;
            }
        }
        let mut lit = [1.0; LANES];
        if !one_map {
            // Lanes on either side of a cube's edge: each lane on its own.
            for k in 0..LANES {
                if (lanes >> k) & 1 == 1 {
                    let map = &self.maps[map_of[k]];
                    let at = map
                        .projection
                        .window(Vec3::new(q[0][k], q[1][k], q[2][k]), self.size);
                    lit[k] = self.filtered(map, at);
                }
            }
            return lit;
        }
        let map = &self.maps[first];
        let at = windows(&map.projection.clip_from_world, &q, self.size);
        match self.filter {
            ShadowFilter::Hard => {
                for k in 0..LANES {
                    if (lanes >> k) & 1 == 1 {
                        let at = Vec3::new(at[0][k], at[1][k], at[2][k]);
                        lit[k] = self.filtered(map, at);
                    }
                }
            }
            ShadowFilter::Pcf => {
                // The lanes' kernels first, field by field in loops that vectorise.
                let kernels = PcfLanes::at(&at);
                for (k, lit) in lit.iter_mut().enumerate() {
                    if (lanes >> k) & 1 == 1 {
                        *lit = kernels.kernel(k).lit(&map.depth);
                    }
                }
            }
        }
        lit
    }

    /// The filter's visibility at window position `at` of `map`.
    #[inline(always)]
    fn filtered(&self, map: &Map, at: Vec3) -> f32 {
        match self.filter {
            ShadowFilter::Hard => {
                let lit = map.depth.at(floored(at.x).whole, floored(at.y).whole) >= at.z;
                if lit { 1.0 } else { 0.0 }
            }
            ShadowFilter::Pcf => pcf(&map.depth, at),
        }
    }
}

/// Each lane's cube face ([`cube_face`] of `p − eye`, the same comparisons without branches).
#[inline(always)]
fn cube_faces(p: &Lane3, eye: Vec3) -> [usize; LANES] {
    let mut faces = [0; LANES];
    for (k, face) in faces.iter_mut().enumerate() {
        let d = [p[0][k] - eye.x, p[1][k] - eye.y, p[2][k] - eye.z];
        let a = d.map(f32::abs);
        let x_wins = (a[0] >= a[1]) & (a[0] >= a[2]);
        let y_wins = a[1] >= a[2];
        let axis = if x_wins {
            0
        } else if y_wins {
            1
        } else {
            2
        };
        // Negative or NaN: the second face of the axis, as `cube_face`'s `else`.
        let non_negative = d[axis] >= 0.0;
        *face = 2 * axis + usize::from(!non_negative);
    }
    faces
}

/// Each lane's texel size at `p` in one map ([`Footprint::at`], the same arithmetic).
#[inline(always)]
fn footprints(footprint: &Footprint, p: &Lane3) -> Lane {
    match *footprint {
        Footprint::Constant(w) => [w; LANES],
        Footprint::Perspective {
            eye,
            forward,
            per_distance,
        } => {
            let mut w = [0.0; LANES];
            for k in 0..LANES {
                let to_p = [p[0][k] - eye.x, p[1][k] - eye.y, p[2][k] - eye.z];
                let depth =
                    (to_p[0] * forward.x + to_p[1] * forward.y + to_p[2] * forward.z).max(1e-6);
                let r2 = to_p[0] * to_p[0] + to_p[1] * to_p[1] + to_p[2] * to_p[2];
                w[k] = per_distance * r2 / depth;
            }
            w
        }
    }
}

/// Each lane's point `q` in one map's window coordinates ([`MapProjection::window`]: glam's
/// matrix product adds the columns' products in order, x, y, z, then w times 1).
#[inline(always)]
fn windows(clip_from_world: &Mat4, q: &Lane3, size: u32) -> Lane3 {
    let m = clip_from_world.to_cols_array();
    let s = size as f32;
    let mut at = [[0.0; LANES]; 3];
    for k in 0..LANES {
        let mut clip = [0.0; 4];
        for (c, clip) in clip.iter_mut().enumerate() {
            *clip = m[c] * q[0][k] + m[4 + c] * q[1][k] + m[8 + c] * q[2][k] + m[12 + c] * 1.0;
        }
        let ndc = [0, 1, 2].map(|c| clip[c] / clip[3]);
        at[0][k] = (ndc[0] + 1.0) * 0.5 * s;
        at[1][k] = (1.0 - ndc[1]) * 0.5 * s;
        at[2][k] = 0.5 * ndc[2] + 0.5;
    }
    at
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::shapes;
    use crate::shading::Attenuation;
    use crate::test_numbers::signed_unit_numbers;

    /// Lookups far past a map's edge (clamped to ±2²² texels) read the edge texels with the
    /// weights of nearer points past it: the same values as 100 texels out. The map is of a
    /// sloping plane wider than the bounds, so its edge texels hold depths across the range.
    #[test]
    fn lookups_far_outside_the_map_are_those_just_outside() {
        let mut slope = shapes::plane(8);
        for p in &mut slope.positions {
            *p = Vec3::new(3.0 * p.x, 0.9 * p.z, 3.0 * p.z);
        }
        let bounds = Bounds {
            lo: Vec3::splat(-1.0),
            hi: Vec3::splat(1.0),
        };
        let light = Light {
            kind: LightKind::Directional {
                direction: Vec3::NEG_Y,
            },
            radiance: Vec3::ONE,
        };
        let mut compared = [0; 2];
        for filter in [ShadowFilter::Hard, ShadowFilter::Pcf] {
            let maps = LightMaps::draw(
                &light,
                &slope.positions,
                &slope.indices,
                bounds,
                (64, filter),
                SimdLevel::Best,
            );
            let map = &maps.maps[0];
            for y in 0..64 {
                for z in [0.2, 0.5, 0.9] {
                    let (y, z) = (y as f32 + 0.3, z);
                    for (near, far) in [(-100.0, -1e7), (164.0, 3e7), (-100.5, -5e9), (164.5, 6e6)]
                    {
                        let a = maps.filtered(map, Vec3::new(near, y, z));
                        let b = maps.filtered(map, Vec3::new(far, y, z));
                        assert_eq!(a.to_bits(), b.to_bits(), "{filter:?} x {far} y {y} z {z}");
                        compared[usize::from(a < 1.0)] += 1;
                    }
                }
            }
        }
        assert!(
            compared[0] > 0 && compared[1] > 0,
            "lit and shadowed: {compared:?}"
        );
    }

    /// The lanes' lookup gives the one-point lookup's bits in every lane it is asked for, and 1
    /// in the others: a unit sphere over a plane (y = −1.5), each kind of light (a spot light
    /// with one map and one wide enough for a cube), both filters, at points all around the
    /// scene with faces turned every way (so some lanes light the back of their face).
    #[test]
    fn lanes_look_up_exactly_what_one_point_does() {
        let sphere = shapes::sphere(24);
        let plane = shapes::plane(4);
        let mut positions = sphere.positions.clone();
        let mut triangles = sphere.indices.clone();
        let first = positions.len() as u32;
        positions.extend(
            plane
                .positions
                .iter()
                .map(|p| *p * 4.0 + Vec3::new(0.0, -1.5, 0.0)),
        );
        triangles.extend(plane.indices.iter().map(|t| t.map(|i| i + first)));
        let (lo, hi) = positions
            .iter()
            .fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), &p| {
                (lo.min(p), hi.max(p))
            });
        let attenuation = Attenuation::InverseSquare;
        let lights = [
            LightKind::Directional {
                direction: Vec3::new(0.3, -1.0, 0.2).normalize(),
            },
            LightKind::Spot {
                position: Vec3::new(0.5, 4.0, 0.5),
                direction: Vec3::NEG_Y,
                cos_inner: 25f32.to_radians().cos(),
                cos_outer: 30f32.to_radians().cos(),
                attenuation,
            },
            LightKind::Spot {
                position: Vec3::new(-0.5, 3.0, 0.0),
                direction: Vec3::NEG_Y,
                cos_inner: 60f32.to_radians().cos(),
                cos_outer: 75f32.to_radians().cos(),
                attenuation,
            },
            LightKind::Point {
                position: Vec3::new(1.0, 2.5, -1.0),
                attenuation,
            },
        ];
        let mut next = signed_unit_numbers(0x2545_f491_4f6c_dd1d);
        let (mut lanes_compared, mut partly_lit) = (0, 0);
        for kind in lights {
            let light = Light {
                kind,
                radiance: Vec3::ONE,
            };
            for filter in [ShadowFilter::Hard, ShadowFilter::Pcf] {
                let bounds = Bounds { lo, hi };
                let maps = LightMaps::draw(
                    &light,
                    &positions,
                    &triangles,
                    bounds,
                    (256, filter),
                    SimdLevel::Best,
                );
                assert_eq!(
                    maps.cube.is_some(),
                    matches!(kind, LightKind::Point { .. })
                        || matches!(kind, LightKind::Spot { cos_outer, .. } if projection::spot_needs_cube(cos_outer))
                );
                for round in 0..200 {
                    let (mut p, mut face, mut to_light) =
                        ([[0.0; LANES]; 3], [[0.0; LANES]; 3], [[0.0; LANES]; 3]);
                    // Odd rounds: eight points within 0.02 of each other, as a packet's
                    // neighbouring pixels (mostly in one cube face); even rounds: anywhere.
                    let centre = Vec3::new(2.0 * next(), 1.8 * next(), 2.0 * next());
                    for k in 0..LANES {
                        let at = match round % 2 {
                            1 => centre + 0.02 * Vec3::new(next(), next(), next()),
                            _ => Vec3::new(2.0 * next(), 1.8 * next(), 2.0 * next()),
                        };
                        let n = Vec3::new(next(), next(), next()).normalize_or(Vec3::Y);
                        let l = match kind {
                            LightKind::Directional { direction } => -direction,
                            LightKind::Spot { position, .. }
                            | LightKind::Point { position, .. } => (position - at).normalize(),
                        };
                        for c in 0..3 {
                            (p[c][k], face[c][k], to_light[c][k]) = (at[c], n[c], l[c]);
                        }
                    }
                    let asked = if round % 4 == 0 { 0b1011_0110 } else { 0xff };
                    let lit = maps.visibility_lanes(&p, &face, &to_light, asked);
                    for k in 0..LANES {
                        let lane = |v: &Lane3| Vec3::new(v[0][k], v[1][k], v[2][k]);
                        let expected = match (asked >> k) & 1 {
                            1 => maps.visibility(lane(&p), lane(&face), lane(&to_light)),
                            _ => 1.0,
                        };
                        assert_eq!(
                            lit[k].to_bits(),
                            expected.to_bits(),
                            "{kind:?} {filter:?} lane {k}"
                        );
                        lanes_compared += usize::from((asked >> k) & 1 == 1 && expected < 1.0);
                        partly_lit += usize::from(expected > 0.0 && expected < 1.0);
                    }
                }
            }
        }
        // Shadowed lanes were among them (the comparison is not only of lit points).
        assert!(lanes_compared > 500, "{lanes_compared} shadowed lanes");
        // And lanes on a shadow's edge, whose filter sums mixed comparisons.
        assert!(partly_lit > 50, "{partly_lit} lanes partly lit");
    }
}
