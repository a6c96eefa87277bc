//! The shading pass of a frame: what turns a rasterised tile into pixels in each shading mode
//! (SPEC §2), as the [`TileShader`] of the tile task.
//!
//! Every visible pixel is shaded exactly once, row by row: per-pixel Phong through the packets
//! of [`super::per_pixel`], Gouraud by interpolating its triangle's lit vertices
//! ([`super::gouraud`]), flat by taking its triangle's one sample ([`super::flat`]). Uncovered
//! pixels get the background, and the depth image (when asked for) the tile's depth buffer.

use super::flat::{self, LitTriangles};
use super::gouraud::{self, LitVertices};
use super::kernel::{FoldedMaterial, LightingCtx};
use super::lanes::LANES;
use super::multisample::MultisampleScratch;
use super::per_pixel::{Packet, PhongInputs, PhongScratch, two_triangle_run};
use super::sample::{PixelValue, Sample, store};
use super::texturing::texel_of;
use crate::color::{Encoding, pack_rgba, quantize};
use crate::pipeline::TILE;
use crate::pipeline::front::TriStore;
use crate::pipeline::raster::{NO_TRIANGLE, Triangles};
use crate::pipeline::sample_planes::TileBuffers;
use crate::pipeline::samples::{Pattern, centroid};
use crate::pipeline::segment::{Background, Segment};
use crate::pipeline::setup::ScreenTri;
use crate::pipeline::tile::{Shaded, TileShader};
use crate::shadow::Occluders;
use crate::world::World;

/// Lighting computed ahead of rasterisation.
pub(crate) enum Prelit {
    /// Per-pixel Phong: nothing ahead; each tile builds planes for the triangles it shows.
    PerPixel,
    /// Gouraud: front and back lighting per vertex.
    Vertices(LitVertices),
    /// Flat: one sample per screen triangle, per setup chunk (as the [`TriStore`] holds them).
    Triangles(LitTriangles),
}

/// Which of the equivalent code paths a frame takes (all give the same bytes; tests compare
/// them).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct ShadePaths {
    /// Runs of pixels showing at most two triangles are shaded as one span packet.
    pub spans: bool,
    /// When only the 8-bit linear final image is wanted, packets quantise all lanes at once.
    pub fast_store: bool,
}

impl Default for ShadePaths {
    fn default() -> Self {
        ShadePaths {
            spans: true,
            fast_store: true,
        }
    }
}

/// The shared inputs of a frame's shading.
pub(crate) struct ShadePass<'a> {
    world: &'a World,
    tris: TriStore<'a>,
    prelit: Prelit,
    phong: PhongInputs<'a>,
    background: Background,
    spans: bool,
}

impl<'a> ShadePass<'a> {
    /// The pass for `world`'s screen triangles `tris`, with the lighting done ahead in
    /// `prelit` and the shadow casters `shadows`; `layered` when per-term images are written
    /// besides the final one.
    pub fn new(
        world: &'a World,
        tris: TriStore<'a>,
        prelit: Prelit,
        shadows: Option<&'a Occluders>,
        layered: bool,
        paths: ShadePaths,
    ) -> Self {
        let encoding = world.encoding;
        let [r, g, b] = world
            .background
            .to_array()
            .map(|c| quantize(c, encoding) as u32);
        let background_word = pack_rgba(r, g, b);
        let phong = PhongInputs {
            folded: (world.materials.iter())
                .map(|m| FoldedMaterial::new(m, world.ambient))
                .collect(),
            materials: &world.materials,
            lighting: LightingCtx::new(&world.lights, world.camera.position, world.specular),
            fast_store: paths.fast_store && !layered && encoding == Encoding::Linear,
            background_word,
            encoding,
            shadows,
            world,
            textured: !world.textures.is_empty(),
        };
        ShadePass {
            world,
            tris,
            prelit,
            phong,
            background: Background {
                word: background_word,
                linear: world.background,
            },
            spans: paths.spans,
        }
    }

    /// The flat or Gouraud sample of pixel (x, y), covered by screen triangle `id`.
    #[inline(always)]
    fn prelit_sample(&self, id: u32, x: i32, y: i32) -> Sample {
        let sample = self.untextured_prelit_sample(id, x, y);
        match self.phong.textured {
            true => self.with_texel(sample, self.tris.tri(id), [x, y], [0.0; 2]),
            false => sample,
        }
    }

    /// `sample` of screen triangle `t` at `offset` pixels from the centre of pixel `xy` with
    /// its material's texel applied (SPEC §6: the texture multiplies `Cd`, and `Ca` where it
    /// follows `Cd`, at every pixel; lit values interpolated or taken once keep their diffuse
    /// and ambient sums apart from the specular one, so the product is exact).
    #[inline(never)]
    fn with_texel(&self, sample: Sample, t: &ScreenTri, xy: [i32; 2], offset: [f32; 2]) -> Sample {
        let w = self.world;
        let material = &w.materials[w.triangle_material[t.source as usize] as usize];
        if material.texture.is_none() {
            return sample;
        }
        let texel = texel_of(w, material, t, xy, offset);
        sample.textured(texel, material.ambient_textured)
    }

