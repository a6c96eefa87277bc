//! The built `phong` binary end to end: default render, scene round trip, per-term images,
//! `--mesh`, `--stats`, `--help`, and errors with a non-zero exit and no output file.

use std::path::{Path, PathBuf};
mod common;

use common::{phong, text};
use std::process::Command;

fn assets() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/meshes")
}

fn png_size(path: &Path) -> (u32, u32) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let info = decoder.read_info().unwrap();
    (info.info().width, info.info().height)
}

#[test]
fn render_without_arguments_writes_default_scene() {
    let dir = tempfile::tempdir().unwrap();
    let out = phong(dir.path(), &["render"]);
    assert!(out.status.success(), "{}", text(&out));
    assert!(text(&out).contains("wrote phong.png"), "{}", text(&out));
    assert_eq!(png_size(&dir.path().join("phong.png")), (960, 540));
}

#[test]
fn printed_default_scene_renders_the_same_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let toml = phong(dir.path(), &["scene", "--default"]);
    assert!(toml.status.success());
    std::fs::write(dir.path().join("default.toml"), &toml.stdout).unwrap();
    let a = phong(dir.path(), &["render", "-o", "a.png"]);
    let b = phong(dir.path(), &["render", "default.toml", "-o", "b.png"]);
    assert!(
        a.status.success() && b.status.success(),
        "{}{}",
        text(&a),
        text(&b)
    );
    let (a, b) = (
        std::fs::read(dir.path().join("a.png")).unwrap(),
        std::fs::read(dir.path().join("b.png")).unwrap(),
    );
    assert!(a == b, "the printed default scene renders differently");
}

#[test]
fn aov_all_writes_every_term_beside_the_output() {
    let dir = tempfile::tempdir().unwrap();
    let out = phong(
        dir.path(),
        &[
            "render", "-o", "out.png", "--width", "64", "--height", "40", "--aov", "all",
        ],
    );
    assert!(out.status.success(), "{}", text(&out));
    for term in [
        "ambient", "diffuse", "specular", "unlit", "normal", "depth", "shadow",
    ] {
        let path = dir.path().join(format!("out.{term}.png"));
        assert_eq!(png_size(&path), (64, 40), "{term}");
    }
    let depth = png::Decoder::new(std::fs::File::open(dir.path().join("out.depth.png")).unwrap());
    let info = depth.read_info().unwrap();
    assert_eq!(info.info().bit_depth, png::BitDepth::Sixteen);
    assert_eq!(info.info().color_type, png::ColorType::Grayscale);
}

#[test]
fn same_bytes_for_one_and_two_threads_from_the_cli() {
    let dir = tempfile::tempdir().unwrap();
    for (threads, name) in [("1", "t1.png"), ("2", "t2.png")] {
        let out = phong(
            dir.path(),
            &[
                "render",
                "--threads",
                threads,
                "-o",
                name,
                "--shading",
                "gouraud",
            ],
        );
        assert!(out.status.success(), "{}", text(&out));
    }
    assert!(
        std::fs::read(dir.path().join("t1.png")).unwrap()
            == std::fs::read(dir.path().join("t2.png")).unwrap()
    );
}

#[test]
fn mesh_flag_frames_a_mesh_and_stats_are_printed() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = assets().join("bunny_lowres.obj");
    let out = phong(
        dir.path(),
        &[
            "render",
            "--mesh",
            mesh.to_str().unwrap(),
            "-o",
            "bunny.png",
            "--width",
            "160",
            "--height",
            "120",
            "--stats",
        ],
    );
    let log = text(&out);
    assert!(out.status.success(), "{log}");
    for key in [
        "triangles in:          3674",
        "triangles after clip:",
        "fragments shaded:",
        "time (ms): vertex",
    ] {
        assert!(log.contains(key), "missing '{key}' in:\n{log}");
    }
    // The automatic camera frames the mesh: a good part of the image is covered but not all.
    let decoder = png::Decoder::new(std::fs::File::open(dir.path().join("bunny.png")).unwrap());
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    reader.next_frame(&mut buf).unwrap();
    let lit = buf.chunks(3).filter(|p| p.iter().any(|&c| c > 0)).count();
    let share = lit as f64 / (160.0 * 120.0);
    assert!((0.05..0.8).contains(&share), "covered share {share}");
}

