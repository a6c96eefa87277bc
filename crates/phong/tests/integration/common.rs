//! Helpers shared by the integration tests.

use phong::scene::Scene;
use phong::{Aov, Encoding, Frame, RenderOptions, RenderStats, Renderer};
use std::path::{Path, PathBuf};

/// Parses a TOML scene (panicking with the library's message if it is invalid).
pub fn scene(toml: &str) -> Scene {
    Scene::from_toml_str(toml, Path::new("test.toml")).unwrap_or_else(|e| panic!("{e}"))
}

/// Renders `scene` with every per-term image (depth included) and the given thread count.
pub fn render_with(scene: &Scene, threads: Option<usize>) -> (Frame, RenderStats) {
    let world = scene
        .to_world(Path::new("."))
        .unwrap_or_else(|e| panic!("{e}"));
    let options = RenderOptions {
        layers: &Aov::TERMS,
        progress: None,
    };
    Renderer::new(threads).unwrap().render(&world, &options)
}

/// Renders with the default thread pool.
pub fn render(scene: &Scene) -> Frame {
    render_with(scene, None).0
}

/// The 8-bit linear RGB of pixel (x, y) in image `aov`.
pub fn pixel(frame: &Frame, aov: Aov, x: u32, y: u32) -> [u8; 3] {
    let i = (y * frame.width + x) as usize * 3;
    let rgb = frame.rgb8(aov, Encoding::Linear).unwrap();
    [rgb[i], rgb[i + 1], rgb[i + 2]]
}

/// Whether pixel (x, y) was drawn (depth below the far value).
pub fn covered(frame: &Frame, x: u32, y: u32) -> bool {
    frame.depth[(y * frame.width + x) as usize] < 1.0
}

/// The shared test meshes (`$PHONG_MESHES`, or a `shared/meshes` folder above the crate).
#[allow(dead_code)]
pub fn shared_meshes() -> Option<PathBuf> {
    if let Some(dir) = std::env::var_os("PHONG_MESHES") {
        return Some(PathBuf::from(dir));
    }
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    here.ancestors()
        .map(|a| a.join("shared/meshes"))
        .find(|p| p.is_dir())
}
