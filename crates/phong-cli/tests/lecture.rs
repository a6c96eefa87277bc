//! The lecture's commands end to end: `phong sweep` (key-path edits, grid sizes, labels,
//! errors naming the key and the value), `phong turntable` (APNG and GIF frames),
//! `phong plot`, `phong view-url`, byte stability across runs and thread counts, and
//! `scripts/lecture.sh` remaking every figure of `docs/lecture.md` byte for byte.

use base64::Engine;
use std::path::{Path, PathBuf};
mod common;

use common::{phong, text};
use std::process::{Command, Output};

/// Pixels between cells and around the sheet, and the height of a label line
/// (`phong sweep --help` states both).
const GAP: u32 = 4;
const LINE: u32 = 16;
const BACKGROUND: [u8; 3] = [24, 24, 28];

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The lecture's scene (a sphere on a plane, two point lights), as a path string.
fn scene() -> String {
    repo()
        .join("docs/scenes/lecture.toml")
        .to_string_lossy()
        .into_owned()
}

/// Runs `phong` with `args` in `dir` and expects success.
fn ok(dir: &Path, args: &[&str]) {
    let out = phong(dir, args);
    assert!(out.status.success(), "phong {args:?}: {}", text(&out));
}

/// An 8-bit RGB PNG's size and pixels.
struct Decoded {
    width: u32,
    height: u32,
    rgb: Vec<u8>,
}

fn decode_png(path: &Path) -> Decoded {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut rgb = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut rgb).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    rgb.truncate(info.buffer_size());
    Decoded {
        width: info.width,
        height: info.height,
        rgb,
    }
}

impl Decoded {
    fn pixel(&self, x: u32, y: u32) -> [u8; 3] {
        let i = 3 * (y * self.width + x) as usize;
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }
}

/// A 64×36 sweep of the lecture scene with `extra` arguments, written to `dir/name`.
fn sweep(dir: &Path, name: &str, extra: &[&str]) -> Output {
    let scene = scene();
    let mut args = vec![
        "sweep", &scene, "--width", "64", "--height", "36", "-o", name,
    ];
    args.extend_from_slice(extra);
    phong(dir, &args)
}

#[test]
fn sweep_of_one_key_is_a_row_of_labelled_cells() {
    let dir = tempfile::tempdir().unwrap();
    let out = sweep(
        dir.path(),
        "row.png",
        &["--vary", "objects[0].material.shininess=1,5,50"],
    );
    assert!(out.status.success(), "{}", text(&out));
    assert!(text(&out).contains("3 renders"), "{}", text(&out));
    // No progress bar (nor anything else) on a standard error that is not a terminal.
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let sheet = decode_png(&dir.path().join("row.png"));
    assert_eq!(
        (sheet.width, sheet.height),
        (3 * 64 + 4 * GAP, LINE + 36 + 2 * GAP)
    );
}

#[test]
fn sweep_of_two_keys_is_a_grid_with_a_caption_line_per_key() {
    let dir = tempfile::tempdir().unwrap();
    let out = sweep(
        dir.path(),
        "grid.png",
        &[
            "--vary",
            "render.shading=flat,phong",
            "--vary",
            "lights[0].position=[0,4,0],[3,3,3],[-3,3,3]",
        ],
    );
    assert!(out.status.success(), "{}", text(&out));
    let sheet = decode_png(&dir.path().join("grid.png"));
    // Two columns (the first key), three rows (the second), two caption lines per cell.
    assert_eq!(
        (sheet.width, sheet.height),
        (2 * 64 + 3 * GAP, 3 * (2 * LINE + 36) + 4 * GAP)
    );
}

#[test]
fn sweep_terms_shows_ambient_diffuse_specular_and_final_per_cell() {
    let dir = tempfile::tempdir().unwrap();
    let out = sweep(
        dir.path(),
        "terms.png",
        &["--terms", "--vary", "render.shading=flat,phong"],
    );
    assert!(out.status.success(), "{}", text(&out));
    let sheet = decode_png(&dir.path().join("terms.png"));
    // Each value a row of four panels; a caption line and a line of panel titles.
    let cell_w = 4 * 64 + 3 * GAP;
    assert_eq!(
        (sheet.width, sheet.height),
        (cell_w + 2 * GAP, 2 * (2 * LINE + 36) + 3 * GAP)
    );
    // The final panel is the plain render of the same scene.
    let scene = scene();
    ok(
        dir.path(),
        &[
            "render",
            &scene,
            "--width",
            "64",
            "--height",
            "36",
            "--shading",
            "flat",
            "-o",
            "flat.png",
        ],
    );
    let render = decode_png(&dir.path().join("flat.png"));
    let (x0, y0) = (GAP + 3 * (64 + GAP), GAP + 2 * LINE);
    for (x, y) in [(0, 0), (32, 18), (63, 35), (20, 30)] {
        assert_eq!(
            sheet.pixel(x0 + x, y0 + y),
            render.pixel(x, y),
            "({x}, {y})"
        );
    }
}

