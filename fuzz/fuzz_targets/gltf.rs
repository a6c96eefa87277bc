//! Fuzzes the glTF and GLB loaders: the first byte picks the container.
#![no_main]
use libfuzzer_sys::fuzz_target;
use phong::mesh::{MeshFormat, load_mesh_bytes};

fuzz_target!(|data: &[u8]| {
    if let Some((&pick, rest)) = data.split_first() {
        let format = if pick & 1 == 0 { MeshFormat::Gltf } else { MeshFormat::Glb };
        let _ = load_mesh_bytes(rest, format, std::path::Path::new("fuzz.gltf"));
    }
});