#[test]
fn help_documents_every_flag_and_default() {
    let dir = tempfile::tempdir().unwrap();
    let out = phong(dir.path(), &["render", "--help"]);
    let help = text(&out);
    for flag in [
        "--mesh",
        "--output",
        "--width",
        "--height",
        "--shading",
        "--specular",
        "--aov",
        "--threads",
        "--stats",
        "phong.png",
    ] {
        assert!(help.contains(flag), "--help lacks {flag}:\n{help}");
    }
}

/// Runs a failing command and checks the message and that no image was written.
fn assert_fails(args: &[&str], scene: Option<&str>, expect: &str) {
    let dir = tempfile::tempdir().unwrap();
    if let Some(toml) = scene {
        std::fs::write(dir.path().join("scene.toml"), toml).unwrap();
    }
    let out = phong(dir.path(), args);
    let log = text(&out);
    assert!(!out.status.success(), "{args:?} should fail:\n{log}");
    assert!(
        log.contains(expect),
        "{args:?}: expected '{expect}' in:\n{log}"
    );
    assert!(!log.contains("panicked"), "{log}");
    let pngs = std::fs::read_dir(dir.path())
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .path()
                .extension()
                .is_some_and(|x| x == "png")
        })
        .count();
    assert_eq!(pngs, 0, "{args:?} left an image behind");
}

#[test]
fn bad_input_fails_with_a_clear_message() {
    assert_fails(
        &["render", "--width", "0"],
        None,
        "--width must be in [1, 16384], got 0",
    );
    assert_fails(
        &["render", "--height", "20000"],
        None,
        "--height must be in [1, 16384], got 20000",
    );
    // Negative values, in both spellings, get the range (not clap's "unexpected argument").
    assert_fails(
        &["render", "--width", "-100"],
        None,
        "--width must be in [1, 16384], got -100",
    );
    assert_fails(
        &["render", "--width=-100"],
        None,
        "--width must be in [1, 16384], got -100",
    );
    assert_fails(
        &["render", "--samples", "-3"],
        None,
        "--samples must be 1, 4, 8 or 16, got -3",
    );
    assert_fails(
        &["render", "-o", "out.jpg"],
        None,
        "out.jpg: phong writes PNG images; give the output a .png name",
    );
    assert_fails(
        &["render", "missing.toml"],
        None,
        "missing.toml: cannot read the scene",
    );
    assert_fails(
        &["render", "--aov", "glossy"],
        None,
        "unknown image 'glossy'",
    );
    assert_fails(
        &["render", "--threads", "0"],
        None,
        "--threads: must be at least 1",
    );
    assert_fails(
        &["render", "scene.toml"],
        Some("[camera]\nfov_y = 45.0\nfovy = 30.0\n"),
        "scene.toml:3:1: camera.fovy: unknown field `fovy`",
    );
    assert_fails(
        &["render", "scene.toml"],
        Some(
            "[[lights]]\ntype = \"point\"\n\n[[lights]]\nattenuation = { model = \"window\", radius = -2.0 }\n",
        ),
        "scene.toml:5:35: lights[1].attenuation.radius must be > 0, got -2",
    );
    assert_fails(
        &["render", "scene.toml"],
        Some("[[objects]]\nprimitive = \"sphere\"\n[objects.material]\nks = 1.5\n"),
        "scene.toml:4:1: objects[0].material.ks must be in [0, 1], got 1.5",
    );
    assert_fails(
        &["render", "scene.toml"],
        Some("[camera]\nnear = 5.0\nfar = 1.0\n"),
        "scene.toml:3:1: camera.far must be > camera.near (5), got 1",
    );
    assert_fails(
        &["render", "scene.toml"],
        Some("[[objects]]\nmesh = \"nowhere.obj\"\n"),
        "nowhere.obj",
    );
    let teapot = assets().join("teapot.obj");
    let teapot = teapot.to_str().unwrap().replace('\\', "/");
    assert_fails(
        &["render", "scene.toml"],
        Some(&format!(
            "[[objects]]\nmesh = \"{teapot}\"\nnormals = \"file\"\n"
        )),
        "objects[0].normals = \"file\"",
    );
    assert_fails(
        &["render", "scene.toml"],
        Some("[[objects]]\nprimitive = \"cube\"\ncrease_angle = 200.0\n"),
        "objects[0].crease_angle must be in [0, 180], got 200",
    );
    assert_fails(
        &["render", "--samples", "3"],
        None,
        "--samples must be 1, 4, 8 or 16, got 3",
    );
    assert_fails(
        &["render", "scene.toml"],
        Some("[render]\nsamples = 2\n"),
        "scene.toml:2:1: render.samples must be 1, 4, 8 or 16, got 2",
    );
}

