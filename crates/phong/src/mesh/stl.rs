//! STL reading (ascii and binary) and writing (binary).
//!
//! A small parser of its own rather than `stl_io`: `stl_io` reports no line numbers and
//! takes any file starting with `solid` for ascii, while many binary files start that way.
//! Here a file is binary when its size is exactly `84 + 50 × count`; otherwise it is ascii
//! when it starts with `solid` followed by `facet` or `endsolid`.
//!
//! STL stores separate triangles; exactly equal positions are welded into shared vertices
//! (`-0.0` equals `0.0`) so that normals can be smoothed and closed meshes recognised.
//! Facet normals are ignored.

use std::collections::HashMap;

use glam::Vec3;

use super::text::{Tokens, check_utf8, shorten};
use super::{Failure, Mesh, Parsed};

/// Size of the binary header plus the triangle count.
const BINARY_HEADER: usize = 84;
/// Size of one binary triangle record.
const RECORD: usize = 50;

/// Parses an STL file and welds its vertices.
pub(crate) fn load(bytes: &[u8]) -> Parsed<Mesh> {
    let soup = if looks_ascii(bytes) {
        read_ascii(bytes)?
    } else {
        read_binary(bytes)?
    };
    weld(&soup)
}

/// The triangle count of a binary header and the file size it implies.
fn binary_claim(bytes: &[u8]) -> Option<(u32, u64)> {
    let count: [u8; 4] = bytes.get(80..BINARY_HEADER)?.try_into().ok()?;
    let count = u32::from_le_bytes(count);
    Some((
        count,
        BINARY_HEADER as u64 + RECORD as u64 * u64::from(count),
    ))
}

/// Whether `bytes` should be read as ascii STL (see the module docs).
fn looks_ascii(bytes: &[u8]) -> bool {
    let start = bytes.trim_ascii_start();
    if !start.starts_with(b"solid") {
        return false;
    }
    if binary_claim(bytes).is_some_and(|(_, size)| size == bytes.len() as u64) {
        return false;
    }
    let head = String::from_utf8_lossy(&start[..start.len().min(1024)]);
    head.contains("facet") || head.contains("endsolid")
}

/// Reads a binary STL body into separate triangles.
fn read_binary(bytes: &[u8]) -> Parsed<Vec<[Vec3; 3]>> {
    let Some((count, size)) = binary_claim(bytes) else {
        return Err(Failure::msg(format!(
            "not an STL file: too short for a binary STL ({} bytes, the header alone takes 84) \
             and not ascii STL ('solid' followed by 'facet' or 'endsolid')",
            bytes.len()
        )));
    };
    if size != bytes.len() as u64 {
        let hint = if size > bytes.len() as u64 {
            " (truncated file?)"
        } else {
            ""
        };
        return Err(Failure::msg(format!(
            "binary STL header declares {count} triangles ({size} bytes), \
             but the file has {} bytes{hint}",
            bytes.len()
        )));
    }
    let mut soup = Vec::with_capacity(count as usize);
    for (f, record) in bytes[BINARY_HEADER..].chunks_exact(RECORD).enumerate() {
        let tri = binary_corners(record);
        if let Some(k) = tri.iter().position(|p| !p.is_finite()) {
            let message = format!(
                "vertex {} (facet {f}) has a non-finite coordinate",
                3 * f + k
            );
            return Err(Failure::msg(message));
        }
        soup.push(tri);
    }
    Ok(soup)
}

/// The three corners of a binary triangle record (after its facet normal).
fn binary_corners(record: &[u8]) -> [Vec3; 3] {
    let float = |at: usize| {
        let bytes = record.get(at..at + 4).and_then(|b| b.try_into().ok());
        f32::from_le_bytes(bytes.unwrap_or_default())
    };
    let corner = |k: usize| {
        let at = 12 + 12 * k;
        Vec3::new(float(at), float(at + 4), float(at + 8))
    };
    [corner(0), corner(1), corner(2)]
}

/// Reads an ascii STL file (one or more `solid ... endsolid` blocks).
fn read_ascii(bytes: &[u8]) -> Parsed<Vec<[Vec3; 3]>> {
    let text = check_utf8(bytes)?;
    let mut t = Tokens::new(text, 1);
    let mut soup = Vec::new();
    let mut solids = 0;
    loop {
        match t.next_token() {
            None if solids > 0 => return Ok(soup),
            Some("solid") => {
                t.skip_rest_of_line();
                read_solid(&mut t, &mut soup)?;
                solids += 1;
            }
            other => {
                let found = other.map_or("the end of the file".to_string(), |w| {
                    format!("'{}'", shorten(w))
                });
                return Err(Failure::at(
                    t.line(),
                    format!("expected 'solid', found {found}"),
                ));
            }
        }
    }
}

