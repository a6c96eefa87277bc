//! Fuzzes the obj loader: any bytes give a mesh or an error, never a panic or a hang.
#![no_main]
use libfuzzer_sys::fuzz_target;
use phong::mesh::{MeshFormat, load_mesh_bytes};

fuzz_target!(|data: &[u8]| {
    let _ = load_mesh_bytes(data, MeshFormat::Obj, std::path::Path::new("fuzz.obj"));
});
