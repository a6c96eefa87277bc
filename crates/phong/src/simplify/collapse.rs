//! The edge-collapse loop of Garland & Heckbert (1997): every edge gets the cost of collapsing
//! it to the point that minimises the sum of its end points' quadrics; the cheapest edge that
//! keeps the surface manifold and unflipped is collapsed; the edges around the survivor are
//! re-costed.
//!
//! This module holds the mesh being edited and the per-collapse tests; the plans are made in
//! [`super::plan`] and their order in [`super::passes`]. Data structures, chosen for speed on million-triangle meshes:
//! - the faces and the CSR vertex → face [`Adjacency`] are read-only within a pass and
//!   rebuilt between passes ([`State::compact`], streaming). A vertex takes part in at most
//!   one collapse per pass, so a collapse only records `remove → keep` in a remap and moves
//!   `keep`: the faces around a vertex that no collapse of the pass has touched are its
//!   adjacency list, with corners read through the remap, minus those that became degenerate;
//! - so collapses in disjoint vertex ranges touch disjoint data, and a pass's collapses run
//!   in [`Block`]s of vertices in parallel; a collapse whose neighbourhood leaves its block is
//!   deferred (to blocks cut elsewhere, then to one block over the whole mesh; see
//!   [`super::passes`]). The blocks depend on the data only, so the result does not depend on
//!   the thread count;
//! - a per-vertex mark array with a running stamp for the link condition (no hashing).

use super::plan::{Ends, LANES, Plan, plan_edge, plan_priorities, roles};
use super::quadric::Quadric;
use super::topology::Adjacency;
use glam::Vec3;
use std::ops::Range;

/// Collapses that would leave a triangle of quality (`4√3·area / Σ edge²`, 1 for equilateral)
/// below this, and below the worst quality they replace, are postponed with a higher priority.
const QUALITY_THRESHOLD: f32 = 0.3;

/// The square of `4√3·area / (sum of squared edge lengths)` (1 for an equilateral triangle, 0
/// for a sliver) of a triangle with normal `n` (twice the area long) and edges `e0`, `e1`, `e2`.
fn quality2(n: Vec3, e0: Vec3, e1: Vec3, e2: Vec3) -> f32 {
    let sum = e0.length_squared() + e1.length_squared() + e2.length_squared();
    if sum > 0.0 {
        12.0 * n.length_squared() / (sum * sum)
    } else {
        0.0
    }
}

/// The direction of `n` in three bytes, scaled so that the largest component is ±127 (zero for
/// a zero or non-finite vector). Its angle to `n` is under 0.5°, so the sign of a dot product
/// with it differs from that with `n` only for directions within 0.5° of perpendicular.
pub(crate) fn pack_direction(n: Vec3) -> [i8; 3] {
    let m = n.abs().max_element();
    if !(m > 0.0 && m.is_finite()) {
        return [0; 3];
    }
    // Rounded half away from zero by hand: `f32::round` is a library call without SSE4.1.
    (n * (127.0 / m))
        .to_array()
        .map(|c| (c + 0.5f32.copysign(c)) as i8)
}

/// Asks for `quad[i]` to be brought into the caches (nothing when `i` is past the end).
#[inline(always)]
fn prefetch_quadric(quad: &[Quadric], i: usize) {
    crate::simd::prefetch(quad, i);
    // A quadric is 88 bytes: its end may be on the next line.
    if i < quad.len() {
        crate::simd::prefetch(quad, i + 1);
    }
}

/// The mesh being simplified.
pub(crate) struct State {
    pub pos: Vec<Vec3>,
    pub quad: Vec<Quadric>,
    pub boundary: Vec<bool>,
    /// The faces at the start of the pass (all live then), in input order.
    pub faces: Vec<[u32; 3]>,
    /// Each face's normal in the input, which it must never turn away from, packed by
    /// [`pack_direction`] (3 bytes instead of 12: this array is read for every face a check
    /// visits, and was one of its main cache misses).
    pub face_normal0: Vec<[i8; 3]>,
    /// Each face's index in the input mesh (by default, its index here).
    pub face_source: Vec<u32>,
    /// Each input vertex's vertex here (by default, none: set by the caller).
    pub vertex_of: Vec<u32>,
    pub vertex_alive: Vec<bool>,
    /// The live vertices (increasing) as of the last [`State::compact`] with the adjacency.
    live: Vec<u32>,
    /// `remove → keep` for this pass's collapses (identity elsewhere; see the module docs).
    remap: Vec<u32>,
    pub adj: Adjacency,
    pub lock_boundary: bool,
    pub live_faces: usize,
    pub live_vertices: usize,
    mark: Vec<u32>,
    stamp: u32,
}

