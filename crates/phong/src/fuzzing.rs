//! What the scene fuzz target runs (fuzz/fuzz_targets/scene.rs), here so that the regression
//! test of its inputs (mesh::fuzz_tests) runs exactly the same code.
//!
//! Both forms of the text are parsed and checked; a scene that passes and names no mesh file
//! (primitives only: no path is opened) is built and rendered small: at most 64 × 64 pixels
//! (one tile), spheres and tori tessellated with at most 16 segments (default 64), planes with
//! at most 16 divisions, shadow maps at most 64 texels a side (default 2048: a point light's
//! cube map alone is 25 million texels cleared and drawn). Every key is still parsed, checked
//! and drawn; only the sizes shrink, so an execution costs milliseconds, not seconds.

use crate::scene::{Primitive, Scene};
use std::path::Path;

/// Largest image side the fuzzed render uses.
const MAX_SIDE: u32 = 64;
/// Largest shadow map side.
const MAX_SHADOW_MAP: u32 = 64;
/// Largest sphere / torus segment count and plane division count.
const MAX_RESOLUTION: u32 = 16;
/// A sphere's or torus's segment count when the scene sets none (the scene format's default).
const DEFAULT_SEGMENTS: u32 = 64;

/// Parses `data` as a TOML and as a JSON scene; builds and renders, small, each that passes
/// and has no mesh file. Never panics on any input (what the fuzzer checks).
pub fn render_scene_bytes(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let scenes = [
        Scene::from_toml_str(text, Path::new("fuzz.toml")),
        Scene::from_json_str(text, Path::new("fuzz.json")),
    ];
    for mut scene in scenes.into_iter().flatten() {
        if scene.objects.iter().any(|o| o.mesh.is_some()) {
            continue;
        }
        shrink(&mut scene);
        if let Ok(world) = scene.to_world(Path::new(".")) {
            let _ = crate::render(&world, &crate::RenderOptions::default());
        }
    }
}

/// The sizes above, applied to `scene`.
fn shrink(scene: &mut Scene) {
    scene.render.width = scene.render.width.min(MAX_SIDE);
    scene.render.height = scene.render.height.min(MAX_SIDE);
    scene.render.shadow_map_size = scene.render.shadow_map_size.min(MAX_SHADOW_MAP);
    for o in &mut scene.objects {
        o.resolution = match o.primitive {
            Some(Primitive::Sphere | Primitive::Torus) => {
                Some(o.resolution.unwrap_or(DEFAULT_SEGMENTS).min(MAX_RESOLUTION))
            }
            _ => o.resolution.map(|r| r.min(MAX_RESOLUTION)),
        };
    }
}
