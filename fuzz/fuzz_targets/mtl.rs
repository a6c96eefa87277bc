//! Fuzzes the MTL reader: any bytes give a material count or an error, never a panic or a
//! hang (textures are not read).
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = phong::mesh::parse_mtl_bytes(data, std::path::Path::new("fuzz.mtl"));
});
