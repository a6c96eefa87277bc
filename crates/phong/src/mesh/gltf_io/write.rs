//! glTF 2.0 writing: one mesh, one node, one buffer (data URI in `.gltf`, BIN chunk in `.glb`).
//!
//! The buffer holds positions, normals and `TEXCOORD_0` (where the mesh has them), the indices
//! of each primitive and the materials' textures as PNG images. A primitive is a run of
//! consecutive faces with one material, so the faces keep their order (and their submission
//! rank). Materials are written as glTF reads back into SPEC §6: `baseColorFactor = kd·Cd`,
//! the texture as `baseColorTexture` with its wrap; `ka`, `ks`, `Cs` and the shininess have no
//! place in glTF's core material and are not written.

use crate::mesh::{Failure, Mesh, NO_MATERIAL, Parsed, base64};
use crate::texture::{Wrap, encode_png};
use serde_json::{Value, json};
use std::sync::Arc;

/// `componentType` of `FLOAT`.
const FLOAT: u32 = 5126;
/// `componentType` of `UNSIGNED_INT`.
const UNSIGNED_INT: u32 = 5125;
/// `target` of vertex attribute views.
const ARRAY_BUFFER: u32 = 34962;
/// `target` of index views.
const ELEMENT_ARRAY_BUFFER: u32 = 34963;

/// A `.gltf` document with the buffer embedded as a base64 data URI.
pub(crate) fn encode_gltf(mesh: &Mesh) -> Parsed<Vec<u8>> {
    let mut layout = Layout::new(mesh);
    let uri = format!(
        "data:application/octet-stream;base64,{}",
        base64::encode(&layout.bin)
    );
    layout.doc["buffers"] = json!([{"byteLength": layout.bin.len(), "uri": uri}]);
    Ok(layout.doc.to_string().into_bytes())
}

/// A `.glb` file: header, JSON chunk (space padded), BIN chunk.
pub(crate) fn encode_glb(mesh: &Mesh) -> Parsed<Vec<u8>> {
    let mut layout = Layout::new(mesh);
    layout.doc["buffers"] = json!([{"byteLength": layout.bin.len()}]);
    let bin = layout.bin;
    let mut json = layout.doc.to_string().into_bytes();
    json.resize(json.len().next_multiple_of(4), b' ');
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let total = u32::try_from(total).map_err(|_| Failure::msg("mesh too large for GLB (4 GiB)"))?;
    let mut out = Vec::with_capacity(total as usize);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&total.to_le_bytes());
    out.extend_from_slice(&(json.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&json);
    out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&bin);
    Ok(out)
}

/// The document (without `buffers`) and its buffer.
struct Layout {
    doc: Value,
    bin: Vec<u8>,
    views: Vec<Value>,
    accessors: Vec<Value>,
}

