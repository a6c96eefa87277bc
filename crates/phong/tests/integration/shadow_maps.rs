//! Shadow maps (SPEC §7, `"map"`) against the exact `"ray"` shadows: on the default scene, on
//! the bunny over a plane under a point and a spot light, and on a self-shadowing mesh, at most
//! 0.5% of the surface's pixels disagree (their `shadow` values more than 0.25 apart) outside a
//! 2-pixel band along the ray image's shadow boundaries, on surfaces lit at 5° or more above
//! grazing. No acne on a plane lit at 5° above grazing; no gap between a cube resting on a
//! plane and its shadow; the same bytes for any thread count.

use crate::common;
use phong::glam::{Vec3, Vec4};
use phong::scene::Scene;
use phong::{Aov, Frame, LightKind, ShadowFilter, ShadowMode, World};
use std::path::Path;

/// `sin 5°`: surfaces lit closer to grazing than this are not compared (SPEC §7).
const SIN_5_DEGREES: f32 = 0.087_155_74;

/// The world point shown at the centre of pixel (x, y), from the depth buffer.
fn unproject(world: &World, frame: &Frame, x: u32, y: u32) -> Vec3 {
    let (w, h) = (frame.width as f32, frame.height as f32);
    let z = frame.depth[(y * frame.width + x) as usize];
    let ndc = Vec4::new(
        2.0 * (x as f32 + 0.5) / w - 1.0,
        1.0 - 2.0 * (y as f32 + 0.5) / h,
        2.0 * z - 1.0,
        1.0,
    );
    let p = world.clip_from_world().inverse() * ndc;
    p.truncate() / p.w
}

/// Whether every light that reaches `p` (unit normal `n`) meets the surface at 5° or more
/// above grazing, from either side (near the terminator `L·n` changes sign within a pixel).
fn lit_steeply(world: &World, p: Vec3, n: Vec3) -> bool {
    world.lights.iter().all(|light| {
        let to_light = match light.kind {
            LightKind::Directional { direction } => -direction,
            LightKind::Point { position, .. } | LightKind::Spot { position, .. } => {
                (position - p).normalize()
            }
        };
        to_light.dot(n).abs() >= SIN_5_DEGREES
    })
}

/// What comparing a map's `shadow` image with the ray's found.
#[derive(Debug)]
struct Agreement {
    /// Surface pixels compared.
    compared: usize,
    /// Of those, the pixels whose values differ by more than 0.25.
    mismatched: usize,
}

impl Agreement {
    fn fraction(&self) -> f64 {
        self.mismatched as f64 / self.compared.max(1) as f64
    }
}

/// Renders `scene` with `"ray"` and with `"map"` (one sample a pixel) and compares their
/// `shadow` images as SPEC §7 says.
fn map_against_ray(scene: &Scene, base: &Path) -> Agreement {
    let render = |mode: ShadowMode| {
        let mut s = scene.clone();
        s.render.shadows = mode;
        s.render.samples = 1;
        let world = s.to_world(base).unwrap_or_else(|e| panic!("{e}"));
        let options = phong::RenderOptions {
            layers: &[Aov::Shadow, Aov::Normal, Aov::Depth],
            progress: None,
        };
        let (frame, _) = phong::Renderer::new(None).unwrap().render(&world, &options);
        (world, frame)
    };
    let (world, ray) = render(ShadowMode::Ray);
    let (_, map) = render(ShadowMode::Map);
    let (w, h) = (ray.width as i32, ray.height as i32);
    let ray_shadow = ray.layer(Aov::Shadow).unwrap();
    let map_shadow = map.layer(Aov::Shadow).unwrap();
    let normals = ray.layer(Aov::Normal).unwrap();
    let at = |x: i32, y: i32| (y * w + x) as usize;
    let mut agreement = Agreement {
        compared: 0,
        mismatched: 0,
    };
    for y in 2..h - 2 {
        for x in 2..w - 2 {
            if !common::covered(&ray, x as u32, y as u32) {
                continue;
            }
            // Outside the band: the ray's value is the same over the 5×5 pixels around.
            let own = ray_shadow[at(x, y)].x;
            let boundary = (-2..=2)
                .any(|dy| (-2..=2).any(|dx| (ray_shadow[at(x + dx, y + dy)].x - own).abs() > 0.25));
            if boundary {
                continue;
            }
            let n = (2.0 * normals[at(x, y)] - Vec3::ONE).normalize();
            let p = unproject(&world, &ray, x as u32, y as u32);
            if !lit_steeply(&world, p, n) {
                continue;
            }
            agreement.compared += 1;
            if (map_shadow[at(x, y)].x - own).abs() > 0.25 {
                agreement.mismatched += 1;
            }
        }
    }
    agreement
}

