//! Golden images, compared byte for byte: one small scene per feature in `tests/golden/*.toml`
//! (each says what it shows; `terms.toml` writes every per-term image too), and the built-in
//! default scene at 160×90 in each shading mode. `tests/golden/README.md` lists them.
//!
//! `PHONG_UPDATE_GOLDEN=1 cargo test -p phong --test integration golden` (or
//! `scripts/update_goldens.sh`) rewrites them. A mismatch writes the image it got and a
//! difference image (|got − want| × 32 per channel) to `target/golden-diff/` and names them.

use phong::{Aov, Frame, RenderOptions, Scene, Shading};
use std::path::{Path, PathBuf};

fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

fn decode(bytes: &[u8]) -> (u32, u32, png::ColorType, Vec<u8>) {
    let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    buf.truncate(info.buffer_size());
    (info.width, info.height, info.color_type, buf)
}

/// An 8-bit RGB PNG of `|got − want| × 32` (both decoded images of the same size and type).
fn difference_png(w: u32, h: u32, channels: usize, got: &[u8], want: &[u8]) -> Vec<u8> {
    let rgb: Vec<u8> = got
        .chunks(channels)
        .zip(want.chunks(channels))
        .flat_map(|(g, r)| {
            let d: Vec<u8> = g
                .iter()
                .zip(r)
                .map(|(a, b)| a.abs_diff(*b).saturating_mul(32))
                .collect();
            if d.len() == 3 {
                [d[0], d[1], d[2]]
            } else {
                [d[0]; 3]
            }
        })
        .collect();
    let mut out = Vec::new();
    let mut enc = png::Encoder::new(&mut out, w, h);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    enc.write_header().unwrap().write_image_data(&rgb).unwrap();
    out
}

/// Compares `got` (PNG bytes) with the golden `name`, or rewrites it when asked to. Returns a
/// description of the mismatch, if any.
fn compare(name: &str, got: &[u8]) -> Option<String> {
    let path = golden_dir().join(name);
    if std::env::var_os("PHONG_UPDATE_GOLDEN").is_some() {
        std::fs::write(&path, got).unwrap();
        return None;
    }
    let want = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    if want == got {
        return None;
    }
    let out = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/golden-diff");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join(name), got).unwrap();
    let (w, h, ct, got_px) = decode(got);
    let (w0, h0, ct0, want_px) = decode(&want);
    if (w, h, ct) != (w0, h0, ct0) {
        return Some(format!(
            "{name}: {w}x{h} {ct:?}, the golden is {w0}x{h0} {ct0:?}"
        ));
    }
    let channels = if ct == png::ColorType::Rgb { 3 } else { 2 };
    let diff_name = name.replace(".png", ".diff.png");
    std::fs::write(
        out.join(&diff_name),
        difference_png(w, h, channels, &got_px, &want_px),
    )
    .unwrap();
    let differing = got_px
        .chunks(channels)
        .zip(want_px.chunks(channels))
        .filter(|(a, b)| a != b)
        .count();
    Some(format!(
        "{name}: {differing} pixels differ (see target/golden-diff/{name} and {diff_name})"
    ))
}

/// Renders `scene` with the per-term images `aovs` and compares every image with its golden
/// (`stem.png`, `stem.<term>.png`).
fn check(stem: &str, scene: &Scene, aovs: &[Aov]) -> Vec<String> {
    let world = scene
        .to_world(&golden_dir())
        .unwrap_or_else(|e| panic!("{e}"));
    let options = RenderOptions {
        layers: aovs,
        progress: None,
    };
    let (frame, _): (Frame, _) = phong::render(&world, &options);
    let mut failures = Vec::new();
    let final_png = frame.png(Aov::Final, world.encoding).unwrap();
    failures.extend(compare(&format!("{stem}.png"), &final_png));
    for &aov in aovs {
        let png = frame.png(aov, world.encoding).unwrap();
        failures.extend(compare(&format!("{stem}.{aov}.png"), &png));
    }
    failures
}

#[test]
fn golden_feature_scenes_are_byte_identical() {
    let mut failures = Vec::new();
    let mut scenes: Vec<PathBuf> = std::fs::read_dir(golden_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    scenes.sort();
    assert!(scenes.len() >= 12, "the golden scenes are missing");
    for path in scenes {
        let stem = path.file_stem().unwrap().to_string_lossy().into_owned();
        let scene = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
        let aovs: &[Aov] = match stem.as_str() {
            "terms" => &Aov::TERMS,
            "shadows_ray" | "shadows_map" | "shadows_map_hard" => &[Aov::Shadow],
            _ => &[],
        };
        failures.extend(check(&stem, &scene, aovs));
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn golden_default_scene_is_byte_identical() {
    let mut failures = Vec::new();
    for (shading, name) in [
        (Shading::Phong, "phong"),
        (Shading::Gouraud, "gouraud"),
        (Shading::Flat, "flat"),
    ] {
        let mut scene = Scene::default_scene();
        scene.render.width = 160;
        scene.render.height = 90;
        scene.render.shading = shading;
        failures.extend(check(&format!("default_scene_{name}"), &scene, &[]));
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
