//! `phong convert IN OUT`: a mesh from one format to another (by extension).

use clap::Args;
use std::path::PathBuf;

/// Options of `phong convert`.
#[derive(Args)]
pub struct ConvertArgs {
    /// Input mesh (OBJ, PLY, STL, glTF, GLB).
    #[arg(value_name = "IN")]
    input: PathBuf,
    /// Output mesh; the format follows the extension. Written atomically.
    #[arg(value_name = "OUT")]
    output: PathBuf,
}

pub fn run(args: &ConvertArgs) -> Result<(), String> {
    let loaded = phong::mesh::load_mesh(&args.input).map_err(|e| e.to_string())?;
    phong::mesh::save_mesh(&args.output, &loaded.mesh).map_err(|e| e.to_string())?;
    say!(
        "wrote {} ({} vertices, {} triangles)",
        args.output.display(),
        loaded.mesh.positions.len(),
        loaded.mesh.indices.len()
    );
    Ok(())
}
