//! `phong view`: the interactive lighting explorer. A small HTTP server on loopback serves the
//! page embedded from `viewer/` (WebGL2, a port of `shading/phong.rs`) and an API backed by the
//! library: the scene as JSON, vertex data, CPU reference renders and TOML export.
//!
//! Requests are answered by hyper on a tokio runtime (`server`): idle connections cost nothing,
//! slow clients meet deadlines, and loading and rendering run on blocking threads, so a slow
//! CPU render never blocks the page; at most two renders run at once (the rest wait briefly,
//! then get 503).

mod api;
mod assets;
mod http;
mod reply;
mod server;
mod state;
mod upload_set;
mod vertex;

use clap::Args;
use phong::scene::{MeshCache, Scene, mesh_scene};
use state::State;
use std::net::TcpListener;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Options of `phong view`.
#[derive(Args)]
pub struct ViewArgs {
    /// A scene file (TOML, or JSON by extension) or a mesh file (OBJ, PLY, STL, glTF) to open.
    /// Default: the built-in default scene.
    #[arg(value_name = "SCENE.toml | MESH")]
    input: Option<PathBuf>,
    /// Port to listen on [default: a free one].
    #[arg(long)]
    port: Option<u16>,
    /// Address to bind. Anything but loopback exposes the server to the network.
    #[arg(long, default_value = "127.0.0.1")]
    host: String,
    /// How long a CPU render waits for one of the two render slots before the server answers
    /// 503, in milliseconds.
    #[arg(long, value_name = "MS", default_value_t = 3000)]
    render_wait_ms: u64,
    /// How long a client may take to send a request head (and to start the next one on a
    /// kept-alive connection), in milliseconds.
    #[arg(long, value_name = "MS", default_value_t = 10_000, value_parser = clap::value_parser!(u64).range(100..=600_000))]
    head_timeout_ms: u64,
}

/// Whether `path` names a mesh file (by extension) rather than a scene.
fn is_mesh_file(path: &Path) -> bool {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    matches!(ext.as_deref(), Some("obj" | "ply" | "stl" | "gltf" | "glb"))
}

/// The scene to open, its folder and the meshes already loaded.
fn open(input: Option<&Path>) -> Result<(Scene, PathBuf, MeshCache), String> {
    let Some(path) = input else {
        return Ok((Scene::default_scene(), PathBuf::from("."), MeshCache::new()));
    };
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf);
    if !is_mesh_file(path) {
        return Ok((
            Scene::load(path).map_err(|e| e.to_string())?,
            dir,
            MeshCache::new(),
        ));
    }
    let loaded = phong::mesh::load_mesh(path).map_err(|e| e.to_string())?;
    if loaded.mesh.positions.is_empty() {
        return Err(format!("{}: the mesh has no vertices", path.display()));
    }
    let info = phong::mesh::mesh_info(&loaded.mesh);
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let has_materials = !loaded.mesh.face_materials.is_empty();
    let scene = mesh_scene(&name, info.bounds_min, info.bounds_max, has_materials);
    for warning in &loaded.warnings {
        eprintln!("{warning}");
    }
    let mut cache = MeshCache::new();
    cache.insert(dir.join(&name), loaded.mesh);
    Ok((scene, dir, cache))
}

/// Runs the server until the process is stopped.
pub fn run(args: &ViewArgs) -> Result<(), String> {
    let (scene, dir, cache) = open(args.input.as_deref())?;
    let host = if args.host.contains(':') && !args.host.starts_with('[') {
        format!("[{}]", args.host)
    } else {
        args.host.clone()
    };
    let addr = format!("{host}:{}", args.port.unwrap_or(0));
    let listener = TcpListener::bind(&addr).map_err(|e| format!("cannot listen on {addr}: {e}"))?;
    let bound = listener
        .local_addr()
        .map_err(|e| format!("cannot listen on {addr}: {e}"))?;
    if !bound.ip().is_loopback() {
        eprintln!(
            "warning: serving on {bound}, reachable from other machines; the viewer has no authentication"
        );
    }
    say!("phong view: http://{bound}/  (Ctrl-C to stop)");
    let mut state = State::new(scene, dir, cache);
    state.slot_wait = std::time::Duration::from_millis(args.render_wait_ms);
    let head_timeout = std::time::Duration::from_millis(args.head_timeout_ms);
    server::serve(listener, Arc::new(state), head_timeout)
}
