//! What building worlds from scenes loads once and keeps: meshes and texture images by path,
//! and the warnings their loading gave (said once, when the file is first read).

use crate::mesh::Mesh;
use crate::texture::{TextureError, TextureImage, load_texture};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Meshes and textures already loaded, by the path they were loaded from: a file used twice
/// is read once.
#[derive(Debug, Default)]
pub struct MeshCache {
    meshes: HashMap<PathBuf, Mesh>,
    textures: HashMap<PathBuf, Arc<TextureImage>>,
    warnings: Vec<String>,
}

impl MeshCache {
    /// An empty cache.
    pub fn new() -> Self {
        MeshCache::default()
    }

    /// The mesh loaded from `path`, if it is here.
    pub fn get(&self, path: &Path) -> Option<&Mesh> {
        self.meshes.get(path)
    }

    /// Whether the mesh of `path` is here.
    pub fn contains_key(&self, path: &Path) -> bool {
        self.meshes.contains_key(path)
    }

    /// Keeps `mesh` as the one loaded from `path`.
    pub fn insert(&mut self, path: PathBuf, mesh: Mesh) {
        self.meshes.insert(path, mesh);
    }

    /// How many meshes are here.
    pub fn len(&self) -> usize {
        self.meshes.len()
    }

    /// Whether no mesh is here.
    pub fn is_empty(&self) -> bool {
        self.meshes.is_empty()
    }

    /// Keeps warnings of a load, to be said by whoever renders.
    pub fn warn(&mut self, warnings: impl IntoIterator<Item = String>) {
        self.warnings.extend(warnings);
    }

    /// The warnings gathered since the last call.
    pub fn take_warnings(&mut self) -> Vec<String> {
        std::mem::take(&mut self.warnings)
    }

    /// The texture image at `path`, read and decoded once.
    pub fn texture(&mut self, path: &Path) -> Result<Arc<TextureImage>, TextureError> {
        if let Some(image) = self.textures.get(path) {
            return Ok(image.clone());
        }
        let image = Arc::new(load_texture(path)?);
        self.textures.insert(path.to_path_buf(), image.clone());
        Ok(image)
    }
}
