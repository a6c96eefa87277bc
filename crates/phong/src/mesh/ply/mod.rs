//! Stanford PLY reading (ascii, binary little and big endian) and writing (binary little
//! endian).
//!
//! This is a small parser of its own rather than `ply-rs-bw`, which builds a map of
//! properties per element. Fixed-size vertex records and `list uchar int|uint` faces take
//! monomorphised fast paths (`benches/load.rs` times them on the 1.2 M-triangle bunny).
//!
//! Read: the `vertex` element's `x y z` (any scalar type) and, when all three are present,
//! `nx ny nz`; the `face` element's `vertex_indices` (or `vertex_index`) list with any count
//! and integer item type; polygons are fan-triangulated, faces with fewer than 3 corners
//! dropped. Every other property and element is skipped. The counts in the header are
//! checked against the size of the body before anything is allocated for them.

mod ascii;
mod binary;
mod header;

use glam::Vec3;

use super::{Failure, Mesh, Parsed};
use header::{Encoding, Header, Kind};

/// What a property of the vertex or face element is used for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Role {
    /// Not needed: read past it.
    Skip,
    /// Coordinate `0..3` of the position.
    Position(usize),
    /// Coordinate `0..3` of the normal.
    Normal(usize),
    /// The face's vertex index list.
    Indices,
}

/// Which elements and properties hold the mesh.
pub(crate) struct Layout {
    /// Index of the `vertex` element.
    pub vertex: usize,
    /// Index of the `face` element.
    pub face: usize,
    /// Role of each vertex property.
    pub vertex_roles: Vec<Role>,
    /// Role of each face property.
    pub face_roles: Vec<Role>,
}

/// Parses a PLY file.
pub(crate) fn load(bytes: &[u8]) -> Parsed<Mesh> {
    let header = header::parse(bytes)?;
    let layout = layout(&header)?;
    let body = &bytes[header.body_start..];
    check_claimed_size(&header, body.len())?;
    let vertices = &header.elements[layout.vertex];
    let normals = layout.vertex_roles.contains(&Role::Normal(0));
    let faces = header.elements[layout.face].count;
    let mut out = Builder::new(vertices.count, faces, normals);
    match header.encoding {
        Encoding::Ascii => ascii::read(body, &header, &layout, &mut out)?,
        Encoding::BinaryLe => binary::read(body, false, &header, &layout, &mut out)?,
        Encoding::BinaryBe => binary::read(body, true, &header, &layout, &mut out)?,
    }
    Ok(out.mesh)
}

/// Finds the vertex and face elements and the roles of their properties.
fn layout(header: &Header) -> Parsed<Layout> {
    let find = |name: &str| header.elements.iter().position(|e| e.name == name);
    let vertex = find("vertex").ok_or_else(|| Failure::msg("PLY file has no 'vertex' element"))?;
    let vertices = &header.elements[vertex];
    if u32::try_from(vertices.count).is_err() {
        let message = format!(
            "{} vertices are too many for 32-bit indices",
            vertices.count
        );
        return Err(Failure::at(vertices.line, message));
    }
    let vertex_roles = vertex_roles(vertices)?;
    let face = find("face").ok_or_else(|| {
        Failure::msg("PLY file has no 'face' element, so the mesh has no triangles")
    })?;
    Ok(Layout {
        vertex,
        face,
        vertex_roles,
        face_roles: face_roles(&header.elements[face])?,
    })
}

/// Roles of the vertex properties: `x y z` required, `nx ny nz` used when all present.
fn vertex_roles(el: &header::Element) -> Parsed<Vec<Role>> {
    let scalar = |name: &str| {
        el.props
            .iter()
            .position(|p| p.name == name && matches!(p.kind, Kind::Scalar(_)))
    };
    let mut roles = vec![Role::Skip; el.props.len()];
    for (k, name) in ["x", "y", "z"].into_iter().enumerate() {
        let i = scalar(name).ok_or_else(|| {
            Failure::at(
                el.line,
                format!("'vertex' element has no scalar property '{name}'"),
            )
        })?;
        roles[i] = Role::Position(k);
    }
    if let [Some(a), Some(b), Some(c)] = ["nx", "ny", "nz"].map(scalar) {
        roles[a] = Role::Normal(0);
        roles[b] = Role::Normal(1);
        roles[c] = Role::Normal(2);
    }
    Ok(roles)
}

