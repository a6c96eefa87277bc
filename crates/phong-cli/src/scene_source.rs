//! A scene as a TOML value tree that key-path edits change, and each edited tree checked and
//! built exactly as a scene file is: the tree is written back to TOML text and read by the
//! library's [`Scene::from_toml_str`], so an edited value meets the same strict checks (unknown
//! keys, types, ranges) and the same messages as one written in the file.

use crate::key_path::{Edit, KeyValues};
use phong::World;
use phong::scene::{MeshCache, Scene};
use std::path::{Path, PathBuf};

/// The scene a command starts from, before its edits.
pub struct SceneSource {
    /// The scene file, or `the default scene` (for messages and relative paths' errors).
    pub file: PathBuf,
    /// The folder its relative mesh and texture paths are relative to.
    pub dir: PathBuf,
    /// The scene as written, parsed (JSON scenes converted to the same tree).
    tree: toml::Table,
    /// Meshes already loaded, shared by every scene built from this source.
    cache: MeshCache,
}

impl SceneSource {
    /// Reads and checks `path` (TOML, or JSON by extension), or takes the built-in default scene.
    pub fn open(path: Option<&Path>) -> Result<SceneSource, String> {
        let Some(path) = path else {
            let text = Scene::default_scene().to_toml_string();
            return Ok(SceneSource {
                file: PathBuf::from("the default scene"),
                dir: PathBuf::from("."),
                tree: text
                    .parse()
                    .map_err(|e| format!("the default scene: {e}"))?,
                cache: MeshCache::new(),
            });
        };
        // The file alone first, so that its own errors point at its lines.
        Scene::load(path).map_err(|e| e.to_string())?;
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("{}: cannot read the scene: {e}", path.display()))?;
        let is_json = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("json"));
        let tree = if is_json {
            let json: serde_json::Value =
                serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
            match toml::Value::try_from(json) {
                Ok(toml::Value::Table(table)) => table,
                _ => {
                    return Err(format!(
                        "{}: this JSON scene has values TOML cannot hold (null); edit it as TOML",
                        path.display()
                    ));
                }
            }
        } else {
            text.parse::<toml::Table>()
                .map_err(|e| format!("{}: {e}", path.display()))?
        };
        let dir = path
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .map_or_else(|| PathBuf::from("."), Path::to_path_buf);
        Ok(SceneSource {
            file: path.to_path_buf(),
            dir,
            tree,
            cache: MeshCache::new(),
        })
    }

    /// The scene with `edits` applied in order (a later edit of the same key wins), checked
    /// like a scene file. An error names the file, the edit (`KEY=VALUE`) and what is wrong.
    pub fn scene_with(&self, edits: &[&Edit]) -> Result<Scene, String> {
        let mut tree = self.tree.clone();
        for edit in edits {
            edit.key
                .set(&mut tree, edit.value.clone())
                .map_err(|e| format!("{}: {edit}: {e}", self.file.display()))?;
        }
        let text = toml::to_string(&tree)
            .map_err(|e| format!("{}: the edited scene: {e}", self.file.display()))?;
        Scene::from_toml_str(&text, &self.file).map_err(|e| {
            // The line and column are those of the rewritten text, not of the file: left out.
            format!(
                "{}: {}: {}",
                self.file.display(),
                blamed(edits, &e.message),
                e.message
            )
        })
    }

    /// Builds the world of `scene` (one of [`SceneSource::scene_with`]'s), loading each mesh
    /// once for all the scenes of this source. Mesh warnings are printed once.
    pub fn world(&mut self, scene: &Scene) -> Result<World, String> {
        let world = scene.to_world_cached(&self.dir, &mut self.cache);
        for warning in self.cache.take_warnings() {
            eprintln!("{warning}");
        }
        world.map_err(|e| e.to_string())
    }
}

/// The edits a message about the edited scene is about: the one whose key it names (the
/// library's messages start with the key), else all of them.
fn blamed(edits: &[&Edit], message: &str) -> String {
    let named = edits
        .iter()
        .rev()
        .find(|e| message.contains(&e.key.to_string()) || names_last_key(message, e));
    match named {
        Some(edit) => edit.to_string(),
        None => edits
            .iter()
            .map(|e| e.to_string())
            .collect::<Vec<_>>()
            .join(", "),
    }
}

/// Whether `message` quotes the last key of `edit`'s path (serde's `unknown field `x``).
fn names_last_key(message: &str, edit: &Edit) -> bool {
    match edit.key.steps.last() {
        Some(crate::key_path::Step::Key(name)) => message.contains(&format!("`{name}`")),
        _ => false,
    }
}

/// The `--set KEY=VALUE` options, parsed (each value whole, commas included).
pub fn parse_sets(sets: &[String]) -> Result<Vec<Edit>, String> {
    let mut edits = Vec::new();
    for text in sets {
        edits.extend(KeyValues::parse("--set", text, true)?.edits);
    }
    Ok(edits)
}

/// `--width W` / `--height H` as the edits `render.width=W`, `render.height=H`.
pub fn size_edits(width: Option<i64>, height: Option<i64>) -> Vec<Edit> {
    let mut edits = Vec::new();
    for (key, value) in [("render.width", width), ("render.height", height)] {
        if let Some(v) = value {
            edits.push(Edit {
                key: key.parse().expect("a fixed key path"),
                text: v.to_string(),
                value: toml::Value::Integer(v),
            });
        }
    }
    edits
}

#[cfg(test)]
mod tests {
    use super::*;

    fn edit(text: &str) -> Edit {
        KeyValues::parse("--set", text, true)
            .unwrap()
            .edits
            .remove(0)
    }

    #[test]
    fn edits_change_the_scene_and_later_edits_win() {
        let source = SceneSource::open(None).unwrap();
        let (a, b) = (
            edit("objects[1].material.shininess=7"),
            edit("objects[1].material.shininess=9"),
        );
        let scene = source.scene_with(&[&a, &b]).unwrap();
        assert_eq!(scene.objects[1].material.shininess, Some(9.0));
        let unedited = source.scene_with(&[]).unwrap();
        assert_eq!(unedited, phong::Scene::default_scene());
    }

    #[test]
    fn a_bad_edit_is_named_with_the_library_message() {
        let source = SceneSource::open(None).unwrap();
        let (fine, bad) = (edit("render.width=64"), edit("ambient.intensity=-1"));
        let err = source.scene_with(&[&fine, &bad]).unwrap_err();
        assert!(
            err.starts_with("the default scene: ambient.intensity=-1: ambient.intensity"),
            "{err}"
        );
    }

    #[test]
    fn json_scenes_are_edited_like_toml_ones() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("scene.json");
        std::fs::write(&path, phong::Scene::default_scene().to_json_string()).unwrap();
        let source = SceneSource::open(Some(&path)).unwrap();
        let scene = source.scene_with(&[&edit("render.shading=flat")]).unwrap();
        assert_eq!(scene.render.shading, phong::Shading::Flat);
    }
}
