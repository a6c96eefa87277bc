//! Fuzzes the scene parser and checker (TOML and JSON forms) and the world built from a scene
//! that passes (primitives only: mesh paths are not opened), rendered small: at most 64 × 64
//! pixels (one tile), sphere and torus tessellated with at most 16 segments (default 64) and a
//! plane with at most 16 divisions, shadow maps of at most 64 texels a side (default 2048: a
//! point light's cube map was 25 million texels cleared and drawn per execution). Every key is
//! still parsed, checked and drawn; only the sizes shrink.
#![no_main]
use libfuzzer_sys::fuzz_target;
use phong::scene::{Primitive, Scene};
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    for scene in [
        Scene::from_toml_str(text, Path::new("fuzz.toml")),
        Scene::from_json_str(text, Path::new("fuzz.json")),
    ]
    .into_iter()
    .flatten()
    {
        if scene.objects.iter().all(|o| o.mesh.is_none()) {
            let mut small = scene;
            small.render.width = small.render.width.min(64);
            small.render.height = small.render.height.min(64);
            small.render.shadow_map_size = small.render.shadow_map_size.min(64);
            for o in &mut small.objects {
                o.resolution = match o.primitive {
                    Some(Primitive::Sphere | Primitive::Torus) => {
                        Some(o.resolution.unwrap_or(64).min(16))
                    }
                    _ => o.resolution.map(|r| r.min(16)),
                };
            }
            if let Ok(world) = small.to_world(Path::new(".")) {
                let _ = phong::render(&world, &phong::RenderOptions::default());
            }
        }
    }
});
