//! The per-tile task of a frame: rasterise one tile's triangle list into the thread's own depth
//! and visibility buffers (small enough to stay in cache), then hand the buffers to the shader,
//! which shades each visible pixel once and writes the tile's pixels.
//!
//! Segments run in parallel; each is drawn by the same code from the same triangle list
//! whatever thread takes it, so the frame is the same bytes for any thread count. The raster
//! and the shading of a tile run inside one [`crate::simd::Kernel`], so both are compiled for
//! AVX2 where the CPU has it.

use super::bin::Bins;
use super::front::TriStore;
use super::raster::raster_tile;
use super::sample_planes::TileBuffers;
use super::samples::{Pattern, Single, Standard4, Standard8, Standard16};
use super::segment::{Background, Segment, segments};
use crate::simd::{Isa, Kernel, SimdLevel, run_kernel};
use crate::target::Frame;
use rayon::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// What turns a rasterised tile into pixels.
pub(crate) trait TileShader: Sync {
    /// Per-thread working memory of [`TileShader::shade_tile`], reused from tile to tile.
    type Scratch: Default + Send;

    /// Shades every pixel of `seg` that a triangle of `list` won at a sample in `raster`
    /// (which holds, per sample of the pattern `P` and pixel, the winner's position in
    /// `list`), writes the background into the others, and returns the shading evaluations
    /// made and the samples covered. Implementations are `#[inline(always)]`, so that they are
    /// compiled into the kernel that calls them.
    fn shade_tile<P: Pattern>(
        &self,
        list: &[u32],
        raster: &mut TileBuffers,
        scratch: &mut Self::Scratch,
        seg: &mut Segment,
    ) -> Shaded;

    /// The background of every output.
    fn background(&self) -> Background;
}

/// What shading a tile did.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Shaded {
    /// Evaluations of the model (or of its prelit values): one per pixel and triangle shown.
    pub evaluations: u64,
    /// Samples that show a triangle.
    pub samples_covered: u64,
}

/// What drawing some segments did and cost.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Work {
    /// Fragments that passed the depth test, overdraw included.
    pub fragments: u64,
    /// Shading evaluations.
    pub shaded: u64,
    /// Samples that show a triangle.
    pub samples_covered: u64,
    /// CPU time spent rasterising.
    pub raster: Duration,
    /// CPU time spent shading and writing pixels.
    pub shading: Duration,
}

impl Work {
    fn add(mut self, o: Work) -> Work {
        self.fragments += o.fragments;
        self.shaded += o.shaded;
        self.samples_covered += o.samples_covered;
        self.raster += o.raster;
        self.shading += o.shading;
        self
    }
}

/// One thread's working memory for the tiles it draws.
#[derive(Default)]
struct TileScratch<S> {
    raster: TileBuffers,
    shading: S,
}

/// The frame's triangles, tiles and shader: what every tile task reads.
pub(crate) struct TilePass<'a, S> {
    /// The shader of the visible pixels.
    pub shader: &'a S,
    /// The screen triangles.
    pub tris: TriStore<'a>,
    /// Each tile's triangle list.
    pub bins: &'a Bins,
    /// Which instruction set the tile kernels run with.
    pub simd: SimdLevel,
    /// Samples per pixel (1, 4, 8 or 16: the standard patterns).
    pub samples: usize,
}

/// Rasterises and shades every segment of `frame`, in parallel; `tick(done, total)` is called
/// as segments finish.
pub(crate) fn draw_all<S: TileShader>(
    pass: &TilePass<S>,
    frame: &mut Frame,
    tick: &(dyn Fn(usize, usize) + Sync),
) -> Work {
    match pass.samples {
        4 => draw_all_with::<S, Standard4>(pass, frame, tick),
        8 => draw_all_with::<S, Standard8>(pass, frame, tick),
        16 => draw_all_with::<S, Standard16>(pass, frame, tick),
        _ => draw_all_with::<S, Single>(pass, frame, tick),
    }
}

/// [`draw_all`] with the sample pattern `P`.
fn draw_all_with<S: TileShader, P: Pattern>(
    pass: &TilePass<S>,
    frame: &mut Frame,
    tick: &(dyn Fn(usize, usize) + Sync),
) -> Work {
    let vp = crate::pipeline::setup::Viewport {
        width: frame.width,
        height: frame.height,
    };
    let segs = segments(pass.bins, vp, frame);
    let total = segs.len();
    let done = AtomicUsize::new(0);
    segs.into_par_iter()
        .map_init(TileScratch::<S::Scratch>::default, |scratch, mut seg| {
            let task = DrawSegment::<S, P> {
                pass,
                scratch,
                seg: &mut seg,
                pattern: std::marker::PhantomData,
            };
            let work = run_kernel(pass.simd, task);
            tick(done.fetch_add(1, Ordering::Relaxed) + 1, total);
            work
        })
        .reduce(Work::default, Work::add)
}

/// The drawing of one segment with the sample pattern `P`, as a [`Kernel`].
struct DrawSegment<'a, 'b, S: TileShader, P: Pattern> {
    pass: &'a TilePass<'a, S>,
    scratch: &'a mut TileScratch<S::Scratch>,
    seg: &'a mut Segment<'b>,
    pattern: std::marker::PhantomData<P>,
}

impl<S: TileShader, P: Pattern> Kernel for DrawSegment<'_, '_, S, P> {
    type Output = Work;
    #[inline(always)]
    fn run<I: Isa>(self, isa: I) -> Work {
        let DrawSegment {
            pass, scratch, seg, ..
        } = self;
        let mut work = Work::default();
        let t0 = Instant::now();
        let Some(tile) = seg.tile else {
            seg.fill_background(pass.shader.background());
            work.shading += t0.elapsed();
            return work;
        };
        let list = &pass.bins.lists[tile];
        scratch.raster.clear(P::N);
        work.fragments +=
            raster_tile::<P, _, _>(isa, seg.rect, &pass.tris, list, &mut scratch.raster);
        let t1 = Instant::now();
        let shaded =
            (pass.shader).shade_tile::<P>(list, &mut scratch.raster, &mut scratch.shading, seg);
        work.shaded += shaded.evaluations;
        work.samples_covered += shaded.samples_covered;
        work.raster += t1 - t0;
        work.shading += t1.elapsed();
        work
    }
}
