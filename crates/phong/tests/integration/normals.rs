//! Normals from meshes (SPEC §6): smooth normals weld equal positions, so a mesh whose patch
//! borders repeat their vertices renders as its welded copy does.

use crate::common::render;
use phong::mesh::{load_mesh, mesh_info, save_mesh};
use phong::scene::mesh_scene;
use phong::{Aov, Encoding};
use std::path::Path;

/// The bundled teapot (no normals, vertices duplicated along its patch borders) against its STL
/// copy (which the STL reader welds): Phong shading, over the pixels either covers.
#[test]
fn the_teapot_renders_as_its_welded_copy() {
    let assets = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/meshes");
    let obj = assets.join("teapot.obj");
    let dir = tempfile::tempdir().unwrap();
    let stl = dir.path().join("teapot.stl");
    let mesh = load_mesh(&obj).unwrap().mesh;
    save_mesh(&stl, &mesh).unwrap();
    let welded = load_mesh(&stl).unwrap().mesh;
    assert!(
        welded.positions.len() < mesh.positions.len(),
        "the STL copy is welded"
    );
    let info = mesh_info(&mesh);
    let draw = |path: &Path| {
        let mut scene = mesh_scene(
            &path.to_string_lossy(),
            info.bounds_min,
            info.bounds_max,
            false,
        );
        scene.render.width = 480;
        scene.render.height = 360;
        render(&scene)
    };
    let (a, b) = (draw(&obj), draw(&stl));
    let (rgb_a, rgb_b) = (
        a.rgb8(Aov::Final, Encoding::Linear).unwrap(),
        b.rgb8(Aov::Final, Encoding::Linear).unwrap(),
    );
    let mut sum = 0.0f64;
    let mut count = 0usize;
    for i in 0..a.depth.len() {
        if a.depth[i] < 1.0 || b.depth[i] < 1.0 {
            for c in 0..3 {
                let d = f64::from(rgb_a[i * 3 + c]) - f64::from(rgb_b[i * 3 + c]);
                sum += d * d;
            }
            count += 3;
        }
    }
    let mse = sum / count as f64;
    let psnr = if mse == 0.0 {
        f64::INFINITY
    } else {
        10.0 * (255.0 * 255.0 / mse).log10()
    };
    assert!(psnr >= 40.0, "PSNR {psnr:.2} dB");
}
