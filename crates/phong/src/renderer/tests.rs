//! The fast renderer's equivalent code paths give the same bytes: AVX2 against the portable
//! build, span packets against gathered ones, the fast 8-bit store against the per-pixel one,
//! and any thread count against one thread. Every scene of `tests/scenes`, the default scene,
//! every shading mode, with and without every per-term image.

use super::Renderer;
use crate::render::{KernelPaths, RenderOptions};
use crate::scene::Scene;
use crate::shading::pass::ShadePaths;
use crate::shading::{Shading, SpecularModel};
use crate::simd::SimdLevel;
use crate::target::{Aov, Frame};
use crate::world::World;
use std::path::Path;

/// Every test scene in every shading mode and both specular models, at a small size.
fn worlds() -> Vec<(String, World)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes");
    let mut scenes = vec![("default".to_string(), Scene::default_scene(), dir.clone())];
    for name in ["lights", "inside"] {
        let path = dir.join(format!("{name}.toml"));
        let scene = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
        scenes.push((name.to_string(), scene, dir.clone()));
    }
    let mut out = Vec::new();
    for (name, mut scene, base) in scenes {
        scene.render.width = 203;
        scene.render.height = 131;
        for shading in [Shading::Phong, Shading::Gouraud, Shading::Flat] {
            for specular in [SpecularModel::Phong, SpecularModel::Blinn] {
                scene.render.shading = shading;
                scene.render.specular = specular;
                let world = scene.to_world(&base).unwrap_or_else(|e| panic!("{e}"));
                out.push((format!("{name} {shading:?} {specular:?}"), world));
            }
        }
    }
    out
}

fn render(world: &World, threads: usize, paths: KernelPaths, layers: &[Aov]) -> Frame {
    let mut renderer = Renderer::new(Some(threads)).unwrap();
    renderer.paths = paths;
    let options = RenderOptions {
        layers,
        progress: None,
    };
    renderer.render(world, &options).0
}

/// Asserts that `other` renders every world exactly as the default paths on one thread do,
/// with no per-term image and with all of them.
fn same_frames(other: KernelPaths, threads: usize) {
    let all = [
        Aov::Final,
        Aov::Ambient,
        Aov::Diffuse,
        Aov::Specular,
        Aov::Unlit,
        Aov::Normal,
        Aov::Depth,
    ];
    for (name, world) in worlds() {
        for layers in [&[][..], &all[..]] {
            let want = render(&world, 1, KernelPaths::default(), layers);
            let got = render(&world, threads, other, layers);
            assert!(
                want == got,
                "{name} with {} layers: {other:?}",
                layers.len()
            );
        }
    }
}

#[test]
#[cfg(target_arch = "x86_64")]
fn avx2_path_matches_portable_path_byte_for_byte() {
    assert!(
        std::arch::is_x86_feature_detected!("avx2"),
        "this machine has no AVX2, so both paths would be the portable one"
    );
    let portable = KernelPaths {
        simd: SimdLevel::Portable,
        ..KernelPaths::default()
    };
    same_frames(portable, 1);
}

#[test]
fn gathered_packets_match_span_packets_byte_for_byte() {
    let gather = KernelPaths {
        shade: ShadePaths {
            spans: false,
            ..ShadePaths::default()
        },
        ..KernelPaths::default()
    };
    same_frames(gather, 1);
}

#[test]
fn per_pixel_store_matches_fast_store_byte_for_byte() {
    let layered_store = KernelPaths {
        shade: ShadePaths {
            fast_store: false,
            ..ShadePaths::default()
        },
        ..KernelPaths::default()
    };
    same_frames(layered_store, 1);
}

#[test]
fn any_thread_count_gives_the_same_bytes() {
    for threads in [2, 3, 8] {
        same_frames(KernelPaths::default(), threads);
    }
}
