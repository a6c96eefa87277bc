//! Shadows (SPEC §7): whether the segment from a shaded point to a light meets a triangle.
//!
//! - [`ShadowSettings`]: the scene's `render.shadows`, `shadow_map_size`, `shadow_filter`.
//! - [`Occluders`]: what a frame tests against, prepared once per frame: a [`bvh::Bvh`] for
//!   `"ray"` (exact, with the watertight test of [`watertight`]), or every triangle one by one
//!   (the plain renderer's oracle); for `"map"`, each shadow-casting light's depth maps
//!   ([`projection`] fits them, [`depth_map`] draws them, [`lookup`] reads them).
//! - [`shade_point`]: the reflection model at one point with each light's visibility, and the
//!   `shadow` image's value there; the lane kernels take the same visibilities per lane;
//!   [`shares`] weighs flat and Gouraud lighting by each pixel's own visibility.

pub(crate) mod bvh;
pub(crate) mod cube_reach;
pub(crate) mod depth_map;
pub(crate) mod lookup;
mod pcf;
pub(crate) mod projection;
pub mod settings;
pub(crate) mod shares;
pub(crate) mod watertight;

pub use settings::{ShadowFilter, ShadowMode, ShadowSettings};

use crate::mesh::info::bounds;
use crate::shading::phong::{Material, ShadePoint, Terms, lighting_direction, shade_with};
use crate::shading::{Light, LightKind};
use crate::simd::SimdLevel;
use crate::world::World;
use bvh::Bvh;
use glam::Vec3;
use lookup::LightMaps;
use projection::Bounds;
use rayon::prelude::*;
use watertight::ShearedRay;

/// What a frame's shadow rays are tested against.
enum Occlusion {
    /// Through the hierarchy.
    Hierarchy(Bvh),
    /// Every triangle in turn (the plain renderer).
    Every(Vec<[Vec3; 3]>),
    /// Per light of the world, its maps (`None` for a light that casts no shadows).
    Maps(Vec<Option<LightMaps>>),
}

/// The shadow casters of a frame and which lights cast shadows.
pub(crate) struct Occluders {
    occlusion: Occlusion,
    /// Per light of the world: whether it casts shadows.
    casts: Vec<bool>,
    /// The lights' positions (point, spot) or `None` (directional).
    positions: Vec<Option<Vec3>>,
    /// SPEC §7's offset of a ray's origin along the geometric normal: `1e-4 ×` the diagonal
    /// of the world's bounding box.
    offset: f32,
}

impl Occluders {
    /// The occluders of `world`'s frame, or `None` when its shadows are off or no light casts
    /// them; shadow maps are drawn with the tile kernels of `simd`.
    pub fn prepare(world: &World, simd: SimdLevel) -> Option<Occluders> {
        Self::with(world, simd, |w| {
            Occlusion::Hierarchy(Bvh::build(&w.positions, &w.triangles))
        })
    }

    /// [`Occluders::prepare`] testing every triangle in turn, with no hierarchy (the plain
    /// renderer's route to the same answer). Shadow maps are the same maps: they are what
    /// `"map"` means.
    pub fn prepare_plain(world: &World) -> Option<Occluders> {
        Self::with(world, SimdLevel::Portable, |w| {
            Occlusion::Every(
                (w.triangles.iter())
                    .map(|t| t.map(|i| w.positions[i as usize]))
                    .collect(),
            )
        })
    }

    /// The occluders of `world`: its maps for `"map"`, else what `exact` builds.
    fn with(
        world: &World,
        simd: SimdLevel,
        exact: impl FnOnce(&World) -> Occlusion,
    ) -> Option<Occluders> {
        if world.shadows.mode == ShadowMode::None {
            return None;
        }
        let casts: Vec<bool> = (0..world.lights.len())
            .map(|i| world.light_casts_shadows(i))
            .collect();
        if !casts.contains(&true) {
            return None;
        }
        let (lo, hi) = bounds(&world.positions);
        let occlusion = match world.shadows.mode {
            ShadowMode::Map => Occlusion::Maps(draw_maps(world, &casts, Bounds { lo, hi }, simd)),
            _ => exact(world),
        };
        Some(Occluders {
            occlusion,
            casts,
            positions: world.lights.iter().map(light_position).collect(),
            offset: 1e-4 * (hi - lo).length(),
        })
    }

    /// Whether light `i` casts shadows.
    #[inline(always)]
    pub fn casts(&self, i: usize) -> bool {
        self.casts[i]
    }

    /// Light `i`'s shadow maps, when the occluders are maps and it has them (its
    /// [`Occluders::visibility`] is then theirs).
    #[inline(always)]
    pub fn light_maps(&self, i: usize) -> Option<&LightMaps> {
        match &self.occlusion {
            Occlusion::Maps(maps) => maps[i].as_ref(),
            _ => None,
        }
    }

