//! glTF binary data: the GLB container, buffers (GLB chunk, data URI, external file) and
//! accessors, all read with bounds checks of our own (the `gltf` crate's readers assume
//! well-formed input).

use std::borrow::Cow;

use glam::{Vec2, Vec3};
use gltf::accessor::{DataType, Dimensions};

use crate::mesh::text::shorten;
use crate::mesh::{Failure, Parsed, Source, base64};

/// Size of the GLB file header.
const GLB_HEADER: usize = 12;
/// Size of a GLB chunk header.
const CHUNK_HEADER: usize = 8;

/// The little-endian `u32` at `at`, if the bytes are there.
fn u32_at(bytes: &[u8], at: usize) -> Option<u32> {
    let b: [u8; 4] = bytes.get(at..at.checked_add(4)?)?.try_into().ok()?;
    Some(u32::from_le_bytes(b))
}

/// Splits a GLB file into its JSON chunk and optional BIN chunk.
pub(super) fn split_glb(bytes: &[u8]) -> Parsed<(&[u8], Option<&[u8]>)> {
    let truncated = |what: String| Failure::msg(format!("truncated GLB file: {what}"));
    if bytes.len() < GLB_HEADER + CHUNK_HEADER {
        return Err(truncated(format!(
            "{} bytes, a GLB needs at least 20",
            bytes.len()
        )));
    }
    let version = u32_at(bytes, 4).unwrap_or(0);
    if version != 2 {
        return Err(Failure::msg(format!(
            "unsupported GLB version {version} (expected 2)"
        )));
    }
    let length = u32_at(bytes, 8).unwrap_or(0) as usize;
    if length > bytes.len() {
        return Err(truncated(format!(
            "the header says {length} bytes, the file has {}",
            bytes.len()
        )));
    }
    if length != bytes.len() {
        return Err(Failure::msg(format!(
            "GLB header says {length} bytes, but the file has {}",
            bytes.len()
        )));
    }
    let (json, rest) = chunk(bytes, GLB_HEADER, b"JSON")?;
    let json = json.ok_or_else(|| Failure::msg("the first GLB chunk must be JSON"))?;
    let bin = if rest < bytes.len() {
        chunk(bytes, rest, b"BIN\0")?.0
    } else {
        None
    };
    Ok((json, bin))
}

/// The chunk at `at` if its type is `kind` (else `None`), and the offset after it.
fn chunk<'a>(bytes: &'a [u8], at: usize, kind: &[u8; 4]) -> Parsed<(Option<&'a [u8]>, usize)> {
    let (Some(len), Some(ty)) = (u32_at(bytes, at), bytes.get(at + 4..at + CHUNK_HEADER)) else {
        return Err(Failure::msg("truncated GLB file: incomplete chunk header"));
    };
    let start = at + CHUNK_HEADER;
    let end = start.saturating_add(len as usize);
    if end > bytes.len() {
        return Err(Failure::msg(format!(
            "truncated GLB file: a chunk of {len} bytes starts at byte {start}, the file has {}",
            bytes.len()
        )));
    }
    Ok(((ty == kind).then(|| &bytes[start..end]), end))
}

/// The data of every buffer, in index order, each cut to its declared `byteLength`.
pub(super) fn load_buffers<'a>(
    doc: &gltf::Document,
    blob: Option<&'a [u8]>,
    source: Source<'_>,
) -> Parsed<Vec<Cow<'a, [u8]>>> {
    let mut buffers = Vec::new();
    for buffer in doc.buffers() {
        let i = buffer.index();
        let data: Cow<'a, [u8]> = match buffer.source() {
            gltf::buffer::Source::Bin => Cow::Borrowed(blob.ok_or_else(|| {
                Failure::msg(format!(
                    "buffer {i} refers to the GLB binary chunk, but there is none"
                ))
            })?),
            gltf::buffer::Source::Uri(uri) => Cow::Owned(load_uri(uri, i, source)?),
        };
        if data.len() < buffer.length() {
            return Err(Failure::msg(format!(
                "buffer {i} declares {} bytes, but only {} are present",
                buffer.length(),
                data.len()
            )));
        }
        buffers.push(match data {
            Cow::Borrowed(b) => Cow::Borrowed(&b[..buffer.length()]),
            Cow::Owned(mut v) => {
                v.truncate(buffer.length());
                Cow::Owned(v)
            }
        });
    }
    Ok(buffers)
}

