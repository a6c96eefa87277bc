//! Which vertices are on the simplifier's boundary, and the penalty planes that hold them
//! there: an edge in one face (a hole's rim) or in more than two (a non-manifold seam) is a
//! boundary edge; each of its ends gets the plane through the edge perpendicular to its face,
//! weighted by the edge's squared length (as Garland & Heckbert 1997 keep open boundaries).

use super::quadric::{Quadric, dvec};
use super::topology::Adjacency;
use glam::Vec3;

/// Weight of a boundary edge's penalty plane, per unit of squared edge length.
const BOUNDARY_WEIGHT: f64 = 4.0;

/// The penalty quadric of `v`'s boundary edges (those with one face; edges with more than two
/// faces count too, so non-manifold seams are kept in place), and whether there are any.
pub(super) fn boundary_penalty(
    v: u32,
    pos: &[Vec3],
    faces: &[[u32; 3]],
    adj: &Adjacency,
) -> (Quadric, bool) {
    let fs = adj.faces(v);
    if closed_fan(v, fs, faces) {
        return (Quadric::default(), false);
    }
    let mut q = Quadric::default();
    let mut on_boundary = false;
    let mut penalise = |i: usize, w: u32| {
        on_boundary = true;
        let t = faces[fs[i] as usize].map(|i| dvec(pos[i as usize]));
        let (pv, pw) = (dvec(pos[v as usize]), dvec(pos[w as usize]));
        let normal = (t[1] - t[0]).cross(t[2] - t[0]);
        let edge = pw - pv;
        let side = edge.cross(normal).normalize_or_zero();
        q += Quadric::from_plane(side, pv, BOUNDARY_WEIGHT * edge.length_squared());
    };
    if fs.len() <= PAIRWISE_FACES_MAX {
        boundary_edges_pairwise(v, fs, faces, &mut penalise);
    } else {
        boundary_edges_sorted(v, fs, faces, &mut penalise);
    }
    (q, on_boundary)
}

/// Fans of more faces than this find their boundary edges by sorting their corners; smaller
/// ones compare every face with every other (quadratic, but without allocating).
const PAIRWISE_FACES_MAX: usize = 32;

/// Calls `edge(i, w)` for each neighbour `w` of `v` whose edge `v w` is in a number of `v`'s
/// faces `fs` other than two, once, with `i` the first of `fs` (in order) that has it; in order
/// of `i`, then of `w`'s corner in that face. (The faces are not degenerate, so each has `w` at
/// most once.)
fn boundary_edges_pairwise(
    v: u32,
    fs: &[u32],
    faces: &[[u32; 3]],
    edge: &mut impl FnMut(usize, u32),
) {
    for (i, &f) in fs.iter().enumerate() {
        for w in faces[f as usize] {
            let has_w = |g: &u32| faces[*g as usize].contains(&w);
            // Each neighbour once, from its first face.
            if w == v || fs[..i].iter().any(has_w) {
                continue;
            }
            if fs[i + 1..].iter().filter(|g| has_w(g)).count() != 1 {
                edge(i, w);
            }
        }
    }
}

/// [`boundary_edges_pairwise`]'s calls, in its order, from a sort of the fan's corners.
fn boundary_edges_sorted(
    v: u32,
    fs: &[u32],
    faces: &[[u32; 3]],
    edge: &mut impl FnMut(usize, u32),
) {
    // Each corner other than `v`: (neighbour, face position, corner), sorted, so that each
    // neighbour's faces are together, its first one first.
    let mut corners: Vec<(u32, usize, usize)> = Vec::with_capacity(2 * fs.len());
    for (i, &f) in fs.iter().enumerate() {
        for (c, w) in faces[f as usize].into_iter().enumerate() {
            if w != v {
                corners.push((w, i, c));
            }
        }
    }
    corners.sort_unstable();
    let mut firsts: Vec<(usize, usize, u32)> = corners
        .chunk_by(|a, b| a.0 == b.0)
        .filter(|run| run.len() != 2)
        .map(|run| (run[0].1, run[0].2, run[0].0))
        .collect();
    firsts.sort_unstable();
    for (i, _, w) in firsts {
        edge(i, w);
    }
}

