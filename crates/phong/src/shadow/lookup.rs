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

use super::depth_map::{DepthMap, MapScratch};
use super::projection::{self, Bounds, MapProjection, cube_face};
use super::settings::ShadowFilter;
use crate::shading::{Light, LightKind};
use crate::simd::SimdLevel;
use glam::Vec3;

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
        let (projections, cube) = match light.kind {
            LightKind::Directional { direction } => {
                (vec![projection::directional(direction, bounds, size)], None)
            }
            LightKind::Spot {
                position,
                direction,
                cos_outer,
                ..
            } if !projection::spot_needs_cube(cos_outer) => (
                vec![projection::spot(
                    position, direction, cos_outer, bounds, size,
                )],
                None,
            ),
            LightKind::Spot { position, .. } | LightKind::Point { position, .. } => (
                projection::cube(position, bounds, size).to_vec(),
                Some(position),
            ),
        };
        let mut scratch = MapScratch::default();
        let maps = projections
            .into_iter()
            .map(|projection| Map {
                depth: DepthMap::draw(positions, triangles, &projection, size, simd, &mut scratch),
                projection,
            })
            .collect();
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
        let at = map.projection.window(q, self.size);
        match self.filter {
            ShadowFilter::Hard => {
                let lit = map.depth.at(floor(at.x), floor(at.y)) >= at.z;
                if lit { 1.0 } else { 0.0 }
            }
            ShadowFilter::Pcf => pcf(&map.depth, at),
        }
    }
}

/// The 3×3 bilinear comparisons around window position `at` (x, y in texels, z the depth),
/// as one 4×4 weighted sum.
#[inline(always)]
fn pcf(depth: &DepthMap, at: Vec3) -> f32 {
    let (fx, fy) = (at.x - 0.5, at.y - 0.5);
    let (bx, by) = (floor(fx), floor(fy));
    let weights = |f: f32| [1.0 - f, 1.0, 1.0, f];
    let (wx, wy) = (weights(fx - bx as f32), weights(fy - by as f32));
    let (x0, y0) = (bx - 1, by - 1);
    match depth.block(x0, y0) {
        // Nothing drawn near: every comparison passes (the sum of the weights is 9).
        Some(None) => 1.0,
        Some(Some(block)) => weighted_lit(wx, wy, at.z, |i, j| block.at(i, j)),
        None => weighted_lit(wx, wy, at.z, |i, j| depth.at(x0 + i as i32, y0 + j as i32)),
    }
}

/// `⌊x⌋` for the texel coordinates of a lookup (saturating far outside the map; the same as
/// `f32::floor`, which the baseline x86-64 target calls as a function).
#[inline(always)]
fn floor(x: f32) -> i32 {
    let t = x as i32;
    if (t as f32) > x { t - 1 } else { t }
}

/// `Σ wx[i] · wy[j] · [texel(i, j) ≥ z] / 9` over the 4×4 texels (the same sum whichever
/// way the texels are fetched).
#[inline(always)]
fn weighted_lit(wx: [f32; 4], wy: [f32; 4], z: f32, texel: impl Fn(usize, usize) -> f32) -> f32 {
    let mut sum = 0.0;
    for (j, wy) in wy.iter().enumerate() {
        let mut row = 0.0;
        for (i, wx) in wx.iter().enumerate() {
            row += if texel(i, j) >= z { *wx } else { 0.0 };
        }
        sum += wy * row;
    }
    sum / 9.0
}
