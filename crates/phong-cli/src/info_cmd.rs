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
    for warning in &loaded.warnings {
        eprintln!("{warning}");
    }
    let mesh = &loaded.mesh;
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
    say!("normals:     {}", yes_no(!mesh.normals.is_empty()));
    say!("uvs:         {}", yes_no(!mesh.uvs.is_empty()));
    say!("closed:      {} (by position)", yes_no(info.closed));
    say!("seam vertices: {}", info.seam_vertices);
    say!("manifold:    {}", yes_no(info.manifold));
    say!("degenerate:  {}", info.degenerate_triangles);
    say!("materials:   {}", mesh.materials.len());
    for (i, m) in mesh.materials.iter().enumerate() {
        let faces = (mesh.face_materials.iter())
            .filter(|&&f| f == i as u32)
            .count();
        let c = m.color * m.kd;
        let texture = match &m.texture {
            Some(t) => format!(
                ", texture {} ({}x{})",
                t.image.source, t.image.width, t.image.height
            ),
            None => String::new(),
        };
        say!(
            "  {i}: {} ({faces} triangles): Kd {} {} {}, ks {}, shininess {}{texture}",
            m.name,
            c.x,
            c.y,
            c.z,
            m.ks,
            m.shininess
        );
    }
    let without = (mesh.face_materials.iter())
        .filter(|&&f| f == phong::mesh::NO_MATERIAL)
        .count();
    if mesh.face_materials.is_empty() || without > 0 {
        let count = if mesh.face_materials.is_empty() {
            mesh.indices.len()
        } else {
            without
        };
        say!("  (none): {count} triangles with the default material");
    }
    Ok(())
}
