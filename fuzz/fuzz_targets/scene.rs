//! Fuzzes the scene parser and checker (TOML and JSON forms) and the world built from a scene
//! that passes (primitives only: mesh paths are not opened).
#![no_main]
use libfuzzer_sys::fuzz_target;
use phong::scene::Scene;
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
            for o in &mut small.objects {
                o.resolution = o.resolution.map(|r| r.min(64));
            }
            if let Ok(world) = small.to_world(Path::new(".")) {
                let _ = phong::render(&world, &phong::RenderOptions::default());
            }
        }
    }
});
