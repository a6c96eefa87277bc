//! A plain scalar renderer of SPEC §1–4 and §8, the oracle the fast renderer is tested against.
//!
//! One triangle at a time, in any order: transform its vertices, clip it in homogeneous space,
//! set it up in fixed point, and visit every sample (the pixel centre, or the multisample
//! positions) of every pixel of its bounds; a covered sample whose depth is less than the
//! stored one (or equal, from a triangle of lower submission rank) takes the triangle. Then
//! each pixel shades each triangle it shows once with [`crate::shading::phong::shade`] (at the
//! pixel centre, or at the centroid of the triangle's samples when it does not cover the
//! centre) and takes the mean of its samples. No tiles, lanes, packets or threads: what it
//! computes is what the SPEC says, as directly as it can be written. Clipping and setup are the
//! pipeline's own functions, so coverage and depth agree exactly; the shading takes its own
//! scalar route, so colours may differ from the fast renderer's by rounding (tests allow one
//! 8-bit code).

use crate::color::{pack_rgba, quantize};
use crate::pipeline::clip::{ClipVertex, Clipped, clip_triangle};
use crate::pipeline::samples::centroid;
use crate::pipeline::setup::{ScreenTri, setup_triangle};
use crate::shading::Shading;
use crate::shading::phong::LightShare;
use crate::shading::phong::{Material, Terms};
use crate::shadow::shares::{CastingLights, interpolated, shade_apart, weigh_shares};
use crate::shadow::{Occluders, ShadedPoint, shade_point};
use crate::target::{Aov, Frame};
use crate::world::World;
use glam::Vec3;

/// Renders `world` with the per-term images `layers` (as [`crate::RenderOptions::layers`]).
pub fn render(world: &World, layers: &[Aov]) -> Frame {
    let (width, height) = (
        world.viewport.width as usize,
        world.viewport.height as usize,
    );
    let (pixels, n) = (width * height, world.samples.count());
    // Per sample s of pixel i, at s·pixels + i: the nearest depth, its rank and triangle.
    let mut depth = vec![1.0f32; n * pixels];
    let mut rank = vec![u32::MAX; n * pixels];
    let mut winner: Vec<Option<usize>> = vec![None; n * pixels];
    let tris = screen_triangles(world);
    // Shadow rays test every triangle in turn (no hierarchy).
    let occluders = Occluders::prepare_plain(world);
    let shading = Shader {
        world,
        occluders: occluders.as_ref(),
        casting: occluders.as_ref().map(|o| CastingLights::of(world, o)),
    };
    for (k, tri) in tris.iter().enumerate() {
        let [x0, y0, x1, y1] = tri.bbox;
        for y in y0..=y1 {
            for x in x0..=x1 {
                for s in 0..n {
                    let at = s * pixels + y as usize * width + x as usize;
                    let centre = ScreenTri::pixel_centre(x, y);
                    let mut z = tri.depth_at(x, y);
                    if n > 1 {
                        z += tri.depth_step(world.samples.offset_px(s));
                    }
                    let nearer = z < depth[at] || (z == depth[at] && tri.rank < rank[at]);
                    if tri.covers_point(centre + world.samples.offset(s)) && nearer {
                        (depth[at], rank[at], winner[at]) = (z, tri.rank, Some(k));
                    }
                }
            }
        }
    }
    let mut frame = Frame::default();
    let depth_range = [world.camera.near, world.camera.far];
    frame.reset(
        [width as u32, height as u32],
        world.encoding,
        layers,
        depth_range,
    );
    let background = Pixel::uniform(world.background);
    for i in 0..pixels {
        let (x, y) = ((i % width) as i32, (i / width) as i32);
        // The pixel's triangles (None: the background), in the order of their first sample,
        // each with the samples that show it.
        let mut shown: Vec<(Option<usize>, u32)> = Vec::new();
        for s in 0..n {
            let w = winner[s * pixels + i];
            match shown.iter_mut().find(|(t, _)| *t == w) {
                Some((_, mask)) => *mask |= 1 << s,
                None => shown.push((w, 1 << s)),
            }
        }
        let mut sum = Pixel::default();
        for (w, mask) in shown {
            let value = match w {
                None => background,
                Some(k) => {
                    let tri = &tris[k];
                    let offset = if tri.covers(x, y) {
                        [0.0; 2]
                    } else {
                        centroid(world.samples.offsets(), mask)
                    };
                    shading.shade_at(tri, x, y, offset)
                }
            };
            sum.add(mask.count_ones() as f32, &value);
        }
        let px = sum.times(1.0 / n as f32);
        let [r, g, b] = px
            .total
            .to_array()
            .map(|c| quantize(c, world.encoding) as u32);
        frame.rgba[i] = pack_rgba(r, g, b);
        for (aov, layer) in &mut frame.layers {
            layer[i] = match aov {
                Aov::Ambient => px.terms.ambient,
                Aov::Diffuse => px.terms.diffuse,
                Aov::Specular => px.terms.specular,
                Aov::Unlit => px.unlit,
                Aov::Normal => px.normal_image,
                Aov::Shadow => Vec3::splat(px.shadow),
                Aov::Final | Aov::Depth | Aov::DepthLinear => px.total,
            };
        }
        if !frame.depth.is_empty() {
            frame.depth[i] = (0..n).map(|s| depth[s * pixels + i]).fold(1.0, f32::min);
        }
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
            if let Some(mut t) = setup_triangle(source as u32, fan, world.viewport, &world.samples)
            {
                t.rank = world.triangle_rank[source];
                out.push(t);
            }
        }
    }
    out
}

