//! Shared helpers for the tests of the mesh module.

use glam::Vec3;

use super::Mesh;

/// A small deterministic generator for test inputs: the next value of `seed` in [0, 1).
pub(crate) fn lcg(seed: &mut u64) -> f32 {
    *seed = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (*seed >> 40) as f32 / (1u64 << 24) as f32
}

/// The cube `[-1, 1]³` as 8 vertices and 12 outward-facing triangles.
pub(crate) fn cube() -> Mesh {
    let sign = |i: u32, bit: u32| if i & bit != 0 { 1.0 } else { -1.0 };
    let positions: Vec<Vec3> = (0..8)
        .map(|i| Vec3::new(sign(i, 1), sign(i, 2), sign(i, 4)))
        .collect();
    let quads = [
        [0, 1, 3, 2],
        [4, 5, 7, 6],
        [0, 1, 5, 4],
        [2, 3, 7, 6],
        [0, 2, 6, 4],
        [1, 3, 7, 5],
    ];
    let mut indices = Vec::new();
    for [a, b, c, d] in quads {
        for mut tri in [[a, b, c], [a, c, d]] {
            let [p, q, r] = tri.map(|i: u32| positions[i as usize]);
            if (q - p).cross(r - p).dot(p + q + r) < 0.0 {
                tri.swap(1, 2);
            }
            indices.push(tri);
        }
    }
    Mesh {
        positions,
        normals: Vec::new(),
        indices,
        ..Default::default()
    }
}

/// [`cube`] with per-vertex normals pointing away from the centre.
pub(crate) fn cube_with_normals() -> Mesh {
    let mut mesh = cube();
    mesh.normals = mesh.positions.iter().map(|p| p.normalize()).collect();
    mesh
}

/// For each triangle, its three corner positions: compares meshes up to vertex renumbering.
pub(crate) fn corners(mesh: &Mesh) -> Vec<[Vec3; 3]> {
    mesh.indices
        .iter()
        .map(|t| t.map(|i| mesh.positions[i as usize]))
        .collect()
}
