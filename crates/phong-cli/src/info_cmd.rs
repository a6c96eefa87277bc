//! `phong info FILE`: a mesh's size, bounds and topology.

use clap::Args;
use std::path::PathBuf;

/// Options of `phong info`.
#[derive(Args)]
pub struct InfoArgs {
    /// Mesh file (OBJ, PLY, STL, glTF, GLB).
    #[arg(value_name = "FILE")]
    file: PathBuf,
}

fn yes_no(b: bool) -> &'static str {
    if b { "yes" } else { "no" }
}

pub fn run(args: &InfoArgs) -> Result<(), String> {
    let loaded = phong::mesh::load_mesh(&args.file).map_err(|e| e.to_string())?;
    let info = phong::mesh::mesh_info(&loaded.mesh);
    let (lo, hi) = (info.bounds_min, info.bounds_max);
    println!("file:        {}", args.file.display());
    println!("vertices:    {}", info.vertices);
    println!("triangles:   {}", info.triangles);
    println!(
        "bounds:      ({}, {}, {}) .. ({}, {}, {})",
        lo.x, lo.y, lo.z, hi.x, hi.y, hi.z
    );
    println!(
        "size:        {} x {} x {}",
        hi.x - lo.x,
        hi.y - lo.y,
        hi.z - lo.z
    );
    println!("normals:     {}", yes_no(!loaded.mesh.normals.is_empty()));
    println!("closed:      {}", yes_no(info.closed));
    println!("manifold:    {}", yes_no(info.manifold));
    println!("degenerate:  {}", info.degenerate_triangles);
    Ok(())
}
