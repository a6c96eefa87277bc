//! `render(&World, &RenderOptions) -> (Frame, RenderStats)`: one frame, start to end.
//!
//! Stages (each timed in [`StageTimes`]): vertex transform; clipping and triangle setup (in
//! parallel chunks, concatenated in submission order); binning into tiles; then, per 64×64 tile
//! (bands of tiles in parallel), rasterisation into the tile's own depth and visibility buffers
//! (small enough to stay in cache) followed at once by the shading of every visible pixel
//! exactly once, written straight into the frame. Gouraud vertex colours and flat triangle
//! colours are computed before rasterisation.

use crate::pipeline::TILE;
use crate::pipeline::bin::{Bins, LOCAL_BITS, bin_ranges, split_id};
use crate::pipeline::clip::{ClipVertex, Clipped, clip_triangle, outcode};
use crate::pipeline::interp::Planes;
use crate::pipeline::raster::{NO_TRIANGLE, TileBuffers, Triangles, raster_tile};
use crate::pipeline::setup::{ScreenTri, WindowVertex, setup_triangle, setup_window, to_window};
use crate::pipeline::vertex::transform_into;
use crate::shading::batch::{
    FoldedMaterial, LANES, Lane, Lane3, LightingCtx, MaterialLanes, lane_terms, light_lanes,
};
use crate::shading::{Material, ShadePoint, Shading, Terms, shade};
use crate::target::{Aov, Frame, pack_rgba};
use crate::world::World;
use glam::{Vec3, Vec4};
use rayon::prelude::*;
use std::fmt;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// Triangles per parallel work item in the setup stage.
const SETUP_CHUNK: usize = 2048;

/// How to render (everything about *what* to render is in the [`World`]).
#[derive(Clone, Copy, Default)]
pub struct RenderOptions<'a> {
    /// Worker threads; `None` uses rayon's global pool. The output does not depend on it.
    pub threads: Option<usize>,
    /// Images to keep besides the 8-bit final one: linear colour layers (`Final` for its linear
    /// values) and `Depth`.
    pub layers: &'a [Aov],
    /// Called with (work done, work total) as tiles finish.
    pub progress: Option<&'a (dyn Fn(usize, usize) + Sync)>,
}

/// Wall time of each stage.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StageTimes {
    /// World → clip transform (and Gouraud vertex lighting).
    pub vertex: Duration,
    /// Clipping and triangle setup (and flat triangle lighting).
    pub setup: Duration,
    /// Binning into tiles.
    pub binning: Duration,
    /// Coverage and depth test per tile (fused with shading: the pass's wall time split in
    /// proportion to the CPU time of each).
    pub raster: Duration,
    /// Shading of the visible pixels and writing every pixel of the frame (see `raster`).
    pub shading: Duration,
    /// Preparing the frame's buffers (allocated only when the size or the layers change).
    pub resolve: Duration,
}

/// What a frame cost.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RenderStats {
    /// Triangles submitted.
    pub triangles_in: usize,
    /// Zero-area triangles skipped when the world was built.
    pub triangles_degenerate: usize,
    /// Triangles that had to be cut by a clip plane.
    pub triangles_clipped: usize,
    /// Triangles after clipping that reached the rasteriser.
    pub triangles_after_clip: usize,
    /// Fragments that passed the depth test (overdraw included; this count depends on the
    /// order triangles are drawn in, the image does not).
    pub fragments_rasterized: u64,
    /// Pixels shaded (each visible pixel once).
    pub fragments_shaded: u64,
    /// Wall time per stage.
    pub times: StageTimes,
}

/// Why a frame could not be rendered.
#[derive(Debug)]
pub enum RenderError {
    /// The thread pool could not be created.
    Threads(String),
}

impl fmt::Display for RenderError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RenderError::Threads(msg) => write!(f, "cannot start the worker threads: {msg}"),
        }
    }
}

impl std::error::Error for RenderError {}

/// A rayon pool of `threads` workers (at least 1), to render several frames in without
/// rebuilding it: `pool.install(|| render(world, &RenderOptions::default()))`.
pub fn thread_pool(threads: usize) -> Result<rayon::ThreadPool, RenderError> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads.max(1))
        .build()
        .map_err(|e| RenderError::Threads(e.to_string()))
}

/// Renders one frame of `world`; with `options.threads` set, in a pool of that many threads,
/// else in the current rayon pool.
pub fn render(world: &World, options: &RenderOptions) -> Result<(Frame, RenderStats), RenderError> {
    let mut frame = Frame::default();
    let stats = render_into(world, options, &mut frame)?;
    Ok((frame, stats))
}

/// [`render`] into an existing frame, reusing its buffers (resized as needed): what a program
/// rendering many frames calls, so the frame's memory is not allocated and faulted in again.
pub fn render_into(
    world: &World,
    options: &RenderOptions,
    frame: &mut Frame,
) -> Result<RenderStats, RenderError> {
    match options.threads {
        Some(n) => thread_pool(n).map(|pool| pool.install(|| render_frame(world, options, frame))),
        None => Ok(render_frame(world, options, frame)),
    }
}

