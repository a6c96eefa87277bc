//! `phong view` end to end over plain HTTP: the built binary on a free loopback port, the page
//! and the API, and the safety rules: path traversal in every encoding and symlinks out get
//! 404, malformed scenes and meshes get 400 with the CLI's message, oversized bodies get 413,
//! at most two renders run at once (503 for the rest), and the server survives all of it.

use std::io::{BufRead, BufReader, Write};
use std::net::TcpStream;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::Duration;

/// A running `phong view`, killed when dropped.
struct Server {
    child: Child,
    addr: String,
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn start(dir: &Path, args: &[&str]) -> Server {
    let mut child = Command::new(env!("CARGO_BIN_EXE_phong"))
        .arg("view")
        .args(args)
        .current_dir(dir)
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("run phong view");
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    let start = line.find("http://").expect("the URL is printed") + "http://".len();
    let addr = line[start..].split('/').next().unwrap().to_string();
    Server { child, addr }
}

/// A raw request (the target is sent exactly as written) on a fresh connection; returns
/// status and body, read as a client does: the head, then `Content-Length` bytes (the server
/// keeps connections alive), or up to the close where the reply has no length.
fn request(server: &Server, head: &str, body: &[u8]) -> (u16, Vec<u8>) {
    let mut s = TcpStream::connect(&server.addr).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(120))).unwrap();
    s.write_all(head.as_bytes()).unwrap();
    let _ = s.write_all(body);
    read_reply(&mut BufReader::new(s))
}

/// One reply from `reader`: its status and body.
fn read_reply(reader: &mut impl BufRead) -> (u16, Vec<u8>) {
    let mut status = 0;
    let mut length = None;
    let mut line = String::new();
    loop {
        line.clear();
        if reader.read_line(&mut line).unwrap_or(0) == 0 {
            return (status, Vec::new());
        }
        let text = line.trim_end();
        if text.is_empty() {
            break;
        }
        if text.starts_with("HTTP/") {
            status = text
                .split(' ')
                .nth(1)
                .and_then(|c| c.parse().ok())
                .unwrap_or(0);
        } else if let Some((name, value)) = text.split_once(':') {
            if name.eq_ignore_ascii_case("content-length") {
                length = value.trim().parse::<usize>().ok();
            }
        }
    }
    let mut out = Vec::new();
    match length {
        Some(n) => {
            out.resize(n, 0);
            reader.read_exact(&mut out).unwrap();
        }
        None => {
            let _ = reader.read_to_end(&mut out);
        }
    }
    (status, out)
}

fn get(server: &Server, target: &str) -> (u16, Vec<u8>) {
    request(
        server,
        &format!("GET {target} HTTP/1.1\r\nHost: x\r\n\r\n"),
        b"",
    )
}

fn post(server: &Server, target: &str, body: &[u8]) -> (u16, Vec<u8>) {
    let head = format!(
        "POST {target} HTTP/1.1\r\nHost: x\r\nContent-Length: {}\r\n\r\n",
        body.len()
    );
    request(server, &head, body)
}

fn assets() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/meshes")
}

/// The stderr of `phong ARGS` run in `dir`, trimmed.
fn cli_error(dir: &Path, args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_phong"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap();
    assert!(!out.status.success());
    String::from_utf8_lossy(&out.stderr).trim().to_string()
}

