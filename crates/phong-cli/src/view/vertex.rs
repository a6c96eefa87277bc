//! The vertex data the page draws, in a compact binary form, so WebGL draws exactly the
//! triangles the CPU renderer draws.
//!
//! Layout (little-endian, every field 4 bytes, so the arrays can be viewed in place):
//!
//! ```text
//! "PHM1"  u32 vertex_count  u32 triangle_count
//! f32 positions[3·vertex_count]   object space
//! f32 normals[3·vertex_count]     the file's, or smooth ones when it has none (SPEC §6's
//!                                  `normals = "auto"`, vertices split at creases)
//! u32 indices[3·triangle_count]   counter-clockwise front faces
//! ```

use phong::mesh::Mesh;
use phong::mesh::corner_normals::DEFAULT_CREASE_ANGLE;

/// The magic bytes that open the format.
pub const MAGIC: &[u8; 4] = b"PHM1";

/// Encodes `mesh` with the normals the CPU renderer gives it by default (`auto`).
pub fn encode(mesh: &Mesh) -> Vec<u8> {
    let mesh = &*mesh.auto_normals(DEFAULT_CREASE_ANGLE);
    let normals = &mesh.normals;
    let floats = mesh.positions.len() * 3;
    let mut out = Vec::with_capacity(12 + floats * 8 + mesh.indices.len() * 12);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&(mesh.positions.len() as u32).to_le_bytes());
    out.extend_from_slice(&(mesh.indices.len() as u32).to_le_bytes());
    for v in mesh.positions.iter().chain(normals) {
        for c in v.to_array() {
            out.extend_from_slice(&c.to_le_bytes());
        }
    }
    for i in mesh.indices.iter().flatten() {
        out.extend_from_slice(&i.to_le_bytes());
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use phong::glam::Vec3;

    #[test]
    fn encodes_header_arrays_and_computed_normals() {
        let mesh = Mesh {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y],
            normals: Vec::new(),
            indices: vec![[0, 1, 2]],
            ..Default::default()
        };
        let bytes = encode(&mesh);
        assert_eq!(&bytes[..4], MAGIC);
        assert_eq!(bytes.len(), 12 + 9 * 4 * 2 + 3 * 4);
        let f = |i: usize| f32::from_le_bytes(bytes[12 + 4 * i..16 + 4 * i].try_into().unwrap());
        // Position 1 is (1, 0, 0); every normal is +z.
        assert_eq!([f(3), f(4), f(5)], [1.0, 0.0, 0.0]);
        assert_eq!([f(9), f(10), f(11)], [0.0, 0.0, 1.0]);
        assert_eq!(&bytes[bytes.len() - 4..], &2u32.to_le_bytes());
    }
}
