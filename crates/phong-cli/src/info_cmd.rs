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
    say!("file:        {}", args.file.display());
    say!("vertices:    {}", info.vertices);
    say!("triangles:   {}", info.triangles);
    say!(
        "bounds:      ({}, {}, {}) .. ({}, {}, {})",
        lo.x,
        lo.y,
        lo.z,
        hi.x,
        hi.y,
        hi.z
    );
    say!(
        "size:        {} x {} x {}",
        hi.x - lo.x,
        hi.y - lo.y,
        hi.z - lo.z
    );
    say!("normals:     {}", yes_no(!loaded.mesh.normals.is_empty()));
    say!("closed:      {}", yes_no(info.closed));
    say!("manifold:    {}", yes_no(info.manifold));
    say!("degenerate:  {}", info.degenerate_triangles);
    Ok(())
}