#[test]
fn the_default_scene_and_mesh_renders_use_4_samples_and_files_1() {
    let dir = tempfile::tempdir().unwrap();
    let printed = text(&phong(dir.path(), &["scene", "--default"]));
    assert!(printed.contains("samples = 4"), "{printed}");
    let default = text(&phong(
        dir.path(),
        &["render", "--stats", "--width", "64", "--height", "48"],
    ));
    assert!(default.contains("(4 per pixel)"), "{default}");
    let mesh = assets().join("teapot.obj");
    let mesh = mesh.to_str().unwrap();
    let rig = text(&phong(
        dir.path(),
        &[
            "render", "--mesh", mesh, "--stats", "--width", "64", "--height", "48",
        ],
    ));
    assert!(rig.contains("(4 per pixel)"), "{rig}");
    std::fs::write(
        dir.path().join("s.toml"),
        "[[objects]]\nprimitive = \"sphere\"\n",
    )
    .unwrap();
    let file = text(&phong(
        dir.path(),
        &["render", "s.toml", "--stats", "-o", "s.png"],
    ));
    assert!(file.contains("(1 per pixel)"), "{file}");
    let forced = text(&phong(
        dir.path(),
        &[
            "render",
            "s.toml",
            "--samples",
            "16",
            "--stats",
            "-o",
            "t.png",
        ],
    ));
    assert!(forced.contains("(16 per pixel)"), "{forced}");
}

/// Runs `phong render --mesh FILE` on a file with `contents` and checks the failure.
fn assert_mesh_fails(name: &str, contents: &[u8], expect: &str) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join(name), contents).unwrap();
    let out = phong(dir.path(), &["render", "--mesh", name, "-o", "out.png"]);
    let log = text(&out);
    assert!(!out.status.success(), "{name} should fail:\n{log}");
    assert!(
        log.contains(expect),
        "{name}: expected '{expect}' in:\n{log}"
    );
    assert!(!log.contains("panicked"), "{log}");
    assert!(!dir.path().join("out.png").exists(), "{name} left an image");
}

#[test]
fn bad_meshes_fail_with_file_line_and_reason() {
    let bunny = std::fs::read(assets().join("bunny_lowres.ply")).unwrap();
    assert_mesh_fails("trunc.ply", &bunny[..bunny.len() / 2], "trunc.ply:");
    assert_mesh_fails(
        "nan.obj",
        b"v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n",
        "nan.obj:2: vertex 1 has a non-finite coordinate",
    );
    assert_mesh_fails(
        "inf.obj",
        b"v 0 0 0\nv 1 inf 0\nv 0 1 0\nf 1 2 3\n",
        "inf.obj:2: vertex 1 has a non-finite coordinate",
    );
    assert_mesh_fails(
        "range.obj",
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n",
        "range.obj:4: vertex index 9 is out of range",
    );
    let huge = b"ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
    assert_mesh_fails(
        "huge.ply",
        huge,
        "huge.ply:3: header declares 4000000000 'vertex' elements",
    );
    assert_mesh_fails(
        "latin1.obj",
        b"v 0 0 0\n# caf\xe9\n",
        "latin1.obj:2: text is not valid UTF-8",
    );
    assert_mesh_fails(
        "empty.obj",
        b"v 0 0 0\n",
        "empty.obj: mesh has no triangles",
    );
    assert_mesh_fails(
        "empty.stl",
        b"solid x\nendsolid x\n",
        "empty.stl: mesh has no triangles",
    );
    assert_mesh_fails("shape.xyz", b"", "unknown mesh file extension '.xyz'");
    let dir = tempfile::tempdir().unwrap();
    let out = phong(dir.path(), &["render", "--mesh", "nowhere.ply"]);
    assert!(
        !out.status.success() && text(&out).contains("nowhere.ply: file does not exist"),
        "{}",
        text(&out)
    );
}

