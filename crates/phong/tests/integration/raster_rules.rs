//! Rasterisation as a frame shows it: the depth test keeps the nearest surface, clipping keeps
//! what is in front of the eye, and the tiled parallel renderer gives the same bytes for any
//! thread count. (The fill rules themselves are unit tests of `pipeline`.)

use crate::common::{covered, pixel, render, render_with, scene};
use phong::scene::{Primitive, Scene};
use phong::{Aov, Encoding, Shading};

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