impl Layout {
    fn new(mesh: &Mesh) -> Layout {
        let mut l = Layout {
            doc: json!({}),
            bin: Vec::new(),
            views: Vec::new(),
            accessors: Vec::new(),
        };
        let n = mesh.positions.len();
        let lo = (mesh.positions.iter()).fold(mesh.positions[0], |a, &p| a.min(p));
        let hi = (mesh.positions.iter()).fold(mesh.positions[0], |a, &p| a.max(p));
        let floats = |v: &mut Vec<u8>, values: &mut dyn Iterator<Item = f32>| {
            v.extend(values.flat_map(f32::to_le_bytes));
        };
        let mut bytes = Vec::new();
        floats(
            &mut bytes,
            &mut mesh.positions.iter().flat_map(|p| p.to_array()),
        );
        let position = l.push_accessor(&bytes, ARRAY_BUFFER, n, "VEC3", FLOAT);
        l.accessors[position]["min"] = json!(lo.to_array());
        l.accessors[position]["max"] = json!(hi.to_array());
        let mut attributes = json!({"POSITION": position});
        if !mesh.normals.is_empty() {
            bytes.clear();
            floats(
                &mut bytes,
                &mut mesh.normals.iter().flat_map(|p| p.to_array()),
            );
            attributes["NORMAL"] = json!(l.push_accessor(&bytes, ARRAY_BUFFER, n, "VEC3", FLOAT));
        }
        if !mesh.uvs.is_empty() {
            bytes.clear();
            // glTF's origin is the image's top-left.
            floats(
                &mut bytes,
                &mut mesh.uvs.iter().flat_map(|uv| [uv.x, 1.0 - uv.y]),
            );
            attributes["TEXCOORD_0"] =
                json!(l.push_accessor(&bytes, ARRAY_BUFFER, n, "VEC2", FLOAT));
        }
        let mut primitives = Vec::new();
        let mut start = 0;
        while start < mesh.indices.len() {
            let material = mesh
                .face_materials
                .get(start)
                .copied()
                .unwrap_or(NO_MATERIAL);
            let mut end = start + 1;
            while end < mesh.indices.len()
                && mesh.face_materials.get(end).copied().unwrap_or(NO_MATERIAL) == material
            {
                end += 1;
            }
            bytes.clear();
            bytes.extend(
                mesh.indices[start..end]
                    .iter()
                    .flatten()
                    .flat_map(|i| i.to_le_bytes()),
            );
            let count = 3 * (end - start);
            let indices =
                l.push_accessor(&bytes, ELEMENT_ARRAY_BUFFER, count, "SCALAR", UNSIGNED_INT);
            let mut primitive = json!({"attributes": attributes, "indices": indices, "mode": 4});
            if material != NO_MATERIAL {
                primitive["material"] = json!(material);
            }
            primitives.push(primitive);
            start = end;
        }
        let (materials, textures, images, samplers) = l.materials(mesh);
        // (Keys in this order; `buffers` is filled in by the caller.)
        l.doc = json!({
            "asset": {"version": "2.0", "generator": "phong"},
            "scene": 0,
            "scenes": [{"nodes": [0]}],
            "nodes": [{"mesh": 0}],
            "meshes": [{"primitives": primitives}],
        });
        for (key, list) in [
            ("materials", materials),
            ("textures", textures),
            ("images", images),
            ("samplers", samplers),
        ] {
            if !list.is_empty() {
                l.doc[key] = Value::Array(list);
            }
        }
        l.doc["buffers"] = Value::Null;
        l.doc["bufferViews"] = Value::Array(std::mem::take(&mut l.views));
        l.doc["accessors"] = Value::Array(std::mem::take(&mut l.accessors));
        l
    }

    /// Appends `data` (4-byte aligned) as a buffer view; its index.
    fn push_view(&mut self, data: &[u8], target: Option<u32>) -> usize {
        self.bin.resize(self.bin.len().next_multiple_of(4), 0);
        let mut view = json!({"buffer": 0, "byteOffset": self.bin.len(), "byteLength": data.len()});
        if let Some(target) = target {
            view["target"] = json!(target);
        }
        self.bin.extend_from_slice(data);
        self.views.push(view);
        self.views.len() - 1
    }

    /// Appends `data` as a view and an accessor over it; the accessor's index.
    fn push_accessor(
        &mut self,
        data: &[u8],
        target: u32,
        count: usize,
        ty: &str,
        component: u32,
    ) -> usize {
        let view = self.push_view(data, Some(target));
        self.accessors.push(json!({
            "bufferView": view, "componentType": component, "count": count, "type": ty
        }));
        self.accessors.len() - 1
    }

    /// The materials, textures, images (PNG views, each image once) and samplers.
    fn materials(&mut self, mesh: &Mesh) -> (Vec<Value>, Vec<Value>, Vec<Value>, Vec<Value>) {
        let (mut materials, mut textures, mut images, mut samplers) =
            (vec![], vec![], vec![], vec![]);
        let mut written: Vec<*const crate::texture::TextureImage> = Vec::new();
        for m in &mesh.materials {
            let c = m.color * m.kd;
            let mut pbr = json!({
                "baseColorFactor": [c.x, c.y, c.z, 1.0],
                "metallicFactor": 0.0,
                "roughnessFactor": 1.0,
            });
            if let Some(texture) = &m.texture {
                let key = Arc::as_ptr(&texture.image);
                let image = match written.iter().position(|&p| p == key) {
                    Some(i) => i,
                    None => {
                        let view = self.push_view(&encode_png(&texture.image), None);
                        images.push(json!({"bufferView": view, "mimeType": "image/png"}));
                        written.push(key);
                        images.len() - 1
                    }
                };
                let code = |w: Wrap| match w {
                    Wrap::Repeat => 10497,
                    Wrap::ClampToEdge => 33071,
                    Wrap::MirroredRepeat => 33648,
                };
                samplers
                    .push(json!({"wrapS": code(texture.wrap[0]), "wrapT": code(texture.wrap[1])}));
                textures.push(json!({"source": image, "sampler": samplers.len() - 1}));
                pbr["baseColorTexture"] = json!({"index": textures.len() - 1});
            }
            materials.push(json!({"name": m.name, "pbrMetallicRoughness": pbr}));
        }
        (materials, textures, images, samplers)
    }
}
