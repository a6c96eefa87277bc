//! The fast renderer against the plain one (`phong::reference`): on the default scene, the
//! shared meshes and random triangle soups, with 1, 4, 8 and 16 samples per pixel, coverage and
//! depth are identical and every colour of every image is within one 8-bit code.
//!
//! The one place where one code cannot hold is a step of the model itself: the specular term
//! is cut where `L·n` crosses 0 (with shininess 0 it jumps from 0 to `ks`), so where `L·n` is
//! within rounding of 0 the two renderers may land on different sides. Such pixels are found by
//! the oracle alone: the reference is rendered again with every light nudged by a tiny step
//! (2e-6 of the world's size) along each axis, and a pixel whose reference colour moves by more than one code under a
//! nudge is unstable and not compared. A test also fails if more than 1% of the covered pixels
//! are unstable, so the exclusion cannot hide a real difference.

use phong::glam::{Mat4, Vec3};
use phong::mesh::Mesh;
use phong::{
    Aov, Attenuation, Camera, Encoding, Frame, Light, LightKind, Material, RenderOptions, Renderer,
    Scene, Shading, SpecularModel, Viewport, World,
};
use proptest::prelude::*;
use std::path::Path;

const ALL: [Aov; 8] = [
    Aov::Final,
    Aov::Ambient,
    Aov::Diffuse,
    Aov::Specular,
    Aov::Unlit,
    Aov::Normal,
    Aov::Depth,
    Aov::Shadow,
];

/// The 8-bit codes of every colour image of `frame`, image by image.
fn codes(frame: &Frame, encoding: Encoding) -> Vec<Vec<u8>> {
    ALL.iter()
        .filter(|&&a| a != Aov::Depth)
        .map(|&a| frame.rgb8(a, encoding).unwrap())
        .collect()
}

/// Per pixel: whether some image's colour at it differs by more than one code.
fn far_apart(a: &[Vec<u8>], b: &[Vec<u8>], pixels: usize) -> Vec<bool> {
    let mut out = vec![false; pixels];
    for (image_a, image_b) in a.iter().zip(b) {
        for (i, (x, y)) in image_a.iter().zip(image_b).enumerate() {
            out[i / 3] |= x.abs_diff(*y) > 1;
        }
    }
    out
}

/// `world` with each light moved by `step` (directions turned by it).
fn nudged(world: &World, step: Vec3) -> World {
    let mut w = world.clone();
    for light in &mut w.lights {
        match &mut light.kind {
            LightKind::Point { position, .. } => *position += step,
            LightKind::Directional { direction } => *direction = (*direction + step).normalize(),
            LightKind::Spot {
                position,
                direction,
                ..
            } => {
                *position += step;
                *direction = (*direction + step).normalize();
            }
        }
    }
    w
}

/// Renders `world` both ways and checks them against each other (see the module docs).
fn assert_equivalent(world: &World, what: &str) {
    let options = RenderOptions {
        layers: &ALL,
        progress: None,
    };
    let (fast, _) = Renderer::new(Some(2)).unwrap().render(world, &options);
    let plain = phong::reference::render(world, &ALL);
    let pixels = (world.viewport.width * world.viewport.height) as usize;
    let depth_bits = |f: &Frame| f.depth.iter().map(|z| z.to_bits()).collect::<Vec<_>>();
    assert_eq!(depth_bits(&fast), depth_bits(&plain), "{what}: depth");
    assert_eq!(fast.rgba.len(), pixels);
    let covered = plain.depth.iter().filter(|&&z| z < 1.0).count();
    let (fast_codes, plain_codes) = (codes(&fast, world.encoding), codes(&plain, world.encoding));
    let mut unstable = vec![false; pixels];
    if world.shading == Shading::Phong {
        // Far below any change of colour a nudge makes elsewhere, far above the rounding
        // differences between the two renderers' positions and normals.
        let (lo, hi) = world.positions.iter().fold(
            (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)),
            |(lo, hi), &p| (lo.min(p), hi.max(p)),
        );
        let scale = 2e-6 * (hi - lo).length().max(1.0);
        for axis in [Vec3::X, Vec3::Y, Vec3::Z] {
            for sign in [1.0, -1.0] {
                let moved = phong::reference::render(&nudged(world, axis * sign * scale), &ALL);
                let moved = codes(&moved, world.encoding);
                for (u, far) in unstable
                    .iter_mut()
                    .zip(far_apart(&plain_codes, &moved, pixels))
                {
                    *u |= far;
                }
            }
        }
    }
    let n_unstable = unstable.iter().filter(|&&u| u).count();
    assert!(
        n_unstable * 100 <= covered.max(1),
        "{what}: {n_unstable} of {covered} covered pixels are unstable"
    );
    let apart = far_apart(&fast_codes, &plain_codes, pixels);
    let bad: Vec<usize> = (0..pixels).filter(|&i| apart[i] && !unstable[i]).collect();
    assert!(
        bad.is_empty(),
        "{what}: {} pixels differ by more than one code, first at ({}, {})",
        bad.len(),
        bad[0] % world.viewport.width as usize,
        bad[0] / world.viewport.width as usize
    );
    // The final image's bytes are the 8-bit layer's (the fast path writes them apart).
    let final_bytes = fast
        .rgba
        .iter()
        .flat_map(|w| [*w as u8, (w >> 8) as u8, (w >> 16) as u8]);
    assert!(
        final_bytes.eq(fast_codes[0].iter().copied()),
        "{what}: final image vs its layer"
    );
}

