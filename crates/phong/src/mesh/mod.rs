//! Triangle meshes: loading and saving OBJ, PLY, STL, glTF 2.0 and GLB files.
//!
//! Every loader produces the same [`Mesh`]: one shared vertex array, optional per-vertex
//! normals and a triangle index list. Loaders never panic on bad input; they return a
//! [`MeshError`] that names the file, the line where the format has lines, and what is wrong.
//! Counts a file claims are checked against the bytes it actually holds before anything is
//! allocated for them.
//!
//! Writers ([`save_mesh`]) replace the destination atomically: they write a temporary file in
//! the same folder and rename it over the target.

mod base64;
pub mod corner_normals;
mod fan_tree;
mod gltf_io;
pub(crate) mod info;
pub mod material;
mod mtl;
pub mod normals;
mod obj;
mod ply;
pub mod shapes;
mod stl;
mod text;
pub(crate) mod weld;

#[cfg(test)]
mod fuzz_tests;
#[cfg(test)]
pub(crate) mod test_support;

use std::fmt;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use glam::{Vec2, Vec3};

pub use info::{MeshInfo, mesh_info};
pub use material::FileMaterial;

/// A triangle mesh. `normals` and `uvs` are each either empty or have one entry per position;
/// `face_materials` is either empty (no face has a file material) or has one entry per
/// triangle.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Per-vertex normals, or empty when the file had none.
    pub normals: Vec<Vec3>,
    /// Triangles as indices into `positions`, counter-clockwise when seen from the front.
    pub indices: Vec<[u32; 3]>,
    /// Per-vertex texture coordinates, (0, 0) at the image's bottom-left (SPEC §6), or empty.
    pub uvs: Vec<Vec2>,
    /// The materials the file defines (MTL entries, glTF materials), in the file's order.
    pub materials: Vec<FileMaterial>,
    /// Each triangle's index into `materials`, [`NO_MATERIAL`] for a face without one; or
    /// empty when no face has one.
    pub face_materials: Vec<u32>,
}

/// The entry of [`Mesh::face_materials`] of a face with no file material.
pub const NO_MATERIAL: u32 = u32::MAX;

/// A mesh together with what its loader wants the user to know.
#[derive(Clone)]
pub struct LoadedMesh {
    /// The geometry and its materials.
    pub mesh: Mesh,
    /// Likely mistakes that still load (a missing MTL or texture file, an MTL keyword that is
    /// ignored), one line each, each said once.
    pub warnings: Vec<String>,
}

/// What a format module read: the mesh, and warnings (as failures that did not stop it).
pub(crate) struct Loaded {
    pub mesh: Mesh,
    pub warnings: Vec<Failure>,
}

/// The mesh file formats this module reads and writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MeshFormat {
    /// Wavefront OBJ (text), with an optional MTL material library.
    Obj,
    /// Stanford PLY (ascii, binary little or big endian).
    Ply,
    /// STL (ascii or binary).
    Stl,
    /// glTF 2.0 JSON with external or data-URI buffers.
    Gltf,
    /// Binary glTF 2.0.
    Glb,
}

impl MeshFormat {
    /// The format named by the path's extension (case-insensitive), if it is a known one.
    pub fn from_path(p: &Path) -> Option<MeshFormat> {
        let ext = p.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "obj" => Some(MeshFormat::Obj),
            "ply" => Some(MeshFormat::Ply),
            "stl" => Some(MeshFormat::Stl),
            "gltf" => Some(MeshFormat::Gltf),
            "glb" => Some(MeshFormat::Glb),
            _ => None,
        }
    }
}

/// Why a mesh could not be loaded or saved.
///
/// Display: `"{path}:{line}: {message}"` when `line` is `Some`, else `"{path}: {message}"`.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshError {
    /// The file concerned (for in-memory loads, the name given by the caller).
    pub path: PathBuf,
    /// 1-based line number, for text formats where the problem has a line.
    pub line: Option<usize>,
    /// What is wrong.
    pub message: String,
}

impl MeshError {
    /// An error about `path`, optionally at a line.
    pub fn new(path: &Path, line: Option<usize>, message: impl Into<String>) -> MeshError {
        MeshError {
            path: path.to_path_buf(),
            line,
            message: message.into(),
        }
    }
}

impl fmt::Display for MeshError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "{}:{}: {}", self.path.display(), line, self.message),
            None => write!(f, "{}: {}", self.path.display(), self.message),
        }
    }
}

