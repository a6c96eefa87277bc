//! Triangle setup: perspective divide, viewport transform to fixed point, facing and orientation.
//!
//! Window coordinates follow SPEC §3: pixel (x, y) has its centre at (x + 0.5, y + 0.5) and row 0
//! is the top of the image, so `x_win = (x_ndc + 1)/2 · width`, `y_win = (1 − y_ndc)/2 · height`.
//! Positions are rounded to 1/256 pixel; from then on coverage is computed exactly in integers.
//!
//! The edge function of the directed edge a → b at p is
//! `E_ab(p) = (b.x − a.x)(p.y − a.y) − (b.y − a.y)(p.x − a.x)`. Setup orders the vertices so that
//! `E` is positive inside; `E_12`, `E_20`, `E_01` then are twice the areas opposite vertices 0, 1,
//! 2 (the unnormalised screen barycentrics) and sum to `area`. With y pointing down, a triangle
//! whose vertices were counter-clockwise in OpenGL's y-up window space has negative `E_01(v2)`:
//! that is how front faces are recognised (OpenGL's default `glFrontFace(GL_CCW)`).

use super::clip::ClipVertex;
use super::samples::{MAX_SAMPLES, Samples};
use super::{SUBPIXEL_BITS, SUBPIXEL_ONE};
use glam::{IVec2, Vec3, Vec4};

/// The largest extent in pixels of a triangle that [`ScreenTri::is_small`]: small enough that
/// bounding its edges over a tile before rasterising it costs more than it saves (a larger one
/// may touch a tile with its bounds only, or cover chunks whole).
pub const SMALL_EXTENT: i32 = 16;

/// The image size in pixels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Viewport {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
}

/// A triangle ready for rasterisation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScreenTri {
    /// Index of the scene triangle this (possibly clipped) triangle came from.
    pub source: u32,
    /// Submission rank: of two fragments at exactly the same depth, the lower rank is kept
    /// (what drawing in submission order with `GL_LESS` gives). [`setup_triangle`] sets it to
    /// `source`.
    pub rank: u32,
    /// Fixed-point window positions, ordered so that edge functions are positive inside.
    pub v: [IVec2; 3],
    /// Window-space depth (`0.5·z_ndc + 0.5`) as a plane `[z, ∂z/∂x, ∂z/∂y]` in whole pixels
    /// from the centre of pixel `(bbox[0], bbox[1])`: depth is linear in screen space.
    pub z_plane: [f32; 3],
    /// `1 / w_clip` at each vertex (for perspective-correct interpolation).
    pub inv_w: [f32; 3],
    /// Barycentric coordinates of each vertex in the source triangle.
    pub bary: [Vec3; 3],
    /// `E_01(v2)`: twice the fixed-point area, > 0.
    pub area: i64,
    /// The triangle faces away from the camera (its lighting uses −n).
    pub back_facing: bool,
    /// Whether each edge `[v1 v2, v2 v0, v0 v1]` is a top or left edge (owns the points
    /// exactly on it).
    pub owns_edge: [bool; 3],
    /// Inclusive pixel bounds `[x0, y0, x1, y1]`, inside the viewport.
    pub bbox: [i32; 4],
}

/// The directed edge function `E_ab(p)` in fixed point (see the module docs).
#[inline(always)]
pub fn edge(a: IVec2, b: IVec2, p: IVec2) -> i64 {
    (b.x - a.x) as i64 * (p.y - a.y) as i64 - (b.y - a.y) as i64 * (p.x - a.x) as i64
}

/// Whether the directed edge a → b of a positively oriented triangle is a top or left edge,
/// and so owns the pixel centres that lie exactly on it (SPEC §3's top-left rule).
#[inline]
pub fn is_top_left(a: IVec2, b: IVec2) -> bool {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    dy < 0 || (dy == 0 && dx > 0)
}

