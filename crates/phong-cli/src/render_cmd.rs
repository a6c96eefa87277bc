//! `phong render`: scene file, default scene or `--mesh`, CLI overrides, progress, outputs.

use crate::output::{term_path, write_atomic};
use clap::{Args, ValueEnum};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use phong::scene::{MeshCache, Scene, mesh_scene};
use phong::{Aov, RenderOptions, RenderStats, Shading, SpecularModel, World};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// Options of `phong render`.
#[derive(Args)]
pub struct RenderArgs {
    /// Scene file (TOML, or JSON by extension). Default: the built-in default scene.
    #[arg(value_name = "SCENE.toml", conflicts_with = "mesh")]
    scene: Option<PathBuf>,
    /// Render one mesh file (OBJ, PLY) with an automatic camera and light rig instead.
    #[arg(long, value_name = "FILE")]
    mesh: Option<PathBuf>,
    /// Output PNG; per-term images go beside it as <stem>.<term>.png.
    #[arg(short, long, value_name = "OUT.png", default_value = "phong.png")]
    output: PathBuf,
    /// Image width in pixels [default: the scene's, 800 if unset].
    #[arg(long, value_name = "W")]
    width: Option<u32>,
    /// Image height in pixels [default: the scene's, 600 if unset].
    #[arg(long, value_name = "H")]
    height: Option<u32>,
    /// Where the model is evaluated [default: the scene's, phong if unset].
    #[arg(long, value_enum)]
    shading: Option<ShadingArg>,
    /// Specular lobe [default: the scene's, phong if unset].
    #[arg(long, value_enum)]
    specular: Option<SpecularArg>,
    /// Per-term images to write as well: a comma-separated list of ambient, diffuse, specular,
    /// unlit, normal, depth, or `all` [default: none].
    #[arg(long, value_name = "TERMS", value_delimiter = ',')]
    aov: Vec<String>,
    /// Worker threads [default: one per core]. The output is the same for any count.
    #[arg(long, value_name = "N")]
    threads: Option<usize>,
    /// Print triangle, fragment and per-stage time counts.
    #[arg(long)]
    stats: bool,
}

#[derive(Clone, Copy, ValueEnum)]
enum ShadingArg {
    Flat,
    Gouraud,
    Phong,
}

#[derive(Clone, Copy, ValueEnum)]
enum SpecularArg {
    Phong,
    Blinn,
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

/// The scene to render, its folder (for relative mesh paths) and meshes already loaded.
fn load_scene(args: &RenderArgs) -> Result<(Scene, PathBuf, MeshCache), String> {
    let mut cache = MeshCache::new();
    if let Some(path) = &args.mesh {
        let loaded = phong::mesh::load_mesh(path).map_err(|e| e.to_string())?;
        let (min, max) = bounds(&loaded.mesh.positions)
            .ok_or_else(|| format!("{}: the mesh has no vertices", path.display()))?;
        let scene = mesh_scene(&path.to_string_lossy(), min, max);
        cache.insert(PathBuf::from(".").join(path), loaded.mesh);
        return Ok((scene, PathBuf::from("."), cache));
    }
    match &args.scene {
        Some(path) => {
            let scene = Scene::load(path).map_err(|e| e.to_string())?;
            let dir = path
                .parent()
                .map_or_else(|| PathBuf::from("."), Path::to_path_buf);
            Ok((scene, dir, cache))
        }
        None => Ok((Scene::default_scene(), PathBuf::from("."), cache)),
    }
}

fn bounds(points: &[phong::glam::Vec3]) -> Option<(phong::glam::Vec3, phong::glam::Vec3)> {
    let first = *points.first()?;
    Some(
        points
            .iter()
            .fold((first, first), |(lo, hi), p| (lo.min(*p), hi.max(*p))),
    )
}

/// Applies the command-line overrides and checks the result like a scene file.
fn apply_overrides(scene: &mut Scene, args: &RenderArgs) -> Result<(), String> {
    if let Some(w) = args.width {
        scene.render.width = w;
    }
    if let Some(h) = args.height {
        scene.render.height = h;
    }
    if let Some(s) = args.shading {
        scene.render.shading = match s {
            ShadingArg::Flat => Shading::Flat,
            ShadingArg::Gouraud => Shading::Gouraud,
            ShadingArg::Phong => Shading::Phong,
        };
    }
    if let Some(s) = args.specular {
        scene.render.specular = match s {
            SpecularArg::Phong => SpecularModel::Phong,
            SpecularArg::Blinn => SpecularModel::Blinn,
        };
    }
    scene.validate().map_err(|bad| {
        let flag = bad.key.strip_prefix("render.").unwrap_or(&bad.key);
        format!("--{flag} {}", bad.problem)
    })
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
    if args.threads == Some(0) {
        return Err("--threads: must be at least 1".into());
    }
    let (mut scene, dir, mut cache) = load_scene(args)?;
    apply_overrides(&mut scene, args)?;
    let world = scene
        .to_world_cached(&dir, &mut cache)
        .map_err(|e| e.to_string())?;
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
        threads: args.threads,
        layers: &aovs,
        progress: Some(&progress),
    };
    let (frame, stats) = phong::render(&world, &options).map_err(|e| e.to_string())?;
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
        println!(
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
    println!("triangles in:          {}", s.triangles_in);
    println!("  degenerate skipped:  {}", s.triangles_degenerate);
    println!("  cut by clipping:     {}", s.triangles_clipped);
    println!("triangles after clip:  {}", s.triangles_after_clip);
    println!("fragments rasterized:  {}", s.fragments_rasterized);
    println!("fragments shaded:      {}", s.fragments_shaded);
    println!(
        "lights: {}, image: {}x{}",
        world.lights.len(),
        world.viewport.width,
        world.viewport.height
    );
    let total = t.vertex + t.setup + t.binning + t.raster + t.shading + t.resolve;
    println!(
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