/// What a pixel's (or one of its triangles') outputs show, in linear values.
#[derive(Clone, Copy, Default)]
struct Pixel {
    terms: Terms,
    total: Vec3,
    unlit: Vec3,
    normal_image: Vec3,
    shadow: f32,
}

impl Pixel {
    fn uniform(c: Vec3) -> Pixel {
        Pixel {
            terms: Terms {
                ambient: c,
                diffuse: c,
                specular: c,
            },
            total: c,
            unlit: c,
            normal_image: c,
            shadow: 1.0,
        }
    }

    /// `self += weight · other`.
    fn add(&mut self, weight: f32, other: &Pixel) {
        self.terms.ambient += weight * other.terms.ambient;
        self.terms.diffuse += weight * other.terms.diffuse;
        self.terms.specular += weight * other.terms.specular;
        self.total += weight * other.total;
        self.unlit += weight * other.unlit;
        self.normal_image += weight * other.normal_image;
        self.shadow += weight * other.shadow;
    }

    fn times(&self, k: f32) -> Pixel {
        let mut out = Pixel::default();
        out.add(k, self);
        out
    }
}

/// The filtered texel of `material` (white without a texture) on `tri` at `offset` pixels from
/// the centre of pixel `xy`: texture coordinates from perspective-correct barycentrics in
/// `f64`, their screen derivatives by central differences (the plain route: the renderer takes
/// them exactly from its planes).
fn texel_at(
    world: &World,
    material: &Material,
    tri: &ScreenTri,
    xy: [i32; 2],
    offset: [f32; 2],
) -> Vec3 {
    let Some(texture) = material.texture else {
        return Vec3::ONE;
    };
    let vi = world.triangles[tri.source as usize].map(|i| i as usize);
    let uv_at = |dx: f64, dy: f64| -> [f64; 2] {
        let o = [offset[0] + dx as f32, offset[1] + dy as f32];
        let e = tri.edges_at_offset(xy[0], xy[1], o);
        let pw: [f64; 3] = std::array::from_fn(|k| e[k] * f64::from(tri.inv_w[k]));
        let sum = pw[0] + pw[1] + pw[2];
        // Barycentrics in the clipped triangle, then in the source triangle.
        let source: [f64; 3] = std::array::from_fn(|j| {
            (pw.iter().zip(&tri.bary))
                .map(|(w, b)| w / sum * f64::from(b[j]))
                .sum()
        });
        let uvs = vi.map(|i| world.uvs[i]);
        let along = |c: fn(glam::Vec2) -> f32| -> f64 {
            source
                .iter()
                .zip(&uvs)
                .map(|(b, t)| b * f64::from(c(*t)))
                .sum()
        };
        [along(|t| t.x), along(|t| t.y)]
    };
    let h = 1.0 / 64.0;
    let (c, px, nx, py, ny) = (
        uv_at(0.0, 0.0),
        uv_at(h, 0.0),
        uv_at(-h, 0.0),
        uv_at(0.0, h),
        uv_at(0.0, -h),
    );
    let derivative = |a: [f64; 2], b: [f64; 2]| {
        glam::Vec2::new(
            ((a[0] - b[0]) / (2.0 * h)) as f32,
            ((a[1] - b[1]) / (2.0 * h)) as f32,
        )
    };
    let d = crate::texture::TexCoordDerivatives {
        d_dx: derivative(px, nx),
        d_dy: derivative(py, ny),
    };
    let uv = glam::Vec2::new(c[0] as f32, c[1] as f32);
    world.textures[texture.id as usize].filtered(uv, &d, texture.wrap)
}

/// The world and its shadow casters.
struct Shader<'a> {
    world: &'a World,
    occluders: Option<&'a Occluders>,
    /// With shadows, the lights that cast them (whose shares flat and Gouraud keep apart).
    casting: Option<CastingLights>,
}

