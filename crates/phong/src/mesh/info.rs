//! Summary statistics and topology checks of a [`Mesh`].

use glam::Vec3;

use super::Mesh;
use super::weld::weld_by_position;

/// Size, bounds and topology of a mesh, as computed by [`mesh_info`].
#[derive(Clone, Debug, PartialEq)]
pub struct MeshInfo {
    /// Number of positions.
    pub vertices: usize,
    /// Number of triangles.
    pub triangles: usize,
    /// Component-wise minimum of all positions (zero for an empty mesh).
    pub bounds_min: Vec3,
    /// Component-wise maximum of all positions (zero for an empty mesh).
    pub bounds_max: Vec3,
    /// Every edge is shared by exactly two triangles (watertight). Here and in `manifold`,
    /// vertices at equal positions are one point: seams that duplicate vertices (texture
    /// coordinates, normals) do not open a mesh.
    pub closed: bool,
    /// No edge has more than two triangles and the orientation is consistent
    /// (each directed edge is used at most once).
    pub manifold: bool,
    /// Triangles with zero area or a repeated index.
    pub degenerate_triangles: usize,
    /// Vertices that repeat another's position (the copies along texture and normal seams):
    /// vertices minus distinct positions.
    pub seam_vertices: usize,
}

/// Computes [`MeshInfo`] for `mesh`.
///
/// Triangles with a repeated index (or two corners at one position) have no proper edges and
/// are left out of the `closed`/`manifold` analysis (they still count as degenerate). Zero-area
/// triangles with three distinct positions take part in it. An empty mesh is neither closed nor
/// manifold.
pub fn mesh_info(mesh: &Mesh) -> MeshInfo {
    let (bounds_min, bounds_max) = bounds(&mesh.positions);
    let (weld, welded) = weld_by_position(&mesh.positions);
    let seam_vertices = mesh.positions.len() - welded;
    // An out-of-range index stays apart from every position.
    let by_position: Vec<[u32; 3]> = (mesh.indices.iter())
        .map(|t| {
            t.map(|i| {
                weld.get(i as usize)
                    .copied()
                    .unwrap_or((welded as u32).wrapping_add(i))
            })
        })
        .collect();
    let (closed, manifold) = edge_topology(&by_position);
    MeshInfo {
        vertices: mesh.positions.len(),
        triangles: mesh.indices.len(),
        bounds_min,
        bounds_max,
        closed,
        manifold,
        degenerate_triangles: mesh
            .indices
            .iter()
            .filter(|t| is_degenerate(&mesh.positions, t))
            .count(),
        seam_vertices,
    }
}