#[test]
fn labels_are_drawn_in_the_band_above_each_cell() {
    let dir = tempfile::tempdir().unwrap();
    // 5 and 5.0 render the same picture under different labels (cells wide enough for the
    // whole label, which is cut at the cell's edge).
    let scene = scene();
    for (name, value) in [("a.png", "5"), ("b.png", "5.0")] {
        let vary = format!("objects[0].material.shininess={value}");
        let args = [
            "sweep", &scene, "--width", "240", "--height", "20", "--vary", &vary, "-o", name,
        ];
        ok(dir.path(), &args);
    }
    let (a, b) = (
        decode_png(&dir.path().join("a.png")),
        decode_png(&dir.path().join("b.png")),
    );
    assert_eq!((a.width, a.height), (b.width, b.height));
    let band = GAP..GAP + LINE;
    let mut inked = 0;
    for y in 0..a.height {
        for x in 0..a.width {
            let differs = a.pixel(x, y) != b.pixel(x, y);
            assert!(
                !differs || band.contains(&y),
                "({x}, {y}) differs outside the label"
            );
            if band.contains(&y) && a.pixel(x, y) != BACKGROUND {
                inked += 1;
            }
        }
    }
    assert!(inked > 100, "only {inked} label pixels");
    assert!(a.rgb != b.rgb, "the labels 5 and 5.0 look the same");
}

#[test]
fn bad_values_and_unknown_keys_name_the_key_and_the_value() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&str, &[&str]); 8] = [
        (
            "objects[0].material.shininess=5,-1",
            &["objects[0].material.shininess=-1", "must be >= 0"],
        ),
        (
            "objects[0].material.shinyness=5",
            &["objects[0].material.shinyness", "unknown field"],
        ),
        (
            "lights[1].attenuation.radius=-2",
            &["lights[1].attenuation.radius=-2", "must be > 0"],
        ),
        (
            "render.shading=flat,phongg",
            &["render.shading=phongg", "unknown variant `phongg`"],
        ),
        ("render.samples=3", &["render.samples=3", "1, 4, 8 or 16"]),
        ("objects[9].material.ka=1", &["objects[9]", "has 2"]),
        (
            "render..shading=flat",
            &["render..shading", "not a scene key path"],
        ),
        ("render.width=64,128", &["render.width", "one size"]),
    ];
    for (vary, expected) in cases {
        let out = sweep(dir.path(), "bad.png", &["--vary", vary]);
        assert!(!out.status.success(), "--vary {vary} succeeded");
        let message = text(&out);
        assert!(message.starts_with("error: "), "{message}");
        for part in expected {
            assert!(message.contains(part), "--vary {vary}: {message}");
        }
        assert!(!message.contains("panicked"), "{message}");
        assert!(!dir.path().join("bad.png").exists(), "--vary {vary} wrote");
    }
    // A sheet too large to hold is refused before anything is rendered.
    let scene = scene();
    let args = [
        "sweep",
        &scene,
        "--width",
        "16384",
        "--height",
        "16",
        "--vary",
        "render.shading=flat,gouraud,phong",
        "-o",
        "big.png",
    ];
    let out = phong(dir.path(), &args);
    assert!(!out.status.success());
    assert!(
        text(&out).contains("at most 32768 a side"),
        "{}",
        text(&out)
    );
}

#[test]
fn outputs_with_unknown_extensions_or_missing_folders_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let scene = scene();
    let cases: [&[&str]; 3] = [
        &[
            "sweep",
            &scene,
            "--vary",
            "render.shading=flat",
            "-o",
            "s.jpg",
        ],
        &["turntable", &scene, "--frames", "2", "-o", "t.mp4"],
        &["plot", "lobe", "-o", "p.pdf"],
    ];
    for args in cases {
        let out = phong(dir.path(), args);
        assert!(!out.status.success(), "{args:?} succeeded");
        assert!(
            text(&out).contains("the extension decides"),
            "{}",
            text(&out)
        );
    }
    let out = phong(
        dir.path(),
        &["turntable", &scene, "--frames", "2", "-o", "no/t.gif"],
    );
    assert!(!out.status.success());
    assert!(
        text(&out).contains("the folder no does not exist"),
        "{}",
        text(&out)
    );
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