/// Rounds half away from zero, as `f32::round` (whose libm call this avoids on the hot path):
/// `v ± 0.5` in f64, where the sum of an f32 and 0.5 is exact, then truncated.
#[inline(always)]
fn round_to_i32(v: f32) -> i32 {
    (v as f64 + 0.5f64.copysign(v as f64)) as i32
}

/// A vertex in window space, projected once by [`to_window`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WindowVertex {
    /// Position in 1/256 pixel, row 0 at the top.
    pub p_fixed: IVec2,
    /// Window depth `0.5·z_ndc + 0.5`.
    pub z: f32,
    /// `1 / w_clip`.
    pub inv_w: f32,
}

/// Projects a clip-space vertex to fixed-point window x, y, window depth and `1 / w_clip`.
#[inline(always)]
pub fn to_window(p: Vec4, vp: Viewport) -> WindowVertex {
    let inv_w = 1.0 / p.w;
    let ndc = p.truncate() * inv_w;
    let x = (ndc.x + 1.0) * 0.5 * vp.width as f32;
    let y = (1.0 - ndc.y) * 0.5 * vp.height as f32;
    let scale = (1u32 << SUBPIXEL_BITS) as f32;
    WindowVertex {
        p_fixed: IVec2::new(round_to_i32(x * scale), round_to_i32(y * scale)),
        z: 0.5 * ndc.z + 0.5,
        inv_w,
    }
}

/// The pixels with a sample (a point at one of `offsets` from their centre, in 1/256 pixel)
/// that can lie inside the fixed-point bounds of `v`, clamped to the viewport; `None` when
/// there are none.
fn pixel_bounds(v: &[IVec2; 3], vp: Viewport, offsets: &[[i32; 2]]) -> Option<[i32; 4]> {
    let half = (SUBPIXEL_ONE / 2) as i32;
    let one = SUBPIXEL_ONE as i32;
    let lo = v[0].min(v[1]).min(v[2]);
    let hi = v[0].max(v[1]).max(v[2]);
    // Sample o of pixel i is at i·256 + 128 + o; the smallest i with it ≥ lo is
    // ceil((lo − 128 − o)/256), the largest with it ≤ hi is floor((hi − 128 − o)/256).
    let (mut x0, mut y0, mut x1, mut y1) = (i32::MAX, i32::MAX, i32::MIN, i32::MIN);
    for o in offsets {
        x0 = x0.min((lo.x - half - o[0] + one - 1).div_euclid(one));
        y0 = y0.min((lo.y - half - o[1] + one - 1).div_euclid(one));
        x1 = x1.max((hi.x - half - o[0]).div_euclid(one));
        y1 = y1.max((hi.y - half - o[1]).div_euclid(one));
    }
    let [x0, y0] = [x0.max(0), y0.max(0)];
    let [x1, y1] = [x1.min(vp.width as i32 - 1), y1.min(vp.height as i32 - 1)];
    (x0 <= x1 && y0 <= y1).then_some([x0, y0, x1, y1])
}

/// Sets up one (clipped) triangle for the sample pattern `samples`; `None` when it has zero
/// area in fixed point or covers no sample of its bounding box.
pub fn setup_triangle(
    source: u32,
    verts: [ClipVertex; 3],
    vp: Viewport,
    samples: &Samples,
) -> Option<ScreenTri> {
    let w = verts.map(|c| to_window(c.pos_clip, vp));
    setup_window(source, w, verts.map(|c| c.bary), vp, samples)
}

