//! Gouraud shading (SPEC §2): the model is evaluated at each vertex with its normal, once for
//! a front face and once with the negated normal for a back face, and each pixel interpolates
//! the colours of its triangle's vertices (perspective-correct).

use super::phong::Terms;
use super::sample::{Sample, evaluate};
use crate::pipeline::setup::ScreenTri;
use crate::shadow::Occluders;
use crate::world::World;
use glam::Vec3;
use rayon::prelude::*;

/// Each vertex lit from the front (`[0]`, its normal) and from the back (`[1]`, `−n`). Each
/// light's visibility is taken at the vertex (SPEC §7: per vertex, then interpolated), the ray
/// leaving along the vertex normal (a vertex has no one face).
pub(crate) fn light_vertices(w: &World, occluders: Option<&Occluders>) -> Vec<[Sample; 2]> {
    (0..w.positions.len())
        .into_par_iter()
        .with_min_len(1024)
        .map(|i| {
            let m = &w.materials[w.vertex_material[i] as usize];
            let (p, n) = (w.positions[i], w.normals[i]);
            [
                evaluate(w, occluders, m, p, [n, n]),
                evaluate(w, occluders, m, p, [-n, n]),
            ]
        })
        .collect()
}

/// The sample at the centre of pixel (x, y) covered by `t`: its vertices' lit values (the side
/// it shows), weighted by the perspective-correct barycentrics there.
pub(crate) fn pixel_sample(
    w: &World,
    lit: &[[Sample; 2]],
    t: &ScreenTri,
    x: i32,
    y: i32,
) -> Sample {
    let e = t.edges_at(ScreenTri::pixel_centre(x, y));
    sample_with_bary(w, lit, t, t.source_bary(e))
}

/// [`pixel_sample`] at `offset` pixels from the centre of pixel `[x, y]` (a fragment of a
/// multisampled pixel).
pub(crate) fn sample_at(
    w: &World,
    lit: &[[Sample; 2]],
    t: &ScreenTri,
    [x, y]: [i32; 2],
    offset: [f32; 2],
) -> Sample {
    let e = t.edges_at_offset(x, y, offset);
    sample_with_bary(w, lit, t, t.source_bary_f64(e))
}

/// The interpolated sample of `t` at the barycentrics `b` in its source triangle.
#[inline(always)]
fn sample_with_bary(w: &World, lit: &[[Sample; 2]], t: &ScreenTri, b: Vec3) -> Sample {
    let vi = w.triangles[t.source as usize].map(|i| i as usize);
    let sign = if t.back_facing { -1.0 } else { 1.0 };
    let normal = (w.normals[vi[0]] * b.x + w.normals[vi[1]] * b.y + w.normals[vi[2]] * b.z)
        .normalize_or_zero()
        * sign;
    let side = t.back_facing as usize;
    let terms = Terms::weighted(
        [
            &lit[vi[0]][side].terms,
            &lit[vi[1]][side].terms,
            &lit[vi[2]][side].terms,
        ],
        b.to_array(),
    );
    let unlit = lit[vi[0]][0].unlit * b.x + lit[vi[1]][0].unlit * b.y + lit[vi[2]][0].unlit * b.z;
    let shadow = lit[vi[0]][side].shadow * b.x
        + lit[vi[1]][side].shadow * b.y
        + lit[vi[2]][side].shadow * b.z;
    Sample {
        terms,
        unlit,
        normal,
        shadow,
    }
}
