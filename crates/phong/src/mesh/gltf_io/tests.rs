//! Tests of the glTF reader and writer.

use std::path::Path;

use glam::Vec3;

use super::{encode_glb, encode_gltf};
use crate::mesh::test_support::{cube, cube_with_normals};
use crate::mesh::{LoadedMesh, Mesh, MeshError, MeshFormat, load_mesh, load_mesh_bytes, save_mesh};

fn load_text(text: &str) -> Result<LoadedMesh, MeshError> {
    load_mesh_bytes(text.as_bytes(), MeshFormat::Gltf, Path::new("t.gltf"))
}

fn load_err(text: &str) -> MeshError {
    load_text(text).err().expect("loading must fail")
}

/// One triangle in the z = 0 plane with tilted normals.
fn triangle() -> Mesh {
    Mesh {
        positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y],
        normals: vec![Vec3::new(1.0, 1.0, 0.0).normalize(); 3],
        indices: vec![[0, 1, 2]],
        ..Mesh::default()
    }
}

/// Two triangles sharing an edge.
fn quad() -> Mesh {
    Mesh {
        positions: vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y],
        normals: Vec::new(),
        indices: vec![[0, 1, 2], [0, 2, 3]],
        ..Mesh::default()
    }
}

fn text_of(mesh: &Mesh) -> String {
    String::from_utf8(encode_gltf(mesh).unwrap()).unwrap()
}

