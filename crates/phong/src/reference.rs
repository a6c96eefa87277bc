//! A plain scalar renderer of SPEC §1–4, the oracle the fast renderer is tested against.
//!
//! One triangle at a time, in any order: transform its vertices, clip it in homogeneous space,
//! set it up in fixed point, and visit every pixel centre of its bounds; a covered centre whose
//! depth is less than the stored one (or equal, from a triangle of lower submission rank) takes
//! the triangle. Then every pixel that a triangle won is shaded once with
//! [`crate::shading::phong::shade`]. No tiles, lanes, packets or threads: what it computes is
//! what the SPEC says, as directly as it can be written. Clipping and setup are the pipeline's
//! own functions, so coverage and depth agree exactly; the shading takes its own scalar route,
//! so colours may differ from the fast renderer's by rounding (tests allow one 8-bit code).

use crate::color::pack_rgba;
use crate::color::quantize;
use crate::pipeline::clip::{ClipVertex, Clipped, clip_triangle};
use crate::pipeline::setup::{ScreenTri, setup_triangle};
use crate::shading::Shading;
use crate::shading::phong::{Material, ShadePoint, Terms, shade};
use crate::target::{Aov, Frame};
use crate::world::World;
use glam::Vec3;

/// Renders `world` with the per-term images `layers` (as [`crate::RenderOptions::layers`]).
pub fn render(world: &World, layers: &[Aov]) -> Frame {
    let (width, height) = (
        world.viewport.width as usize,
        world.viewport.height as usize,
    );
    let mut depth = vec![1.0f32; width * height];
    let mut rank = vec![u32::MAX; width * height];
    let mut winner: Vec<Option<ScreenTri>> = vec![None; width * height];
    for tri in screen_triangles(world) {
        let [x0, y0, x1, y1] = tri.bbox;
        for y in y0..=y1 {
            for x in x0..=x1 {
                let i = y as usize * width + x as usize;
                let z = tri.depth_at(x, y);
                let nearer = z < depth[i] || (z == depth[i] && tri.rank < rank[i]);
                if tri.covers(x, y) && nearer {
                    (depth[i], rank[i], winner[i]) = (z, tri.rank, Some(tri));
                }
            }
        }
    }
    let mut frame = Frame::default();
    frame.reset(width as u32, height as u32, world.encoding, layers);
    let background = world
        .background
        .to_array()
        .map(|c| quantize(c, world.encoding) as u32);
    for (i, won) in winner.iter().enumerate() {
        let (x, y) = ((i % width) as i32, (i / width) as i32);
        let Some(tri) = won else {
            frame.rgba[i] = pack_rgba(background[0], background[1], background[2]);
            for (_, layer) in &mut frame.layers {
                layer[i] = world.background;
            }
            continue;
        };
        let px = shade_pixel(world, tri, x, y);
        let total = px.terms.total();
        let [r, g, b] = total.to_array().map(|c| quantize(c, world.encoding) as u32);
        frame.rgba[i] = pack_rgba(r, g, b);
        for (aov, layer) in &mut frame.layers {
            layer[i] = match aov {
                Aov::Ambient => px.terms.ambient,
                Aov::Diffuse => px.terms.diffuse,
                Aov::Specular => px.terms.specular,
                Aov::Unlit => px.unlit,
                Aov::Normal => px.normal * 0.5 + 0.5,
                Aov::Final | Aov::Depth => total,
            };
        }
    }
    if !frame.depth.is_empty() {
        frame.depth = depth;
    }
    frame
}

/// Every triangle of `world` clipped and set up, with its submission rank.
fn screen_triangles(world: &World) -> Vec<ScreenTri> {
    let clip_from_world = world.clip_from_world();
    let mut out = Vec::new();
    for (source, tri) in world.triangles.iter().enumerate() {
        let p = tri.map(|i| clip_from_world * world.positions[i as usize].extend(1.0));
        let polygon: Vec<ClipVertex> = match clip_triangle(p) {
            Clipped::Outside => continue,
            Clipped::Inside => (0..3)
                .map(|i| ClipVertex {
                    pos_clip: p[i],
                    bary: Vec3::AXES[i],
                })
                .collect(),
            Clipped::Polygon(polygon) => polygon,
        };
        for k in 1..polygon.len() - 1 {
            let fan = [polygon[0], polygon[k], polygon[k + 1]];
            if let Some(mut t) = setup_triangle(source as u32, fan, world.viewport) {
                t.rank = world.triangle_rank[source];
                out.push(t);
            }
        }
    }
    out
}

/// One shaded pixel's values.
struct Pixel {
    terms: Terms,
    unlit: Vec3,
    normal: Vec3,
}

/// Shades the centre of pixel (x, y), won by `tri`, in the world's shading mode.
fn shade_pixel(world: &World, tri: &ScreenTri, x: i32, y: i32) -> Pixel {
    let b = tri.source_bary(tri.edges_at(ScreenTri::pixel_centre(x, y)));
    let vi = world.triangles[tri.source as usize].map(|i| i as usize);
    let material = &world.materials[world.triangle_material[tri.source as usize] as usize];
    let sign = if tri.back_facing { -1.0 } else { 1.0 };
    let along = |v: &[Vec3]| v[vi[0]] * b.x + v[vi[1]] * b.y + v[vi[2]] * b.z;
    let normal = along(&world.normals).normalize_or_zero() * sign;
    let terms = match world.shading {
        Shading::Phong => lit(world, material, along(&world.positions), normal),
        Shading::Gouraud => {
            let at = |k: usize| {
                lit(
                    world,
                    material,
                    world.positions[vi[k]],
                    world.normals[vi[k]] * sign,
                )
            };
            let [t0, t1, t2] = [at(0), at(1), at(2)];
            Terms::weighted([&t0, &t1, &t2], b.to_array())
        }
        Shading::Flat => {
            let p = vi.map(|i| world.positions[i]);
            let face = (p[1] - p[0]).cross(p[2] - p[0]).normalize_or_zero();
            let centroid = (p[0] + p[1] + p[2]) / 3.0;
            return Pixel {
                terms: lit(world, material, centroid, face * sign),
                unlit: material.color,
                normal: face * sign,
            };
        }
    };
    Pixel {
        terms,
        unlit: material.color,
        normal,
    }
}

/// The reflection model at `p_world` with unit normal `normal`.
fn lit(world: &World, material: &Material, p_world: Vec3, normal: Vec3) -> Terms {
    let at = ShadePoint {
        p_world,
        normal,
        eye: world.camera.position,
    };
    shade(&at, material, world.ambient, &world.lights, world.specular)
}