#[test]
fn serves_page_scene_and_vertex_data() {
    let dir = tempfile::tempdir().unwrap();
    let server = start(dir.path(), &[]);
    let (status, page) = get(&server, "/");
    assert_eq!(status, 200);
    assert!(String::from_utf8_lossy(&page).contains("phong view"));
    assert_eq!(get(&server, "/phong.frag").0, 200);
    let (status, scene) = get(&server, "/api/scene");
    assert_eq!(status, 200);
    assert!(String::from_utf8_lossy(&scene).contains("\"objects\""));
    let (status, sphere) = get(&server, "/api/primitive/sphere?resolution=8");
    assert_eq!(status, 200);
    assert_eq!(&sphere[..4], b"PHM2");
    let triangles = |data: &[u8]| u32::from_le_bytes(data[8..12].try_into().unwrap());
    let (status, reduced) = get(&server, "/api/primitive/sphere?resolution=8&simplify=0.5");
    assert_eq!(status, 200);
    assert!(triangles(&reduced) < triangles(&sphere));
    let (status, reduced) = get(&server, "/api/primitive/sphere?simplify=triangles:100");
    assert_eq!(status, 200);
    assert!(triangles(&reduced) <= 100);
    assert_eq!(get(&server, "/api/primitive/sphere?simplify=2").0, 400);
    // The object's normals keys (SPEC §6): faceted corners split every vertex.
    let vertices = |data: &[u8]| u32::from_le_bytes(data[4..8].try_into().unwrap());
    let (status, faceted) = get(
        &server,
        "/api/primitive/sphere?resolution=8&normals=faceted",
    );
    assert_eq!(status, 200);
    assert!(vertices(&faceted) > 2 * vertices(&sphere));
    let (status, creased) = get(
        &server,
        "/api/primitive/sphere?resolution=8&normals=smooth&crease_angle=0",
    );
    assert_eq!(status, 200);
    assert!(vertices(&creased) > vertices(&sphere));
    assert_eq!(get(&server, "/api/primitive/sphere?normals=round").0, 400);
    assert_eq!(
        get(&server, "/api/primitive/sphere?crease_angle=200").0,
        400
    );
    let (status, toml) = post(&server, "/api/toml", &scene);
    assert_eq!(status, 200);
    assert!(String::from_utf8_lossy(&toml).contains("[render]"));
}

#[test]
fn traversal_in_every_encoding_and_symlinks_out_get_404() {
    let dir = tempfile::tempdir().unwrap();
    let outside = tempfile::tempdir().unwrap();
    std::fs::copy(assets().join("teapot.obj"), dir.path().join("teapot.obj")).unwrap();
    std::fs::copy(
        assets().join("teapot.obj"),
        outside.path().join("secret.obj"),
    )
    .unwrap();
    std::os::unix::fs::symlink(
        outside.path().join("secret.obj"),
        dir.path().join("link.obj"),
    )
    .unwrap();
    let texture = assets().join("spot/spot_texture.png");
    std::fs::copy(&texture, dir.path().join("tex.png")).unwrap();
    std::fs::copy(&texture, outside.path().join("secret.png")).unwrap();
    std::os::unix::fs::symlink(
        outside.path().join("secret.png"),
        dir.path().join("link.png"),
    )
    .unwrap();
    let scene = "[[objects]]\nmesh = \"teapot.obj\"\n[objects.material]\ntexture = \"tex.png\"\n\
                 [[objects]]\nmesh = \"link.obj\"\n[objects.material]\ntexture = \"link.png\"\n";
    std::fs::write(dir.path().join("scene.toml"), scene).unwrap();
    let server = start(dir.path(), &["scene.toml"]);
    let (status, mesh) = get(&server, "/api/mesh/teapot.obj");
    assert_eq!(status, 200);
    assert_eq!(&mesh[..4], b"PHM2");
    // A texture the scene names: width, height, RGBA8 texels.
    let (status, tex) = get(&server, "/api/texture/tex.png");
    assert_eq!(status, 200);
    assert_eq!(tex.len(), 8 + 1024 * 1024 * 4);
    let bad = [
        "/../Cargo.toml",
        "/%2e%2e/Cargo.toml",
        "/%2E%2E%2FCargo.toml",
        "/..%2f..%2fetc%2fpasswd",
        "/%252e%252e/Cargo.toml",
        "/viewer/../Cargo.toml",
        "/..\\Cargo.toml",
        "/%5c..%5cCargo.toml",
        "//etc/passwd",
        "/etc/passwd",
        "/main.js%00",
        "/main.js/",
        "/scene.toml",
        "/teapot.obj",
        "/api/mesh/link.obj",
        "/api/mesh/..%2fteapot.obj",
        "/api/mesh/%2fetc%2fpasswd",
        "/api/mesh//etc/passwd",
        "/api/mesh/..%5cteapot.obj",
        "/api/mesh/./teapot.obj",
        "/api/mesh/scene.toml",
        "/api/primitive/../../Cargo.toml",
        "/api/texture/link.png",
        "/api/texture/secret.png",
        "/api/texture/..%2ftex.png",
        "/api/texture/none",
        "/api/texture/teapot.obj",
    ];
    for target in bad {
        assert_eq!(get(&server, target).0, 404, "{target}");
    }
    assert_eq!(get(&server, "/").0, 200, "still serving");
}

