//! Scene files: the JSON form round-trips, a mesh used twice is loaded once, transforms place
//! objects, and every out-of-range value is an error that names the file, line and key.

use phong::scene::{MeshCache, Scene};
use std::path::{Path, PathBuf};

fn assets() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/meshes")
}

#[test]
fn toml_to_json_to_toml_gives_an_equal_scene() {
    let mut scene = Scene::default_scene();
    // Exercise every optional key too.
    let toml = r#"
[render]
shading = "gouraud"
specular = "blinn"
encoding = "srgb"
[[lights]]
type = "spot"
position = [1.0, 2.0, 3.0]
direction = [0.0, -1.0, 0.0]
inner_angle = 12.5
outer_angle = 40.0
attenuation = { model = "quadratic", constant = 1.0, linear = 0.25, quadratic = 0.125 }
[[lights]]
type = "directional"
direction = [1.0, -1.0, 0.0]
[[objects]]
mesh = "bunny_lowres.obj"
scale = [1.0, 2.0, 3.0]
rotate = [10.0, 20.0, 30.0]
[objects.material]
ambient_color = [0.1, 0.2, 0.3]
specular_color = [0.9, 0.8, 0.7]
"#;
    for s in [
        scene.clone(),
        Scene::from_toml_str(toml, Path::new("t.toml")).unwrap(),
    ] {
        let json = s.to_json_string();
        let back = Scene::from_json_str(&json, Path::new("t.json")).unwrap();
        assert_eq!(back, s);
        let again = Scene::from_toml_str(&back.to_toml_string(), Path::new("t.toml")).unwrap();
        assert_eq!(again, s);
    }
    scene.render.width = 7;
    assert_ne!(
        Scene::from_json_str(&Scene::default_scene().to_json_string(), Path::new("x")).unwrap(),
        scene
    );
}

#[test]
fn the_same_mesh_twice_is_loaded_once() {
    let text = "[[objects]]\nmesh = \"bunny_lowres.obj\"\n[[objects]]\nmesh = \"bunny_lowres.obj\"\ntranslate = [20.0, 0.0, 0.0]\n";
    let scene = Scene::from_toml_str(text, Path::new("s.toml")).unwrap();
    let mut cache = MeshCache::new();
    let world = scene.to_world_cached(&assets(), &mut cache).unwrap();
    assert_eq!(cache.len(), 1);
    assert_eq!(world.triangles.len(), 2 * 3674);
    // The second copy is translated by 20 along x.
    let n = world.positions.len() / 2;
    let d = world.positions[n] - world.positions[0];
    assert!(
        (d - phong::glam::Vec3::new(20.0, 0.0, 0.0)).length() < 1e-4,
        "{d:?}"
    );
}

#[test]
fn transforms_apply_scale_then_rotate_then_translate() {
    let text = "[[objects]]\nprimitive = \"cube\"\nscale = [2.0, 1.0, 1.0]\nrotate = [0.0, 90.0, 0.0]\ntranslate = [0.0, 5.0, 0.0]\n";
    let scene = Scene::from_toml_str(text, Path::new("s.toml")).unwrap();
    let world = scene.to_world(Path::new(".")).unwrap();
    let (lo, hi) = world.positions.iter().fold(
        (
            phong::glam::Vec3::splat(f32::MAX),
            phong::glam::Vec3::splat(f32::MIN),
        ),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    );
    // x-extent 2 becomes the z-extent after 90° about y; then lifted by 5.
    assert!(
        (hi - phong::glam::Vec3::new(1.0, 6.0, 2.0)).length() < 1e-5,
        "{hi:?}"
    );
    assert!(
        (lo - phong::glam::Vec3::new(-1.0, 4.0, -2.0)).length() < 1e-5,
        "{lo:?}"
    );
}

fn error_of(text: &str) -> String {
    Scene::from_toml_str(text, Path::new("scene.toml"))
        .unwrap_err()
        .to_string()
}

