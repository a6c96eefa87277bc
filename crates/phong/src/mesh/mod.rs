//! Triangle meshes (placeholder until the loaders land).
use glam::Vec3;
use std::path::{Path, PathBuf};

pub mod normals;
pub mod shapes;

/// A triangle mesh. `normals` is either empty or has one entry per position.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    pub positions: Vec<Vec3>,
    pub normals: Vec<Vec3>,
    pub indices: Vec<[u32; 3]>,
}
pub struct LoadedMesh {
    pub mesh: Mesh,
}
#[derive(Clone, Debug, PartialEq)]
pub struct MeshError {
    pub path: PathBuf,
    pub line: Option<usize>,
    pub message: String,
}
pub fn load_mesh(path: &Path) -> Result<LoadedMesh, MeshError> {
    let err = |m: String| MeshError {
        path: path.to_path_buf(),
        line: None,
        message: m,
    };
    let (models, _) =
        tobj::load_obj(path, &tobj::GPU_LOAD_OPTIONS).map_err(|e| err(e.to_string()))?;
    let mut mesh = Mesh::default();
    for m in models {
        let base = mesh.positions.len() as u32;
        mesh.positions.extend(
            m.mesh
                .positions
                .chunks(3)
                .map(|c| Vec3::new(c[0], c[1], c[2])),
        );
        mesh.indices.extend(
            m.mesh
                .indices
                .chunks(3)
                .map(|c| [c[0] + base, c[1] + base, c[2] + base]),
        );
    }
    Ok(LoadedMesh { mesh })
}
impl std::fmt::Display for MeshError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.path.display(), self.message)
    }
}