/// `scene` in every shading mode and both specular models, with each of `samples` per pixel.
fn assert_scene_equivalent(mut scene: Scene, base: &Path, what: &str, samples: &[u32]) {
    for &n in samples {
        for shading in [Shading::Phong, Shading::Gouraud, Shading::Flat] {
            for specular in [SpecularModel::Phong, SpecularModel::Blinn] {
                scene.render.shading = shading;
                scene.render.specular = specular;
                scene.render.samples = n;
                let world = scene.to_world(base).unwrap_or_else(|e| panic!("{e}"));
                assert_equivalent(&world, &format!("{what} {shading:?} {specular:?} x{n}"));
            }
        }
    }
}

#[test]
fn default_scene_matches_the_reference() {
    let mut scene = Scene::default_scene();
    scene.render.width = 320;
    scene.render.height = 180;
    // Its shadow maps (both renderers read the same maps), smaller to keep the test quick.
    scene.render.shadow_map_size = 512;
    assert_scene_equivalent(
        scene.clone(),
        Path::new("."),
        "default scene",
        &[1, 4, 8, 16],
    );
    scene.render.encoding = Encoding::Srgb;
    assert_scene_equivalent(scene, Path::new("."), "default scene, sRGB", &[1, 4]);
}

/// Exact shadows (SPEC §7, `"ray"`): the hierarchy and the fast kernels against every
/// triangle tested in turn by the plain renderer. Small spheres keep the plain one quick.
#[test]
fn ray_shadows_match_the_reference() {
    let mut scene = Scene::default_scene();
    scene.render.width = 200;
    scene.render.height = 112;
    scene.render.shadows = phong::ShadowMode::Ray;
    for object in &mut scene.objects {
        object.resolution = object.resolution.map(|_| 12).or(Some(12));
    }
    // One light casts shadows, one does not.
    scene.lights[1].shadows = false;
    assert_scene_equivalent(
        scene.clone(),
        Path::new("."),
        "default scene, ray shadows",
        &[1, 4],
    );
    scene.lights[1].shadows = true;
    assert_scene_equivalent(
        scene,
        Path::new("."),
        "default scene, ray shadows, both",
        &[1],
    );
}

/// Shadow maps (SPEC §7, `"map"`): both renderers draw the same maps and look them up at the
/// points they shade; each filter, one light casting shadows and then both.
#[test]
fn map_shadows_match_the_reference() {
    let mut scene = Scene::default_scene();
    scene.render.width = 200;
    scene.render.height = 112;
    scene.render.shadows = phong::ShadowMode::Map;
    scene.render.shadow_map_size = 300;
    for filter in [phong::ShadowFilter::Pcf, phong::ShadowFilter::Hard] {
        scene.render.shadow_filter = filter;
        scene.lights[1].shadows = false;
        let what = format!("default scene, {filter:?} map shadows");
        assert_scene_equivalent(scene.clone(), Path::new("."), &what, &[1, 4]);
        scene.lights[1].shadows = true;
        assert_scene_equivalent(
            scene.clone(),
            Path::new("."),
            &format!("{what}, both"),
            &[1],
        );
    }
}