/// [`setup_triangle`] from vertices already projected with [`to_window`] (each vertex once,
/// for triangles that need no clipping), with their barycentrics in the source triangle.
#[inline(always)]
pub fn setup_window(
    source: u32,
    w: [WindowVertex; 3],
    mut bary: [Vec3; 3],
    vp: Viewport,
    samples: &Samples,
) -> Option<ScreenTri> {
    let mut v = w.map(|w| w.p_fixed);
    let mut z = w.map(|w| w.z);
    let mut inv_w = w.map(|w| w.inv_w);
    let signed = edge(v[0], v[1], v[2]);
    if signed == 0 {
        return None;
    }
    let back_facing = signed > 0;
    if signed < 0 {
        v.swap(1, 2);
        z.swap(1, 2);
        inv_w.swap(1, 2);
        bary.swap(1, 2);
    }
    let bbox = if samples.count() == 1 {
        pixel_bounds(&v, vp, &[[0, 0]])?
    } else {
        pixel_bounds(&v, vp, samples.offsets())?
    };
    let mut tri = ScreenTri {
        source,
        rank: source,
        v,
        z_plane: [0.0; 3],
        inv_w,
        bary,
        area: signed.abs(),
        back_facing,
        owns_edge: [
            is_top_left(v[1], v[2]),
            is_top_left(v[2], v[0]),
            is_top_left(v[0], v[1]),
        ],
        bbox,
    };
    // A small triangle whose few candidate samples all lie outside it draws nothing: drop it
    // here rather than bin and rasterise it (most of a dense mesh's triangles).
    let small = (bbox[2] - bbox[0] + 1) * (bbox[3] - bbox[1] + 1) <= 4;
    if small && !tri.covers_any_sample(samples) {
        return None;
    }
    tri.z_plane = depth_plane(&tri, z);
    Some(tri)
}

/// The plane of window depth over `t` (see [`ScreenTri::z_plane`]), from the exact edge
/// functions at the origin pixel and their per-pixel steps, in f64.
fn depth_plane(t: &ScreenTri, z: [f32; 3]) -> [f32; 3] {
    let e = t.edges_at(ScreenTri::pixel_centre(t.bbox[0], t.bbox[1]));
    let [a, b, c] = t.v;
    let inv_area = 1.0 / t.area as f64;
    let dz = [(z[1] - z[0]) as f64, (z[2] - z[0]) as f64];
    // E_20 and E_01 weight vertices 1 and 2; one pixel right / down steps them as in raster.rs.
    let sx = [-(a.y - c.y) as f64, -(b.y - a.y) as f64].map(|s| s * SUBPIXEL_ONE as f64);
    let sy = [(a.x - c.x) as f64, (b.x - a.x) as f64].map(|s| s * SUBPIXEL_ONE as f64);
    [
        (z[0] as f64 + (e[1] as f64 * dz[0] + e[2] as f64 * dz[1]) * inv_area) as f32,
        ((sx[0] * dz[0] + sx[1] * dz[1]) * inv_area) as f32,
        ((sy[0] * dz[0] + sy[1] * dz[1]) * inv_area) as f32,
    ]
}

impl ScreenTri {
    /// The fixed-point centre of pixel (x, y).
    #[inline(always)]
    pub fn pixel_centre(x: i32, y: i32) -> IVec2 {
        let half = (SUBPIXEL_ONE / 2) as i32;
        IVec2::new((x << SUBPIXEL_BITS) + half, (y << SUBPIXEL_BITS) + half)
    }

    /// Whether the centre of pixel (x, y) is inside, by the rasteriser's own rule (edge
    /// functions, top-left ownership of centres exactly on an edge).
    #[inline]
    pub fn covers(&self, x: i32, y: i32) -> bool {
        self.covers_point(Self::pixel_centre(x, y))
    }

    /// Whether any sample of any pixel of the bounds is inside, by the rasteriser's own rule:
    /// the edge functions at the first centre, stepped exactly from pixel to pixel, plus each
    /// sample's constant offset (at one sample, the centre's own values).
    #[inline(always)]
    fn covers_any_sample(&self, samples: &Samples) -> bool {
        let mut row = self.biased_edges_at(Self::pixel_centre(self.bbox[0], self.bbox[1]));
        let step_x = self.edge_steps([SUBPIXEL_ONE, 0]);
        let step_y = self.edge_steps([0, SUBPIXEL_ONE]);
        let offsets = samples.offsets();
        let mut sample_steps = [[0i64; 3]; MAX_SAMPLES];
        for (step, o) in sample_steps.iter_mut().zip(offsets) {
            *step = self.edge_steps(o.map(i64::from));
        }
        let [x0, y0, x1, y1] = self.bbox;
        for _ in y0..=y1 {
            let mut e = row;
            for _ in x0..=x1 {
                for step in &sample_steps[..offsets.len()] {
                    if (e[0] + step[0]) | (e[1] + step[1]) | (e[2] + step[2]) >= 0 {
                        return true;
                    }
                }
                for k in 0..3 {
                    e[k] += step_x[k];
                }
            }
            for k in 0..3 {
                row[k] += step_y[k];
            }
        }
        false
    }

