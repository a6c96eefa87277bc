//! The vertex data the page draws, in a compact binary form, so WebGL draws exactly the
//! triangles the CPU renderer draws, with the mesh file's materials and textures.
//!
//! Layout (little-endian, every field 4 bytes or padded to 4, so the arrays can be viewed in
//! place):
//!
//! ```text
//! "PHM2"  u32 vertex_count  u32 triangle_count  u32 group_count  u32 json_len  u32 texture_count
//! f32 positions[3·vertex_count]   object space
//! f32 normals[3·vertex_count]     the file's, or smooth ones when it has none (SPEC §6's
//!                                  `normals = "auto"`, vertices split at creases)
//! f32 uvs[2·vertex_count]         texture coordinates ((0, 0) where the mesh has none)
//! u32 indices[3·triangle_count]   counter-clockwise front faces, in the file's order
//! u32 groups[3·group_count]       runs of consecutive triangles of one material:
//!                                  first triangle, count, material (0xffffffff: none)
//! u8  materials[json_len]         JSON: [{name, color, ambient_color (null: follows color),
//!                                  specular_color, ka, kd, ks, shininess, texture (index or
//!                                  null), wrap: [u, v]}], padded with spaces to 4 bytes
//! texture_count × { u32 width, u32 height, u8 texels[4·width·height] }
//!                                  RGBA8 (alpha 255), row 0 at v = 0
//! ```

use phong::mesh::corner_normals::DEFAULT_CREASE_ANGLE;
use phong::mesh::{Mesh, NO_MATERIAL};
use phong::texture::{TextureImage, Wrap};
use std::sync::Arc;

/// The magic bytes that open the format.
pub const MAGIC: &[u8; 4] = b"PHM2";

/// Encodes `mesh` with the normals the CPU renderer gives it by default (`auto`).
pub fn encode(mesh: &Mesh) -> Vec<u8> {
    let mesh = &*mesh.auto_normals(DEFAULT_CREASE_ANGLE);
    let n = mesh.positions.len();
    let groups = groups(mesh);
    let mut images: Vec<&Arc<TextureImage>> = Vec::new();
    let materials: Vec<serde_json::Value> = (mesh.materials.iter())
        .map(|m| {
            let texture = m.texture.as_ref().map(|t| {
                let at = images.iter().position(|i| Arc::ptr_eq(i, &t.image));
                at.unwrap_or_else(|| {
                    images.push(&t.image);
                    images.len() - 1
                })
            });
            let wrap = m.texture.as_ref().map_or([Wrap::Repeat; 2], |t| t.wrap);
            serde_json::json!({
                "name": m.name,
                "color": m.color.to_array(),
                "ambient_color": m.ambient_color.map(|c| c.to_array()),
                "specular_color": m.specular_color.to_array(),
                "ka": m.ka, "kd": m.kd, "ks": m.ks, "shininess": m.shininess,
                "texture": texture,
                "wrap": wrap.map(wrap_name),
            })
        })
        .collect();
    let mut json = serde_json::Value::Array(materials).to_string().into_bytes();
    json.resize(json.len().next_multiple_of(4), b' ');
    let mut out = Vec::with_capacity(24 + n * 32 + mesh.indices.len() * 12 + json.len());
    out.extend_from_slice(MAGIC);
    for count in [
        n,
        mesh.indices.len(),
        groups.len(),
        json.len(),
        images.len(),
    ] {
        out.extend_from_slice(&(count as u32).to_le_bytes());
    }
    let mut floats = |values: &mut dyn Iterator<Item = f32>| {
        for c in values {
            out.extend_from_slice(&c.to_le_bytes());
        }
    };
    floats(&mut mesh.positions.iter().flat_map(|v| v.to_array()));
    floats(&mut mesh.normals.iter().flat_map(|v| v.to_array()));
    if mesh.uvs.len() == n {
        floats(&mut mesh.uvs.iter().flat_map(|v| v.to_array()));
    } else {
        floats(&mut std::iter::repeat_n(0.0, 2 * n));
    }
    for i in mesh.indices.iter().flatten() {
        out.extend_from_slice(&i.to_le_bytes());
    }
    for g in groups.iter().flatten() {
        out.extend_from_slice(&g.to_le_bytes());
    }
    out.extend_from_slice(&json);
    for image in images {
        out.extend(encode_texture(image));
    }
    out
}