#[test]
fn test_scenes_match_the_reference() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes");
    for name in ["lights", "inside", "textured"] {
        let scene =
            Scene::load(&dir.join(format!("{name}.toml"))).unwrap_or_else(|e| panic!("{e}"));
        assert_scene_equivalent(scene, &dir, name, &[1, 4]);
    }
}

/// How bench/scenes/*.toml name the shared meshes folder (relative to the scene file).
const SHARED_FROM_BENCH: &str = "../../../shared/meshes/";

#[test]
#[ignore = "needs the shared meshes"]
fn shared_meshes_match_the_reference() {
    phong_testdata::shared_meshes();
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../bench/scenes");
    for name in ["bunny_close", "bunny_framed", "teapot", "bunny_1m_framed"] {
        let mut scene =
            Scene::load(&dir.join(format!("{name}.toml"))).unwrap_or_else(|e| panic!("{e}"));
        scene.render.width = 480;
        scene.render.height = 270;
        // The bench scenes name the shared meshes by their place beside a checkout; the test
        // takes them from wherever the one helper finds them ($PHONG_MESHES included).
        for o in &mut scene.objects {
            let found = (o.mesh.as_deref())
                .and_then(|m| m.strip_prefix(SHARED_FROM_BENCH))
                .map(|file| phong_testdata::shared_mesh(file).display().to_string());
            if found.is_some() {
                o.mesh = found;
            }
        }
        assert_scene_equivalent(scene, &dir, name, &[1, 4]);
    }
}

/// A small deterministic generator for the soups.
struct Rng(u64);

impl Rng {
    fn unit(&mut self) -> f32 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 40) as f32 / (1u64 << 24) as f32
    }
    fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.unit()
    }
    fn vec(&mut self, lo: f32, hi: f32) -> Vec3 {
        Vec3::new(self.range(lo, hi), self.range(lo, hi), self.range(lo, hi))
    }
    fn pick<T: Copy>(&mut self, items: &[T]) -> T {
        items[(self.unit() * items.len() as f32) as usize % items.len()]
    }
}

fn random_light(r: &mut Rng) -> Light {
    let attenuation = match r.pick(&[0, 1, 2, 3]) {
        0 => Attenuation::Window {
            radius: r.range(2.0, 9.0),
        },
        1 => Attenuation::InverseSquare,
        2 => Attenuation::Quadratic {
            constant: r.range(0.2, 1.0),
            linear: r.range(0.0, 0.5),
            quadratic: r.range(0.0, 0.3),
        },
        _ => Attenuation::None,
    };
    let position = r.vec(-3.0, 3.0) + Vec3::new(0.0, 0.0, 1.0);
    let direction = (r.vec(-1.0, 1.0) - Vec3::new(0.0, 0.0, 0.5)).normalize();
    let kind = match r.pick(&[0, 1, 2]) {
        0 => LightKind::Point {
            position,
            attenuation,
        },
        1 => LightKind::Directional { direction },
        _ => {
            let outer = r.range(10.0, 60.0);
            let inner = outer * r.range(0.2, 0.9);
            LightKind::Spot {
                position,
                direction: (-position).normalize(),
                cos_inner: inner.to_radians().cos(),
                cos_outer: outer.to_radians().cos(),
                attenuation,
            }
        }
    };
    Light {
        kind,
        radiance: r.vec(0.2, 1.0),
    }
}

fn random_material(r: &mut Rng) -> Material {
    let color = r.vec(0.0, 1.0);
    Material {
        color,
        ambient_color: if r.unit() < 0.5 {
            color
        } else {
            r.vec(0.0, 1.0)
        },
        specular_color: r.vec(0.5, 1.0),
        ka: r.unit(),
        kd: r.unit(),
        ks: r.unit(),
        shininess: r.pick(&[0.0, 1.0, 5.0, 32.0, 7.3, 100.0, 64.0, 65.0]),
        ..Material::default()
    }
}

