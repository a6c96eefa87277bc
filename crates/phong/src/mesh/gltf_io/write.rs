//! glTF 2.0 writing: one mesh, one node, one buffer (data URI in `.gltf`, BIN chunk in `.glb`).

use crate::mesh::{Failure, Mesh, Parsed, base64};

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
    let bin = binary(mesh);
    let uri = format!(
        "data:application/octet-stream;base64,{}",
        base64::encode(&bin)
    );
    Ok(document(mesh, bin.len(), Some(&uri)).into_bytes())
}

/// A `.glb` file: header, JSON chunk (space padded), BIN chunk.
pub(crate) fn encode_glb(mesh: &Mesh) -> Parsed<Vec<u8>> {
    let bin = binary(mesh);
    let mut json = document(mesh, bin.len(), None).into_bytes();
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

/// Positions, then normals (if any), then `u32` indices; every part is 4-byte aligned.
fn binary(mesh: &Mesh) -> Vec<u8> {
    let floats = mesh
        .positions
        .iter()
        .chain(&mesh.normals)
        .flat_map(|v| v.to_array());
    let mut out: Vec<u8> = floats.flat_map(f32::to_le_bytes).collect();
    out.extend(mesh.indices.iter().flatten().flat_map(|i| i.to_le_bytes()));
    out
}

/// The JSON document; `uri` is the buffer's data URI (none for GLB).
fn document(mesh: &Mesh, bin_len: usize, uri: Option<&str>) -> String {
    let n = mesh.positions.len();
    let t = mesh.indices.len();
    let lo = mesh
        .positions
        .iter()
        .fold(mesh.positions[0], |a, &p| a.min(p));
    let hi = mesh
        .positions
        .iter()
        .fold(mesh.positions[0], |a, &p| a.max(p));
    let has_normals = !mesh.normals.is_empty();
    let index_offset = if has_normals { 24 * n } else { 12 * n };
    let mut views = vec![view(0, 12 * n, ARRAY_BUFFER)];
    let mut accessors = vec![format!(
        r#"{{"bufferView":0,"componentType":{FLOAT},"count":{n},"type":"VEC3","min":[{},{},{}],"max":[{},{},{}]}}"#,
        lo.x, lo.y, lo.z, hi.x, hi.y, hi.z
    )];
    let mut attributes = String::from(r#""POSITION":0"#);
    if has_normals {
        views.push(view(12 * n, 12 * n, ARRAY_BUFFER));
        accessors.push(format!(
            r#"{{"bufferView":1,"componentType":{FLOAT},"count":{n},"type":"VEC3"}}"#
        ));
        attributes += r#","NORMAL":1"#;
    }
    let index_view = views.len();
    views.push(view(index_offset, 12 * t, ELEMENT_ARRAY_BUFFER));
    accessors.push(format!(
        r#"{{"bufferView":{index_view},"componentType":{UNSIGNED_INT},"count":{},"type":"SCALAR"}}"#,
        3 * t
    ));
    let index_accessor = accessors.len() - 1;
    let uri = uri.map_or(String::new(), |u| format!(r#","uri":"{u}""#));
    format!(
        r#"{{"asset":{{"version":"2.0","generator":"phong"}},"scene":0,"scenes":[{{"nodes":[0]}}],"nodes":[{{"mesh":0}}],"meshes":[{{"primitives":[{{"attributes":{{{attributes}}},"indices":{index_accessor},"mode":4}}]}}],"buffers":[{{"byteLength":{bin_len}{uri}}}],"bufferViews":[{}],"accessors":[{}]}}"#,
        views.join(","),
        accessors.join(",")
    )
}

/// A buffer view of buffer 0.
fn view(offset: usize, len: usize, target: u32) -> String {
    format!(r#"{{"buffer":0,"byteOffset":{offset},"byteLength":{len},"target":{target}}}"#)
}