fn with_nodes(mesh: &Mesh, scene: &str, nodes: &str) -> String {
    text_of(mesh)
        .replace(
            r#""scenes":[{"nodes":[0]}]"#,
            &format!(r#""scenes":[{{"nodes":{scene}}}]"#),
        )
        .replace(r#""nodes":[{"mesh":0}]"#, &format!(r#""nodes":{nodes}"#))
}

#[test]
fn gltf_and_glb_round_trips_are_exact() {
    let dir = tempfile::tempdir().unwrap();
    for mesh in [cube(), cube_with_normals(), triangle()] {
        for name in ["m.gltf", "m.glb"] {
            let path = dir.path().join(name);
            save_mesh(&path, &mesh).unwrap();
            let loaded = load_mesh(&path).unwrap();
            assert_eq!(loaded.mesh, mesh, "{name}");
            assert!(loaded.mesh.materials.is_empty() && loaded.warnings.is_empty());
        }
    }
}

#[test]
fn node_transforms_apply_to_positions_and_normals() {
    let nodes = r#"[{"translation":[1,2,3],"children":[1]},{"mesh":0,"scale":[2,4,1]}]"#;
    let mesh = load_text(&with_nodes(&triangle(), "[0]", nodes))
        .unwrap()
        .mesh;
    let expected = [
        Vec3::new(1.0, 2.0, 3.0),
        Vec3::new(3.0, 2.0, 3.0),
        Vec3::new(1.0, 6.0, 3.0),
    ];
    assert_eq!(mesh.positions, expected);
    let normal = Vec3::new(0.5, 0.25, 0.0).normalize();
    assert!(
        mesh.normals.iter().all(|n| (*n - normal).length() < 1e-6),
        "{:?}",
        mesh.normals
    );
    assert_eq!(mesh.indices, vec![[0, 1, 2]]);
}

#[test]
fn mirroring_transform_flips_the_winding() {
    let nodes = r#"[{"mesh":0,"scale":[-1,1,1]}]"#;
    let mesh = load_text(&with_nodes(&triangle(), "[0]", nodes))
        .unwrap()
        .mesh;
    assert_eq!(mesh.indices, vec![[0, 2, 1]]);
    assert_eq!(mesh.positions[1], Vec3::new(-1.0, 0.0, 0.0));
}

#[test]
fn every_instance_in_the_scene_is_merged() {
    let nodes = r#"[{"mesh":0},{"mesh":0,"translation":[0,0,5]},{"mesh":0,"translation":[9,9,9]}]"#;
    let mesh = load_text(&with_nodes(&quad(), "[0,1]", nodes))
        .unwrap()
        .mesh;
    assert_eq!(mesh.positions.len(), 8);
    assert_eq!(
        mesh.indices,
        vec![[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7]]
    );
    assert_eq!(mesh.positions[4], Vec3::new(0.0, 0.0, 5.0));
}

#[test]
fn without_a_scene_all_root_nodes_are_used() {
    let text = with_nodes(
        &quad(),
        "[0]",
        r#"[{"mesh":0,"children":[1]},{"mesh":0},{"mesh":0}]"#,
    );
    let text = text.replace(r#""scene":0,"scenes":[{"nodes":[0]}],"#, "");
    assert_eq!(load_text(&text).unwrap().mesh.indices.len(), 6);
    let text = text.replace(
        r#""nodes":[{"mesh":0,"children":[1]},{"mesh":0},{"mesh":0}],"#,
        "",
    );
    assert_eq!(load_text(&text).unwrap().mesh.indices.len(), 2);
}

#[test]
fn non_indexed_primitives_material_and_other_modes() {
    let text = text_of(&triangle());
    let prim = r#"{"attributes":{"POSITION":0,"NORMAL":1},"indices":2,"mode":4}"#;
    assert!(text.contains(prim));
    let lines = r#"{"attributes":{"POSITION":0},"indices":2,"mode":1}"#;
    let plain = r#"{"attributes":{"POSITION":0,"NORMAL":1},"mode":4,"material":0}"#;
    let text = text.replace(prim, &format!("{lines},{plain}")).replace(
        r#""buffers""#,
        r#""materials":[{"pbrMetallicRoughness":{"baseColorFactor":[0.5,0.25,1,0.8]}}],"buffers""#,
    );
    let loaded = load_text(&text).unwrap();
    assert_eq!(loaded.mesh.indices, vec![[0, 1, 2]]);
    let m = &loaded.mesh.materials[0];
    assert_eq!(
        (m.name.as_str(), m.color),
        ("material0", Vec3::new(0.5, 0.25, 1.0))
    );
    assert_eq!((m.ka, m.kd, m.ks, m.shininess), (1.0, 1.0, 0.5, 32.0));
    assert_eq!(loaded.mesh.face_materials, vec![0]);
}

#[test]
fn external_buffers_are_read_next_to_the_file() {
    let text = text_of(&quad());
    let start = text.find("data:").unwrap();
    let end = start + text[start..].find('"').unwrap();
    let payload = text[start..end].split_once(',').unwrap().1;
    let bin = crate::mesh::base64::decode(payload).unwrap();
    let external = format!("{}{}{}", &text[..start], "my%20data.bin", &text[end..]);
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("my data.bin"), bin).unwrap();
    std::fs::write(dir.path().join("m.gltf"), &external).unwrap();
    assert_eq!(load_mesh(&dir.path().join("m.gltf")).unwrap().mesh, quad());
    let err = load_err(&external);
    assert!(
        err.message
            .contains("cannot be read when loading from memory"),
        "{err}"
    );
    std::fs::remove_file(dir.path().join("my data.bin")).unwrap();
    let err = load_mesh(&dir.path().join("m.gltf")).err().unwrap();
    assert!(err.message.contains("buffer 0: cannot read"), "{err}");
}

#[test]
fn truncated_glb_is_reported() {
    let glb = encode_glb(&quad()).unwrap();
    let name = Path::new("t.glb");
    let err = load_mesh_bytes(&glb[..glb.len() - 10], MeshFormat::Glb, name)
        .err()
        .unwrap();
    assert!(err.message.contains("truncated GLB file"), "{err}");
    let err = load_mesh_bytes(&glb[..15], MeshFormat::Glb, name)
        .err()
        .unwrap();
    assert!(err.message.contains("truncated GLB file"), "{err}");
    let err = load_mesh_bytes(b"{}", MeshFormat::Glb, name).err().unwrap();
    assert!(err.message.contains("not a GLB file"), "{err}");
}

#[test]
fn counts_that_do_not_match_the_data_are_reported() {
    let text = text_of(&quad()).replace(r#""byteLength":72,"uri""#, r#""byteLength":76,"uri""#);
    let err = load_err(&text);
    assert!(
        err.message
            .contains("buffer 0 declares 76 bytes, but only 72 are present"),
        "{err}"
    );
    let text = text_of(&quad()).replace(
        r#""count":6,"type":"SCALAR""#,
        r#""count":5,"type":"SCALAR""#,
    );
    let err = load_err(&text);
    assert!(
        err.message
            .contains("5 indices do not make whole triangles"),
        "{err}"
    );
}

#[test]
fn billions_of_elements_are_refused_before_allocating() {
    let text = text_of(&quad()).replace(
        r#""count":4,"type":"VEC3""#,
        r#""count":3000000000,"type":"VEC3""#,
    );
    let err = load_err(&text);
    assert!(
        err.message.contains(
            "accessor 0: 3000000000 elements need 36000000000 bytes, but buffer view 0 has 48"
        ),
        "{err}"
    );
}

#[test]
fn index_out_of_range_is_reported() {
    let text = text_of(&quad()).replace(r#""count":4,"type":"VEC3""#, r#""count":3,"type":"VEC3""#);
    let err = load_err(&text);
    assert_eq!(
        err.to_string(),
        "t.gltf: mesh 0 primitive 0: index 3 is out of range: the primitive has 3 vertices"
    );
}

#[test]
fn non_finite_coordinates_name_the_vertex() {
    let mut mesh = quad();
    mesh.positions[2].x = f32::NAN;
    let text = String::from_utf8(encode_gltf(&mesh).unwrap()).unwrap();
    let err = load_err(&text);
    assert!(
        err.message.contains("vertex 2 has a non-finite coordinate"),
        "{err}"
    );
}

#[test]
fn meshes_without_triangles_are_empty() {
    let text = text_of(&quad()).replace(r#""mode":4"#, r#""mode":0"#);
    assert_eq!(load_err(&text).message, "mesh has no triangles");
}

#[test]
fn non_utf8_and_bad_json_name_the_line() {
    let text = text_of(&quad())
        .replacen('{', "{\n", 1)
        .replace("phong", "ph\u{1}ong");
    let bytes: Vec<u8> = text
        .bytes()
        .map(|b| if b == 1 { 0xff } else { b })
        .collect();
    let err = load_mesh_bytes(&bytes, MeshFormat::Gltf, Path::new("t.gltf"))
        .err()
        .unwrap();
    assert_eq!(err.line, Some(2));
    assert!(err.message.contains("not valid UTF-8"), "{err}");
    let err = load_err("{\n\"asset\": {\"version\": \"2.0\"},\n\"nodes\": [,]\n}");
    assert_eq!(err.line, Some(3));
    assert!(err.message.contains("invalid glTF JSON"), "{err}");
}

#[test]
fn invalid_documents_are_reported() {
    let text = text_of(&quad()).replace(r#""bufferView":0"#, r#""bufferView":7"#);
    assert!(load_err(&text).message.contains("invalid glTF"));
    let cyclic = with_nodes(
        &quad(),
        "[0]",
        r#"[{"mesh":0,"children":[1]},{"children":[0]}]"#,
    );
    let err = load_err(&cyclic);
    assert!(
        err.message.contains("cyclic") || err.message.contains("invalid glTF"),
        "{err}"
    );
    let sparse = text_of(&quad()).replace(
        r#""count":4,"type":"VEC3""#,
        r#""count":4,"type":"VEC3","sparse":{"count":1,"indices":{"bufferView":1,"componentType":5125},"values":{"bufferView":0}}"#,
    );
    let err = load_err(&sparse);
    assert!(
        err.message.contains("sparse accessors are not supported"),
        "{err}"
    );
}

#[test]
fn exponential_instancing_is_refused() {
    let chain: Vec<String> = (0..24)
        .map(|i| format!(r#"{{"mesh":0,"children":[{0},{0}]}}"#, i + 1))
        .chain([r#"{"mesh":0}"#.to_string()])
        .collect();
    let text = with_nodes(&quad(), "[0]", &format!("[{}]", chain.join(",")));
    let err = load_err(&text);
    assert!(
        err.message.contains("more than 100000 node instances"),
        "{err}"
    );
}

/// Regression (found by the proptest in `fuzz_tests.rs`): gltf-json's validation indexed the
/// accessor list unchecked and panicked when `POSITION` named an accessor that does not exist.
#[test]
fn regression_position_naming_a_missing_accessor_is_an_error() {
    let text = text_of(&quad()).replace(r#""POSITION":0"#, r#""POSITION":9"#);
    let err = load_err(&text);
    assert!(
        err.message.contains("POSITION refers to accessor 9"),
        "{err}"
    );
}

/// A triangle whose primitive uses material 0, with `materials`, `textures` and `images`
/// spliced into the document (and more top-level keys in `extra`).
fn with_material(materials: &str, textures: &str, images: &str, extra: &str) -> String {
    let text = text_of(&triangle());
    let prim = r#""indices":2,"mode":4}"#;
    assert!(text.contains(prim));
    text.replace(prim, r#""indices":2,"mode":4,"material":0}"#).replace(
        r#""buffers""#,
        &format!(
            r#""materials":{materials},"textures":{textures},"images":{images},{extra}"buffers""#
        ),
    )
}

#[test]
fn textures_we_cannot_read_are_warnings_and_required_extensions_errors() {
    let material = r#"[{"pbrMetallicRoughness":{"baseColorTexture":{"index":0}}}]"#;
    // A texture whose image comes only through an extension: no `source` at all.
    let text = with_material(
        material,
        r#"[{"extensions":{"EXT_texture_webp":{"source":0}}}]"#,
        r#"[{"uri":"tex.webp"}]"#,
        r#""extensionsUsed":["EXT_texture_webp"],"animations":[],"#,
    );
    let loaded = load_text(&text).unwrap();
    assert_eq!(loaded.mesh.materials.len(), 1);
    assert!(loaded.mesh.materials[0].texture.is_none());
    assert_eq!(loaded.warnings.len(), 1, "{:?}", loaded.warnings);
    assert!(
        loaded.warnings[0].contains("no image we can read"),
        "{:?}",
        loaded.warnings
    );
    // An external image that is not there (and, from memory, none can be read).
    let text = with_material(
        material,
        r#"[{"source":0}]"#,
        r#"[{"uri":"missing.png"}]"#,
        "",
    );
    let loaded = load_text(&text).unwrap();
    assert!(loaded.mesh.materials[0].texture.is_none());
    assert!(
        loaded.warnings[0].contains("image 0 (missing.png) not found"),
        "{:?}",
        loaded.warnings
    );
    // A required extension we cannot honour refuses the file.
    let text = with_material(
        "[{}]",
        "[]",
        "[]",
        r#""extensionsRequired":["KHR_draco_mesh_compression"],"#,
    );
    let err = load_err(&text);
    assert!(
        err.message
            .contains("requires extension KHR_draco_mesh_compression"),
        "{err}"
    );
}

#[test]
fn an_embedded_texture_and_its_sampler_are_read() {
    use crate::texture::{TextureImage, Wrap, encode_png};
    let image = TextureImage {
        source: "t".into(),
        width: 2,
        height: 1,
        texels: vec![[255, 0, 0], [0, 0, 255]],
    };
    let png = crate::mesh::base64::encode(&encode_png(&image));
    let text = with_material(
        r#"[{"name":"red","pbrMetallicRoughness":{"baseColorFactor":[0.5,0.5,0.5,1],"baseColorTexture":{"index":0}}}]"#,
        r#"[{"source":0,"sampler":0}]"#,
        &format!(r#"[{{"uri":"data:image/png;base64,{png}"}}]"#),
        r#""samplers":[{"wrapS":33071,"wrapT":33648}],"#,
    );
    let loaded = load_text(&text).unwrap();
    assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
    let m = &loaded.mesh.materials[0];
    assert_eq!((m.name.as_str(), m.color), ("red", Vec3::splat(0.5)));
    let t = m.texture.as_ref().unwrap();
    assert_eq!(t.image.texels, image.texels);
    assert_eq!(t.wrap, [Wrap::ClampToEdge, Wrap::MirroredRepeat]);
    // An accessor without a buffer view holds zeros (glTF 2.0): TEXCOORD_0 given so loads.
    let text = text.replace(
        r#""attributes":{"POSITION":0,"NORMAL":1}"#,
        r#""attributes":{"POSITION":0,"NORMAL":1,"TEXCOORD_0":3}"#,
    );
    let accessor = r#"{"componentType":5126,"count":3,"type":"VEC2"}"#;
    let end = text.rfind("]}").unwrap();
    let text = format!("{},{accessor}{}", &text[..end], &text[end..]);
    let loaded = load_text(&text).unwrap();
    // v = 1 − 0 in our bottom-left convention.
    assert_eq!(loaded.mesh.uvs, vec![glam::Vec2::new(0.0, 1.0); 3]);
}

/// A triangle document with two textured materials (material 0 samples by `TEXCOORD_{set0}`,
/// material 1 by the default set 0), the given primitives (`(material, [TEXCOORD_n sets])`,
/// each on the triangle's positions) and two coordinate sets in a second buffer:
/// `TEXCOORD_0` = `SET0`, `TEXCOORD_1` = `SET1` (glTF's top-left convention).
fn with_texcoord_sets(set0: u32, prims: &[(u32, &[u32])], nodes: &str) -> String {
    use crate::texture::{TextureImage, encode_png};
    let image = TextureImage {
        source: "t".into(),
        width: 2,
        height: 1,
        texels: vec![[255, 0, 0], [0, 0, 255]],
    };
    let png = crate::mesh::base64::encode(&encode_png(&image));
    let text = with_material(
        &format!(
            r#"[{{"name":"by_set","pbrMetallicRoughness":{{"baseColorTexture":{{"index":0,"texCoord":{set0}}}}}}},
               {{"name":"by_0","pbrMetallicRoughness":{{"baseColorTexture":{{"index":0}}}}}}]"#
        ),
        r#"[{"source":0}]"#,
        &format!(r#"[{{"uri":"data:image/png;base64,{png}"}}]"#),
        "",
    );
    let mut doc: serde_json::Value = serde_json::from_str(&text).unwrap();
    let bytes: Vec<u8> = SET0
        .iter()
        .chain(SET1.iter())
        .flatten()
        .flat_map(|x| x.to_le_bytes())
        .collect();
    let buffer = doc["buffers"].as_array().unwrap().len();
    doc["buffers"].as_array_mut().unwrap().push(serde_json::json!({
        "byteLength": bytes.len(),
        "uri": format!("data:application/octet-stream;base64,{}", crate::mesh::base64::encode(&bytes)),
    }));
    let view = doc["bufferViews"].as_array().unwrap().len();
    let first = doc["accessors"].as_array().unwrap().len();
    for (k, offset) in [0, 24].into_iter().enumerate() {
        doc["bufferViews"]
            .as_array_mut()
            .unwrap()
            .push(serde_json::json!({"buffer": buffer, "byteOffset": offset, "byteLength": 24}));
        doc["accessors"]
            .as_array_mut()
            .unwrap()
            .push(serde_json::json!({
                "bufferView": view + k, "componentType": 5126, "count": 3, "type": "VEC2",
            }));
    }
    let template = doc["meshes"][0]["primitives"][0].clone();
    let primitives: Vec<serde_json::Value> = prims
        .iter()
        .map(|&(material, sets)| {
            let mut prim = template.clone();
            prim["material"] = material.into();
            for &set in sets {
                prim["attributes"][format!("TEXCOORD_{set}")] = (first + set as usize).into();
            }
            prim
        })
        .collect();
    doc["meshes"][0]["primitives"] = primitives.into();
    doc["nodes"] = serde_json::from_str(nodes).unwrap();
    doc.to_string()
}

const SET0: [[f32; 2]; 3] = [[0.25, 0.0], [0.25, 0.5], [0.25, 1.0]];
const SET1: [[f32; 2]; 3] = [[0.75, 0.25], [0.75, 0.5], [0.75, 0.75]];

/// Our bottom-left convention: v = 1 − v.
fn flipped(set: [[f32; 2]; 3]) -> Vec<glam::Vec2> {
    set.iter()
        .map(|&[u, v]| glam::Vec2::new(u, 1.0 - v))
        .collect()
}

#[test]
fn each_primitive_reads_the_texcoord_set_its_texture_names() {
    // Primitive 0's material samples by TEXCOORD_1, primitive 1's by TEXCOORD_0; both have both.
    let text = with_texcoord_sets(1, &[(0, &[0, 1]), (1, &[0, 1])], r#"[{"mesh":0}]"#);
    let loaded = load_text(&text).unwrap();
    assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
    let mesh = &loaded.mesh;
    assert_eq!(mesh.face_materials, vec![0, 1]);
    assert_eq!(mesh.uvs[..3], flipped(SET1)[..]);
    assert_eq!(mesh.uvs[3..], flipped(SET0)[..]);
    // Sampled by set 1, primitive 0 is blue (u = 0.75: the right texel); set 0 would be red.
    let texture = mesh.materials[0].texture.as_ref().unwrap();
    let texel = |uv: glam::Vec2| {
        let x = ((uv.x * texture.image.width as f32) as usize).min(1);
        texture.image.texels[x]
    };
    assert!(mesh.uvs[..3].iter().all(|&uv| texel(uv) == [0, 0, 255]));
    assert!(mesh.uvs[3..].iter().all(|&uv| texel(uv) == [255, 0, 0]));
    // The set a texture names is read even where the primitive has no TEXCOORD_0.
    let text = with_texcoord_sets(1, &[(0, &[1])], r#"[{"mesh":0}]"#);
    let loaded = load_text(&text).unwrap();
    assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
    assert_eq!(loaded.mesh.uvs, flipped(SET1));
}

#[test]
fn a_missing_texcoord_set_warns_once_and_falls_back() {
    // TEXCOORD_2 is named but absent: TEXCOORD_0 is read, with one warning for a mesh
    // instanced twice.
    let nodes = r#"[{"mesh":0},{"mesh":0,"translation":[0,0,1]}]"#;
    let text = with_texcoord_sets(2, &[(0, &[0, 1])], nodes).replace(
        r#""scenes":[{"nodes":[0]}]"#,
        r#""scenes":[{"nodes":[0,1]}]"#,
    );
    let loaded = load_text(&text).unwrap();
    assert_eq!(loaded.mesh.indices.len(), 2);
    assert_eq!(loaded.mesh.uvs[..3], flipped(SET0)[..]);
    assert_eq!(loaded.mesh.uvs[3..], flipped(SET0)[..]);
    assert_eq!(
        loaded.warnings,
        vec![
            "warning: t.gltf: mesh 0 primitive 0: material 'by_set' samples its texture by TEXCOORD_2, which the \
             primitive does not have; TEXCOORD_0 is used instead"
        ],
    );
    // Named TEXCOORD_1, with no coordinates at all: zeros, and the warning says so.
    let text = with_texcoord_sets(1, &[(0, &[]), (1, &[0])], r#"[{"mesh":0}]"#);
    let loaded = load_text(&text).unwrap();
    assert_eq!(loaded.mesh.uvs[..3], [glam::Vec2::ZERO; 3]);
    assert_eq!(loaded.mesh.uvs[3..], flipped(SET0)[..]);
    assert_eq!(loaded.warnings.len(), 1, "{:?}", loaded.warnings);
    assert!(
        loaded.warnings[0].contains(
            "TEXCOORD_1, which the primitive does not have; it has no texture coordinates"
        ),
        "{:?}",
        loaded.warnings
    );
}