/// The facets of one solid, up to and including `endsolid [name]`.
fn read_solid(t: &mut Tokens<'_>, soup: &mut Vec<[Vec3; 3]>) -> Parsed<()> {
    loop {
        match t.expect_token("'facet' or 'endsolid'")? {
            "facet" => {
                let tri = read_facet(t, soup.len())?;
                soup.push(tri);
            }
            "endsolid" => {
                t.skip_rest_of_line();
                return Ok(());
            }
            other => {
                let other = shorten(other);
                let message = format!("expected 'facet' or 'endsolid', found '{other}'");
                return Err(Failure::at(t.line(), message));
            }
        }
    }
}

/// The next token must be `word`.
fn expect_word(t: &mut Tokens<'_>, word: &str) -> Parsed<()> {
    let token = t.expect_token(&format!("'{word}'"))?;
    if token == word {
        Ok(())
    } else {
        let token = shorten(token);
        Err(Failure::at(
            t.line(),
            format!("expected '{word}', found '{token}'"),
        ))
    }
}

/// One facet after its `facet` keyword; `f` is its number in the file.
fn read_facet(t: &mut Tokens<'_>, f: usize) -> Parsed<[Vec3; 3]> {
    expect_word(t, "normal")?;
    for _ in 0..3 {
        t.expect_number::<f32>("a facet normal component")?;
    }
    expect_word(t, "outer")?;
    expect_word(t, "loop")?;
    let mut tri = [Vec3::ZERO; 3];
    for (k, corner) in tri.iter_mut().enumerate() {
        expect_word(t, "vertex")?;
        let mut c = [0.0f32; 3];
        for v in &mut c {
            *v = t.expect_number("a vertex coordinate")?;
        }
        if !c.iter().all(|v| v.is_finite()) {
            let message = format!(
                "vertex {} (facet {f}) has a non-finite coordinate",
                3 * f + k
            );
            return Err(Failure::at(t.line(), message));
        }
        *corner = Vec3::from_array(c);
    }
    expect_word(t, "endloop")?;
    expect_word(t, "endfacet")?;
    Ok(tri)
}

/// Merges exactly equal positions into shared vertices, in order of first use.
fn weld(soup: &[[Vec3; 3]]) -> Parsed<Mesh> {
    if u32::try_from(soup.len().saturating_mul(3)).is_err() {
        return Err(Failure::msg("too many triangles for 32-bit indices"));
    }
    let mut ids: HashMap<[u32; 3], u32> = HashMap::with_capacity(soup.len() / 2 + 1);
    let mut mesh = Mesh::default();
    mesh.indices.reserve_exact(soup.len());
    for tri in soup {
        let mut t = [0u32; 3];
        for (slot, p) in t.iter_mut().zip(tri) {
            // Adding 0.0 turns -0.0 into 0.0, so both get the same key.
            let key = p.to_array().map(|c| (c + 0.0).to_bits());
            *slot = *ids.entry(key).or_insert_with(|| {
                mesh.positions.push(*p);
                (mesh.positions.len() - 1) as u32
            });
        }
        mesh.indices.push(t);
    }
    Ok(mesh)
}

/// Writes a binary STL with facet normals computed from the triangles.
pub(crate) fn encode(mesh: &Mesh) -> Parsed<Vec<u8>> {
    let count = u32::try_from(mesh.indices.len())
        .map_err(|_| Failure::msg("too many triangles for binary STL"))?;
    let mut out = Vec::with_capacity(BINARY_HEADER + RECORD * mesh.indices.len());
    let title = b"binary STL written by phong";
    out.extend_from_slice(title);
    out.resize(80, 0);
    out.extend_from_slice(&count.to_le_bytes());
    for t in &mesh.indices {
        let [a, b, c] = t.map(|i| mesh.positions[i as usize]);
        let normal = (b - a).cross(c - a).normalize_or_zero();
        for v in [normal, a, b, c] {
            v.to_array()
                .iter()
                .for_each(|x| out.extend_from_slice(&x.to_le_bytes()));
        }
        out.extend_from_slice(&[0, 0]);
    }
    Ok(out)
}

