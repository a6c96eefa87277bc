//! Connectivity for the simplifier: welding by position, a compact vertex → face adjacency,
//! and a manifoldness report.
//!
//! The adjacency is CSR: one pool of face ids and a `[start, len]` per vertex, filled by a
//! counting sort of the faces' corners. It is rebuilt between the simplifier's passes and read-only
//! within one (collapses are recorded in a remap until then), so the hot loop never allocates,
//! edits lists or hashes.

use super::parallel::MIN_TASK;
use super::sort::radix_sort_u64;
use crate::mesh::Mesh;
use glam::Vec3;
use rayon::prelude::*;

#[cfg(test)]
/// Vertices with bit-identical positions merged into one (the lowest index of each group) and
/// triangles that become degenerate dropped: `(positions, triangles, original → welded index)`.
pub(crate) fn weld(mesh: &Mesh) -> (Vec<Vec3>, Vec<[u32; 3]>, Vec<u32>) {
    // The mesh's own weld numbers positions in order of first appearance, which is the order
    // of the groups' lowest indices.
    let (remap, count) = crate::mesh::weld::weld_by_position(&mesh.positions);
    let mut positions = Vec::with_capacity(count);
    for (i, &id) in remap.iter().enumerate() {
        if id as usize == positions.len() {
            positions.push(mesh.positions[i]);
        }
    }
    let triangles = mesh
        .indices
        .iter()
        .map(|t| t.map(|i| remap[i as usize]))
        .filter(|t| t[0] != t[1] && t[1] != t[2] && t[2] != t[0])
        .collect();
    (positions, triangles, remap)
}

/// Welds like [`weld`] and numbers the vertices along a Morton (Z-order) curve, faces sorted
/// (stably) by their lowest vertex, so that mesh neighbours are memory neighbours (the collapse
/// loop is bound by cache misses): `(positions, triangles)`.
///
/// One stable radix sort of the vertices by Morton code does both jobs, since bit-identical
/// positions share a code: each run of equal codes is split into groups of equal positions
/// (represented by their lowest index, as `weld` does) and numbered in order. The result is
/// the same as `weld` followed by ordering the welded vertices by (code, index).
pub(crate) fn weld_in_morton_order(mesh: &Mesh) -> Welded {
    let n = mesh.positions.len();
    // Adding +0.0 turns −0.0 into +0.0, so the two zeros weld.
    let bits = |i: usize| {
        (mesh.positions[i] + Vec3::ZERO)
            .to_array()
            .map(f32::to_bits)
    };
    let (lo, hi) = mesh
        .positions
        .iter()
        .fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), &p| {
            (lo.min(p), hi.max(p))
        });
    let scale = 1023.0 / (hi - lo).max_element().max(f32::MIN_POSITIVE);
    let mut keys: Vec<u64> = mesh
        .positions
        .par_iter()
        .with_min_len(MIN_TASK)
        .enumerate()
        .map(|(i, &p)| {
            let q = ((p - lo) * scale).as_uvec3();
            (morton(q.x, q.y, q.z) << 32) | i as u64
        })
        .collect();
    radix_sort_u64(&mut keys, 32, 62);
    let mut new_id = vec![u32::MAX; n];
    let mut positions = Vec::with_capacity(n);
    let mut group: Vec<(u32, [u32; 3])> = Vec::new();
    for run in keys.chunk_by(|x, y| x >> 32 == y >> 32) {
        if let [k] = run {
            new_id[*k as u32 as usize] = positions.len() as u32;
            positions.push(mesh.positions[*k as u32 as usize]);
            continue;
        }
        // Indices within a run are increasing (the sort is stable), so the first of each
        // position is its lowest index.
        group.clear();
        for &k in run {
            let i = k as u32;
            let b = bits(i as usize);
            match group.iter().find(|g| g.1 == b) {
                Some(&(rep, _)) => new_id[i as usize] = new_id[rep as usize],
                None => {
                    group.push((i, b));
                    new_id[i as usize] = positions.len() as u32;
                    positions.push(mesh.positions[i as usize]);
                }
            }
        }
    }
    let triangles = mesh.indices.iter().enumerate().filter_map(|(f, t)| {
        let t = t.map(|i| new_id[i as usize]);
        (t[0] != t[1] && t[1] != t[2] && t[2] != t[0]).then_some((t, f as u32))
    });
    let (faces, face_source) = sort_by_lowest_vertex(triangles, positions.len());
    Welded {
        positions,
        faces,
        face_source,
        vertex_of: new_id,
    }
}

