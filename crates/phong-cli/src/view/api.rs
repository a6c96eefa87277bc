//! The page's API: the opened scene as JSON, vertex data for primitives, scene meshes and
//! uploads, CPU renders of a posted scene (any term) as PNG, and scene JSON → TOML with the
//! serializer the CLI reads.

use super::reply::{Reply, query_value};
use super::state::{State, lock};
use super::{upload_set, vertex};
use phong::mesh::corner_normals::{DEFAULT_CREASE_ANGLE, NoFileNormals, NormalsMode};
use phong::mesh::{Mesh, MeshFormat, load_mesh_bytes};
use phong::scene::{Primitive, Scene, SimplifyDef, primitive_mesh, simplified};
use phong::{Aov, RenderOptions};
use std::path::Path;

/// The file name scene errors name (as `phong render scene.json` would).
const SCENE_NAME: &str = "scene.json";
/// The largest image the viewer renders on the CPU (pixels).
pub const MAX_PIXELS: u64 = 4096 * 4096;
const BINARY: &str = "application/octet-stream";

/// `GET /api/scene`: the opened scene (SPEC §5 keys) as JSON.
pub fn scene(state: &State) -> Reply {
    Reply::ok(
        "application/json",
        state.scene.to_json_string().into_bytes(),
    )
}

/// The largest mesh upload accepted (64 MiB), alone or as a set of files.
pub const UPLOAD_LIMIT: usize = 64 << 20;
/// The largest scene JSON accepted (4 MiB).
pub const SCENE_LIMIT: usize = 4 << 20;

/// `GET /api/limits`: what the server accepts, so the page can refuse before sending:
/// `{"upload_bytes", "scene_bytes", "max_pixels", "max_image_side"}` (the body limits of
/// uploads and scene JSON, the largest image rendered here, the renderer's largest side).
pub fn limits() -> Reply {
    let limits = serde_json::json!({
        "upload_bytes": UPLOAD_LIMIT,
        "scene_bytes": SCENE_LIMIT,
        "max_pixels": MAX_PIXELS,
        "max_image_side": phong::scene::MAX_IMAGE_SIDE,
    });
    Reply::ok("application/json", limits.to_string().into_bytes())
}

/// `GET /api/texture/<name>`: a texture the scene names in an object's `material.texture`
/// (`u32 width, u32 height, RGBA8 texels`, row 0 at v = 0); 404 for anything else.
pub fn texture(state: &State, name: &str) -> Reply {
    let Some(path) = state.scene_texture_path(name) else {
        return Reply::not_found();
    };
    match lock(&state.cache).texture(&path) {
        Ok(image) => Reply::ok(BINARY, vertex::encode_texture(&image)),
        Err(e) => Reply::text(400, format!("error: {e}")),
    }
}

/// `GET /api/primitive/<name>?resolution=N&simplify=...`: a built-in shape's vertex data.
pub fn primitive(name: &str, query: &str) -> Reply {
    let shape = match name {
        "sphere" => Primitive::Sphere,
        "plane" => Primitive::Plane,
        "cube" => Primitive::Cube,
        "torus" => Primitive::Torus,
        _ => return Reply::not_found(),
    };
    let resolution = match query_value(query, "resolution") {
        None => None,
        Some(r) => match r.parse::<u32>() {
            Ok(r) if (1..=4096).contains(&r) && (shape == Primitive::Plane || r >= 3) => Some(r),
            _ => {
                return Reply::text(
                    400,
                    format!("error: resolution must be in [1, 4096], got {r}"),
                );
            }
        },
    };
    let resolution = resolution.filter(|_| shape != Primitive::Cube);
    vertex_reply(&primitive_mesh(shape, resolution), query)
}

/// `?simplify=R` (a ratio in (0, 1]) or `?simplify=triangles:N`, as an object's `simplify` key.
fn simplify_spec(query: &str) -> Result<Option<SimplifyDef>, String> {
    let Some(value) = query_value(query, "simplify") else {
        return Ok(None);
    };
    let spec = match value.strip_prefix("triangles:") {
        Some(n) => n
            .parse::<usize>()
            .ok()
            .filter(|&n| n >= 1)
            .map(|triangles| SimplifyDef::Target { triangles }),
        None => value
            .parse::<f64>()
            .ok()
            .filter(|r| *r > 0.0 && *r <= 1.0)
            .map(SimplifyDef::Ratio),
    };
    spec.map(Some).ok_or_else(|| {
        format!("error: simplify must be a ratio in (0, 1] or triangles:N, got {value}")
    })
}