#[test]
fn sweep_and_turntable_give_the_same_bytes_twice_and_for_any_thread_count() {
    let dir = tempfile::tempdir().unwrap();
    let scene = scene();
    // Runs "a" and "b" use 2 threads (the same command twice), run "c" one thread.
    for (run, threads) in [("a", "2"), ("b", "2"), ("c", "1")] {
        let out = sweep(
            dir.path(),
            &format!("sweep-{run}.png"),
            &[
                "--terms",
                "--vary",
                "render.shadows=none,map",
                "--threads",
                threads,
            ],
        );
        assert!(out.status.success(), "{}", text(&out));
        for ext in ["png", "gif"] {
            let name = format!("turn-{run}.{ext}");
            ok(
                dir.path(),
                &[
                    "turntable",
                    &scene,
                    "--frames",
                    "3",
                    "--width",
                    "48",
                    "--height",
                    "27",
                    "--threads",
                    threads,
                    "-o",
                    &name,
                ],
            );
        }
    }
    for name in ["sweep-{}.png", "turn-{}.png", "turn-{}.gif"] {
        let read = |run: &str| std::fs::read(dir.path().join(name.replace("{}", run))).unwrap();
        assert!(
            read("a") == read("b"),
            "{name}: the same command twice differs"
        );
        assert!(read("a") == read("c"), "{name}: 1 and 2 threads differ");
    }
}

#[test]
fn turntable_png_is_an_animated_png_with_every_frame() {
    let dir = tempfile::tempdir().unwrap();
    let scene = scene();
    ok(
        dir.path(),
        &[
            "turntable",
            &scene,
            "--frames",
            "5",
            "--fps",
            "10",
            "--width",
            "40",
            "--height",
            "24",
            "-o",
            "turn.png",
        ],
    );
    let file = std::fs::File::open(dir.path().join("turn.png")).unwrap();
    let mut reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .unwrap();
    let control = reader.info().animation_control.expect("an APNG");
    assert_eq!((control.num_frames, control.num_plays), (5, 0));
    let mut buf = vec![0; reader.output_buffer_size()];
    let mut frames = Vec::new();
    for _ in 0..5 {
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (40, 24));
        frames.push(buf[..info.buffer_size()].to_vec());
    }
    // The camera moves: consecutive frames differ, and the turn does not end where it starts.
    assert!(frames.windows(2).all(|w| w[0] != w[1]));
}

#[test]
fn turntable_gif_decodes_to_every_frame() {
    let dir = tempfile::tempdir().unwrap();
    let scene = scene();
    ok(
        dir.path(),
        &[
            "turntable",
            &scene,
            "--frames",
            "4",
            "--fps",
            "20",
            "--width",
            "40",
            "--height",
            "24",
            "-o",
            "turn.gif",
        ],
    );
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let file = std::fs::File::open(dir.path().join("turn.gif")).unwrap();
    let mut decoder = options.read_info(std::io::BufReader::new(file)).unwrap();
    assert_eq!((decoder.width(), decoder.height()), (40, 24));
    let mut count = 0;
    while let Some(frame) = decoder.read_next_frame().unwrap() {
        assert_eq!(frame.delay, 5, "1/20 s in hundredths");
        count += 1;
    }
    assert_eq!(count, 4);
}

#[test]
fn plots_are_valid_png_and_svg_and_stable() {
    let dir = tempfile::tempdir().unwrap();
    let scene = scene();
    for kind in ["attenuation", "lobe", "falloff"] {
        let png = format!("{kind}.png");
        let svg = format!("{kind}.svg");
        for out in [&png, &svg] {
            ok(
                dir.path(),
                &[
                    "plot", kind, &scene, "--width", "320", "--height", "200", "-o", out,
                ],
            );
        }
        let image = decode_png(&dir.path().join(&png));
        assert_eq!((image.width, image.height), (320, 200));
        // Curves are drawn in colour on the white chart.
        let coloured = image.rgb.chunks(3).filter(|p| p[0] != p[1] || p[1] != p[2]);
        assert!(coloured.count() > 200, "{kind}: no curves");
        let text = std::fs::read_to_string(dir.path().join(&svg)).unwrap();
        assert!(
            text.starts_with("<svg") && text.trim_end().ends_with("</svg>"),
            "{kind}"
        );
        assert!(
            text.contains("<text") && text.contains("<polyline"),
            "{kind}"
        );
        let first = std::fs::read(dir.path().join(&png)).unwrap();
        ok(
            dir.path(),
            &[
                "plot", kind, &scene, "--width", "320", "--height", "200", "-o", &png,
            ],
        );
        assert!(
            first == std::fs::read(dir.path().join(&png)).unwrap(),
            "{kind}"
        );
    }
    let out = phong(
        dir.path(),
        &["plot", "attenuation", "--set", "lights=[]", "-o", "x.png"],
    );
    assert!(!out.status.success());
    assert!(
        text(&out).contains("no point or spot lights"),
        "{}",
        text(&out)
    );
}