/// Roles of the face properties: the `vertex_indices`/`vertex_index` integer list.
fn face_roles(el: &header::Element) -> Parsed<Vec<Role>> {
    let is_list = |name: &str| name == "vertex_indices" || name == "vertex_index";
    let Some(i) = el.props.iter().position(|p| is_list(&p.name)) else {
        let message = "'face' element has no 'vertex_indices' property";
        return Err(Failure::at(el.line, message));
    };
    match el.props[i].kind {
        Kind::List { item, .. } if item.is_integer() => {}
        _ => {
            let message = format!("'{}' must be a list of an integer type", el.props[i].name);
            return Err(Failure::at(el.line, message));
        }
    }
    let mut roles = vec![Role::Skip; el.props.len()];
    roles[i] = Role::Indices;
    Ok(roles)
}

/// Refuses headers whose element counts cannot fit in the body, before allocating.
///
/// Binary: every element takes at least the sum of its scalar sizes and list count sizes.
/// Ascii: every value takes at least one character and one separator.
fn check_claimed_size(header: &Header, body_len: usize) -> Parsed<()> {
    let ascii = header.encoding == Encoding::Ascii;
    let available = body_len as u128 + u128::from(ascii);
    let mut needed: u128 = 0;
    for el in &header.elements {
        let per_element = if ascii {
            2 * el.props.len()
        } else {
            el.props.iter().map(|p| p.kind.min_size()).sum()
        };
        needed += el.count as u128 * per_element as u128;
        if needed > available {
            let message = format!(
                "header declares {} '{}' elements, which need at least {needed} bytes, \
                 but only {body_len} bytes follow the header (truncated file or bad count)",
                el.count, el.name
            );
            return Err(Failure::at(el.line, message));
        }
    }
    Ok(())
}

/// Collects vertices and fan-triangulated faces while a body is read.
pub(crate) struct Builder {
    /// The mesh so far.
    mesh: Mesh,
    /// Vertex count the header declares (faces are checked against it).
    vertex_count: usize,
    /// Whether normals are read.
    normals: bool,
    /// Number of the current face.
    face: usize,
    /// Corners of the current face so far.
    corners: usize,
    /// First and previous corner of the current face.
    fan: [u32; 2],
}

impl Builder {
    /// A builder with room for the declared counts (already checked against the file size).
    fn new(vertex_count: usize, face_count: usize, normals: bool) -> Builder {
        let mut mesh = Mesh::default();
        mesh.positions.reserve_exact(vertex_count);
        if normals {
            mesh.normals.reserve_exact(vertex_count);
        }
        mesh.indices.reserve(face_count);
        Builder {
            mesh,
            vertex_count,
            normals,
            face: 0,
            corners: 0,
            fan: [0; 2],
        }
    }

    /// Adds a vertex (the normal is ignored when the file has none).
    pub fn vertex(&mut self, p: [f64; 3], n: [f64; 3]) {
        let v = |c: [f64; 3]| Vec3::new(c[0] as f32, c[1] as f32, c[2] as f32);
        self.mesh.positions.push(v(p));
        if self.normals {
            self.mesh.normals.push(v(n));
        }
    }

    /// Adds a vertex given in `f32` (the normal is ignored when the file has none).
    #[inline]
    pub fn vertex_f32(&mut self, p: [f32; 3], n: [f32; 3]) {
        self.mesh.positions.push(Vec3::from_array(p));
        if self.normals {
            self.mesh.normals.push(Vec3::from_array(n));
        }
    }

    /// Starts face number `face`.
    pub fn start_face(&mut self, face: usize) {
        self.face = face;
        self.corners = 0;
    }

