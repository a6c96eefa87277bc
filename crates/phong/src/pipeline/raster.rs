//! Per-tile rasterisation into a visibility buffer.
//!
//! For every triangle of a tile's list, in order, every pixel centre inside the triangle's
//! bounding box (clipped to the tile) is tested with the three edge functions, stepped
//! incrementally in exact 64-bit integers (Pineda 1988). A centre is covered when every
//! `E_i > 0`, or `E_i = 0` on an edge that owns it (top-left rule). Depth is window z
//! interpolated linearly in screen space; a fragment is kept when its depth is strictly less
//! than the stored one (`GL_LESS`), and then the pixel records the triangle's index.

use super::setup::{ScreenTri, is_top_left};
use super::{SUBPIXEL_ONE, TILE};

/// The triangle index stored where no triangle was drawn.
pub const NO_TRIANGLE: u32 = u32::MAX;

/// Pixels in one tile's scratch buffers (row-major, [`TILE`] per row).
pub const TILE_PIXELS: usize = TILE * TILE;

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

/// One tile's scratch buffers, pixel (x, y) of the tile at `(y − y0)·TILE + x − x0`.
#[derive(Clone, Debug)]
pub struct TileBuffers {
    /// Window depth of the nearest fragment so far (1.0: the far value).
    pub depth: Box<[f32; TILE_PIXELS]>,
    /// What each pixel shows: the position in the tile's list of the triangle drawn there, or
    /// [`NO_TRIANGLE`] (the per-pixel shading renumbers the positions into its plane slots).
    pub shown: Box<[u32; TILE_PIXELS]>,
    /// Submission rank of that triangle, [`i32::MAX`] where none (ties in depth go to the
    /// lower rank).
    pub ranks: Box<[i32; TILE_PIXELS]>,
}

impl Default for TileBuffers {
    fn default() -> Self {
        TileBuffers {
            depth: Box::new([1.0; TILE_PIXELS]),
            shown: Box::new([NO_TRIANGLE; TILE_PIXELS]),
            ranks: Box::new([i32::MAX; TILE_PIXELS]),
        }
    }
}

impl TileBuffers {
    /// Nothing drawn yet.
    #[inline(always)]
    pub fn clear(&mut self) {
        self.depth.fill(1.0);
        self.shown.fill(NO_TRIANGLE);
        self.ranks.fill(i32::MAX);
    }
}

