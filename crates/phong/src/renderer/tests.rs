//! The fast renderer's equivalent code paths give the same bytes: AVX2 against the portable
//! build, span packets against gathered ones, the fast 8-bit store against the per-pixel one,
//! and any thread count against one thread. Every scene of `tests/scenes`, the default scene,
//! every shading mode, with and without multisampling, with and without every per-term image.
//! And multisampled coverage exactly as SPEC §8 counts it.

use super::Renderer;
use crate::render::{KernelPaths, RenderOptions};
use crate::scene::Scene;
use crate::shading::pass::ShadePaths;
use crate::shading::{Shading, SpecularModel};
use crate::simd::SimdLevel;
use crate::target::{Aov, Frame};
use crate::world::World;
use std::path::Path;

/// Every test scene in every shading mode and both specular models, at a small size, with 1
/// and with 4 or 16 samples per pixel.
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
                let samples = if specular == SpecularModel::Phong {
                    4
                } else {
                    16
                };
                for n in [1, samples] {
                    scene.render.shading = shading;
                    scene.render.specular = specular;
                    scene.render.samples = n;
                    let world = scene.to_world(&base).unwrap_or_else(|e| panic!("{e}"));
                    out.push((format!("{name} {shading:?} {specular:?} x{n}"), world));
                }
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

/// The number of samples of pixel (x, y) inside the triangle `v` (fixed point, 1/256 pixel,
/// edge functions positive inside), by the top-left rule: computed here from the SPEC, apart
/// from the rasteriser's code.
fn samples_inside(v: [glam::IVec2; 3], offsets: &[[i32; 2]], x: i32, y: i32) -> u32 {
    let edge = |a: glam::IVec2, b: glam::IVec2, p: [i64; 2]| {
        (b.x - a.x) as i64 * (p[1] - a.y as i64) - (b.y - a.y) as i64 * (p[0] - a.x as i64)
    };
    // A top edge is horizontal with the inside below it (y grows downwards); a left edge
    // goes up.
    let owns = |a: glam::IVec2, b: glam::IVec2| b.y < a.y || (b.y == a.y && b.x > a.x);
    let mut k = 0;
    for o in offsets {
        let p = [(x * 256 + 128 + o[0]) as i64, (y * 256 + 128 + o[1]) as i64];
        let inside = [(v[1], v[2]), (v[2], v[0]), (v[0], v[1])]
            .iter()
            .all(|&(a, b)| {
                let e = edge(a, b, p);
                e > 0 || (e == 0 && owns(a, b))
            });
        k += inside as u32;
    }
    k
}

/// SPEC §8 exactly: one large white unlit triangle over black, its edges crossing pixels at
/// many slopes and offsets; every pixel is `round(255·k/N)` with k its samples inside.
#[test]
fn multisampled_edges_are_the_exact_fraction_of_samples_inside() {
    use crate::pipeline::front::{self, FrontScratch};
    use crate::pipeline::samples::Samples;
    use crate::shading::Material;
    use glam::{Mat4, Vec3};
    let camera = crate::world::Camera {
        position: Vec3::new(0.0, 0.0, 3.0),
        target: Vec3::ZERO,
        up: Vec3::Y,
        fov_y: 50.0,
        near: 0.5,
        far: 10.0,
    };
    let white = Material {
        color: Vec3::ONE,
        ..Material::default()
    };
    let mut seed = 17u64;
    let mut r = move || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 40) as f32 / (1u64 << 24) as f32 * 2.0 - 1.0
    };
    let mut edge_pixels = 0;
    for count in [1, 4, 8, 16] {
        let samples = Samples::standard(count).unwrap();
        for case in 0..24 {
            let mut world = World::new(
                crate::Viewport {
                    width: 97,
                    height: 71,
                },
                camera,
            );
            world.samples = samples;
            world.ambient = Vec3::ZERO;
            let mut corner = || Vec3::new(r() * 1.6, r() * 1.2, 0.0);
            let mesh = crate::mesh::Mesh {
                positions: vec![corner(), corner(), corner()],
                normals: Vec::new(),
                indices: vec![[0, 1, 2], [0, 2, 1]],
                ..Default::default()
            };
            world.add_mesh(&mesh, Mat4::IDENTITY, white);
            // Only the front face draws anything at a sample; the back one, at the same depth
            // and a higher rank, loses every tie.
            let mut front_end = FrontScratch::default();
            let camera = front::FrontView::camera(&world);
            front::transform(&camera, &mut front_end);
            front::clip_and_setup(&camera, &mut front_end);
            let tris: Vec<_> = front_end.triangles().chunks().concat();
            let (frame, _) = Renderer::new(Some(2)).unwrap().render(
                &world,
                &RenderOptions {
                    layers: &[Aov::Unlit],
                    progress: None,
                },
            );
            let unlit = frame.rgb8(Aov::Unlit, crate::Encoding::Linear).unwrap();
            for y in 0..71 {
                for x in 0..97 {
                    let k: u32 = tris
                        .iter()
                        .map(|t| samples_inside(t.v, samples.offsets(), x, y))
                        .max()
                        .unwrap_or(0);
                    let want = (255.0 * k as f64 / count as f64).round() as u8;
                    let got = unlit[((y * 97 + x) * 3) as usize];
                    assert_eq!(
                        got, want,
                        "{count} samples, case {case}, pixel ({x}, {y}): k = {k}"
                    );
                    edge_pixels += u32::from(k > 0 && k < count);
                }
            }
        }
    }
    assert!(
        edge_pixels > 1000,
        "the triangles must cross many pixels: {edge_pixels}"
    );
}
