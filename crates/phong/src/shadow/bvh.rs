//! A bounding volume hierarchy over a world's triangles for shadow rays: binned SAH build
//! (Wald 2007), any-hit traversal with the watertight test of [`super::watertight`].
//!
//! Whether a segment is blocked depends only on the triangles: every box holds its triangles'
//! vertices exactly (min/max of the corners), and the slab test widens each ray interval by the
//! rounding bound of its arithmetic, so no box that a ray meets is culled. The tree's shape (and
//! so the thread count of the build) changes the work, never the answer.

use super::watertight::ShearedRay;
use glam::Vec3;

/// Leaves hold at most this many triangles.
const LEAF_SIZE: usize = 4;
/// Candidate split planes per axis.
const BINS: usize = 12;
/// Below this many triangles a subtree is built on the calling thread.
const PARALLEL_MIN: usize = 16 * 1024;

/// An axis-aligned box.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Bounds {
    lo: Vec3,
    hi: Vec3,
}

impl Bounds {
    const EMPTY: Bounds = Bounds {
        lo: Vec3::INFINITY,
        hi: Vec3::NEG_INFINITY,
    };

    fn grow(&mut self, p: Vec3) {
        self.lo = self.lo.min(p);
        self.hi = self.hi.max(p);
    }

    fn join(&self, o: &Bounds) -> Bounds {
        Bounds {
            lo: self.lo.min(o.lo),
            hi: self.hi.max(o.hi),
        }
    }

    /// Half the surface area (the SAH's cost is relative).
    fn half_area(&self) -> f32 {
        let d = (self.hi - self.lo).max(Vec3::ZERO);
        d.x * d.y + d.y * d.z + d.z * d.x
    }
}

/// One node: a leaf when `count > 0` (triangles `first..first + count` of [`Bvh::tris`]),
/// else an interior node whose children are the next node and node `first`.
#[derive(Clone, Copy, Debug)]
struct Node {
    bounds: Bounds,
    first: u32,
    count: u32,
}

/// The hierarchy, flattened depth-first, and the triangles in leaf order.
#[derive(Clone, Debug, Default)]
pub(crate) struct Bvh {
    nodes: Vec<Node>,
    tris: Vec<[Vec3; 3]>,
}

/// The build's view of one triangle.
#[derive(Clone, Copy)]
struct Item {
    bounds: Bounds,
    centroid: Vec3,
    index: u32,
}

impl Bvh {
    /// The hierarchy over `triangles` (indices into `positions`).
    pub fn build(positions: &[Vec3], triangles: &[[u32; 3]]) -> Bvh {
        let mut items: Vec<Item> = triangles
            .iter()
            .enumerate()
            .map(|(k, t)| {
                let mut bounds = Bounds::EMPTY;
                for &i in t {
                    bounds.grow(positions[i as usize]);
                }
                Item {
                    bounds,
                    centroid: (bounds.lo + bounds.hi) * 0.5,
                    index: k as u32,
                }
            })
            .collect();
        if items.is_empty() {
            return Bvh::default();
        }
        let nodes = build_node(&mut items, 0);
        let tris = items
            .iter()
            .map(|it| triangles[it.index as usize].map(|i| positions[i as usize]))
            .collect();
        Bvh { nodes, tris }
    }

    /// Whether any triangle meets the ray from `origin` along `direction` at a parameter t
    /// with `0 < t < t_max` (`t_max` may be infinite).
    pub fn occluded(&self, origin: Vec3, direction: Vec3, t_max: f32) -> bool {
        if self.nodes.is_empty() {
            return false;
        }
        let ray = ShearedRay::new(origin, direction);
        let inv = direction.recip();
        // Each slab's t is (bound − origin)·inv, two roundings of relative error ≤ ε/2 each;
        // widening the far end by 1 + 2γ₃ covers both ends' errors (Ize 2013).
        let widen = 1.0 + 2.0 * gamma(3);
        let mut stack = [0u32; 64];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let node = &self.nodes[stack[top] as usize];
            if !slab_hit(&node.bounds, origin, inv, t_max, widen) {
                continue;
            }
            if node.count > 0 {
                let (a, b) = (node.first as usize, (node.first + node.count) as usize);
                if self.tris[a..b].iter().any(|&t| ray.hits(t, t_max)) {
                    return true;
                }
                continue;
            }
            let here = stack[top] + 1;
            // A degenerate split chain can be deeper than the stack: fall back to leaves by
            // scanning (never reached by the SAH build on real meshes, but never wrong).
            if top + 2 > stack.len() {
                return self.tris.iter().any(|&t| ray.hits(t, t_max));
            }
            stack[top] = node.first;
            stack[top + 1] = here;
            top += 2;
        }
        false
    }
}