/// One texture image in the layout's texture form (`u32 width, u32 height, RGBA8 texels`).
pub fn encode_texture(image: &TextureImage) -> Vec<u8> {
    let mut out = Vec::with_capacity(8 + image.texels.len() * 4);
    out.extend_from_slice(&image.width.to_le_bytes());
    out.extend_from_slice(&image.height.to_le_bytes());
    out.extend(image.texels.iter().flat_map(|t| [t[0], t[1], t[2], 255]));
    out
}

/// The runs of consecutive triangles with one material: `[first, count, material]`.
fn groups(mesh: &Mesh) -> Vec<[u32; 3]> {
    let material = |t: usize| mesh.face_materials.get(t).copied().unwrap_or(NO_MATERIAL);
    let mut out: Vec<[u32; 3]> = Vec::new();
    for t in 0..mesh.indices.len() {
        match out.last_mut() {
            Some(run) if run[2] == material(t) => run[1] += 1,
            _ => out.push([t as u32, 1, material(t)]),
        }
    }
    out
}

/// glTF's name of a wrap mode, as the page's WebGL constants are looked up.
fn wrap_name(w: Wrap) -> &'static str {
    match w {
        Wrap::Repeat => "repeat",
        Wrap::ClampToEdge => "clamp_to_edge",
        Wrap::MirroredRepeat => "mirrored_repeat",
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use phong::glam::{Vec2, Vec3};
    use phong::mesh::FileMaterial;
    use phong::texture::TextureRef;

    fn word(bytes: &[u8], i: usize) -> u32 {
        u32::from_le_bytes(bytes[4 * i..4 * i + 4].try_into().unwrap())
    }

    #[test]
    fn encodes_header_arrays_and_computed_normals() {
        let mesh = Mesh {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y],
            indices: vec![[0, 1, 2]],
            ..Default::default()
        };
        let bytes = encode(&mesh);
        assert_eq!(&bytes[..4], MAGIC);
        assert_eq!(bytes.len(), 24 + 9 * 4 * 2 + 6 * 4 + 3 * 4 + 3 * 4 + 4);
        let f = |i: usize| f32::from_le_bytes(bytes[24 + 4 * i..28 + 4 * i].try_into().unwrap());
        // Position 1 is (1, 0, 0); every normal is +z.
        assert_eq!([f(3), f(4), f(5)], [1.0, 0.0, 0.0]);
        assert_eq!([f(9), f(10), f(11)], [0.0, 0.0, 1.0]);
        // One group of the one triangle, without material; an empty material list.
        assert_eq!(
            [word(&bytes, 1), word(&bytes, 2), word(&bytes, 3)],
            [3, 1, 1]
        );
        let groups = (bytes.len() - 4 - 12) / 4;
        assert_eq!([word(&bytes, groups), word(&bytes, groups + 1)], [0, 1]);
        assert_eq!(word(&bytes, groups + 2), NO_MATERIAL);
        assert_eq!(&bytes[bytes.len() - 4..], b"[]  ");
    }

    #[test]
    fn materials_groups_and_textures_follow_the_faces() {
        let image = Arc::new(TextureImage {
            source: "t".into(),
            width: 1,
            height: 2,
            texels: vec![[1, 2, 3], [4, 5, 6]],
        });
        let textured = FileMaterial {
            texture: Some(TextureRef::repeating(image)),
            ..FileMaterial::mtl_default("a")
        };
        let mesh = Mesh {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::ONE],
            normals: vec![Vec3::Z; 4],
            uvs: vec![Vec2::ZERO, Vec2::X, Vec2::Y, Vec2::ONE],
            indices: vec![[0, 1, 2], [1, 3, 2], [0, 2, 3]],
            materials: vec![textured, FileMaterial::mtl_default("b")],
            face_materials: vec![0, 0, 1],
        };
        let bytes = encode(&mesh);
        assert_eq!((word(&bytes, 3), word(&bytes, 5)), (2, 1));
        let groups_at = 6 + 4 * 8 + 9;
        let groups: Vec<u32> = (0..6).map(|k| word(&bytes, groups_at + k)).collect();
        assert_eq!(groups, [0, 2, 0, 2, 1, 1]);
        let json_len = word(&bytes, 4) as usize;
        let json_at = 4 * (groups_at + 6);
        let json: serde_json::Value =
            serde_json::from_slice(&bytes[json_at..json_at + json_len]).unwrap();
        assert_eq!(json[0]["texture"], 0);
        assert_eq!(json[1]["texture"], serde_json::Value::Null);
        assert_eq!(json[0]["wrap"][1], "repeat");
        let texture = &bytes[json_at + json_len..];
        assert_eq!(
            texture,
            [1, 0, 0, 0, 2, 0, 0, 0, 1, 2, 3, 255, 4, 5, 6, 255]
        );
    }
}
