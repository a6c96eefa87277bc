//! Per-tile rasterisation into a visibility buffer.
//!
//! For every triangle of a tile's list, in order, every pixel centre inside the triangle's
//! bounding box (clipped to the tile) is tested with the three edge functions, stepped
//! incrementally in exact 64-bit integers (Pineda 1988). A centre is covered when every
//! `E_i > 0`, or `E_i = 0` on an edge that owns it (top-left rule). Depth is window z
//! interpolated linearly in screen space; a fragment is kept when its depth is strictly less
//! than the stored one (`GL_LESS`), and then the pixel records the triangle's index.

use super::SUBPIXEL_ONE;
use super::setup::{ScreenTri, is_top_left};

/// The triangle index stored where no triangle was drawn.
pub const NO_TRIANGLE: u32 = u32::MAX;

/// Where a band of tiles is rasterised: depth and visibility rows of the frame, from row `y0`.
#[derive(Debug)]
pub struct TileTarget<'a> {
    /// Window depth per pixel (1.0, the far value, where nothing was drawn).
    pub depth: &'a mut [f32],
    /// Index of the nearest triangle per pixel, or [`NO_TRIANGLE`].
    pub ids: &'a mut [u32],
    /// Pixels per row.
    pub stride: usize,
    /// The image row of `depth[0]`.
    pub y0: usize,
    /// Fragments that passed the depth test (overdraw included).
    pub fragments: u64,
}

/// Rasterises the triangles `list` (indices into `tris`) into the tile
/// `rect = [x0, y0, x1, y1)` of `target`.
pub fn raster_tile(rect: [usize; 4], tris: &[ScreenTri], list: &[u32], target: &mut TileTarget) {
    let (stride, y0) = (target.stride, target.y0);
    for &index in list {
        let t = &tris[index as usize];
        for_each_fragment(t, rect, |x, y, z| {
            let i = (y as usize - y0) * stride + x as usize;
            if z < target.depth[i] {
                target.depth[i] = z;
                target.ids[i] = index;
                target.fragments += 1;
            }
        });
    }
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
    let inv_area = 1.0 / t.area as f64;
    let dz = [
        ((t.z[1] - t.z[0]) as f64 * inv_area) as f32,
        ((t.z[2] - t.z[0]) as f64 * inv_area) as f32,
    ];
    for y in y0..=y1 {
        let mut e = row;
        for x in x0..=x1 {
            if e[0] >= 0 && e[1] >= 0 && e[2] >= 0 {
                // Unbiased E_20 and E_01 weight vertices 1 and 2.
                let e1 = (e[1] - bias[1]) as f32;
                let e2 = (e[2] - bias[2]) as f32;
                emit(x, y, t.z[0] + e1 * dz[0] + e2 * dz[1]);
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