/// The `normals` and `crease_angle` query parameters (an object's keys, SPEC §6).
fn normals_spec(query: &str) -> Result<(NormalsMode, f32), String> {
    let mode = match query_value(query, "normals").as_deref() {
        None | Some("auto") => NormalsMode::Auto,
        Some("file") => NormalsMode::File,
        Some("smooth") => NormalsMode::Smooth,
        Some("faceted") => NormalsMode::Faceted,
        Some(other) => {
            return Err(format!(
                "error: normals must be auto, file, smooth or faceted, got {other}"
            ));
        }
    };
    let crease = match query_value(query, "crease_angle") {
        None => DEFAULT_CREASE_ANGLE,
        Some(a) => match a.parse::<f32>() {
            Ok(a) if (0.0..=180.0).contains(&a) => a,
            _ => return Err(format!("error: crease_angle must be in [0, 180], got {a}")),
        },
    };
    Ok((mode, crease))
}

/// The vertex data of `mesh`, reduced first when the query asks for it, with the normals the
/// query's `normals` and `crease_angle` give it (as the object's keys do on the CPU).
fn vertex_reply(mesh: &Mesh, query: &str) -> Reply {
    let (spec, (mode, crease)) = match (simplify_spec(query), normals_spec(query)) {
        (Ok(spec), Ok(normals)) => (spec, normals),
        (Err(message), _) | (_, Err(message)) => return Reply::text(400, message),
    };
    let reduced = spec.map(|spec| simplified(mesh, spec));
    let mesh = reduced.as_ref().unwrap_or(mesh);
    match mesh.with_normals(mode, crease) {
        Ok(mesh) => Reply::ok(BINARY, vertex::encode(&mesh)),
        Err(NoFileNormals) => {
            Reply::text(400, "error: normals = \"file\": the mesh has no normals")
        }
    }
}

/// `GET /api/mesh/<name>?simplify=...`: the vertex data of a scene mesh or an uploaded one;
/// 404 for anything else.
pub fn mesh(state: &State, name: &str, query: &str) -> Reply {
    match state.mesh(name) {
        Ok(Some(mesh)) => vertex_reply(&mesh, query),
        Ok(None) => Reply::not_found(),
        Err(message) => Reply::text(400, format!("error: {message}")),
    }
}

/// Parses an uploaded mesh file with the library's loaders, by its name's extension.
fn parse_mesh(bytes: &[u8], name: &str) -> Result<Mesh, String> {
    let format = MeshFormat::from_path(Path::new(name)).ok_or_else(|| {
        format!("{name}: unknown mesh format: expected .obj, .ply, .stl, .gltf or .glb")
    })?;
    load_mesh_bytes(bytes, format, Path::new(name))
        .map(|loaded| loaded.mesh)
        .map_err(|e| e.to_string())
}

/// `POST /api/upload/<name>`: parses the mesh file in the body and answers its vertex data;
/// the mesh is kept under its file name (renamed `upload-<name>` if the scene uses that name)
/// for CPU renders of scenes that use it.
pub fn upload(state: &State, name: &str, body: &[u8]) -> Reply {
    let file = Path::new(name)
        .file_name()
        .map(|f| f.to_string_lossy().into_owned());
    let Some(file) = file.filter(|f| f == name && !f.contains('\\')) else {
        return Reply::text(400, format!("error: '{name}' is not a file name"));
    };
    match parse_mesh(body, &file) {
        Ok(mesh) => keep_upload(state, &file, mesh),
        Err(message) => Reply::text(400, format!("error: {message}")),
    }
}

/// `POST /api/upload-set/<mesh>`: a mesh with the files it names, uploaded together (see
/// `upload_set`); answered and kept as `POST /api/upload/<mesh>` answers and keeps one file.
pub fn upload_set(state: &State, name: &str, body: &[u8]) -> Reply {
    let loaded = upload_set::parse(body).and_then(|files| upload_set::load(name, &files));
    match loaded {
        Ok(mesh) => keep_upload(state, name, mesh),
        Err(message) => Reply::text(400, format!("error: {message}")),
    }
}

/// Keeps uploaded mesh `mesh` under its file name `name` (renamed `upload-<name>` if the
/// scene uses that name) and answers its vertex data.
fn keep_upload(state: &State, name: &str, mesh: Mesh) -> Reply {
    let file = if state.is_scene_mesh(name) {
        format!("upload-{name}")
    } else {
        name.to_string()
    };
    if mesh.indices.is_empty() {
        return Reply::text(400, format!("error: {file}: the mesh has no triangles"));
    }
    let bytes = vertex::encode(&mesh);
    state.add_upload(&file, mesh);
    Reply::ok(BINARY, bytes)
}