impl Shader<'_> {
    /// Shades `tri` at `offset` pixels from the centre of pixel (x, y), in the world's shading
    /// mode.
    fn shade_at(&self, tri: &ScreenTri, x: i32, y: i32, offset: [f32; 2]) -> Pixel {
        let world = self.world;
        let b = tri.source_bary_f64(tri.edges_at_offset(x, y, offset));
        let vi = world.triangles[tri.source as usize].map(|i| i as usize);
        let untextured = &world.materials[world.triangle_material[tri.source as usize] as usize];
        let texel = texel_at(world, untextured, tri, [x, y], offset);
        // Phong evaluates the model with the textured colours; Gouraud and flat evaluate it
        // untextured (at the vertices, at the centroid) and multiply the diffuse and ambient
        // sums by the pixel's texel afterwards (SPEC §6).
        let textured = untextured.textured(texel);
        let material = match world.shading {
            Shading::Phong => &textured,
            _ => untextured,
        };
        let sign = if tri.back_facing { -1.0 } else { 1.0 };
        let along = |v: &[Vec3]| v[vi[0]] * b.x + v[vi[1]] * b.y + v[vi[2]] * b.z;
        let mut normal = along(&world.normals).normalize_or_zero() * sign;
        let p = vi.map(|i| world.positions[i]);
        let face = world.face_normal(tri.source as usize);
        let mut shaded = match world.shading {
            Shading::Phong => self.lit(material, along(&world.positions), normal, face),
            Shading::Gouraud => {
                let w = b.to_array();
                match self.shadowed() {
                    // Each corner lit with its own normal, the casting lights kept apart; the
                    // shares interpolated and weighed by the visibility at this point (SPEC §7).
                    Some((occluders, casting)) => {
                        let k = casting.count();
                        let mut shares = vec![LightShare::default(); 3 * k];
                        let mut rest = [Terms::default(); 3];
                        for (c, shares) in shares.chunks_mut(k).enumerate() {
                            let n = world.normals[vi[c]] * sign;
                            let p = world.positions[vi[c]];
                            rest[c] = shade_apart(world, casting, material, p, n, shares);
                        }
                        let terms = Terms::weighted([&rest[0], &rest[1], &rest[2]], w);
                        let share =
                            |j: usize| interpolated([0, 1, 2].map(|c| &shares[c * k + j]), w);
                        let at = [along(&world.positions), normal, face];
                        weigh_shares(world, occluders, casting, terms, share, at)
                    }
                    None => {
                        let at = |k: usize| {
                            let n = world.normals[vi[k]];
                            self.lit(material, world.positions[vi[k]], n * sign, n)
                        };
                        let [s0, s1, s2] = [at(0), at(1), at(2)];
                        ShadedPoint {
                            terms: Terms::weighted([&s0.terms, &s1.terms, &s2.terms], w),
                            shadow: s0.shadow * w[0] + s1.shadow * w[1] + s2.shadow * w[2],
                        }
                    }
                }
            }
            Shading::Flat => {
                normal = face * sign;
                let centroid = (p[0] + p[1] + p[2]) / 3.0;
                match self.shadowed() {
                    // Lit once at the centroid, the casting lights kept apart and weighed by
                    // the visibility at this point (SPEC §7).
                    Some((occluders, casting)) => {
                        let mut shares = vec![LightShare::default(); casting.count()];
                        let rest =
                            shade_apart(world, casting, material, centroid, normal, &mut shares);
                        let at = [along(&world.positions), normal, face];
                        weigh_shares(world, occluders, casting, rest, |j| shares[j], at)
                    }
                    None => self.lit(material, centroid, normal, face),
                }
            }
        };
        if world.shading != Shading::Phong {
            shaded.terms.diffuse *= texel;
            if untextured.ambient_textured {
                shaded.terms.ambient *= texel;
            }
        }
        Pixel {
            terms: shaded.terms,
            total: shaded.terms.total(),
            unlit: textured.color,
            normal_image: normal * 0.5 + 0.5,
            shadow: shaded.shadow,
        }
    }

    /// The occluders and the lights that cast shadows, when shadows are on.
    fn shadowed(&self) -> Option<(&Occluders, &CastingLights)> {
        self.occluders.zip(self.casting.as_ref())
    }

    /// The reflection model at `p_world` with unit normal `normal`, on a face of unit normal
    /// `face`.
    fn lit(&self, material: &Material, p_world: Vec3, normal: Vec3, face: Vec3) -> ShadedPoint {
        shade_point(self.world, self.occluders, material, p_world, normal, face)
    }
}