/// The per-frame working arrays, kept in the [`Frame`] so that rendering into it again reuses
/// their memory instead of allocating (and page-faulting) tens of megabytes per frame. Not part
/// of the image: frames compare equal and clone without it.
#[derive(Default)]
pub(crate) struct Scratch {
    pos_clip: Vec<Vec4>,
    vertices: Vec<(u16, WindowVertex)>,
    /// Screen triangles per setup chunk, addressed by [`TriStore`] ids (not concatenated:
    /// that copy cost time and doubled the largest array).
    chunks: Vec<Vec<ScreenTri>>,
    /// Each screen triangle's tile range `[tx0, ty0, tx1, ty1]`, per chunk (what binning reads).
    ranges: Vec<Vec<[u16; 4]>>,
    bins: Bins,
}

impl Clone for Scratch {
    fn clone(&self) -> Self {
        Scratch::default()
    }
}

impl PartialEq for Scratch {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl fmt::Debug for Scratch {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("Scratch")
    }
}

// A setup chunk of `SETUP_CHUNK` source triangles yields at most 7 screen triangles each.
const _: () = assert!(SETUP_CHUNK * 7 <= 1 << LOCAL_BITS);

/// The screen triangles of a frame, by id `chunk << LOCAL_BITS | position in chunk`; ids
/// increase in submission order.
#[derive(Clone, Copy)]
struct TriStore<'a>(&'a [Vec<ScreenTri>]);

impl Triangles for TriStore<'_> {
    #[inline(always)]
    fn tri(&self, id: u32) -> &ScreenTri {
        let (chunk, i) = split_id(id);
        &self.0[chunk][i]
    }
}

impl TriStore<'_> {
    fn len(&self) -> usize {
        self.0.iter().map(Vec::len).sum()
    }
}

/// One shaded pixel: the model's terms and the extra images' values.
#[derive(Clone, Copy, Debug, Default)]
struct Sample {
    terms: Terms,
    unlit: Vec3,
    normal: Vec3,
}

/// Per-vertex (Gouraud) or per-triangle (flat) lighting computed ahead of rasterisation.
enum Prelit {
    /// Per-pixel Phong: nothing ahead; each tile builds planes for the triangles it shows.
    PerPixel,
    /// Front and back lighting per vertex.
    Vertices(Vec<[Sample; 2]>),
    /// One sample per screen triangle, per setup chunk (as [`TriStore`]).
    Triangles(Vec<Vec<Sample>>),
}

fn timed<T>(slot: &mut Duration, f: impl FnOnce() -> T) -> T {
    let start = Instant::now();
    let out = f();
    *slot = start.elapsed();
    out
}

fn render_frame(world: &World, options: &RenderOptions, frame: &mut Frame) -> RenderStats {
    let mut stats = RenderStats {
        triangles_in: world.triangles.len() + world.degenerate_triangles,
        triangles_degenerate: world.degenerate_triangles,
        ..RenderStats::default()
    };
    let mut times = StageTimes::default();
    let mut scratch = std::mem::take(&mut frame.scratch);
    timed(&mut times.vertex, || {
        transform_into(
            &world.positions,
            world.clip_from_world(),
            &mut scratch.pos_clip,
        )
    });
    let mut prelit = Prelit::PerPixel;
    if world.shading == Shading::Gouraud {
        let start = Instant::now();
        prelit = Prelit::Vertices(light_vertices(world));
        times.vertex += start.elapsed();
    }
    let clipped = timed(&mut times.setup, || setup_all(world, &mut scratch));
    let tris = TriStore(&scratch.chunks);
    let start = Instant::now();
    if world.shading == Shading::Flat {
        prelit = Prelit::Triangles(
            scratch
                .chunks
                .par_iter()
                .map(|c| c.iter().map(|t| flat_sample(world, t)).collect())
                .collect(),
        );
    }
    times.setup += start.elapsed();
    stats.triangles_clipped = clipped;
    stats.triangles_after_clip = tris.len();
    timed(&mut times.binning, || {
        bin_ranges(&scratch.ranges, world.viewport, &mut scratch.bins)
    });
    let bins = &scratch.bins;
    let tick = |done: usize, total: usize| {
        if let Some(progress) = options.progress {
            progress(done, total);
        }
    };
    let (width, height) = (world.viewport.width, world.viewport.height);
    timed(&mut times.resolve, || {
        frame.reset(width, height, world.encoding, options.layers)
    });
    let folded: Vec<FoldedMaterial> = world
        .materials
        .iter()
        .map(|m| FoldedMaterial::new(m, world.ambient))
        .collect();
    let background = world.background.to_array();
    let ctx = ShadeCtx {
        world,
        tris,
        prelit: &prelit,
        folded,
        lighting: LightingCtx::new(&world.lights, world.camera.position, world.specular),
        fast_store: frame.layers.is_empty() && world.encoding == crate::Encoding::Linear,
        background: {
            let [r, g, b] = background.map(|c| crate::target::quantize(c, world.encoding) as u32);
            pack_rgba(r, g, b)
        },
    };
    let start = Instant::now();
    let work = draw_all(&ctx, bins, frame, &tick);
    // Rasterisation and shading run fused, tile by tile; the pass's wall time is split between
    // them in proportion to the CPU time each took.
    let wall = start.elapsed().as_secs_f64();
    let cpu = (work.raster + work.shading).as_secs_f64().max(1e-12);
    times.raster = Duration::from_secs_f64(wall * work.raster.as_secs_f64() / cpu);
    times.shading = Duration::from_secs_f64(wall * work.shading.as_secs_f64() / cpu);
    stats.fragments_rasterized = work.fragments;
    stats.fragments_shaded = work.shaded;
    stats.times = times;
    drop(ctx);
    frame.scratch = scratch;
    stats
}

