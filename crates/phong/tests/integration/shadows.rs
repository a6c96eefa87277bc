//! Shadows (SPEC §7) against closed-form answers: the `shadow` image of `"ray"` under a sphere
//! is the disc (light straight down) or the ellipse (light tilted) the sphere's cylinder of
//! light cuts from the plane, at every pixel centre farther than one pixel from the boundary;
//! `"none"` and lights that cast no shadows leave the image as it was. Flat and Gouraud weigh
//! each light by the pixel's own visibility, so the same disc is exact on the plane's two
//! triangles in every shading mode.

use crate::common;
use phong::glam::{Vec3, Vec4};
use phong::{Aov, Encoding, Frame, ShadowMode, World};
use std::path::Path;

/// The sphere's radius and centre, high above the plane so the camera sees the whole shadow.
const RADIUS: f32 = 0.5;
const CENTRE: Vec3 = Vec3::new(0.0, 2.0, 0.0);

/// A 256-segment sphere over a large plane (grey and red, so `unlit` tells them apart), one
/// directional light along `direction`, the camera above and to the side.
fn sphere_over_plane(direction: Vec3, shadows: &str) -> String {
    shaded_sphere_over_plane(direction, shadows, "phong")
}

/// [`sphere_over_plane`] in the shading mode `shading`.
fn shaded_sphere_over_plane(direction: Vec3, shadows: &str, shading: &str) -> String {
    format!(
        r#"
[render]
width = 320
height = 240
shadows = "{shadows}"
shading = "{shading}"
[camera]
position = [3.0, 7.0, 4.0]
target = [0.5, 0.0, 0.0]
fov_y = 40.0
[[lights]]
type = "directional"
direction = [{}, {}, {}]
[[objects]]
primitive = "sphere"
resolution = 256
scale = {RADIUS}
translate = [{}, {}, {}]
material = {{ color = [1.0, 0.0, 0.0] }}
[[objects]]
primitive = "plane"
scale = 6.0
material = {{ color = [0.5, 0.5, 0.5] }}
"#,
        direction.x, direction.y, direction.z, CENTRE.x, CENTRE.y, CENTRE.z
    )
}

/// Where the ray through the centre of pixel (x, y) meets the plane y = 0.
fn on_plane(world: &World, x: f32, y: f32) -> Vec3 {
    let (w, h) = (world.viewport.width as f32, world.viewport.height as f32);
    let world_from_clip = world.clip_from_world().inverse();
    let ndc = (2.0 * (x + 0.5) / w - 1.0, 1.0 - 2.0 * (y + 0.5) / h);
    let unproject = |z: f32| {
        let p: Vec4 = world_from_clip * Vec4::new(ndc.0, ndc.1, z, 1.0);
        p.truncate() / p.w
    };
    let (a, b) = (unproject(-1.0), unproject(1.0));
    a + (b - a) * (a.y / (a.y - b.y))
}