#[test]
fn bad_scenes_and_meshes_get_400_with_the_cli_message() {
    let dir = tempfile::tempdir().unwrap();
    let server = start(dir.path(), &[]);
    for scene in [
        "{\"render\": {\"width\": 0}}",
        "{\"render\": ",
        "{\"lights\": [{\"type\": \"laser\"}]}",
    ] {
        std::fs::write(dir.path().join("scene.json"), scene).unwrap();
        let expected = cli_error(dir.path(), &["render", "scene.json"]);
        for target in ["/api/render", "/api/toml"] {
            let (status, body) = post(&server, target, scene.as_bytes());
            assert_eq!(status, 400, "{scene}");
            assert_eq!(String::from_utf8_lossy(&body).trim(), expected);
        }
    }
    let garbage = b"v 1 2\nf 1 2 x\n";
    std::fs::write(dir.path().join("bad.obj"), garbage).unwrap();
    let expected = cli_error(dir.path(), &["render", "--mesh", "bad.obj"]);
    let (status, body) = post(&server, "/api/upload/bad.obj", garbage);
    assert_eq!(status, 400);
    assert_eq!(String::from_utf8_lossy(&body).trim(), expected);
    assert_eq!(post(&server, "/api/upload/x.txt", b"hello").0, 400);
    assert_eq!(post(&server, "/api/upload/..%2fx.obj", garbage).0, 400);
    let unknown = "{\"objects\": [{\"mesh\": \"/etc/passwd\"}]}";
    assert_eq!(post(&server, "/api/render", unknown.as_bytes()).0, 400);
    assert_eq!(post(&server, "/api/render?aov=nope", b"{}").0, 400);
    assert_eq!(get(&server, "/").0, 200, "still serving");
}

