//! The vertex stage: every world-space position to homogeneous clip space.

use glam::{Mat4, Vec3, Vec4};
use rayon::prelude::*;

/// `pos_clip = clip_from_world · (p_world, 1)` for every vertex into `out` (reusing its
/// memory), in parallel: each result depends on its own input only, so the order of work does
/// not matter.
pub fn transform_into(p_world: &[Vec3], clip_from_world: Mat4, out: &mut Vec<Vec4>) {
    out.clear();
    out.par_extend(
        p_world
            .par_iter()
            .with_min_len(4096)
            .map(|p| clip_from_world * p.extend(1.0)),
    );
}
