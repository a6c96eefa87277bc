//! One frame, start to end: the stages of [`render_frame`], what a frame is asked for
//! ([`RenderOptions`]) and what it cost ([`RenderStats`]).
//!
//! The stages, in the order a frame runs them (each timed in [`StageTimes`]): the vertex
//! transform; clipping and triangle setup, in parallel chunks kept in submission order; binning
//! into 64×64 tiles; then each tile, in parallel, rasterised into its own depth and visibility
//! buffers and shaded at once, every visible pixel exactly once, straight into the frame.
//! Gouraud vertex colours and flat triangle colours are computed before rasterisation.

use crate::pipeline::bin::{Bins, bin_ranges};
use crate::pipeline::front::{self, FrontScratch, FrontView};
use crate::pipeline::tile::{TilePass, draw_all};
use crate::shading::Shading;
use crate::shading::flat::light_triangles;
use crate::shading::gouraud::light_vertices;
use crate::shading::pass::{Prelit, ShadePass, ShadePaths};
use crate::shadow::Occluders;
use crate::simd::SimdLevel;
use crate::target::{Aov, Frame};
use crate::world::World;
use std::fmt;
use std::time::{Duration, Instant};

/// What to produce besides the final image (everything about *what* to render is in the
/// [`World`]; the threads are the [`crate::Renderer`]'s).
#[derive(Clone, Copy, Default)]
pub struct RenderOptions<'a> {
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
    /// Building what shadow rays are tested against (SPEC §7; zero without shadows).
    pub shadows: Duration,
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
    /// Shading evaluations: each visible pixel once per triangle it shows (once, without
    /// multisampling).
    pub fragments_shaded: u64,
    /// Samples that show a triangle (the covered pixels, without multisampling).
    pub samples_covered: u64,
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

/// The per-frame working memory that a [`Renderer`] keeps between frames.
#[derive(Default)]
pub(crate) struct FrameScratch {
    front: FrontScratch,
    bins: Bins,
}

/// Which of the equivalent code paths a frame takes (tests compare them byte for byte).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct KernelPaths {
    /// The instruction set of the tile kernels.
    pub simd: SimdLevel,
    /// The shading's packet and store paths.
    pub shade: ShadePaths,
}

/// `f()`, with its wall time added to `slot`.
fn timed<T>(slot: &mut Duration, f: impl FnOnce() -> T) -> T {
    let start = Instant::now();
    let out = f();
    *slot += start.elapsed();
    out
}

/// Renders `world` into `frame` with the working memory `scratch`, in the current rayon pool.
pub(crate) fn render_frame(
    world: &World,
    options: &RenderOptions,
    paths: KernelPaths,
    scratch: &mut FrameScratch,
    frame: &mut Frame,
) -> RenderStats {
    let mut t = StageTimes::default();
    let FrameScratch { front, bins } = scratch;
    let occluders = timed(&mut t.shadows, || Occluders::prepare(world, paths.simd));
    let occluders = occluders.as_ref();
    let camera = FrontView::camera(world);
    timed(&mut t.vertex, || front::transform(&camera, front));
    let mut prelit = Prelit::PerPixel;
    if world.shading == Shading::Gouraud {
        prelit = Prelit::Vertices(timed(&mut t.vertex, || light_vertices(world, occluders)));
    }
    let clipped = timed(&mut t.setup, || front::clip_and_setup(&camera, front));
    let tris = front.triangles();
    if world.shading == Shading::Flat {
        prelit = Prelit::Triangles(timed(&mut t.setup, || {
            light_triangles(world, tris, occluders)
        }));
    }
    timed(&mut t.binning, || {
        bin_ranges(&front.ranges, world.viewport, bins)
    });
    let (width, height) = (world.viewport.width, world.viewport.height);
    let depth_range = [world.camera.near, world.camera.far];
    timed(&mut t.resolve, || {
        frame.reset([width, height], world.encoding, options.layers, depth_range)
    });
    let layered = !frame.layers.is_empty();
    let shader = ShadePass::new(world, tris, prelit, occluders, layered, paths.shade);
    let pass = TilePass {
        shader: &shader,
        tris,
        bins,
        simd: paths.simd,
        samples: world.samples.count(),
    };
    let tick = |done: usize, total: usize| {
        if let Some(progress) = options.progress {
            progress(done, total);
        }
    };
    let start = Instant::now();
    let work = draw_all(&pass, frame, &tick);
    // Rasterisation and shading run fused, tile by tile; the pass's wall time is split between
    // them in proportion to the CPU time each took.
    let wall = start.elapsed().as_secs_f64();
    let cpu = (work.raster + work.shading).as_secs_f64().max(1e-12);
    t.raster = Duration::from_secs_f64(wall * work.raster.as_secs_f64() / cpu);
    t.shading = Duration::from_secs_f64(wall * work.shading.as_secs_f64() / cpu);
    RenderStats {
        triangles_in: world.triangles.len() + world.degenerate_triangles,
        triangles_degenerate: world.degenerate_triangles,
        triangles_clipped: clipped,
        triangles_after_clip: tris.len(),
        fragments_rasterized: work.fragments,
        fragments_shaded: work.shaded,
        samples_covered: work.samples_covered,
        times: t,
    }
}