/// Clips and sets up every triangle; returns the screen triangles in submission order and how
/// many source triangles needed cutting. Vertices are classified against the clip planes and
/// projected once each; only triangles that cross a plane go through the clipper.
fn setup_all(world: &World, scratch: &mut Scratch) -> usize {
    let vp = world.viewport;
    let Scratch {
        pos_clip,
        vertices,
        chunks,
        ranges,
        ..
    } = scratch;
    vertices.clear();
    vertices.par_extend(
        pos_clip
            .par_iter()
            .with_min_len(4096)
            .map(|&p| (outcode(p), to_window(p, vp))),
    );
    let (pos_clip, vertices) = (&*pos_clip, &*vertices);
    let n_chunks = world.triangles.len().div_ceil(SETUP_CHUNK);
    chunks.resize_with(n_chunks, Vec::new);
    chunks.truncate(n_chunks);
    ranges.resize_with(n_chunks, Vec::new);
    ranges.truncate(n_chunks);
    chunks
        .par_iter_mut()
        .zip(ranges.par_iter_mut())
        .zip(world.triangles.par_chunks(SETUP_CHUNK))
        .enumerate()
        .map(|(chunk, ((out, range), tris))| {
            out.clear();
            let mut clipped = 0;
            for (k, tri) in tris.iter().enumerate() {
                let source = (chunk * SETUP_CHUNK + k) as u32;
                let rank = world.triangle_rank.get(source as usize).copied();
                let ranked = |mut t: ScreenTri| {
                    t.rank = rank.unwrap_or(source);
                    t
                };
                let v = tri.map(|i| vertices[i as usize]);
                let c = v.map(|v| v.0);
                if c[0] & c[1] & c[2] & 0xff != 0 {
                    continue; // all three outside one plane
                }
                if (c[0] | c[1] | c[2]) >> 8 == 0 {
                    let w = v.map(|v| v.1);
                    out.extend(setup_window(source, w, Vec3::AXES, vp).map(ranked));
                    continue;
                }
                let p = tri.map(|i| pos_clip[i as usize]);
                match clip_triangle(p) {
                    Clipped::Outside => {}
                    Clipped::Inside => {
                        let verts = [0, 1, 2].map(|i| ClipVertex {
                            pos_clip: p[i],
                            bary: Vec3::AXES[i],
                        });
                        out.extend(setup_triangle(source, verts, vp).map(ranked));
                    }
                    Clipped::Polygon(poly) => {
                        clipped += 1;
                        for i in 1..poly.len() - 1 {
                            let verts = [poly[0], poly[i], poly[i + 1]];
                            out.extend(setup_triangle(source, verts, vp).map(ranked));
                        }
                    }
                }
            }
            range.clear();
            range.extend(
                out.iter()
                    .map(|t| t.bbox.map(|c| (c as usize / TILE) as u16)),
            );
            clipped
        })
        .sum()
}

/// The shared inputs of the raster and shading pass.
struct ShadeCtx<'a> {
    world: &'a World,
    tris: TriStore<'a>,
    prelit: &'a Prelit,
    folded: Vec<FoldedMaterial>,
    lighting: LightingCtx,
    /// Only the 8-bit linear final image is written: packets quantise all lanes at once.
    fast_store: bool,
    /// The background's packed word in the frame's encoding.
    background: u32,
}

/// What drawing a band (or the frame) did and cost.
#[derive(Default)]
struct Work {
    fragments: u64,
    shaded: u64,
    raster: Duration,
    shading: Duration,
}

impl Work {
    fn add(mut self, o: Work) -> Work {
        self.fragments += o.fragments;
        self.shaded += o.shaded;
        self.raster += o.raster;
        self.shading += o.shading;
        self
    }
}

/// A rectangle of the frame drawn as one piece of parallel work: one tile with triangles, or a
/// run of empty tiles of one tile row (only background). It holds its own rows of each output,
/// split from the frame's buffers, so pieces are written in parallel without sharing.
struct Segment<'a> {
    /// `[x0, y0, x1, y1)` in the image.
    rect: [usize; 4],
    /// The tile, when the segment is one tile with triangles.
    tile: Option<usize>,
    /// Each row's final-image words.
    rgb: Vec<&'a mut [u32]>,
    /// Each row's depth (empty unless depth was requested).
    depth: Vec<&'a mut [f32]>,
    /// The requested linear colour layers and each one's rows.
    layers: Vec<(Aov, Vec<&'a mut [Vec3]>)>,
}