/// Checks the `shadow` image of the scene lit along `direction`: each plane pixel whose point
/// is farther than one pixel's footprint (plus the mesh's deviation from the sphere) inside or
/// outside the cylinder of radius r around the sphere's centre along the light is 0 or 255,
/// and its diffuse image black inside and lit outside.
fn assert_exact_shadow(direction: Vec3, shading: &str) {
    let scene = common::scene(&shaded_sphere_over_plane(direction, "ray", shading));
    let world = scene.to_world(Path::new(".")).unwrap();
    let frame = common::render(&scene);
    let d = direction.normalize();
    let shadow = frame.png(Aov::Shadow, Encoding::Linear).unwrap();
    let grey = decode_grey(&shadow, &frame);
    let unlit = frame.rgb8(Aov::Unlit, Encoding::Linear).unwrap();
    let diffuse = frame.rgb8(Aov::Diffuse, Encoding::Linear).unwrap();
    // The 256-gon's inscribed radius: the mesh lies between it and r.
    let mesh_gap = RADIUS * (1.0 - (std::f32::consts::PI / 256.0).cos());
    let (mut inside, mut outside) = (0, 0);
    let mut wrong = Vec::new();
    for y in 0..frame.height {
        for x in 0..frame.width {
            let i = (y * frame.width + x) as usize;
            // Plane pixels only (grey unlit colour), away from the sphere's silhouette.
            if unlit[i * 3] != 128 || unlit[i * 3 + 1] != 128 {
                continue;
            }
            let q = on_plane(&world, x as f32, y as f32);
            let footprint = [(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0)]
                .map(|(dx, dy)| (on_plane(&world, x as f32 + dx, y as f32 + dy) - q).length())
                .into_iter()
                .fold(0.0, f32::max);
            let distance = (CENTRE - q).cross(d).length();
            let want = if distance < RADIUS - mesh_gap - footprint {
                inside += 1;
                0
            } else if distance > RADIUS + footprint {
                outside += 1;
                255
            } else {
                continue;
            };
            let lit = diffuse[i * 3] > 0;
            if grey[i] != want || lit != (want == 255) {
                wrong.push((x, y, grey[i], want, diffuse[i * 3]));
            }
        }
    }
    assert!(
        inside > 500 && outside > 10_000,
        "{inside} inside, {outside} outside"
    );
    assert!(
        wrong.is_empty(),
        "{} wrong pixels, first {:?}",
        wrong.len(),
        wrong.first()
    );
}

/// The 8-bit grey samples of a `shadow` PNG of `frame`'s size.
fn decode_grey(png_bytes: &[u8], frame: &Frame) -> Vec<u8> {
    let decoder = png::Decoder::new(png_bytes);
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Grayscale);
    assert_eq!((info.width, info.height), (frame.width, frame.height));
    buf.truncate(info.buffer_size());
    buf
}

#[test]
fn a_sphere_under_a_light_straight_down_shadows_exactly_its_disc() {
    assert_exact_shadow(Vec3::new(0.0, -1.0, 0.0), "phong");
}

/// The plane is two triangles: lit once at each centroid (flat) or at each corner (Gouraud),
/// the light still reaches each pixel only as its own point sees it.
#[test]
fn flat_and_gouraud_shadow_exactly_the_disc_across_a_triangle() {
    assert_exact_shadow(Vec3::new(0.0, -1.0, 0.0), "flat");
    assert_exact_shadow(Vec3::new(0.0, -1.0, 0.0), "gouraud");
}

#[test]
fn a_sphere_under_a_tilted_light_shadows_exactly_its_ellipse() {
    assert_exact_shadow(Vec3::new(0.6, -1.0, 0.25), "phong");
}

/// Shadows on, but the only light casts none: the same bytes as shadows off; and the shadow
/// image is white everywhere.
#[test]
fn a_light_without_shadows_changes_nothing() {
    let off = common::render(&common::scene(&sphere_over_plane(Vec3::NEG_Y, "none")));
    let mut scene = common::scene(&sphere_over_plane(Vec3::NEG_Y, "ray"));
    scene.lights[0].shadows = false;
    let on = common::render(&scene);
    assert_eq!(off.rgba, on.rgba);
    let white = |f: &Frame| {
        f.layer(Aov::Shadow)
            .unwrap()
            .iter()
            .all(|v| *v == Vec3::ONE)
    };
    assert!(white(&off) && white(&on));
    scene.render.shadows = ShadowMode::Ray;
    scene.lights[0].shadows = true;
    let shadowed = common::render(&scene);
    assert_ne!(shadowed.rgba, off.rgba);
    // Only diffuse and specular change: the ambient image is the same.
    assert_eq!(
        shadowed.rgb8(Aov::Ambient, Encoding::Linear).unwrap(),
        off.rgb8(Aov::Ambient, Encoding::Linear).unwrap()
    );
}

/// The same bytes whatever the thread count.
#[test]
fn ray_shadows_do_not_depend_on_the_thread_count() {
    let scene = common::scene(&sphere_over_plane(Vec3::new(0.6, -1.0, 0.25), "ray"));
    let (one, _) = common::render_with(&scene, Some(1));
    let (three, _) = common::render_with(&scene, Some(3));
    assert_eq!(one, three);
}
