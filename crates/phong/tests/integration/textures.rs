//! Materials and textures from mesh files and scenes (SPEC §6): the unlit image reproduces a
//! texture texel for texel, per-face materials keep their faces, the scene's keys replace the
//! file's key by key, and what cannot be found is named.

use crate::common::{pixel, render};
use phong::mesh::{load_mesh, save_mesh};
use phong::scene::Scene;
use phong::texture::{TextureImage, encode_png};
use phong::{Aov, Encoding, RenderOptions, Renderer};
use std::path::Path;

/// A scene showing the plane, turned to face the camera, exactly filling a `side × side` image
/// (90° field of view at distance 1), white and unlit but for its texture.
fn facing_plane(side: u32, texture_file: &str, encoding: &str) -> String {
    format!(
        "[render]\nwidth = {side}\nheight = {side}\nencoding = \"{encoding}\"\n\
         [camera]\nposition = [0.0, 0.0, 1.0]\ntarget = [0.0, 0.0, 0.0]\nfov_y = 90.0\n\
         near = 0.5\nfar = 2.0\n\
         [[objects]]\nprimitive = \"plane\"\nrotate = [90.0, 0.0, 0.0]\n\
         [objects.material]\ncolor = [1.0, 1.0, 1.0]\ntexture = \"{texture_file}\"\n"
    )
}

/// One texel a pixel, texel centres on pixel centres: level 0 at its texels, in both
/// encodings (sRGB texels are decoded, then the image encoded again).
#[test]
fn the_unlit_image_reproduces_the_texture() {
    let dir = tempfile::tempdir().unwrap();
    let side = 64;
    let image = TextureImage::from_fn("test", side, side, |i, j| {
        [(i * 4) as u8, (j * 4) as u8, ((i ^ j) * 3) as u8]
    });
    std::fs::write(dir.path().join("t.png"), encode_png(&image)).unwrap();
    for encoding in ["linear", "srgb"] {
        let text = facing_plane(side, "t.png", encoding);
        let scene = Scene::from_toml_str(&text, &dir.path().join("s.toml")).unwrap();
        let world = scene.to_world(dir.path()).unwrap();
        let options = RenderOptions {
            layers: &[Aov::Unlit],
            progress: None,
        };
        let (frame, _) = Renderer::new(Some(2)).unwrap().render(&world, &options);
        let enc = if encoding == "srgb" {
            Encoding::Srgb
        } else {
            Encoding::Linear
        };
        let rgb = frame.rgb8(Aov::Unlit, enc).unwrap();
        let mut wrong = 0;
        for y in 0..side {
            for x in 0..side {
                let at = ((y * side + x) * 3) as usize;
                // Image row 0 is the top, texture row 0 the bottom.
                let want = image.texels[((side - 1 - y) * side + x) as usize];
                wrong += usize::from(rgb[at..at + 3] != want);
            }
        }
        assert_eq!(
            wrong, 0,
            "{encoding}: {wrong} pixels differ from their texel"
        );
    }
}

/// Two quads side by side, the left red and the right blue by their MTL entries, with a
/// third face (at the bottom) of no material.
fn two_material_obj(dir: &Path) -> std::path::PathBuf {
    let obj = "mtllib two.mtl\n\
               v -1 -1 0\nv 0 -1 0\nv 0 1 0\nv -1 1 0\nv 1 -1 0\nv 1 1 0\n\
               usemtl red\nf 1 2 3\nf 1 3 4\nusemtl blue\nf 2 5 6\nf 2 6 3\n";
    let mtl = "newmtl red # a comment\nKd 0.9 0.1 0.1\nillum 1\nnewmtl blue\nKd 0.1 0.1 0.9\n";
    std::fs::write(dir.join("two.obj"), obj).unwrap();
    std::fs::write(dir.join("two.mtl"), mtl).unwrap();
    dir.join("two.obj")
}

fn two_material_scene(dir: &Path, material: &str) -> Scene {
    let obj = two_material_obj(dir);
    let text = format!(
        "[render]\nwidth = 40\nheight = 20\n[camera]\nposition = [0.0, 0.0, 1.0]\n\
         target = [0.0, 0.0, 0.0]\nfov_y = 90.0\nnear = 0.5\nfar = 2.0\n\
         [[objects]]\nmesh = \"{}\"\nscale = [2.0, 1.0, 1.0]\n{material}",
        obj.display()
    );
    Scene::from_toml_str(&text, &dir.join("s.toml")).unwrap()
}