/// Checks that at most 0.5% of `what`'s compared pixels disagree.
fn assert_agrees(scene: &Scene, base: &Path, what: &str) {
    for filter in [ShadowFilter::Pcf, ShadowFilter::Hard] {
        let mut scene = scene.clone();
        scene.render.shadow_filter = filter;
        let a = map_against_ray(&scene, base);
        eprintln!("{what}, {filter:?}: {a:?}, {:.3}%", 100.0 * a.fraction());
        assert!(a.compared > 10_000, "{what}: only {a:?}");
        assert!(a.fraction() <= 0.005, "{what}, {filter:?}: {a:?}");
    }
}

#[test]
fn maps_agree_with_rays_on_the_default_scene() {
    let mut scene = Scene::default_scene();
    scene.render.width = 480;
    scene.render.height = 270;
    assert_agrees(&scene, Path::new("."), "default scene");
}

/// A mesh about a unit tall (scaled by `scale`, raised by `lift`) on a large plane under a
/// point light and a spot light.
fn on_a_plane(mesh: &Path, scale: f32, lift: f32) -> Scene {
    let toml = format!(
        r#"
[render]
width = 480
height = 360
[camera]
position = [0.0, 1.6, 2.6]
target = [0.0, 0.35, 0.0]
fov_y = 45.0
[[lights]]
type = "point"
position = [-1.2, 2.2, 1.0]
[[lights]]
type = "spot"
position = [1.0, 2.0, -0.4]
direction = [-0.45, -1.0, 0.25]
outer_angle = 40.0
inner_angle = 30.0
[[objects]]
mesh = "{}"
scale = {scale}
translate = [0.0, {lift}, 0.0]
[[objects]]
primitive = "plane"
scale = 6.0
"#,
        mesh.display()
    );
    common::scene(&toml)
}

#[test]
fn maps_agree_with_rays_under_point_and_spot_lights() {
    let bunny = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/meshes/bunny_lowres.ply");
    let scene = on_a_plane(&bunny, 0.1, 0.0);
    for (lights, what) in [(&[0][..], "point"), (&[1], "spot"), (&[0, 1], "both")] {
        let mut s = scene.clone();
        s.lights = lights.iter().map(|&i| scene.lights[i].clone()).collect();
        assert_agrees(&s, Path::new("."), &format!("low-resolution bunny, {what}"));
    }
}

/// Shadow maps need the same lookup everywhere: the bytes do not depend on the threads.
#[test]
fn map_shadows_do_not_depend_on_the_thread_count() {
    let mut scene = Scene::default_scene();
    scene.render.width = 320;
    scene.render.height = 180;
    scene.render.shadows = ShadowMode::Map;
    scene.render.shadow_map_size = 700;
    let (one, _) = common::render_with(&scene, Some(1));
    let (three, _) = common::render_with(&scene, Some(3));
    assert_eq!(one.rgba, three.rgba);
    assert_eq!(one.layer(Aov::Shadow), three.layer(Aov::Shadow));
}

/// A large plane under a directional light 5° above the horizon, seen from above: no pixel of
/// it shadows itself, with either filter and at small and large map sizes.
#[test]
fn a_plane_lit_at_five_degrees_has_no_acne() {
    for size in [64, 512, 2048] {
        for filter in ["pcf", "hard"] {
            let toml = format!(
                r#"
[render]
width = 320
height = 240
shadows = "map"
shadow_filter = "{filter}"
shadow_map_size = {size}
[camera]
position = [0.0, 6.0, 3.0]
target = [0.0, 0.0, 0.0]
[[lights]]
type = "directional"
direction = [{}, {}, 0.3]
[[objects]]
primitive = "plane"
scale = 20.0
rotate = [0.0, 17.0, 0.0]
"#,
                85f32.to_radians().sin(),
                -(5f32.to_radians().sin()),
            );
            let frame = common::render(&common::scene(&toml));
            let shadow = frame.layer(Aov::Shadow).unwrap();
            let drawn = (0..frame.depth.len()).filter(|&i| frame.depth[i] < 1.0);
            let acne = drawn.filter(|&i| shadow[i].x < 1.0).count();
            assert_eq!(acne, 0, "{size}² {filter}: {acne} self-shadowed pixels");
        }
    }
}