impl std::error::Error for MeshError {}

/// A parse failure inside one format module; turned into a [`MeshError`] by the caller.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Failure {
    /// 1-based line, where the format has lines.
    pub line: Option<usize>,
    /// What is wrong.
    pub message: String,
    /// Another file the failure is about (an MTL library), instead of the one being loaded.
    pub path: Option<PathBuf>,
}

impl Failure {
    /// A failure without a line.
    pub fn msg(message: impl Into<String>) -> Failure {
        Failure {
            line: None,
            message: message.into(),
            path: None,
        }
    }

    /// A failure at a 1-based line.
    pub fn at(line: usize, message: impl Into<String>) -> Failure {
        Failure {
            line: Some(line),
            ..Failure::msg(message)
        }
    }

    /// The [`MeshError`] for this failure while reading `path`.
    pub fn into_error(self, path: &Path) -> MeshError {
        let path = self.path.as_deref().unwrap_or(path);
        MeshError::new(path, self.line, self.message)
    }
}

/// Result of a format module.
pub(crate) type Parsed<T> = Result<T, Failure>;

/// Where a loader may find the files a mesh file refers to (MTL, external glTF buffers).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Source<'a> {
    /// Folder of the file being read, or `None` for in-memory data.
    pub dir: Option<&'a Path>,
}

/// Loads a mesh file; the format comes from the extension (case-insensitive).
///
/// OBJ files load the MTL library they name from the same folder (a missing one is not an
/// error); glTF files load their external buffers relative to the file.
pub fn load_mesh(path: &Path) -> Result<LoadedMesh, MeshError> {
    let format = format_of(path)?;
    let bytes = std::fs::read(path).map_err(|e| io_error(path, "cannot read", &e))?;
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty());
    let dir = dir.unwrap_or(Path::new("."));
    let loaded =
        load_from(&bytes, format, Source { dir: Some(dir) }).map_err(|f| f.into_error(path))?;
    Ok(finish(loaded, path))
}

/// The loaded mesh with its warnings said against `path` (or the file they are about).
fn finish(loaded: Loaded, path: &Path) -> LoadedMesh {
    LoadedMesh {
        mesh: loaded.mesh,
        warnings: (loaded.warnings.into_iter())
            .map(|w| format!("warning: {}", w.into_error(path)))
            .collect(),
    }
}

/// Loads a mesh from memory (an upload); `name` is used in error messages only.
///
/// Nothing outside `bytes` is read: OBJ files get no MTL material and glTF files must
/// embed their buffers (GLB chunk or data URIs).
pub fn load_mesh_bytes(
    bytes: &[u8],
    format: MeshFormat,
    name: &Path,
) -> Result<LoadedMesh, MeshError> {
    let loaded = load_from(bytes, format, Source { dir: None }).map_err(|f| f.into_error(name))?;
    Ok(finish(loaded, name))
}

/// Parses an MTL material library from memory, textures not read (each `map_Kd` is a
/// warning); returns how many materials it defines. `name` is used in error messages only.
pub fn parse_mtl_bytes(bytes: &[u8], name: &Path) -> Result<usize, MeshError> {
    let library = mtl::parse_mtl(bytes, name, None).map_err(|f| f.into_error(name))?;
    Ok(library.materials.len())
}

/// Saves `mesh` in the format named by the extension, replacing `path` atomically.
///
/// OBJ: `v`/`vt`/`vn`/`f` lines, and with materials an MTL library `<stem>.mtl` beside it
/// (textures as `<stem>_<material>.png`); PLY: binary little endian, `float x y z [nx ny nz]`
/// and `list uchar int vertex_indices`; STL: binary; glTF: one embedded base64 buffer; GLB.
/// glTF and GLB carry the materials, their textures embedded as PNG. PLY and STL carry no
/// materials.
pub fn save_mesh(path: &Path, mesh: &Mesh) -> Result<(), MeshError> {
    let format = format_of(path)?;
    check_mesh(mesh).map_err(|f| f.into_error(path))?;
    if format == MeshFormat::Obj && !mesh.face_materials.is_empty() {
        return save_obj_with_materials(path, mesh);
    }
    let bytes = match format {
        MeshFormat::Obj => obj::encode(mesh, None),
        MeshFormat::Ply => ply::encode(mesh),
        MeshFormat::Stl => stl::encode(mesh),
        MeshFormat::Gltf => gltf_io::encode_gltf(mesh),
        MeshFormat::Glb => gltf_io::encode_glb(mesh),
    }
    .map_err(|f| f.into_error(path))?;
    write_atomic(path, &bytes)
}

