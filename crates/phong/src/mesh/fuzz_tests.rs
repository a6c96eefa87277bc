//! Property tests: random and mutated bytes never make a loader panic or hang.

use std::path::Path;

use proptest::prelude::*;

use super::test_support::cube_with_normals;
use super::{MeshFormat, gltf_io, load_mesh_bytes, obj, ply, stl};

/// A change to a byte string.
#[derive(Clone, Debug)]
enum Mutation {
    /// Replace the byte at a position.
    Set(usize, u8),
    /// Insert a byte at a position.
    Insert(usize, u8),
    /// Remove the byte at a position.
    Remove(usize),
    /// Cut the bytes off at a position.
    Truncate(usize),
    /// Overwrite four bytes with a little-endian number (counts, lengths).
    Number(usize, u32),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (any::<usize>(), any::<u8>()).prop_map(|(at, b)| Mutation::Set(at, b)),
        (any::<usize>(), any::<u8>()).prop_map(|(at, b)| Mutation::Insert(at, b)),
        any::<usize>().prop_map(Mutation::Remove),
        any::<usize>().prop_map(Mutation::Truncate),
        (any::<usize>(), any::<u32>()).prop_map(|(at, n)| Mutation::Number(at, n)),
    ]
}

/// Applies `mutations` to `bytes` (positions are taken modulo the length).
fn mutate(mut bytes: Vec<u8>, mutations: &[Mutation]) -> Vec<u8> {
    for m in mutations {
        let len = bytes.len().max(1);
        match *m {
            Mutation::Set(at, b) if !bytes.is_empty() => bytes[at % len] = b,
            Mutation::Insert(at, b) => bytes.insert(at % (bytes.len() + 1), b),
            Mutation::Remove(at) if !bytes.is_empty() => drop(bytes.remove(at % len)),
            Mutation::Truncate(at) => bytes.truncate(at % len),
            Mutation::Number(at, n) if bytes.len() >= 4 => {
                let at = at % (bytes.len() - 3);
                bytes[at..at + 4].copy_from_slice(&n.to_le_bytes());
            }
            _ => {}
        }
    }
    bytes
}

/// A small valid file of each kind the loaders read.
fn samples() -> Vec<(MeshFormat, Vec<u8>)> {
    let mesh = cube_with_normals();
    vec![
        (MeshFormat::Obj, obj::encode(&mesh, None).unwrap()),
        (MeshFormat::Ply, ply::encode(&mesh).unwrap()),
        (MeshFormat::Ply, ply::encode_ascii(&mesh)),
        (MeshFormat::Stl, stl::encode(&mesh).unwrap()),
        (MeshFormat::Stl, stl::encode_ascii(&mesh)),
        (MeshFormat::Gltf, gltf_io::encode_gltf(&mesh).unwrap()),
        (MeshFormat::Glb, gltf_io::encode_glb(&mesh).unwrap()),
    ]
}

const FORMATS: [MeshFormat; 5] = [
    MeshFormat::Obj,
    MeshFormat::Ply,
    MeshFormat::Stl,
    MeshFormat::Gltf,
    MeshFormat::Glb,
];

/// Loads `bytes` and checks that a success is a valid mesh and a failure names the file.
fn check(bytes: &[u8], format: MeshFormat) {
    let name = Path::new("fuzz.bin");
    match load_mesh_bytes(bytes, format, name) {
        Ok(loaded) => assert!(super::check_mesh(&loaded.mesh).is_ok()),
        Err(e) => {
            assert_eq!(e.path, name);
            assert!(!e.message.is_empty());
        }
    }
}

