//! `phong simplify IN -o OUT (--ratio R | --triangles N) [--max-error E] [--lock-boundary]`:
//! Garland–Heckbert edge collapse, with the surface error it caused measured afterwards.

use clap::Args;
use phong::simplify::error::surface_error;
use phong::simplify::{SimplifyOptions, bbox_diagonal, simplify};
use std::path::PathBuf;
use std::time::Instant;

/// Options of `phong simplify`.
#[derive(Args)]
#[command(group = clap::ArgGroup::new("target").required(true).args(["ratio", "triangles"]))]
pub struct SimplifyArgs {
    /// Input mesh (OBJ, PLY, STL, glTF, GLB).
    #[arg(value_name = "IN")]
    input: PathBuf,
    /// Output mesh; the format follows the extension. Written atomically.
    #[arg(short, long, value_name = "OUT")]
    output: PathBuf,
    /// Keep this fraction of the triangles, in (0, 1].
    #[arg(long, value_name = "R")]
    ratio: Option<f64>,
    /// Keep this many triangles.
    #[arg(long, value_name = "N")]
    triangles: Option<usize>,
    /// Stop before a collapse whose quadric error (an estimate of how far it moves the surface)
    /// exceeds E × the bounding-box diagonal.
    #[arg(long, value_name = "E")]
    max_error: Option<f32>,
    /// Never move or remove vertices on open boundaries.
    #[arg(long)]
    lock_boundary: bool,
    /// Surface samples for the error measurement (0 skips it).
    #[arg(long, value_name = "N", default_value_t = 200_000)]
    samples: usize,
}

/// The target triangle count from `--ratio` or `--triangles`.
fn target(args: &SimplifyArgs, before: usize) -> Result<usize, String> {
    match (args.ratio, args.triangles) {
        (Some(r), _) if !(r > 0.0 && r <= 1.0) => {
            Err(format!("--ratio must be in (0, 1], got {r}"))
        }
        (Some(r), _) => Ok(((before as f64 * r).round() as usize).max(1)),
        (None, Some(0)) => Err("--triangles must be at least 1".into()),
        (None, Some(n)) => Ok(n),
        (None, None) => Err("give --ratio or --triangles".into()),
    }
}

pub fn run(args: &SimplifyArgs) -> Result<(), String> {
    if let Some(e) = args.max_error.filter(|e| !(e.is_finite() && *e >= 0.0)) {
        return Err(format!("--max-error must be a finite number >= 0, got {e}"));
    }
    let loaded = phong::mesh::load_mesh(&args.input).map_err(|e| e.to_string())?;
    let before = loaded.mesh.indices.len();
    let options = SimplifyOptions {
        target_triangles: target(args, before)?,
        max_error: args.max_error,
        lock_boundary: args.lock_boundary,
    };
    let start = Instant::now();
    let result = simplify(&loaded.mesh, &options);
    let ms = start.elapsed().as_secs_f64() * 1e3;
    phong::mesh::save_mesh(&args.output, &result.mesh).map_err(|e| e.to_string())?;
    say!("wrote {}", args.output.display());
    say!(
        "triangles: {before} -> {} (target {})",
        result.triangles_after,
        options.target_triangles
    );
    say!("time:      {ms:.1} ms");
    if result.stopped_by_error {
        say!("stopped short of the target: the next collapse would exceed --max-error");
    }
    if args.samples > 0 {
        let e = surface_error(&loaded.mesh, &result.mesh, args.samples, 1);
        let diag = bbox_diagonal(&loaded.mesh.positions);
        say!(
            "error:     mean {:.3e}, Hausdorff {:.3e} (of the bounding-box diagonal {diag:.4}; {} samples each way)",
            e.mean,
            e.hausdorff,
            args.samples
        );
    }
    Ok(())
}