/// Splits the frame into [`Segment`]s: per tile row, runs of empty tiles and single tiles with
/// triangles, left to right.
fn segments<'a>(
    bins: &Bins,
    vp: crate::pipeline::setup::Viewport,
    frame: &'a mut Frame,
) -> Vec<Segment<'a>> {
    let mut segs: Vec<Segment> = Vec::new();
    let mut first = Vec::with_capacity(bins.tiles_y + 1);
    for ty in 0..bins.tiles_y {
        first.push(segs.len());
        let mut tx = 0;
        while tx < bins.tiles_x {
            let i = ty * bins.tiles_x + tx;
            let rect = bins.tile_rect(i, vp);
            let mut end = tx + 1;
            if bins.lists[i].is_empty() {
                while end < bins.tiles_x && bins.lists[ty * bins.tiles_x + end].is_empty() {
                    end += 1;
                }
            }
            let last = bins.tile_rect(ty * bins.tiles_x + end - 1, vp);
            segs.push(Segment {
                rect: [rect[0], rect[1], last[2], rect[3]],
                tile: (!bins.lists[i].is_empty()).then_some(i),
                rgb: Vec::with_capacity(TILE),
                depth: Vec::new(),
                layers: frame
                    .layers
                    .iter()
                    .map(|(aov, _)| (*aov, Vec::new()))
                    .collect(),
            });
            tx = end;
        }
    }
    first.push(segs.len());
    let width = vp.width as usize;
    // Cuts each image row at the segments' column boundaries.
    fn cut<'b, T>(
        row: &'b mut [T],
        per_pixel: usize,
        segs: &mut [Segment<'b>],
        mut put: impl FnMut(&mut Segment<'b>, &'b mut [T]),
    ) {
        let mut rest = row;
        for seg in segs {
            let (piece, tail) = rest.split_at_mut(per_pixel * (seg.rect[2] - seg.rect[0]));
            put(seg, piece);
            rest = tail;
        }
    }
    for (y, row) in frame.rgba.chunks_mut(width).enumerate() {
        let band = y / TILE;
        cut(row, 1, &mut segs[first[band]..first[band + 1]], |s, p| {
            s.rgb.push(p)
        });
    }
    for (y, row) in frame.depth.chunks_mut(width).enumerate() {
        let band = y / TILE;
        cut(row, 1, &mut segs[first[band]..first[band + 1]], |s, p| {
            s.depth.push(p)
        });
    }
    for (k, (_, layer)) in frame.layers.iter_mut().enumerate() {
        for (y, row) in layer.chunks_mut(width).enumerate() {
            let band = y / TILE;
            cut(row, 1, &mut segs[first[band]..first[band + 1]], |s, p| {
                s.layers[k].1.push(p)
            });
        }
    }
    segs
}

/// Rasterises and shades every segment (in parallel), each tile on its own: coverage and depth
/// into the thread's tile buffers, then each visible pixel shaded once into the frame.
fn draw_all(
    ctx: &ShadeCtx,
    bins: &Bins,
    frame: &mut Frame,
    tick: &(dyn Fn(usize, usize) + Sync),
) -> Work {
    let segs = segments(bins, ctx.world.viewport, frame);
    let total = segs.len();
    let done = AtomicUsize::new(0);
    segs.into_par_iter()
        .map_init(TileScratch::default, |scratch, mut seg| {
            let work = crate::simd::with_best_simd(DrawSegment(ctx, bins, scratch, &mut seg));
            tick(done.fetch_add(1, Ordering::Relaxed) + 1, total);
            work
        })
        .reduce(Work::default, Work::add)
}

/// Per-thread scratch of one tile.
#[derive(Default)]
struct TileScratch {
    buffers: TileBuffers,
    /// For per-pixel Phong: the plane slot of each list entry shown in the tile.
    slot: Vec<u32>,
    planes: Vec<PhongTri>,
}

/// The drawing of one segment, as a [`crate::simd::Kernel`].
struct DrawSegment<'a, 'b>(
    &'a ShadeCtx<'a>,
    &'a Bins,
    &'a mut TileScratch,
    &'a mut Segment<'b>,
);

impl crate::simd::Kernel for DrawSegment<'_, '_> {
    type Output = Work;
    #[inline(always)]
    fn run(self) -> Work {
        let DrawSegment(ctx, bins, scratch, seg) = self;
        let mut work = Work::default();
        let t0 = Instant::now();
        let Some(tile) = seg.tile else {
            seg.fill_background(ctx);
            work.shading += t0.elapsed();
            return work;
        };
        let list = &bins.lists[tile];
        scratch.buffers.clear();
        work.fragments += raster_tile(seg.rect, &ctx.tris, list, &mut scratch.buffers);
        let t1 = Instant::now();
        work.shaded += shade_tile(ctx, list, scratch, seg);
        work.raster += t1 - t0;
        work.shading += t1.elapsed();
        work
    }
}

