//! Flat shading (SPEC §2): one evaluation per triangle, at its centroid, with its geometric
//! face normal (negated for a back face). Every screen triangle is lit before rasterisation;
//! its pixels take that one sample. Under shadows each shadow-casting light's share is kept
//! apart and weighed by each pixel's own visibility (SPEC §7, [`crate::shadow::shares`]).

use super::phong::{LightShare, Material};
use super::sample::{Sample, evaluate, evaluate_apart};
use crate::pipeline::bin::split_id;
use crate::pipeline::front::TriStore;
use crate::pipeline::setup::ScreenTri;
use crate::shadow::Occluders;
use crate::shadow::shares::{CastingLights, weigh_shares};
use crate::world::World;
use glam::Vec3;
use rayon::prelude::*;

/// The screen triangles lit ahead of rasterisation, chunk by chunk as the [`TriStore`] holds
/// them.
pub(crate) struct LitTriangles {
    /// One sample per screen triangle; under shadows without the casting lights.
    pub samples: Vec<Vec<Sample>>,
    /// Under shadows, which lights cast them and their shares, `casting.count()` per triangle
    /// in the chunks of `samples`.
    pub shadowed: Option<TriangleShares>,
}

/// The casting lights' unshadowed shares at every screen triangle's centroid.
pub(crate) struct TriangleShares {
    pub casting: CastingLights,
    pub shares: Vec<Vec<LightShare>>,
}

/// One sample per screen triangle; with `occluders`, the casting lights kept apart.
pub(crate) fn light_triangles(
    world: &World,
    tris: TriStore,
    occluders: Option<&Occluders>,
) -> LitTriangles {
    let Some(occluders) = occluders else {
        let samples = (tris.chunks().par_iter())
            .map(|chunk| chunk.iter().map(|t| flat_sample(world, t)).collect())
            .collect();
        return LitTriangles {
            samples,
            shadowed: None,
        };
    };
    let casting = CastingLights::of(world, occluders);
    let k = casting.count();
    let (samples, shares) = (tris.chunks().par_iter())
        .map(|chunk| {
            let mut shares = vec![LightShare::default(); k * chunk.len()];
            let samples = (chunk.iter().zip(shares.chunks_mut(k)))
                .map(|(t, shares)| {
                    let (material, centroid, normal) = centroid_of(world, t);
                    evaluate_apart(world, &casting, material, centroid, normal, shares)
                })
                .collect();
            (samples, shares)
        })
        .unzip();
    LitTriangles {
        samples,
        shadowed: Some(TriangleShares { casting, shares }),
    }
}

/// The source triangle of `t` lit once at its centroid with its face normal.
fn flat_sample(w: &World, t: &ScreenTri) -> Sample {
    let (material, centroid, normal) = centroid_of(w, t);
    let face = w.face_normal(t.source as usize);
    evaluate(w, None, material, centroid, [normal, face])
}

/// The material of `t`'s source triangle, its centroid, and its face normal on the side `t`
/// shows.
fn centroid_of<'w>(w: &'w World, t: &ScreenTri) -> (&'w Material, Vec3, Vec3) {
    let vi = w.triangles[t.source as usize];
    let p = vi.map(|i| w.positions[i as usize]);
    let centroid = (p[0] + p[1] + p[2]) / 3.0;
    let face = w.face_normal(t.source as usize);
    let normal = if t.back_facing { -face } else { face };
    let material = &w.materials[w.triangle_material[t.source as usize] as usize];
    (material, centroid, normal)
}

/// The flat sample of screen triangle `id` (which is `t`) at source barycentrics `b` (the
/// pixel's point): its one sample, under shadows with the casting lights weighed by their
/// visibility there.
#[inline(always)]
pub(crate) fn pixel_sample(
    w: &World,
    lit: &LitTriangles,
    occluders: Option<&Occluders>,
    id: u32,
    t: &ScreenTri,
    b: impl FnOnce() -> Vec3,
) -> Sample {
    let (chunk, i) = split_id(id);
    let sample = lit.samples[chunk][i];
    let (Some(occluders), Some(shadowed)) = (occluders, &lit.shadowed) else {
        return sample;
    };
    let b = b();
    let vi = w.triangles[t.source as usize].map(|i| w.positions[i as usize]);
    let p = vi[0] * b.x + vi[1] * b.y + vi[2] * b.z;
    let k = shadowed.casting.count();
    let shares = &shadowed.shares[chunk][i * k..(i + 1) * k];
    let seen = weigh_shares(
        w,
        occluders,
        &shadowed.casting,
        sample.terms,
        |j| shares[j],
        // The sample's normal is the face normal on the side shown: the geometric face normal
        // itself as far as a lookup or a ray is concerned (each turns it to the light).
        [p, sample.normal, sample.normal],
    );
    Sample {
        terms: seen.terms,
        shadow: seen.shadow,
        ..sample
    }
}