/// What a [`Block`] did, for [`State::absorb`].
pub(crate) struct BlockSummary {
    removed_faces: usize,
    removed_vertices: usize,
    stamp: u32,
}

/// The verdict on one collapse (see [`Block::check`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Verdict {
    /// Allowed, with this factor on its priority for the shape of what it leaves.
    Allow(f64),
    /// Not allowed now.
    Reject,
    /// Its neighbourhood leaves the block: decide it in a later block (see
    /// [`super::passes`]).
    Defer,
}

impl State {
    /// Wraps prepared arrays (see `super::prepare`).
    pub fn new(
        pos: Vec<Vec3>,
        quad: Vec<Quadric>,
        boundary: Vec<bool>,
        faces: Vec<[u32; 3]>,
        face_normal0: Vec<[i8; 3]>,
        adj: Adjacency,
        lock_boundary: bool,
    ) -> State {
        let n = pos.len();
        let vertex_alive: Vec<bool> = (0..n as u32).map(|v| !adj.faces(v).is_empty()).collect();
        let live: Vec<u32> = (0..n as u32)
            .filter(|&v| vertex_alive[v as usize])
            .collect();
        State {
            live_vertices: live.len(),
            live,
            vertex_alive,
            live_faces: faces.len(),
            face_normal0,
            face_source: (0..faces.len() as u32).collect(),
            vertex_of: Vec::new(),
            remap: (0..n as u32).collect(),
            mark: vec![0; n],
            stamp: 0,
            pos,
            quad,
            boundary,
            faces,
            adj,
            lock_boundary,
        }
    }

    /// The priorities of the cheapest ways to collapse [`LANES`] edges (`None` where the
    /// boundary lock forbids it; see [`plan_priorities`]).
    #[inline(always)]
    pub fn plan_priorities(&self, edges: [[u32; 2]; LANES]) -> [Option<f64>; LANES] {
        plan_priorities(&self.ends(), edges)
    }

    /// Asks for the quadrics of `a` and `b` to be brought into the caches.
    #[inline(always)]
    pub fn prefetch_quadrics(&self, a: u32, b: u32) {
        for v in [a, b] {
            prefetch_quadric(&self.quad, v as usize);
        }
    }