#[test]
fn check_answers_the_scene_with_every_key_or_the_cli_message_as_its_verdict() {
    let dir = tempfile::tempdir().unwrap();
    let server = start(dir.path(), &[]);
    // Scenes a URL hash may hold that the rules refuse: the page shows this message.
    let objects = |material: &str| {
        format!("{{\"objects\": [{{\"primitive\": \"sphere\", \"material\": {material}}}]}}")
    };
    for scene in [
        objects("{\"shininess\": \"shiny\"}"),
        objects("{\"ka\": -5}"),
        "{\"render\": {\"width\": 100000, \"height\": 100000}}".to_string(),
        "{\"scene\": {}}".to_string(),
    ] {
        std::fs::write(dir.path().join("scene.json"), &scene).unwrap();
        let expected = cli_error(dir.path(), &["render", "scene.json"]);
        let (status, body) = post(&server, "/api/check", scene.as_bytes());
        assert_eq!(status, 200, "{scene}");
        let answer: serde_json::Value = serde_json::from_slice(&body).unwrap();
        assert_eq!(answer["error"].as_str().unwrap().trim(), expected);
        assert!(answer.get("scene").is_none());
    }
    // Within the renderer's limits but over the viewer's: refused as /api/render refuses it.
    let (status, body) = post(
        &server,
        "/api/check",
        b"{\"render\": {\"width\": 16384, \"height\": 16384}}",
    );
    assert_eq!(status, 200);
    let answer: serde_json::Value = serde_json::from_slice(&body).unwrap();
    assert!(
        answer["error"]
            .as_str()
            .unwrap()
            .contains("at most 16777216 pixels")
    );
    // An empty scene passes, with every key filled in and the CLI's two warnings.
    let (status, body) = post(&server, "/api/check", b"{}");
    assert_eq!(status, 200);
    let answer: serde_json::Value = serde_json::from_slice(&body).unwrap();
    assert_eq!(answer["scene"]["render"]["width"], 800);
    assert!(answer["scene"]["camera"]["fov_y"].is_number());
    let warnings = answer["warnings"].as_array().unwrap();
    assert_eq!(warnings.len(), 2, "{warnings:?}");
    assert!(warnings[0].as_str().unwrap().contains("has no lights"));
    // The opened scene passes unchanged and without warnings.
    let (_, opened) = get(&server, "/api/scene");
    let (status, body) = post(&server, "/api/check", &opened);
    assert_eq!(status, 200);
    let answer: serde_json::Value = serde_json::from_slice(&body).unwrap();
    let opened: serde_json::Value = serde_json::from_slice(&opened).unwrap();
    assert_eq!(answer["scene"], opened);
    assert_eq!(answer["warnings"].as_array().unwrap().len(), 0);
    // What the page needs to refuse before sending.
    let (status, body) = get(&server, "/api/limits");
    assert_eq!(status, 200);
    let limits: serde_json::Value = serde_json::from_slice(&body).unwrap();
    assert_eq!(limits["upload_bytes"], 64 << 20);
    assert_eq!(limits["max_pixels"], 4096 * 4096);
}

#[test]
fn uploads_are_drawn_and_rendered() {
    let dir = tempfile::tempdir().unwrap();
    let server = start(dir.path(), &[]);
    let bytes = std::fs::read(assets().join("teapot.ply")).unwrap();
    let (status, mesh) = post(&server, "/api/upload/teapot.ply", &bytes);
    assert_eq!(status, 200);
    assert_eq!(&mesh[..4], b"PHM2");
    assert_eq!(get(&server, "/api/mesh/teapot.ply").0, 200);
    let scene = "{\"render\": {\"width\": 64, \"height\": 48}, \"objects\": [{\"mesh\": \"teapot.ply\", \"scale\": 0.1}]}";
    let (status, png) = post(&server, "/api/render?aov=diffuse", scene.as_bytes());
    assert_eq!(status, 200);
    assert_eq!(&png[1..4], b"PNG");
}

/// A `POST /api/upload-set/` body: the files one after another (see view/upload_set.rs).
fn upload_set_body(files: &[(&str, &[u8])]) -> Vec<u8> {
    let mut out = u32::try_from(files.len()).unwrap().to_le_bytes().to_vec();
    for (name, bytes) in files {
        out.extend(u32::try_from(name.len()).unwrap().to_le_bytes());
        out.extend(name.as_bytes());
        out.extend(u32::try_from(bytes.len()).unwrap().to_le_bytes());
        out.extend(*bytes);
    }
    out
}

/// The PHM2 vertex data's material JSON and texture count.
fn materials_of(data: &[u8]) -> (serde_json::Value, u32) {
    let word =
        |i: usize| u32::from_le_bytes(data[4 + 4 * i..8 + 4 * i].try_into().unwrap()) as usize;
    let (nv, nt, ng, json_len) = (word(0), word(1), word(2), word(3));
    let textures = word(4) as u32;
    let at = 24 + 4 * (nv * 3 + nv * 3 + nv * 2 + nt * 3 + ng * 3);
    (
        serde_json::from_slice(&data[at..at + json_len]).unwrap(),
        textures,
    )
}