    /// The message for an index out of range.
    #[cold]
    fn bad_index(&self, value: i64) -> String {
        format!(
            "face {} references vertex {value}, but the file declares only {} vertices",
            self.face, self.vertex_count
        )
    }

    /// Adds a whole triangle as the current face (the fast path of [`Builder::corner`]).
    #[inline]
    pub fn triangle(&mut self, corners: [i64; 3]) -> Result<(), String> {
        let n = self.vertex_count as u64;
        if let Some(&bad) = corners.iter().find(|&&v| v < 0 || v as u64 >= n) {
            return Err(self.bad_index(bad));
        }
        self.mesh.indices.push(corners.map(|v| v as u32));
        Ok(())
    }

    /// Adds a corner to the current face; returns what is wrong with a bad index.
    #[inline]
    pub fn corner(&mut self, value: i64) -> Result<(), String> {
        if value < 0 || value as u64 >= self.vertex_count as u64 {
            return Err(self.bad_index(value));
        }
        let index = value as u32;
        match self.corners {
            0 => self.fan = [index, index],
            1 => self.fan[1] = index,
            _ => {
                self.mesh.indices.push([self.fan[0], self.fan[1], index]);
                self.fan[1] = index;
            }
        }
        self.corners += 1;
        Ok(())
    }
}

/// Writes binary little endian PLY: `float x y z [nx ny nz]`, `list uchar int`.
pub(crate) fn encode(mesh: &Mesh) -> Parsed<Vec<u8>> {
    if i32::try_from(mesh.positions.len()).is_err() {
        return Err(Failure::msg("too many vertices for PLY 'int' indices"));
    }
    let normals = !mesh.normals.is_empty();
    let mut header =
        String::from("ply\nformat binary_little_endian 1.0\ncomment written by phong\n");
    header += &format!("element vertex {}\n", mesh.positions.len());
    header += "property float x\nproperty float y\nproperty float z\n";
    if normals {
        header += "property float nx\nproperty float ny\nproperty float nz\n";
    }
    header += &format!("element face {}\n", mesh.indices.len());
    header += "property list uchar int vertex_indices\nend_header\n";
    let per_vertex = if normals { 24 } else { 12 };
    let size = header.len() + mesh.positions.len() * per_vertex + mesh.indices.len() * 13;
    let mut out = Vec::with_capacity(size);
    out.extend_from_slice(header.as_bytes());
    for (i, p) in mesh.positions.iter().enumerate() {
        let mut values = vec![p.x, p.y, p.z];
        if normals {
            values.extend_from_slice(&mesh.normals[i].to_array());
        }
        values
            .iter()
            .for_each(|v| out.extend_from_slice(&v.to_le_bytes()));
    }
    for t in &mesh.indices {
        out.push(3);
        t.iter()
            .for_each(|&i| out.extend_from_slice(&(i as i32).to_le_bytes()));
    }
    Ok(out)
}

/// Writes ascii PLY (tests only): positions, optional normals, triangles.
#[cfg(test)]
pub(crate) fn encode_ascii(mesh: &Mesh) -> Vec<u8> {
    let normals = !mesh.normals.is_empty();
    let mut out = String::from("ply\nformat ascii 1.0\n");
    out += &format!("element vertex {}\n", mesh.positions.len());
    out += "property float x\nproperty float y\nproperty float z\n";
    if normals {
        out += "property float nx\nproperty float ny\nproperty float nz\n";
    }
    out += &format!("element face {}\n", mesh.indices.len());
    out += "property list uchar int vertex_indices\nend_header\n";
    for (i, p) in mesh.positions.iter().enumerate() {
        out += &format!("{} {} {}", p.x, p.y, p.z);
        if normals {
            let n = mesh.normals[i];
            out += &format!(" {} {} {}", n.x, n.y, n.z);
        }
        out += "\n";
    }
    for [a, b, c] in &mesh.indices {
        out += &format!("3 {a} {b} {c}\n");
    }
    out.into_bytes()
}

#[cfg(test)]
mod tests;
