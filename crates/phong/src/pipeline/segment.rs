//! The frame cut into pieces of parallel work: per tile row, each tile with triangles is a
//! [`Segment`] of its own, and each run of empty tiles is one segment that only gets the
//! background. A segment holds its own rows of every output buffer, split from the frame's, so
//! segments are written in parallel without sharing anything.

use super::TILE;
use super::bin::Bins;
use super::setup::Viewport;
use crate::target::{Aov, Frame};
use glam::Vec3;

/// What the background is in each output: the final image's packed word (in the frame's
/// encoding) and the linear colour of the per-term images.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Background {
    /// The packed 8-bit word of the final image.
    pub word: u32,
    /// The linear colour written into the per-term colour images.
    pub linear: Vec3,
}

impl Background {
    /// What per-term image `aov` shows where nothing is drawn: the background colour, and no
    /// shadow (1) in the `shadow` image (SPEC §7).
    #[inline(always)]
    pub fn value(&self, aov: Aov) -> Vec3 {
        if aov == Aov::Shadow {
            Vec3::ONE
        } else {
            self.linear
        }
    }
}

/// A rectangle of the frame drawn as one piece of parallel work.
pub(crate) struct Segment<'a> {
    /// `[x0, y0, x1, y1)` in the image.
    pub rect: [usize; 4],
    /// The tile, when the segment is one tile with triangles.
    pub tile: Option<usize>,
    /// Each row's final-image words.
    pub rgb: Vec<&'a mut [u32]>,
    /// Each row's depth (empty unless depth was requested).
    pub depth: Vec<&'a mut [f32]>,
    /// The requested linear colour images and each one's rows.
    pub layers: Vec<(Aov, Vec<&'a mut [Vec3]>)>,
}

/// Splits `frame` into [`Segment`]s: per tile row, runs of empty tiles and single tiles with
/// triangles, left to right.
pub(crate) fn segments<'a>(bins: &Bins, vp: Viewport, frame: &'a mut Frame) -> Vec<Segment<'a>> {
    let mut segs: Vec<Segment> = Vec::new();
    // The index of each tile row's first segment, and one past the last row's.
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
    for (y, row) in frame.rgba.chunks_mut(width).enumerate() {
        let band = &mut segs[first[y / TILE]..first[y / TILE + 1]];
        cut_row(row, band, |s, p| s.rgb.push(p));
    }
    for (y, row) in frame.depth.chunks_mut(width).enumerate() {
        let band = &mut segs[first[y / TILE]..first[y / TILE + 1]];
        cut_row(row, band, |s, p| s.depth.push(p));
    }
    for (k, (_, layer)) in frame.layers.iter_mut().enumerate() {
        for (y, row) in layer.chunks_mut(width).enumerate() {
            let band = &mut segs[first[y / TILE]..first[y / TILE + 1]];
            cut_row(row, band, |s, p| s.layers[k].1.push(p));
        }
    }
    segs
}

/// Cuts one image row at the column boundaries of `band` (the segments of its tile row, left to
/// right) and gives each segment its piece.
fn cut_row<'b, T>(
    row: &'b mut [T],
    band: &mut [Segment<'b>],
    mut put: impl FnMut(&mut Segment<'b>, &'b mut [T]),
) {
    let mut rest = row;
    for seg in band {
        let (piece, tail) = rest.split_at_mut(seg.rect[2] - seg.rect[0]);
        put(seg, piece);
        rest = tail;
    }
}

impl Segment<'_> {
    /// The background everywhere in the segment (depth: the far value).
    #[inline(always)]
    pub fn fill_background(&mut self, background: Background) {
        for row in 0..self.rgb.len() {
            self.fill_row(background, row);
        }
    }

    /// The background in row `row` of the segment.
    #[inline(always)]
    pub fn fill_row(&mut self, background: Background, row: usize) {
        self.rgb[row].fill(background.word);
        if let Some(depth) = self.depth.get_mut(row) {
            depth.fill(1.0);
        }
        for (aov, layer) in &mut self.layers {
            layer[row].fill(background.value(*aov));
        }
    }

    /// The final-image word of segment-local pixel `i` (`row·TILE + column`).
    #[inline(always)]
    pub fn rgb_at(&mut self, i: usize) -> &mut u32 {
        &mut self.rgb[i / TILE][i % TILE]
    }

    /// The background at segment-local pixel `i` (of a tile row that is partly covered).
    #[inline(always)]
    pub fn background_pixel(&mut self, background: Background, i: usize) {
        *self.rgb_at(i) = background.word;
        for (aov, layer) in &mut self.layers {
            layer[i / TILE][i % TILE] = background.value(*aov);
        }
    }
}