/// Bounding box of `points`, or zero for none.
pub(crate) fn bounds(points: &[Vec3]) -> (Vec3, Vec3) {
    if points.is_empty() {
        return (Vec3::ZERO, Vec3::ZERO);
    }
    points.iter().fold(
        (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
        |(lo, hi), &p| (lo.min(p), hi.max(p)),
    )
}

/// Zero area or a repeated (or out-of-range) index.
fn is_degenerate(positions: &[Vec3], t: &[u32; 3]) -> bool {
    let [a, b, c] = *t;
    if a == b || b == c || a == c {
        return true;
    }
    let get = |i: u32| positions.get(i as usize).copied();
    match (get(a), get(b), get(c)) {
        (Some(pa), Some(pb), Some(pc)) => (pb - pa).cross(pc - pa) == Vec3::ZERO,
        _ => true,
    }
}

/// `(closed, manifold)` from the directed edges of the proper triangles.
fn edge_topology(indices: &[[u32; 3]]) -> (bool, bool) {
    let mut directed: Vec<u64> = Vec::with_capacity(indices.len() * 3);
    for &[a, b, c] in indices {
        if a == b || b == c || a == c {
            continue;
        }
        for (from, to) in [(a, b), (b, c), (c, a)] {
            directed.push((u64::from(from) << 32) | u64::from(to));
        }
    }
    if directed.is_empty() {
        return (false, false);
    }
    directed.sort_unstable();
    let consistent = directed.windows(2).all(|w| w[0] != w[1]);
    let mut undirected: Vec<u64> = directed
        .iter()
        .map(|&e| {
            let (from, to) = (e >> 32, e & 0xffff_ffff);
            (from.min(to) << 32) | from.max(to)
        })
        .collect();
    undirected.sort_unstable();
    let mut closed = true;
    let mut at_most_two = true;
    for run in undirected.chunk_by(|x, y| x == y) {
        closed &= run.len() == 2;
        at_most_two &= run.len() <= 2;
    }
    (closed, at_most_two && consistent)
}

#[cfg(test)]
mod tests {
    use super::super::test_support::cube;
    use super::*;

    #[test]
    fn cube_is_closed_and_manifold() {
        let info = mesh_info(&cube());
        assert_eq!(info.vertices, 8);
        assert_eq!(info.triangles, 12);
        assert!(info.closed);
        assert!(info.manifold);
        assert_eq!(info.degenerate_triangles, 0);
        assert_eq!(info.bounds_min, Vec3::splat(-1.0));
        assert_eq!(info.bounds_max, Vec3::splat(1.0));
    }

    #[test]
    fn cube_without_a_triangle_is_open_but_manifold() {
        let mut mesh = cube();
        mesh.indices.pop();
        let info = mesh_info(&mesh);
        assert!(!info.closed);
        assert!(info.manifold);
    }

    #[test]
    fn flipped_triangle_is_not_manifold() {
        let mut mesh = cube();
        mesh.indices[3].swap(1, 2);
        let info = mesh_info(&mesh);
        assert!(
            info.closed,
            "flipping keeps every edge shared by two triangles"
        );
        assert!(!info.manifold);
    }

    #[test]
    fn three_triangles_on_one_edge_are_not_manifold() {
        let mut mesh = cube();
        mesh.positions.push(Vec3::new(5.0, 5.0, 5.0));
        let [a, b, _] = mesh.indices[0];
        mesh.indices.push([b, a, 8]);
        let info = mesh_info(&mesh);
        assert!(!info.manifold);
        assert!(!info.closed);
    }

    #[test]
    fn degenerate_triangles_are_counted() {
        let mut mesh = cube();
        mesh.indices.push([0, 0, 1]);
        mesh.positions.push(mesh.positions[0]);
        mesh.indices.push([0, 8, 1]);
        assert_eq!(mesh_info(&mesh).degenerate_triangles, 2);
    }

    #[test]
    fn empty_mesh_has_zero_bounds() {
        let info = mesh_info(&Mesh::default());
        assert_eq!(info.bounds_min, Vec3::ZERO);
        assert!(!info.closed && !info.manifold);
    }

    #[test]
    #[ignore = "needs the shared meshes"]
    fn bunny_info() {
        let dir = phong_testdata::shared_meshes();
        let mesh = super::super::load_mesh(&dir.join("bunny.ply"))
            .unwrap()
            .mesh;
        let info = mesh_info(&mesh);
        assert_eq!(info.vertices, 37_706);
        assert_eq!(info.triangles, 75_408);
        assert!(
            (info.bounds_min - Vec3::new(-0.499, -0.493, -0.386))
                .abs()
                .max_element()
                < 1e-3
        );
        assert!(
            (info.bounds_max - Vec3::new(0.499, 0.494, 0.386))
                .abs()
                .max_element()
                < 1e-3
        );
        assert!(info.closed);
        assert!(info.manifold);
        assert_eq!(info.degenerate_triangles, 0);
        let teapot = super::super::load_mesh(&dir.join("teapot.ply"))
            .unwrap()
            .mesh;
        let teapot = mesh_info(&teapot);
        assert!(
            !teapot.closed,
            "the teapot has no bottom and unwelded seams"
        );
        assert_eq!(
            teapot.degenerate_triangles, 0,
            "its slivers have non-zero area"
        );
    }
}
