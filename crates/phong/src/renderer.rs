//! [`Renderer`]: the thread pool and the working memory of frames, kept between them.
//!
//! A frame needs tens of megabytes of working arrays (clip-space vertices, screen triangles,
//! tile lists) and its image buffers. A renderer keeps the arrays, and [`Renderer::render_into`]
//! reuses a frame's buffers, so an interactive program or a benchmark rendering many frames
//! allocates (and page-faults) that memory once.

use crate::render::{
    FrameScratch, KernelPaths, RenderError, RenderOptions, RenderStats, render_frame,
};
use crate::target::Frame;
use crate::world::World;

/// Renders one frame of `world` in the current rayon pool (see [`Renderer`] to choose the
/// thread count and to reuse memory between frames).
pub fn render(world: &World, options: &RenderOptions) -> (Frame, RenderStats) {
    Renderer::current_pool().render(world, options)
}

/// Renders frames on its own thread pool (or the current rayon pool), reusing its memory.
///
/// ```
/// let mut world = phong::Scene::default_scene().to_world(std::path::Path::new(".")).unwrap();
/// world.viewport = phong::Viewport { width: 64, height: 48 };
/// let mut renderer = phong::Renderer::new(Some(2)).unwrap();
/// let (first, _) = renderer.render(&world, &phong::RenderOptions::default());
/// let (second, _) = renderer.render(&world, &phong::RenderOptions::default());
/// assert_eq!(first, second);
/// ```
pub struct Renderer {
    /// `None`: the pool the caller runs in.
    pool: Option<rayon::ThreadPool>,
    scratch: FrameScratch,
    pub(crate) paths: KernelPaths,
}

impl Renderer {
    /// A renderer on a pool of `threads` workers (at least 1), or, with `None`, on the rayon
    /// pool it is called from. The output is the same bytes for any thread count.
    pub fn new(threads: Option<usize>) -> Result<Renderer, RenderError> {
        let pool = threads
            .map(|n| {
                rayon::ThreadPoolBuilder::new()
                    .num_threads(n.max(1))
                    .build()
                    .map_err(|e| RenderError::Threads(e.to_string()))
            })
            .transpose()?;
        Ok(Renderer {
            pool,
            scratch: FrameScratch::default(),
            paths: KernelPaths::default(),
        })
    }

    /// A renderer on the rayon pool it is called from.
    pub fn current_pool() -> Renderer {
        Renderer {
            pool: None,
            scratch: FrameScratch::default(),
            paths: KernelPaths::default(),
        }
    }

    /// The number of threads a frame is drawn with.
    pub fn threads(&self) -> usize {
        match &self.pool {
            Some(pool) => pool.current_num_threads(),
            None => rayon::current_num_threads(),
        }
    }

    /// Runs `work` on the renderer's pool (so that other parallel work, a simplification say,
    /// uses the same threads).
    pub fn install<R: Send>(&self, work: impl FnOnce() -> R + Send) -> R {
        match &self.pool {
            Some(pool) => pool.install(work),
            None => work(),
        }
    }

    /// Renders one frame of `world`.
    pub fn render(&mut self, world: &World, options: &RenderOptions) -> (Frame, RenderStats) {
        let mut frame = Frame::default();
        let stats = self.render_into(world, options, &mut frame);
        (frame, stats)
    }

    /// Renders one frame of `world` into `frame`, reusing its buffers (resized as needed).
    pub fn render_into(
        &mut self,
        world: &World,
        options: &RenderOptions,
        frame: &mut Frame,
    ) -> RenderStats {
        let Renderer {
            pool,
            scratch,
            paths,
        } = self;
        let mut draw = || render_frame(world, options, *paths, scratch, frame);
        match pool {
            Some(pool) => pool.install(draw),
            None => draw(),
        }
    }
}

#[cfg(test)]
mod tests;
