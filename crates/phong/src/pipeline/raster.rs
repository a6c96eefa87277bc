//! Per-tile rasterisation into a visibility buffer, one plane per sample.
//!
//! For every triangle of a tile's list, in order, every sample (the pixel centre, or the
//! multisample positions of SPEC §8) of every pixel inside the triangle's bounding box (clipped
//! to the tile) is tested with the three edge functions, stepped incrementally in exact
//! integers (Pineda 1988). A sample is covered when every `E_i > 0`, or `E_i = 0` on an edge
//! that owns it (top-left rule). Depth is window z interpolated linearly in screen space; a
//! fragment is kept when its depth is strictly less than the stored one (`GL_LESS`), or equal
//! with a lower submission rank than the stored triangle's, and then the sample records the
//! triangle's position in the list (whose rank the tile keeps once per position, not per
//! sample).

use super::sample_planes::{SamplePlane, TileBuffers, win_ties};
use super::samples::{MAX_SAMPLES, Pattern, Single};
use super::setup::ScreenTri;
use super::{SUBPIXEL_ONE, TILE};
use crate::simd::{ChunkBuffers, ChunkRow, Isa, SampleStep};
use glam::IVec2;

pub use super::NO_TRIANGLE;

/// Lanes of the rasteriser's inner loop: pixels of one row tested together.
const CHUNK: usize = 8;

/// Screen triangles by id: a slice (ids are positions) or the renderer's chunked store.
pub trait Triangles: Sync {
    /// The triangle with id `id`.
    fn tri(&self, id: u32) -> &ScreenTri;
}

impl Triangles for [ScreenTri] {
    #[inline(always)]
    fn tri(&self, id: u32) -> &ScreenTri {
        &self[id as usize]
    }
}

/// Rasterises the triangles `list` (indices into `tris`) into one tile `rect = [x0, y0, x1, y1)`
/// of at most [`TILE`]×[`TILE`] pixels, at every sample of the pattern `P` (buffers cleared by
/// the caller for `P::N` samples). A sample records the triangle's position in `list` when the
/// fragment is nearer than the stored one, or exactly as near and of lower rank: the result
/// does not depend on the order of `list`. Returns the sample fragments kept (overdraw
/// included, counted in list order).
///
/// Per triangle (but a small one within the tile, whose edges are all taken as crossing), the
/// exact edge functions at the corners of its bounding box within the tile
/// (widened by the samples' offsets) decide each edge at once: outside everywhere (skip the
/// triangle), inside everywhere (no test needed), or crossing. Crossing edges vary by less
/// than 2³¹ over the tile unless an edge is hundreds of pixels tall, so their exact values fit
/// `i32` lanes: each row is walked in aligned chunks of 8 pixels tested together, each sample
/// adding its own constant offset to the centre's edge values. The rare remaining case takes
/// the same exact `i64` arithmetic pixel by pixel ([`for_each_fragment`]).
///
/// A sample's depth is the centre's plus the depth plane's step to the sample,
/// [`sample_depth_step`] (so at one sample, the centre's exactly).
#[inline(always)]
pub fn raster_tile<P: Pattern, I: Isa, T: Triangles + ?Sized>(
    isa: I,
    rect: [usize; 4],
    tris: &T,
    list: &[u32],
    buffers: &mut TileBuffers,
) -> u64 {
    raster_list::<false, P, I, T>(isa, rect, tris, list, buffers)
}

/// [`raster_tile`] into the depth of `buffers`' first plane alone, at the pixel centres (a
/// shadow map's texels): its `shown` plane and the tile's ranks are neither read nor written.
/// The depths are those of [`raster_tile`]: a fragment is kept when it is nearer, and of two
/// at exactly one depth either leaves the same value.
#[inline(always)]
pub fn raster_tile_depth<I: Isa, T: Triangles + ?Sized>(
    isa: I,
    rect: [usize; 4],
    tris: &T,
    list: &[u32],
    buffers: &mut TileBuffers,
) {
    raster_list::<true, Single, I, T>(isa, rect, tris, list, buffers);
}