#[test]
fn info_reports_counts_bounds_and_topology() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = assets().join("teapot.ply");
    let out = phong(dir.path(), &["info", mesh.to_str().unwrap()]);
    let log = text(&out);
    assert!(out.status.success(), "{log}");
    for want in [
        "vertices:    792",
        "triangles:   992",
        "closed:      no",
        "degenerate:  0",
        "(-16.070313, -7.875, -10) .. (16.070313, 7.875, 10)",
    ] {
        assert!(log.contains(want), "missing '{want}' in:\n{log}");
    }
}

#[test]
fn simplify_reaches_the_target_and_reports_the_error() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = assets().join("bunny_lowres.ply");
    let out = phong(
        dir.path(),
        &[
            "simplify",
            mesh.to_str().unwrap(),
            "-o",
            "small.obj",
            "--ratio",
            "0.5",
            "--samples",
            "20000",
        ],
    );
    let log = text(&out);
    assert!(out.status.success(), "{log}");
    let after: usize = log
        .lines()
        .find_map(|l| l.strip_prefix("triangles: 3674 -> "))
        .and_then(|rest| rest.split_whitespace().next()?.parse().ok())
        .unwrap_or_else(|| panic!("no triangle count in:\n{log}"));
    assert!(after.abs_diff(1837) <= 18, "{after} triangles");
    assert!(log.contains("error:     mean "), "{log}");
    let info = phong(dir.path(), &["info", "small.obj"]);
    assert!(
        text(&info).contains(&format!("triangles:   {after}")),
        "{}",
        text(&info)
    );
    let bad = phong(
        dir.path(),
        &[
            "simplify",
            mesh.to_str().unwrap(),
            "-o",
            "x.obj",
            "--ratio",
            "1.5",
        ],
    );
    assert!(!bad.status.success() && text(&bad).contains("--ratio must be in (0, 1], got 1.5"));
    assert!(!dir.path().join("x.obj").exists());
    let none = phong(
        dir.path(),
        &["simplify", mesh.to_str().unwrap(), "-o", "x.obj"],
    );
    assert!(!none.status.success(), "a target is required");
}

/// A scene without lights or objects still renders, with a one-line warning for each.
#[test]
fn likely_mistakes_render_with_a_warning() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("dark.toml"),
        "[[objects]]\nprimitive = \"sphere\"\n",
    )
    .unwrap();
    std::fs::write(dir.path().join("empty.toml"), "[[lights]]\n").unwrap();
    let dark = phong(dir.path(), &["render", "dark.toml", "-o", "dark.png"]);
    assert!(dark.status.success(), "{}", text(&dark));
    let log = String::from_utf8_lossy(&dark.stderr);
    assert_eq!(
        log.trim(),
        "warning: dark.toml has no lights: only the ambient term lights the image"
    );
    let empty = phong(dir.path(), &["render", "empty.toml", "-o", "empty.png"]);
    assert!(empty.status.success(), "{}", text(&empty));
    let log = String::from_utf8_lossy(&empty.stderr);
    assert_eq!(
        log.trim(),
        "warning: empty.toml has no objects: the image is the background only"
    );
    let fine = phong(dir.path(), &["render", "--width", "32", "--height", "24"]);
    assert!(fine.stderr.is_empty(), "{}", text(&fine));
}

