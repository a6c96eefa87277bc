//! The edge-collapse loop of Garland & Heckbert (1997): every edge gets the cost of collapsing
//! it to the point that minimises the sum of its end points' quadrics; the cheapest edge that
//! keeps the surface manifold and unflipped is collapsed; the edges around the survivor are
//! re-costed.
//!
//! This module holds the mesh being edited and the per-collapse tests; the order is in
//! [`super::passes`]. Data structures, chosen for speed on million-triangle meshes:
//! - the compact vertex → face [`Adjacency`], kept free of dead faces;
//! - a per-vertex mark array with a running stamp for the link condition (no hashing).

use super::quadric::{Quadric, dvec};
use super::topology::Adjacency;
use glam::Vec3;
use rayon::prelude::*;

/// An optimum farther than this many edge lengths from the edge's midpoint is distrusted (a
/// nearly singular system) and replaced by the best point on the edge.
const MAX_OPTIMUM_DISTANCE: f64 = 2.0;
/// The priority adds `LENGTH_WEIGHT · weight · length²` to the quadric error, so that where the
/// error is (nearly) zero — planar regions — short edges go first and triangles stay round
/// instead of fanning out around one vertex. It must stay below the errors that matter: at
/// 1e-8 it equals an RMS distance of 1e-4 edge lengths, which on a finely subdivided mesh
/// (bunny_1m) let short edges with ~1e-7 × diagonal of real error go before zero-error ones and
/// set the Hausdorff error to 6–12× MeshLab's; at 1e-12 it is 1e-6 edge lengths, near the
/// `f64` rounding of the quadrics, and only orders what is zero-error up to rounding.
const LENGTH_WEIGHT: f64 = 1e-12;
/// Collapses that would leave a triangle of quality (`4√3·area / Σ edge²`, 1 for equilateral)
/// below this, and below the worst quality they replace, are postponed with a higher priority.
const QUALITY_THRESHOLD: f32 = 0.3;

/// A planned collapse: `remove` merges into `keep`, which moves to `pos`; `cost` is the merged
/// quadric's value there, `weight` its total plane weight, and `priority` the heap key.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Plan {
    pub keep: u32,
    pub remove: u32,
    pub pos: Vec3,
    pub cost: f64,
    pub weight: f64,
    pub priority: f64,
}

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
    (n * (127.0 / m)).round().to_array().map(|c| c as i8)
}

/// The mutable mesh being simplified.
pub(crate) struct State {
    pub pos: Vec<Vec3>,
    pub quad: Vec<Quadric>,
    pub boundary: Vec<bool>,
    pub faces: Vec<[u32; 3]>,
    /// Each face's normal in the input, which it must never turn away from, packed by
    /// [`pack_direction`] (3 bytes instead of 12: this array is read for every face a check
    /// visits, and was one of its main cache misses).
    pub face_normal0: Vec<[i8; 3]>,
    pub face_alive: Vec<bool>,
    pub vertex_alive: Vec<bool>,
    pub adj: Adjacency,
    pub lock_boundary: bool,
    pub live_faces: usize,
    pub live_vertices: usize,
    mark: Vec<u32>,
    stamp: u32,
    scratch: Vec<u32>,
    scratch2: Vec<u32>,
}

impl State {
    /// Wraps prepared arrays (see `super::prepare`).
    pub fn new(
        pos: Vec<Vec3>,
        quad: Vec<Quadric>,
        boundary: Vec<bool>,
        faces: Vec<[u32; 3]>,
        adj: Adjacency,
        lock_boundary: bool,
    ) -> State {
        let n = pos.len();
        let used = (0..n as u32).filter(|&v| !adj.faces(v).is_empty()).count();
        let face_normal0 = faces
            .par_iter()
            .with_min_len(super::passes::MIN_TASK)
            .map(|t| {
                let p = t.map(|i| pos[i as usize]);
                pack_direction((p[1] - p[0]).cross(p[2] - p[0]))
            })
            .collect();
        State {
            vertex_alive: (0..n as u32).map(|v| !adj.faces(v).is_empty()).collect(),
            live_faces: faces.len(),
            live_vertices: used,
            face_alive: vec![true; faces.len()],
            face_normal0,
            mark: vec![0; n],
            stamp: 0,
            scratch: Vec::new(),
            scratch2: Vec::new(),
            pos,
            quad,
            boundary,
            faces,
            adj,
            lock_boundary,
        }
    }

    /// The cheapest way to collapse edge `(a, b)`, or `None` when the boundary lock forbids it.
    pub fn plan(&self, a: u32, b: u32) -> Option<Plan> {
        let q = self.quad[a as usize].sum(self.quad[b as usize]);
        let (ba, bb) = (self.boundary[a as usize], self.boundary[b as usize]);
        let (pa, pb) = (dvec(self.pos[a as usize]), dvec(self.pos[b as usize]));
        let length_term = LENGTH_WEIGHT * q.weight * pa.distance_squared(pb);
        let plan = |keep: u32, remove: u32, pos: Vec3| {
            let cost = q.eval(dvec(pos));
            let priority = cost + length_term;
            Some(Plan {
                keep,
                remove,
                pos,
                cost,
                weight: q.weight,
                priority,
            })
        };
        if self.lock_boundary && (ba || bb) {
            return match (ba, bb) {
                (true, true) => None,
                (true, false) => plan(a, b, self.pos[a as usize]),
                _ => plan(b, a, self.pos[b as usize]),
            };
        }
        let mid = (pa + pb) * 0.5;
        let limit = MAX_OPTIMUM_DISTANCE * MAX_OPTIMUM_DISTANCE * pa.distance_squared(pb);
        let p = match q.optimum() {
            Some(x) if x.distance_squared(mid) <= limit => x,
            _ => q.best_on_segment(pa, pb).0,
        };
        plan(a.min(b), a.max(b), p.as_vec3())
    }

