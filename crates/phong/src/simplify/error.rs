//! Surface distance between two meshes, as Metro (Cignoni, Rocchini & Scopigno 1998) measures
//! simplification error: points sampled uniformly by area on one surface, each point's exact
//! distance to the other surface, both directions.
//!
//! Distances are found through a bounding-volume hierarchy of the other mesh's triangles
//! ([`Bvh`], median splits, nearest-child-first traversal) and the closest point on a triangle
//! by its Voronoi regions (Ericson, "Real-Time Collision Detection", 2005, §5.1.5). Sampling uses
//! a SplitMix64 stream per sample, so the result depends on the seed only, not on threads.

use super::bbox_diagonal;
use crate::mesh::Mesh;
use glam::{DVec3, Vec3};
use rayon::prelude::*;

/// Two-sided sampled surface error, relative to the first mesh's bounding-box diagonal.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct SurfaceError {
    /// Mean distance from points on `a` to `b`.
    pub mean_ab: f64,
    /// Mean distance from points on `b` to `a`.
    pub mean_ba: f64,
    /// The largest distance found in either direction (area samples and vertices).
    pub hausdorff: f64,
    /// `(mean_ab + mean_ba) / 2`.
    pub mean: f64,
}

/// Samples `samples` points on each mesh and measures their distance to the other (see the
/// module docs); the one-sided maxima also include every vertex used by a face. Deterministic
/// in `seed`.
pub fn surface_error(a: &Mesh, b: &Mesh, samples: usize, seed: u64) -> SurfaceError {
    let diag = f64::from(bbox_diagonal(&a.positions)).max(f64::MIN_POSITIVE);
    let (mean_ab, max_ab) = one_sided(a, &Bvh::new(b), samples, seed);
    let (mean_ba, max_ba) = one_sided(b, &Bvh::new(a), samples, seed ^ 0x9e37_79b9_7f4a_7c15);
    SurfaceError {
        mean_ab: mean_ab / diag,
        mean_ba: mean_ba / diag,
        hausdorff: max_ab.max(max_ba) / diag,
        mean: 0.5 * (mean_ab + mean_ba) / diag,
    }
}

/// Mean distance of area samples on `from` to `to`, and the max over samples and vertices.
fn one_sided(from: &Mesh, to: &Bvh, samples: usize, seed: u64) -> (f64, f64) {
    if from.indices.is_empty() || to.tris.is_empty() {
        return (0.0, 0.0);
    }
    let sampler = AreaSampler::new(from);
    let dist: Vec<f64> = (0..samples as u64)
        .into_par_iter()
        .map(|i| to.distance(sampler.sample(seed, i)))
        .collect();
    let mut used = vec![false; from.positions.len()];
    for &i in from.indices.iter().flatten() {
        used[i as usize] = true;
    }
    let vmax = from
        .positions
        .par_iter()
        .zip(&used)
        .filter(|(_, u)| **u)
        .map(|(&p, _)| to.distance(p))
        .reduce(|| 0.0, f64::max);
    let mean = dist.iter().sum::<f64>() / samples.max(1) as f64;
    (mean, dist.iter().copied().fold(vmax, f64::max))
}

/// Picks points uniformly by area: a face by its cumulative area, then uniform barycentrics.
struct AreaSampler<'a> {
    mesh: &'a Mesh,
    cumulative: Vec<f64>,
}

impl<'a> AreaSampler<'a> {
    fn new(mesh: &'a Mesh) -> Self {
        let mut total = 0.0;
        let cumulative = mesh
            .indices
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| mesh.positions[i as usize].as_dvec3());
                total += 0.5 * (b - a).cross(c - a).length();
                total
            })
            .collect();
        AreaSampler { mesh, cumulative }
    }

    /// Sample `i` of the stream `seed`.
    fn sample(&self, seed: u64, i: u64) -> Vec3 {
        let mut state = seed ^ i.wrapping_mul(0xd1b5_4a32_d192_ed03);
        let mut next = || unit_f64(splitmix64(&mut state));
        let total = *self.cumulative.last().unwrap_or(&0.0);
        let target = next() * total;
        let f = self
            .cumulative
            .partition_point(|&c| c <= target)
            .min(self.cumulative.len() - 1);
        let [a, b, c] = self.mesh.indices[f].map(|v| self.mesh.positions[v as usize].as_dvec3());
        let (s, t) = (next().sqrt(), next());
        (a * (1.0 - s) + b * (s * (1.0 - t)) + c * (s * t)).as_vec3()
    }
}