/// Shades every pixel of the tile that a triangle of `list` (not empty) won, and writes the
/// background into the others; returns the pixels shaded.
#[inline(always)]
fn shade_tile(ctx: &ShadeCtx, list: &[u32], s: &mut TileScratch, seg: &mut Segment) -> u64 {
    let [x0, y0, x1, y1] = seg.rect;
    let per_pixel = matches!(ctx.prelit, Prelit::PerPixel);
    if per_pixel {
        // Planes only for the triangles that won a pixel here: most of a dense mesh's don't.
        s.slot.clear();
        s.slot.resize(list.len(), NO_TRIANGLE);
        s.planes.clear();
        for y in 0..y1 - y0 {
            for id in &mut s.buffers.ids[y * TILE..y * TILE + (x1 - x0)] {
                if *id != NO_TRIANGLE {
                    let slot = &mut s.slot[*id as usize];
                    if *slot == NO_TRIANGLE {
                        *slot = s.planes.len() as u32;
                        let t = ctx.tris.tri(list[*id as usize]);
                        s.planes.push(PhongTri::new(ctx.world, t));
                    }
                    *id = *slot;
                }
            }
        }
    }
    let mut packet = Packet::default();
    let mut span = Packet::default();
    let mut shaded = 0;
    let w = x1 - x0;
    for y in y0..y1 {
        let line = (y - y0) * TILE;
        // Packets address output pixels tile-locally, as `line + x`.
        let out_row = line;
        let ids = &s.buffers.ids[line..line + w];
        let covered = ids.iter().filter(|&&id| id != NO_TRIANGLE).count();
        if covered == 0 {
            seg.fill_row(ctx, y - y0);
            continue;
        }
        if covered < w {
            for (x, &id) in ids.iter().enumerate() {
                if id == NO_TRIANGLE {
                    seg.background_pixel(ctx, out_row + x);
                }
            }
        }
        if let Some(depth) = seg.depth.get_mut(y - y0) {
            // Uncovered pixels of the tile buffer still hold the far value.
            depth.copy_from_slice(&s.buffers.depth[line..line + w]);
        }
        let mut x = 0;
        while x < w {
            let id = ids[x];
            if id == NO_TRIANGLE {
                x += 1;
                continue;
            }
            let (px, py) = ((x0 + x) as i32, y as i32);
            if !per_pixel {
                let sample = shade_pixel(ctx, list[id as usize], px, py);
                seg.store(ctx, out_row + x, &sample);
                shaded += 1;
                x += 1;
                continue;
            }
            // (No closures here: they would not be compiled for AVX2, nor inlined.)
            let run = match <&[u32; LANES]>::try_from(ids.get(x..x + LANES).unwrap_or(&[])) {
                Ok(run) => two_triangle_run(id, run),
                Err(_) => None,
            };
            if let Some(run) = run {
                // A run of at most two triangles (and the background): each triangle's
                // planes are evaluated for every lane at once and kept where it won.
                span.set_span(id, run, out_row + x, px, py);
                span.flush(ctx, &s.planes, seg);
                shaded += run.covered.count_ones() as u64;
                x += LANES;
                continue;
            }
            packet.push(id, out_row + x, px, py);
            if packet.count == LANES {
                packet.flush(ctx, &s.planes, seg);
            }
            shaded += 1;
            x += 1;
        }
    }
    packet.flush(ctx, &s.planes, seg);
    shaded
}

impl Segment<'_> {
    /// The background everywhere in the segment (depth: the far value).
    #[inline(always)]
    fn fill_background(&mut self, ctx: &ShadeCtx) {
        for row in 0..self.rgb.len() {
            self.fill_row(ctx, row);
        }
    }

    /// The background in row `row` of the segment.
    #[inline(always)]
    fn fill_row(&mut self, ctx: &ShadeCtx, row: usize) {
        self.rgb[row].fill(ctx.background);
        if let Some(depth) = self.depth.get_mut(row) {
            depth.fill(1.0);
        }
        for (_, layer) in &mut self.layers {
            layer[row].fill(ctx.world.background);
        }
    }

    /// The final-image word of tile-local pixel `i` (`row·TILE + column`).
    #[inline(always)]
    fn rgb_at(&mut self, i: usize) -> &mut u32 {
        &mut self.rgb[i / TILE][i % TILE]
    }

    /// The background at tile-local pixel `i` (of a tile row that is partly covered).
    #[inline(always)]
    fn background_pixel(&mut self, ctx: &ShadeCtx, i: usize) {
        *self.rgb_at(i) = ctx.background;
        for (_, layer) in &mut self.layers {
            layer[i / TILE][i % TILE] = ctx.world.background;
        }
    }

    /// Writes one shaded pixel (tile-local `i`) into the final image and layers.
    #[inline(always)]
    fn store(&mut self, ctx: &ShadeCtx, i: usize, s: &Sample) {
        let total = s.terms.total();
        let encoding = ctx.world.encoding;
        let [r, g, b] = total
            .to_array()
            .map(|c| crate::target::quantize(c, encoding) as u32);
        *self.rgb_at(i) = pack_rgba(r, g, b);
        for (aov, layer) in self.layers.iter_mut() {
            layer[i / TILE][i % TILE] = match aov {
                Aov::Ambient => s.terms.ambient,
                Aov::Diffuse => s.terms.diffuse,
                Aov::Specular => s.terms.specular,
                Aov::Unlit => s.unlit,
                Aov::Normal => s.normal * 0.5 + 0.5,
                Aov::Final | Aov::Depth => total,
            };
        }
    }
}

