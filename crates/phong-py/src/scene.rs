//! `phong._phong.SceneCore`: a checked scene (SPEC §5), the folder its relative paths start
//! from, and what building it into a world loads once: mesh files, the meshes handed over from
//! Python, and the last world built (see `world_cache`).
//!
//! The Python `phong.Scene` wraps one and edits it by replacing it: every edit is checked as a
//! scene file is, and the new core shares the old one's meshes.

use crate::errors::{input_error, scene_load_error, value_error};
use crate::mesh::PyMesh;
use crate::world_cache::BuiltWorld;
use phong::scene::{MeshCache, Scene, mesh_scene};
use phong::{Mesh, SceneError, World};
use pyo3::prelude::*;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, MutexGuard};

/// What a family of scenes (one scene and the scenes made from it by edits, which share its
/// folder) loads once and draws from.
#[derive(Default)]
pub struct SceneFamily {
    /// Meshes handed over from Python, by the name their object's `mesh` key holds.
    in_memory: HashMap<String, Arc<Mesh>>,
    /// Mesh files and textures read so far, each once, by path (in-memory meshes are put here
    /// too, under their name joined to the scene's folder, as the world builder looks for them).
    files: MeshCache,
    /// The last world built.
    last_world: Option<BuiltWorld>,
}

/// A checked scene ready to render (see the module docs).
#[pyclass(module = "phong._phong", name = "SceneCore", frozen)]
pub struct SceneCore {
    /// The scene, checked.
    pub scene: Scene,
    /// The folder its relative mesh and texture paths start from.
    pub base_dir: PathBuf,
    /// What it shares with the scenes it was made from and that are made from it.
    family: Arc<Mutex<SceneFamily>>,
}

/// Locks `mutex`, also when a thread panicked while holding it (the data are caches, whole
/// after every step).
fn lock<T>(mutex: &Mutex<T>) -> MutexGuard<'_, T> {
    mutex
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner())
}

impl SceneCore {
    fn new(scene: Scene, base_dir: PathBuf, family: Arc<Mutex<SceneFamily>>) -> SceneCore {
        SceneCore {
            scene,
            base_dir,
            family,
        }
    }

    /// The world of `scene` (this scene with render overrides): the family's last one where
    /// it serves, else built now (each mesh file read once per family), with the loaders'
    /// warnings. Runs without the GIL.
    pub fn world(&self, scene: &Scene) -> Result<(Arc<World>, Vec<String>), PyErr> {
        let mut family = lock(&self.family);
        let SceneFamily {
            in_memory,
            files,
            last_world,
        } = &mut *family;
        if let Some(world) = last_world.as_mut().and_then(|built| built.reuse(scene)) {
            return Ok((world, Vec::new()));
        }
        for (name, mesh) in in_memory.iter() {
            let path = self.base_dir.join(name);
            if !files.contains_key(&path) {
                files.insert(path, Mesh::clone(mesh));
            }
        }
        let built = scene.to_world_cached(&self.base_dir, files);
        let mut warnings = files.take_warnings();
        let world = Arc::new(built.map_err(|e| self.build_error(&e, files))?);
        if scene.lights.is_empty() {
            warnings.push(
                "warning: the scene has no lights: only the ambient term lights the image".into(),
            );
        }
        if scene.objects.is_empty() {
            warnings
                .push("warning: the scene has no objects: the image is the background only".into());
        }
        *last_world = Some(BuiltWorld::new(scene, world.clone()));
        Ok((world, warnings))
    }

    /// A failed build as `FileNotFoundError` when a mesh or texture file the scene names is not
    /// there, else `ValueError`; the message is the CLI's.
    fn build_error(&self, error: &SceneError, files: &MeshCache) -> PyErr {
        let missing = |file: &str| {
            let path = self.base_dir.join(file);
            !files.contains_key(&path) && !path.exists()
        };
        let any_missing = self.scene.objects.iter().any(|object| {
            object.mesh.as_deref().is_some_and(missing)
                || (object.material.texture.as_deref()).is_some_and(|t| t != "none" && missing(t))
        });
        input_error(error.to_string(), any_missing)
    }
}

