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

/// Rasterises the triangles `list` (indices into `tris`) into one tile `rect = [x0, y0, x1, y1)`
/// of at most [`TILE`]×[`TILE`] pixels, whose depth and visibility buffers are `depth` and `ids`
/// (pixel (x, y) at `(y − y0)·TILE + x − x0`; cleared by the caller). Visible pixels record the
/// triangle's position in `list`. Returns the fragments that passed the depth test.
///
/// Each row of the triangle's bounding box (clipped to the tile) is walked in aligned chunks of
/// 8 pixels; every lane tests its own exact edge functions (the same integers as
/// [`for_each_fragment`]), so the chunks need no special case at the triangle's edges.
#[inline(always)]
pub fn raster_tile(
    rect: [usize; 4],
    tris: &[ScreenTri],
    list: &[u32],
    depth: &mut [f32; TILE_PIXELS],
    ids: &mut [u32; TILE_PIXELS],
) -> u64 {
    let mut fragments = 0u64;
    let (rx, ry) = (rect[0] as i32, rect[1] as i32);
    for (slot, &index) in list.iter().enumerate() {
        let t = &tris[index as usize];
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
        let cx0 = rx + ((x0 - rx) & !(CHUNK as i32 - 1));
        let start = t.edges_at(ScreenTri::pixel_centre(cx0, y0));
        // Edge values (biased, so covered is e ≥ 0) of the chunk's lanes at its first row.
        let lanes: [[i64; CHUNK]; 3] = std::array::from_fn(|k| {
            std::array::from_fn(|j| start[k] + bias[k] + j as i64 * step_x[k])
        });
        let chunk_step = step_x.map(|s| s * CHUNK as i64);
        let [zc, zx, zy] = t.z_plane;
        let mut row = [0i64; 3];
        for y in y0..=y1 {
            let z_row = zc + zy * (y - t.bbox[1]) as f32;
            let mut e = row;
            let mut cx = cx0;
            let line = (y - ry) as usize * TILE;
            while cx <= x1 {
                let base = line + (cx - rx) as usize;
                let d: &mut [f32; CHUNK] = (&mut depth[base..base + CHUNK]).try_into().unwrap();
                let id: &mut [u32; CHUNK] = (&mut ids[base..base + CHUNK]).try_into().unwrap();
                let mut kept = 0u32;
                for j in 0..CHUNK {
                    let x = cx + j as i32;
                    let inside = (x >= x0)
                        & (x <= x1)
                        & (lanes[0][j] + e[0] >= 0)
                        & (lanes[1][j] + e[1] >= 0)
                        & (lanes[2][j] + e[2] >= 0);
                    let z = z_row + zx * (x - t.bbox[0]) as f32;
                    let keep = inside & (z < d[j]);
                    d[j] = if keep { z } else { d[j] };
                    id[j] = if keep { slot as u32 } else { id[j] };
                    kept += keep as u32;
                }
                fragments += kept as u64;
                cx += CHUNK as i32;
                for k in 0..3 {
                    e[k] += chunk_step[k];
                }
            }
            for k in 0..3 {
                row[k] += step_y[k];
            }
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
            let scale = [0.02, 0.2, 1.5][case % 3];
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
                let mut depth = Box::new([1.0f32; TILE_PIXELS]);
                let mut ids = Box::new([NO_TRIANGLE; TILE_PIXELS]);
                let n = raster_tile(rect, &[t], &[0], &mut depth, &mut ids);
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
