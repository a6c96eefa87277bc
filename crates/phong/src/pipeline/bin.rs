//! Binning: every screen triangle is appended, in submission order, to the list of each
//! [`TILE`]×[`TILE`] tile that its pixel bounding box overlaps. Rasterising a tile's list in
//! order reproduces exactly what a serial rasteriser would do in that tile.

use super::TILE;
use super::setup::{ScreenTri, Viewport};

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

/// Bins `tris` into the tiles of `vp` (each list holds positions in `tris`).
pub fn bin_triangles(tris: &[ScreenTri], vp: Viewport) -> Bins {
    let mut bins = Bins::default();
    bin_into((0..).zip(tris), vp, &mut bins);
    bins
}

/// Bins triangles given as (id, triangle), in submission order, into `bins`, reusing its
/// lists' memory (a renderer drawing many frames then allocates nothing here).
pub fn bin_into<'a>(
    tris: impl IntoIterator<Item = (u32, &'a ScreenTri)>,
    vp: Viewport,
    bins: &mut Bins,
) {
    bins.tiles_x = (vp.width as usize).div_ceil(TILE);
    bins.tiles_y = (vp.height as usize).div_ceil(TILE);
    let tiles_x = bins.tiles_x;
    bins.lists.resize_with(tiles_x * bins.tiles_y, Vec::new);
    bins.lists.truncate(tiles_x * bins.tiles_y);
    for list in &mut bins.lists {
        list.clear();
    }
    for (id, t) in tris {
        let [x0, y0, x1, y1] = t.bbox.map(|c| c as usize / TILE);
        for ty in y0..=y1 {
            for tx in x0..=x1 {
                bins.lists[ty * tiles_x + tx].push(id);
            }
        }
    }
}
