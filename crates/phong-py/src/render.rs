//! `phong.render`: a scene (with the CLI's `--width`, `--height`, `--samples` and `--threads`
//! overrides) drawn with the GIL released, handed back as NumPy arrays, or as the PNG bytes
//! `phong render` writes.

use crate::arrays::{image_array, plane_array};
use crate::errors::{value_error, warn_all};
use crate::scene::SceneCore;
use numpy::PyReadonlyArray3;
use phong::scene::{MAX_IMAGE_SIDE, Scene};
use phong::{Aov, Encoding, Frame, RenderOptions, RenderStats, Renderer};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};
use std::sync::Mutex;

/// A renderer and the frame it last drew into (whose buffers the next frame reuses).
struct Drawer {
    /// `None`: rayon's global pool.
    threads: Option<usize>,
    renderer: Renderer,
    frame: Frame,
}

/// Drawers not in use: a call takes one for its thread count (or makes one) and gives it
/// back, so frames after the first reuse its threads and memory, and calls from several
/// Python threads each have their own.
static IDLE_DRAWERS: Mutex<Vec<Drawer>> = Mutex::new(Vec::new());

/// What a frame cost, as `phong render --stats` and `phong bench` report it.
#[derive(Clone, Copy)]
pub struct FrameCost {
    stats: RenderStats,
}

/// What a call changes of the scene's `[render]` table, as the CLI's flags do.
#[derive(Clone, Copy, Default)]
pub struct Overrides {
    pub width: Option<i64>,
    pub height: Option<i64>,
    pub samples: Option<i64>,
}

/// The names `aovs=` accepts (and `all`).
pub fn aov_names() -> Vec<&'static str> {
    Aov::TERMS.iter().map(|a| a.name()).collect()
}

/// `aovs=` as the per-term images to render: names or `all`; `final` is always rendered.
fn parse_aovs(names: &[String]) -> PyResult<Vec<Aov>> {
    let mut out = Vec::new();
    for name in names.iter().map(|s| s.trim()) {
        let items: Vec<Aov> = match name {
            "all" => Aov::TERMS.to_vec(),
            "final" => Vec::new(),
            _ => vec![name.parse::<Aov>().map_err(value_error)?],
        };
        for aov in items {
            if !out.contains(&aov) {
                out.push(aov);
            }
        }
    }
    Ok(out)
}

/// The scene with the overrides applied, checked like a scene file (the messages name the
/// argument: `width must be in [1, 16384], got 0`).
fn overridden(scene: &Scene, overrides: Overrides) -> PyResult<Scene> {
    let side = format!("must be in [1, {MAX_IMAGE_SIDE}]");
    let as_u32 = |name: &str, v: i64, range: &str| {
        u32::try_from(v).map_err(|_| value_error(format!("{name} {range}, got {v}")))
    };
    let mut scene = scene.clone();
    if let Some(w) = overrides.width {
        scene.render.width = as_u32("width", w, &side)?;
    }
    if let Some(h) = overrides.height {
        scene.render.height = as_u32("height", h, &side)?;
    }
    if let Some(n) = overrides.samples {
        scene.render.samples = as_u32("samples", n, "must be 1, 4, 8 or 16")?;
    }
    scene.validate().map_err(|bad| {
        let key = bad.key.strip_prefix("render.").unwrap_or(&bad.key);
        value_error(format!("{key} {}", bad.problem))
    })?;
    Ok(scene)
}

/// Renders `core`'s scene with `overrides` and the per-term `layers` without the GIL, then
/// hands the frame to `take` (still without the GIL) for what the caller keeps of it.
fn render_frame<T: Send>(
    py: Python<'_>,
    core: &SceneCore,
    overrides: Overrides,
    layers: &[Aov],
    threads: Option<usize>,
    take: impl FnOnce(&mut Frame, Encoding, FrameCost) -> T + Send,
) -> PyResult<T> {
    if threads == Some(0) {
        return Err(value_error("threads must be at least 1"));
    }
    let scene = overridden(&core.scene, overrides)?;
    let (kept, warnings) = py.detach(|| -> PyResult<_> {
        let (world, warnings) = core.world(&scene)?;
        let mut drawer = take_drawer(threads)?;
        let options = RenderOptions {
            layers,
            progress: None,
        };
        let stats = drawer
            .renderer
            .render_into(&world, &options, &mut drawer.frame);
        let kept = take(&mut drawer.frame, world.encoding, FrameCost { stats });
        give_back(drawer);
        Ok((kept, warnings))
    })?;
    warn_all(py, &warnings)?;
    Ok(kept)
}