#[test]
fn every_out_of_range_value_names_file_line_and_key() {
    let cases = [
        (
            "[[objects]]\nprimitive = \"sphere\"\n[objects.material]\nka = -0.1\n",
            "scene.toml:4:1: objects[0].material.ka must be in [0, 1], got -0.1",
        ),
        (
            "[[objects]]\nprimitive = \"sphere\"\n[objects.material]\nkd = 2.0\n",
            "scene.toml:4:1: objects[0].material.kd must be in [0, 1], got 2",
        ),
        (
            "[[objects]]\nprimitive = \"sphere\"\n[objects.material]\nshininess = -3.0\n",
            "scene.toml:4:1: objects[0].material.shininess must be >= 0, got -3",
        ),
        (
            "[[lights]]\nattenuation = { model = \"window\", radius = 0.0 }\n",
            "scene.toml:2:35: lights[0].attenuation.radius must be > 0, got 0",
        ),
        (
            "[render]\nwidth = 0\n",
            "scene.toml:2:1: render.width must be in [1, 16384], got 0",
        ),
        (
            "[render]\nheight = 16385\n",
            "scene.toml:2:1: render.height must be in [1, 16384], got 16385",
        ),
        (
            "[camera]\nnear = 0.0\n",
            "scene.toml:2:1: camera.near must be > 0, got 0",
        ),
        (
            "[camera]\nnear = 2.0\nfar = 2.0\n",
            "scene.toml:3:1: camera.far must be > camera.near (2), got 2",
        ),
        (
            "[camera]\nfov_y = 180.0\n",
            "scene.toml:2:1: camera.fov_y must be in (0, 180), got 180",
        ),
        (
            "[camera]\nfov_y = 0.0\n",
            "scene.toml:2:1: camera.fov_y must be in (0, 180), got 0",
        ),
        (
            "[camera]\nposition = [nan, 0.0, 1.0]\n",
            "scene.toml:2:1: camera.position must have finite components",
        ),
        (
            "[ambient]\nintensity = inf\n",
            "scene.toml:2:1: ambient.intensity must be a finite number, got inf",
        ),
        (
            "[[lights]]\ntype = \"directional\"\nposition = [0.0, 1.0, 0.0]\n",
            "scene.toml:3:1: lights[0].position does not apply to a directional light",
        ),
        (
            "[[objects]]\nprimitive = \"sphere\"\nmesh = \"a.obj\"\n",
            "scene.toml:1:1: objects[0] sets both mesh and primitive",
        ),
        (
            "[[objects]]\nprimitive = \"cone\"\n",
            "scene.toml:2:13: objects[0].primitive: unknown variant `cone`, expected one of `sphere`",
        ),
        (
            "[render]\nwidth = \"wide\"\n",
            "scene.toml:2:9: render.width: invalid type: string \"wide\", expected u32",
        ),
        (
            "[materail]\n",
            "scene.toml:1:2: materail: unknown field `materail`, expected one of `render`",
        ),
    ];
    for (text, want) in cases {
        let got = error_of(text);
        assert!(
            got.starts_with(want),
            "for\n{text}\nwant: {want}\n got: {got}"
        );
    }
}

#[test]
fn json_errors_name_line_and_column() {
    let err = Scene::from_json_str("{\n  \"render\": { \"width\": -1 }\n}", Path::new("s.json"))
        .unwrap_err();
    assert_eq!(
        (err.line, err.file.as_path()),
        (Some(2), Path::new("s.json"))
    );
    // The key path, like TOML's, and the position said once.
    assert_eq!(
        err.to_string(),
        "s.json:2:25: render.width: invalid value: integer `-1`, expected u32"
    );
    let typo = "{\"objects\": [{\"primitive\": \"sphere\", \"material\": {\"colr\": [1, 0, 0]}}]}";
    let err = Scene::from_json_str(typo, Path::new("s.json"))
        .unwrap_err()
        .to_string();
    assert!(err.starts_with("s.json:1:"), "{err}");
    assert!(
        err.contains(": objects[0].material.colr: unknown field `colr`"),
        "{err}"
    );
    assert!(!err.contains("at line"), "{err}");
    let err = Scene::from_json_str("{\"camera\": {\"near\": 0}}", Path::new("s.json")).unwrap_err();
    assert!(err.to_string().contains("camera.near must be > 0"), "{err}");
}