/// Whether every edge at `v` has exactly two of `v`'s faces: the vertices after `v` in its
/// faces are distinct and are the vertices before it (then each neighbour is in exactly one
/// face as the one after and one as the one before). A quick test for the common case; fans of
/// more than 16 faces are left to the general one.
pub(super) fn closed_fan(v: u32, fs: &[u32], faces: &[[u32; 3]]) -> bool {
    match fs.len() {
        0 => false,
        1..=8 => closed_fan_n::<8>(v, fs, faces),
        9..=16 => closed_fan_n::<16>(v, fs, faces),
        _ => false,
    }
}

/// [`closed_fan`] for fans of at most `N` faces: `N` × `N` comparisons, every one made, so that
/// no loop's length depends on the fan's (a loop that ends at a varying count mispredicts its
/// exit, once per vertex).
#[inline(always)]
fn closed_fan_n<const N: usize>(v: u32, fs: &[u32], faces: &[[u32; 3]]) -> bool {
    // Padded with a value that is no vertex.
    let (mut next, mut prev) = ([u32::MAX; N], [u32::MAX; N]);
    for (i, &f) in fs.iter().enumerate() {
        // The corners after `v` in the face's winding (by selects: which is `v` is a coin toss).
        let [t0, t1, t2] = faces[f as usize];
        (next[i], prev[i]) = if t0 == v {
            (t1, t2)
        } else if t1 == v {
            (t2, t0)
        } else {
            (t0, t1)
        };
    }
    // Each value of `next` once in `next` and once in `prev` (of the same length): then the
    // values are distinct and `prev` is a permutation of them. Pairwise counts, without
    // branches on the comparisons (searches that stop early mispredict their exits); the
    // padding's counts are not looked at.
    (0..N).fold(true, |ok, i| {
        let w = next[i];
        let count = |l: &[u32; N]| l.iter().map(|&x| u32::from(x == w)).sum::<u32>();
        ok & ((i >= fs.len()) | ((count(&next) == 1) & (count(&prev) == 1)))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Both ways of finding a fan's boundary edges call back the same edges in the same order:
    /// open and closed fans of 3 to 80 faces, the centre in each corner, with faces doubled
    /// (edges with three or four faces) and flipped, and a fan whose rim wraps twice.
    #[test]
    fn sorted_boundary_edges_are_the_pairwise_ones() {
        let mut cases = 0;
        for n in 3..=80u32 {
            for closed in [true, false] {
                let rim = |i: u32| 1 + i % n;
                let fan: Vec<[u32; 3]> = (0..if closed { n } else { n - 1 })
                    .map(|i| [0, rim(i), rim(i + 1)])
                    .collect();
                let mut variants = vec![fan.clone()];
                variants.push(fan.iter().map(|t| [t[1], t[2], t[0]]).collect());
                let mut doubled = fan.clone();
                doubled.extend(fan.iter().step_by(3).map(|t| [t[0], t[2], t[1]]));
                doubled.push(fan[0]);
                variants.push(doubled);
                let mut flipped = fan.clone();
                flipped[n as usize / 2 - 1] =
                    [0, fan[n as usize / 2 - 1][2], fan[n as usize / 2 - 1][1]];
                variants.push(flipped);
                // Around the rim twice: every rim edge in two faces, every spoke in four.
                variants.push((0..2 * n).map(|i| [0, rim(i), rim(i + 1)]).collect());
                for faces in variants {
                    let fs: Vec<u32> = (0..faces.len() as u32).collect();
                    let (mut pairwise, mut sorted) = (Vec::new(), Vec::new());
                    boundary_edges_pairwise(0, &fs, &faces, &mut |i, w| pairwise.push((i, w)));
                    boundary_edges_sorted(0, &fs, &faces, &mut |i, w| sorted.push((i, w)));
                    assert_eq!(sorted, pairwise, "n {n} closed {closed}");
                    cases += usize::from(!pairwise.is_empty());
                }
            }
        }
        // Most variants have boundary edges (the closed fan alone has none).
        assert!(cases > 500, "{cases}");
    }
}