fn idle_drawers() -> std::sync::MutexGuard<'static, Vec<Drawer>> {
    IDLE_DRAWERS
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner())
}

fn take_drawer(threads: Option<usize>) -> PyResult<Drawer> {
    let mut idle = idle_drawers();
    match idle.iter().position(|d| d.threads == threads) {
        Some(i) => Ok(idle.swap_remove(i)),
        None => Ok(Drawer {
            threads,
            renderer: Renderer::new(threads).map_err(|e| value_error(e.to_string()))?,
            frame: Frame::default(),
        }),
    }
}

fn give_back(drawer: Drawer) {
    idle_drawers().push(drawer);
}

/// The images of a frame, as `render` hands them over: the final image and each colour term
/// as 8-bit RGB bytes, depth and shadow as one float a pixel.
struct FrameImages {
    height: usize,
    width: usize,
    final_rgb: Vec<u8>,
    terms: Vec<(Aov, TermPixels)>,
}

/// One term's pixels.
enum TermPixels {
    Rgb(Vec<u8>),
    Plane(Vec<f32>),
}

impl FrameImages {
    fn of(frame: &mut Frame, encoding: Encoding, layers: &[Aov]) -> Result<FrameImages, String> {
        let rgb = |frame: &Frame, aov: Aov| frame.rgb8(aov, encoding).map_err(|e| e.to_string());
        let mut terms = Vec::new();
        for &aov in layers {
            let pixels = match aov {
                Aov::Depth => TermPixels::Plane(frame.depth.clone()),
                Aov::DepthLinear => TermPixels::Plane(frame.linear_depth()),
                Aov::Shadow => {
                    let layer = frame.layer(Aov::Shadow).unwrap_or_default();
                    TermPixels::Plane(layer.iter().map(|v| v.x).collect())
                }
                _ => TermPixels::Rgb(rgb(frame, aov)?),
            };
            terms.push((aov, pixels));
        }
        let final_rgb = match frame.layer(Aov::Final) {
            Some(_) => rgb(frame, Aov::Final)?,
            None if frame.encoding == encoding => final_rgb(frame),
            None => return Err(format!("the frame is {:?}-encoded", frame.encoding)),
        };
        Ok(FrameImages {
            height: frame.height as usize,
            width: frame.width as usize,
            final_rgb,
            terms,
        })
    }
}

/// The final image's RGB bytes from its packed words ([`Frame::rgba`]: red in the lowest
/// byte, then green and blue): what `Frame::rgb8` gives, written into a buffer of the right
/// size at once.
fn final_rgb(frame: &Frame) -> Vec<u8> {
    let mut rgb = vec![0u8; frame.rgba.len() * 3];
    for (pixel, word) in rgb.chunks_exact_mut(3).zip(&frame.rgba) {
        pixel.copy_from_slice(&word.to_le_bytes()[..3]);
    }
    rgb
}

/// Renders a scene; returns a dict of NumPy arrays: `final` and each term asked for (see
/// `phong.render`, which wraps this).
#[pyfunction]
#[pyo3(signature = (scene, width=None, height=None, samples=None, aovs=Vec::new(), threads=None))]
pub fn render<'py>(
    py: Python<'py>,
    scene: &SceneCore,
    width: Option<i64>,
    height: Option<i64>,
    samples: Option<i64>,
    aovs: Vec<String>,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let layers = parse_aovs(&aovs)?;
    let overrides = Overrides {
        width,
        height,
        samples,
    };
    let images = render_frame(
        py,
        scene,
        overrides,
        &layers,
        threads,
        |frame, encoding, _| FrameImages::of(frame, encoding, &layers),
    )?
    .map_err(value_error)?;
    let (h, w) = (images.height, images.width);
    let out = PyDict::new(py);
    out.set_item("final", image_array(py, images.final_rgb, h, w, 3))?;
    for (aov, pixels) in images.terms {
        match pixels {
            TermPixels::Rgb(rgb) => out.set_item(aov.name(), image_array(py, rgb, h, w, 3))?,
            TermPixels::Plane(values) => out.set_item(aov.name(), plane_array(py, values, h, w))?,
        }
    }
    Ok(out)
}

