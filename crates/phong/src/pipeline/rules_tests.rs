//! The fill rules of the rasteriser: triangles sharing edges cover every pixel centre exactly
//! once (top-left rule), whatever their winding, and degenerate triangles draw nothing. Each
//! case is checked with the tiled rasteriser the frames use ([`raster_tile`], tile by tile) and
//! with the scalar walk ([`for_each_fragment`]).

use super::TILE;
use super::clip::ClipVertex;
use super::raster::{NO_TRIANGLE, for_each_fragment, raster_tile};
use super::sample_planes::TileBuffers;
use super::samples::{Samples, Single};
use super::setup::{ScreenTri, Viewport, setup_triangle};
use glam::{Vec3, Vec4};

const VP: Viewport = Viewport {
    width: 96,
    height: 80,
};

/// A clip-space vertex (w = 1) at window position (x, y) in pixels.
fn at_window(x: f32, y: f32) -> ClipVertex {
    let ndc_x = 2.0 * x / VP.width as f32 - 1.0;
    let ndc_y = 1.0 - 2.0 * y / VP.height as f32;
    ClipVertex {
        pos_clip: Vec4::new(ndc_x, ndc_y, 0.0, 1.0),
        bary: Vec3::X,
    }
}

/// How many triangles cover each pixel centre, by the scalar walk; asserts that the tiled
/// rasteriser covers the same pixels, triangle by triangle.
fn coverage(tris: &[[ClipVertex; 3]]) -> Vec<u32> {
    let mut count = vec![0u32; (VP.width * VP.height) as usize];
    let rect = [0, 0, VP.width as usize, VP.height as usize];
    for (i, t) in tris.iter().enumerate() {
        let Some(st) = setup_triangle(i as u32, *t, VP, &Samples::default()) else {
            continue;
        };
        let mut want = vec![false; count.len()];
        for_each_fragment(&st, glam::IVec2::ZERO, rect, |x, y, _| {
            count[(y as u32 * VP.width + x as u32) as usize] += 1;
            want[(y as u32 * VP.width + x as u32) as usize] = true;
        });
        assert_eq!(tiled_coverage(st), want, "triangle {i}");
    }
    count
}

/// The pixels `t` covers by [`raster_tile`], over the tiles of the viewport.
fn tiled_coverage(t: ScreenTri) -> Vec<bool> {
    let (w, h) = (VP.width as usize, VP.height as usize);
    let mut out = vec![false; w * h];
    for ty in (0..h).step_by(TILE) {
        for tx in (0..w).step_by(TILE) {
            let rect = [tx, ty, (tx + TILE).min(w), (ty + TILE).min(h)];
            let mut buffers = TileBuffers::default();
            buffers.clear(1);
            raster_tile::<Single, _, _>(crate::simd::Portable, rect, &[t][..], &[0], &mut buffers);
            for y in rect[1]..rect[3] {
                for x in rect[0]..rect[2] {
                    out[y * w + x] =
                        buffers.planes[0].shown[(y - ty) * TILE + x - tx] != NO_TRIANGLE;
                }
            }
        }
    }
    out
}

/// A grid of quads over (and beyond) the viewport, each cut by a diagonal (alternating), with
/// node (i, j) at `node(i, j)`; both windings are emitted alternately.
fn grid(n: usize, node: impl Fn(usize, usize) -> (f32, f32)) -> Vec<[ClipVertex; 3]> {
    let v = |i, j| {
        let (x, y) = node(i, j);
        at_window(x, y)
    };
    let mut tris = Vec::new();
    for j in 0..n {
        for i in 0..n {
            let (a, b, c, d) = (v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1));
            let (t1, t2) = if (i + j) % 2 == 0 {
                ([a, b, c], [a, c, d])
            } else {
                ([a, b, d], [b, c, d])
            };
            // Alternate winding too: coverage must not depend on it.
            tris.push(if i % 3 == 0 {
                [t1[0], t1[2], t1[1]]
            } else {
                t1
            });
            tris.push(t2);
        }
    }
    tris
}

#[test]
fn grid_sharing_edges_covers_every_pixel_exactly_once() {
    // Nodes on pixel centres: every horizontal, vertical and diagonal edge runs through centres.
    let tris = grid(26, |i, j| (-3.5 + 4.0 * i as f32, -3.5 + 4.0 * j as f32));
    let count = coverage(&tris);
    assert!(count.iter().all(|&c| c == 1), "coverage counts: {count:?}");
}

#[test]
fn jittered_grid_covers_every_pixel_exactly_once() {
    let mut seed = 12345u32;
    let mut rnd = move || {
        seed = seed.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
        (seed >> 8) as f32 / (1u32 << 24) as f32
    };
    let jitter: Vec<(f32, f32)> = (0..29 * 29)
        .map(|_| (rnd() * 2.4 - 1.2, rnd() * 2.4 - 1.2))
        .collect();
    let tris = grid(28, |i, j| {
        let (dx, dy) = jitter[j * 29 + i];
        (-4.0 + 3.7 * i as f32 + dx, -4.0 + 3.7 * j as f32 + dy)
    });
    let count = coverage(&tris);
    assert!(count.iter().all(|&c| c == 1), "coverage counts: {count:?}");
}

#[test]
fn top_left_edge_owns_shared_pixel() {
    // Two triangles split the square [4.5, 8.5]² along a vertical line through centres x = 6.5.
    let left = [
        at_window(4.5, 4.5),
        at_window(6.5, 8.5),
        at_window(6.5, 4.5),
    ];
    let right = [
        at_window(6.5, 4.5),
        at_window(6.5, 8.5),
        at_window(8.5, 4.5),
    ];
    let owner_of = |x: u32, y: u32, tris: &[[ClipVertex; 3]]| {
        tris.iter()
            .position(|t| coverage(std::slice::from_ref(t))[(y * VP.width + x) as usize] == 1)
    };
    // The centre (6.5, 5.5) is on the shared edge: it is the left edge of `right`.
    assert_eq!(owner_of(6, 5, &[left, right]), Some(1));
    // A centre on a horizontal top edge is drawn; on the bottom edge, it is not.
    let top = [
        at_window(10.5, 10.5),
        at_window(14.5, 10.5),
        at_window(10.5, 14.5),
    ];
    assert_eq!(coverage(&[top])[(10 * VP.width + 11) as usize], 1);
    let bottom = [
        at_window(10.5, 10.5),
        at_window(14.5, 14.5),
        at_window(10.5, 14.5),
    ];
    assert_eq!(coverage(&[bottom])[(14 * VP.width + 11) as usize], 0);
}

#[test]
fn degenerate_triangles_draw_nothing() {
    let line = [
        at_window(1.0, 1.0),
        at_window(10.0, 10.0),
        at_window(20.0, 20.0),
    ];
    let point = [
        at_window(5.5, 5.5),
        at_window(5.5, 5.5),
        at_window(5.5, 5.5),
    ];
    assert!(coverage(&[line, point]).iter().all(|&c| c == 0));
    assert!(setup_triangle(0, line, VP, &Samples::default()).is_none());
}
