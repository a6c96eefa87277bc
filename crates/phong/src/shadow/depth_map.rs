//! A shadow map: the window depth of the nearest triangle at each texel centre, drawn by the
//! camera's own pipeline (front end, binning, the tile rasteriser with its top-left rule and
//! `GL_LESS`) with no shading at all.
//!
//! Texels are stored tile by tile, as the rasteriser produces them (each 64×64 tile one
//! contiguous block), so tiles are drawn in parallel into their own block and the texels a
//! lookup reads are close together; a tile no triangle touches has no block at all (most of a
//! cube map's faces see little of a scene). Every tile is drawn by the same code from the same
//! triangle list, so the map is the same whatever the thread count.

use super::projection::MapProjection;
use crate::pipeline::TILE;
use crate::pipeline::bin::{Bins, bin_ranges};
use crate::pipeline::front::{self, FrontScratch, FrontView};
use crate::pipeline::raster::{Triangles, raster_tile_depth};
use crate::pipeline::sample_planes::{TILE_PIXELS, TileBuffers};
use crate::pipeline::samples::Samples;
use crate::pipeline::setup::Viewport;
use crate::simd::{Isa, Kernel, SimdLevel, run_kernel};
use glam::Vec3;
use rayon::prelude::*;

/// A square depth map, `size` texels a side.
pub(crate) struct DepthMap {
    /// Texels per side.
    pub size: u32,
    /// Tiles per row.
    tiles_x: usize,
    /// Per tile (row-major), its window depths (row-major, [`TILE`] a row; 1 where nothing
    /// was drawn), or `None` where no triangle touches the tile.
    tiles: Vec<Option<Box<[f32; TILE_PIXELS]>>>,
}

/// The working memory of [`DepthMap::draw`], reused from map to map.
#[derive(Default)]
pub(crate) struct MapScratch {
    front: FrontScratch,
    bins: Bins,
}

/// The far depth: what a texel holds where nothing was drawn.
pub(crate) const FAR: f32 = 1.0;

impl DepthMap {
    /// Draws the triangles `triangles` over `positions` through `projection` into a map of
    /// `size` texels a side, with the front end's and the binning's memory `scratch` (kept
    /// from map to map).
    pub fn draw(
        positions: &[Vec3],
        triangles: &[[u32; 3]],
        projection: &MapProjection,
        size: u32,
        simd: SimdLevel,
        scratch: &mut MapScratch,
    ) -> DepthMap {
        let viewport = Viewport {
            width: size,
            height: size,
        };
        let view = FrontView {
            positions,
            triangles,
            triangle_rank: &[],
            clip_from_world: projection.clip_from_world,
            viewport,
            samples: Samples::default(),
        };
        let MapScratch { front, bins } = scratch;
        front::transform(&view, front);
        front::clip_and_setup(&view, front);
        bin_ranges(&front.ranges, viewport, bins);
        let tris = front.triangles();
        let tiles = (0..bins.lists.len())
            .into_par_iter()
            .map_init(TileBuffers::default, |buffers, tile| {
                let list = &bins.lists[tile];
                if list.is_empty() {
                    return None;
                }
                let rect = bins.tile_rect(tile, viewport);
                let draw = DrawTileDepth {
                    rect,
                    tris: &tris,
                    list,
                    buffers,
                };
                Some(run_kernel(simd, draw))
            })
            .collect();
        DepthMap {
            size,
            tiles_x: bins.tiles_x,
            tiles,
        }
    }

    /// The depth at texel (x, y), each clamped to the map.
    #[inline(always)]
    pub fn at(&self, x: i32, y: i32) -> f32 {
        let last = self.size as i32 - 1;
        let (x, y) = (x.clamp(0, last) as usize, y.clamp(0, last) as usize);
        match &self.tiles[(y / TILE) * self.tiles_x + x / TILE] {
            Some(texels) => texels[(y % TILE) * TILE + x % TILE],
            None => FAR,
        }
    }