/// [`raster_tile`], or with `DEPTH_ONLY` [`raster_tile_depth`] (returning 0).
#[inline(always)]
fn raster_list<const DEPTH_ONLY: bool, P: Pattern, I: Isa, T: Triangles + ?Sized>(
    isa: I,
    rect: [usize; 4],
    tris: &T,
    list: &[u32],
    buffers: &mut TileBuffers,
) -> u64 {
    let mut fragments = 0u64;
    let (rx, ry) = (rect[0] as i32, rect[1] as i32);
    buffers.list_ranks.clear();
    for (slot, &index) in list.iter().enumerate() {
        let t = tris.tri(index);
        // A plane holds only positions already reached, so their ranks are in place when a
        // tie reads them.
        if !DEPTH_ONLY {
            buffers.list_ranks.push(t.rank as i32);
        }
        let [x0, y0, x1, y1] = [
            t.bbox[0].max(rx),
            t.bbox[1].max(ry),
            t.bbox[2].min(rect[2] as i32 - 1),
            t.bbox[3].min(rect[3] as i32 - 1),
        ];
        if x0 > x1 || y0 > y1 {
            continue;
        }
        let clipped = [x0, y0, x1, y1];
        // A small triangle within the tile: every edge value over the lane region fits `i32`
        // (see `ScreenTri::is_small`), and each edge is taken as crossing, tested in every
        // lane, without first bounding it over the region (what a dense mesh's many small
        // triangles would mostly spend their time on). A small one whose bounds cross the
        // tile's border may not touch this tile at all: its bounds are taken, and reject it
        // without walking its rows.
        fragments += if clipped == t.bbox && t.is_small() {
            raster_triangle::<true, DEPTH_ONLY, P, I>(isa, rect, t, slot as u32, clipped, buffers)
        } else {
            raster_triangle::<false, DEPTH_ONLY, P, I>(isa, rect, t, slot as u32, clipped, buffers)
        };
    }
    fragments
}