    /// Whether the triangle's vertices span at most [`SMALL_EXTENT`] pixels along x and along
    /// y. Then at any point within 16 pixels of their bounds (every sample of the aligned
    /// 8-pixel chunks that the rasteriser walks over the triangle, and the chunk after them)
    /// each edge function is below `2 · ((SMALL_EXTENT + 16) · 256)² = 2²⁸` in magnitude: it
    /// fits `i32`, and so does the sum of two of them.
    #[inline(always)]
    pub fn is_small(&self) -> bool {
        let [a, b, c] = self.v;
        let extent = a.max(b).max(c) - a.min(b).min(c);
        extent.max_element() <= SMALL_EXTENT * SUBPIXEL_ONE as i32
    }

    /// Whether the fixed-point point `p` (a pixel centre or a sample) is inside, by the
    /// rasteriser's own rule.
    #[inline]
    pub fn covers_point(&self, p: IVec2) -> bool {
        let e = self.edges_at(p);
        let inside = |k: usize| e[k] > 0 || (e[k] == 0 && self.owns_edge[k]);
        inside(0) & inside(1) & inside(2)
    }

    /// The window depth at the centre of pixel (x, y), from [`ScreenTri::z_plane`], with the
    /// rasteriser's own arithmetic (a row's value first, then the step along it).
    #[inline(always)]
    pub fn depth_at(&self, x: i32, y: i32) -> f32 {
        let [zc, zx, zy] = self.z_plane;
        let z_row = zc + zy * (y - self.bbox[1]) as f32;
        z_row + zx * (x - self.bbox[0]) as f32
    }

    /// The three edge functions at `p`: `[E_12, E_20, E_01]`, the unnormalised weights of
    /// vertices 0, 1, 2.
    #[inline(always)]
    pub fn edges_at(&self, p: IVec2) -> [i64; 3] {
        let [a, b, c] = self.v;
        [edge(b, c, p), edge(c, a, p), edge(a, b, p)]
    }

    /// How much each edge function of [`ScreenTri::edges_at`] changes from a point to the point
    /// `d` fixed-point units from it, exactly: `E_pq` is linear with gradient
    /// `(−(q.y − p.y), q.x − p.x)`, so one pixel right (`d = (256, 0)`) steps it by
    /// `−(q.y − p.y)·256`, and a sample's offset `o` from the centre adds
    /// `−(q.y − p.y)·o.x + (q.x − p.x)·o.y`.
    #[inline(always)]
    pub fn edge_steps(&self, d: [i64; 2]) -> [i64; 3] {
        let [a, b, c] = self.v;
        [(b, c), (c, a), (a, b)]
            .map(|(p, q)| -((q.y - p.y) as i64) * d[0] + (q.x - p.x) as i64 * d[1])
    }

    /// The edge functions at `p` plus the fill rule's bias: `p` is inside exactly when all
    /// three are ≥ 0. The bias is 0 for an edge the triangle owns (top or left: a point on it
    /// is inside) and −1 otherwise (the functions are integers, so `E ≥ 1` means `E > 0`).
    #[inline(always)]
    pub fn biased_edges_at(&self, p: IVec2) -> [i64; 3] {
        let e = self.edges_at(p);
        std::array::from_fn(|k| e[k] + if self.owns_edge[k] { 0 } else { -1 })
    }

    /// The change of the window depth from a pixel's centre to the point `offset` pixels from
    /// it (a sample), along the depth plane.
    #[inline(always)]
    pub fn depth_step(&self, offset: [f32; 2]) -> f32 {
        self.z_plane[1] * offset[0] + self.z_plane[2] * offset[1]
    }

