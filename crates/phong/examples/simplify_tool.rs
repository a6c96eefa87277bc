//! A small driver for `phong::simplify`, used by `bench/simplify_vs.py`.
//!
//! ```text
//! simplify_tool IN.ply OUT.ply (--ratio R | --target N) [--max-error E] [--lock-boundary]
//! simplify_tool --measure ORIGINAL.ply SIMPLIFIED.ply [--samples N] [--seed S]
//! ```
//!
//! Both print one JSON object on stdout. The first reports the time of `simplify` alone (no I/O)
//! in milliseconds; the second the two-sided surface error and the manifoldness of SIMPLIFIED.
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
    let start = Instant::now();
    let out = simplify(&mesh, &opts);
    let ms = start.elapsed().as_secs_f64() * 1e3;
    write_ply(Path::new(&output), &out.mesh)?;
    let report = manifold_report(&out.mesh);
    Ok(serde_json::json!({
        "ms": ms,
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

/// Reads the binary little-endian PLY subset described in the module docs.
fn read_ply(path: &Path) -> Result<Mesh, String> {
    let err = |m: &str| format!("{}: {m}", path.display());
    let bytes = std::fs::read(path).map_err(|e| err(&e.to_string()))?;
    let end = bytes
        .windows(11)
        .position(|w| w == b"end_header\n")
        .ok_or_else(|| err("no end_header"))?
        + 11;
    let header = std::str::from_utf8(&bytes[..end]).map_err(|_| err("header not text"))?;
    let (mut nv, mut nf, mut vprops, mut in_vertex) = (0usize, 0usize, 0usize, false);
    for line in header.lines() {
        let w: Vec<&str> = line.split_whitespace().collect();
        match w.as_slice() {
            ["format", f, ..] if *f != "binary_little_endian" => return Err(err("not binary LE")),
            ["element", "vertex", n] => {
                (nv, in_vertex) = (n.parse().map_err(|_| err("count"))?, true)
            }
            ["element", "face", n] => {
                (nf, in_vertex) = (n.parse().map_err(|_| err("count"))?, false)
            }
            ["property", "float", _] if in_vertex => vprops += 1,
            ["property", t, _] if in_vertex => return Err(err(&format!("vertex property {t}"))),
            _ => {}
        }
    }
    let need = end + 4 * vprops * nv + 13 * nf;
    if vprops < 3 || bytes.len() < need {
        return Err(err("truncated or missing x y z"));
    }
    let f32_at = |o: usize| f32::from_le_bytes(bytes[o..o + 4].try_into().unwrap());
    let stride = 4 * vprops;
    let positions = (0..nv)
        .map(|i| {
            let o = end + stride * i;
            phong::glam::Vec3::new(f32_at(o), f32_at(o + 4), f32_at(o + 8))
        })
        .collect();
    let mut o = end + stride * nv;
    let mut indices = Vec::with_capacity(nf);
    for _ in 0..nf {
        if bytes[o] != 3 {
            return Err(err("faces must be triangles"));
        }
        let i =
            |k: usize| u32::from_le_bytes(bytes[o + 1 + 4 * k..o + 5 + 4 * k].try_into().unwrap());
        indices.push([i(0), i(1), i(2)]);
        o += 13;
    }
    Ok(Mesh {
        positions,
        normals: Vec::new(),
        indices,
    })
}

/// Writes `mesh` in the same PLY subset.
fn write_ply(path: &Path, mesh: &Mesh) -> Result<(), String> {
    let mut out = format!(
        "ply\nformat binary_little_endian 1.0\nelement vertex {}\nproperty float x\n\
         property float y\nproperty float z\nelement face {}\n\
         property list uchar int vertex_indices\nend_header\n",
        mesh.positions.len(),
        mesh.indices.len()
    )
    .into_bytes();
    for p in &mesh.positions {
        for c in p.to_array() {
            out.extend_from_slice(&c.to_le_bytes());
        }
    }
    for t in &mesh.indices {
        out.push(3);
        for i in t {
            out.extend_from_slice(&i.to_le_bytes());
        }
    }
    std::fs::write(path, out).map_err(|e| format!("{}: {e}", path.display()))
}