#[test]
fn samples_are_valid() {
    for (format, bytes) in samples() {
        let loaded = load_mesh_bytes(&bytes, format, Path::new("s")).unwrap();
        assert_eq!(loaded.mesh.indices.len(), 12, "{format:?}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..600), f in 0..5usize) {
        check(&bytes, FORMATS[f]);
    }

    #[test]
    fn random_bytes_after_a_valid_header_never_panic(tail in prop::collection::vec(any::<u8>(), 0..400), s in 0..7usize) {
        let (format, sample) = samples().swap_remove(s);
        let keep = sample.len().min(match format { MeshFormat::Stl | MeshFormat::Glb => 84, _ => 200 });
        let mut bytes = sample[..keep].to_vec();
        bytes.extend_from_slice(&tail);
        check(&bytes, format);
    }

    #[test]
    fn mutated_obj_never_panics(m in prop::collection::vec(mutation(), 1..6)) {
        check(&mutate(samples().swap_remove(0).1, &m), MeshFormat::Obj);
    }

    #[test]
    fn mutated_binary_ply_never_panics(m in prop::collection::vec(mutation(), 1..6)) {
        check(&mutate(samples().swap_remove(1).1, &m), MeshFormat::Ply);
    }

    #[test]
    fn mutated_ascii_ply_never_panics(m in prop::collection::vec(mutation(), 1..6)) {
        check(&mutate(samples().swap_remove(2).1, &m), MeshFormat::Ply);
    }

    #[test]
    fn mutated_binary_stl_never_panics(m in prop::collection::vec(mutation(), 1..6)) {
        check(&mutate(samples().swap_remove(3).1, &m), MeshFormat::Stl);
    }

    #[test]
    fn mutated_ascii_stl_never_panics(m in prop::collection::vec(mutation(), 1..6)) {
        check(&mutate(samples().swap_remove(4).1, &m), MeshFormat::Stl);
    }

    #[test]
    fn mutated_gltf_never_panics(m in prop::collection::vec(mutation(), 1..6)) {
        check(&mutate(samples().swap_remove(5).1, &m), MeshFormat::Gltf);
    }

    #[test]
    fn mutated_glb_never_panics(m in prop::collection::vec(mutation(), 1..6)) {
        check(&mutate(samples().swap_remove(6).1, &m), MeshFormat::Glb);
    }
}

/// Feeds `bytes` to what the fuzz target `target` (fuzz/fuzz_targets/) calls.
fn run_fuzz_target(target: &str, bytes: &[u8]) {
    match target {
        "obj" => check(bytes, MeshFormat::Obj),
        "ply" => check(bytes, MeshFormat::Ply),
        "stl" => check(bytes, MeshFormat::Stl),
        "gltf" => {
            if let Some((&pick, rest)) = bytes.split_first() {
                check(
                    rest,
                    [MeshFormat::Gltf, MeshFormat::Glb][usize::from(pick & 1)],
                );
            }
        }
        "mtl" => drop(super::parse_mtl_bytes(bytes, Path::new("fuzz.mtl"))),
        "texture" => {
            if let Ok(image) = crate::texture::decode_texture(bytes, "fuzz.png") {
                assert_eq!(
                    image.texels.len(),
                    image.width as usize * image.height as usize
                );
            }
        }
        "scene" => crate::fuzzing::render_scene_bytes(bytes),
        other => panic!("no fuzz target '{other}'"),
    }
}

/// Every input the fuzzers once failed on (tests/fuzz_regressions/<target>/) runs clean.
#[test]
fn fuzz_regressions_never_panic() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fuzz_regressions");
    let mut ran = 0;
    for dir in std::fs::read_dir(&root).unwrap().map(|e| e.unwrap().path()) {
        if !dir.is_dir() {
            continue;
        }
        let target = dir.file_name().unwrap().to_str().unwrap().to_string();
        for file in std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()) {
            let bytes = std::fs::read(&file).unwrap();
            let started = std::time::Instant::now();
            run_fuzz_target(&target, &bytes);
            let took = started.elapsed();
            assert!(took.as_secs() < 10, "{}: took {took:?}", file.display());
            ran += 1;
        }
    }
    // The fuzz seeds run too (when the crate sits in its repository).
    let seeds = root.join("../../../../fuzz/seeds");
    let seed_dirs = std::fs::read_dir(&seeds).into_iter().flatten();
    for dir in seed_dirs.map(|e| e.unwrap().path()) {
        let target = dir.file_name().unwrap().to_str().unwrap().to_string();
        for file in std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()) {
            let bytes = std::fs::read(&file).unwrap();
            run_fuzz_target(&target, &bytes);
            assert!(seed_is_valid(&target, &bytes), "{}", file.display());
            ran += 1;
        }
    }
    assert!(ran > 0);
}

/// Whether a seed of `target` is accepted (so that the fuzzer starts from valid files).
fn seed_is_valid(target: &str, bytes: &[u8]) -> bool {
    let mesh = |bytes: &[u8], format| load_mesh_bytes(bytes, format, Path::new("s")).is_ok();
    match target {
        "obj" => mesh(bytes, MeshFormat::Obj),
        "ply" => mesh(bytes, MeshFormat::Ply),
        "stl" => mesh(bytes, MeshFormat::Stl),
        "gltf" => {
            let format = [MeshFormat::Gltf, MeshFormat::Glb][usize::from(bytes[0] & 1)];
            let loaded = load_mesh_bytes(&bytes[1..], format, Path::new("s"));
            loaded.is_ok_and(|l| l.mesh.materials[0].texture.is_some())
        }
        "mtl" => super::parse_mtl_bytes(bytes, Path::new("s.mtl")).is_ok_and(|n| n > 0),
        "texture" => crate::texture::decode_texture(bytes, "s").is_ok(),
        "scene" => {
            let text = std::str::from_utf8(bytes).unwrap();
            let toml = crate::scene::Scene::from_toml_str(text, Path::new("s.toml"));
            toml.is_ok() || crate::scene::Scene::from_json_str(text, Path::new("s.json")).is_ok()
        }
        _ => false,
    }
}