/// The bytes of a buffer URI: a base64 data URI or a file relative to the glTF file.
fn load_uri(uri: &str, i: usize, source: Source<'_>) -> Parsed<Vec<u8>> {
    let fail = |what: &str| Failure::msg(format!("buffer {i}: {what}"));
    if let Some(rest) = uri.strip_prefix("data:") {
        let Some((meta, payload)) = rest.split_once(',') else {
            return Err(fail("malformed data URI (no ',')"));
        };
        if !meta.ends_with(";base64") {
            return Err(fail("only base64 data URIs are supported"));
        }
        return base64::decode(payload).ok_or_else(|| fail("invalid base64 in data URI"));
    }
    if uri.contains("://") {
        return Err(fail(&format!("unsupported URI '{}'", shorten(uri))));
    }
    let Some(dir) = source.dir else {
        let what = format!(
            "external file '{}' cannot be read when loading from memory",
            shorten(uri)
        );
        return Err(fail(&what));
    };
    let path = dir.join(percent_decode(uri));
    std::fs::read(&path).map_err(|e| fail(&format!("cannot read '{}': {e}", path.display())))
}

/// Decodes `%XX` escapes of a relative URI (invalid escapes are kept as they are).
fn percent_decode(uri: &str) -> String {
    let bytes = uri.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        let hex = bytes
            .get(i + 1..i + 3)
            .and_then(|h| std::str::from_utf8(h).ok());
        match (bytes[i], hex.and_then(|h| u8::from_str_radix(h, 16).ok())) {
            (b'%', Some(v)) => {
                out.push(v);
                i += 3;
            }
            (b, _) => {
                out.push(b);
                i += 1;
            }
        }
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// The bytes of a buffer view, or what is wrong with its bounds.
fn view_bytes<'b>(
    view: &gltf::buffer::View<'_>,
    buffers: &'b [Cow<'_, [u8]>],
) -> Result<&'b [u8], String> {
    let b = view.buffer().index();
    let buffer = buffers.get(b).map_or(&[][..], |c| &c[..]);
    let (start, len) = (view.offset(), view.length());
    let end = start.checked_add(len).filter(|&end| end <= buffer.len());
    end.map(|end| &buffer[start..end]).ok_or_else(|| {
        format!(
            "buffer view {} (offset {start}, {len} bytes) lies outside buffer {b} ({} bytes)",
            view.index(),
            buffer.len()
        )
    })
}

/// Most elements of an accessor without a buffer view (all zeros) accepted.
const MAX_ZERO_ELEMENTS: usize = 50_000_000;

/// The bytes of every element of `acc` (each `size` long), after all bounds checks.
fn elements<'b>(
    acc: &gltf::Accessor<'_>,
    size: usize,
    buffers: &'b [Cow<'_, [u8]>],
) -> Parsed<Vec<&'b [u8]>> {
    let i = acc.index();
    let fail = |what: String| Failure::msg(format!("accessor {i}: {what}"));
    if acc.sparse().is_some() {
        return Err(fail("sparse accessors are not supported".into()));
    }
    let Some(view) = acc.view() else {
        // glTF 2.0 §3.6.2.4: an accessor without a buffer view holds zeros.
        static ZEROS: [u8; 16] = [0; 16];
        if acc.count() > MAX_ZERO_ELEMENTS || size > ZEROS.len() {
            return Err(fail(format!(
                "{} elements without a buffer view",
                acc.count()
            )));
        }
        return Ok(vec![&ZEROS[..size]; acc.count()]);
    };
    let count = acc.count();
    let stride = view.stride().unwrap_or(size);
    if stride < size {
        return Err(fail(format!(
            "byte stride {stride} is smaller than its elements ({size})"
        )));
    }
    let data = view_bytes(&view, buffers).map_err(fail)?;
    let len = data.len();
    let need = match count.checked_sub(1) {
        None => return Ok(Vec::new()),
        Some(last) => last
            .checked_mul(stride)
            .and_then(|n| n.checked_add(acc.offset()))
            .and_then(|n| n.checked_add(size)),
    };
    if need.is_none_or(|need| need > len) {
        let need = need.map_or("too many".to_string(), |n| n.to_string());
        return Err(fail(format!(
            "{count} elements need {need} bytes, but buffer view {} has {len}",
            view.index()
        )));
    }
    let data = &data[acc.offset()..];
    Ok((0..count)
        .map(|k| &data[k * stride..k * stride + size])
        .collect())
}

