//! `phong turntable`: the scene's camera orbiting its target about the camera's up axis, one
//! full turn in `--frames` steps, as an animated PNG or a GIF.
//!
//! Frame i puts the eye at `target + rotate(up, 2π·i/N)(position − target)`: the same
//! distance and height above the target as the scene's camera, the same up and field of view.
//! The frames are rendered in parallel (each one's tiles on the same pool); a frame's pixels do
//! not depend on the thread count, so neither does the file.

use crate::animation::Animation;
use crate::image::RgbImage;
use crate::output::{check_output, write_atomic};
use crate::progress;
use crate::scene_source::{SceneSource, parse_sets, size_edits};
use clap::Args;
use phong::glam::{Quat, Vec3};
use phong::{Aov, Camera, RenderOptions, Renderer, World};
use rayon::prelude::*;
use std::path::PathBuf;

/// Options of `phong turntable`.
#[derive(Args)]
pub struct TurntableArgs {
    /// Scene file (TOML, or JSON by extension). Default: the built-in default scene.
    #[arg(value_name = "SCENE.toml")]
    scene: Option<PathBuf>,
    /// Frames in one full turn.
    #[arg(long, value_name = "N", default_value_t = 36)]
    frames: u32,
    /// Frames per second of the animation.
    #[arg(long, value_name = "FPS", default_value_t = 12)]
    fps: u16,
    /// Set a scene key first, KEY=VALUE (as `phong sweep --set`).
    #[arg(long, value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Width of each frame in pixels [default: the scene's].
    #[arg(long, value_name = "W", allow_negative_numbers = true)]
    width: Option<i64>,
    /// Height of each frame in pixels [default: the scene's].
    #[arg(long, value_name = "H", allow_negative_numbers = true)]
    height: Option<i64>,
    /// Worker threads [default: one per core]. The file is the same for any count.
    #[arg(long, value_name = "N")]
    threads: Option<usize>,
    /// The animation: .png (animated PNG) or .gif.
    #[arg(short, long, value_name = "OUT.png|OUT.gif")]
    output: PathBuf,
}

/// The most frames a turntable takes (an hour at 1 fps; far more than a smooth turn needs).
const MAX_FRAMES: u32 = 3600;

/// `camera` turned about the axis through its target along its up direction by `angle`
/// radians (counter-clockwise seen from above, right-handed about `up`).
pub fn orbit(camera: &Camera, angle: f32) -> Camera {
    let axis = camera.up.normalize_or(Vec3::Y);
    let offset = camera.position - camera.target;
    Camera {
        position: camera.target + Quat::from_axis_angle(axis, angle) * offset,
        ..*camera
    }
}

/// Frame `i` of `count` of one turn of `world`'s camera.
fn render_frame(world: &World, i: u32, count: u32) -> Result<RgbImage, String> {
    let angle = std::f64::consts::TAU * f64::from(i) / f64::from(count);
    let mut view = world.clone();
    view.camera = orbit(&world.camera, angle as f32);
    let (frame, _) = Renderer::current_pool().render(&view, &RenderOptions::default());
    let pixels = frame
        .rgb8(Aov::Final, view.encoding)
        .map_err(|e| e.to_string())?;
    Ok(RgbImage {
        width: frame.width,
        height: frame.height,
        pixels,
    })
}

/// The `count` frames of one turn of `world`'s camera, rendered in parallel on the current
/// pool (each frame's tiles on the same pool), with a progress bar.
///
/// Frames go in batches of one per thread: a thread waiting for its frame's tiles may steal
/// work, and without batches it could start yet another frame, so that the frames in flight
/// (each with its world copy, buffers and shadow maps) would not be bounded by the threads.
fn render_turn(world: &World, count: u32) -> Result<Vec<RgbImage>, String> {
    let bar = progress::bar(count as usize, "rendering frames");
    let batch = rayon::current_num_threads().max(1) as u32;
    let mut frames = Vec::with_capacity(count as usize);
    for start in (0..count).step_by(batch as usize) {
        let done: Vec<Result<RgbImage, String>> = (start..(start + batch).min(count))
            .into_par_iter()
            .map(|i| {
                let frame = render_frame(world, i, count);
                bar.inc(1);
                frame
            })
            .collect();
        for frame in done {
            frames.push(frame?);
        }
    }
    bar.finish_and_clear();
    Ok(frames)
}

pub fn run(args: &TurntableArgs) -> Result<(), String> {
    let format = check_output(&args.output, "phong turntable", &["png", "gif"])?;
    if !(1..=MAX_FRAMES).contains(&args.frames) {
        return Err(format!(
            "--frames must be in [1, {MAX_FRAMES}], got {}",
            args.frames
        ));
    }
    if !(1..=100).contains(&args.fps) {
        return Err(format!("--fps must be in [1, 100], got {}", args.fps));
    }
    if args.threads == Some(0) {
        return Err("--threads: must be at least 1".into());
    }
    let mut edits = size_edits(args.width, args.height);
    edits.extend(parse_sets(&args.set)?);
    let mut source = SceneSource::open(args.scene.as_deref())?;
    let scene = source.scene_with(&edits.iter().collect::<Vec<_>>())?;
    let world = source.world(&scene)?;
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(n) = args.threads {
        pool = pool.num_threads(n);
    }
    let pool = pool.build().map_err(|e| format!("--threads: {e}"))?;
    let frames = pool.install(|| render_turn(&world, args.frames))?;
    let animation = Animation {
        frames,
        fps: args.fps,
    };
    let bytes = match format {
        "gif" => pool.install(|| animation.gif())?,
        _ => animation.apng()?,
    };
    write_atomic(&args.output, &bytes)?;
    say!(
        "wrote {} ({}x{}, {} frames at {} fps)",
        args.output.display(),
        world.viewport.width,
        world.viewport.height,
        args.frames,
        args.fps
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn camera() -> Camera {
        Camera {
            position: Vec3::new(0.0, 2.0, 5.0),
            target: Vec3::new(0.0, 1.0, 0.0),
            up: Vec3::Y,
            fov_y: 45.0,
            near: 0.1,
            far: 100.0,
        }
    }

    #[test]
    fn orbit_keeps_distance_and_height_and_turns_about_up() {
        let c = camera();
        let quarter = orbit(&c, std::f32::consts::FRAC_PI_2);
        // +z turned a quarter turn counter-clockwise about +y is +x.
        assert!((quarter.position - Vec3::new(5.0, 2.0, 0.0)).length() < 1e-5);
        assert_eq!((quarter.target, quarter.up), (c.target, c.up));
        let full = orbit(&c, std::f32::consts::TAU);
        assert!((full.position - c.position).length() < 1e-5);
    }
}