/// Renders a scene and returns the final image's PNG file bytes: the bytes `phong render`
/// writes for the same scene and overrides.
#[pyfunction]
#[pyo3(signature = (scene, width=None, height=None, samples=None, threads=None))]
pub fn render_png<'py>(
    py: Python<'py>,
    scene: &SceneCore,
    width: Option<i64>,
    height: Option<i64>,
    samples: Option<i64>,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyBytes>> {
    let overrides = Overrides {
        width,
        height,
        samples,
    };
    let png = render_frame(py, scene, overrides, &[], threads, |frame, encoding, _| {
        frame.png(Aov::Final, encoding)
    })?
    .map_err(|e| value_error(e.to_string()))?;
    Ok(PyBytes::new(py, &png))
}

/// Renders a scene once and says what the frame cost: the counts and the milliseconds per
/// stage that `phong render --stats` prints.
#[pyfunction]
#[pyo3(signature = (scene, width=None, height=None, samples=None, threads=None))]
pub fn render_stats<'py>(
    py: Python<'py>,
    scene: &SceneCore,
    width: Option<i64>,
    height: Option<i64>,
    samples: Option<i64>,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let overrides = Overrides {
        width,
        height,
        samples,
    };
    let cost = render_frame(py, scene, overrides, &[], threads, |_, _, cost| cost)?;
    let s = cost.stats;
    let t = s.times;
    let out = PyDict::new(py);
    out.set_item("triangles_in", s.triangles_in)?;
    out.set_item("triangles_degenerate", s.triangles_degenerate)?;
    out.set_item("triangles_clipped", s.triangles_clipped)?;
    out.set_item("triangles_after_clip", s.triangles_after_clip)?;
    out.set_item("fragments_rasterized", s.fragments_rasterized)?;
    out.set_item("fragments_shaded", s.fragments_shaded)?;
    out.set_item("samples_covered", s.samples_covered)?;
    let ms = |d: std::time::Duration| d.as_secs_f64() * 1e3;
    let stages = [
        ("shadows", t.shadows),
        ("vertex", t.vertex),
        ("setup", t.setup),
        ("binning", t.binning),
        ("raster", t.raster),
        ("shading", t.shading),
        ("resolve", t.resolve),
    ];
    let times = PyDict::new(py);
    for (name, d) in stages {
        times.set_item(name, ms(d))?;
    }
    let total: f64 = stages.iter().map(|(_, d)| ms(*d)).sum();
    times.set_item("total", total)?;
    out.set_item("ms", times)?;
    Ok(out)
}

/// PNG file bytes of an `(H, W, 3)` uint8 image by the library's encoder (what `phong render`
/// writes for a final image of these pixels; `srgb` marks the file sRGB-encoded).
#[pyfunction]
pub fn encode_png<'py>(
    py: Python<'py>,
    pixels: PyReadonlyArray3<'py, u8>,
    srgb: bool,
) -> PyResult<Bound<'py, PyBytes>> {
    let view = pixels.as_array();
    let (h, w, channels) = view.dim();
    if channels != 3 {
        return Err(value_error(format!(
            "the image must have shape (H, W, 3), got ({h}, {w}, {channels})"
        )));
    }
    let side = |v: usize| {
        u32::try_from(v)
            .ok()
            .filter(|&v| v > 0 && v <= MAX_IMAGE_SIDE)
    };
    let (Some(width), Some(height)) = (side(w), side(h)) else {
        return Err(value_error(format!(
            "the image must be 1 to {MAX_IMAGE_SIDE} pixels a side, got {w}x{h}"
        )));
    };
    let rgba: Vec<u32> = (view.rows().into_iter())
        .map(|p| phong::color::pack_rgba(p[0].into(), p[1].into(), p[2].into()))
        .collect();
    let encoding = match srgb {
        true => Encoding::Srgb,
        false => Encoding::Linear,
    };
    let frame = Frame {
        width,
        height,
        rgba,
        encoding,
        ..Frame::default()
    };
    let png = py
        .detach(|| frame.png(Aov::Final, encoding))
        .map_err(|e| value_error(e.to_string()))?;
    Ok(PyBytes::new(py, &png))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn final_rgb_is_what_the_frame_gives_in_both_encodings() {
        for encoding in [Encoding::Linear, Encoding::Srgb] {
            let mut scene = Scene::default_scene();
            scene.render.width = 40;
            scene.render.height = 24;
            scene.render.encoding = encoding;
            let world = scene
                .to_world(Path::new("."))
                .expect("the default scene builds");
            let mut renderer = Renderer::new(Some(1)).expect("one thread");
            let (frame, _) = renderer.render(&world, &RenderOptions::default());
            let expected = frame.rgb8(Aov::Final, encoding).expect("the final image");
            assert_eq!(final_rgb(&frame), expected);
        }
    }
}