/// Which lanes of a run of [`LANES`] pixels show which of (at most) two triangles.
#[derive(Clone, Copy)]
struct TwoTriangleRun {
    /// Bit k: pixel k is covered.
    covered: u32,
    /// The second triangle (plane slot), or [`NO_TRIANGLE`] when there is one.
    second: u32,
    /// Bit k: pixel k shows the second triangle.
    second_lanes: u32,
}

/// For the run `ids` whose first pixel shows `first`: the run's layout, if it shows no third
/// triangle.
#[inline(always)]
fn two_triangle_run(first: u32, ids: &[u32; LANES]) -> Option<TwoTriangleRun> {
    let mut second = NO_TRIANGLE;
    let (mut covered, mut second_lanes, mut third) = (0u32, 0u32, false);
    for (k, &id) in ids.iter().enumerate() {
        if id != first && id != NO_TRIANGLE && second == NO_TRIANGLE {
            second = id;
        }
        covered |= ((id != NO_TRIANGLE) as u32) << k;
        second_lanes |= ((id == second && id != first) as u32) << k;
        third |= id != first && id != second && id != NO_TRIANGLE;
    }
    (!third).then_some(TwoTriangleRun {
        covered,
        second,
        second_lanes,
    })
}

/// Up to [`LANES`] Phong-shaded pixels gathered for one pass of the batch kernel.
#[derive(Default)]
struct Packet {
    count: usize,
    /// Set by [`Packet::set_span`]: lane k is pixel (x + k, y) of triangle `id[0]`, or of
    /// `run.second` where `run.second_lanes` says so, and the background where not covered.
    run: Option<TwoTriangleRun>,
    index: [usize; LANES],
    material: [u32; LANES],
    id: [u32; LANES],
    xy: [[i32; 2]; LANES],
    p: Lane3,
    n: Lane3,
    ambient: Lane3,
    sign: [f32; LANES],
    m: MaterialLanes,
}

/// What per-pixel Phong needs of a screen triangle: planes of world position and normal
/// (see [`Planes`]), its facing and its material.
struct PhongTri {
    planes: Planes<6>,
    sign: f32,
    material: u32,
}

impl PhongTri {
    fn new(w: &World, t: &ScreenTri) -> Self {
        let vi = w.triangles[t.source as usize].map(|v| v as usize);
        let attrs = t.bary.map(|b| {
            let p = w.positions[vi[0]] * b.x + w.positions[vi[1]] * b.y + w.positions[vi[2]] * b.z;
            let n = w.normals[vi[0]] * b.x + w.normals[vi[1]] * b.y + w.normals[vi[2]] * b.z;
            [p.x, p.y, p.z, n.x, n.y, n.z]
        });
        PhongTri {
            planes: Planes::new(t, attrs),
            sign: if t.back_facing { -1.0 } else { 1.0 },
            material: w.triangle_material[t.source as usize],
        }
    }
}

impl Packet {
    /// Adds output pixel `i`, at (x, y), covered by plane slot `id`.
    #[inline(always)]
    fn push(&mut self, id: u32, i: usize, x: i32, y: i32) {
        let k = self.count;
        self.id[k] = id;
        self.xy[k] = [x, y];
        self.index[k] = i;
        self.count += 1;
    }

    /// Fills every lane with consecutive pixels of one row, all covered by slot `id`, from
    /// output pixel `i` at (x, y).
    #[inline(always)]
    fn set_span(&mut self, id: u32, run: TwoTriangleRun, i: usize, x: i32, y: i32) {
        self.count = LANES;
        self.run = Some(run);
        self.id[0] = id;
        self.xy[0] = [x, y];
        for k in 0..LANES {
            self.index[k] = i + k;
        }
    }

