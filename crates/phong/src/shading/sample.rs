//! One shaded pixel as the outputs need it: the model's three terms, the unlit colour and the
//! shading normal; the values a pixel's outputs show (one sample's, or the mean of several);
//! and how they are written into a segment of the frame.

use super::phong::{LightShare, Material, Terms};
use crate::color::{Encoding, pack_rgba, quantize};
use crate::pipeline::TILE;
use crate::pipeline::segment::Segment;
use crate::shadow::shares::{CastingLights, shade_apart};
use crate::shadow::{Occluders, shade_point};
use crate::target::Aov;
use crate::world::World;
use glam::Vec3;

/// The values of one shaded pixel.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Sample {
    /// Ambient, diffuse and specular.
    pub terms: Terms,
    /// `Cd`.
    pub unlit: Vec3,
    /// The unit shading normal (flipped for a back face).
    pub normal: Vec3,
    /// The `shadow` image's value (SPEC §7).
    pub shadow: f32,
}

impl Sample {
    /// The sample where the material's texel is `texel`: the diffuse term and `Cd` (the unlit
    /// value) multiplied by it, and the ambient term where `Ca` follows `Cd`. The model is
    /// linear in `Cd` and `Ca`, so this equals evaluating it with the textured colours.
    #[inline]
    pub fn textured(mut self, texel: Vec3, ambient_textured: bool) -> Sample {
        self.terms.diffuse *= texel;
        if ambient_textured {
            self.terms.ambient *= texel;
        }
        self.unlit *= texel;
        self
    }
}

/// The reflection model at one point with the world's lights, each seen through `occluders`
/// from `p_world` on a surface of unit geometric normal `face`.
pub(crate) fn evaluate(
    w: &World,
    occluders: Option<&Occluders>,
    material: &Material,
    p_world: Vec3,
    [normal, face]: [Vec3; 2],
) -> Sample {
    let shaded = shade_point(w, occluders, material, p_world, normal, face);
    Sample {
        terms: shaded.terms,
        unlit: material.color,
        normal,
        shadow: shaded.shadow,
    }
}

/// The sample at `p_world` (unit shading normal `normal`) lit without the casting lights,
/// whose unshadowed shares go to `shares` (SPEC §7 for flat and Gouraud: see
/// [`crate::shadow::shares`]); its `shadow` value is each pixel's own.
pub(crate) fn evaluate_apart(
    w: &World,
    casting: &CastingLights,
    material: &Material,
    p_world: Vec3,
    normal: Vec3,
    shares: &mut [LightShare],
) -> Sample {
    Sample {
        terms: shade_apart(w, casting, material, p_world, normal, shares),
        unlit: material.color,
        normal,
        shadow: 1.0,
    }
}

/// What a pixel's outputs show, in linear values: one [`Sample`]'s, or (with several samples
/// per pixel) the mean of its samples' (SPEC §8).
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct PixelValue {
    /// Ambient, diffuse and specular.
    pub terms: Terms,
    /// Their sum, the final image's value.
    pub total: Vec3,
    /// `Cd`.
    pub unlit: Vec3,
    /// The normal image's value, `0.5·n + 0.5`.
    pub normal_image: Vec3,
    /// The `shadow` image's value.
    pub shadow: f32,
}

impl PixelValue {
    /// The values of one sample.
    #[inline(always)]
    pub fn of(s: &Sample) -> Self {
        PixelValue {
            terms: s.terms,
            total: s.terms.total(),
            unlit: s.unlit,
            normal_image: s.normal * 0.5 + 0.5,
            shadow: s.shadow,
        }
    }

    /// Every colour output showing `colour` (the background), and no shadow.
    pub fn uniform(colour: Vec3) -> Self {
        PixelValue {
            terms: Terms {
                ambient: colour,
                diffuse: colour,
                specular: colour,
            },
            total: colour,
            unlit: colour,
            normal_image: colour,
            shadow: 1.0,
        }
    }

    /// `self + weight · other`, value by value.
    #[inline(always)]
    pub fn add_weighted(&mut self, weight: f32, other: &PixelValue) {
        self.terms.ambient += weight * other.terms.ambient;
        self.terms.diffuse += weight * other.terms.diffuse;
        self.terms.specular += weight * other.terms.specular;
        self.total += weight * other.total;
        self.unlit += weight * other.unlit;
        self.normal_image += weight * other.normal_image;
        self.shadow += weight * other.shadow;
    }

    /// Every value times `k`.
    #[inline(always)]
    pub fn scaled(&self, k: f32) -> Self {
        PixelValue {
            terms: Terms {
                ambient: self.terms.ambient * k,
                diffuse: self.terms.diffuse * k,
                specular: self.terms.specular * k,
            },
            total: self.total * k,
            unlit: self.unlit * k,
            normal_image: self.normal_image * k,
            shadow: self.shadow * k,
        }
    }
}

/// Writes `s` into segment-local pixel `i` of `seg`: the final image in `encoding`, and each
/// requested per-term image.
#[inline(always)]
pub(crate) fn store(seg: &mut Segment, i: usize, s: &Sample, encoding: Encoding) {
    store_value(seg, i, &PixelValue::of(s), encoding);
}

/// Writes `v` into segment-local pixel `i` of `seg`, as [`store`] does.
#[inline(always)]
pub(crate) fn store_value(seg: &mut Segment, i: usize, v: &PixelValue, encoding: Encoding) {
    // (Not `array::map`: it was compiled as a function of its own, outside the kernel.)
    let [r, g, b] = [v.total.x, v.total.y, v.total.z];
    let (r, g, b) = (
        quantize(r, encoding),
        quantize(g, encoding),
        quantize(b, encoding),
    );
    *seg.rgb_at(i) = pack_rgba(r.into(), g.into(), b.into());
    for (aov, layer) in seg.layers.iter_mut() {
        layer[i / TILE][i % TILE] = match aov {
            Aov::Ambient => v.terms.ambient,
            Aov::Diffuse => v.terms.diffuse,
            Aov::Specular => v.terms.specular,
            Aov::Unlit => v.unlit,
            Aov::Normal => v.normal_image,
            Aov::Shadow => Vec3::splat(v.shadow),
            Aov::Final | Aov::Depth | Aov::DepthLinear => v.total,
        };
    }
}