/// A `VEC3`/`FLOAT` accessor (positions, normals); `what` names it in messages.
pub(super) fn read_vec3(
    acc: &gltf::Accessor<'_>,
    buffers: &[Cow<'_, [u8]>],
    what: &str,
) -> Parsed<Vec<Vec3>> {
    if acc.data_type() != DataType::F32 || acc.dimensions() != Dimensions::Vec3 {
        return Err(Failure::msg(format!(
            "accessor {} ({what}) must be VEC3 of FLOAT, found {:?} of {:?}",
            acc.index(),
            acc.dimensions(),
            acc.data_type()
        )));
    }
    let float = |b: &[u8]| f32::from_le_bytes([b[0], b[1], b[2], b[3]]);
    let items = elements(acc, 12, buffers)?;
    Ok(items
        .iter()
        .map(|e| Vec3::new(float(&e[0..4]), float(&e[4..8]), float(&e[8..12])))
        .collect())
}

/// A `TEXCOORD_n` accessor (`VEC2` of float, or of normalised unsigned byte or short), with v
/// turned to SPEC §6's bottom-left origin (`v = 1 − v_glTF`).
pub(super) fn read_texcoords(
    acc: &gltf::Accessor<'_>,
    buffers: &[Cow<'_, [u8]>],
) -> Parsed<Vec<Vec2>> {
    let size = match (acc.dimensions(), acc.data_type(), acc.normalized()) {
        (Dimensions::Vec2, DataType::F32, _) => 8,
        (Dimensions::Vec2, DataType::U16, true) => 4,
        (Dimensions::Vec2, DataType::U8, true) => 2,
        (d, t, _) => {
            return Err(Failure::msg(format!(
                "accessor {} (TEXCOORD) must be VEC2 of FLOAT or of normalised UNSIGNED_BYTE or \
                 UNSIGNED_SHORT, found {d:?} of {t:?}",
                acc.index()
            )));
        }
    };
    let items = elements(acc, size, buffers)?;
    let uv = |e: &[u8]| -> [f32; 2] {
        match size {
            8 => [
                f32::from_le_bytes([e[0], e[1], e[2], e[3]]),
                f32::from_le_bytes([e[4], e[5], e[6], e[7]]),
            ],
            4 => [0, 2].map(|k| f32::from(u16::from_le_bytes([e[k], e[k + 1]])) / 65535.0),
            _ => [0, 1].map(|k| f32::from(e[k]) / 255.0),
        }
    };
    Ok(items
        .iter()
        .map(|e| {
            let [u, v] = uv(e);
            Vec2::new(u, 1.0 - v)
        })
        .collect())
}

/// The encoded bytes of an image: its buffer view, a data URI, or a file beside the glTF
/// file; `Ok(None)` when it cannot be had (an external file that is missing, or a load from
/// memory), which is a warning, not an error.
pub(super) fn image_bytes(
    image: &gltf::Image<'_>,
    buffers: &[Cow<'_, [u8]>],
    source: Source<'_>,
) -> Parsed<Option<Vec<u8>>> {
    let i = image.index();
    match image.source() {
        gltf::image::Source::View { view, .. } => view_bytes(&view, buffers)
            .map(|b| Some(b.to_vec()))
            .map_err(|e| Failure::msg(format!("image {i}: {e}"))),
        gltf::image::Source::Uri { uri, .. } => {
            if uri.starts_with("data:") {
                return load_uri(uri, i, source).map(Some).map_err(|mut f| {
                    f.message = f.message.replacen("buffer", "image", 1);
                    f
                });
            }
            if uri.contains("://") {
                return Ok(None);
            }
            let Some(dir) = source.dir else {
                return Ok(None);
            };
            Ok(std::fs::read(dir.join(percent_decode(uri))).ok())
        }
    }
}

/// A `SCALAR` index accessor of unsigned byte, short or int.
pub(super) fn read_indices(
    acc: &gltf::Accessor<'_>,
    buffers: &[Cow<'_, [u8]>],
) -> Parsed<Vec<u32>> {
    let size = match (acc.dimensions(), acc.data_type()) {
        (Dimensions::Scalar, DataType::U8) => 1,
        (Dimensions::Scalar, DataType::U16) => 2,
        (Dimensions::Scalar, DataType::U32) => 4,
        (d, t) => {
            return Err(Failure::msg(format!(
                "accessor {} (indices) must be SCALAR of an unsigned integer type, found {d:?} of {t:?}",
                acc.index()
            )));
        }
    };
    let items = elements(acc, size, buffers)?;
    Ok(items
        .iter()
        .map(|e| match e {
            [a] => u32::from(*a),
            [a, b] => u32::from(u16::from_le_bytes([*a, *b])),
            [a, b, c, d] => u32::from_le_bytes([*a, *b, *c, *d]),
            _ => 0,
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percent_escapes_are_decoded() {
        assert_eq!(percent_decode("my%20mesh.bin"), "my mesh.bin");
        assert_eq!(percent_decode("100%"), "100%");
        assert_eq!(percent_decode("%zz"), "%zz");
    }

    #[test]
    fn glb_containers_are_checked() {
        let mut glb = b"glTF".to_vec();
        glb.extend_from_slice(&2u32.to_le_bytes());
        glb.extend_from_slice(&28u32.to_le_bytes());
        glb.extend_from_slice(&8u32.to_le_bytes());
        glb.extend_from_slice(b"JSON{}      ");
        let (json, bin) = split_glb(&glb).unwrap();
        assert_eq!(json, b"{}      ");
        assert!(bin.is_none());
        let err = split_glb(&glb[..27]).unwrap_err();
        assert!(err.message.contains("truncated GLB file"), "{err:?}");
        glb[12..16].copy_from_slice(&9u32.to_le_bytes());
        let err = split_glb(&glb).unwrap_err();
        assert!(err.message.contains("a chunk of 9 bytes"), "{err:?}");
        glb[4] = 1;
        assert!(split_glb(&glb).unwrap_err().message.contains("version 1"));
    }
}
