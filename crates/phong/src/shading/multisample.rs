//! Shading a tile drawn with several samples per pixel (SPEC §8).
//!
//! A pixel whose samples all show the same triangle (most pixels) is shaded once, at its
//! centre, exactly as without multisampling: the triangle covers every sample, hence their
//! convex hull, hence the centre (`pipeline::samples` tests that each pattern's hull holds the
//! centre strictly inside). Every other pixel is split into fragments, one per triangle (or the
//! background) its samples show, in the order of each one's first sample. A triangle's fragment
//! is shaded once, at the pixel centre where the triangle covers it and at the centroid of its
//! covered samples elsewhere, and its value stands for each of its samples. The pixel then
//! takes the mean of its samples' linear values: `Σ (samples of f) · value(f) / N` over its
//! fragments f in their order, before clamping and encoding.

use super::sample::{PixelValue, Sample, store_value};
use crate::color::Encoding;
use crate::pipeline::NO_TRIANGLE;
use crate::pipeline::TILE;
use crate::pipeline::sample_planes::{SamplePlane, TileBuffers};
use crate::pipeline::samples::Pattern;
use crate::pipeline::segment::Segment;

/// One triangle's (or the background's) share of a multisampled pixel.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Fragment {
    /// The pixel, segment-local (`row·TILE + column`).
    pub pixel: u32,
    /// The triangle's position in the tile's list, or [`NO_TRIANGLE`] for the background.
    pub entry: u32,
    /// Bit s: sample s shows it.
    pub mask: u32,
}

/// A tile's multisample working memory.
#[derive(Default)]
pub(crate) struct MultisampleScratch {
    /// The fragments of the tile's split pixels, pixel by pixel.
    pub fragments: Vec<Fragment>,
    /// Each fragment's shaded values (meaningless for the background's).
    pub results: Vec<Sample>,
}

impl MultisampleScratch {
    /// Splits the pixels of the `w × h` tile in `raster` (planes of the pattern `P`): a pixel
    /// whose samples all show one triangle, or none, stays in plane 0 as in a single-sampled
    /// tile; every other one becomes [`Fragment`]s and shows nothing in plane 0. With
    /// `min_depth`, plane 0's depth becomes each pixel's smallest sample depth. Returns the
    /// samples that show a triangle.
    #[inline(always)]
    pub fn split<P: Pattern>(
        &mut self,
        raster: &mut TileBuffers,
        [w, h]: [usize; 2],
        min_depth: bool,
    ) -> u64 {
        self.fragments.clear();
        let (first, rest) = raster.planes[..P::N].split_at_mut(1);
        let plane0 = &mut first[0];
        let mut covered = 0;
        for y in 0..h {
            let row = y * TILE;
            if min_depth {
                for i in row..row + w {
                    let mut z = plane0.depth[i];
                    for p in rest.iter() {
                        z = if p.depth[i] < z { p.depth[i] } else { z };
                    }
                    plane0.depth[i] = z;
                }
            }
            for x in (0..w).step_by(32) {
                // Bit j: pixel x + j's samples do not all show what its sample 0 shows.
                let mut split = 0u32;
                for j in 0..(w - x).min(32) {
                    let i = row + x + j;
                    let shown0 = plane0.shown[i];
                    let mut same = true;
                    for p in rest.iter() {
                        same &= p.shown[i] == shown0;
                    }
                    split |= u32::from(!same) << j;
                    covered += u64::from(same & (shown0 != NO_TRIANGLE)) * P::N as u64;
                }
                while split != 0 {
                    let i = row + x + split.trailing_zeros() as usize;
                    split &= split - 1;
                    covered += self.split_pixel::<P>(plane0.shown[i], rest, i);
                    plane0.shown[i] = NO_TRIANGLE;
                }
            }
        }
        self.results.clear();
        self.results.resize(self.fragments.len(), Sample::default());
        covered
    }

    /// The fragments of pixel `i`, whose sample 0 shows `shown0` and the others what `rest`
    /// holds; returns how many of its samples show a triangle.
    #[inline(always)]
    fn split_pixel<P: Pattern>(&mut self, shown0: u32, rest: &[SamplePlane], i: usize) -> u64 {
        let start = self.fragments.len();
        let mut covered = 0;
        for s in 0..P::N {
            let entry = if s == 0 { shown0 } else { rest[s - 1].shown[i] };
            covered += u64::from(entry != NO_TRIANGLE);
            let seen = self.fragments[start..]
                .iter_mut()
                .find(|f| f.entry == entry);
            match seen {
                Some(f) => f.mask |= 1 << s,
                None => self.fragments.push(Fragment {
                    pixel: i as u32,
                    entry,
                    mask: 1 << s,
                }),
            }
        }
        covered
    }

    /// Writes every split pixel into `seg`: the mean of its samples (`background` for those
    /// that show nothing), and, when the segment has depth, the pixel's smallest sample depth
    /// from `plane0_depth` (see [`MultisampleScratch::split`]).
    #[inline(always)]
    pub fn resolve<P: Pattern>(
        &self,
        seg: &mut Segment,
        background: &PixelValue,
        plane0_depth: &[f32],
        encoding: Encoding,
    ) {
        let inv_n = 1.0 / P::N as f32;
        // Without per-term images only the final image's values are needed.
        let final_only = seg.layers.is_empty();
        let mut at = 0;
        while at < self.fragments.len() {
            let pixel = self.fragments[at].pixel;
            let mut sum = PixelValue::default();
            while at < self.fragments.len() && self.fragments[at].pixel == pixel {
                let f = &self.fragments[at];
                let count = f.mask.count_ones() as f32;
                if final_only {
                    let total = if f.entry == NO_TRIANGLE {
                        background.total
                    } else {
                        self.results[at].terms.total()
                    };
                    sum.total += count * total;
                } else if f.entry == NO_TRIANGLE {
                    sum.add_weighted(count, background);
                } else {
                    sum.add_weighted(count, &PixelValue::of(&self.results[at]));
                }
                at += 1;
            }
            let i = pixel as usize;
            if final_only {
                sum.total *= inv_n;
                store_value(seg, i, &sum, encoding);
            } else {
                store_value(seg, i, &sum.scaled(inv_n), encoding);
            }
            if let Some(row) = seg.depth.get_mut(i / TILE) {
                row[i % TILE] = plane0_depth[i];
            }
        }
    }
}