/// SplitMix64 (Steele, Lea & Flood 2014): advances `state` and returns a well-mixed word.
fn splitmix64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The top 53 bits of `x` as a float in [0, 1).
fn unit_f64(x: u64) -> f64 {
    (x >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// A node: its box, and either two children (`count == 0`, children at `first` and `first + 1`)
/// or `count` triangles from `first`.
#[derive(Clone, Copy, Debug)]
struct Node {
    lo: Vec3,
    hi: Vec3,
    first: u32,
    count: u32,
}

/// A bounding-volume hierarchy over a mesh's triangles, for closest-point queries.
pub struct Bvh {
    nodes: Vec<Node>,
    tris: Vec<[Vec3; 3]>,
    /// The mesh's index of each triangle in `tris`.
    ids: Vec<u32>,
}

/// Triangles per leaf.
const LEAF_SIZE: usize = 4;

impl Bvh {
    /// Builds the hierarchy by splitting at the median centroid along the widest axis.
    pub fn new(mesh: &Mesh) -> Bvh {
        let tris: Vec<[Vec3; 3]> = mesh
            .indices
            .iter()
            .map(|t| t.map(|i| mesh.positions[i as usize]))
            .collect();
        let mut order: Vec<(Vec3, u32)> = tris
            .iter()
            .enumerate()
            .map(|(i, t)| ((t[0] + t[1] + t[2]) / 3.0, i as u32))
            .collect();
        let mut nodes = vec![Node {
            lo: Vec3::ZERO,
            hi: Vec3::ZERO,
            first: 0,
            count: 0,
        }];
        if !tris.is_empty() {
            build_node(&tris, &mut order, 0, 0, &mut nodes);
        }
        let ids: Vec<u32> = order.iter().map(|&(_, i)| i).collect();
        let tris = ids.iter().map(|&i| tris[i as usize]).collect();
        Bvh { nodes, tris, ids }
    }

    /// The distance from `p` to the nearest triangle (infinity for an empty mesh).
    pub fn distance(&self, p: Vec3) -> f64 {
        self.nearest(p).0
    }

    /// The distance from `p` to the nearest triangle and that triangle's index in the mesh.
    pub fn nearest(&self, p: Vec3) -> (f64, usize) {
        let pd = p.as_dvec3();
        let (mut best, mut best_tri) = (f64::INFINITY, usize::MAX);
        let mut stack = [0u32; 64];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let node = self.nodes[stack[top] as usize];
            if f64::from(box_distance_sq(p, node.lo, node.hi)) >= best {
                continue;
            }
            if node.count > 0 {
                for i in node.first as usize..(node.first + node.count) as usize {
                    let [a, b, c] = self.tris[i].map(|v| v.as_dvec3());
                    let d = closest_point_d(pd, a, b, c).distance_squared(pd);
                    if d < best {
                        (best, best_tri) = (d, self.ids[i] as usize);
                    }
                }
                continue;
            }
            let (l, r) = (node.first, node.first + 1);
            let (dl, dr) = (self.box_d2(p, l), self.box_d2(p, r));
            // Push the farther child first so the nearer one is searched first.
            let (near, far, dfar) = if dl <= dr { (l, r, dr) } else { (r, l, dl) };
            if f64::from(dfar) < best {
                stack[top] = far;
                top += 1;
            }
            stack[top] = near;
            top += 1;
        }
        (best.sqrt(), best_tri)
    }

    fn box_d2(&self, p: Vec3, i: u32) -> f32 {
        let n = &self.nodes[i as usize];
        box_distance_sq(p, n.lo, n.hi)
    }
}

/// Fills node `index` for `order[..]` (which starts at triangle `offset`), recursing.
fn build_node(
    tris: &[[Vec3; 3]],
    order: &mut [(Vec3, u32)],
    offset: usize,
    index: usize,
    nodes: &mut Vec<Node>,
) {
    let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
    let (mut clo, mut chi) = (lo, hi);
    for &(c, i) in order.iter() {
        for v in tris[i as usize] {
            lo = lo.min(v);
            hi = hi.max(v);
        }
        clo = clo.min(c);
        chi = chi.max(c);
    }
    if order.len() <= LEAF_SIZE {
        nodes[index] = Node {
            lo,
            hi,
            first: offset as u32,
            count: order.len() as u32,
        };
        return;
    }
    let ext = chi - clo;
    let axis = if ext.x >= ext.y && ext.x >= ext.z {
        0
    } else if ext.y >= ext.z {
        1
    } else {
        2
    };
    let mid = order.len() / 2;
    order.select_nth_unstable_by(mid, |a, b| {
        a.0[axis].total_cmp(&b.0[axis]).then(a.1.cmp(&b.1))
    });
    let first = nodes.len();
    nodes[index] = Node {
        lo,
        hi,
        first: first as u32,
        count: 0,
    };
    let blank = Node {
        lo,
        hi,
        first: 0,
        count: 0,
    };
    nodes.extend([blank, blank]);
    let (left, right) = order.split_at_mut(mid);
    build_node(tris, left, offset, first, nodes);
    build_node(tris, right, offset + mid, first + 1, nodes);
}

/// Squared distance from `p` to the box `[lo, hi]` (0 inside).
fn box_distance_sq(p: Vec3, lo: Vec3, hi: Vec3) -> f32 {
    let d = (lo - p).max(p - hi).max(Vec3::ZERO);
    d.length_squared()
}

/// The point of triangle `t` closest to `p` (Ericson §5.1.5), computed in `f64`.
pub fn closest_point(p: Vec3, t: &[Vec3; 3]) -> Vec3 {
    let [a, b, c] = t.map(|v| v.as_dvec3());
    closest_point_d(p.as_dvec3(), a, b, c).as_vec3()
}

/// [`closest_point`] in `f64`: classify `p` against the vertex, edge and face regions.
fn closest_point_d(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> DVec3 {
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(ap), ac.dot(ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(bp), ac.dot(bp));
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(cp), ac.dot(cp));
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0 {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let denom = va + vb + vc;
    if denom.is_nan() || denom <= 0.0 {
        // Degenerate triangle: the nearest of its vertices.
        return [a, b, c]
            .into_iter()
            .min_by(|x, y| x.distance_squared(p).total_cmp(&y.distance_squared(p)))
            .unwrap_or(a);
    }
    a + ab * (vb / denom) + ac * (vc / denom)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The square [0, 1]² at height `z`, as two triangles.
    fn square(z: f32, tilt: f32) -> Mesh {
        let p = |x: f32, y: f32| Vec3::new(x, y, z + tilt * x);
        Mesh {
            positions: vec![p(0.0, 0.0), p(1.0, 0.0), p(1.0, 1.0), p(0.0, 1.0)],
            normals: Vec::new(),
            indices: vec![[0, 1, 2], [0, 2, 3]],
            ..Default::default()
        }
    }

    #[test]
    fn parallel_squares_are_their_distance_apart() {
        let d = 0.25f32;
        let e = surface_error(&square(0.0, 0.0), &square(d, 0.0), 2000, 7);
        let expected = f64::from(d) / 2f64.sqrt();
        for v in [e.mean_ab, e.mean_ba, e.mean, e.hausdorff] {
            assert!((v - expected).abs() < 1e-6, "{e:?}");
        }
    }

    #[test]
    fn tilted_square_has_the_analytic_mean_and_max() {
        // z = s·x over [0,1]²: a point (x, y) of the flat square is s·x/√(1+s²) from the
        // tilted plane (its foot stays inside), so mean_ab = s/(2√(1+s²)); a point of the
        // tilted square is s·x above the flat one, so mean_ba = s/2 and the maximum is s.
        // Everything is relative to the flat square's diagonal, √2.
        let s = 0.1f64;
        let e = surface_error(&square(0.0, 0.0), &square(0.0, s as f32), 20000, 3);
        let r2 = 2f64.sqrt();
        let ab = s / (2.0 * (1.0 + s * s).sqrt()) / r2;
        assert!((e.mean_ab - ab).abs() < 0.01 * ab, "{e:?}");
        assert!((e.mean_ba - s / 2.0 / r2).abs() < 0.01 * s / r2, "{e:?}");
        assert!((e.hausdorff - s / r2).abs() < 1e-6, "{e:?}");
    }

    #[test]
    fn bvh_distance_matches_brute_force() {
        let m = crate::mesh::shapes::torus(24);
        let bvh = Bvh::new(&m);
        let mut state = 1u64;
        for _ in 0..200 {
            let mut r = || (unit_f64(splitmix64(&mut state)) * 3.0 - 1.5) as f32;
            let p = Vec3::new(r(), r(), r());
            let brute = m
                .indices
                .iter()
                .map(|t| {
                    let t = t.map(|i| m.positions[i as usize]);
                    f64::from(closest_point(p, &t).distance(p))
                })
                .fold(f64::INFINITY, f64::min);
            assert!((bvh.distance(p) - brute).abs() < 1e-6, "{p}");
        }
    }

    #[test]
    fn closest_point_regions() {
        let t = [Vec3::ZERO, Vec3::X, Vec3::Y];
        assert_eq!(
            closest_point(Vec3::new(0.2, 0.2, 1.0), &t),
            Vec3::new(0.2, 0.2, 0.0)
        );
        assert_eq!(closest_point(Vec3::new(-1.0, -1.0, 0.0), &t), Vec3::ZERO);
        assert_eq!(
            closest_point(Vec3::new(0.5, -2.0, 0.0), &t),
            Vec3::new(0.5, 0.0, 0.0)
        );
        let e = closest_point(Vec3::new(1.0, 1.0, 0.0), &t);
        assert!((e - Vec3::new(0.5, 0.5, 0.0)).length() < 1e-6);
    }
}