/// A unit cube resting on a plane under a tilted directional light, seen from its shadowed
/// side: the map's shadow reaches the cube's base. Every plane pixel whose 5×5 plane neighbours the ray shadows entirely is
/// shadowed by the map too, among them the pixels next to the cube's shadowed side.
#[test]
fn a_cube_on_a_plane_casts_a_shadow_that_touches_it() {
    for filter in ["pcf", "hard"] {
        let toml = |shadows: &str| {
            format!(
                r#"
[render]
width = 400
height = 300
shadows = "{shadows}"
shadow_filter = "{filter}"
[camera]
position = [3.5, 3.0, -2.5]
target = [0.8, 0.0, -0.3]
fov_y = 40.0
[[lights]]
type = "directional"
direction = [1.0, -0.9, -0.35]
[[objects]]
primitive = "cube"
scale = 1.0
translate = [0.0, 0.5, 0.0]
material = {{ color = [1.0, 0.0, 0.0] }}
[[objects]]
primitive = "plane"
scale = 8.0
material = {{ color = [0.5, 0.5, 0.5] }}
"#
            )
        };
        let ray = common::render(&common::scene(&toml("ray")));
        let map = common::render(&common::scene(&toml("map")));
        let unlit = ray.layer(Aov::Unlit).unwrap();
        let (w, h) = (ray.width as i32, ray.height as i32);
        let at = |x: i32, y: i32| (y * w + x) as usize;
        let plane = |x: i32, y: i32| unlit[at(x, y)].y > 0.25;
        let cube = |x: i32, y: i32| unlit[at(x, y)].y < 0.25 && ray.depth[at(x, y)] < 1.0;
        let (ray_shadow, map_shadow) = (
            ray.layer(Aov::Shadow).unwrap(),
            map.layer(Aov::Shadow).unwrap(),
        );
        let (mut checked, mut by_the_cube, mut lit) = (0, 0, Vec::new());
        for y in 2..h - 2 {
            for x in 2..w - 2 {
                let around = || (-2..=2).flat_map(|dy| (-2..=2).map(move |dx| (x + dx, y + dy)));
                let shadowed = plane(x, y)
                    && around()
                        .filter(|&(u, v)| plane(u, v))
                        .all(|(u, v)| ray_shadow[at(u, v)].x == 0.0);
                if !shadowed {
                    continue;
                }
                checked += 1;
                if around().any(|(u, v)| cube(u, v)) {
                    by_the_cube += 1;
                }
                if map_shadow[at(x, y)].x > 0.25 {
                    lit.push((x, y));
                }
            }
        }
        assert!(
            checked > 2000 && by_the_cube > 50,
            "{checked} checked, {by_the_cube} by the cube"
        );
        assert!(
            lit.is_empty(),
            "{filter}: {} lit pixels in the shadow, first {:?}",
            lit.len(),
            lit.first()
        );
    }
}

/// The shared meshes' folder, or a failure that says where it was looked for.
fn shared_meshes() -> std::path::PathBuf {
    common::shared_meshes().expect("the shared meshes: set PHONG_MESHES")
}

#[test]
#[ignore = "needs the shared meshes"]
fn maps_agree_with_rays_on_the_bunny_under_point_and_spot_lights() {
    let scene = on_a_plane(&shared_meshes().join("bunny.ply"), 1.0, 0.494);
    assert_agrees(&scene, Path::new("."), "bunny, point and spot");
}

#[test]
#[ignore = "needs the shared meshes"]
fn maps_agree_with_rays_on_a_self_shadowing_mesh() {
    let mut scene = on_a_plane(&shared_meshes().join("bunny_1m.ply"), 1.0, 0.494);
    // Close up, where the ears and the body shadow each other.
    scene.camera.position = [-0.3, 0.9, 1.0];
    scene.camera.target = [0.0, 0.45, 0.0];
    assert_agrees(&scene, Path::new("."), "bunny_1m, point and spot");
}

/// Maps that could need more than 4 GiB are refused with the key; fewer or smaller are not.
#[test]
fn shadow_maps_too_large_for_memory_are_refused() {
    let scene = |lights: usize, size: u32, kind: &str| {
        let mut toml = format!("[render]\nshadows = \"map\"\nshadow_map_size = {size}\n");
        for _ in 0..lights {
            toml += &format!("[[lights]]\ntype = \"{kind}\"\n");
        }
        phong::Scene::from_toml_str(&toml, Path::new("s.toml"))
    };
    // Three cube maps of 8192² are 4.5 GiB; eight directional maps of 8192² are 2 GiB.
    let err = scene(3, 8192, "point").unwrap_err().to_string();
    assert!(
        err.contains("render.shadow_map_size") && err.contains("18 shadow maps"),
        "{err}"
    );
    assert!(scene(2, 8192, "point").is_ok());
    assert!(scene(8, 8192, "directional").is_ok());
    assert!(scene(8, 4096, "point").is_ok());
}