#[test]
fn each_face_keeps_its_file_material_and_the_scene_replaces_keys_it_gives() {
    let dir = tempfile::tempdir().unwrap();
    let unlit = |scene: &Scene| {
        let frame = render(scene);
        (
            pixel(&frame, Aov::Unlit, 5, 10),
            pixel(&frame, Aov::Unlit, 35, 10),
        )
    };
    let (left, right) = unlit(&two_material_scene(dir.path(), ""));
    assert_eq!((left, right), ([230, 26, 26], [26, 26, 230]));
    // A key the scene gives replaces it on every face; the others keep the file's.
    let scene = two_material_scene(dir.path(), "[objects.material]\nshininess = 5.0\n");
    assert_eq!(unlit(&scene), ([230, 26, 26], [26, 26, 230]));
    let world = scene.to_world(dir.path()).unwrap();
    let used: Vec<_> = world
        .triangle_material
        .iter()
        .map(|&m| world.materials[m as usize])
        .collect();
    assert!(used.iter().all(|m| m.shininess == 5.0));
    // `illum 1`: no specular on red; blue (no Ks) has none either.
    assert!(used.iter().all(|m| m.ks == 0.0));
    let scene = two_material_scene(dir.path(), "[objects.material]\ncolor = [0.0, 1.0, 0.0]\n");
    assert_eq!(unlit(&scene), ([0, 255, 0], [0, 255, 0]));
}

#[test]
fn a_missing_scene_texture_names_the_scene_line_and_key() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.toml");
    let text = facing_plane(8, "nowhere.png", "linear");
    std::fs::write(&path, &text).unwrap();
    let scene = Scene::load(&path).unwrap();
    let err = scene.to_world(dir.path()).unwrap_err().to_string();
    let line = text.lines().position(|l| l.starts_with("texture")).unwrap() + 1;
    assert!(
        err.starts_with(&format!("{}:{line}:", path.display())),
        "{err}"
    );
    assert!(err.contains("objects[0].material.texture: "), "{err}");
    assert!(err.contains("nowhere.png"), "{err}");
    // A missing mesh too.
    let text = "[[objects]]\nmesh = \"gone.obj\"\n";
    std::fs::write(&path, text).unwrap();
    let err = Scene::load(&path)
        .unwrap()
        .to_world(dir.path())
        .unwrap_err()
        .to_string();
    assert!(err.starts_with(&format!("{}:2:", path.display())), "{err}");
    assert!(
        err.contains("objects[0].mesh: ") && err.contains("does not exist"),
        "{err}"
    );
}

/// Spot through GLB (its texture embedded as PNG) and back shows the same unlit image as from
/// its OBJ and MTL (glTF's core material has no `ks`, so the lit images differ by SPEC §6).
#[test]
fn spot_renders_the_same_from_obj_and_from_glb() {
    let assets = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/meshes/spot");
    let obj = assets.join("spot_triangulated.obj");
    let loaded = load_mesh(&obj).unwrap();
    assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
    let mesh = loaded.mesh;
    assert_eq!(mesh.indices.len(), 5856);
    assert_eq!(mesh.materials.len(), 1);
    let texture = mesh.materials[0].texture.as_ref().expect("map_Kd");
    assert_eq!((texture.image.width, texture.image.height), (1024, 1024));
    let dir = tempfile::tempdir().unwrap();
    let glb = dir.path().join("spot.glb");
    save_mesh(&glb, &mesh).unwrap();
    let back = load_mesh(&glb).unwrap().mesh;
    assert_eq!(back.positions, mesh.positions);
    assert_eq!(back.indices, mesh.indices);
    assert_eq!(
        back.materials[0].texture.as_ref().unwrap().image.texels,
        texture.image.texels
    );
    let draw = |path: &Path| {
        let text = format!(
            "[render]\nwidth = 96\nheight = 96\nsamples = 4\n[camera]\nposition = [0.0, 0.3, 2.5]\n\
             [[lights]]\nposition = [1.0, 2.0, 3.0]\n[[objects]]\nmesh = \"{}\"\n",
            path.display()
        );
        let frame = render(&Scene::from_toml_str(&text, Path::new("s.toml")).unwrap());
        frame.rgb8(Aov::Unlit, Encoding::Linear).unwrap()
    };
    // glTF's v runs downwards: 1 − (1 − v) is v to within an ulp, not always bit for bit.
    for (a, b) in back.uvs.iter().zip(&mesh.uvs) {
        assert!((*a - *b).abs().max_element() <= 1e-7, "{a} {b}");
    }
    let (from_obj, from_glb) = (draw(&obj), draw(&glb));
    let differ = from_obj
        .iter()
        .zip(&from_glb)
        .filter(|(a, b)| a != b)
        .count();
    let far = from_obj
        .iter()
        .zip(&from_glb)
        .filter(|(a, b)| a.abs_diff(**b) > 1)
        .count();
    assert!(
        far == 0 && differ * 1000 <= from_obj.len(),
        "{differ} bytes differ, {far} by more than 1"
    );
    assert!(
        from_obj.iter().any(|&c| c > 200),
        "the texture's white shows"
    );
}