/// Rasterises screen triangle `t` (list position `slot`) into the tile `rect`, over its pixels
/// `[x0, y0, x1, y1]` within the tile (see [`raster_tile`]); `SMALL` when it is small and its
/// bounds lie within the tile, so that its edges are taken as crossing without bounding them.
/// (One copy per `SMALL`: the general path's code is then the same whether or not the small
/// path exists beside it.) `DEPTH_ONLY`: see [`raster_list`].
#[inline(always)]
fn raster_triangle<const SMALL: bool, const DEPTH_ONLY: bool, P: Pattern, I: Isa>(
    isa: I,
    rect: [usize; 4],
    t: &ScreenTri,
    slot: u32,
    [x0, y0, x1, y1]: [i32; 4],
    buffers: &mut TileBuffers,
) -> u64 {
    let TileBuffers { planes, list_ranks } = buffers;
    let (rx, ry) = (rect[0] as i32, rect[1] as i32);
    let step_x = t.edge_steps([SUBPIXEL_ONE, 0]);
    let step_y = t.edge_steps([0, SUBPIXEL_ONE]);
    // Each sample's edge values are the centre's plus a constant per edge.
    // (Computed for the samples only: at one sample, nothing. `step_lo` serves only `range`,
    // which the small copy never calls, so there it is compiled away.)
    let mut sample_step = [[0i64; 3]; MAX_SAMPLES];
    let (mut step_lo, mut step_hi) = ([0i64; 3], [0i64; 3]);
    if P::N > 1 {
        for (s, step) in sample_step[..P::N].iter_mut().enumerate() {
            *step = t.edge_steps(P::OFFSETS[s].map(i64::from));
            for k in 0..3 {
                step_lo[k] = step_lo[k].min(step[k]);
                step_hi[k] = step_hi[k].max(step[k]);
            }
        }
    }
    // Lanes span whole aligned chunks: [cx0, cx1] ⊇ [x0, x1].
    let cx0 = rx + ((x0 - rx) & !(CHUNK as i32 - 1));
    let cx1 = cx0 + ((x1 - cx0) | (CHUNK as i32 - 1));
    let start = t.biased_edges_at(ScreenTri::pixel_centre(cx0, y0));
    // Biased edge value at (x, y) of the lane region, exactly.
    let at = |k: usize, x: i32, y: i32| {
        start[k] + (x - cx0) as i64 * step_x[k] + (y - y0) as i64 * step_y[k]
    };
    // The range of edge k over the pixels' samples of columns xa..=xb.
    let range = |k: usize, xa: i32, xb: i32| {
        let v = [at(k, xa, y0), at(k, xb, y0), at(k, xa, y1), at(k, xb, y1)];
        let (lo, hi) = (v.into_iter().min().unwrap(), v.into_iter().max().unwrap());
        (lo + step_lo[k], hi + step_hi[k])
    };
    let mut rejected = false;
    let mut fits = true;
    let mut crossing = [false; 3];
    let mut lane0 = [0i32; 3];
    let mut sx = [0i32; 3];
    let mut sy = [0i32; 3];
    for k in 0..3 {
        // (A small triangle's edges as crossing, and fitting.)
        let (lo, hi) = if SMALL { (-1, 0) } else { range(k, x0, x1) };
        if hi < 0 {
            rejected = true;
        } else if lo < 0 {
            // Crossing: lanes carry the exact values, if every one fits in i32.
            let (lo, hi) = if SMALL { (0, 0) } else { range(k, cx0, cx1) };
            fits &= lo >= i32::MIN as i64 && hi <= i32::MAX as i64;
            crossing[k] = true;
            lane0[k] = start[k].clamp(i32::MIN as i64, i32::MAX as i64) as i32;
            sx[k] = step_x[k].clamp(i32::MIN as i64, i32::MAX as i64) as i32;
            sy[k] = step_y[k].clamp(i32::MIN as i64, i32::MAX as i64) as i32;
        }
        // Inside everywhere: the lanes keep 0 (covered) with no steps and no sample steps.
    }
    if rejected {
        return 0;
    }
    let rank = t.rank as i32;
    let mut dz = [0.0f32; MAX_SAMPLES];
    if P::N > 1 {
        for (s, dz) in dz[..P::N].iter_mut().enumerate() {
            *dz = sample_depth_step::<P>(t, s);
        }
    }
    if !fits {
        let mut fragments = 0u64;
        let tile = [rx as usize, ry as usize, rect[2], rect[3]];
        for (s, plane) in planes[..P::N].iter_mut().enumerate() {
            let offset = IVec2::from_array(P::OFFSETS[s]);
            for_each_fragment(t, offset, tile, |x, y, z| {
                let i = (y - ry) as usize * TILE + (x - rx) as usize;
                let z = if P::N > 1 { z + dz[s] } else { z };
                if DEPTH_ONLY {
                    plane.depth[i] = if z < plane.depth[i] {
                        z
                    } else {
                        plane.depth[i]
                    };
                } else {
                    fragments += plane.test_and_set(i, z, slot, rank, list_ranks) as u64;
                }
            });
        }
        return fragments;
    }
    // Clamped like the lanes: only crossing edges carry steps, and their sample steps fit
    // (they are within the range just checked).
    let mut samples = SampleSteps {
        steps: [SampleStep::default(); MAX_SAMPLES],
        edges_max: [0; 3],
    };
    if P::N > 1 {
        for (s, step) in samples.steps[..P::N].iter_mut().enumerate() {
            step.depth = dz[s];
            for k in (0..3).filter(|&k| crossing[k]) {
                step.edges[k] = sample_step[s][k] as i32;
            }
        }
        for k in (0..3).filter(|&k| crossing[k]) {
            samples.edges_max[k] = step_hi[k] as i32;
        }
    }
    let walk = ChunkWalk {
        origin: [rx, ry],
        x: [x0, x1, cx0],
        y: [y0, y1],
        lane0,
        sx,
        sy,
        z_plane: t.z_plane,
        z_origin: [t.bbox[0], t.bbox[1]],
        slot,
        rank,
    };
    // Skipping chunks outside the triangle is worth its test only where rows are several
    // chunks long, not for small triangles.
    if x1 - cx0 >= 2 * CHUNK as i32 {
        raster_chunks::<true, DEPTH_ONLY, P, I>(isa, planes, list_ranks, walk, &samples)
    } else {
        raster_chunks::<false, DEPTH_ONLY, P, I>(isa, planes, list_ranks, walk, &samples)
    }
}