/// Parses and checks posted scene JSON; errors read as the CLI prints them.
fn parse_scene(body: &[u8]) -> Result<Scene, Reply> {
    let text = std::str::from_utf8(body).map_err(|_| {
        Reply::text(
            400,
            format!("error: {SCENE_NAME}: the scene is not valid UTF-8 text"),
        )
    })?;
    Scene::from_json_str(text, Path::new(SCENE_NAME))
        .map_err(|e| Reply::text(400, format!("error: {e}")))
}

/// Refuses meshes the server may not read and images too large to render here.
fn check_renderable(state: &State, scene: &Scene) -> Result<(), Reply> {
    for (i, object) in scene.objects.iter().enumerate() {
        let Some(name) = &object.mesh else { continue };
        if state.scene_mesh_path(name).is_none() && !state.is_upload(name) {
            return Err(Reply::text(
                400,
                format!(
                    "error: {SCENE_NAME}: objects[{i}].mesh '{name}' is neither a mesh of the opened scene nor an uploaded one"
                ),
            ));
        }
    }
    let pixels = u64::from(scene.render.width) * u64::from(scene.render.height);
    if pixels > MAX_PIXELS {
        return Err(Reply::text(
            400,
            format!(
                "error: {SCENE_NAME}: render.width × render.height must be at most {MAX_PIXELS} pixels in the viewer, got {pixels}"
            ),
        ));
    }
    Ok(())
}

/// `POST /api/render?aov=TERM`: the CPU renderer's PNG of the posted scene (final image by
/// default); 503 when both render slots stay busy.
pub fn render(state: &State, query: &str, body: &[u8]) -> Reply {
    let aov = match query_value(query, "aov")
        .unwrap_or_else(|| "final".into())
        .parse::<Aov>()
    {
        Ok(aov) => aov,
        Err(message) => return Reply::text(400, format!("error: aov: {message}")),
    };
    let scene = match parse_scene(body).and_then(|s| check_renderable(state, &s).map(|()| s)) {
        Ok(scene) => scene,
        Err(reply) => return reply,
    };
    let Some(_slot) = state.render_slot() else {
        return Reply::text(503, "error: the renderer is busy, try again");
    };
    let world = match scene.to_world_cached(&state.base_dir, &mut lock(&state.cache)) {
        Ok(world) => world,
        Err(e) => return Reply::text(400, format!("error: {e}")),
    };
    let layers: &[Aov] = match aov {
        Aov::Final => &[],
        _ => std::slice::from_ref(&aov),
    };
    let options = RenderOptions {
        layers,
        ..RenderOptions::default()
    };
    let (frame, _) = phong::render(&world, &options);
    let png = frame.png(aov, world.encoding).map_err(|e| e.to_string());
    match png {
        Ok(bytes) => Reply::ok("image/png", bytes),
        Err(message) => Reply::text(500, format!("error: {message}")),
    }
}

/// `POST /api/check`: the posted scene checked by the rules `POST /api/render` applies (the
/// library's parsing and validation, then the viewer's own: meshes it may read, an image it
/// may render). The verdict is the answer, 200 either way: a scene that passes gets every key
/// filled in (the serializer's JSON, as `GET /api/scene` gives it) and the CLI's warnings for
/// likely mistakes, `{"scene": {...}, "warnings": ["warning: ..."]}`; one that fails gets
/// `{"error": "error: ..."}`, the message the CLI prints. The page checks a scene from its URL
/// hash this way before building on it.
pub fn check(state: &State, body: &[u8]) -> Reply {
    let scene = match parse_scene(body).and_then(|s| check_renderable(state, &s).map(|()| s)) {
        Ok(scene) => scene,
        Err(refused) => {
            let message = String::from_utf8_lossy(&refused.body).into_owned();
            let answer = serde_json::json!({ "error": message });
            return Reply::ok("application/json", answer.to_string().into_bytes());
        }
    };
    let mut warnings = Vec::new();
    if scene.lights.is_empty() {
        warnings.push(format!(
            "warning: {SCENE_NAME} has no lights: only the ambient term lights the image"
        ));
    }
    if scene.objects.is_empty() {
        warnings.push(format!(
            "warning: {SCENE_NAME} has no objects: the image is the background only"
        ));
    }
    let checked: serde_json::Value =
        serde_json::from_str(&scene.to_json_string()).expect("a serialised scene is JSON");
    let answer = serde_json::json!({ "scene": checked, "warnings": warnings });
    Reply::ok("application/json", answer.to_string().into_bytes())
}

/// `POST /api/toml`: the posted scene JSON as the TOML `phong render` reads.
pub fn toml(body: &[u8]) -> Reply {
    match parse_scene(body) {
        Ok(scene) => Reply::ok(
            "text/plain; charset=utf-8",
            scene.to_toml_string().into_bytes(),
        ),
        Err(reply) => reply,
    }
}
