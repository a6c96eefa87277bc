//! Area-weighted vertex normals (SPEC §2) and geometric face normals.

use super::Mesh;
use glam::Vec3;

/// The unnormalised face normal `(p1 − p0) × (p2 − p0)`: twice the area times the unit normal,
/// pointing out of a counter-clockwise front face.
pub fn face_normal_weighted(p: [Vec3; 3]) -> Vec3 {
    (p[1] - p[0]).cross(p[2] - p[0])
}

/// Area-weighted vertex normals: the sum of the unnormalised face normals around each vertex,
/// normalised. A vertex with no non-degenerate face gets the zero vector (it is then lit by
/// ambient light only, never NaN).
pub fn area_weighted_normals(positions: &[Vec3], indices: &[[u32; 3]]) -> Vec<Vec3> {
    let mut sums = vec![Vec3::ZERO; positions.len()];
    for tri in indices {
        let p = tri.map(|i| positions[i as usize]);
        let n = face_normal_weighted(p);
        for &i in tri {
            sums[i as usize] += n;
        }
    }
    sums.into_iter().map(Vec3::normalize_or_zero).collect()
}

impl Mesh {
    /// Fills `normals` with area-weighted vertex normals when the mesh has none.
    pub fn ensure_normals(&mut self) {
        if self.normals.len() != self.positions.len() {
            self.normals = area_weighted_normals(&self.positions, &self.indices);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn larger_face_weighs_more() {
        // Two faces sharing vertex 0: a big one facing +z and a small one facing +x.
        let positions = vec![
            Vec3::ZERO,
            Vec3::new(4.0, 0.0, 0.0),
            Vec3::new(0.0, 4.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
            Vec3::new(0.0, 0.0, 1.0),
        ];
        let indices = vec![[0, 1, 2], [0, 3, 4]];
        let n = area_weighted_normals(&positions, &indices);
        // Weights: 16 along +z, 1 along +x.
        let expected = Vec3::new(1.0, 0.0, 16.0).normalize();
        assert!((n[0] - expected).length() < 1e-6, "{:?}", n[0]);
        assert!((n[1] - Vec3::Z).length() < 1e-6);
        assert!((n[3] - Vec3::X).length() < 1e-6);
    }

    #[test]
    fn isolated_vertex_gets_zero_normal() {
        let positions = vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z];
        let n = area_weighted_normals(&positions, &[[0, 1, 2]]);
        assert_eq!(n[3], Vec3::ZERO);
    }
}
