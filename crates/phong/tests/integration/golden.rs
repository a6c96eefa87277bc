//! Golden images of the default scene, one per shading mode, at 320×180 (see
//! `tests/golden/README.md` for what produced them). Tolerance: every channel within 2 codes of
//! the reference, except at most 0.2% of pixels (edge pixels whose coverage may flip when a
//! different compiler or CPU rounds a vertex differently). `PHONG_UPDATE_GOLDEN=1` rewrites them.

use phong::scene::Scene;
use phong::{Aov, Encoding, RenderOptions, Shading};
use std::path::{Path, PathBuf};

fn golden_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/integration/golden")
        .join(name)
}

fn decode(bytes: &[u8]) -> (u32, u32, Vec<u8>) {
    let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

fn check_golden(shading: Shading, name: &str) {
    let mut scene = Scene::default_scene();
    scene.render.width = 320;
    scene.render.height = 180;
    scene.render.shading = shading;
    let world = scene.to_world(Path::new(".")).unwrap();
    let (frame, _) = phong::render(&world, &RenderOptions::default()).unwrap();
    let png = frame.png(Aov::Final, Encoding::Linear).unwrap();
    let path = golden_path(name);
    if std::env::var_os("PHONG_UPDATE_GOLDEN").is_some() {
        std::fs::write(&path, &png).unwrap();
        return;
    }
    let reference = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let (w, h, want) = decode(&reference);
    let (_, _, got) = decode(&png);
    assert_eq!((w, h), (320, 180));
    let mut off = 0;
    for (g, r) in got.chunks(3).zip(want.chunks(3)) {
        if g.iter().zip(r).any(|(a, b)| a.abs_diff(*b) > 2) {
            off += 1;
        }
    }
    let allowed = (w * h) as usize / 500;
    assert!(
        off <= allowed,
        "{name}: {off} pixels differ by more than 2 codes (allowed {allowed})"
    );
}

#[test]
fn golden_default_scene_phong() {
    check_golden(Shading::Phong, "default_phong.png");
}

#[test]
fn golden_default_scene_gouraud() {
    check_golden(Shading::Gouraud, "default_gouraud.png");
}

#[test]
fn golden_default_scene_flat() {
    check_golden(Shading::Flat, "default_flat.png");
}
