//! What the server knows: the opened scene, its folder, the meshes it may serve (the scene's own
//! and the uploaded ones), and the render slots that keep at most two CPU renders running.

use phong::mesh::Mesh;
use phong::scene::{MeshCache, Scene};
use std::collections::BTreeSet;
use std::path::{Component, Path, PathBuf};
use std::sync::{Condvar, Mutex};
use std::time::{Duration, Instant};

/// CPU renders allowed at once.
pub const RENDER_SLOTS: usize = 2;
/// How long a render waits for a free slot before the server answers 503, by default.
pub const SLOT_WAIT: Duration = Duration::from_secs(3);

/// The server's shared state.
pub struct State {
    /// The opened scene (the default scene, a scene file, or a mesh's automatic scene).
    pub scene: Scene,
    /// The folder relative mesh paths are resolved against.
    pub base_dir: PathBuf,
    /// Loaded meshes by resolved path; uploads are stored here under `base_dir/<name>`.
    pub cache: Mutex<MeshCache>,
    /// The names of uploaded meshes (file names only).
    pub uploads: Mutex<BTreeSet<String>>,
    /// How long a render waits for a free slot before the server answers 503.
    pub slot_wait: Duration,
    slots: Mutex<usize>,
    freed: Condvar,
}

/// A held render slot, given back when dropped.
pub struct Slot<'a>(&'a State);

impl Drop for Slot<'_> {
    fn drop(&mut self) {
        let mut busy = self.0.slots.lock().unwrap_or_else(|e| e.into_inner());
        *busy -= 1;
        self.0.freed.notify_one();
    }
}

impl State {
    /// State for `scene` whose meshes live relative to `base_dir`, with meshes already loaded.
    pub fn new(scene: Scene, base_dir: PathBuf, cache: MeshCache) -> Self {
        State {
            scene,
            base_dir,
            cache: Mutex::new(cache),
            uploads: Mutex::new(BTreeSet::new()),
            slot_wait: SLOT_WAIT,
            slots: Mutex::new(0),
            freed: Condvar::new(),
        }
    }

    /// Waits up to `slot_wait` for one of the [`RENDER_SLOTS`]; `None` when all stay busy.
    pub fn render_slot(&self) -> Option<Slot<'_>> {
        let deadline = Instant::now() + self.slot_wait;
        let mut busy = self.slots.lock().unwrap_or_else(|e| e.into_inner());
        while *busy >= RENDER_SLOTS {
            let left = deadline.checked_duration_since(Instant::now())?;
            busy = self
                .freed
                .wait_timeout(busy, left)
                .unwrap_or_else(|e| e.into_inner())
                .0;
        }
        *busy += 1;
        Some(Slot(self))
    }

    /// Whether `name` is a mesh of the opened scene (exactly as the scene writes it).
    pub fn is_scene_mesh(&self, name: &str) -> bool {
        self.scene
            .objects
            .iter()
            .any(|o| o.mesh.as_deref() == Some(name))
    }

    /// Whether `name` was uploaded.
    pub fn is_upload(&self, name: &str) -> bool {
        lock(&self.uploads).contains(name)
    }

    /// The file of scene mesh `name`, if it may be served: the scene must name it, and unless
    /// the scene itself wrote a path leaving its folder (`..` or absolute), the real file
    /// (symlinks resolved) must lie inside the scene's folder.
    pub fn scene_mesh_path(&self, name: &str) -> Option<PathBuf> {
        if !self.is_scene_mesh(name) {
            return None;
        }
        self.servable(name)
    }

    /// The file of texture `name`, if it may be served: as [`State::scene_mesh_path`], for the
    /// textures the scene's materials name.
    pub fn scene_texture_path(&self, name: &str) -> Option<PathBuf> {
        let named = (self.scene.objects.iter())
            .any(|o| o.material.texture.as_deref() == Some(name) && name != "none");
        if !named {
            return None;
        }
        self.servable(name)
    }

    /// `name` inside the scene's folder, unless it leaves it (see [`State::scene_mesh_path`]).
    fn servable(&self, name: &str) -> Option<PathBuf> {
        let path = self.base_dir.join(name);
        let real = path.canonicalize().ok()?;
        let leaves = Path::new(name)
            .components()
            .any(|c| !matches!(c, Component::Normal(_) | Component::CurDir));
        let base = self.base_dir.canonicalize().ok()?;
        (leaves || real.starts_with(&base)).then_some(path)
    }

    /// The mesh `name` (a scene mesh or an upload), loaded once and cached.
    pub fn mesh(&self, name: &str) -> Result<Option<Mesh>, String> {
        let key = self.base_dir.join(name);
        if self.is_upload(name) {
            return Ok(lock(&self.cache).get(&key).cloned());
        }
        let Some(path) = self.scene_mesh_path(name) else {
            return Ok(None);
        };
        if let Some(mesh) = lock(&self.cache).get(&key) {
            return Ok(Some(mesh.clone()));
        }
        let loaded = phong::mesh::load_mesh(&path).map_err(|e| e.to_string())?;
        lock(&self.cache).insert(key, loaded.mesh.clone());
        Ok(Some(loaded.mesh))
    }

    /// Stores an uploaded mesh under its file name.
    pub fn add_upload(&self, name: &str, mesh: Mesh) {
        lock(&self.cache).insert(self.base_dir.join(name), mesh);
        lock(&self.uploads).insert(name.to_string());
    }
}

/// Locks a mutex, going on with the data if a panicking request poisoned it.
pub fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}