/// A scene from a dictionary's JSON: messages name the key path, without the JSON text's
/// line and column (which mean nothing to the dictionary's author).
fn scene_from_json(text: &str) -> PyResult<Scene> {
    Scene::from_json_str(text, Path::new("scene")).map_err(|e| value_error(e.message))
}

#[pymethods]
impl SceneCore {
    /// Reads and checks a TOML or JSON scene file.
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<SceneCore> {
        let scene = Scene::load(&path).map_err(|e| scene_load_error(&e))?;
        let base_dir = match path.parent() {
            Some(dir) if !dir.as_os_str().is_empty() => dir.to_path_buf(),
            _ => PathBuf::from("."),
        };
        Ok(SceneCore::new(scene, base_dir, Arc::default()))
    }

    /// The built-in default scene (`phong render` with no scene).
    #[staticmethod]
    fn default_scene() -> SceneCore {
        SceneCore::new(Scene::default_scene(), PathBuf::from("."), Arc::default())
    }

    /// The scene `phong render --mesh` draws for `mesh`: a camera framing it, a light rig.
    #[staticmethod]
    fn for_mesh(mesh: &PyMesh) -> SceneCore {
        let info = phong::mesh::mesh_info(&mesh.mesh);
        let has_materials = !mesh.mesh.face_materials.is_empty();
        let name = mesh.scene_name();
        let scene = mesh_scene(&name, info.bounds_min, info.bounds_max, has_materials);
        let mut family = SceneFamily::default();
        family.in_memory.insert(name, mesh.mesh.clone());
        SceneCore::new(scene, PathBuf::from("."), Arc::new(Mutex::new(family)))
    }

    /// A scene from the JSON text of a dictionary with the keys of a scene file; relative
    /// paths start at `base_dir`.
    #[staticmethod]
    fn from_json(text: &str, base_dir: PathBuf) -> PyResult<SceneCore> {
        Ok(SceneCore::new(
            scene_from_json(text)?,
            base_dir,
            Arc::default(),
        ))
    }

    /// This scene's family with the scene `text` (JSON) instead: it shares the meshes read
    /// and handed over so far.
    fn replaced(&self, text: &str) -> PyResult<SceneCore> {
        let scene = scene_from_json(text)?;
        Ok(SceneCore::new(
            scene,
            self.base_dir.clone(),
            self.family.clone(),
        ))
    }

    /// Hands `mesh` to the scene's family; returns the name an object's `mesh` key gives to
    /// draw it.
    fn attach_mesh(&self, mesh: &PyMesh) -> String {
        let name = mesh.scene_name();
        lock(&self.family)
            .in_memory
            .entry(name.clone())
            .or_insert_with(|| mesh.mesh.clone());
        name
    }

    /// The in-memory meshes the scene's objects name, by name (for pickling).
    fn attached_meshes(&self) -> Vec<(String, PyMesh)> {
        let family = lock(&self.family);
        let named: Vec<&str> = (self.scene.objects.iter())
            .filter_map(|o| o.mesh.as_deref())
            .collect();
        (family.in_memory.iter())
            .filter(|(name, _)| named.contains(&name.as_str()))
            .map(|(name, mesh)| (name.clone(), PyMesh::new_from(mesh.clone(), None)))
            .collect()
    }

    /// Puts `mesh` under `name` (a name it had when pickled).
    fn attach_mesh_as(&self, name: String, mesh: &PyMesh) {
        lock(&self.family).in_memory.insert(name, mesh.mesh.clone());
    }

    /// The folder relative mesh and texture paths start from.
    #[getter]
    fn base_dir(&self) -> PathBuf {
        self.base_dir.clone()
    }

    /// The scene as JSON text (the keys of SPEC §5, every default written out).
    fn to_json(&self) -> String {
        self.scene.to_json_string()
    }

    /// The scene as TOML text: what `phong scene --default` prints for the default scene.
    fn to_toml(&self) -> String {
        self.scene.to_toml_string()
    }
}