/// `n·ε / (1 − n·ε)` for f32's unit roundoff ε = 2⁻²⁴.
fn gamma(n: u32) -> f32 {
    let e = f32::EPSILON * 0.5;
    (n as f32 * e) / (1.0 - n as f32 * e)
}

/// Whether the ray meets `b` within `[0, t_max]` (conservatively).
#[inline(always)]
fn slab_hit(b: &Bounds, origin: Vec3, inv: Vec3, t_max: f32, widen: f32) -> bool {
    let t0 = (b.lo - origin) * inv;
    let t1 = (b.hi - origin) * inv;
    // `min`/`max` drop the NaN of 0·∞ (a ray parallel to a slab, on its plane).
    let near = t0.min(t1);
    let far = t0.max(t1);
    let enter = near.x.max(near.y).max(near.z).max(0.0);
    let leave = far.x.min(far.y).min(far.z).min(t_max) * widen;
    enter <= leave
}

/// Builds the subtree over `items` (placed at `first_item` of the final triangle order);
/// returns its nodes with child links relative to its own first node.
fn build_node(items: &mut [Item], first_item: usize) -> Vec<Node> {
    let bounds = items.iter().fold(Bounds::EMPTY, |b, it| b.join(&it.bounds));
    let leaf = |items: &[Item]| {
        vec![Node {
            bounds,
            first: first_item as u32,
            count: items.len() as u32,
        }]
    };
    if items.len() <= LEAF_SIZE {
        return leaf(items);
    }
    let Some(mid) = sah_split(items, &bounds) else {
        return leaf(items);
    };
    let (left, right) = items.split_at_mut(mid);
    let (mut l, r) = if left.len() + right.len() >= PARALLEL_MIN {
        rayon::join(
            || build_node(left, first_item),
            || build_node(right, first_item + mid),
        )
    } else {
        (
            build_node(left, first_item),
            build_node(right, first_item + mid),
        )
    };
    let mut nodes = Vec::with_capacity(1 + l.len() + r.len());
    let right_at = 1 + l.len() as u32;
    nodes.push(Node {
        bounds,
        first: right_at,
        count: 0,
    });
    for n in &mut l {
        if n.count == 0 {
            n.first += 1;
        }
    }
    nodes.append(&mut l);
    nodes.extend(r.into_iter().map(|mut n| {
        if n.count == 0 {
            n.first += right_at;
        }
        n
    }));
    nodes
}