    /// What [`plan_edge`] reads, for all vertices.
    #[inline(always)]
    fn ends(&self) -> Ends<'_> {
        Ends {
            offset: 0,
            quad: &self.quad,
            pos: &self.pos,
            boundary: &self.boundary,
            lock_boundary: self.lock_boundary,
        }
    }

    /// Applies this pass's collapses to the faces (dropping those they made degenerate, keeping
    /// the order of the rest) and, with `adjacency`, rebuilds the adjacency.
    pub fn compact(&mut self, adjacency: bool) {
        // Every face is written and the degenerate ones overwritten by the next (a third of
        // the faces are degenerate after a pass, and a branch on it mispredicts).
        let mut w = 0;
        for i in 0..self.faces.len() {
            let t = self.faces[i].map(|v| self.remap[v as usize]);
            self.faces[w] = t;
            self.face_normal0[w] = self.face_normal0[i];
            self.face_source[w] = self.face_source[i];
            w += usize::from((t[0] != t[1]) & (t[1] != t[2]) & (t[2] != t[0]));
        }
        self.faces.truncate(w);
        self.face_normal0.truncate(w);
        self.face_source.truncate(w);
        debug_assert_eq!(w, self.live_faces);
        if adjacency {
            // Compacted without branching on which stay (a third die in a pass, by chance).
            let mut w = 0;
            for i in 0..self.live.len() {
                let v = self.live[i];
                self.live[w] = v;
                w += usize::from(self.vertex_alive[v as usize]);
            }
            self.live.truncate(w);
            self.adj.rebuild(self.live.iter().copied(), &self.faces);
        }
    }

    /// The vertices cut at `cuts` (increasing, inside `0..n`) into blocks that can run at the
    /// same time; one block over everything when `cuts` is empty. `track_vertices`: the block
    /// refuses collapses that would leave fewer than five vertices (only sensible for one block).
    pub fn blocks(&mut self, cuts: &[u32], track_vertices: bool) -> Vec<Block<'_>> {
        if self.stamp > u32::MAX / 2 {
            self.mark.fill(0);
            self.stamp = 0;
        }
        let n = self.pos.len() as u32;
        let mut out = Vec::with_capacity(cuts.len() + 1);
        let (mut pos, mut quad, mut boundary) = (
            &mut self.pos[..],
            &mut self.quad[..],
            &mut self.boundary[..],
        );
        let (mut alive, mut remap, mut mark) = (
            &mut self.vertex_alive[..],
            &mut self.remap[..],
            &mut self.mark[..],
        );
        let mut lo = 0;
        for hi in cuts.iter().copied().chain([n]) {
            let len = (hi - lo) as usize;
            let (p, p_rest) = pos.split_at_mut(len);
            let (q, q_rest) = quad.split_at_mut(len);
            let (b, b_rest) = boundary.split_at_mut(len);
            let (a, a_rest) = alive.split_at_mut(len);
            let (r, r_rest) = remap.split_at_mut(len);
            let (m, m_rest) = mark.split_at_mut(len);
            (pos, quad, boundary, alive, remap, mark) =
                (p_rest, q_rest, b_rest, a_rest, r_rest, m_rest);
            out.push(Block {
                range: lo..hi,
                pos: p,
                quad: q,
                boundary: b,
                alive: a,
                remap: r,
                mark: m,
                faces: &self.faces,
                normal0: &self.face_normal0,
                adj: &self.adj,
                lock_boundary: self.lock_boundary,
                stamp: self.stamp,
                live_vertices: track_vertices.then_some(self.live_vertices),
                removed_faces: 0,
                removed_vertices: 0,
                ring: Vec::new(),
                split: 0,
            });
            lo = hi;
        }
        out
    }

    /// Takes in what the blocks of [`State::blocks`] did.
    pub fn absorb(&mut self, summaries: &[BlockSummary]) {
        for s in summaries {
            self.live_faces -= s.removed_faces;
            self.live_vertices -= s.removed_vertices;
            self.stamp = self.stamp.max(s.stamp);
        }
    }
}

/// The vertices `range` of a [`State`] (their positions, quadrics, flags, remap and marks, for
/// writing) with the pass's faces and adjacency (for reading): collapses whose neighbourhoods
/// stay inside it (see [`Block::check`]).
pub(crate) struct Block<'a> {
    range: Range<u32>,
    pos: &'a mut [Vec3],
    quad: &'a mut [Quadric],
    boundary: &'a mut [bool],
    alive: &'a mut [bool],
    remap: &'a mut [u32],
    mark: &'a mut [u32],
    faces: &'a [[u32; 3]],
    normal0: &'a [[i8; 3]],
    adj: &'a Adjacency,
    lock_boundary: bool,
    stamp: u32,
    live_vertices: Option<usize>,
    removed_faces: usize,
    removed_vertices: usize,
    /// The current faces around the two ends of the edge being checked, `keep`'s first:
    /// `(face, [a, b])` where the face is `(end, a, b)` in its winding, corners relative to the
    /// block.
    ring: Vec<(u32, [u32; 2])>,
    /// Where the removed end's faces start in `ring`.
    split: usize,
}