    /// The 4×4 texels from (x0, y0), when they lie inside one tile of the map: `Some(None)`
    /// where that tile is empty (every texel [`FAR`]), `None` when they straddle tiles or the
    /// map's edge.
    #[inline(always)]
    pub fn block(&self, x0: i32, y0: i32) -> Option<Option<Block<'_>>> {
        let last = self.size as i32 - 4;
        let inside = (x0 >= 0) & (y0 >= 0) & (x0 <= last) & (y0 <= last);
        // Past the tile's last four columns or rows (x0, y0 ≥ 0 here).
        let straddles = (x0 as usize % TILE > TILE - 4) | (y0 as usize % TILE > TILE - 4);
        if !inside || straddles {
            return None;
        }
        let (x, y) = (x0 as usize, y0 as usize);
        let tile = &self.tiles[(y / TILE) * self.tiles_x + x / TILE];
        Some(tile.as_ref().map(|texels| Block {
            texels,
            first: (y % TILE) * TILE + x % TILE,
        }))
    }
}

/// 4×4 texels inside one tile.
pub(crate) struct Block<'a> {
    texels: &'a [f32; TILE_PIXELS],
    /// The position of the top-left texel in the tile.
    first: usize,
}

impl Block<'_> {
    /// The block's 16 texels, row by row (texel (i, j) at `4 j + i`).
    #[inline(always)]
    pub fn texels(&self) -> [f32; 16] {
        // One bounds check for the four rows.
        let rows = &self.texels[self.first..self.first + 3 * TILE + 4];
        let mut out = [0.0; 16];
        for (j, row) in out.chunks_exact_mut(4).enumerate() {
            row.copy_from_slice(&rows[j * TILE..j * TILE + 4]);
        }
        out
    }
}

/// The depth-only drawing of one tile, as a [`Kernel`].
struct DrawTileDepth<'a, T: Triangles + ?Sized> {
    rect: [usize; 4],
    tris: &'a T,
    list: &'a [u32],
    buffers: &'a mut TileBuffers,
}

impl<T: Triangles + ?Sized> Kernel for DrawTileDepth<'_, T> {
    type Output = Box<[f32; TILE_PIXELS]>;
    #[inline(always)]
    fn run<I: Isa>(self, isa: I) -> Self::Output {
        // Between tiles the first plane's depths are all FAR: a new plane's, or those put
        // in place of the last tile's, which were handed out.
        if self.buffers.planes.is_empty() {
            self.buffers.clear(1);
        }
        raster_tile_depth(isa, self.rect, self.tris, self.list, self.buffers);
        std::mem::replace(
            &mut self.buffers.planes[0].depth,
            Box::new([FAR; TILE_PIXELS]),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shadow::projection::{Bounds, directional};

    /// A square at height `y` seen straight down: texels inside it hold its depth, the rest 1;
    /// a second square above it wins where they overlap.
    #[test]
    fn the_nearest_triangle_wins_each_texel() {
        let quad =
            |y: f32, r: f32| [[-r, y, -r], [r, y, -r], [r, y, r], [-r, y, r]].map(Vec3::from);
        let mut positions = quad(0.0, 1.0).to_vec();
        positions.extend(quad(0.5, 0.4));
        let triangles = vec![[0, 1, 2], [0, 2, 3], [4, 6, 5], [4, 7, 6]];
        let bounds = Bounds {
            lo: Vec3::new(-1.0, 0.0, -1.0),
            hi: Vec3::new(1.0, 0.5, 1.0),
        };
        let size = 200;
        let p = directional(Vec3::NEG_Y, bounds, size);
        for simd in [SimdLevel::Best, SimdLevel::Portable] {
            let mut scratch = MapScratch::default();
            let map = DepthMap::draw(&positions, &triangles, &p, size, simd, &mut scratch);
            let low = p.window(Vec3::new(0.8, 0.0, 0.8), size);
            let high = p.window(Vec3::new(0.0, 0.5, 0.0), size);
            assert!(high.z < low.z);
            let at = |w: Vec3| map.at(w.x as i32, w.y as i32);
            assert!((at(low) - low.z).abs() < 1e-6, "{} vs {}", at(low), low.z);
            assert!((at(high) - high.z).abs() < 1e-6);
            // Outside the large square: nothing drawn.
            assert_eq!(map.at(0, 0), 1.0);
            assert_eq!(map.at(-5, size as i32 + 5), 1.0);
        }
    }
}