/// The change of `t`'s window depth from the centre of a pixel to its sample `s` of pattern
/// `P`: the depth plane's steps times the sample's offset in pixels (0 at one sample).
#[inline(always)]
pub fn sample_depth_step<P: Pattern>(t: &ScreenTri, s: usize) -> f32 {
    t.depth_step(P::OFFSETS[s].map(|c| c as f32 / SUBPIXEL_ONE as f32))
}

/// How a multisampled triangle's samples differ from its pixel centres (unused at one
/// sample).
struct SampleSteps {
    /// Each sample's constants added to the centre's edge values (0 for edges inside
    /// everywhere) and depth.
    steps: [SampleStep; MAX_SAMPLES],
    /// The largest edge constant per edge.
    edges_max: [i32; 3],
}

/// One triangle's walk over a tile in 8-pixel chunks, with `i32` edge values.
struct ChunkWalk {
    /// The tile's first pixel.
    origin: [i32; 2],
    /// `[x0, x1, cx0]`: the covered columns and the first chunk's first column.
    x: [i32; 3],
    /// `[y0, y1]`: the rows.
    y: [i32; 2],
    /// Biased edge values at the centre of (cx0, y0); 0 with zero steps for edges inside
    /// everywhere.
    lane0: [i32; 3],
    sx: [i32; 3],
    sy: [i32; 3],
    z_plane: [f32; 3],
    z_origin: [i32; 2],
    slot: u32,
    rank: i32,
}