    /// The three edge functions at `offset` pixels (any fraction) from the centre of pixel
    /// (x, y), in `f64` (exact for offsets on the fixed-point grid).
    #[inline(always)]
    pub fn edges_at_offset(&self, x: i32, y: i32, offset: [f32; 2]) -> [f64; 3] {
        let e = self.edges_at(Self::pixel_centre(x, y));
        let [a, b, c] = self.v;
        let edges = [(b, c), (c, a), (a, b)];
        let (ox, oy) = (
            offset[0] as f64 * SUBPIXEL_ONE as f64,
            offset[1] as f64 * SUBPIXEL_ONE as f64,
        );
        std::array::from_fn(|k| {
            let (p, q) = edges[k];
            e[k] as f64 - (q.y - p.y) as f64 * ox + (q.x - p.x) as f64 * oy
        })
    }

    /// [`ScreenTri::source_bary`] from edge values in `f64` (the same weights for integer
    /// values).
    #[inline(always)]
    pub fn source_bary_f64(&self, e: [f64; 3]) -> Vec3 {
        let pw = [
            e[0] as f32 * self.inv_w[0],
            e[1] as f32 * self.inv_w[1],
            e[2] as f32 * self.inv_w[2],
        ];
        let inv_sum = 1.0 / (pw[0] + pw[1] + pw[2]);
        self.bary[0] * (pw[0] * inv_sum)
            + self.bary[1] * (pw[1] * inv_sum)
            + self.bary[2] * (pw[2] * inv_sum)
    }

