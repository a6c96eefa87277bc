//! A small driver for `phong::simplify`, used by `bench/simplify_vs.py`.
//!
//! ```text
//! simplify_tool IN.ply OUT.ply (--ratio R | --target N) [--max-error E] [--lock-boundary]
//!               [--warm N]
//! simplify_tool --measure ORIGINAL.ply SIMPLIFIED.ply [--samples N] [--seed S]
//! ```
//!
//! Both print one JSON object on stdout. The first reports the time of `simplify` alone (no I/O)
//! in milliseconds: `ms` for the first call in this fresh process (cold: its memory is new to
//! the process, so every page of it faults in), and with
//! `--warm N` also `warm_ms`, the median of N more calls on the same input (as in a long-running
//! process, such as the viewer's, or meshoptimizer's in a Python session). The second reports
//! the two-sided surface error and the manifoldness of SIMPLIFIED.
//! PLY files are binary little-endian with `float x, y, z` vertices (other vertex properties must
//! be floats too and are skipped) and `uchar`-counted `int` or `uint` triangle lists.
#![allow(clippy::print_stdout)]

use phong::mesh::Mesh;
use phong::simplify::{SimplifyOptions, error::surface_error, manifold_report, simplify};
use std::path::Path;
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = if args.first().map(String::as_str) == Some("--measure") {
        measure(&args[1..])
    } else {
        run(&args)
    };
    match result {
        Ok(json) => println!("{json}"),
        Err(e) => {
            eprintln!("simplify_tool: {e}");
            std::process::exit(2);
        }
    }
}

/// The value after flag `name`, parsed.
fn flag<T: std::str::FromStr>(args: &[String], name: &str) -> Result<Option<T>, String> {
    match args.iter().position(|a| a == name) {
        None => Ok(None),
        Some(i) => {
            let v = args.get(i + 1).ok_or(format!("{name} needs a value"))?;
            v.parse()
                .map(Some)
                .map_err(|_| format!("bad value for {name}: {v}"))
        }
    }
}

fn run(args: &[String]) -> Result<String, String> {
    let [input, output] = [0, 1].map(|i| args.get(i).cloned().unwrap_or_default());
    if input.is_empty() || output.is_empty() {
        return Err("usage: simplify_tool IN.ply OUT.ply (--ratio R | --target N)".into());
    }
    let mesh = read_ply(Path::new(&input))?;
    let target = match (
        flag::<usize>(args, "--target")?,
        flag::<f64>(args, "--ratio")?,
    ) {
        (Some(t), _) => t,
        (None, Some(r)) => (mesh.indices.len() as f64 * r).round() as usize,
        _ => return Err("give --target or --ratio".into()),
    };
    let opts = SimplifyOptions {
        target_triangles: target,
        max_error: flag(args, "--max-error")?,
        lock_boundary: args.iter().any(|a| a == "--lock-boundary"),
    };
    let warm_calls = flag::<usize>(args, "--warm")?.unwrap_or(0);
    let start = Instant::now();
    let out = simplify(&mesh, &opts);
    let ms = start.elapsed().as_secs_f64() * 1e3;
    let mut warm: Vec<f64> = (0..warm_calls)
        .map(|_| {
            let start = Instant::now();
            let again = simplify(&mesh, &opts);
            let ms = start.elapsed().as_secs_f64() * 1e3;
            assert!(
                again == out,
                "simplify gave a different result on the same input"
            );
            ms
        })
        .collect();
    warm.sort_by(f64::total_cmp);
    let warm_ms = warm.get(warm.len() / 2).copied();
    write_ply(Path::new(&output), &out.mesh)?;
    let report = manifold_report(&out.mesh);
    Ok(serde_json::json!({
        "ms": ms,
        "warm_ms": warm_ms,
        "target": target,
        "triangles_before": out.triangles_before,
        "triangles_after": out.triangles_after,
        "stopped_by_error": out.stopped_by_error,
        "max_collapse_error": out.max_collapse_error,
        "closed_manifold": report.is_closed_manifold(),
        "manifold": report,
    })
    .to_string())
}

fn measure(args: &[String]) -> Result<String, String> {
    let (Some(a), Some(b)) = (args.first(), args.get(1)) else {
        return Err("usage: simplify_tool --measure ORIGINAL.ply SIMPLIFIED.ply".into());
    };
    let (a, b) = (read_ply(Path::new(a))?, read_ply(Path::new(b))?);
    let samples = flag(args, "--samples")?.unwrap_or(500_000);
    let seed = flag(args, "--seed")?.unwrap_or(1);
    let e = surface_error(&a, &b, samples, seed);
    let report = manifold_report(&b);
    Ok(serde_json::json!({
        "error": e,
        "triangles": b.indices.len(),
        "closed_manifold": report.is_closed_manifold(),
        "manifold": report,
    })
    .to_string())
}

/// Reads a mesh with the library's loaders.
fn read_ply(path: &Path) -> Result<Mesh, String> {
    phong::mesh::load_mesh(path)
        .map(|m| m.mesh)
        .map_err(|e| e.to_string())
}

/// Writes a mesh with the library's writers (atomically).
fn write_ply(path: &Path, mesh: &Mesh) -> Result<(), String> {
    phong::mesh::save_mesh(path, mesh).map_err(|e| e.to_string())
}