#[test]
fn a_mesh_uploaded_with_its_mtl_and_texture_keeps_its_materials() {
    let dir = tempfile::tempdir().unwrap();
    let server = start(dir.path(), &[]);
    let spot = assets().join("spot");
    let obj = std::fs::read(spot.join("spot_triangulated.obj")).unwrap();
    let mtl = std::fs::read(spot.join("spot.mtl")).unwrap();
    let png = std::fs::read(spot.join("spot_texture.png")).unwrap();
    // Alone, the OBJ's MTL is not there: no materials.
    let (status, alone) = post(&server, "/api/upload/spot_triangulated.obj", &obj);
    assert_eq!(status, 200);
    assert_eq!(materials_of(&alone).1, 0);
    let set = upload_set_body(&[
        ("spot_triangulated.obj", &obj),
        ("spot.mtl", &mtl),
        ("spot_texture.png", &png),
    ]);
    let (status, data) = post(&server, "/api/upload-set/spot_triangulated.obj", &set);
    assert_eq!(status, 200, "{}", String::from_utf8_lossy(&data));
    let (materials, textures) = materials_of(&data);
    assert_eq!(textures, 1);
    assert_eq!(materials[0]["name"], "Spot");
    // Kept for CPU renders like a single upload, and its scratch folder is gone.
    assert_eq!(get(&server, "/api/mesh/spot_triangulated.obj").0, 200);
    let pid = server.child.id();
    let left = std::fs::read_dir(std::env::temp_dir())
        .unwrap()
        .filter_map(Result::ok)
        .filter(|e| {
            e.file_name()
                .to_string_lossy()
                .starts_with(&format!("phong-view-{pid}-"))
        })
        .count();
    assert_eq!(left, 0, "scratch folders left behind");
    // Files named by a path, names that are paths, a set without its mesh: 400, named.
    let outside = b"newmtl Spot\nmap_Kd ../../../etc/secret.png\n";
    for (target, body, says) in [
        (
            "/api/upload-set/spot_triangulated.obj",
            upload_set_body(&[("spot_triangulated.obj", &obj), ("spot.mtl", outside)]),
            "spot.mtl names '../../../etc/secret.png', a path",
        ),
        (
            "/api/upload-set/m.obj",
            upload_set_body(&[(
                "m.obj",
                b"mtllib /etc/m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
            )]),
            "a path",
        ),
        (
            "/api/upload-set/spot_triangulated.obj",
            upload_set_body(&[("spot_triangulated.obj", &obj), ("../spot.mtl", &mtl)]),
            "'../spot.mtl' is not a file name",
        ),
        (
            "/api/upload-set/other.obj",
            upload_set_body(&[("spot.mtl", &mtl)]),
            "other.obj is not among the uploaded files",
        ),
        (
            "/api/upload-set/x.obj",
            upload_set_body(&[("x.obj", b"v 0 0 0\n"), ("run.sh", b"")]),
            "run.sh: only meshes",
        ),
    ] {
        let (status, reply) = post(&server, target, &body);
        assert_eq!(status, 400, "{says}");
        let reply = String::from_utf8_lossy(&reply);
        assert!(
            reply.starts_with("error: ") && reply.contains(says),
            "{reply}"
        );
    }
    let head = format!(
        "POST /api/upload-set/big.obj HTTP/1.1\r\nHost: x\r\nContent-Length: {}\r\n\r\n",
        (64 << 20) + 1
    );
    assert_eq!(request(&server, &head, b"").0, 413);
    assert_eq!(get(&server, "/").0, 200, "still serving");
}