/// Output into a pipe whose reader has gone (`phong info FILE | head -1`) ends quietly with
/// success, not with a panic.
#[test]
fn a_closed_output_pipe_is_not_a_panic() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_phong"))
        .args(["info"])
        .arg(assets().join("teapot.obj"))
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("run phong");
    // The reader goes before the mesh is parsed, so every line meets a closed pipe.
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let log = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{:?}: {log}", out.status);
    assert!(log.is_empty(), "{log}");
}

/// The first pixel of a PNG's middle row, as RGB.
fn centre_rgb(path: &Path) -> [u8; 3] {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    let channels = info.line_size / info.width as usize;
    let at = (info.height as usize / 2) * info.line_size + (info.width as usize / 2) * channels;
    [buf[at], buf[at + 1], buf[at + 2]]
}

/// A triangle facing +z with a red MTL material (SPEC §6: `--mesh` uses the file's materials).
fn red_obj(dir: &Path, mtl: Option<&str>) {
    let obj = "mtllib red.mtl\nv -1 -1 0\nv 1 -1 0\nv 0 1 0\nusemtl red\nf 1 2 3\n";
    std::fs::write(dir.join("red.obj"), obj).unwrap();
    if let Some(mtl) = mtl {
        std::fs::write(dir.join("red.mtl"), mtl).unwrap();
    }
}

#[test]
fn mesh_renders_use_the_files_materials_and_warn_about_what_is_missing() {
    let dir = tempfile::tempdir().unwrap();
    red_obj(
        dir.path(),
        Some("newmtl red\nKd 0.9 0.1 0.1\nmap_Bump b.png\nbump c.png\n"),
    );
    let args = [
        "render", "--mesh", "red.obj", "--aov", "unlit", "-o", "r.png",
    ];
    let out = phong(dir.path(), &args);
    assert!(out.status.success(), "{}", text(&out));
    assert_eq!(centre_rgb(&dir.path().join("r.unlit.png")), [230, 26, 26]);
    // One warning per ignored keyword.
    let log = String::from_utf8_lossy(&out.stderr);
    assert_eq!(log.lines().count(), 2, "{log}");
    assert!(
        log.contains("warning: ./red.mtl:3: MTL keyword 'map_Bump' is ignored"),
        "{log}"
    );
    // Without the MTL: a warning, and the rig's grey.
    std::fs::remove_file(dir.path().join("red.mtl")).unwrap();
    let out = phong(dir.path(), &args);
    assert!(out.status.success(), "{}", text(&out));
    let log = String::from_utf8_lossy(&out.stderr);
    assert!(
        log.contains("warning: ") && log.contains("red.mtl not found"),
        "{log}"
    );
    let grey = centre_rgb(&dir.path().join("r.unlit.png"));
    assert!(grey[0] == grey[1] && grey[0] > 150, "{grey:?}");
}

#[test]
fn info_lists_materials_and_convert_keeps_them() {
    let dir = tempfile::tempdir().unwrap();
    red_obj(
        dir.path(),
        Some("newmtl red\nKd 0.9 0.1 0.1\nKs 0.5 0.5 0.5\nNs 20\n"),
    );
    let out = phong(dir.path(), &["info", "red.obj"]);
    assert!(out.status.success(), "{}", text(&out));
    let info = text(&out);
    assert!(info.contains("materials:   1"), "{info}");
    assert!(
        info.contains("0: red (1 triangles): Kd 0.9 0.1 0.1, ks 1, shininess 20"),
        "{info}"
    );
    for target in ["red.glb", "copy.obj"] {
        let out = phong(dir.path(), &["convert", "red.obj", target]);
        assert!(out.status.success(), "{}", text(&out));
        let info = text(&phong(dir.path(), &["info", target]));
        assert!(
            info.contains("0: red (1 triangles): Kd 0.9 0.1 0.1"),
            "{target}: {info}"
        );
    }
    assert!(dir.path().join("copy.mtl").is_file());
    let spot = assets().join("spot/spot_triangulated.obj");
    let info = text(&phong(dir.path(), &["info", spot.to_str().unwrap()]));
    assert!(info.contains("closed:      yes (by position)"), "{info}");
    assert!(info.contains("seam vertices: 295"), "{info}");
    assert!(info.contains("spot_texture.png (1024x1024)"), "{info}");
}