    /// [`Packet::interpolate`] for a span: the planes are shared, so every lane's arithmetic
    /// is the same and vectorises.
    #[inline(always)]
    fn interpolate_span(
        &mut self,
        run: TwoTriangleRun,
        tris: &[PhongTri],
        folded: &[FoldedMaterial],
    ) {
        let (x, y) = (self.xy[0][0], self.xy[0][1]);
        let first = &tris[self.id[0] as usize];
        fill_lanes(first, x, y, &mut self.p, &mut self.n);
        let m = &folded[first.material as usize];
        for c in 0..3 {
            self.ambient[c] = [m.ambient[c]; LANES];
            self.m.kd_cd[c] = [m.kd_cd[c]; LANES];
            self.m.ks_cs[c] = [m.ks_cs[c]; LANES];
        }
        self.m.shininess = [m.shininess; LANES];
        self.sign = [first.sign; LANES];
        self.material = [first.material; LANES];
        if run.second == NO_TRIANGLE {
            return;
        }
        // The second triangle's lanes, kept where it won (bit masks compile to selects).
        let t = &tris[run.second as usize];
        let m = &folded[t.material as usize];
        let (mut p, mut n) = ([[0.0; LANES]; 3], [[0.0; LANES]; 3]);
        fill_lanes(t, x, y, &mut p, &mut n);
        let mut mine = [0u32; LANES];
        for (k, bits) in mine.iter_mut().enumerate() {
            *bits = 0u32.wrapping_sub((run.second_lanes >> k) & 1);
        }
        #[inline(always)]
        fn pick(dst: &mut Lane, src: &Lane, mine: &[u32; LANES]) {
            for k in 0..LANES {
                dst[k] =
                    f32::from_bits((src[k].to_bits() & mine[k]) | (dst[k].to_bits() & !mine[k]));
            }
        }
        for c in 0..3 {
            pick(&mut self.p[c], &p[c], &mine);
            pick(&mut self.n[c], &n[c], &mine);
            pick(&mut self.ambient[c], &[m.ambient[c]; LANES], &mine);
            pick(&mut self.m.kd_cd[c], &[m.kd_cd[c]; LANES], &mine);
            pick(&mut self.m.ks_cs[c], &[m.ks_cs[c]; LANES], &mine);
        }
        pick(&mut self.m.shininess, &[m.shininess; LANES], &mine);
        pick(&mut self.sign, &[t.sign; LANES], &mine);
        for (material, &mine) in self.material.iter_mut().zip(&mine) {
            *material = (t.material & mine) | (*material & !mine);
        }
    }

    /// Lane `k` at offset (dx, dy) from the origin of `t`'s planes.
    #[inline(always)]
    fn set_lane(&mut self, k: usize, t: &PhongTri, m: &FoldedMaterial, dx: f32, dy: f32) {
        let pl = &t.planes;
        let inv = 1.0 / (pl.q[0] + pl.q[1] * dx + pl.q[2] * dy);
        for c in 0..3 {
            let (a, b) = (&pl.a[c], &pl.a[c + 3]);
            self.p[c][k] = (a[0] + a[1] * dx + a[2] * dy) * inv;
            self.n[c][k] = (b[0] + b[1] * dx + b[2] * dy) * inv;
            self.ambient[c][k] = m.ambient[c];
        }
        self.sign[k] = t.sign;
        self.material[k] = t.material;
        self.m.set(k, m);
    }

    /// Evaluates each lane's planes: position, unnormalised normal, facing and material.
    #[inline(always)]
    fn interpolate(&mut self, tris: &[PhongTri], folded: &[FoldedMaterial]) {
        if let Some(run) = self.run {
            return self.interpolate_span(run, tris, folded);
        }
        for k in 0..self.count {
            let t = &tris[self.id[k] as usize];
            let dx = (self.xy[k][0] - t.planes.origin[0]) as f32;
            let dy = (self.xy[k][1] - t.planes.origin[1]) as f32;
            self.set_lane(k, t, &folded[t.material as usize], dx, dy);
        }
    }

    /// Shades the gathered pixels and stores them in `band`.
    #[inline(always)]
    fn flush(&mut self, ctx: &ShadeCtx, tris: &[PhongTri], band: &mut Segment) {
        if self.count == 0 {
            return;
        }
        self.interpolate(tris, &ctx.folded);
        normalize_lanes(&mut self.n, &self.sign);
        let lit = light_lanes(&ctx.lighting, &self.p, &self.n, &self.m);
        if ctx.fast_store {
            // Terms::total's order: ambient + diffuse + specular.
            let mut codes = [[0u32; LANES]; 3];
            for (c, code) in codes.iter_mut().enumerate() {
                let mut total = [0.0; LANES];
                for (k, t) in total.iter_mut().enumerate() {
                    *t = self.ambient[c][k] + lit.diffuse[c][k] + lit.specular[c][k];
                }
                *code = crate::target::quantize_linear_lanes(&total);
            }
            let mut words = [0u32; LANES];
            for (k, w) in words.iter_mut().enumerate() {
                *w = pack_rgba(codes[0][k], codes[1][k], codes[2][k]);
            }
            if let Some(run) = self.run {
                // Consecutive pixels of one row: one 8-word store.
                for (k, word) in words.iter_mut().enumerate() {
                    let keep = 0u32.wrapping_sub((run.covered >> k) & 1);
                    *word = (*word & keep) | (ctx.background & !keep);
                }
                let i = self.index[0];
                let x = i % TILE;
                band.rgb[i / TILE][x..x + LANES].copy_from_slice(&words);
            } else {
                for (k, &index) in self.index[..self.count].iter().enumerate() {
                    *band.rgb_at(index) = words[k];
                }
            }
        } else {
            for k in 0..self.count {
                let shown = match self.run {
                    Some(run) => (run.covered >> k) & 1 == 1,
                    None => true,
                };
                if !shown {
                    // The background, already written.
                    continue;
                }
                let material = self.material[k] as usize;
                let s = Sample {
                    terms: lane_terms(&lit, k, ctx.folded[material].ambient),
                    unlit: ctx.world.materials[material].color,
                    normal: glam::Vec3::new(self.n[0][k], self.n[1][k], self.n[2][k]),
                };
                band.store(ctx, self.index[k], &s);
            }
        }
        self.count = 0;
    }
}