/// Writes an ascii STL (tests only).
#[cfg(test)]
pub(crate) fn encode_ascii(mesh: &Mesh) -> Vec<u8> {
    use std::fmt::Write as _;
    let mut out = String::from("solid phong test\n");
    for t in &mesh.indices {
        let [a, b, c] = t.map(|i| mesh.positions[i as usize]);
        let n = (b - a).cross(c - a).normalize_or_zero();
        let _ = writeln!(
            out,
            "  facet normal {} {} {}\n    outer loop",
            n.x, n.y, n.z
        );
        for p in [a, b, c] {
            let _ = writeln!(out, "      vertex {} {} {}", p.x, p.y, p.z);
        }
        out += "    endloop\n  endfacet\n";
    }
    out += "endsolid phong test\n";
    out.into_bytes()
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;
    use crate::mesh::test_support::{corners, cube};
    use crate::mesh::{MeshError, MeshFormat, load_mesh, load_mesh_bytes, mesh_info, save_mesh};

    fn load_err(bytes: &[u8]) -> MeshError {
        let result = load_mesh_bytes(bytes, MeshFormat::Stl, Path::new("t.stl"));
        result.err().expect("loading must fail")
    }

    #[test]
    fn binary_round_trip_welds_back_to_the_same_mesh() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("cube.stl");
        save_mesh(&path, &cube()).unwrap();
        let back = load_mesh(&path).unwrap().mesh;
        assert_eq!(back.positions.len(), 8);
        assert_eq!(corners(&back), corners(&cube()));
        assert!(back.normals.is_empty());
        assert!(mesh_info(&back).closed);
    }

    #[test]
    fn ascii_round_trip_welds_back_to_the_same_mesh() {
        let mesh = load(&encode_ascii(&cube())).unwrap();
        assert_eq!(mesh.positions.len(), 8);
        assert_eq!(corners(&mesh), corners(&cube()));
    }

    #[test]
    fn binary_file_with_solid_header_is_binary() {
        let mut bytes = encode(&cube()).unwrap();
        bytes[..20].copy_from_slice(b"solid facet endsolid");
        assert_eq!(load(&bytes).unwrap().indices.len(), 12);
    }

    #[test]
    fn negative_zero_welds_with_zero() {
        let soup = [
            [Vec3::ZERO, Vec3::X, Vec3::Y],
            [Vec3::new(-0.0, 0.0, -0.0), Vec3::Y, Vec3::Z],
        ];
        let mesh = weld(&soup).unwrap();
        assert_eq!(mesh.positions.len(), 4);
        assert_eq!(mesh.indices, vec![[0, 1, 2], [0, 2, 3]]);
    }

    #[test]
    fn truncated_and_mismatched_binary_files_are_reported() {
        let bytes = encode(&cube()).unwrap();
        let err = load_err(&bytes[..bytes.len() - 7]);
        assert_eq!(
            err.to_string(),
            "t.stl: binary STL header declares 12 triangles (684 bytes), but the file has 677 bytes (truncated file?)"
        );
        let mut longer = bytes.clone();
        longer.extend_from_slice(&[0; 50]);
        longer[80..84].copy_from_slice(&11u32.to_le_bytes());
        let err = load_err(&longer);
        assert!(
            err.message
                .contains("declares 11 triangles (634 bytes), but the file has 734 bytes"),
            "{err}"
        );
        let err = load_err(b"tiny");
        assert!(err.message.contains("too short for a binary STL"), "{err}");
    }

    #[test]
    fn billions_of_triangles_are_refused_before_allocating() {
        let mut bytes = encode(&cube()).unwrap();
        bytes[80..84].copy_from_slice(&u32::MAX.to_le_bytes());
        let err = load_err(&bytes);
        assert!(
            err.message
                .contains("declares 4294967295 triangles (214748364834 bytes)"),
            "{err}"
        );
    }

    #[test]
    fn truncated_ascii_file_is_reported() {
        let text = String::from_utf8(encode_ascii(&cube())).unwrap();
        let cut = &text[..text.len() - 40];
        let err = load_err(cut.as_bytes());
        assert!(err.message.contains("unexpected end of file"), "{err}");
        let no_end = text.replace("endsolid phong test\n", "");
        let err = load_err(no_end.as_bytes());
        assert_eq!(err.line, Some(86));
        assert!(
            err.message
                .contains("expected 'facet' or 'endsolid' (file truncated?)"),
            "{err}"
        );
    }

    #[test]
    fn ascii_syntax_errors_name_the_line() {
        let text = "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0\nendloop\n";
        let err = load_err(text.as_bytes());
        assert_eq!(
            err.to_string(),
            "t.stl:6: expected a vertex coordinate, found 'endloop'"
        );
        let text = "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nfacets\n";
        let err = load_err(text.as_bytes());
        assert_eq!(
            err.to_string(),
            "t.stl:9: expected 'facet' or 'endsolid', found 'facets'"
        );
    }

    #[test]
    fn non_finite_coordinates_name_the_vertex() {
        let mut mesh = cube();
        mesh.positions[5].z = f32::NEG_INFINITY;
        let first_use = mesh.indices.iter().flatten().position(|&i| i == 5).unwrap();
        let err = load_err(&encode(&mesh).unwrap());
        let expected = format!(
            "vertex {first_use} (facet {}) has a non-finite coordinate",
            first_use / 3
        );
        assert_eq!(err.message, expected);
        let err = load_err(&encode_ascii(&mesh));
        assert_eq!(err.message, expected);
        assert_eq!(err.line, Some(3 + 7 * (first_use / 3) + first_use % 3 + 1));
    }

    #[test]
    fn non_utf8_ascii_names_the_line() {
        let mut bytes = encode_ascii(&cube());
        let at = bytes.iter().position(|&b| b == b'v').unwrap();
        bytes[at] = 0xc3;
        let err = load_err(&bytes);
        assert_eq!(err.line, Some(4));
        assert!(err.message.contains("not valid UTF-8"), "{err}");
    }

    #[test]
    fn empty_files_have_no_triangles() {
        let err = load_err(b"solid empty\nendsolid empty\n");
        assert_eq!(err.message, "mesh has no triangles");
        let mut bytes = vec![0u8; 84];
        bytes[..6].copy_from_slice(b"hello!");
        let err = load_err(&bytes);
        assert_eq!(err.message, "mesh has no triangles");
    }
}
