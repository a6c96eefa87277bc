//! Criterion benchmarks of the renderer's stages on their own terms: fill rate (a few big
//! triangles covering the frame), triangle rate (a grid of tiny triangles), and real meshes
//! (bench/scenes/bunny_framed.toml, which needs the shared meshes). Speed targets live here and
//! in `bench/vs_llvmpipe.py`, never in timed unit tests.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use phong::scene::Scene;
use phong::{Frame, RenderOptions, Renderer, World};
use std::hint::black_box;
use std::path::Path;

fn world(toml: &str, base: &Path) -> World {
    Scene::from_toml_str(toml, Path::new("bench.toml"))
        .and_then(|s| s.to_world(base))
        .unwrap_or_else(|e| panic!("{e}"))
}

/// One light, per-pixel Phong, 1920×1080.
const HEAD: &str = "[render]\nwidth = 1920\nheight = 1080\n[camera]\nposition = [0.0, 0.0, 3.0]\n\
                    [[lights]]\nposition = [1.0, 1.0, 3.0]\nattenuation = { model = \"none\" }\n";

fn bench_world(c: &mut Criterion, name: &str, w: &World, pixels_or_tris: u64) {
    let mut frame = Frame::default();
    let mut renderer = Renderer::current_pool();
    let options = RenderOptions::default();
    let mut group = c.benchmark_group(name);
    group.sample_size(20);
    group.throughput(Throughput::Elements(pixels_or_tris));
    group.bench_function("frame", |b| {
        b.iter(|| black_box(renderer.render_into(w, &options, &mut frame)))
    });
    group.finish();
}

/// Fill rate: a plane facing the camera that covers the whole 1080p frame with 2 triangles.
fn fill_rate(c: &mut Criterion) {
    let w = world(
        &format!(
            "{HEAD}[[objects]]\nprimitive = \"plane\"\nrotate = [90.0, 0.0, 0.0]\nscale = 4.0\n"
        ),
        Path::new("."),
    );
    bench_world(c, "fill_rate_1080p_2_triangles", &w, 1920 * 1080);
}

/// Triangle rate: a 512×512-quad plane (524,288 triangles) seen edge-on to the screen grid, most
/// smaller than a pixel.
fn triangle_rate(c: &mut Criterion) {
    let w = world(
        &format!(
            "{HEAD}[[objects]]\nprimitive = \"plane\"\nresolution = 512\nrotate = [90.0, 0.0, 0.0]\nscale = 1.2\n"
        ),
        Path::new("."),
    );
    bench_world(c, "triangle_rate_524k_tiny", &w, 2 * 512 * 512);
}

/// A real mesh: bench/scenes/bunny_framed.toml (75K triangles, 4 lights, 12% of 1080p).
fn real_mesh(c: &mut Criterion) {
    phong_testdata::shared_meshes();
    let scene_path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../bench/scenes/bunny_framed.toml");
    let scene = Scene::load(&scene_path).unwrap_or_else(|e| panic!("{e}"));
    let w = (scene.to_world(scene_path.parent().unwrap())).unwrap_or_else(|e| panic!("{e}"));
    bench_world(c, "bunny_framed_1080p", &w, 75_408);
}

criterion_group!(benches, fill_rate, triangle_rate, real_mesh);
criterion_main!(benches);
