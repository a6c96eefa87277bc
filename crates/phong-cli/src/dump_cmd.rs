//! `phong dump-world`: the world a scene builds (world-space triangles, materials, lights,
//! camera, settings) as one JSON header line followed by little-endian arrays, so an external
//! renderer (the llvmpipe comparison in `bench/vs_llvmpipe.py`) draws exactly the same
//! triangles with exactly the same parameters.
//!
//! Layout: `<JSON>\n`, then `positions` (f32 × 3 × vertices), `normals` (f32 × 3 × vertices),
//! `indices` (u32 × 3 × triangles, in submission order). Objects are contiguous triangle ranges
//! (`objects` in the header).

use crate::output::write_atomic;
use crate::scene_args::SceneArgs;
use clap::Args;
use phong::{Attenuation, Light, LightKind, World};
use serde_json::{Value, json};
use std::path::PathBuf;

/// Options of `phong dump-world`.
#[derive(Args)]
pub struct DumpArgs {
    #[command(flatten)]
    scene: SceneArgs,
    /// Output file.
    #[arg(short, long, value_name = "FILE")]
    output: PathBuf,
}

fn attenuation(a: Attenuation) -> Value {
    match a {
        Attenuation::Window { radius } => json!({"model": "window", "radius": radius}),
        Attenuation::InverseSquare => json!({"model": "inverse_square"}),
        Attenuation::Quadratic {
            constant,
            linear,
            quadratic,
        } => {
            json!({"model": "quadratic", "constant": constant, "linear": linear, "quadratic": quadratic})
        }
        Attenuation::None => json!({"model": "none"}),
    }
}

fn light(l: &Light) -> Value {
    let radiance = l.radiance.to_array();
    match l.kind {
        LightKind::Point {
            position,
            attenuation: a,
        } => {
            json!({"type": "point", "position": position.to_array(), "radiance": radiance, "attenuation": attenuation(a)})
        }
        LightKind::Directional { direction } => {
            json!({"type": "directional", "direction": direction.to_array(), "radiance": radiance})
        }
        LightKind::Spot {
            position,
            direction,
            cos_inner,
            cos_outer,
            attenuation: a,
        } => {
            json!({"type": "spot", "position": position.to_array(), "direction": direction.to_array(),
            "cos_inner": cos_inner, "cos_outer": cos_outer, "radiance": radiance, "attenuation": attenuation(a)})
        }
    }
}

/// Contiguous triangle ranges per material (objects are added one after another).
fn objects(w: &World) -> Vec<Value> {
    let mut out: Vec<Value> = Vec::new();
    let mut start = 0;
    for i in 1..=w.triangle_material.len() {
        if i == w.triangle_material.len() || w.triangle_material[i] != w.triangle_material[start] {
            let m = &w.materials[w.triangle_material[start] as usize];
            out.push(
                json!({"first_triangle": start, "triangles": i - start, "material": {
                "color": m.color.to_array(), "ambient_color": m.ambient_color.to_array(),
                "specular_color": m.specular_color.to_array(), "ka": m.ka, "kd": m.kd, "ks": m.ks,
                "shininess": m.shininess}}),
            );
            start = i;
        }
    }
    out
}

fn header(w: &World) -> Value {
    let c = &w.camera;
    json!({
        "width": w.viewport.width, "height": w.viewport.height,
        "shading": w.shading, "specular": w.specular, "encoding": w.encoding,
        "samples": w.samples.count(),
        "background": w.background.to_array(), "ambient": w.ambient.to_array(),
        "camera": {"position": c.position.to_array(), "target": c.target.to_array(), "up": c.up.to_array(),
            "fov_y": c.fov_y, "near": c.near, "far": c.far},
        "lights": w.lights.iter().map(light).collect::<Vec<_>>(),
        "objects": objects(w),
        "vertices": w.positions.len(), "triangles": w.triangles.len(),
    })
}

pub fn run(args: &DumpArgs) -> Result<(), String> {
    let world = args.scene.world()?;
    let mut bytes = header(&world).to_string().into_bytes();
    bytes.push(b'\n');
    for v in world.positions.iter().chain(&world.normals) {
        bytes.extend(v.to_array().iter().flat_map(|f| f.to_le_bytes()));
    }
    // Triangles in submission order (each mesh's file order): the world keeps them in a
    // memory-friendly order of its own, but an OpenGL program draws what the file lists, and
    // the order matters to it (which fragments it shades before the depth test rejects others).
    let mut order: Vec<usize> = (0..world.triangles.len()).collect();
    if world.triangle_rank.len() == world.triangles.len() {
        order.sort_by_key(|&i| world.triangle_rank[i]);
    }
    for &i in &order {
        bytes.extend(world.triangles[i].iter().flat_map(|v| v.to_le_bytes()));
    }
    write_atomic(&args.output, &bytes)?;
    say!("wrote {}", args.output.display());
    Ok(())
}
