//! One shaded pixel as the outputs need it: the model's three terms, the unlit colour and the
//! shading normal, and how it is written into a segment of the frame.

use super::phong::{Material, ShadePoint, Terms, shade};
use crate::color::{Encoding, pack_rgba, quantize};
use crate::pipeline::TILE;
use crate::pipeline::segment::Segment;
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
}

/// The reflection model at one point with the world's lights.
pub(crate) fn evaluate(w: &World, material: &Material, p_world: Vec3, normal: Vec3) -> Sample {
    let at = ShadePoint {
        p_world,
        normal,
        eye: w.camera.position,
    };
    Sample {
        terms: shade(&at, material, w.ambient, &w.lights, w.specular),
        unlit: material.color,
        normal,
    }
}

/// Writes `s` into segment-local pixel `i` of `seg`: the final image in `encoding`, and each
/// requested per-term image.
#[inline(always)]
pub(crate) fn store(seg: &mut Segment, i: usize, s: &Sample, encoding: Encoding) {
    let total = s.terms.total();
    let [r, g, b] = total.to_array().map(|c| quantize(c, encoding) as u32);
    *seg.rgb_at(i) = pack_rgba(r, g, b);
    for (aov, layer) in seg.layers.iter_mut() {
        layer[i / TILE][i % TILE] = match aov {
            Aov::Ambient => s.terms.ambient,
            Aov::Diffuse => s.terms.diffuse,
            Aov::Specular => s.terms.specular,
            Aov::Unlit => s.unlit,
            Aov::Normal => s.normal * 0.5 + 0.5,
            Aov::Final | Aov::Depth => total,
        };
    }
}
