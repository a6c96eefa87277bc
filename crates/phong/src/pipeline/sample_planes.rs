//! A tile's sample planes (depth and the list position shown, per sample and pixel) and the
//! depth test's tie rule: of two fragments at exactly the same depth the one of lower
//! submission rank is kept. The planes store no ranks (every depth test would read and write
//! one that only ties need): the tile keeps one rank per position of its triangle list, and
//! the rasteriser ([`super::raster`]) hands the rare ties to [`win_ties`].

use super::{NO_TRIANGLE, TILE};

/// Pixels in one tile's scratch buffers (row-major, [`TILE`] per row).
pub const TILE_PIXELS: usize = TILE * TILE;

/// One sample's buffers of a tile, pixel (x, y) of the tile at `(y − y0)·TILE + x − x0`.
#[derive(Clone, Debug)]
pub struct SamplePlane {
    /// Window depth of the nearest fragment so far (1.0: the far value).
    pub depth: Box<[f32; TILE_PIXELS]>,
    /// What each pixel shows: the position in the tile's list of the triangle drawn there, or
    /// [`NO_TRIANGLE`] (the per-pixel shading renumbers the positions into its plane slots).
    pub shown: Box<[u32; TILE_PIXELS]>,
}

impl Default for SamplePlane {
    fn default() -> Self {
        SamplePlane {
            depth: Box::new([1.0; TILE_PIXELS]),
            shown: Box::new([NO_TRIANGLE; TILE_PIXELS]),
        }
    }
}

impl SamplePlane {
    /// Nothing drawn yet.
    #[inline(always)]
    fn clear(&mut self) {
        self.depth.fill(1.0);
        self.shown.fill(NO_TRIANGLE);
    }

    /// Keeps the fragment of list position `slot` and `rank` at depth `z` in pixel `i` when it
    /// is nearer than what is there, or as near and of lower rank than the shown position's in
    /// `list_ranks` (nothing shown ranks last); returns whether it did.
    #[inline(always)]
    pub(super) fn test_and_set(
        &mut self,
        i: usize,
        z: f32,
        slot: u32,
        rank: i32,
        list_ranks: &[i32],
    ) -> bool {
        let ties = z == self.depth[i] && ranks_before(rank, self.shown[i], list_ranks);
        let keep = z < self.depth[i] || ties;
        if keep {
            self.depth[i] = z;
            self.shown[i] = slot;
        }
        keep
    }
}

/// Whether a fragment of submission rank `rank` wins a tie in depth against the list position
/// `shown` (ranked in `list_ranks`): nothing shown ranks last.
#[inline(always)]
fn ranks_before(rank: i32, shown: u32, list_ranks: &[i32]) -> bool {
    shown == NO_TRIANGLE || rank < list_ranks[shown as usize]
}

/// Gives each lane of `shown` in `ties` (bit j: lane j holds a fragment at exactly the new
/// fragment's depth) to list position `slot` of rank `rank` where that ranks first; returns
/// how many. (The depth stays: it compares equal to the fragment's.)
#[inline(always)]
pub(super) fn win_ties(
    ties: u32,
    shown: &mut [u32],
    slot: u32,
    rank: i32,
    list_ranks: &[i32],
) -> u64 {
    let (mut bits, mut won) = (ties, 0);
    while bits != 0 {
        let j = bits.trailing_zeros() as usize;
        bits &= bits - 1;
        if ranks_before(rank, shown[j], list_ranks) {
            shown[j] = slot;
            won += 1;
        }
    }
    won
}

/// One tile's scratch buffers: one [`SamplePlane`] per sample of the pattern, and the
/// submission rank of each position of the tile's list.
#[derive(Clone, Debug, Default)]
pub struct TileBuffers {
    /// The planes, sample by sample (at least as many as the last [`TileBuffers::clear`]
    /// asked for).
    pub planes: Vec<SamplePlane>,
    /// The rank of each list position [`super::raster::raster_tile`] has reached (what breaks exact depth
    /// ties: a plane stores positions only).
    pub(super) list_ranks: Vec<i32>,
}

impl TileBuffers {
    /// Nothing drawn yet, in `samples` planes.
    #[inline(always)]
    pub fn clear(&mut self, samples: usize) {
        if self.planes.len() < samples {
            self.planes.resize_with(samples, SamplePlane::default);
        }
        for plane in &mut self.planes[..samples] {
            plane.clear();
        }
    }
}