impl Block<'_> {
    /// Whether `v` is one of this block's vertices.
    pub fn owns(&self, v: u32) -> bool {
        self.range.contains(&v)
    }

    /// Asks for what deciding a collapse of `(a, b)` reads first (the ends' spans in the
    /// adjacency, quadrics and positions) to be brought into the caches: see
    /// [`super::passes`]'s pipeline of prefetches.
    #[inline(always)]
    pub fn prefetch_ends(&self, a: u32, b: u32) {
        for v in [a, b] {
            self.adj.prefetch_span(v);
            // Past the end (nothing asked) when the block does not own `v`.
            let local = v.wrapping_sub(self.range.start) as usize;
            prefetch_quadric(self.quad, local);
            crate::simd::prefetch(self.pos, local);
        }
    }

    /// Asks for the lists of the ends' faces to be brought into the caches (reads the spans,
    /// which [`Block::prefetch_ends`] asked for before).
    #[inline(always)]
    pub fn prefetch_lists(&self, a: u32, b: u32) {
        for v in [a, b] {
            let faces = self.adj.faces(v);
            crate::simd::prefetch(faces, 0);
            crate::simd::prefetch(faces, faces.len().wrapping_sub(1));
        }
    }

    /// Asks for the ends' faces to be brought into the caches (reads the lists, which
    /// [`Block::prefetch_lists`] asked for before).
    #[inline(always)]
    pub fn prefetch_faces(&self, a: u32, b: u32) {
        for v in [a, b] {
            for &f in self.adj.faces(v) {
                crate::simd::prefetch(self.faces, f as usize);
                crate::simd::prefetch(self.normal0, f as usize);
            }
        }
    }

    /// `v` relative to the block (`v` must be [owned](Block::owns)).
    fn local(&self, v: u32) -> usize {
        (v - self.range.start) as usize
    }

    /// The cheapest way to collapse edge `(a, b)` (both owned), or `None` when the boundary
    /// lock forbids it.
    pub fn plan(&self, a: u32, b: u32) -> Option<Plan> {
        plan_edge(&self.ends(), a, b)
    }

    /// What [`plan_edge`] reads, for this block's vertices.
    #[inline(always)]
    fn ends(&self) -> Ends<'_> {
        Ends {
            offset: self.range.start,
            quad: self.quad,
            pos: self.pos,
            boundary: self.boundary,
            lock_boundary: self.lock_boundary,
        }
    }

    /// Gathers the current faces around the ends of edge `(a, b)` (both owned and untouched in
    /// this pass) for [`Block::check`], the kept end's first (see [`roles`]): false when a
    /// corner is not the block's (the collapse must be decided in another block), or when the
    /// boundary lock forbids the collapse. Done before the plan is computed, so that a deferred
    /// collapse does not compute it (a tenth of a round's picks are deferred on bunny).
    pub fn gather_ends(&mut self, a: u32, b: u32) -> Option<bool> {
        let (keep, remove) = roles(&self.ends(), a, b)?;
        self.ring.clear();
        if !self.gather(keep) {
            return Some(false);
        }
        self.split = self.ring.len();
        Some(self.gather(remove))
    }

    /// Collects the current faces around `v` (untouched in this pass) into `ring`, turned so
    /// that `v` comes first (corners relative to the block); false when a corner is not the
    /// block's.
    fn gather(&mut self, v: u32) -> bool {
        let (lo, n) = (self.range.start, self.remap.len() as u32);
        for &f in self.adj.faces(v) {
            let [x0, x1, x2] = self.faces[f as usize];
            // `v` is untouched, so it is exactly one corner (itself in the remap), and no other
            // corner maps to it: the face is degenerate exactly when the other two have become
            // one. Those two, in winding order after `v` (chosen without branches: which corner
            // is `v` is a coin toss).
            let (a, b) = if x0 == v {
                (x1, x2)
            } else if x1 == v {
                (x2, x0)
            } else {
                (x0, x1)
            };
            let (la, lb) = (a.wrapping_sub(lo), b.wrapping_sub(lo));
            if la.max(lb) >= n {
                return false;
            }
            let (ya, yb) = (
                self.remap[la as usize].wrapping_sub(lo),
                self.remap[lb as usize].wrapping_sub(lo),
            );
            if ya.max(yb) >= n {
                return false;
            }
            if ya != yb {
                self.ring.push((f, [ya, yb]));
            }
        }
        true
    }

    /// Whether `plan` (its ends' faces gathered by [`Block::gather_ends`]) keeps the mesh
    /// manifold (the link condition: the ends' common neighbours are exactly the apexes of the
    /// faces on the edge; no interior edge joins two boundary vertices) and no surviving face
    /// flips or degenerates; if so, how much to raise its priority for the shape of the
    /// triangles it leaves: 1 when none falls below [`QUALITY_THRESHOLD`] or below the worst
    /// one it replaces. Also returns the number of faces on the edge.
    pub fn check(&mut self, plan: &Plan) -> (Verdict, usize) {
        if self
            .live_vertices
            .is_some_and(|n| n - self.removed_vertices <= 4)
        {
            return (Verdict::Reject, 0);
        }
        let split = self.split;
        let (k, r) = (self.local(plan.keep) as u32, self.local(plan.remove) as u32);
        self.stamp = self.stamp.wrapping_add(2);
        let s = self.stamp;
        for &(_, t) in &self.ring[..split] {
            for v in t {
                self.mark[v as usize] = s;
            }
        }
        // Counted without branches: which faces hold `k`, and which corners are marked, are
        // coin tosses, and a mispredicted branch costs more than the arithmetic.
        let (mut shared, mut common) = (0, 0);
        for &(_, t) in &self.ring[split..] {
            shared += usize::from(t[0] == k) + usize::from(t[1] == k);
            for v in t {
                let m = &mut self.mark[v as usize];
                let hit = (v != k) & (*m == s);
                // Marked `s + 1` once counted (the stamp moves on by 2 a check).
                *m += u32::from(hit);
                common += usize::from(hit);
            }
        }
        if shared == 0 || common != shared {
            return (Verdict::Reject, shared);
        }
        if shared == 2 && self.boundary[k as usize] && self.boundary[r as usize] {
            return (Verdict::Reject, shared);
        }
        // Squared qualities (no square roots); the faces' quality before the collapse is only
        // needed when one after it is poor.
        let (flip_k, after_k) = self.flips_and_quality(&self.ring[..split], k, r, plan.pos);
        let (flip_r, after_r) = self.flips_and_quality(&self.ring[split..], r, k, plan.pos);
        if flip_k | flip_r {
            return (Verdict::Reject, shared);
        }
        let after2 = after_k.min(after_r);
        if after2 >= QUALITY_THRESHOLD * QUALITY_THRESHOLD {
            return (Verdict::Allow(1.0), shared);
        }
        let mut before2 = f32::INFINITY;
        for (i, &(_, [a, b])) in self.ring.iter().enumerate() {
            let v = if i < split { k } else { r };
            let (pv, pa, pb) = (
                self.pos[v as usize],
                self.pos[a as usize],
                self.pos[b as usize],
            );
            let (e0, e2) = (pa - pv, pb - pv);
            before2 = before2.min(quality2(e0.cross(e2), e0, pb - pa, e2));
        }
        if after2 >= before2 {
            return (Verdict::Allow(1.0), shared);
        }
        let after = after2.sqrt();
        let ratio = f64::from(QUALITY_THRESHOLD / after.max(1e-3));
        (Verdict::Allow(ratio * ratio), shared)
    }

    /// For the faces `ring` around `v` (see [`Block::gather`]) when `v` moves to `p`: whether one
    /// that survives the collapse of the edge `v other` flips (its normal turns by 90° or more
    /// from now or from the input, so that a face cannot turn over in several small steps
    /// either) or degenerates, and the least squared quality of those that survive. The faces
    /// on the edge are skipped by a branch (they are few and easy to predict).
    #[inline(always)]
    fn flips_and_quality(
        &self,
        ring: &[(u32, [u32; 2])],
        v: u32,
        other: u32,
        p: Vec3,
    ) -> (bool, f32) {
        let pv = self.pos[v as usize];
        let (mut flip, mut after2) = (false, f32::INFINITY);
        for &(f, [a, b]) in ring {
            if a == other || b == other {
                continue;
            }
            let (pa, pb) = (self.pos[a as usize], self.pos[b as usize]);
            let n0 = (pa - pv).cross(pb - pv);
            let (m0, m2) = (pa - p, pb - p);
            let n1 = m0.cross(m2);
            let input = Vec3::from_array(self.normal0[f as usize].map(f32::from));
            flip |= (n0.dot(n1) <= 0.0) | (n1.dot(input) <= 0.0);
            after2 = after2.min(quality2(n1, m0, pb - pa, m2));
        }
        (flip, after2)
    }

    /// Performs `plan` (checked, with `shared` faces on the edge): `remove` merges into
    /// `keep`, which moves to the plan's point.
    pub fn collapse(&mut self, plan: &Plan, shared: usize) {
        let (k, r) = (self.local(plan.keep), self.local(plan.remove));
        let qr = self.quad[r];
        self.quad[k] += qr;
        self.pos[k] = plan.pos;
        self.boundary[k] |= self.boundary[r];
        self.alive[r] = false;
        self.remap[r] = plan.keep;
        self.removed_faces += shared;
        self.removed_vertices += 1;
    }

    /// The live face count of the whole state, were this block's collapses the only ones.
    pub fn removed_faces(&self) -> usize {
        self.removed_faces
    }

    /// What this block did (see [`State::absorb`]).
    pub fn summary(&self) -> BlockSummary {
        BlockSummary {
            removed_faces: self.removed_faces,
            removed_vertices: self.removed_vertices,
            stamp: self.stamp,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::{Mesh, shapes};
    use crate::simd::Kernel;
    use crate::simplify::plan::trusted_optimum;
    use crate::simplify::quadric::dvec;

    /// [`State::plan_priorities`] over `edges`, as a kernel (so also compiled for AVX2).
    struct Batch<'a>(&'a State, &'a [[u32; 2]]);

    impl crate::simd::Kernel for Batch<'_> {
        type Output = Vec<Option<u64>>;
        #[inline(always)]
        fn run<I: crate::simd::Isa>(self, _isa: I) -> Vec<Option<u64>> {
            let Batch(state, edges) = self;
            let mut out = Vec::new();
            for group in edges.chunks(LANES) {
                let lanes = std::array::from_fn(|i| group[i.min(group.len() - 1)]);
                let prios = state.plan_priorities(lanes);
                out.extend(prios[..group.len()].iter().map(|p| p.map(f64::to_bits)));
            }
            out
        }
    }

    /// The plane with a bump in its middle and a slight roughness: where it is nearly flat the
    /// optimum is distrusted and `plan_edge` takes the best point on the edge, which the
    /// optimum's value does not match (the roughness makes the quadrics full rank, but barely);
    /// curved on the bump, where the optimum is trusted; and with a boundary.
    fn rough_bumpy_plane() -> Mesh {
        let mut mesh = shapes::plane(24);
        for (i, p) in mesh.positions.iter_mut().enumerate() {
            let bump = 0.3 * (1.0 - 4.0 * (p.x * p.x + p.z * p.z)).max(0.0).powi(2);
            let rough = ((i as u32).wrapping_mul(2_654_435_761) >> 22) as f32 / 1024.0 - 0.5;
            p.y = bump + 1e-3 * rough;
        }
        mesh
    }

    #[test]
    fn batch_priorities_are_the_single_ones_bit_for_bit() {
        let (mut trusted, mut fallback) = (0, 0);
        for mesh in [rough_bumpy_plane(), shapes::sphere(12), shapes::torus(16)] {
            for lock_boundary in [false, true] {
                let state = super::super::prepare(&mesh, lock_boundary);
                // Every edge in both directions (the fallback is not symmetric).
                let edges: Vec<[u32; 2]> = state
                    .faces
                    .iter()
                    .flat_map(|t| (0..3).map(move |k| [t[k], t[(k + 1) % 3]]))
                    .collect();
                let ends = state.ends();
                let single: Vec<Option<u64>> = edges
                    .iter()
                    .map(|&[a, b]| plan_edge(&ends, a, b).map(|p| p.priority.to_bits()))
                    .collect();
                assert_eq!(Batch(&state, &edges).run(crate::simd::Portable), single);
                assert_eq!(crate::simd::with_best_simd(Batch(&state, &edges)), single);
                for &[a, b] in &edges {
                    let q = state.quad[a as usize].sum(state.quad[b as usize]);
                    let (pa, pb) = (dvec(state.pos[a as usize]), dvec(state.pos[b as usize]));
                    if trusted_optimum(&q, pa, pb).1 {
                        trusted += 1;
                    } else {
                        fallback += 1;
                    }
                }
            }
        }
        // Both paths were taken, many times.
        assert!(trusted > 1000 && fallback > 1000, "{trusted} {fallback}");
    }
}
