//! Tests of the PLY reader and writer.

use std::path::Path;

use glam::Vec3;

use super::{encode, encode_ascii};
use crate::mesh::test_support::{cube, cube_with_normals};
use crate::mesh::{Mesh, MeshError, MeshFormat, load_mesh, load_mesh_bytes, save_mesh};

fn load(bytes: &[u8]) -> Result<Mesh, MeshError> {
    load_mesh_bytes(bytes, MeshFormat::Ply, Path::new("t.ply")).map(|l| l.mesh)
}

fn load_err(bytes: &[u8]) -> MeshError {
    load(bytes).expect_err("loading must fail")
}

/// A binary body writer in either byte order.
struct Body {
    big: bool,
    bytes: Vec<u8>,
}

impl Body {
    fn put<const N: usize>(&mut self, mut le: [u8; N]) -> &mut Self {
        if self.big {
            le.reverse();
        }
        self.bytes.extend_from_slice(&le);
        self
    }
    fn u8(&mut self, v: u8) -> &mut Self {
        self.put(v.to_le_bytes())
    }
    fn u16(&mut self, v: u16) -> &mut Self {
        self.put(v.to_le_bytes())
    }
    fn i16(&mut self, v: i16) -> &mut Self {
        self.put(v.to_le_bytes())
    }
    fn u32(&mut self, v: u32) -> &mut Self {
        self.put(v.to_le_bytes())
    }
    fn i32(&mut self, v: i32) -> &mut Self {
        self.put(v.to_le_bytes())
    }
    fn f32(&mut self, v: f32) -> &mut Self {
        self.put(v.to_le_bytes())
    }
    fn f64(&mut self, v: f64) -> &mut Self {
        self.put(v.to_le_bytes())
    }
}

const MIXED_HEADER: &str = "element material 1\nproperty list uchar float data\nproperty uchar id\n\
    element vertex 4\nproperty uchar red\nproperty double x\nproperty double y\nproperty double z\n\
    property list ushort short extra\nproperty float nx\nproperty float ny\nproperty float nz\n\
    element face 1\nproperty uint flags\nproperty list ushort uint vertex_index\n\
    property list uchar uchar more\nelement edge 2\nproperty int a\nproperty int b\nend_header\n";

/// A file with every kind of extra property and element, in the given byte order.
fn mixed_file(big: bool) -> Vec<u8> {
    let order = if big {
        "binary_big_endian"
    } else {
        "binary_little_endian"
    };
    let mut b = Body {
        big,
        bytes: Vec::new(),
    };
    b.u8(2).f32(0.5).f32(0.25).u8(7);
    let corners = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [0.0, 1.0, 0.0],
    ];
    for (i, c) in corners.iter().enumerate() {
        b.u8(255).f64(c[0]).f64(c[1]).f64(c[2]);
        b.u16(i as u16);
        for k in 0..i {
            b.i16(-(k as i16));
        }
        b.f32(0.0).f32(0.0).f32(1.0);
    }
    b.u32(99)
        .u16(4)
        .u32(0)
        .u32(1)
        .u32(2)
        .u32(3)
        .u8(2)
        .u8(9)
        .u8(9);
    b.i32(1).i32(2).i32(3).i32(4);
    let mut file = format!("ply\nformat {order} 1.0\n{MIXED_HEADER}").into_bytes();
    file.extend_from_slice(&b.bytes);
    file
}

fn check_mixed(mesh: &Mesh) {
    assert_eq!(mesh.positions.len(), 4);
    assert_eq!(mesh.positions[2], Vec3::new(1.0, 1.0, 0.0));
    assert_eq!(mesh.normals, vec![Vec3::Z; 4]);
    assert_eq!(mesh.indices, vec![[0, 1, 2], [0, 2, 3]]);
}

#[test]
fn binary_round_trip_is_exact() {
    let dir = tempfile::tempdir().unwrap();
    for mesh in [cube(), cube_with_normals()] {
        let path = dir.path().join("m.ply");
        save_mesh(&path, &mesh).unwrap();
        assert_eq!(load_mesh(&path).unwrap().mesh, mesh);
    }
}

#[test]
fn ascii_round_trip_is_exact() {
    for mesh in [cube(), cube_with_normals()] {
        assert_eq!(load(&encode_ascii(&mesh)).unwrap(), mesh);
    }
}

#[test]
fn extra_properties_and_elements_are_skipped_in_both_byte_orders() {
    check_mixed(&load(&mixed_file(false)).unwrap());
    check_mixed(&load(&mixed_file(true)).unwrap());
}