/// Partitions `items` at the cheapest binned SAH plane and returns the split position, or
/// `None` when a leaf of at most 4 × [`LEAF_SIZE`] is cheaper.
fn sah_split(items: &mut [Item], bounds: &Bounds) -> Option<usize> {
    let mut cb = Bounds::EMPTY;
    for it in items.iter() {
        cb.grow(it.centroid);
    }
    let extent = cb.hi - cb.lo;
    // (cost, axis, first bin of the right side)
    let mut best: Option<(f32, usize, usize)> = None;
    for axis in 0..3 {
        if extent[axis] <= 0.0 {
            continue;
        }
        let scale = BINS as f32 / extent[axis];
        let bin_of = |c: Vec3| (((c[axis] - cb.lo[axis]) * scale) as usize).min(BINS - 1);
        let mut counts = [0usize; BINS];
        let mut boxes = [Bounds::EMPTY; BINS];
        for it in items.iter() {
            let b = bin_of(it.centroid);
            counts[b] += 1;
            boxes[b] = boxes[b].join(&it.bounds);
        }
        // Sweep from the right for the right sides' areas and counts.
        let mut right_area = [0.0f32; BINS];
        let mut right_count = [0usize; BINS];
        let (mut acc, mut n) = (Bounds::EMPTY, 0);
        for b in (1..BINS).rev() {
            acc = acc.join(&boxes[b]);
            n += counts[b];
            right_area[b] = acc.half_area();
            right_count[b] = n;
        }
        let (mut acc, mut n) = (Bounds::EMPTY, 0);
        for b in 0..BINS - 1 {
            acc = acc.join(&boxes[b]);
            n += counts[b];
            if n == 0 || right_count[b + 1] == 0 {
                continue;
            }
            let cost = acc.half_area() * n as f32 + right_area[b + 1] * right_count[b + 1] as f32;
            if best.is_none_or(|(c, _, _)| cost < c) {
                best = Some((cost, axis, b + 1));
            }
        }
    }
    let Some((cost, axis, split_bin)) = best else {
        // Every centroid in one point: halves, so the recursion ends.
        return (items.len() > 4 * LEAF_SIZE).then_some(items.len() / 2);
    };
    let leaf_cost = bounds.half_area() * items.len() as f32;
    if cost >= leaf_cost && items.len() <= 4 * LEAF_SIZE {
        return None;
    }
    let scale = BINS as f32 / extent[axis];
    let bin_of = |c: Vec3| (((c[axis] - cb.lo[axis]) * scale) as usize).min(BINS - 1);
    let mut mid = 0;
    for k in 0..items.len() {
        if bin_of(items[k].centroid) < split_bin {
            items.swap(k, mid);
            mid += 1;
        }
    }
    // The sweep counted both sides non-empty with this same bin_of.
    Some(mid)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::shapes;
    use crate::mesh::test_support::lcg;

    /// The hierarchy answers exactly what testing every triangle answers, on a triangle soup
    /// and on a closed mesh, for segments and for rays.
    #[test]
    fn occlusion_equals_the_brute_force_answer() {
        let mut seed = 3u64;
        let mut r = || lcg(&mut seed) * 2.0 - 1.0;
        let mut positions = Vec::new();
        let mut triangles = Vec::new();
        for _ in 0..3000 {
            let c = Vec3::new(r(), r(), r()) * 4.0;
            let base = positions.len() as u32;
            for _ in 0..3 {
                positions.push(c + Vec3::new(r(), r(), r()) * 0.3);
            }
            triangles.push([base, base + 1, base + 2]);
        }
        let sphere = shapes::sphere(48);
        let base = positions.len() as u32;
        positions.extend(
            sphere
                .positions
                .iter()
                .map(|&p| p * 1.5 + Vec3::new(0.5, 0.2, -0.3)),
        );
        triangles.extend(sphere.indices.iter().map(|t| t.map(|i| i + base)));
        let bvh = Bvh::build(&positions, &triangles);
        let (mut blocked, mut total) = (0, 0);
        for _ in 0..4000 {
            let o = Vec3::new(r(), r(), r()) * 6.0;
            let d = Vec3::new(r(), r(), r());
            for t_max in [0.5, 3.0, f32::INFINITY] {
                let ray = ShearedRay::new(o, d);
                let want = triangles
                    .iter()
                    .any(|t| ray.hits(t.map(|i| positions[i as usize]), t_max));
                assert_eq!(bvh.occluded(o, d, t_max), want, "ray {o} {d} to {t_max}");
                blocked += want as u32;
                total += 1;
            }
        }
        assert!(
            blocked > total / 10 && blocked < total * 9 / 10,
            "{blocked} of {total}"
        );
    }

    /// From inside a closed sphere every ray to the outside is blocked, including those aimed
    /// at its vertices and edges.
    #[test]
    fn a_closed_mesh_has_no_leak() {
        let sphere = shapes::sphere(64);
        let bvh = Bvh::build(&sphere.positions, &sphere.indices);
        let o = Vec3::new(0.01, -0.02, 0.015);
        let mut targets: Vec<Vec3> = sphere.positions.clone();
        for t in &sphere.indices {
            let [a, b] = [t[0], t[1]].map(|i| sphere.positions[i as usize]);
            targets.push((a + b) * 0.5);
        }
        let leaks = targets
            .iter()
            .filter(|&&p| !bvh.occluded(o, (p - o) * 3.0, 1.0))
            .count();
        assert_eq!(
            leaks,
            0,
            "{leaks} of {} rays left the closed sphere",
            targets.len()
        );
    }
}