#[inline(always)]
fn raster_chunks<const SKIP: bool, const DEPTH_ONLY: bool, P: Pattern, I: Isa>(
    isa: I,
    planes: &mut [SamplePlane],
    list_ranks: &[i32],
    w: ChunkWalk,
    samples: &SampleSteps,
) -> u64 {
    let [x0, x1, cx0] = w.x;
    let [zc, zx, zy] = w.z_plane;
    let mut lanes = [[0i32; CHUNK]; 3];
    for (k, lane) in lanes.iter_mut().enumerate() {
        for (j, v) in lane.iter_mut().enumerate() {
            *v = w.lane0[k] + j as i32 * w.sx[k];
        }
    }
    let chunk_step = w.sx.map(|s| s.wrapping_mul(CHUNK as i32));
    // Each edge's largest lane offset (at one end of the chunk: the values are linear), and
    // its largest sample step.
    let lane_max = [0, 1, 2].map(|k| {
        let end = lanes[k][0].max(lanes[k][CHUNK - 1]);
        if P::N > 1 {
            end.wrapping_add(samples.edges_max[k])
        } else {
            end
        }
    });

    let mut fragments = 0u64;
    let mut row = [0i32; 3];
    for y in w.y[0]..=w.y[1] {
        let z_row = zc + zy * (y - w.z_origin[1]) as f32;
        let mut e = row;
        let mut cx = cx0;
        let line = (y - w.origin[1]) as usize * TILE;
        let mut entered = false;
        while cx <= x1 {
            // A chunk outside one edge in every lane and sample is skipped with three
            // additions. A row's covered pixels are one interval, so the first such chunk
            // after one that was not ends the row: the edge that rejects it rejects every
            // chunk on one side of it, and the earlier chunk showed that this is the far side.
            let rejected = SKIP
                && (e[0].wrapping_add(lane_max[0])
                    | e[1].wrapping_add(lane_max[1])
                    | e[2].wrapping_add(lane_max[2]))
                    < 0;
            if rejected {
                if entered {
                    break;
                }
                cx += CHUNK as i32;
                for (e, s) in e.iter_mut().zip(chunk_step) {
                    *e = e.wrapping_add(s);
                }
                continue;
            }
            entered = true;
            let base = line + (cx - w.origin[0]) as usize;
            let chunk = isa.chunk(&ChunkRow {
                lanes: &lanes,
                e,
                lo: x0 - cx,
                hi: x1 - cx,
                z_row,
                zx,
                dx: cx - w.z_origin[0],
            });
            // Each sample's ties, decided after the samples' tests (a branch inside their loop
            // costs more than this, though it is almost never taken).
            let mut ties = [0u32; MAX_SAMPLES];
            for (s, plane) in planes[..P::N].iter_mut().enumerate() {
                let step = if P::N > 1 {
                    Some(&samples.steps[s])
                } else {
                    None
                };
                if DEPTH_ONLY {
                    let depth = (&mut plane.depth[base..base + CHUNK]).try_into().unwrap();
                    isa.keep_nearer_depth(&chunk, step, depth);
                    continue;
                }
                let buffers = ChunkBuffers {
                    depth: (&mut plane.depth[base..base + CHUNK]).try_into().unwrap(),
                    shown: (&mut plane.shown[base..base + CHUNK]).try_into().unwrap(),
                };
                let kept = isa.keep_nearer(&chunk, step, w.slot, buffers);
                fragments += u64::from(kept.nearer);
                ties[s] = kept.ties;
            }
            if ties[..P::N].iter().fold(0, |any, &t| any | t) != 0 {
                for (plane, &ties) in planes[..P::N].iter_mut().zip(&ties) {
                    let shown = &mut plane.shown[base..base + CHUNK];
                    fragments += win_ties(ties, shown, w.slot, w.rank, list_ranks);
                }
            }
            cx += CHUNK as i32;
            for (e, s) in e.iter_mut().zip(chunk_step) {
                *e = e.wrapping_add(s);
            }
        }
        for (r, s) in row.iter_mut().zip(w.sy) {
            *r = r.wrapping_add(s);
        }
    }
    fragments
}