#[test]
fn ascii_with_extras_and_polygons() {
    let text = "ply\nformat ascii 1.0\ncomment x\nelement vertex 5\nproperty int8 flag\n\
        property float x\nproperty float y\nproperty list uchar int junk\nproperty float z\n\
        element face 2\nproperty list uint16 int32 vertex_indices\nproperty float q\n\
        element empty 0\nproperty float w\nend_header\n\
        1 0 0 2 7 7 0\n1 1 0 0 0\n1 1 1 0 0\n1 0 1 0 0\n1 0.5 2 0 0\n\
        5 0 1 2 3 4 0.5\n3\n0 1\n2\n1.5\n";
    let mesh = load(text.as_bytes()).unwrap();
    assert_eq!(mesh.positions.len(), 5);
    assert!(mesh.normals.is_empty());
    assert_eq!(
        mesh.indices,
        vec![[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 1, 2]]
    );
}

#[test]
#[ignore = "needs the shared meshes"]
fn shared_plys_load_with_documented_counts() {
    let dir = phong_testdata::shared_meshes();
    let mesh = load_mesh(&dir.join("bunny_1m.ply")).unwrap().mesh;
    assert_eq!(mesh.positions.len(), 603_266);
    assert_eq!(mesh.indices.len(), 1_206_528);
    let bunny = load_mesh(&dir.join("bunny.ply")).unwrap().mesh;
    assert_eq!(bunny.positions.len(), 37_706);
    // bunny_1m subdivides bunny: the original vertices come first.
    assert_eq!(&mesh.positions[..37_706], &bunny.positions[..]);
}

#[test]
fn truncated_binary_file_is_reported() {
    let bytes = encode(&cube()).unwrap();
    let err = load_err(&bytes[..bytes.len() - 5]);
    assert!(
        err.message
            .contains("truncated PLY file: the data ends inside face 11 of 12"),
        "{err}"
    );
    let err = load_err(&bytes[..bytes.len() - 200]);
    assert!(err.message.contains("need at least"), "{err}");
}

#[test]
fn counts_that_do_not_match_the_data_are_reported() {
    let mut bytes = encode(&cube()).unwrap();
    bytes.extend_from_slice(&[1, 2, 3, 4]);
    let err = load_err(&bytes);
    assert!(
        err.message
            .contains("4 bytes of unexpected data after the last element"),
        "{err}"
    );

    let text = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n\
        property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n\
        0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    let err = load_err(text.as_bytes());
    assert_eq!(err.line, Some(14));
    assert!(
        err.message
            .contains("unexpected end of file inside face 1 of 2"),
        "{err}"
    );

    let more = text
        .replace("face 2", "face 1")
        .replace("3 0 1 2\n", "3 0 1 2\n3 0 1 2\n");
    let err = load_err(more.as_bytes());
    assert_eq!(err.line, Some(14));
    assert!(
        err.message
            .contains("unexpected data after the last element"),
        "{err}"
    );
}

#[test]
fn index_out_of_range_is_reported() {
    let mut mesh = cube();
    mesh.indices[1][2] = 8;
    let err = load_err(&encode(&mesh).unwrap());
    assert_eq!(
        err.to_string(),
        "t.ply: face 1 references vertex 8, but the file declares only 8 vertices"
    );
    let ascii = String::from_utf8(encode_ascii(&cube())).unwrap();
    let mut lines: Vec<&str> = ascii.lines().collect();
    lines[18] = "3 0 -3 2";
    let err = load_err(lines.join("\n").as_bytes());
    assert_eq!(err.line, Some(19));
    assert!(err.message.contains("face 1 references vertex -3"), "{err}");
}

#[test]
fn non_finite_coordinates_name_the_vertex() {
    let mut mesh = cube();
    mesh.positions[3].y = f32::NAN;
    let err = load_err(&encode(&mesh).unwrap());
    assert!(
        err.message.contains("vertex 3 has a non-finite coordinate"),
        "{err}"
    );
    mesh.positions[3].y = f32::INFINITY;
    let err = load_err(&encode_ascii(&mesh));
    assert_eq!(err.line, Some(13));
    assert!(
        err.message.contains("vertex 3 has a non-finite coordinate"),
        "{err}"
    );
}

#[test]
fn empty_meshes_are_reported() {
    let mesh = Mesh {
        indices: Vec::new(),
        ..cube()
    };
    let err = load_err(&encode(&mesh).unwrap());
    assert_eq!(err.message, "mesh has no triangles");
    let text = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n\
        property float z\nend_header\n0 0 0\n";
    let err = load_err(text.as_bytes());
    assert!(err.message.contains("no 'face' element"), "{err}");
}