#[test]
fn oversized_bodies_get_413_without_being_read() {
    let dir = tempfile::tempdir().unwrap();
    let server = start(dir.path(), &[]);
    let head = format!(
        "POST /api/upload/big.obj HTTP/1.1\r\nHost: x\r\nContent-Length: {}\r\n\r\n",
        (64 << 20) + 1
    );
    // The body is never sent: the reply must come from the Content-Length alone.
    let (status, body) = request(&server, &head, b"");
    assert_eq!(status, 413);
    assert!(String::from_utf8_lossy(&body).contains("64 MiB"));
    let head = "POST /api/render HTTP/1.1\r\nHost: x\r\nContent-Length: 5000000\r\n\r\n";
    assert_eq!(request(&server, head, b"{").0, 413);
    let chunked = "POST /api/render HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n\r\n";
    assert_eq!(request(&server, chunked, b"0\r\n\r\n").0, 411);
    assert_eq!(request(&server, "NONSENSE\r\n\r\n", b"").0, 400);
    assert_eq!(get(&server, "/").0, 200, "still serving");
}

#[test]
fn at_most_two_renders_run_at_once_and_the_rest_get_503() {
    let dir = tempfile::tempdir().unwrap();
    // No waiting for a slot: with eight renders at once, six must be turned away (each 4096²
    // render takes far longer than the requests take to arrive), however fast the renderer is.
    let server = start(dir.path(), &["--render-wait-ms", "0"]);
    let scene = "{\"render\": {\"width\": 4096, \"height\": 4096}, \"objects\": [{\"primitive\": \"sphere\"}]}";
    let statuses: Vec<u16> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..8)
            .map(|_| s.spawn(|| post(&server, "/api/render", scene.as_bytes()).0))
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert!(
        statuses.iter().all(|&s| s == 200 || s == 503),
        "{statuses:?}"
    );
    assert!(statuses.contains(&200), "{statuses:?}");
    assert!(statuses.contains(&503), "{statuses:?}");
    assert_eq!(get(&server, "/").0, 200, "still serving while busy");
}

/// Milliseconds `f` takes.
fn millis(f: impl FnOnce()) -> f64 {
    let start = std::time::Instant::now();
    f();
    start.elapsed().as_secs_f64() * 1e3
}

/// The median of `values`.
fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

#[test]
fn idle_and_trickling_clients_neither_delay_the_page_nor_hold_the_server() {
    let dir = tempfile::tempdir().unwrap();
    let server = start(dir.path(), &["--head-timeout-ms", "1500"]);
    // 500 idle connections (a browser's preconnects hold some), never sending a byte.
    let idle: Vec<TcpStream> = (0..500)
        .map(|_| TcpStream::connect(&server.addr).unwrap())
        .collect();
    // 50 clients trickling a request head a byte at a time, for longer than the head timeout
    // the server was started with.
    let stop = std::sync::atomic::AtomicBool::new(false);
    let head = b"GET /api/scene HTTP/1.1\r\nHost: x\r\nUser-Agent: a-very-slow-client\r\nAccept: */*\r\n\r\n";
    let (page, scene, cut) = std::thread::scope(|s| {
        let tricklers: Vec<_> = (0..50)
            .map(|_| {
                let (stop, addr) = (&stop, &server.addr);
                s.spawn(move || {
                    let mut c = TcpStream::connect(addr).unwrap();
                    let started = std::time::Instant::now();
                    for byte in head.iter().cycle() {
                        if stop.load(std::sync::atomic::Ordering::Relaxed)
                            || started.elapsed() > Duration::from_secs(3)
                            || c.write_all(&[*byte]).is_err()
                        {
                            break;
                        }
                        std::thread::sleep(Duration::from_millis(50));
                    }
                    // Cut off by the head timeout well before 3 s of trickling.
                    started.elapsed() < Duration::from_millis(2900)
                })
            })
            .collect();
        std::thread::sleep(Duration::from_millis(300));
        let page: Vec<f64> = (0..5)
            .map(|_| millis(|| assert_eq!(get(&server, "/").0, 200)))
            .collect();
        let scene: Vec<f64> = (0..5)
            .map(|_| millis(|| assert_eq!(get(&server, "/api/scene").0, 200)))
            .collect();
        let cut: Vec<bool> = tricklers.into_iter().map(|t| t.join().unwrap()).collect();
        stop.store(true, std::sync::atomic::Ordering::Relaxed);
        (page, scene, cut)
    });
    eprintln!(
        "with 500 idle and 50 trickling clients: GET / {page:.1?} ms, GET /api/scene {scene:.1?} ms"
    );
    assert!(median(page) < 200.0 && median(scene) < 200.0);
    let cut = cut.iter().filter(|&&c| c).count();
    assert_eq!(
        cut, 50,
        "only {cut} of 50 trickling clients were cut off by the head timeout"
    );
    drop(idle);
    // Keep-alive: two requests on one connection.
    let mut c = BufReader::new(TcpStream::connect(&server.addr).unwrap());
    for _ in 0..2 {
        c.get_mut()
            .write_all(b"GET /api/scene HTTP/1.1\r\nHost: x\r\n\r\n")
            .unwrap();
        let (status, body) = read_reply(&mut c);
        assert_eq!(status, 200);
        assert!(body.starts_with(b"{"));
    }
}