    /// Whether `plan` keeps the mesh manifold (the link condition: the ends' common neighbours
    /// are exactly the apexes of the faces on the edge; no interior edge joins two boundary
    /// vertices) and no surviving face flips or degenerates ;
    /// if so, how much to raise its priority for the shape of the triangles it leaves: 1 when
    /// none falls below [`QUALITY_THRESHOLD`] or below the worst one it replaces.
    pub fn check(&mut self, plan: &Plan) -> Option<f64> {
        let (k, r) = (plan.keep, plan.remove);
        if self.live_vertices <= 4 {
            return None;
        }
        self.stamp = self.stamp.wrapping_add(2);
        let (s, s2) = (self.stamp, self.stamp.wrapping_add(1));
        for &f in self.adj.faces(k) {
            for v in self.faces[f as usize] {
                self.mark[v as usize] = s;
            }
        }
        let (mut shared, mut common) = (0, 0);
        for &f in self.adj.faces(r) {
            let t = self.faces[f as usize];
            if t.contains(&k) {
                shared += 1;
            }
            for v in t {
                if v != k && v != r && self.mark[v as usize] == s {
                    self.mark[v as usize] = s2;
                    common += 1;
                }
            }
        }
        if shared == 0 || common != shared {
            return None;
        }
        if shared == 2 && self.boundary[k as usize] && self.boundary[r as usize] {
            return None;
        }
        // Squared qualities (no square roots); the faces' quality before the collapse is only
        // needed when one after it is poor.
        let mut after2 = f32::INFINITY;
        for (v, other) in [(k, r), (r, k)] {
            for &f in self.adj.faces(v) {
                let t = self.faces[f as usize];
                if t.contains(&other) {
                    continue;
                }
                let q = t.map(|i| self.pos[i as usize]);
                let n0 = (q[1] - q[0]).cross(q[2] - q[0]);
                let mut m = q;
                for c in 0..3 {
                    if t[c] == v {
                        m[c] = plan.pos;
                    }
                }
                let (m0, m2) = (m[1] - m[0], m[2] - m[0]);
                let n1 = m0.cross(m2);
                // The normal turns by less than 90° from now and from the input (so that a face
                // cannot turn over in several small steps either).
                let input = self.face_normal0[f as usize].map(f32::from);
                if n0.dot(n1) <= 0.0 || n1.dot(Vec3::from_array(input)) <= 0.0 {
                    return None;
                }
                after2 = after2.min(quality2(n1, m0, m[2] - m[1], m2));
            }
        }
        if after2 >= QUALITY_THRESHOLD * QUALITY_THRESHOLD {
            return Some(1.0);
        }
        let mut before2 = f32::INFINITY;
        for v in [k, r] {
            for &f in self.adj.faces(v) {
                let q = self.faces[f as usize].map(|i| self.pos[i as usize]);
                let (e0, e2) = (q[1] - q[0], q[2] - q[0]);
                before2 = before2.min(quality2(e0.cross(e2), e0, q[2] - q[1], e2));
            }
        }
        if after2 >= before2 {
            return Some(1.0);
        }
        let after = after2.sqrt();
        let ratio = f64::from(QUALITY_THRESHOLD / after.max(1e-3));
        Some(ratio * ratio)
    }

    /// Performs `plan`: removes the faces on the edge, hands the other faces of `remove` to
    /// `keep`, merges the quadrics and moves `keep`.
    pub fn collapse(&mut self, plan: &Plan) {
        let (k, r) = (plan.keep, plan.remove);
        self.scratch.clear();
        self.scratch2.clear();
        for &f in self.adj.faces(k) {
            if !self.faces[f as usize].contains(&r) {
                self.scratch.push(f);
            }
        }
        self.scratch2.extend_from_slice(self.adj.faces(r));
        for i in 0..self.scratch2.len() {
            let f = self.scratch2[i];
            let t = &mut self.faces[f as usize];
            if t.contains(&k) {
                let apex = t.iter().copied().find(|&v| v != k && v != r);
                self.face_alive[f as usize] = false;
                self.live_faces -= 1;
                if let Some(c) = apex {
                    self.adj.remove(c, f);
                }
            } else {
                for v in t.iter_mut() {
                    if *v == r {
                        *v = k;
                    }
                }
                self.scratch.push(f);
            }
        }
        let list = std::mem::take(&mut self.scratch);
        self.adj.set(k, &list);
        self.scratch = list;
        self.adj.clear(r);
        let qr = self.quad[r as usize];
        self.quad[k as usize] += qr;
        self.pos[k as usize] = plan.pos;
        self.boundary[k as usize] |= self.boundary[r as usize];
        self.vertex_alive[r as usize] = false;
        self.live_vertices -= 1;
    }
}
