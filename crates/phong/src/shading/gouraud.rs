//! Gouraud shading (SPEC §2): the model is evaluated at each vertex with its normal, once for
//! a front face and once with the negated normal for a back face, and each pixel interpolates
//! the colours of its triangle's vertices (perspective-correct). Under shadows each
//! shadow-casting light's share is interpolated apart and weighed by the pixel's own
//! visibility (SPEC §7, [`crate::shadow::shares`]).

use super::phong::{LightShare, Terms};
use super::sample::{Sample, evaluate, evaluate_apart};
use crate::pipeline::setup::ScreenTri;
use crate::shadow::Occluders;
use crate::shadow::shares::{CastingLights, interpolated, weigh_shares};
use crate::world::World;
use glam::Vec3;
use rayon::prelude::*;

/// The world's vertices lit ahead of rasterisation.
pub(crate) struct LitVertices {
    /// Each vertex lit from the front (`[0]`, its normal) and from the back (`[1]`, `−n`);
    /// under shadows without the casting lights.
    pub lit: Vec<[Sample; 2]>,
    /// Under shadows, which lights cast them and their shares, `casting.count()` per side of
    /// a vertex: those of vertex `v`, side `s` start at `(2v + s) · count`.
    pub shadowed: Option<VertexShares>,
}

/// The casting lights' unshadowed shares at every vertex.
pub(crate) struct VertexShares {
    pub casting: CastingLights,
    pub shares: Vec<LightShare>,
}

/// Every vertex of `w` lit from both sides; with `occluders`, the casting lights kept apart.
pub(crate) fn light_vertices(w: &World, occluders: Option<&Occluders>) -> LitVertices {
    let Some(occluders) = occluders else {
        let lit = (0..w.positions.len())
            .into_par_iter()
            .with_min_len(1024)
            .map(|i| {
                let m = &w.materials[w.vertex_material[i] as usize];
                let (p, n) = (w.positions[i], w.normals[i]);
                [
                    evaluate(w, None, m, p, [n, n]),
                    evaluate(w, None, m, p, [-n, n]),
                ]
            })
            .collect();
        return LitVertices {
            lit,
            shadowed: None,
        };
    };
    let casting = CastingLights::of(w, occluders);
    let k = casting.count();
    let mut lit = vec![[Sample::default(); 2]; w.positions.len()];
    let mut shares = vec![LightShare::default(); 2 * k * w.positions.len()];
    (lit.par_iter_mut().zip(shares.par_chunks_mut(2 * k)))
        .enumerate()
        .with_min_len(1024)
        .for_each(|(i, (sides, shares))| {
            let m = &w.materials[w.vertex_material[i] as usize];
            let (p, n) = (w.positions[i], w.normals[i]);
            let (front, back) = shares.split_at_mut(k);
            for (side, normal, shares) in [(0, n, front), (1, -n, back)] {
                sides[side] = evaluate_apart(w, &casting, m, p, normal, shares);
            }
        });
    LitVertices {
        lit,
        shadowed: Some(VertexShares { casting, shares }),
    }
}

/// The sample at the centre of pixel (x, y) covered by `t`: its vertices' lit values (the side
/// it shows), weighted by the perspective-correct barycentrics there.
pub(crate) fn pixel_sample(
    w: &World,
    lit: &LitVertices,
    occluders: Option<&Occluders>,
    t: &ScreenTri,
    x: i32,
    y: i32,
) -> Sample {
    let e = t.edges_at(ScreenTri::pixel_centre(x, y));
    sample_with_bary(w, lit, occluders, t, t.source_bary(e))
}

/// [`pixel_sample`] at `offset` pixels from the centre of pixel `[x, y]` (a fragment of a
/// multisampled pixel).
pub(crate) fn sample_at(
    w: &World,
    lit: &LitVertices,
    occluders: Option<&Occluders>,
    t: &ScreenTri,
    [x, y]: [i32; 2],
    offset: [f32; 2],
) -> Sample {
    let e = t.edges_at_offset(x, y, offset);
    sample_with_bary(w, lit, occluders, t, t.source_bary_f64(e))
}

/// The interpolated sample of `t` at the barycentrics `b` in its source triangle.
#[inline(always)]
fn sample_with_bary(
    w: &World,
    lit: &LitVertices,
    occluders: Option<&Occluders>,
    t: &ScreenTri,
    b: Vec3,
) -> Sample {
    let vi = w.triangles[t.source as usize].map(|i| i as usize);
    let sign = if t.back_facing { -1.0 } else { 1.0 };
    let normal = (w.normals[vi[0]] * b.x + w.normals[vi[1]] * b.y + w.normals[vi[2]] * b.z)
        .normalize_or_zero()
        * sign;
    let side = t.back_facing as usize;
    let corners = vi.map(|v| &lit.lit[v][side]);
    let weights = b.to_array();
    let terms = Terms::weighted(corners.map(|c| &c.terms), weights);
    let unlit = lit.lit[vi[0]][0].unlit * b.x
        + lit.lit[vi[1]][0].unlit * b.y
        + lit.lit[vi[2]][0].unlit * b.z;
    let (Some(occluders), Some(shadowed)) = (occluders, &lit.shadowed) else {
        let shadow = corners[0].shadow * b.x + corners[1].shadow * b.y + corners[2].shadow * b.z;
        return Sample {
            terms,
            unlit,
            normal,
            shadow,
        };
    };
    let k = shadowed.casting.count();
    let start = vi.map(|v| (2 * v + side) * k);
    let share = |j: usize| interpolated(start.map(|s| &shadowed.shares[s + j]), weights);
    let p = w.positions[vi[0]] * b.x + w.positions[vi[1]] * b.y + w.positions[vi[2]] * b.z;
    let face = w.face_normal(t.source as usize);
    let seen = weigh_shares(
        w,
        occluders,
        &shadowed.casting,
        terms,
        share,
        [p, normal, face],
    );
    Sample {
        terms: seen.terms,
        unlit,
        normal,
        shadow: seen.shadow,
    }
}