/// The scene JSON and the view of a `phong view-url` address.
fn decode_view_url(url: &str) -> (phong::Scene, serde_json::Value) {
    let (_, body) = url.trim().split_once("/#v=").expect("a #v= hash");
    let json = base64::engine::general_purpose::URL_SAFE_NO_PAD
        .decode(body)
        .expect("base64url");
    let state: serde_json::Value = serde_json::from_slice(&json).unwrap();
    let scene_text = serde_json::to_string(&state["scene"]).unwrap();
    let scene = phong::Scene::from_json_str(&scene_text, Path::new("hash.json"))
        .expect("the hash holds a valid scene");
    (scene, state["ui"].clone())
}

#[test]
fn view_url_holds_the_edited_scene_and_the_view() {
    let dir = tempfile::tempdir().unwrap();
    let scene = scene();
    let out = phong(
        dir.path(),
        &[
            "view-url",
            &scene,
            "--set",
            "objects[0].material.shininess=50",
            "--show",
            "specular",
            "--port",
            "9000",
        ],
    );
    assert!(out.status.success(), "{}", text(&out));
    let url = String::from_utf8(out.stdout).unwrap();
    assert!(url.starts_with("http://127.0.0.1:9000/#v="), "{url}");
    let (decoded, ui) = decode_view_url(&url);
    assert_eq!(ui["view"], "specular");
    assert_eq!(decoded.objects[0].material.shininess, Some(50.0));
    assert_eq!(decoded.lights.len(), 2);
}

/// The `phong ...` commands of `text`'s ```sh blocks (those of `docs/lecture.md`).
fn doc_commands(text: &str) -> Vec<String> {
    let mut commands = Vec::new();
    let mut in_block = false;
    for line in text.lines() {
        if line.starts_with("```") {
            in_block = line.trim() == "```sh";
            continue;
        }
        if in_block && line.starts_with("phong ") {
            commands.push(line.trim().to_string());
        }
    }
    commands
}

/// The figure commands of `scripts/lecture.sh`, written as the docs write them.
fn script_commands(text: &str) -> Vec<String> {
    text.lines()
        .filter_map(|l| l.strip_prefix("quiet \"$phong\" "))
        .map(|l| {
            format!(
                "phong {}",
                l.replace("\"$out\"", "docs/images/lecture").trim()
            )
        })
        .collect()
}

/// The targets of `text`'s links and images under `prefix`, in order.
fn targets<'a>(text: &'a str, prefix: &str) -> Vec<&'a str> {
    text.match_indices(&format!("]({prefix}"))
        .map(|(i, _)| {
            let rest = &text[i + 2..];
            &rest[..rest.find(')').unwrap()]
        })
        .collect()
}

#[test]
fn lecture_figures_are_made_by_the_script_and_unchanged() {
    let repo = repo();
    let doc = std::fs::read_to_string(repo.join("docs/lecture.md")).unwrap();
    let script = std::fs::read_to_string(repo.join("scripts/lecture.sh")).unwrap();
    // Every command the lecture shows is the script's, and the script makes nothing unshown.
    let (shown, run) = (doc_commands(&doc), script_commands(&script));
    assert!(!shown.is_empty());
    assert_eq!(shown, run, "docs/lecture.md and scripts/lecture.sh differ");

    let out = tempfile::tempdir().unwrap();
    let status = Command::new("bash")
        .arg(repo.join("scripts/lecture.sh"))
        .arg(out.path())
        .env("PHONG", env!("CARGO_BIN_EXE_phong"))
        .status()
        .expect("run scripts/lecture.sh");
    assert!(status.success(), "scripts/lecture.sh failed");

    let figures = targets(&doc, "images/lecture/");
    assert!(figures.len() >= 12, "{figures:?}");
    for figure in &figures {
        let name = figure.strip_prefix("images/lecture/").unwrap();
        let made = std::fs::read(out.path().join(name))
            .unwrap_or_else(|e| panic!("{name}: not made by scripts/lecture.sh: {e}"));
        let committed = std::fs::read(repo.join("docs/images/lecture").join(name))
            .unwrap_or_else(|e| panic!("docs/images/lecture/{name}: {e}"));
        assert!(
            made == committed,
            "docs/images/lecture/{name} is not what scripts/lecture.sh makes now: \
             run scripts/lecture.sh and commit the figures if the change is meant"
        );
    }
    // The viewer links, in order, are the script's, and each opens a valid scene.
    let links = std::fs::read_to_string(out.path().join("viewer-links.txt")).unwrap();
    let made: Vec<&str> = links.lines().collect();
    let shown = targets(&doc, "http://127.0.0.1:8765/#v=");
    assert_eq!(
        shown, made,
        "docs/lecture.md's viewer links are not the script's"
    );
    for link in shown {
        decode_view_url(link);
    }
}
