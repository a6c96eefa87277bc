//! `phong`: render scenes and meshes with the Phong reflection model from the command line.
//! Glue only: parse arguments, load, call the library, write files, print progress and stats.

#![allow(clippy::print_stderr)]

/// `println!` that survives a closed pipe: when standard output is gone (`phong info FILE |
/// head -1`), nothing more can be said, and the program ends quietly with success instead of
/// panicking (what it wrote to files is complete: they are written whole, then renamed).
macro_rules! say {
    ($($arg:tt)*) => {
        $crate::write_stdout(format_args!("{}\n", format_args!($($arg)*)))
    };
}

/// [`say!`] without the newline.
macro_rules! say_raw {
    ($($arg:tt)*) => {
        $crate::write_stdout(format_args!($($arg)*))
    };
}

/// Writes to standard output; a closed pipe ends the program (see [`say!`]), any other error
/// is reported on standard error and ends it with failure.
fn write_stdout(text: std::fmt::Arguments) {
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_fmt(text).and_then(|()| out.flush()) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        eprintln!("error: cannot write to standard output: {e}");
        std::process::exit(1);
    }
}

mod animation;
mod bench_cmd;
mod contact_sheet;
mod convert_cmd;
mod dump_cmd;
mod image;
mod info_cmd;
mod key_path;
mod output;
mod plot;
mod plot_text;
mod progress;
mod render_cmd;
mod scene_args;
mod scene_source;
mod simplify_cmd;
mod sweep;
mod text;
mod turntable;
mod view;
mod view_url;

use clap::{Parser, Subcommand};
use std::io::Write;
use std::process::ExitCode;

/// The Phong reflection model on a z-buffer rasterizer: exact reference renders on the CPU.
#[derive(Parser)]
#[command(name = "phong", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Render a scene file (or the built-in default scene, or one mesh) to PNG.
    Render(render_cmd::RenderArgs),
    /// Print a scene as TOML.
    Scene(PrintSceneArgs),
    /// Print a mesh's vertex and triangle counts, bounds, and whether it is closed and manifold.
    Info(info_cmd::InfoArgs),
    /// Convert a mesh between OBJ, PLY, STL, glTF and GLB (by extension).
    Convert(convert_cmd::ConvertArgs),
    /// Reduce a mesh's triangle count (Garland–Heckbert quadric edge collapse).
    Simplify(simplify_cmd::SimplifyArgs),
    /// Time N frames of a scene: median and spread per frame and per stage.
    Bench(bench_cmd::BenchArgs),
    /// Write the world a scene builds (triangles, materials, lights, camera) for external renderers.
    DumpWorld(dump_cmd::DumpArgs),
    /// Explore the lighting interactively in the browser (WebGL2), with CPU reference renders.
    View(view::ViewArgs),
    /// Render a scene once per value of one or two keys, as a labelled contact sheet.
    Sweep(sweep::SweepArgs),
    /// Render the camera orbiting its target as an animated PNG or a GIF.
    Turntable(turntable::TurntableArgs),
    /// Plot the model's curves: attenuation f_att(d), the specular lobe, the diffuse cos θ.
    Plot(plot::PlotArgs),
    /// Print the `phong view` address that opens a scene (with edits) in the viewer.
    ViewUrl(view_url::ViewUrlArgs),
}

#[derive(clap::Args)]
struct PrintSceneArgs {
    /// Print the built-in default scene (rendering it gives the same bytes as `phong render`).
    #[arg(long, conflicts_with = "mesh")]
    default: bool,
    /// Print the automatic scene of `phong render --mesh FILE` (camera framing the mesh, light rig).
    #[arg(long, value_name = "FILE")]
    mesh: Option<std::path::PathBuf>,
    /// Print it as JSON instead of TOML.
    #[arg(long)]
    json: bool,
}

fn scene_cmd(args: &PrintSceneArgs) -> Result<(), String> {
    let scene = match (&args.mesh, args.default) {
        (Some(path), _) => {
            let loaded = phong::mesh::load_mesh(path).map_err(|e| e.to_string())?;
            let info = phong::mesh::mesh_info(&loaded.mesh);
            let has_materials = !loaded.mesh.face_materials.is_empty();
            let (min, max) = (info.bounds_min, info.bounds_max);
            phong::scene::mesh_scene(&path.to_string_lossy(), min, max, has_materials)
        }
        (None, true) => phong::scene::Scene::default_scene(),
        (None, false) => {
            return Err("nothing to print: use `phong scene --default` or `--mesh FILE`".into());
        }
    };
    if args.json {
        say!("{}", scene.to_json_string());
    } else {
        say_raw!("{}", scene.to_toml_string());
    }
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Render(args) => render_cmd::run(args),
        Command::Scene(args) => scene_cmd(args),
        Command::Bench(args) => bench_cmd::run(args),
        Command::Info(args) => info_cmd::run(args),
        Command::Convert(args) => convert_cmd::run(args),
        Command::Simplify(args) => simplify_cmd::run(args),
        Command::DumpWorld(args) => dump_cmd::run(args),
        Command::View(args) => view::run(args),
        Command::Sweep(args) => sweep::run(args),
        Command::Turntable(args) => turntable::run(args),
        Command::Plot(args) => plot::run(args),
        Command::ViewUrl(args) => view_url::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
    }
}
