//! Binning: every screen triangle is appended, in submission order, to the list of each
//! [`TILE`]×[`TILE`] tile that its pixel bounding box overlaps.
//!
//! Triangles come in chunks (one per parallel setup task) and are named by ids
//! `chunk << LOCAL_BITS | position in chunk`, which increase in submission order.

use super::TILE;
use super::setup::Viewport;
use rayon::prelude::*;

/// Bits of a triangle id that give its position within its chunk.
pub const LOCAL_BITS: u32 = 14;

/// The id of the triangle at position `i` of chunk `chunk`.
#[inline(always)]
pub fn make_id(chunk: usize, i: usize) -> u32 {
    debug_assert!(i < 1 << LOCAL_BITS);
    ((chunk as u32) << LOCAL_BITS) | i as u32
}

/// `(chunk, position in chunk)` of a triangle id.
#[inline(always)]
pub fn split_id(id: u32) -> (usize, usize) {
    (
        (id >> LOCAL_BITS) as usize,
        (id & ((1 << LOCAL_BITS) - 1)) as usize,
    )
}

/// The tiles `[tx0, ty0, tx1, ty1]` (inclusive) that the pixel bounds `[x0, y0, x1, y1]` of a
/// screen triangle touch.
#[inline(always)]
pub fn tile_range(bbox: [i32; 4]) -> [u16; 4] {
    bbox.map(|c| (c as usize / TILE) as u16)
}

/// The image cut into tiles, each with the indices of the triangles that may cover it.
#[derive(Clone, Debug, Default)]
pub struct Bins {
    /// Tiles per row.
    pub tiles_x: usize,
    /// Tile rows.
    pub tiles_y: usize,
    /// Triangle indices per tile, row-major, each list in submission order.
    pub lists: Vec<Vec<u32>>,
}

impl Bins {
    /// The pixel rectangle `[x0, y0, x1, y1)` of tile `index`, clipped to the viewport.
    pub fn tile_rect(&self, index: usize, vp: Viewport) -> [usize; 4] {
        let (tx, ty) = (index % self.tiles_x, index / self.tiles_x);
        let x0 = tx * TILE;
        let y0 = ty * TILE;
        [
            x0,
            y0,
            (x0 + TILE).min(vp.width as usize),
            (y0 + TILE).min(vp.height as usize),
        ]
    }
}

/// Bins the triangles of every chunk by their tile ranges `[tx0, ty0, tx1, ty1]` (inclusive),
/// in submission order, reusing the lists' memory. Tile rows are
/// split among the threads, each filling its own rows' lists, so the lists are the same for any
/// thread count.
pub fn bin_ranges(ranges: &[Vec<[u16; 4]>], vp: Viewport, bins: &mut Bins) {
    bins.tiles_x = (vp.width as usize).div_ceil(TILE);
    bins.tiles_y = (vp.height as usize).div_ceil(TILE);
    let (tiles_x, tiles_y) = (bins.tiles_x, bins.tiles_y);
    bins.lists.resize_with(tiles_x * tiles_y, Vec::new);
    bins.lists.truncate(tiles_x * tiles_y);
    let groups = rayon::current_num_threads().clamp(1, tiles_y);
    let rows_per_group = tiles_y.div_ceil(groups);
    bins.lists
        .par_chunks_mut(tiles_x * rows_per_group)
        .enumerate()
        .for_each(|(g, lists)| {
            for list in lists.iter_mut() {
                list.clear();
            }
            let (r0, r1) = (g * rows_per_group, ((g + 1) * rows_per_group).min(tiles_y));
            for (c, chunk) in ranges.iter().enumerate() {
                for (i, r) in chunk.iter().enumerate() {
                    let [x0, y0, x1, y1] = r.map(usize::from);
                    if y1 < r0 || y0 >= r1 {
                        continue;
                    }
                    let id = make_id(c, i);
                    for ty in y0.max(r0)..=y1.min(r1 - 1) {
                        for tx in x0..=x1 {
                            lists[(ty - r0) * tiles_x + tx].push(id);
                        }
                    }
                }
            }
        });
}
