//! Flat shading (SPEC §2): one evaluation per triangle, at its centroid, with its geometric
//! face normal (negated for a back face). Every screen triangle is lit before rasterisation;
//! its pixels take that one sample.

use super::sample::{Sample, evaluate};
use crate::pipeline::front::TriStore;
use crate::pipeline::setup::ScreenTri;
use crate::shadow::Occluders;
use crate::world::World;
use rayon::prelude::*;

/// One sample per screen triangle, chunk by chunk as the [`TriStore`] holds them.
/// Each light's visibility is taken at the centroid too (SPEC §7: per triangle).
pub(crate) fn light_triangles(
    world: &World,
    tris: TriStore,
    occluders: Option<&Occluders>,
) -> Vec<Vec<Sample>> {
    tris.chunks()
        .par_iter()
        .map(|chunk| {
            (chunk.iter())
                .map(|t| flat_sample(world, occluders, t))
                .collect()
        })
        .collect()
}

/// The source triangle of `t` lit once at its centroid with its face normal.
fn flat_sample(w: &World, occluders: Option<&Occluders>, t: &ScreenTri) -> Sample {
    let vi = w.triangles[t.source as usize];
    let p = vi.map(|i| w.positions[i as usize]);
    let centroid = (p[0] + p[1] + p[2]) / 3.0;
    let face = w.face_normal(t.source as usize);
    let normal = if t.back_facing { -face } else { face };
    let material = &w.materials[w.triangle_material[t.source as usize] as usize];
    evaluate(w, occluders, material, centroid, [normal, face])
}