/// Calls `emit(x, y, z)` for every pixel of `rect = [x0, y0, x1, y1)` whose point at `offset`
/// from its centre (in 1/256 pixel: a sample, or the centre itself) the triangle covers, row by
/// row, with the window depth `z` at the pixel centre.
///
/// Invariant of the inner loop: `e[k]` is the edge function of edge k at the current pixel
/// centre, plus `bias[k]` (−1 on edges that do not own their pixels), so "covered" is
/// `e[k] ≥ 0` for all k.
#[inline]
pub fn for_each_fragment(
    t: &ScreenTri,
    offset: IVec2,
    rect: [usize; 4],
    mut emit: impl FnMut(i32, i32, f32),
) {
    let [x0, y0, x1, y1] = [
        t.bbox[0].max(rect[0] as i32),
        t.bbox[1].max(rect[1] as i32),
        t.bbox[2].min(rect[2] as i32 - 1),
        t.bbox[3].min(rect[3] as i32 - 1),
    ];
    if x0 > x1 || y0 > y1 {
        return;
    }
    let step_x = t.edge_steps([SUBPIXEL_ONE, 0]);
    let step_y = t.edge_steps([0, SUBPIXEL_ONE]);
    let mut row = t.biased_edges_at(ScreenTri::pixel_centre(x0, y0) + offset);
    let [zc, zx, zy] = t.z_plane;
    for y in y0..=y1 {
        let mut e = row;
        let z_row = zc + zy * (y - t.bbox[1]) as f32;
        for x in x0..=x1 {
            if e[0] >= 0 && e[1] >= 0 && e[2] >= 0 {
                emit(x, y, z_row + zx * (x - t.bbox[0]) as f32);
            }
            for k in 0..3 {
                e[k] += step_x[k];
            }
        }
        for k in 0..3 {
            row[k] += step_y[k];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::clip::ClipVertex;
    use crate::pipeline::sample_planes::TILE_PIXELS;
    use crate::pipeline::samples::{Samples, Single, Standard4, Standard8, Standard16};
    use crate::pipeline::setup::{Viewport, setup_triangle};
    use glam::{Vec3, Vec4};

    /// The chunked tile rasteriser covers exactly the samples of the scalar walk, with the
    /// same depths, for triangles of every size, partly outside the tile and outside the image.
    fn tile_raster_matches_scalar_walk<P: Pattern>() {
        let samples = Samples::standard(P::N as u32).unwrap();
        let vp = Viewport {
            width: 100,
            height: 70,
        };
        let mut seed = 99u64;
        let mut r = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 40) as f32 / (1u64 << 24) as f32
        };
        let rects = [[0, 0, 64, 64], [64, 0, 100, 64], [64, 64, 100, 70]];
        let cases = 12000 / P::N;
        for case in 0..cases {
            let scale = [0.02, 0.2, 1.5, 30.0][case % 4];
            let c = [r() * 2.0 - 1.0, r() * 2.0 - 1.0];
            let verts = [0, 1, 2].map(|i| ClipVertex {
                pos_clip: Vec4::new(
                    c[0] + (r() - 0.5) * scale,
                    c[1] + (r() - 0.5) * scale,
                    r(),
                    1.0,
                ),
                bary: Vec3::AXES[i],
            });
            let Some(t) = setup_triangle(0, verts, vp, &samples) else {
                continue;
            };
            for rect in rects {
                let mut buffers = TileBuffers::default();
                buffers.clear(P::N);
                let n = raster_tile::<P, _, _>(
                    crate::simd::Portable,
                    rect,
                    &[t][..],
                    &[0],
                    &mut buffers,
                );
                let mut count = 0;
                for (s, plane) in buffers.planes[..P::N].iter().enumerate() {
                    let mut want = vec![NO_TRIANGLE; TILE_PIXELS];
                    for_each_fragment(&t, samples.offset(s), rect, |x, y, z| {
                        let i = (y as usize - rect[1]) * TILE + x as usize - rect[0];
                        want[i] = 0;
                        count += 1;
                        let z = if P::N > 1 {
                            z + sample_depth_step::<P>(&t, s)
                        } else {
                            z
                        };
                        assert_eq!(plane.depth[i], z, "case {case}, sample {s}: depth");
                    });
                    assert_eq!(
                        &plane.shown[..],
                        &want[..],
                        "case {case}, sample {s}, {rect:?}"
                    );
                }
                assert_eq!(n, count);
            }
        }
    }

    /// Triangles just within and just beyond `SMALL_EXTENT` pixels, inside one tile at every
    /// alignment to the 8-pixel chunks, thin and steep as well as fat: the tile rasteriser
    /// covers the samples of the scalar walk, whether it takes the small triangles' path or not.
    fn small_triangles_match_scalar_walk<P: Pattern>() {
        use crate::pipeline::setup::SMALL_EXTENT;
        let samples = Samples::standard(P::N as u32).unwrap();
        let vp = Viewport {
            width: 64,
            height: 64,
        };
        let clip = |x: f32, y: f32| Vec4::new(x / 32.0 - 1.0, 1.0 - y / 32.0, 0.5, 1.0);
        let mut taken = [0; 2];
        let e = SMALL_EXTENT as f32;
        for (case, &[w, h]) in [[e, e], [e + 0.9, 3.0], [2.0, e + 1.5], [e - 0.3, 0.4]]
            .iter()
            .enumerate()
        {
            for shift in 0..24 {
                let (x, y) = (3.0 + shift as f32 * 1.37, 5.0 + shift as f32 * 0.61);
                let corners = [[x, y], [x + w, y + h * 0.3], [x + w * 0.4, y + h]];
                let verts = [0, 1, 2].map(|i| ClipVertex {
                    pos_clip: clip(corners[i][0], corners[i][1]),
                    bary: Vec3::AXES[i],
                });
                let Some(t) = setup_triangle(0, verts, vp, &samples) else {
                    continue;
                };
                taken[t.is_small() as usize] += 1;
                let rect = [0, 0, 64, 64];
                let mut buffers = TileBuffers::default();
                buffers.clear(P::N);
                raster_tile::<P, _, _>(crate::simd::Portable, rect, &[t][..], &[0], &mut buffers);
                for (s, plane) in buffers.planes[..P::N].iter().enumerate() {
                    let mut want = vec![NO_TRIANGLE; TILE_PIXELS];
                    for_each_fragment(&t, samples.offset(s), rect, |x, y, _| {
                        want[y as usize * TILE + x as usize] = 0;
                    });
                    assert_eq!(&plane.shown[..], &want[..], "case {case}, shift {shift}");
                }
            }
        }
        assert!(taken[0] > 0 && taken[1] > 0, "both paths: {taken:?}");
    }

    /// Two overlapping triangles at exactly the same depth everywhere: where both cover a
    /// sample, the one of lower submission rank shows, whichever comes first in the list (the
    /// planes store list positions only; the ranks are the tile's). Small and large triangles,
    /// and ones so large that the exact `i64` walk draws them.
    fn exact_depth_ties_go_to_the_lower_rank<P: Pattern>() {
        let samples = Samples::standard(P::N as u32).unwrap();
        let vp = Viewport {
            width: 100,
            height: 70,
        };
        let mut next = crate::test_numbers::signed_unit_numbers(0x9e37_79b9_7f4a_7c15);
        let (mut both, mut paths) = (0, [0; 2]);
        for case in 0..300 {
            let scale = [0.05, 0.5, 1.5, 30.0][case % 4];
            let tri = |next: &mut dyn FnMut() -> f32| {
                [0, 1, 2].map(|i| ClipVertex {
                    pos_clip: Vec4::new(next() * scale, next() * scale, 0.25, 1.0),
                    bary: Vec3::AXES[i],
                })
            };
            let (Some(mut a), Some(mut b)) = (
                setup_triangle(0, tri(&mut next), vp, &samples),
                setup_triangle(1, tri(&mut next), vp, &samples),
            ) else {
                continue;
            };
            let b_first = case % 3 == 0;
            (a.rank, b.rank) = if b_first { (7, 3) } else { (3, 7) };
            let rect = [0, 0, 64, 64];
            let mut buffers = TileBuffers::default();
            buffers.clear(P::N);
            raster_tile::<P, _, _>(
                crate::simd::Portable,
                rect,
                &[a, b][..],
                &[0, 1],
                &mut buffers,
            );
            for (s, plane) in buffers.planes[..P::N].iter().enumerate() {
                let mut want = vec![NO_TRIANGLE; TILE_PIXELS];
                let mut covered = vec![0u8; TILE_PIXELS];
                for (slot, t) in [a, b].iter().enumerate() {
                    for_each_fragment(t, samples.offset(s), rect, |x, y, _| {
                        let i = y as usize * TILE + x as usize;
                        covered[i] += 1;
                        let first = if b_first { 1 } else { 0 };
                        if want[i] == NO_TRIANGLE || slot == first {
                            want[i] = slot as u32;
                        }
                    });
                }
                both += covered.iter().filter(|&&c| c == 2).count();
                assert_eq!(&plane.shown[..], &want[..], "case {case}, sample {s}");
            }
            // Vertices a thousand pixels apart: the exact `i64` walk draws the triangle.
            let huge = |t: &ScreenTri| {
                let [p, q, r] = t.v;
                (p.max(q).max(r) - p.min(q).min(r)).max_element() > 1000 * SUBPIXEL_ONE as i32
            };
            paths[usize::from(huge(&a) || huge(&b))] += 1;
        }
        assert!(both > 1000, "the triangles must overlap: {both}");
        assert!(paths[0] > 0 && paths[1] > 0, "{paths:?}");
    }

    /// The depth-only raster of a shadow map leaves, texel for texel, the bits of the depths
    /// the full raster leaves: random overlapping triangles of every size, many at one depth
    /// (ties) and some so large that the exact `i64` walk draws them, with the portable
    /// operations and the best this CPU has.
    #[test]
    fn depth_only_raster_leaves_the_full_rasters_depths() {
        use crate::simd::{Kernel, SimdLevel, run_kernel};
        struct Compare;
        impl Kernel for Compare {
            type Output = usize;
            #[inline(always)]
            fn run<I: Isa>(self, isa: I) -> usize {
                let samples = Samples::default();
                let vp = Viewport {
                    width: 100,
                    height: 70,
                };
                let mut next = crate::test_numbers::signed_unit_numbers(0x51ed_270b_2763_5f0d);
                let mut tris = Vec::new();
                for rank in 0..600u32 {
                    let scale = [0.03, 0.3, 1.5, 40.0][rank as usize % 4];
                    let depth = [0.25, 0.5, 0.75][rank as usize % 3];
                    let c = [next(), next()];
                    let verts = [0, 1, 2].map(|i| ClipVertex {
                        pos_clip: Vec4::new(
                            c[0] + next() * scale,
                            c[1] + next() * scale,
                            if rank % 5 == 0 {
                                depth + next() * 0.2
                            } else {
                                depth
                            },
                            1.0,
                        ),
                        bary: Vec3::AXES[i],
                    });
                    if let Some(mut t) = setup_triangle(rank, verts, vp, &samples) {
                        t.rank = rank;
                        tris.push(t);
                    }
                }
                let list: Vec<u32> = (0..tris.len() as u32).collect();
                let mut written = 0;
                for rect in [[0, 0, 64, 64], [64, 0, 100, 64], [0, 64, 64, 70]] {
                    let (mut full, mut depth_only) =
                        (TileBuffers::default(), TileBuffers::default());
                    full.clear(1);
                    depth_only.clear(1);
                    raster_tile::<Single, I, _>(isa, rect, &tris[..], &list, &mut full);
                    raster_tile_depth(isa, rect, &tris[..], &list, &mut depth_only);
                    let bits = |b: &TileBuffers| b.planes[0].depth.map(f32::to_bits);
                    assert_eq!(bits(&full), bits(&depth_only), "{rect:?}");
                    written += full.planes[0]
                        .shown
                        .iter()
                        .filter(|&&s| s != NO_TRIANGLE)
                        .count();
                }
                written
            }
        }
        for level in [SimdLevel::Portable, SimdLevel::Best] {
            let written = run_kernel(level, Compare);
            assert!(
                written > 6000,
                "the triangles must cover the tiles: {written}"
            );
        }
    }

    #[test]
    fn exact_depth_ties_go_to_the_lower_rank_at_1_and_4_samples() {
        exact_depth_ties_go_to_the_lower_rank::<Single>();
        exact_depth_ties_go_to_the_lower_rank::<Standard4>();
    }

    #[test]
    fn small_triangles_match_scalar_walk_at_1_and_4_samples() {
        small_triangles_match_scalar_walk::<Single>();
        small_triangles_match_scalar_walk::<Standard4>();
    }

    #[test]
    fn tile_raster_matches_scalar_walk_at_the_centre() {
        tile_raster_matches_scalar_walk::<Single>();
    }

    #[test]
    fn tile_raster_matches_scalar_walk_at_4_8_and_16_samples() {
        tile_raster_matches_scalar_walk::<Standard4>();
        tile_raster_matches_scalar_walk::<Standard8>();
        tile_raster_matches_scalar_walk::<Standard16>();
    }
}