/// Position and unnormalised normal of `t`'s planes for the consecutive pixels from (x, y):
/// the same arithmetic as [`Packet::set_lane`], lane-parallel.
#[inline(always)]
fn fill_lanes(t: &PhongTri, x: i32, y: i32, p: &mut Lane3, n: &mut Lane3) {
    let pl = &t.planes;
    let dy = (y - pl.origin[1]) as f32;
    let x0 = x - pl.origin[0];
    // (Plain loops: `array::from_fn` is not always inlined, and then not vectorised.)
    let mut dx = [0.0; LANES];
    let mut inv = [0.0; LANES];
    for k in 0..LANES {
        dx[k] = (x0 + k as i32) as f32;
        inv[k] = 1.0 / (pl.q[0] + pl.q[1] * dx[k] + pl.q[2] * dy);
    }
    for c in 0..3 {
        let (a, b) = (&pl.a[c], &pl.a[c + 3]);
        for k in 0..LANES {
            p[c][k] = (a[0] + a[1] * dx[k] + a[2] * dy) * inv[k];
            n[c][k] = (b[0] + b[1] * dx[k] + b[2] * dy) * inv[k];
        }
    }
}

/// `n ← sign · n / |n|` per lane (the zero vector stays zero, as `normalize_or_zero`).
#[inline(always)]
fn normalize_lanes(n: &mut Lane3, sign: &[f32; LANES]) {
    for i in 0..LANES {
        let len = (n[0][i] * n[0][i] + n[1][i] * n[1][i] + n[2][i] * n[2][i]).sqrt();
        let inv = if len > 0.0 { sign[i] / len } else { 0.0 };
        for component in n.iter_mut() {
            component[i] *= inv;
        }
    }
}

/// Shades the centre of pixel (x, y) covered by screen triangle `id` (flat and Gouraud).
fn shade_pixel(ctx: &ShadeCtx, id: u32, x: i32, y: i32) -> Sample {
    let t = ctx.tris.tri(id);
    if let Prelit::Triangles(samples) = ctx.prelit {
        let (chunk, i) = split_id(id);
        return samples[chunk][i];
    }
    let w = ctx.world;
    let e = t.edges_at(ScreenTri::pixel_centre(x, y));
    let b = t.source_bary(e);
    let vi = w.triangles[t.source as usize].map(|i| i as usize);
    let sign = if t.back_facing { -1.0 } else { 1.0 };
    let normal = (w.normals[vi[0]] * b.x + w.normals[vi[1]] * b.y + w.normals[vi[2]] * b.z)
        .normalize_or_zero()
        * sign;
    if let Prelit::Vertices(lit) = ctx.prelit {
        let side = t.back_facing as usize;
        let terms = Terms::weighted(
            [
                &lit[vi[0]][side].terms,
                &lit[vi[1]][side].terms,
                &lit[vi[2]][side].terms,
            ],
            b.to_array(),
        );
        let unlit =
            lit[vi[0]][0].unlit * b.x + lit[vi[1]][0].unlit * b.y + lit[vi[2]][0].unlit * b.z;
        return Sample {
            terms,
            unlit,
            normal,
        };
    }
    let p_world = w.positions[vi[0]] * b.x + w.positions[vi[1]] * b.y + w.positions[vi[2]] * b.z;
    let material = &w.materials[w.triangle_material[t.source as usize] as usize];
    evaluate(w, material, p_world, normal)
}

/// The reflection model at one point with the world's lights.
fn evaluate(w: &World, material: &Material, p_world: Vec3, normal: Vec3) -> Sample {
    let at = ShadePoint {
        p_world,
        normal,
        eye: w.camera.position,
    };
    Sample {
        terms: shade(&at, material, w.ambient, &w.lights, w.specular),
        unlit: material.color,
        normal,
    }
}

/// Gouraud: each vertex lit with its normal (front) and the negated normal (back).
fn light_vertices(w: &World) -> Vec<[Sample; 2]> {
    (0..w.positions.len())
        .into_par_iter()
        .with_min_len(1024)
        .map(|i| {
            let m = &w.materials[w.vertex_material[i] as usize];
            let (p, n) = (w.positions[i], w.normals[i]);
            [evaluate(w, m, p, n), evaluate(w, m, p, -n)]
        })
        .collect()
}

/// Flat: the source triangle lit once at its centroid with its face normal (−n if back-facing).
fn flat_sample(w: &World, t: &ScreenTri) -> Sample {
    let vi = w.triangles[t.source as usize];
    let p = vi.map(|i| w.positions[i as usize]);
    let centroid = (p[0] + p[1] + p[2]) / 3.0;
    let face = (p[1] - p[0]).cross(p[2] - p[0]).normalize_or_zero();
    let normal = if t.back_facing { -face } else { face };
    let material = &w.materials[w.triangle_material[t.source as usize] as usize];
    evaluate(w, material, centroid, normal)
}