#[test]
fn billions_of_elements_are_refused_before_allocating() {
    let text = "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\n\
        property float x\nproperty float y\nproperty float z\nelement face 1\n\
        property list uchar int vertex_indices\nend_header\n0123456789";
    let err = load_err(text.as_bytes());
    assert_eq!(err.line, Some(3));
    assert!(
        err.message
            .contains("4000000000 'vertex' elements, which need at least 48000000000 bytes"),
        "{err}"
    );
    let ascii = text
        .replace("binary_little_endian", "ascii")
        .replace("4000000000", "1");
    let ascii = ascii.replace("face 1", "face 3000000000");
    let err = load_err(ascii.as_bytes());
    assert!(err.message.contains("3000000000 'face' elements"), "{err}");
    let huge = "ply\nformat binary_little_endian 1.0\nelement vertex 99999999999\nend_header\n";
    let err = load_err(huge.as_bytes());
    assert!(err.message.contains("too many for 32-bit indices"), "{err}");
}

#[test]
fn huge_list_length_is_truncation() {
    let header = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n\
        property float y\nproperty float z\nelement face 1\nproperty list uint int vertex_indices\n\
        end_header\n";
    let mut bytes = header.as_bytes().to_vec();
    bytes.extend(std::iter::repeat_n(0u8, 36));
    bytes.extend_from_slice(&u32::MAX.to_le_bytes());
    let err = load_err(&bytes);
    assert!(err.message.contains("truncated PLY file"), "{err}");
}

#[test]
fn non_utf8_ascii_body_names_the_line() {
    let mut bytes = encode_ascii(&cube());
    let start = (0..11).fold(0, |at, _| {
        at + bytes[at..].iter().position(|&b| b == b'\n').unwrap() + 1
    });
    bytes[start] = 0xfe;
    let err = load_err(&bytes);
    assert_eq!(err.line, Some(12));
    assert!(err.message.contains("not valid UTF-8"), "{err}");
}

#[test]
fn unusable_layouts_are_reported() {
    let no_x = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float y\nend_header\n";
    assert!(
        load_err(no_x.as_bytes())
            .message
            .contains("no scalar property 'x'")
    );
    let float_list = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n\
        property float z\nelement face 1\nproperty list uchar float vertex_indices\nend_header\n";
    assert!(
        load_err(float_list.as_bytes())
            .message
            .contains("integer type")
    );
    let no_list = float_list.replace("vertex_indices", "corners");
    assert!(
        load_err(no_list.as_bytes())
            .message
            .contains("no 'vertex_indices'")
    );
}

/// Fixed-size vertices of mixed types and `list uchar uint` faces, in the given byte order.
fn fixed_layout_file(big: bool) -> Vec<u8> {
    let order = if big {
        "binary_big_endian"
    } else {
        "binary_little_endian"
    };
    let header = format!(
        "ply\nformat {order} 1.0\nelement vertex 4\nproperty double x\nproperty float y\n\
         property double z\nproperty uchar flag\nproperty float nx\nproperty float ny\n\
         property float nz\nelement face 2\nproperty list uchar uint vertex_indices\nend_header\n"
    );
    let mut b = Body {
        big,
        bytes: header.into_bytes(),
    };
    let corners = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [0.0, 1.0, 0.0],
    ];
    for c in corners {
        b.f64(c[0])
            .f32(c[1] as f32)
            .f64(c[2])
            .u8(1)
            .f32(0.0)
            .f32(0.0)
            .f32(1.0);
    }
    b.u8(4).u32(0).u32(1).u32(2).u32(3);
    b.u8(3).u32(3).u32(2).u32(1);
    b.bytes
}

#[test]
fn fast_paths_work_in_both_byte_orders() {
    for big in [false, true] {
        let mesh = load(&fixed_layout_file(big)).unwrap();
        assert_eq!(
            mesh.positions[2],
            Vec3::new(1.0, 1.0, 0.0),
            "big endian: {big}"
        );
        assert_eq!(mesh.normals, vec![Vec3::Z; 4]);
        assert_eq!(mesh.indices, vec![[0, 1, 2], [0, 2, 3], [3, 2, 1]]);
    }
    // All-float vertices in big-endian order.
    let le = encode(&cube_with_normals()).unwrap();
    let split = le.windows(11).position(|w| w == b"end_header\n").unwrap() + 11;
    let header = String::from_utf8(le[..split].to_vec()).unwrap();
    let mut be = Body {
        big: true,
        bytes: header
            .replace("binary_little_endian", "binary_big_endian")
            .into_bytes(),
    };
    let mesh = cube_with_normals();
    for (p, n) in mesh.positions.iter().zip(&mesh.normals) {
        for v in p.to_array().into_iter().chain(n.to_array()) {
            be.f32(v);
        }
    }
    for t in &mesh.indices {
        be.u8(3);
        for &i in t {
            be.i32(i as i32);
        }
    }
    assert_eq!(load(&be.bytes).unwrap(), mesh);
    let mut truncated = fixed_layout_file(true);
    truncated.truncate(truncated.len() - 10);
    let err = load_err(&truncated);
    assert!(err.message.contains("truncated PLY file"), "{err}");
}
