//! Rasterisation rules: shared edges covered exactly once (top-left rule), degenerate triangles
//! draw nothing, the depth test keeps the nearest surface, clipping keeps what is in front of the
//! eye, and the tiled parallel renderer gives the same bytes for any thread count.

use crate::common::{covered, pixel, render, render_with, scene};
use phong::glam::{Vec3, Vec4};
use phong::pipeline::clip::ClipVertex;
use phong::pipeline::raster::for_each_fragment;
use phong::pipeline::setup::{Viewport, setup_triangle};
use phong::scene::{Primitive, Scene};
use phong::{Aov, Encoding, Shading};

const VP: Viewport = Viewport {
    width: 32,
    height: 32,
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

/// How many triangles cover each pixel centre.
fn coverage(tris: &[[ClipVertex; 3]]) -> Vec<u32> {
    let mut count = vec![0u32; (VP.width * VP.height) as usize];
    let rect = [0, 0, VP.width as usize, VP.height as usize];
    for (i, t) in tris.iter().enumerate() {
        if let Some(st) = setup_triangle(i as u32, *t, VP) {
            for_each_fragment(&st, rect, |x, y, _| {
                count[(y as u32 * VP.width + x as u32) as usize] += 1
            });
        }
    }
    count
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
    let tris = grid(10, |i, j| (-3.5 + 4.0 * i as f32, -3.5 + 4.0 * j as f32));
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
    let jitter: Vec<(f32, f32)> = (0..144)
        .map(|_| (rnd() * 2.4 - 1.2, rnd() * 2.4 - 1.2))
        .collect();
    let tris = grid(11, |i, j| {
        let (dx, dy) = jitter[j * 12 + i];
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
    assert!(setup_triangle(0, line, VP).is_none());
}

/// Two overlapping quads facing the camera: red at z = 0 and blue at z = −1 behind it.
fn two_quads(red_first: bool) -> Scene {
    let quad = |color: &str, z: f64| {
        format!(
            "[[objects]]\nprimitive = \"plane\"\nrotate = [90.0, 0.0, 0.0]\ntranslate = [0.0, 0.0, {z}]\n\
             [objects.material]\ncolor = {color}\n"
        )
    };
    let (red, blue) = (quad("[1.0, 0.0, 0.0]", 0.0), quad("[0.0, 0.0, 1.0]", -1.0));
    let objects = if red_first { red + &blue } else { blue + &red };
    scene(&format!("[render]\nwidth = 40\nheight = 30\n{objects}"))
}

#[test]
fn depth_test_keeps_nearest_in_either_order() {
    for red_first in [true, false] {
        let frame = render(&two_quads(red_first));
        assert_eq!(
            pixel(&frame, Aov::Unlit, 20, 15),
            [255, 0, 0],
            "red_first = {red_first}"
        );
    }
}

#[test]
fn triangle_crossing_near_plane_draws_its_visible_part() {
    // A huge floor passes under and behind the eye, which looks straight ahead at y = 1.
    let s = scene(
        "[render]\nwidth = 48\nheight = 32\n[camera]\nposition = [0.0, 1.0, 0.0]\n\
         target = [0.0, 1.0, -1.0]\nnear = 0.1\nfar = 1000.0\n\
         [[objects]]\nprimitive = \"plane\"\nscale = 400.0\n",
    );
    let (frame, stats) = render_with(&s, None);
    assert!(stats.triangles_clipped > 0, "the floor must be clipped");
    for x in 0..48 {
        for y in 0..14 {
            assert!(!covered(&frame, x, y), "above the horizon ({x}, {y})");
        }
        for y in 17..32 {
            assert!(covered(&frame, x, y), "below the horizon ({x}, {y})");
        }
    }
}

#[test]
fn camera_inside_sphere_sees_its_back_faces_lit() {
    let mut s = scene(
        "[render]\nwidth = 32\nheight = 32\n[camera]\nposition = [0.0, 0.0, 0.0]\ntarget = [0.0, 0.0, -1.0]\n\
         [[lights]]\nposition = [0.0, 0.0, 0.0]\nattenuation = { model = \"none\" }\n\
         [[objects]]\nprimitive = \"sphere\"\nscale = 3.0\n",
    );
    s.objects[0].primitive = Some(Primitive::Sphere);
    let frame = render(&s);
    for (x, y) in [(0, 0), (16, 16), (31, 31)] {
        assert!(covered(&frame, x, y));
        // Two-sided lighting: the inside is lit from the eye's light (diffuse > 0).
        assert!(pixel(&frame, Aov::Diffuse, x, y)[0] > 100, "({x}, {y})");
    }
}

#[test]
fn bytes_are_identical_for_any_thread_count() {
    for shading in [Shading::Phong, Shading::Gouraud, Shading::Flat] {
        let mut s = Scene::default_scene();
        s.render.width = 333;
        s.render.height = 187;
        s.render.shading = shading;
        let (one, _) = render_with(&s, Some(1));
        for threads in [2, 3, 8] {
            let (many, _) = render_with(&s, Some(threads));
            for aov in [
                Aov::Final,
                Aov::Ambient,
                Aov::Diffuse,
                Aov::Specular,
                Aov::Normal,
                Aov::Depth,
            ] {
                assert_eq!(
                    one.png(aov, Encoding::Linear).unwrap(),
                    many.png(aov, Encoding::Linear).unwrap(),
                    "{shading:?} {aov} with {threads} threads"
                );
            }
        }
    }
}
