//! `phong view-url`: the address that opens a scene in `phong view`'s page, with the page's
//! state in the URL hash as the viewer's `state.js` reads it: `#v=` then the base64url text
//! (no padding) of the JSON `{"scene": <the scene's JSON, SPEC §5 keys>, "ui": {"view": ...}}`.
//!
//! The page takes the scene from the hash instead of the server's, so a link to a scene made of
//! primitives works with any `phong view --port PORT`; one with mesh files needs the server
//! opened on that scene (the page asks it for the meshes by name).

use crate::scene_source::{SceneSource, parse_sets};
use base64::Engine;
use clap::{Args, ValueEnum};
use std::path::PathBuf;

/// Options of `phong view-url`.
#[derive(Args)]
pub struct ViewUrlArgs {
    /// Scene file (TOML, or JSON by extension). Default: the built-in default scene.
    #[arg(value_name = "SCENE.toml")]
    scene: Option<PathBuf>,
    /// Set a scene key first, KEY=VALUE (as `phong sweep --set`).
    #[arg(long, value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// The image the page shows.
    #[arg(long, value_enum, default_value = "final")]
    show: ViewImage,
    /// The port `phong view --port PORT` listens on.
    #[arg(long, default_value_t = 8765)]
    port: u16,
    /// The host `phong view` listens on.
    #[arg(long, default_value = "127.0.0.1")]
    host: String,
}

/// The viewer's images (`VIEWS` in viewer/gl.js).
#[derive(Clone, Copy, ValueEnum)]
pub enum ViewImage {
    Final,
    Ambient,
    Diffuse,
    Specular,
    Unlit,
    Normal,
    Depth,
    Shadow,
}

impl ViewImage {
    fn name(self) -> &'static str {
        match self {
            ViewImage::Final => "final",
            ViewImage::Ambient => "ambient",
            ViewImage::Diffuse => "diffuse",
            ViewImage::Specular => "specular",
            ViewImage::Unlit => "unlit",
            ViewImage::Normal => "normal",
            ViewImage::Depth => "depth",
            ViewImage::Shadow => "shadow",
        }
    }
}

/// `#v=...` for `scene_json` (the scene's JSON text) shown as `view`.
pub fn hash(scene_json: &str, view: &str) -> Result<String, String> {
    let scene: serde_json::Value =
        serde_json::from_str(scene_json).map_err(|e| format!("the scene's JSON: {e}"))?;
    let state = serde_json::json!({ "scene": scene, "ui": { "view": view } });
    let text = serde_json::to_string(&state).map_err(|e| e.to_string())?;
    Ok(format!(
        "#v={}",
        base64::engine::general_purpose::URL_SAFE_NO_PAD.encode(text)
    ))
}

pub fn run(args: &ViewUrlArgs) -> Result<(), String> {
    let edits = parse_sets(&args.set)?;
    let source = SceneSource::open(args.scene.as_deref())?;
    let scene = source.scene_with(&edits.iter().collect::<Vec<_>>())?;
    let host = if args.host.contains(':') && !args.host.starts_with('[') {
        format!("[{}]", args.host)
    } else {
        args.host.clone()
    };
    let hash = hash(&scene.to_json_string(), args.show.name())?;
    say!("http://{host}:{}/{hash}", args.port);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hash_decodes_to_the_scene_and_the_view() {
        let scene = phong::Scene::default_scene().to_json_string();
        let h = hash(&scene, "specular").unwrap();
        let body = h.strip_prefix("#v=").unwrap();
        // The characters viewer/state.js accepts: base64url without padding.
        assert!(
            body.bytes()
                .all(|b| b.is_ascii_alphanumeric() || b == b'-' || b == b'_')
        );
        let json = base64::engine::general_purpose::URL_SAFE_NO_PAD
            .decode(body)
            .unwrap();
        let state: serde_json::Value = serde_json::from_slice(&json).unwrap();
        assert_eq!(state["ui"]["view"], "specular");
        let expected: serde_json::Value = serde_json::from_str(&scene).unwrap();
        assert_eq!(state["scene"], expected);
    }
}