/// [`save_mesh`] for an OBJ with materials: the textures, the MTL, then the OBJ (each written
/// atomically; the OBJ last, so it never names a library that is not there yet).
fn save_obj_with_materials(path: &Path, mesh: &Mesh) -> Result<(), MeshError> {
    let stem = path
        .file_stem()
        .map_or("mesh".into(), |s| s.to_string_lossy());
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty());
    let dir = dir.unwrap_or(Path::new("."));
    let mtl_name = format!("{stem}.mtl");
    let mut textures = Vec::with_capacity(mesh.materials.len());
    for (i, m) in mesh.materials.iter().enumerate() {
        let Some(texture) = &m.texture else {
            textures.push(None);
            continue;
        };
        let safe: String = (m.name.chars())
            .map(|c| {
                if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                    c
                } else {
                    '_'
                }
            })
            .collect();
        let file = format!("{stem}_{i}_{safe}.png");
        let png = crate::texture::encode_png(&texture.image);
        write_atomic(&dir.join(&file), &png)?;
        textures.push(Some(file));
    }
    write_atomic(&dir.join(&mtl_name), &obj::encode_mtl(mesh, &textures))?;
    let bytes = obj::encode(mesh, Some(&mtl_name)).map_err(|f| f.into_error(path))?;
    write_atomic(path, &bytes)
}

/// The format of `path`, or an error naming the unknown extension.
fn format_of(path: &Path) -> Result<MeshFormat, MeshError> {
    MeshFormat::from_path(path).ok_or_else(|| {
        let ext = path.extension().map(|e| e.to_string_lossy().into_owned());
        let what = match ext {
            Some(e) => format!("unknown mesh file extension '.{e}'"),
            None => "file name has no extension".to_string(),
        };
        MeshError::new(
            path,
            None,
            format!("{what} (expected .obj, .ply, .stl, .gltf or .glb)"),
        )
    })
}

/// Parses `bytes` in `format` and checks the result.
fn load_from(bytes: &[u8], format: MeshFormat, source: Source<'_>) -> Parsed<Loaded> {
    let loaded = match format {
        MeshFormat::Obj => obj::load(bytes, source)?,
        MeshFormat::Ply => plain(ply::load(bytes)?),
        MeshFormat::Stl => plain(stl::load(bytes)?),
        MeshFormat::Gltf | MeshFormat::Glb => gltf_io::load(bytes, format, source)?,
    };
    check_mesh(&loaded.mesh)?;
    Ok(loaded)
}

/// A loaded mesh with nothing to warn about.
fn plain(mesh: Mesh) -> Loaded {
    Loaded {
        mesh,
        warnings: Vec::new(),
    }
}

/// Checks the invariants every loaded or saved mesh must meet.
///
/// At least one triangle, all indices in range, finite positions and normals, and
/// either no normals or one per position. Zero-area triangles are allowed.
pub(crate) fn check_mesh(mesh: &Mesh) -> Parsed<()> {
    if mesh.indices.is_empty() {
        return Err(Failure::msg("mesh has no triangles"));
    }
    check_finite(&mesh.positions, "coordinate")?;
    let n = mesh.positions.len();
    if !mesh.normals.is_empty() && mesh.normals.len() != n {
        let message = format!("{} normals for {n} vertices", mesh.normals.len());
        return Err(Failure::msg(message));
    }
    check_finite(&mesh.normals, "normal")?;
    if !mesh.uvs.is_empty() && mesh.uvs.len() != n {
        let message = format!("{} texture coordinates for {n} vertices", mesh.uvs.len());
        return Err(Failure::msg(message));
    }
    if let Some(i) = mesh.uvs.iter().position(|uv| !uv.is_finite()) {
        let uv = mesh.uvs[i];
        let message = format!(
            "vertex {i} has non-finite texture coordinates ({}, {})",
            uv.x, uv.y
        );
        return Err(Failure::msg(message));
    }
    let faces = mesh.indices.len();
    if !mesh.face_materials.is_empty() && mesh.face_materials.len() != faces {
        let message = format!(
            "{} face materials for {faces} triangles",
            mesh.face_materials.len()
        );
        return Err(Failure::msg(message));
    }
    let known = mesh.materials.len() as u32;
    if let Some(t) = (mesh.face_materials.iter()).position(|&m| m != NO_MATERIAL && m >= known) {
        let message = format!(
            "triangle {t} has material {}, but there are only {known}",
            mesh.face_materials[t]
        );
        return Err(Failure::msg(message));
    }
    check_indices(&mesh.indices, n)
}