/// Rasterises the triangles `list` (indices into `tris`) into one tile `rect = [x0, y0, x1, y1)`
/// of at most [`TILE`]×[`TILE`] pixels (buffers cleared by the caller). Visible pixels record
/// the triangle's position in `list`. A fragment is kept when it is nearer than the stored one,
/// or exactly as near and of lower rank: the result does not depend on the order of `list`.
/// Returns the fragments kept (overdraw included, counted in list order).
///
/// Per triangle, the exact edge functions at the corners of its bounding box within the tile
/// decide each edge at once: outside everywhere (skip the triangle), inside everywhere (no test
/// needed), or crossing. Crossing edges vary by less than 2³¹ over the tile unless an edge is
/// hundreds of pixels tall, so their exact values fit `i32` lanes: each row is walked in
/// aligned chunks of 8 pixels tested together. The rare remaining case takes the same exact
/// `i64` arithmetic pixel by pixel ([`for_each_fragment`]).
#[inline(always)]
pub fn raster_tile<T: Triangles + ?Sized>(
    rect: [usize; 4],
    tris: &T,
    list: &[u32],
    buffers: &mut TileBuffers,
) -> u64 {
    let mut fragments = 0u64;
    let (rx, ry) = (rect[0] as i32, rect[1] as i32);
    for (slot, &index) in list.iter().enumerate() {
        let t = tris.tri(index);
        let [x0, y0, x1, y1] = [
            t.bbox[0].max(rx),
            t.bbox[1].max(ry),
            t.bbox[2].min(rect[2] as i32 - 1),
            t.bbox[3].min(rect[3] as i32 - 1),
        ];
        if x0 > x1 || y0 > y1 {
            continue;
        }
        let [a, b, c] = t.v;
        let edges = [(b, c), (c, a), (a, b)];
        let bias = edges.map(|(p, q)| if is_top_left(p, q) { 0 } else { -1 });
        let step_x = edges.map(|(p, q)| -((q.y - p.y) as i64) * SUBPIXEL_ONE);
        let step_y = edges.map(|(p, q)| (q.x - p.x) as i64 * SUBPIXEL_ONE);
        // Lanes span whole aligned chunks: [cx0, cx1] ⊇ [x0, x1].
        let cx0 = rx + ((x0 - rx) & !(CHUNK as i32 - 1));
        let cx1 = cx0 + ((x1 - cx0) | (CHUNK as i32 - 1));
        let start = t.edges_at(ScreenTri::pixel_centre(cx0, y0));
        let start = [0, 1, 2].map(|k| start[k] + bias[k]);
        // Biased edge value at (x, y) of the lane region, exactly.
        let at = |k: usize, x: i32, y: i32| {
            start[k] + (x - cx0) as i64 * step_x[k] + (y - y0) as i64 * step_y[k]
        };
        let range = |k: usize, xa: i32, xb: i32| {
            let v = [at(k, xa, y0), at(k, xb, y0), at(k, xa, y1), at(k, xb, y1)];
            (v.into_iter().min().unwrap(), v.into_iter().max().unwrap())
        };
        let mut rejected = false;
        let mut fits = true;
        let mut lane0 = [0i32; 3];
        let mut sx = [0i32; 3];
        let mut sy = [0i32; 3];
        for k in 0..3 {
            let (lo, hi) = range(k, x0, x1);
            if hi < 0 {
                rejected = true;
            } else if lo < 0 {
                // Crossing: lanes carry the exact values, if every one fits in i32.
                let (lo, hi) = range(k, cx0, cx1);
                fits &= lo >= i32::MIN as i64 && hi <= i32::MAX as i64;
                lane0[k] = start[k].clamp(i32::MIN as i64, i32::MAX as i64) as i32;
                sx[k] = step_x[k].clamp(i32::MIN as i64, i32::MAX as i64) as i32;
                sy[k] = step_y[k].clamp(i32::MIN as i64, i32::MAX as i64) as i32;
            }
            // Inside everywhere: the lanes keep 0 (covered) with no steps.
        }
        if rejected {
            continue;
        }
        let rank = t.rank as i32;
        if !fits {
            let tile = [rx as usize, ry as usize, rect[2], rect[3]];
            for_each_fragment(t, tile, |x, y, z| {
                let i = (y - ry) as usize * TILE + (x - rx) as usize;
                let ties = z == buffers.depth[i] && rank < buffers.ranks[i];
                if z < buffers.depth[i] || ties {
                    buffers.depth[i] = z;
                    buffers.shown[i] = slot as u32;
                    buffers.ranks[i] = rank;
                    fragments += 1;
                }
            });
            continue;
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
            slot: slot as u32,
            rank,
        };
        // Skipping chunks outside the triangle is worth its test only where rows are several
        // chunks long, not for small triangles.
        fragments += if x1 - cx0 >= 2 * CHUNK as i32 {
            raster_chunks::<true>(buffers, walk)
        } else {
            raster_chunks::<false>(buffers, walk)
        };
    }
    fragments
}

/// One triangle's walk over a tile in 8-pixel chunks, with `i32` edge values.
struct ChunkWalk {
    /// The tile's first pixel.
    origin: [i32; 2],
    /// `[x0, x1, cx0]`: the covered columns and the first chunk's first column.
    x: [i32; 3],
    /// `[y0, y1]`: the rows.
    y: [i32; 2],
    /// Biased edge values at (cx0, y0); 0 with zero steps for edges inside everywhere.
    lane0: [i32; 3],
    sx: [i32; 3],
    sy: [i32; 3],
    z_plane: [f32; 3],
    z_origin: [i32; 2],
    slot: u32,
    rank: i32,
}