/// A mesh of random triangles in front of (and around, and behind) the eye at z = 3: some
/// large, some slivers, some crossing the near plane, either winding, plus a bumpy grid whose
/// triangles share edges.
fn random_soup(r: &mut Rng) -> Mesh {
    let mut positions = Vec::new();
    let mut indices = Vec::new();
    for _ in 0..(r.unit() * 12.0) as usize + 2 {
        let a = r.vec(-2.5, 2.5) + Vec3::new(0.0, 0.0, r.range(-2.0, 2.0));
        let b = a + r.vec(-2.0, 2.0);
        let c = match r.pick(&[0, 1, 2]) {
            0 => (a + b) * 0.5 + r.vec(-1e-3, 1e-3), // a sliver
            1 => a + r.vec(-2.0, 2.0) + Vec3::new(0.0, 0.0, 3.0), // towards and past the eye
            _ => a + r.vec(-2.0, 2.0),
        };
        let base = positions.len() as u32;
        positions.extend([a, b, c]);
        indices.push([base, base + 1, base + 2]);
    }
    let n = 6;
    let base = positions.len() as u32;
    let (origin, size) = (r.vec(-2.0, 0.0), r.range(1.0, 3.0));
    for j in 0..=n {
        for i in 0..=n {
            let p = Vec3::new(i as f32, j as f32, 0.0) * size / n as f32;
            positions.push(origin + p + Vec3::new(0.0, 0.0, r.range(-0.3, 0.3)));
        }
    }
    for j in 0..n {
        for i in 0..n {
            let v = |di: u32, dj: u32| base + (j + dj) * (n + 1) + i + di;
            indices.push([v(0, 0), v(1, 0), v(1, 1)]);
            indices.push([v(0, 0), v(1, 1), v(0, 1)]);
        }
    }
    for tri in &mut indices {
        if r.unit() < 0.3 {
            tri.swap(1, 2);
        }
    }
    let normals = if r.unit() < 0.3 {
        (0..positions.len()).map(|_| r.vec(-1.0, 1.0)).collect()
    } else {
        Vec::new()
    };
    Mesh {
        positions,
        normals,
        indices,
        ..Default::default()
    }
}

fn random_world(seed: u64) -> World {
    let mut r = Rng(seed);
    let viewport = Viewport {
        width: 60 + (r.unit() * 80.0) as u32,
        height: 40 + (r.unit() * 60.0) as u32,
    };
    let camera = Camera {
        position: Vec3::new(0.0, 0.0, 3.0),
        target: r.vec(-0.5, 0.5),
        up: Vec3::Y,
        fov_y: r.range(30.0, 90.0),
        near: r.range(0.2, 1.0),
        far: r.range(8.0, 30.0),
    };
    let mut world = World::new(viewport, camera);
    world.shading = r.pick(&[Shading::Phong, Shading::Gouraud, Shading::Flat]);
    world.specular = r.pick(&[SpecularModel::Phong, SpecularModel::Blinn]);
    world.encoding = r.pick(&[Encoding::Linear, Encoding::Srgb]);
    world.samples = phong::Samples::standard(r.pick(&[1, 1, 4, 8, 16])).unwrap();
    world.background = r.vec(0.0, 1.0);
    world.ambient = r.vec(0.0, 0.4);
    world.lights = (0..1 + (r.unit() * 4.0) as usize)
        .map(|_| random_light(&mut r))
        .collect();
    for _ in 0..1 + (r.unit() * 3.0) as usize {
        let soup = random_soup(&mut r);
        let material = random_material(&mut r);
        world.add_mesh(&soup, Mat4::IDENTITY, material);
    }
    world
}

proptest! {
    // Fixed seeds: the same soups on every run (a failure names its seed).
    #![proptest_config(ProptestConfig {
        cases: 96,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x0050_4f4e_4721),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]
    #[test]
    fn random_soups_match_the_reference(seed in any::<u64>()) {
        let world = random_world(seed);
        assert_equivalent(&world, &format!("soup {seed}"));
    }
}

/// A soup (found by a random run) with many pixels near the steps of the model.
#[test]
fn soup_with_many_unstable_pixels_matches_the_reference() {
    assert_equivalent(
        &random_world(17056570813243530191),
        "soup 17056570813243530191",
    );
}