/// Fails naming the first vertex whose `what` (coordinate, normal) is not finite.
fn check_finite(values: &[Vec3], what: &str) -> Parsed<()> {
    // Non-short-circuiting first pass (fast); the culprit is looked up only on failure.
    if values.iter().fold(true, |ok, v| ok & v.is_finite()) {
        return Ok(());
    }
    let i = values.iter().position(|v| !v.is_finite()).unwrap_or(0);
    let v = values[i];
    Err(Failure::msg(format!(
        "vertex {i} has a non-finite {what} ({}, {}, {})",
        v.x, v.y, v.z
    )))
}

/// Fails naming the first triangle with an index of `n` or more.
fn check_indices(indices: &[[u32; 3]], n: usize) -> Parsed<()> {
    let Ok(limit) = u32::try_from(n) else {
        return Ok(()); // every u32 index is in range
    };
    let flat = indices.as_flattened();
    if flat.iter().fold(true, |ok, &i| ok & (i < limit)) {
        return Ok(());
    }
    let at = flat.iter().position(|&i| i >= limit).unwrap_or(0);
    Err(Failure::msg(format!(
        "triangle {} references vertex {}, but there are only {n} vertices",
        at / 3,
        flat[at]
    )))
}

/// An I/O error as a [`MeshError`], with a plain message for a missing file.
fn io_error(path: &Path, doing: &str, e: &std::io::Error) -> MeshError {
    let message = match e.kind() {
        std::io::ErrorKind::NotFound => "file does not exist".to_string(),
        _ => format!("{doing}: {e}"),
    };
    MeshError::new(path, None, message)
}

