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
use super::raster::{TileBuffers, raster_tile};
use super::segment::{Background, Segment, segments};
use crate::simd::{Kernel, SimdLevel, run_kernel};
use crate::target::Frame;
use rayon::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// What turns a rasterised tile into pixels.
pub(crate) trait TileShader: Sync {
    /// Per-thread working memory of [`TileShader::shade_tile`], reused from tile to tile.
    type Scratch: Default + Send;

    /// Shades every pixel of `seg` that a triangle of `list` won in `raster` (which holds, per
    /// pixel, the winner's position in `list`), writes the background into the others, and
    /// returns the pixels shaded. Implementations are `#[inline(always)]`, so that they are
    /// compiled into the kernel that calls them.
    fn shade_tile(
        &self,
        list: &[u32],
        raster: &mut TileBuffers,
        scratch: &mut Self::Scratch,
        seg: &mut Segment,
    ) -> u64;

    /// The background of every output.
    fn background(&self) -> Background;
}

/// What drawing some segments did and cost.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Work {
    /// Fragments that passed the depth test, overdraw included.
    pub fragments: u64,
    /// Pixels shaded.
    pub shaded: u64,
    /// CPU time spent rasterising.
    pub raster: Duration,
    /// CPU time spent shading and writing pixels.
    pub shading: Duration,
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
}

/// Rasterises and shades every segment of `frame`, in parallel; `tick(done, total)` is called
/// as segments finish.
pub(crate) fn draw_all<S: TileShader>(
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
            let task = DrawSegment {
                pass,
                scratch,
                seg: &mut seg,
            };
            let work = run_kernel(pass.simd, task);
            tick(done.fetch_add(1, Ordering::Relaxed) + 1, total);
            work
        })
        .reduce(Work::default, Work::add)
}

/// The drawing of one segment, as a [`Kernel`].
struct DrawSegment<'a, 'b, S: TileShader> {
    pass: &'a TilePass<'a, S>,
    scratch: &'a mut TileScratch<S::Scratch>,
    seg: &'a mut Segment<'b>,
}

impl<S: TileShader> Kernel for DrawSegment<'_, '_, S> {
    type Output = Work;
    #[inline(always)]
    fn run(self) -> Work {
        let DrawSegment { pass, scratch, seg } = self;
        let mut work = Work::default();
        let t0 = Instant::now();
        let Some(tile) = seg.tile else {
            seg.fill_background(pass.shader.background());
            work.shading += t0.elapsed();
            return work;
        };
        let list = &pass.bins.lists[tile];
        scratch.raster.clear();
        work.fragments += raster_tile(seg.rect, &pass.tris, list, &mut scratch.raster);
        let t1 = Instant::now();
        work.shaded += pass
            .shader
            .shade_tile(list, &mut scratch.raster, &mut scratch.shading, seg);
        work.raster += t1 - t0;
        work.shading += t1.elapsed();
        work
    }
}
