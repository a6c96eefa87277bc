//! `phong bench`: load once, render N frames, report the median and spread of the time per frame
//! and per stage (file loading and PNG encoding excluded).

use crate::scene_args::SceneArgs;
use clap::Args;
use phong::{RenderOptions, RenderStats, StageTimes};
use std::time::{Duration, Instant};

/// Options of `phong bench`.
#[derive(Args)]
pub struct BenchArgs {
    #[command(flatten)]
    scene: SceneArgs,
    /// Frames to time (after one untimed warm-up frame).
    #[arg(long, value_name = "N", default_value_t = 20)]
    frames: usize,
    /// Print one JSON object (`ms_median` is the median ms per frame) instead of a table.
    #[arg(long)]
    json: bool,
}

/// Median, minimum and maximum of a sample in milliseconds.
struct Spread {
    median: f64,
    min: f64,
    max: f64,
}

fn spread(mut ms: Vec<f64>) -> Spread {
    ms.sort_by(f64::total_cmp);
    let n = ms.len();
    let median = if n % 2 == 1 {
        ms[n / 2]
    } else {
        (ms[n / 2 - 1] + ms[n / 2]) / 2.0
    };
    Spread {
        median,
        min: ms[0],
        max: ms[n - 1],
    }
}

/// Reads one stage's time.
type StageOf = fn(&StageTimes) -> Duration;

/// The stages reported, by name.
const STAGES: [(&str, StageOf); 8] = [
    ("vertex", |t| t.vertex),
    ("setup_binning", |t| t.setup + t.binning),
    ("setup", |t| t.setup),
    ("binning", |t| t.binning),
    ("raster", |t| t.raster),
    ("shading", |t| t.shading),
    ("resolve", |t| t.resolve),
    ("shadows", |t| t.shadows),
];

pub fn run(args: &BenchArgs) -> Result<(), String> {
    if args.frames == 0 {
        return Err("--frames: must be at least 1".into());
    }
    let world = args.scene.world()?;
    let threads = args.scene.threads.unwrap_or_else(rayon_threads);
    let mut renderer = phong::Renderer::new(Some(threads)).map_err(|e| e.to_string())?;
    let options = RenderOptions::default();
    // One frame reused throughout, as an interactive program would (the warm-up allocates it).
    let mut frame = phong::Frame::default();
    let mut one = || {
        let start = Instant::now();
        let stats = renderer.render_into(&world, &options, &mut frame);
        (start.elapsed(), stats)
    };
    one();
    let (frames, stats): (Vec<Duration>, Vec<RenderStats>) =
        (0..args.frames).map(|_| one()).unzip();
    let total = spread(frames.iter().map(|d| d.as_secs_f64() * 1e3).collect());
    let stage = |f: fn(&StageTimes) -> Duration| {
        spread(
            stats
                .iter()
                .map(|s| f(&s.times).as_secs_f64() * 1e3)
                .collect(),
        )
    };
    let last = stats[stats.len() - 1];
    let (w, h) = (world.viewport.width, world.viewport.height);
    if args.json {
        let stages: Vec<String> = STAGES
            .iter()
            .map(|(name, f)| format!("\"{name}\": {:.4}", stage(*f).median))
            .collect();
        say!(
            "{{\"ms_median\": {:.4}, \"ms_min\": {:.4}, \"ms_max\": {:.4}, \"frames\": {}, \"threads\": {threads}, \"width\": {w}, \"height\": {h}, \"triangles\": {}, \"lights\": {}, \"samples\": {}, \"fragments_shaded\": {}, \"samples_covered\": {}, \"fragments_rasterized\": {}, \"stages_ms_median\": {{{}}}}}",
            total.median,
            total.min,
            total.max,
            args.frames,
            last.triangles_in,
            world.lights.len(),
            world.samples.count(),
            last.fragments_shaded,
            last.samples_covered,
            last.fragments_rasterized,
            stages.join(", ")
        );
        return Ok(());
    }
    say!(
        "{w}x{h}, {} samples, {} triangles, {} lights, {threads} threads, {} frames, {} fragments shaded, {} samples covered",
        world.samples.count(),
        last.triangles_in,
        world.lights.len(),
        args.frames,
        last.fragments_shaded,
        last.samples_covered
    );
    say!("{:<14} {:>9} {:>9} {:>9}", "ms", "median", "min", "max");
    say!(
        "{:<14} {:>9.3} {:>9.3} {:>9.3}",
        "frame",
        total.median,
        total.min,
        total.max
    );
    for (name, f) in &STAGES {
        let s = stage(*f);
        say!("{name:<14} {:>9.3} {:>9.3} {:>9.3}", s.median, s.min, s.max);
    }
    Ok(())
}

fn rayon_threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}