/// The server's peak resident memory (VmHWM), in MiB.
fn peak_rss_mib(server: &Server) -> f64 {
    let status = std::fs::read_to_string(format!("/proc/{}/status", server.child.id())).unwrap();
    let line = status.lines().find(|l| l.starts_with("VmHWM:")).unwrap();
    let kib: f64 = line.split_whitespace().nth(1).unwrap().parse().unwrap();
    kib / 1024.0
}

#[test]
fn renders_under_load_answer_200_or_503_and_memory_stays_bounded() {
    // PHONG_VIEW_LOAD_SECONDS=30 for the full run of the issue; CI runs 4 s.
    let seconds: u64 = std::env::var("PHONG_VIEW_LOAD_SECONDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(4);
    let dir = tempfile::tempdir().unwrap();
    let server = start(dir.path(), &["--render-wait-ms", "200"]);
    let scene = "{\"render\": {\"width\": 320, \"height\": 240, \"samples\": 4}, \"objects\": [{\"primitive\": \"sphere\"}]}";
    let request = format!(
        "POST /api/render HTTP/1.1\r\nHost: x\r\nContent-Length: {}\r\n\r\n{scene}",
        scene.len()
    );
    let deadline = std::time::Instant::now() + Duration::from_secs(seconds);
    // 20 clients, each posting renders one after the other on its kept-alive connection.
    let statuses: Vec<u16> = std::thread::scope(|s| {
        let clients: Vec<_> = (0..20)
            .map(|_| {
                let (addr, request) = (&server.addr, &request);
                s.spawn(move || {
                    let mut c = BufReader::new(TcpStream::connect(addr).unwrap());
                    let mut statuses = Vec::new();
                    while std::time::Instant::now() < deadline {
                        c.get_mut().write_all(request.as_bytes()).unwrap();
                        statuses.push(read_reply(&mut c).0);
                    }
                    statuses
                })
            })
            .collect();
        clients
            .into_iter()
            .flat_map(|c| c.join().unwrap())
            .collect()
    });
    let ok = statuses.iter().filter(|&&s| s == 200).count();
    let busy = statuses.iter().filter(|&&s| s == 503).count();
    let peak = peak_rss_mib(&server);
    eprintln!(
        "{} renders posted by 20 clients over {seconds} s: {ok} answered 200, {busy} 503; peak RSS {peak:.0} MiB",
        statuses.len()
    );
    assert_eq!(ok + busy, statuses.len(), "{statuses:?}");
    assert!(ok > 0);
    assert!(peak < 1024.0, "peak RSS {peak:.0} MiB");
    assert_eq!(get(&server, "/").0, 200, "still serving");
}
