//! `phong render`: scene file, default scene or `--mesh`, CLI overrides, progress, outputs.

use crate::output::{term_path, write_atomic};
use crate::scene_args::SceneArgs;
use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use phong::{Aov, RenderOptions, RenderStats, Renderer, World};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// Options of `phong render`.
#[derive(Args)]
pub struct RenderArgs {
    #[command(flatten)]
    scene: SceneArgs,
    /// Output PNG; per-term images go beside it as <stem>.<term>.png.
    #[arg(short, long, value_name = "OUT.png", default_value = "phong.png")]
    output: PathBuf,
    /// Per-term images to write as well: a comma-separated list of ambient, diffuse, specular,
    /// unlit, normal, depth, depth_linear, shadow, or `all` [default: none].
    #[arg(long, value_name = "TERMS", value_delimiter = ',')]
    aov: Vec<String>,
    /// Print triangle, fragment and per-stage time counts.
    #[arg(long)]
    stats: bool,
}

/// Parses `--aov` into the per-term images (`all` = every one).
fn parse_aovs(list: &[String]) -> Result<Vec<Aov>, String> {
    let mut out = Vec::new();
    for name in list.iter().map(|s| s.trim()).filter(|s| !s.is_empty()) {
        let items: Vec<Aov> = if name == "all" {
            Aov::TERMS.to_vec()
        } else {
            match name.parse::<Aov>()? {
                Aov::Final => return Err("--aov: the final image is always written".into()),
                aov => vec![aov],
            }
        };
        for aov in items {
            if !out.contains(&aov) {
                out.push(aov);
            }
        }
    }
    Ok(out)
}

/// A progress bar that appears only once the work has taken a second, and only on a terminal.
fn progress_bar() -> (ProgressBar, Instant, AtomicBool) {
    let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::hidden());
    if let Ok(style) = ProgressStyle::with_template("{spinner} rendering [{bar:30}] {percent}%") {
        bar.set_style(style.progress_chars("=> "));
    }
    (bar, Instant::now(), AtomicBool::new(false))
}

pub fn run(args: &RenderArgs) -> Result<(), String> {
    let aovs = parse_aovs(&args.aov)?;
    let png = args
        .output
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("png"));
    if !png {
        return Err(format!(
            "{}: phong writes PNG images; give the output a .png name",
            args.output.display()
        ));
    }
    let world = args.scene.world()?;
    let (bar, start, shown) = progress_bar();
    let progress = |done: usize, total: usize| {
        if !shown.load(Ordering::Relaxed) && start.elapsed() > Duration::from_secs(1) {
            shown.store(true, Ordering::Relaxed);
            bar.set_draw_target(ProgressDrawTarget::stderr());
        }
        bar.set_length(total as u64);
        bar.set_position(done as u64);
    };
    let options = RenderOptions {
        layers: &aovs,
        progress: Some(&progress),
    };
    let mut renderer = Renderer::new(args.scene.threads).map_err(|e| e.to_string())?;
    let (frame, stats) = renderer.render(&world, &options);
    bar.finish_and_clear();
    let mut files = vec![(args.output.clone(), frame.png(Aov::Final, world.encoding))];
    for &aov in &aovs {
        files.push((
            term_path(&args.output, aov.name()),
            frame.png(aov, world.encoding),
        ));
    }
    for (path, png) in files {
        let bytes = png.map_err(|e| format!("{}: {e}", path.display()))?;
        write_atomic(&path, &bytes)?;
        say!(
            "wrote {} ({}x{})",
            path.display(),
            frame.width,
            frame.height
        );
    }
    if args.stats {
        print_stats(&world, &stats);
    }
    Ok(())
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

fn print_stats(world: &World, s: &RenderStats) {
    let t = &s.times;
    say!("triangles in:          {}", s.triangles_in);
    say!("  degenerate skipped:  {}", s.triangles_degenerate);
    say!("  cut by clipping:     {}", s.triangles_clipped);
    say!("triangles after clip:  {}", s.triangles_after_clip);
    say!("fragments rasterized:  {}", s.fragments_rasterized);
    say!(
        "samples covered:       {} ({} per pixel)",
        s.samples_covered,
        world.samples.count()
    );
    say!("fragments shaded:      {}", s.fragments_shaded);
    say!(
        "lights: {}, image: {}x{}",
        world.lights.len(),
        world.viewport.width,
        world.viewport.height
    );
    let total = t.shadows + t.vertex + t.setup + t.binning + t.raster + t.shading + t.resolve;
    if world.shadows.mode != phong::ShadowMode::None {
        // Shadow rays are traced (or maps read) while shading; this is what they read.
        let what = match world.shadows.mode {
            phong::ShadowMode::Map => "to draw the shadow maps",
            _ => "to build the hierarchy",
        };
        say!("shadows (ms): {:.2} {what}", ms(t.shadows));
    }
    say!(
        "time (ms): vertex {:.2}, setup {:.2}, binning {:.2}, raster {:.2}, shading {:.2}, resolve {:.2}, total {:.2}",
        ms(t.vertex),
        ms(t.setup),
        ms(t.binning),
        ms(t.raster),
        ms(t.shading),
        ms(t.resolve),
        ms(total)
    );
}