    /// [`ShadePass::prelit_sample`] before any texture.
    #[inline(always)]
    fn untextured_prelit_sample(&self, id: u32, x: i32, y: i32) -> Sample {
        let (w, shadows) = (self.world, self.phong.shadows);
        match &self.prelit {
            Prelit::Triangles(lit) => {
                let t = self.tris.tri(id);
                let b = || t.source_bary(t.edges_at(ScreenTri::pixel_centre(x, y)));
                flat::pixel_sample(w, lit, shadows, id, t, b)
            }
            Prelit::Vertices(lit) => {
                gouraud::pixel_sample(w, lit, shadows, self.tris.tri(id), x, y)
            }
            Prelit::PerPixel => unreachable!("per-pixel shading goes through packets"),
        }
    }
}

/// A thread's working memory for the shading of its tiles.
#[derive(Default)]
pub(crate) struct TileShading {
    phong: PhongScratch,
    multisample: MultisampleScratch,
}

impl TileShader for ShadePass<'_> {
    type Scratch = TileShading;

    #[inline(always)]
    fn background(&self) -> Background {
        self.background
    }

    #[inline(always)]
    fn shade_tile<P: Pattern>(
        &self,
        list: &[u32],
        raster: &mut TileBuffers,
        scratch: &mut TileShading,
        seg: &mut Segment,
    ) -> Shaded {
        let [x0, y0, x1, y1] = seg.rect;
        let size = [x1 - x0, y1 - y0];
        if P::N == 1 {
            let shaded = self.shade_shown(list, raster, &mut scratch.phong, seg);
            return Shaded {
                evaluations: shaded,
                samples_covered: shaded,
            };
        }
        let TileShading { phong, multisample } = scratch;
        let covered = multisample.split::<P>(raster, size, !seg.depth.is_empty());
        let mut shaded = self.shade_shown(list, raster, phong, seg);
        shaded += self.shade_fragments::<P>(list, phong, multisample, seg.rect);
        let background = PixelValue::uniform(self.background.linear);
        let depth = &raster.planes[0].depth[..];
        multisample.resolve::<P>(seg, &background, depth, self.world.encoding);
        Shaded {
            evaluations: shaded,
            samples_covered: covered,
        }
    }
}

impl ShadePass<'_> {
    /// Shades every pixel of `seg` that a triangle of `list` won in plane 0 of `raster` (each
    /// pixel's winner as a position in `list`), writes the background into the others, and
    /// returns the pixels shaded.
    #[inline(always)]
    fn shade_shown(
        &self,
        list: &[u32],
        raster: &mut TileBuffers,
        scratch: &mut PhongScratch,
        seg: &mut Segment,
    ) -> u64 {
        let [x0, y0, x1, y1] = seg.rect;
        let w = x1 - x0;
        let plane = &mut raster.planes[0];
        let per_pixel = matches!(self.prelit, Prelit::PerPixel);
        if per_pixel {
            scratch.prepare(self.world, &self.tris, list, &mut plane.shown, [w, y1 - y0]);
        }
        // What each pixel shows: a plane slot (per-pixel Phong) or a position in `list`.
        let shown = &*plane.shown;
        let mut packet = Packet::default();
        let mut span = Packet::default();
        let mut shaded = 0;
        for y in y0..y1 {
            // Packets address output pixels segment-locally, as `line + x`.
            let line = (y - y0) * TILE;
            let ids = &shown[line..line + w];
            let covered = ids.iter().filter(|&&id| id != NO_TRIANGLE).count();
            if covered == 0 {
                seg.fill_row(self.background, y - y0);
                continue;
            }
            if covered < w {
                for (x, &id) in ids.iter().enumerate() {
                    if id == NO_TRIANGLE {
                        seg.background_pixel(self.background, line + x);
                    }
                }
            }
            if let Some(depth) = seg.depth.get_mut(y - y0) {
                // Uncovered pixels of the tile buffer still hold the far value.
                depth.copy_from_slice(&plane.depth[line..line + w]);
            }
            let row = Row { ids, line, x0, y };
            shaded += if per_pixel {
                self.phong_row(row, &mut packet, &mut span, scratch, seg)
            } else {
                self.prelit_row(row, list, seg)
            };
        }
        packet.flush(&self.phong, &scratch.planes, seg);
        shaded
    }

    /// Shades the triangles' fragments of the split pixels (see [`MultisampleScratch`]) of the
    /// tile `rect` into their results; returns how many.
    #[inline(always)]
    fn shade_fragments<P: Pattern>(
        &self,
        list: &[u32],
        phong: &mut PhongScratch,
        multisample: &mut MultisampleScratch,
        rect: [usize; 4],
    ) -> u64 {
        let MultisampleScratch { fragments, results } = multisample;
        let mut packet = Packet::default();
        let mut shaded = 0;
        for (at, f) in fragments.iter().enumerate() {
            if f.entry == NO_TRIANGLE {
                continue;
            }
            let pixel = f.pixel as usize;
            let xy = [
                (rect[0] + pixel % TILE) as i32,
                (rect[1] + pixel / TILE) as i32,
            ];
            let id = list[f.entry as usize];
            let t = self.tris.tri(id);
            let sub = if t.covers(xy[0], xy[1]) {
                [0.0; 2]
            } else {
                centroid(&P::OFFSETS[..P::N], f.mask)
            };
            shaded += 1;
            let sample = match &self.prelit {
                Prelit::PerPixel => {
                    let slot = phong.slot(self.world, &self.tris, list, f.entry);
                    packet.push_at(slot, at, xy, sub);
                    if packet.count == LANES {
                        packet.flush_into(&self.phong, &phong.planes, results);
                    }
                    // Textures are applied in the packet.
                    continue;
                }
                Prelit::Triangles(lit) => {
                    let b = || t.source_bary_f64(t.edges_at_offset(xy[0], xy[1], sub));
                    flat::pixel_sample(self.world, lit, self.phong.shadows, id, t, b)
                }
                Prelit::Vertices(lit) => {
                    gouraud::sample_at(self.world, lit, self.phong.shadows, t, xy, sub)
                }
            };
            results[at] = match self.phong.textured {
                true => self.with_texel(sample, t, xy, sub),
                false => sample,
            };
        }
        packet.flush_into(&self.phong, &phong.planes, results);
        shaded
    }
}