/// Writes `bytes` to a temporary file beside `path`, syncs it, and renames it over `path`.
fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), MeshError> {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let Some(file_name) = path.file_name() else {
        return Err(MeshError::new(path, None, "path has no file name"));
    };
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty());
    let dir = dir.unwrap_or(Path::new("."));
    let unique = COUNTER.fetch_add(1, Ordering::Relaxed);
    let tmp_name = format!(
        ".{}.{}-{unique}.tmp",
        file_name.to_string_lossy(),
        std::process::id()
    );
    let tmp = dir.join(tmp_name);
    let result = std::fs::File::create_new(&tmp)
        .and_then(|mut file| {
            file.write_all(bytes)?;
            file.sync_all()
        })
        .and_then(|()| std::fs::rename(&tmp, path));
    if let Err(e) = result {
        // Best effort: the temporary file may not exist if creating it failed.
        let _ = std::fs::remove_file(&tmp);
        return Err(io_error(path, "cannot write", &e));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::test_support::cube;
    use super::*;
    use phong_testdata::shared_meshes;

    #[test]
    fn display_with_and_without_line() {
        let e = MeshError::new(Path::new("a.obj"), Some(3), "bad");
        assert_eq!(e.to_string(), "a.obj:3: bad");
        let e = MeshError::new(Path::new("a.obj"), None, "bad");
        assert_eq!(e.to_string(), "a.obj: bad");
    }

    #[test]
    fn format_from_extension_is_case_insensitive() {
        assert_eq!(
            MeshFormat::from_path(Path::new("x/A.OBJ")),
            Some(MeshFormat::Obj)
        );
        assert_eq!(
            MeshFormat::from_path(Path::new("b.Ply")),
            Some(MeshFormat::Ply)
        );
        assert_eq!(
            MeshFormat::from_path(Path::new("c.stl")),
            Some(MeshFormat::Stl)
        );
        assert_eq!(
            MeshFormat::from_path(Path::new("d.glTF")),
            Some(MeshFormat::Gltf)
        );
        assert_eq!(
            MeshFormat::from_path(Path::new("e.GLB")),
            Some(MeshFormat::Glb)
        );
        assert_eq!(MeshFormat::from_path(Path::new("f.off")), None);
        assert_eq!(MeshFormat::from_path(Path::new("noext")), None);
    }

    #[test]
    fn missing_file_is_reported() {
        let path = Path::new("/definitely/not/here/bunny.ply");
        let err = load_mesh(path).err().expect("must fail");
        assert_eq!(err.path, path);
        assert!(err.message.contains("does not exist"), "{err}");
    }

    #[test]
    fn unknown_extension_is_reported() {
        let err = load_mesh(Path::new("mesh.off")).err().expect("must fail");
        assert!(
            err.message.contains("unknown mesh file extension '.off'"),
            "{err}"
        );
        let dir = tempfile::tempdir().unwrap();
        let err = save_mesh(&dir.path().join("mesh.xyz"), &cube()).unwrap_err();
        assert!(err.message.contains("'.xyz'"), "{err}");
    }

    #[test]
    fn save_is_atomic_and_leaves_no_temporary_files() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("cube.ply");
        std::fs::write(&path, b"old contents").unwrap();
        save_mesh(&path, &cube()).unwrap();
        let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(names.len(), 1, "temporary file left behind");
        assert_eq!(load_mesh(&path).unwrap().mesh.indices.len(), 12);
    }

    #[test]
    fn save_refuses_an_invalid_mesh() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bad.obj");
        let mut mesh = cube();
        mesh.indices.push([0, 1, 99]);
        let err = save_mesh(&path, &mesh).unwrap_err();
        assert!(err.message.contains("references vertex 99"), "{err}");
        assert!(!path.exists());
        let err = save_mesh(&path, &Mesh::default()).unwrap_err();
        assert!(err.message.contains("no triangles"), "{err}");
    }

    #[test]
    fn save_into_missing_folder_fails_cleanly() {
        let err = save_mesh(Path::new("/no/such/folder/x.stl"), &cube()).unwrap_err();
        assert!(err.message.contains("cannot write") || err.message.contains("does not exist"));
    }

    #[test]
    #[ignore = "needs the shared meshes"]
    fn every_format_loads_the_shared_meshes() {
        let dir = shared_meshes();
        let cases = [
            ("bunny", 37_706, 75_408),
            ("bunny_lowres", 1_839, 3_674),
            ("teapot", 792, 992),
        ];
        for (name, vertices, triangles) in cases {
            for ext in ["ply", "obj"] {
                let path = dir.join(format!("{name}.{ext}"));
                let mesh = load_mesh(&path).unwrap().mesh;
                assert_eq!(mesh.positions.len(), vertices, "{}", path.display());
                assert_eq!(mesh.indices.len(), triangles, "{}", path.display());
                assert!(mesh.normals.is_empty());
            }
        }
    }

    #[test]
    #[ignore = "needs the shared meshes"]
    fn bunny_converts_to_every_format_with_equal_counts_and_bounds() {
        let dir = shared_meshes();
        let bunny = load_mesh(&dir.join("bunny.ply")).unwrap().mesh;
        let reference = mesh_info(&bunny);
        let out = tempfile::tempdir().unwrap();
        for ext in ["obj", "ply", "stl", "gltf", "glb"] {
            let path = out.path().join(format!("bunny.{ext}"));
            save_mesh(&path, &bunny).unwrap();
            let back = load_mesh(&path).unwrap().mesh;
            let info = mesh_info(&back);
            assert_eq!(info.vertices, reference.vertices, "{ext}");
            assert_eq!(info.triangles, reference.triangles, "{ext}");
            assert_eq!(info.bounds_min, reference.bounds_min, "{ext}");
            assert_eq!(info.bounds_max, reference.bounds_max, "{ext}");
            assert_eq!(info.closed, reference.closed, "{ext}");
        }
        let ascii = out.path().join("bunny_ascii.stl");
        std::fs::write(&ascii, stl::encode_ascii(&bunny)).unwrap();
        let back = mesh_info(&load_mesh(&ascii).unwrap().mesh);
        assert_eq!(back.vertices, reference.vertices);
        assert_eq!(back.triangles, reference.triangles);
        assert_eq!(back.bounds_min, reference.bounds_min);
        assert_eq!(back.bounds_max, reference.bounds_max);
    }

    #[test]
    #[ignore = "needs the shared meshes"]
    fn bunny_obj_and_ply_describe_the_same_surface() {
        let dir = shared_meshes();
        let ply = mesh_info(&load_mesh(&dir.join("bunny.ply")).unwrap().mesh);
        let obj = mesh_info(&load_mesh(&dir.join("bunny.obj")).unwrap().mesh);
        assert!((ply.bounds_min - obj.bounds_min).abs().max_element() < 1e-5);
        assert!((ply.bounds_max - obj.bounds_max).abs().max_element() < 1e-5);
        assert_eq!(ply.closed, obj.closed);
    }
}
