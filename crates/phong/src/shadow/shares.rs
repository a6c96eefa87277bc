//! Flat and Gouraud under shadows (SPEC §7: "each light's share of the colour — flat: per
//! triangle, Gouraud: per vertex and interpolated — is multiplied by that pixel's
//! visibility").
//!
//! The lighting done ahead of rasterisation (at a triangle's centroid, at a vertex) keeps each
//! shadow-casting light's diffuse and specular apart from the rest of the terms; each pixel
//! then adds those shares, taken once or interpolated, times each light's visibility at the
//! pixel's own point. A shadow boundary therefore crosses a flat triangle or a Gouraud one
//! where it falls, as it does under Phong shading.

use super::{Occluders, ShadedPoint, visibility_of};
use crate::shading::phong::{LightShare, Material, ShadePoint, Terms, ambient_term, shade_each};
use crate::world::World;
use glam::Vec3;

/// Which of a world's lights have their shares kept apart: those that cast shadows.
pub(crate) struct CastingLights {
    /// Per light of the world: its position among the casting lights, or `None`.
    rank: Vec<Option<u32>>,
    /// How many lights cast shadows (at least one: [`Occluders`] exist only then).
    count: usize,
}

impl CastingLights {
    /// The casting lights of `world` as `occluders` says.
    pub fn of(world: &World, occluders: &Occluders) -> Self {
        let mut count = 0;
        let rank = (0..world.lights.len())
            .map(|i| {
                occluders.casts(i).then(|| {
                    count += 1;
                    (count - 1) as u32
                })
            })
            .collect();
        CastingLights { rank, count }
    }

    /// How many shares each lit point keeps.
    #[inline(always)]
    pub fn count(&self) -> usize {
        self.count
    }
}

/// The terms at `p_world` (unit shading normal `normal`) without the casting lights, whose
/// unshadowed shares go to `shares` (one per casting light, in order; zero for a light that
/// cannot light the point).
pub(crate) fn shade_apart(
    world: &World,
    casting: &CastingLights,
    material: &Material,
    p_world: Vec3,
    normal: Vec3,
    shares: &mut [LightShare],
) -> Terms {
    shares.fill(LightShare::default());
    let at = ShadePoint {
        p_world,
        normal,
        eye: world.camera.position,
    };
    let mut rest = Terms {
        ambient: ambient_term(material, world.ambient),
        ..Terms::default()
    };
    let (lights, specular) = (&world.lights, world.specular);
    shade_each(
        &at,
        material,
        lights,
        specular,
        |_, _| 1.0,
        |i, share| match casting.rank[i] {
            Some(j) => shares[j as usize] = share,
            None => {
                rest.diffuse += share.diffuse;
                rest.specular += share.specular;
            }
        },
    );
    rest
}

/// A pixel's terms and `shadow` value: `rest` plus, for each casting light `j`, `share(j)`
/// times the light's visibility at the pixel's point `p` (shading normal `n`, on a face of
/// unit geometric normal `face`). A light that cannot light `p` itself keeps its whole share:
/// flat and Gouraud took it where they lit.
#[inline]
pub(crate) fn weigh_shares(
    world: &World,
    occluders: &Occluders,
    casting: &CastingLights,
    mut rest: Terms,
    share: impl Fn(usize) -> LightShare,
    [p, n, face]: [Vec3; 3],
) -> ShadedPoint {
    let shadow = visibility_of(&world.lights, occluders, [p, n, face], |i, v| {
        if let Some(j) = casting.rank[i] {
            let s = share(j as usize);
            rest.diffuse += s.diffuse * v;
            rest.specular += s.specular * v;
        }
    });
    ShadedPoint {
        terms: rest,
        shadow,
    }
}

/// `Σ w_k · shares_k`: a casting light's share interpolated from a triangle's three corners.
#[inline(always)]
pub(crate) fn interpolated(corners: [&LightShare; 3], w: [f32; 3]) -> LightShare {
    LightShare {
        diffuse: corners[0].diffuse * w[0] + corners[1].diffuse * w[1] + corners[2].diffuse * w[2],
        specular: corners[0].specular * w[0]
            + corners[1].specular * w[1]
            + corners[2].specular * w[2],
    }
}