#[inline(always)]
fn raster_chunks<const SKIP: bool>(buffers: &mut TileBuffers, w: ChunkWalk) -> u64 {
    let TileBuffers {
        depth,
        shown: ids,
        ranks,
    } = buffers;
    let [x0, x1, cx0] = w.x;
    let [zc, zx, zy] = w.z_plane;
    let mut lanes = [[0i32; CHUNK]; 3];
    for (k, lane) in lanes.iter_mut().enumerate() {
        for (j, v) in lane.iter_mut().enumerate() {
            *v = w.lane0[k] + j as i32 * w.sx[k];
        }
    }
    let chunk_step = w.sx.map(|s| s.wrapping_mul(CHUNK as i32));
    // Each edge's largest lane offset (at one end of the chunk: the values are linear).
    let lane_max = lanes.map(|l| l[0].max(l[CHUNK - 1]));

    let mut fragments = 0u64;
    let mut row = [0i32; 3];
    for y in w.y[0]..=w.y[1] {
        let z_row = zc + zy * (y - w.z_origin[1]) as f32;
        let mut e = row;
        let mut cx = cx0;
        let line = (y - w.origin[1]) as usize * TILE;
        let mut entered = false;
        while cx <= x1 {
            // A chunk outside one edge in every lane is skipped with three additions. A row's
            // covered pixels are one interval, so the first such chunk after one that was not
            // ends the row: the edge that rejects it rejects every chunk on one side of it,
            // and the earlier chunk showed that this is the far side.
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
            let d: &mut [f32; CHUNK] = (&mut depth[base..base + CHUNK]).try_into().unwrap();
            let id: &mut [u32; CHUNK] = (&mut ids[base..base + CHUNK]).try_into().unwrap();
            let rk: &mut [i32; CHUNK] = (&mut ranks[base..base + CHUNK]).try_into().unwrap();
            let (lo, hi) = (x0 - cx, x1 - cx);
            let dx = cx - w.z_origin[0];
            // Whole-lane arithmetic on local copies, stored back at the end, so that every
            // step is one 8-wide operation.
            let (old_d, old_id, old_rk) = (*d, *id, *rk);
            let mut keep = [0i32; CHUNK];
            let mut z = [0f32; CHUNK];
            for j in 0..CHUNK {
                // Offsets wrap, sums are exact (every lane value fits, see raster_tile).
                let edges = lanes[0][j].wrapping_add(e[0])
                    | lanes[1][j].wrapping_add(e[1])
                    | lanes[2][j].wrapping_add(e[2]);
                let jj = j as i32;
                z[j] = z_row + zx * (dx + jj) as f32;
                // All-ones / zero lane masks from sign bits: outside an edge, left of x0,
                // right of x1.
                let outside = (edges | (jj - lo) | (hi - jj)) >> 31;
                let nearer =
                    -(((z[j] < old_d[j]) | ((z[j] == old_d[j]) & (w.rank < old_rk[j]))) as i32);
                keep[j] = !outside & nearer;
            }
            let mut new_d = [0f32; CHUNK];
            let mut new_id = [0u32; CHUNK];
            let mut new_rk = [0i32; CHUNK];
            for j in 0..CHUNK {
                let k = keep[j];
                new_d[j] =
                    f32::from_bits((z[j].to_bits() & k as u32) | (old_d[j].to_bits() & !k as u32));
                new_id[j] = (w.slot & k as u32) | (old_id[j] & !k as u32);
                new_rk[j] = (w.rank & k) | (old_rk[j] & !k);
            }
            (*d, *id, *rk) = (new_d, new_id, new_rk);
            fragments += keep.iter().map(|&k| (k & 1) as u64).sum::<u64>();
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

/// Calls `emit(x, y, z)` for every pixel of `rect = [x0, y0, x1, y1)` whose centre the
/// triangle covers, with the window depth `z` there, row by row.
///
/// Invariant of the inner loop: `e[k]` is the edge function of edge k at the current pixel
/// centre, plus `bias[k]` (−1 on edges that do not own their pixels), so "covered" is
/// `e[k] ≥ 0` for all k.
#[inline]
pub fn for_each_fragment(t: &ScreenTri, rect: [usize; 4], mut emit: impl FnMut(i32, i32, f32)) {
    let [x0, y0, x1, y1] = [
        t.bbox[0].max(rect[0] as i32),
        t.bbox[1].max(rect[1] as i32),
        t.bbox[2].min(rect[2] as i32 - 1),
        t.bbox[3].min(rect[3] as i32 - 1),
    ];
    if x0 > x1 || y0 > y1 {
        return;
    }
    let [a, b, c] = t.v;
    let edges = [(b, c), (c, a), (a, b)];
    let bias = edges.map(|(p, q)| if is_top_left(p, q) { 0 } else { -1 });
    // Stepping one pixel right changes E_pq by −(q.y − p.y)·256, one pixel down by (q.x − p.x)·256.
    let step_x = edges.map(|(p, q)| -((q.y - p.y) as i64) * SUBPIXEL_ONE);
    let step_y = edges.map(|(p, q)| (q.x - p.x) as i64 * SUBPIXEL_ONE);
    let start = t.edges_at(ScreenTri::pixel_centre(x0, y0));
    let mut row = [0, 1, 2].map(|k| start[k] + bias[k]);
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
    use crate::pipeline::setup::{Viewport, setup_triangle};
    use glam::{Vec3, Vec4};

    /// The chunked tile rasteriser covers exactly the pixels of the scalar reference walk, for
    /// triangles of every size, partly outside the tile and outside the image.
    #[test]
    fn tile_raster_matches_scalar_walk() {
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
        for case in 0..3000 {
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
            let Some(t) = setup_triangle(0, verts, vp) else {
                continue;
            };
            for rect in rects {
                let mut buffers = TileBuffers::default();
                let n = raster_tile(rect, &[t][..], &[0], &mut buffers);
                let (depth, ids) = (&buffers.depth, &buffers.shown);
                let mut want = vec![NO_TRIANGLE; TILE_PIXELS];
                let mut count = 0;
                for_each_fragment(&t, rect, |x, y, z| {
                    let i = (y as usize - rect[1]) * TILE + x as usize - rect[0];
                    want[i] = 0;
                    count += 1;
                    assert_eq!(depth[i], z, "case {case}: same depth plane");
                });
                assert_eq!(&ids[..], &want[..], "case {case} in {rect:?}");
                assert_eq!(n, count);
            }
        }
    }
}
