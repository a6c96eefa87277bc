//! Scene files (SPEC §5): TOML or JSON with the same keys, strictly checked, and the conversion
//! to a renderable [`World`].
//!
//! Every error names the file, the line and column (TOML), the key, and what was expected:
//! `scene.toml:14:1: lights[1].attenuation.radius must be > 0, got -2`.

mod build;
mod cache;
mod default;
mod format;
mod framing;
mod locate;
mod materials;
mod validate;

pub use build::{primitive_mesh, simplified};
pub use cache::MeshCache;
pub use format::*;
pub use framing::mesh_scene;
pub use validate::{Invalid, MAX_IMAGE_SIDE};

use std::fmt;
use std::path::{Path, PathBuf};

/// A scene that could not be read, parsed, checked or built.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SceneError {
    /// The file the error is in (the scene, or a mesh it names).
    pub file: PathBuf,
    /// 1-based line, where known.
    pub line: Option<usize>,
    /// 1-based column, where known.
    pub column: Option<usize>,
    /// What is wrong, naming the key.
    pub message: String,
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
            if let Some(col) = self.column {
                write!(f, ":{col}")?;
            }
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for SceneError {}

impl SceneError {
    fn in_file(file: &Path, message: impl Into<String>) -> Self {
        SceneError {
            file: file.to_path_buf(),
            line: None,
            column: None,
            message: message.into(),
        }
    }
}

impl Scene {
    /// Reads and checks a TOML (or, by extension, `.json`) scene file.
    pub fn load(path: &Path) -> Result<Scene, SceneError> {
        let bytes = std::fs::read(path)
            .map_err(|e| SceneError::in_file(path, format!("cannot read the scene: {e}")))?;
        let text = String::from_utf8(bytes).map_err(|e| {
            let (line, column) = locate::line_col(&e.as_bytes()[..e.utf8_error().valid_up_to()]);
            SceneError {
                line: Some(line),
                column: Some(column),
                ..SceneError::in_file(path, "the scene is not valid UTF-8 text")
            }
        })?;
        let is_json = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("json"));
        if is_json {
            Scene::from_json_str(&text, path)
        } else {
            Scene::from_toml_str(&text, path)
        }
    }

    /// Parses and checks TOML text; `file` is used in messages.
    pub fn from_toml_str(text: &str, file: &Path) -> Result<Scene, SceneError> {
        let scene: Scene = toml::from_str(text).map_err(|e| {
            let start = e.span().map(|s| s.start);
            let (line, column) = start
                .map(|s| locate::line_col(&text.as_bytes()[..s]))
                .unzip();
            // Name the key: `objects[0].material.colr: unknown field ...`.
            let message = e.message().trim_end();
            let message = match start.and_then(|s| locate::path_at(text, s)) {
                Some(key) => format!("{key}: {message}"),
                None => message.to_string(),
            };
            SceneError {
                line,
                column,
                ..SceneError::in_file(file, message)
            }
        })?;
        scene.validate().map_err(|bad| {
            let (line, column) = locate::find_key(text, &bad.key).unzip();
            SceneError {
                line,
                column,
                ..SceneError::in_file(file, bad.to_string())
            }
        })?;
        Ok(scene.with_source(file, text))
    }

    /// The scene remembering the file and text it was read from (for the lines of errors
    /// found while building it).
    fn with_source(mut self, file: &Path, text: &str) -> Scene {
        self.source = SourceText(Some(std::sync::Arc::new((
            file.to_path_buf(),
            text.to_string(),
        ))));
        self
    }

    /// An error about `key` (a key path such as `objects[2].mesh`) found while building the
    /// scene: against the scene file and the key's line when the scene was read from text,
    /// else against `fallback` (the scene's folder).
    pub(crate) fn key_error(&self, fallback: &Path, key: &str, message: &str) -> SceneError {
        match &self.source.0 {
            Some(source) => {
                let (path, text) = &**source;
                let found = if path
                    .extension()
                    .is_some_and(|e| e.eq_ignore_ascii_case("json"))
                {
                    None
                } else {
                    locate::find_key(text, key)
                };
                let (line, column) = found.unzip();
                SceneError {
                    line,
                    column,
                    ..SceneError::in_file(path, format!("{key}: {message}"))
                }
            }
            None => SceneError::in_file(fallback, format!("{key}: {message}")),
        }
    }

    /// Parses and checks the JSON form; `file` is used in messages, which name the line, the
    /// column and the key path as TOML ones do.
    pub fn from_json_str(text: &str, file: &Path) -> Result<Scene, SceneError> {
        let mut reader = serde_json::Deserializer::from_str(text);
        let scene: Scene = serde_path_to_error::deserialize(&mut reader).map_err(|e| {
            // A path into a value that is not there yet (an early end) ends in `?`.
            let key = e.path().to_string();
            let key = key.trim_end_matches(".?").trim_end_matches('?').to_string();
            let inner = e.into_inner();
            // serde_json appends " at line L column C"; the position is said once, in front.
            let message = inner.to_string();
            let message = match message.rfind(" at line ") {
                Some(cut) => message[..cut].to_string(),
                None => message,
            };
            let message = match key.as_str() {
                "" | "." => message,
                key => format!("{key}: {message}"),
            };
            SceneError {
                line: Some(inner.line()),
                column: Some(inner.column()),
                ..SceneError::in_file(file, message)
            }
        })?;
        scene
            .validate()
            .map_err(|bad| SceneError::in_file(file, bad.to_string()))?;
        Ok(scene.with_source(file, text))
    }

    /// The scene as TOML text (the keys of SPEC §5).
    pub fn to_toml_string(&self) -> String {
        toml::to_string(self).expect("a Scene always serialises to TOML")
    }

    /// The scene as JSON text (the same keys).
    pub fn to_json_string(&self) -> String {
        serde_json::to_string_pretty(self).expect("a Scene always serialises to JSON")
    }
}