    /// The visibility of light `i` (0 or 1 by ray, in `[0, 1]` from a filtered map), arriving
    /// from the unit direction `to_light`, at `p` on a triangle of unit geometric normal
    /// `face`. Inlined, so a map lookup is compiled into the shading kernel that asks for it
    /// (for its instruction set) and the lookups of a packet's lanes overlap; rays go through
    /// [`Occluders::ray_visibility`].
    #[inline(always)]
    pub fn visibility(&self, i: usize, p: Vec3, face: Vec3, to_light: Vec3) -> f32 {
        match &self.occlusion {
            Occlusion::Maps(maps) => match &maps[i] {
                Some(light) => light.visibility(p, face, to_light),
                None => 1.0,
            },
            _ => self.ray_visibility(i, p, face, to_light),
        }
    }

    /// [`Occluders::visibility`] by a shadow ray: 0 or 1.
    #[inline(never)]
    fn ray_visibility(&self, i: usize, p: Vec3, face: Vec3, to_light: Vec3) -> f32 {
        let side = if face.dot(to_light) >= 0.0 {
            face
        } else {
            -face
        };
        let origin = p + side * self.offset;
        // A segment to the light's position (t in (0, 1)), or a ray towards a directional one.
        let (direction, t_max) = match self.positions[i] {
            Some(at) => (at - origin, 1.0),
            None => (to_light, f32::INFINITY),
        };
        let blocked = match &self.occlusion {
            Occlusion::Maps(_) => unreachable!("maps are looked up, not traced"),
            Occlusion::Hierarchy(bvh) => bvh.occluded(origin, direction, t_max),
            Occlusion::Every(tris) => {
                let ray = ShearedRay::new(origin, direction);
                tris.iter().any(|&t| ray.hits(t, t_max))
            }
        };
        if blocked { 0.0 } else { 1.0 }
    }
}

/// The maps of each light of `world` that `casts` shadows, drawn in parallel.
fn draw_maps(
    world: &World,
    casts: &[bool],
    bounds: Bounds,
    simd: SimdLevel,
) -> Vec<Option<LightMaps>> {
    let settings = (world.shadows.map_size, world.shadows.filter);
    (world.lights.par_iter().zip(casts))
        .map(|(light, &casts)| {
            casts.then(|| {
                let (positions, triangles) = (&world.positions, &world.triangles);
                LightMaps::draw(light, positions, triangles, bounds, settings, simd)
            })
        })
        .collect()
}

/// Where a light is (`None` for a directional one).
fn light_position(light: &Light) -> Option<Vec3> {
    match light.kind {
        LightKind::Point { position, .. } | LightKind::Spot { position, .. } => Some(position),
        LightKind::Directional { .. } => None,
    }
}

/// A point's terms and its `shadow` image value.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ShadedPoint {
    /// Ambient, diffuse and specular, each light's share times its visibility.
    pub terms: Terms,
    /// The mean visibility over the lights that cast shadows and can light the point; 1 where
    /// there is none.
    pub shadow: f32,
}

/// The reflection model at `p_world` with unit shading normal `normal` on a surface of unit
/// geometric normal `face`, each light seen through `occluders` (all visible without).
pub(crate) fn shade_point(
    world: &World,
    occluders: Option<&Occluders>,
    material: &Material,
    p_world: Vec3,
    normal: Vec3,
    face: Vec3,
) -> ShadedPoint {
    let at = ShadePoint {
        p_world,
        normal,
        eye: world.camera.position,
    };
    let mut mean = MeanVisibility::default();
    let terms = shade_with(
        &at,
        material,
        world.ambient,
        &world.lights,
        world.specular,
        |i, to_light| match occluders {
            Some(o) if o.casts(i) => mean.add(o.visibility(i, p_world, face, to_light)),
            _ => 1.0,
        },
    );
    ShadedPoint {
        terms,
        shadow: mean.value(),
    }
}

/// Each light's visibility at `p` (unit shading normal `n`, on a face of unit normal `face`),
/// given to `set(light, v)` (1 for a light that cannot light the point or casts no shadow);
/// returns the point's `shadow` value, as [`shade_point`] computes it.
pub(crate) fn visibility_of(
    lights: &[Light],
    occluders: &Occluders,
    [p, n, face]: [Vec3; 3],
    mut set: impl FnMut(usize, f32),
) -> f32 {
    let mut mean = MeanVisibility::default();
    for (i, light) in lights.iter().enumerate() {
        let v = match lighting_direction(light, p, n) {
            Some(to_light) if occluders.casts(i) => {
                mean.add(occluders.visibility(i, p, face, to_light))
            }
            _ => 1.0,
        };
        set(i, v);
    }
    mean.value()
}

/// A running mean of visibilities, 1 when empty.
#[derive(Clone, Copy, Default)]
pub(crate) struct MeanVisibility {
    sum: f32,
    count: u32,
}

impl MeanVisibility {
    /// Adds `v` and returns it.
    pub fn add(&mut self, v: f32) -> f32 {
        self.sum += v;
        self.count += 1;
        v
    }

    /// The mean, 1 when nothing was added.
    pub fn value(&self) -> f32 {
        if self.count == 0 {
            1.0
        } else {
            self.sum / self.count as f32
        }
    }
}