#[test]
fn non_utf8_scene_is_an_error_with_its_line() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.toml");
    std::fs::write(&path, b"[render]\nwidth = 10\n# caf\xe9\n").unwrap();
    let err = Scene::load(&path).unwrap_err();
    assert_eq!(err.line, Some(3));
    assert!(err.message.contains("not valid UTF-8"), "{err}");
}

#[test]
fn degenerate_triangles_are_skipped_and_counted() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("m.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\nf 1 2 3\nf 1 2 4\n",
    )
    .unwrap();
    let scene =
        Scene::from_toml_str("[[objects]]\nmesh = \"m.obj\"\n", Path::new("s.toml")).unwrap();
    let world = scene.to_world(dir.path()).unwrap();
    let (_, stats) = phong::render(&world, &phong::RenderOptions::default());
    assert_eq!((stats.triangles_in, stats.triangles_degenerate), (2, 1));
}

#[test]
fn the_documented_example_scene_parses() {
    let doc = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/scene-format.md"),
    )
    .unwrap();
    let start = doc.find("## Example").unwrap();
    let block = &doc[start..];
    let toml = &block[block.find("```toml\n").unwrap() + 8..];
    let toml = &toml[..toml.find("```").unwrap()];
    let scene =
        Scene::from_toml_str(toml, Path::new("example.toml")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((scene.lights.len(), scene.objects.len()), (2, 2));
}

mod fuzzish {
    //! The scene parser on mutated and random text, bounded: no input panics.
    use phong::scene::Scene;
    use proptest::prelude::*;
    use std::path::Path;

    fn mutate(text: &str, at: usize, cut: usize, insert: &str) -> String {
        let chars: Vec<char> = text.chars().collect();
        let at = at % (chars.len() + 1);
        let end = (at + cut).min(chars.len());
        chars[..at]
            .iter()
            .chain(insert.chars().collect::<Vec<_>>().iter())
            .chain(&chars[end..])
            .collect()
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]
        #[test]
        fn mutated_default_scene_never_panics(at in 0usize..4000, cut in 0usize..40, insert in "[-=\\[\\]{}\",.a-z0-9 \n]{0,12}") {
            let base = Scene::default_scene().to_toml_string();
            let text = mutate(&base, at, cut, &insert);
            if let Ok(scene) = Scene::from_toml_str(&text, Path::new("m.toml")) {
                prop_assert!(scene.validate().is_ok());
            }
            let json = mutate(&Scene::default_scene().to_json_string(), at, cut, &insert);
            let _ = Scene::from_json_str(&json, Path::new("m.json"));
        }

        #[test]
        fn random_text_never_panics(text in "\\PC{0,200}") {
            let _ = Scene::from_toml_str(&text, Path::new("r.toml"));
            let _ = Scene::from_json_str(&text, Path::new("r.json"));
        }
    }
}

#[test]
fn objects_can_be_simplified_by_ratio_or_count() {
    for (spec, want) in [("0.1", 367usize), ("{ triangles = 500 }", 500)] {
        let text = format!("[[objects]]\nmesh = \"bunny_lowres.ply\"\nsimplify = {spec}\n");
        let scene = Scene::from_toml_str(&text, Path::new("s.toml")).unwrap();
        let world = scene.to_world(&assets()).unwrap();
        let got = world.triangles.len() + world.degenerate_triangles;
        assert!(
            got.abs_diff(want) <= want / 100 + 1,
            "{spec}: {got} triangles"
        );
    }
    let err = Scene::from_toml_str(
        "[[objects]]\nprimitive = \"sphere\"\nsimplify = 0.0\n",
        Path::new("s.toml"),
    )
    .unwrap_err();
    assert_eq!(
        err.to_string(),
        "s.toml:3:1: objects[0].simplify must be in (0, 1], got 0"
    );
}