/// A mesh welded by position (see [`weld_in_morton_order`]).
pub(crate) struct Welded {
    /// The distinct positions.
    pub positions: Vec<Vec3>,
    /// The faces that are not degenerate after welding.
    pub faces: Vec<[u32; 3]>,
    /// Each face's index in the input mesh (its material comes from there).
    pub face_source: Vec<u32>,
    /// Each input vertex's welded vertex.
    pub vertex_of: Vec<u32>,
}

/// `triangles` with their input index (iterated twice, so that no list of them is stored)
/// sorted stably by their lowest vertex (a counting sort).
fn sort_by_lowest_vertex(
    triangles: impl Iterator<Item = ([u32; 3], u32)> + Clone,
    vertex_count: usize,
) -> (Vec<[u32; 3]>, Vec<u32>) {
    let lowest = |t: &[u32; 3]| t[0].min(t[1]).min(t[2]) as usize;
    let mut start = vec![0u32; vertex_count + 1];
    for (t, _) in triangles.clone() {
        start[lowest(&t) + 1] += 1;
    }
    for v in 0..vertex_count {
        start[v + 1] += start[v];
    }
    let mut out = vec![[0u32; 3]; start[vertex_count] as usize];
    let mut source = vec![0u32; out.len()];
    for (t, f) in triangles {
        let slot = &mut start[lowest(&t)];
        out[*slot as usize] = t;
        source[*slot as usize] = f;
        *slot += 1;
    }
    (out, source)
}

/// Interleaves the low 10 bits of `x`, `y`, `z` into a 30-bit Morton code.
fn morton(x: u32, y: u32, z: u32) -> u64 {
    let spread = |v: u32| {
        let mut v = u64::from(v & 0x3ff);
        v = (v | (v << 16)) & 0x0300_00ff;
        v = (v | (v << 8)) & 0x0300_f00f;
        v = (v | (v << 4)) & 0x030c_30c3;
        (v | (v << 2)) & 0x0924_9249
    };
    spread(x) | (spread(y) << 1) | (spread(z) << 2)
}

/// Vertex → incident faces, in CSR form (rebuilt between passes, read-only within one): each
/// vertex's `[start, len]` in one pool of face ids. A rebuild visits only the vertices still in
/// use and the faces, never all the vertices (late passes have a tenth of them or fewer).
pub(crate) struct Adjacency {
    spans: Vec<[u32; 2]>,
    pool: Vec<u32>,
}

impl Adjacency {
    /// The faces around each of `vertex_count` vertices, in increasing face order.
    pub fn build(vertex_count: usize, faces: &[[u32; 3]]) -> Adjacency {
        let mut adj = Adjacency {
            spans: vec![[0, 0]; vertex_count],
            pool: Vec::new(),
        };
        adj.rebuild(0..vertex_count as u32, faces);
        adj
    }

    /// Rebuilds for `faces`, whose corners are all in `vertices` (increasing; the lists of other
    /// vertices are left as they were), reusing the allocations: a counting sort of the corners.
    pub fn rebuild(&mut self, vertices: impl Iterator<Item = u32> + Clone, faces: &[[u32; 3]]) {
        let spans = &mut self.spans;
        for v in vertices.clone() {
            spans[v as usize] = [0, 0];
        }
        for f in faces {
            for &v in f {
                spans[v as usize][1] += 1;
            }
        }
        // Starts in vertex order; the lengths count up again as the pool fills.
        let mut sum = 0;
        for v in vertices {
            let span = &mut spans[v as usize];
            let len = span[1];
            *span = [sum, 0];
            sum += len;
        }
        self.pool.clear();
        self.pool.resize(faces.len() * 3, 0);
        for (fi, f) in faces.iter().enumerate() {
            for &v in f {
                let span = &mut spans[v as usize];
                self.pool[(span[0] + span[1]) as usize] = fi as u32;
                span[1] += 1;
            }
        }
    }

    /// Asks for `v`'s span (start and length) to be brought into the caches.
    #[inline(always)]
    pub fn prefetch_span(&self, v: u32) {
        crate::simd::prefetch(&self.spans, v as usize);
    }

