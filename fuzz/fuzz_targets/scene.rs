//! Fuzzes the scene parser and checker (TOML and JSON forms) and the world built from a scene
//! that passes, rendered small: `phong::fuzzing::render_scene_bytes`, which says which sizes
//! shrink and why (the regression test of this target's inputs runs the same function).
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    phong::fuzzing::render_scene_bytes(data);
});