    /// Perspective-correct barycentric coordinates in the *source* triangle from the edge
    /// values at a pixel (OpenGL spec eq. 14.9: weights `λ_i / w_i`, renormalised; the
    /// screen-space barycentrics are `λ_i = E_i / area`, and the area cancels).
    #[inline(always)]
    pub fn source_bary(&self, e: [i64; 3]) -> Vec3 {
        let pw = [
            e[0] as f32 * self.inv_w[0],
            e[1] as f32 * self.inv_w[1],
            e[2] as f32 * self.inv_w[2],
        ];
        let inv_sum = 1.0 / (pw[0] + pw[1] + pw[2]);
        self.bary[0] * (pw[0] * inv_sum)
            + self.bary[1] * (pw[1] * inv_sum)
            + self.bary[2] * (pw[2] * inv_sum)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    fn unclipped(p: [Vec4; 3]) -> [ClipVertex; 3] {
        [0, 1, 2].map(|i| ClipVertex {
            pos_clip: p[i],
            bary: Vec3::AXES[i],
        })
    }

    const VP: Viewport = Viewport {
        width: 8,
        height: 8,
    };

    #[test]
    fn counter_clockwise_in_ndc_is_front_facing() {
        let ccw = [
            Vec4::new(-0.5, -0.5, 0.0, 1.0),
            Vec4::new(0.5, -0.5, 0.0, 1.0),
            Vec4::new(0.0, 0.5, 0.0, 1.0),
        ];
        let t = setup_triangle(0, unclipped(ccw), VP, &Samples::default()).unwrap();
        assert!(!t.back_facing);
        let cw = [ccw[0], ccw[2], ccw[1]];
        let t = setup_triangle(0, unclipped(cw), VP, &Samples::default()).unwrap();
        assert!(t.back_facing);
        assert!(t.area > 0);
    }

    #[test]
    fn edge_functions_sum_to_area() {
        let tri = [
            Vec4::new(-0.9, -0.7, 0.0, 1.0),
            Vec4::new(0.8, -0.2, 0.0, 1.0),
            Vec4::new(0.1, 0.9, 0.0, 1.0),
        ];
        let t = setup_triangle(0, unclipped(tri), VP, &Samples::default()).unwrap();
        for (x, y) in [(0, 0), (3, 4), (7, 7)] {
            let e = t.edges_at(ScreenTri::pixel_centre(x, y));
            assert_eq!(e.iter().sum::<i64>(), t.area);
        }
    }

    #[test]
    fn top_left_classification() {
        let a = IVec2::new(0, 0);
        assert!(is_top_left(a, IVec2::new(10, 0))); // top: horizontal, going right
        assert!(!is_top_left(IVec2::new(10, 0), a)); // bottom
        assert!(is_top_left(IVec2::new(0, 10), a)); // left: going up
        assert!(!is_top_left(a, IVec2::new(0, 10))); // right
    }

    #[test]
    fn round_to_i32_matches_round() {
        for v in [
            0.0f32, 0.49999997, 0.5, 1.5, 2.5, -0.5, -1.5, -2.4999998, 1234.5, -99999.5, 8388607.0,
        ] {
            assert_eq!(round_to_i32(v), v.round() as i32, "{v}");
        }
        let mut x = 0.123f32;
        for _ in 0..10000 {
            x = (x * 7.77 + 0.31) % 70000.0 - 35000.0;
            assert_eq!(round_to_i32(x), x.round() as i32, "{x}");
        }
    }

    /// Setup drops a triangle of a few pixels exactly when none of the image's samples is
    /// inside it: checked against every sample of every pixel tested here from the edge
    /// functions and the top-left rule, at every sample count, on tiny triangles at random
    /// sub-pixel positions (many of which cover nothing).
    #[test]
    fn tiny_triangles_are_dropped_exactly_when_they_cover_no_sample() {
        let mut seed = 5u64;
        let mut r = || crate::mesh::test_support::lcg(&mut seed);
        let mut seen = [0; 2];
        for count in [1, 4, 8, 16] {
            let samples = Samples::standard(count).unwrap();
            for case in 0..3000 {
                // Within a pixel or two of a point of the 8 × 8 viewport (4 px per NDC unit).
                let (cx, cy) = (r() * 1.6 - 0.8, r() * 1.6 - 0.8);
                let size = [0.1, 0.25, 0.5][case % 3];
                let mut corner =
                    || Vec4::new(cx + (r() - 0.5) * size, cy + (r() - 0.5) * size, 0.5, 1.0);
                let tri = [corner(), corner(), corner()];
                let mut v = tri.map(|p| to_window(p, VP).p_fixed);
                match edge(v[0], v[1], v[2]) {
                    0 => continue,
                    area if area < 0 => v.swap(1, 2),
                    _ => {}
                }
                let inside = |p: IVec2| {
                    (0..3).all(|k| {
                        let (a, b) = (v[(k + 1) % 3], v[(k + 2) % 3]);
                        let e = edge(a, b, p);
                        e > 0 || (e == 0 && is_top_left(a, b))
                    })
                };
                let covered = (0..VP.height as i32).any(|y| {
                    (0..VP.width as i32).any(|x| {
                        let centre = ScreenTri::pixel_centre(x, y);
                        samples
                            .offsets()
                            .iter()
                            .any(|&o| inside(centre + IVec2::from_array(o)))
                    })
                });
                let got = setup_triangle(0, unclipped(tri), VP, &samples);
                if let Some(t) = got {
                    let [x0, y0, x1, y1] = t.bbox;
                    if (x1 - x0 + 1) * (y1 - y0 + 1) > 4 {
                        continue; // not small: kept without the test
                    }
                }
                assert_eq!(
                    got.is_some(),
                    covered,
                    "{count} samples, case {case}: {v:?}"
                );
                seen[covered as usize] += 1;
            }
        }
        assert!(seen[0] > 100 && seen[1] > 100, "dropped and kept: {seen:?}");
    }

    #[test]
    fn zero_area_triangle_is_dropped() {
        let line = [
            Vec4::new(-0.5, -0.5, 0.0, 1.0),
            Vec4::new(0.0, 0.0, 0.0, 1.0),
            Vec4::new(0.5, 0.5, 0.0, 1.0),
        ];
        assert!(setup_triangle(0, unclipped(line), VP, &Samples::default()).is_none());
    }
}