    /// The faces around `v`.
    #[inline]
    pub fn faces(&self, v: u32) -> &[u32] {
        let [start, len] = self.spans[v as usize];
        &self.pool[start as usize..(start + len) as usize]
    }
}

/// How far a mesh is from a closed, consistently oriented 2-manifold (by vertex index).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct ManifoldReport {
    /// Undirected edges used by exactly one face (holes).
    pub boundary_edges: usize,
    /// Undirected edges used by more than two faces.
    pub nonmanifold_edges: usize,
    /// Edges used by two faces in the same direction (inconsistent orientation).
    pub misoriented_edges: usize,
    /// Faces that repeat an index.
    pub degenerate_faces: usize,
}

impl ManifoldReport {
    /// True for a closed, consistently oriented edge-manifold mesh.
    pub fn is_closed_manifold(&self) -> bool {
        *self == ManifoldReport::default()
    }
}

/// Counts the boundary, non-manifold and misoriented edges of `mesh` (sorting its half-edges).
pub fn manifold_report(mesh: &Mesh) -> ManifoldReport {
    let mut report = ManifoldReport::default();
    // (min, max, forward?) per half-edge.
    let mut half: Vec<(u32, u32, bool)> = Vec::with_capacity(mesh.indices.len() * 3);
    for t in &mesh.indices {
        if t[0] == t[1] || t[1] == t[2] || t[2] == t[0] {
            report.degenerate_faces += 1;
            continue;
        }
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            half.push((a.min(b), a.max(b), a < b));
        }
    }
    half.par_sort_unstable();
    for run in half.chunk_by(|x, y| (x.0, x.1) == (y.0, y.1)) {
        match run {
            [_] => report.boundary_edges += 1,
            [x, y] if x.2 == y.2 => report.misoriented_edges += 1,
            [_, _] => {}
            _ => report.nonmanifold_edges += 1,
        }
    }
    report
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::shapes;

    #[test]
    fn welding_closes_the_uv_sphere() {
        // The cube's faces have their own copies of the corners.
        let m = shapes::cube();
        assert!(!manifold_report(&m).is_closed_manifold());
        let (positions, triangles, _) = weld(&m);
        let welded = Mesh {
            positions,
            normals: Vec::new(),
            indices: triangles,
            ..Default::default()
        };
        assert_eq!(manifold_report(&welded), ManifoldReport::default());
    }

    #[test]
    fn morton_order_welds_like_weld() {
        let m = shapes::cube();
        let (p0, t0, _) = weld(&m);
        let welded = weld_in_morton_order(&m);
        let (p1, t1) = (welded.positions, welded.faces);
        assert_eq!((p0.len(), t0.len()), (p1.len(), t1.len()));
        let corners = |p: &[Vec3], t: &[[u32; 3]]| {
            let mut c: Vec<[[u32; 3]; 3]> = t
                .iter()
                .map(|f| f.map(|i| p[i as usize].to_array().map(f32::to_bits)))
                .collect();
            c.sort_unstable();
            c
        };
        assert_eq!(corners(&p0, &t0), corners(&p1, &t1));
        assert!(
            t1.windows(2)
                .all(|w| w[0].iter().min() <= w[1].iter().min())
        );
    }

    #[test]
    fn morton_interleaves() {
        assert_eq!(morton(1, 0, 0), 1);
        assert_eq!(morton(0, 1, 0), 2);
        assert_eq!(morton(0, 0, 1), 4);
        assert_eq!(morton(3, 0, 0), 9);
        assert_eq!(morton(1023, 1023, 1023), (1 << 30) - 1);
    }

    #[test]
    fn adjacency_lists_faces_in_order_and_rebuilds() {
        let faces = [[0, 1, 2], [0, 2, 3], [0, 3, 1]];
        let mut adj = Adjacency::build(5, &faces);
        assert_eq!(adj.faces(0), &[0, 1, 2]);
        assert_eq!(adj.faces(1), &[0, 2]);
        assert_eq!(adj.faces(3), &[1, 2]);
        assert!(adj.faces(4).is_empty());
        adj.rebuild(0..5, &[[4, 2, 3]]);
        assert_eq!(adj.faces(0), &[] as &[u32]);
        assert_eq!(adj.faces(4), &[0]);
        assert_eq!(adj.faces(2), &[0]);
    }
}