/// One row of a tile as the shading walks it.
#[derive(Clone, Copy)]
struct Row<'a> {
    /// What each pixel of the row shows (see [`ShadePass::shade_shown`]).
    ids: &'a [u32],
    /// The segment-local index of the row's first pixel.
    line: usize,
    /// The image column of the row's first pixel.
    x0: usize,
    /// The image row.
    y: usize,
}

impl ShadePass<'_> {
    /// Flat or Gouraud: each covered pixel of `row` shaded and stored; returns how many.
    #[inline(always)]
    fn prelit_row(&self, row: Row, list: &[u32], seg: &mut Segment) -> u64 {
        let mut shaded = 0;
        for (x, &id) in row.ids.iter().enumerate() {
            if id != NO_TRIANGLE {
                let (px, py) = ((row.x0 + x) as i32, row.y as i32);
                let sample = self.prelit_sample(list[id as usize], px, py);
                store(seg, row.line + x, &sample, self.world.encoding);
                shaded += 1;
            }
        }
        shaded
    }

    /// Per-pixel Phong: the covered pixels of `row` as span packets where a run of [`LANES`]
    /// shows at most two triangles, else gathered into `packet` up to the run's third triangle
    /// (flushed when full, and by the caller at the end of the tile); returns how many pixels
    /// were shaded.
    #[inline(always)]
    fn phong_row(
        &self,
        row: Row,
        packet: &mut Packet,
        span: &mut Packet,
        scratch: &PhongScratch,
        seg: &mut Segment,
    ) -> u64 {
        let (ids, w) = (row.ids, row.ids.len());
        let mut shaded = 0;
        let mut x = 0;
        while x < w {
            let slot = ids[x];
            if slot == NO_TRIANGLE {
                x += 1;
                continue;
            }
            let (px, py) = ((row.x0 + x) as i32, row.y as i32);
            // (No closures here: they would not be compiled for AVX2, nor inlined.)
            let run = match <&[u32; LANES]>::try_from(ids.get(x..x + LANES).unwrap_or(&[])) {
                Ok(run) if self.spans => Some(two_triangle_run(slot, run)),
                _ => None,
            };
            match run {
                Some(Ok(run)) => {
                    // Each triangle's planes are evaluated for every lane at once and kept
                    // where it won.
                    span.set_span(slot, run, row.line + x, px, py);
                    span.flush(&self.phong, &scratch.planes, seg);
                    shaded += run.covered.count_ones() as u64;
                    x += LANES;
                    continue;
                }
                Some(Err(third)) => {
                    // The pixels before the run's third triangle are gathered rather than each
                    // tried as a run's first (every such run still reaches the third triangle,
                    // so few of them would be spans).
                    for (at, &id) in ids.iter().enumerate().skip(x).take(third) {
                        if id != NO_TRIANGLE {
                            packet.push(id, row.line + at, (row.x0 + at) as i32, py);
                            if packet.count == LANES {
                                packet.flush(&self.phong, &scratch.planes, seg);
                            }
                            shaded += 1;
                        }
                    }
                    x += third;
                    continue;
                }
                None => {}
            }
            packet.push(slot, row.line + x, px, py);
            if packet.count == LANES {
                packet.flush(&self.phong, &scratch.planes, seg);
            }
            shaded += 1;
            x += 1;
        }
        shaded
    }
}
