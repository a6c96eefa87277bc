//! The page, embedded in the binary from the top-level `viewer/` folder: only these files are
//! ever served as static content (looked up by exact name, so no path reaches the disk).

/// `(URL path, content type, bytes)` of every embedded file.
const ASSETS: &[(&str, &str, &[u8])] = &[
    ("/", HTML, include_bytes!("../../../../viewer/index.html")),
    (
        "/index.html",
        HTML,
        include_bytes!("../../../../viewer/index.html"),
    ),
    (
        "/style.css",
        "text/css; charset=utf-8",
        include_bytes!("../../../../viewer/style.css"),
    ),
    ("/main.js", JS, include_bytes!("../../../../viewer/main.js")),
    ("/gl.js", JS, include_bytes!("../../../../viewer/gl.js")),
    ("/ui.js", JS, include_bytes!("../../../../viewer/ui.js")),
    (
        "/camera.js",
        JS,
        include_bytes!("../../../../viewer/camera.js"),
    ),
    ("/mat.js", JS, include_bytes!("../../../../viewer/mat.js")),
    ("/api.js", JS, include_bytes!("../../../../viewer/api.js")),
    (
        "/state.js",
        JS,
        include_bytes!("../../../../viewer/state.js"),
    ),
    (
        "/lights.js",
        JS,
        include_bytes!("../../../../viewer/lights.js"),
    ),
    (
        "/reference.js",
        JS,
        include_bytes!("../../../../viewer/reference.js"),
    ),
    (
        "/shadow.js",
        JS,
        include_bytes!("../../../../viewer/shadow.js"),
    ),
    (
        "/panels.js",
        JS,
        include_bytes!("../../../../viewer/panels.js"),
    ),
    ("/fit.js", JS, include_bytes!("../../../../viewer/fit.js")),
    (
        "/framing.js",
        JS,
        include_bytes!("../../../../viewer/framing.js"),
    ),
    (
        "/exposure.js",
        JS,
        include_bytes!("../../../../viewer/exposure.js"),
    ),
    (
        "/editor.js",
        JS,
        include_bytes!("../../../../viewer/editor.js"),
    ),
    (
        "/shaders.js",
        JS,
        include_bytes!("../../../../viewer/shaders.js"),
    ),
    (
        "/hashcheck.js",
        JS,
        include_bytes!("../../../../viewer/hashcheck.js"),
    ),
    (
        "/frames.js",
        JS,
        include_bytes!("../../../../viewer/frames.js"),
    ),
    (
        "/vertexdata.js",
        JS,
        include_bytes!("../../../../viewer/vertexdata.js"),
    ),
    (
        "/meshbuild.js",
        JS,
        include_bytes!("../../../../viewer/meshbuild.js"),
    ),
    (
        "/mesh-worker.js",
        JS,
        include_bytes!("../../../../viewer/mesh-worker.js"),
    ),
    (
        "/meshclient.js",
        JS,
        include_bytes!("../../../../viewer/meshclient.js"),
    ),
    (
        "/bufferupload.js",
        JS,
        include_bytes!("../../../../viewer/bufferupload.js"),
    ),
    (
        "/gizmos.js",
        JS,
        include_bytes!("../../../../viewer/gizmos.js"),
    ),
    (
        "/gizmodrag.js",
        JS,
        include_bytes!("../../../../viewer/gizmodrag.js"),
    ),
    (
        "/gizmoshapes.js",
        JS,
        include_bytes!("../../../../viewer/gizmoshapes.js"),
    ),
    (
        "/phong.vert",
        GLSL,
        include_bytes!("../../../../viewer/phong.vert"),
    ),
    (
        "/phong.frag",
        GLSL,
        include_bytes!("../../../../viewer/phong.frag"),
    ),
];

const HTML: &str = "text/html; charset=utf-8";
const JS: &str = "text/javascript; charset=utf-8";
const GLSL: &str = "text/plain; charset=utf-8";

/// The embedded file at URL path `path` (already percent-decoded): its content type and bytes.
pub fn asset(path: &str) -> Option<(&'static str, &'static [u8])> {
    ASSETS
        .iter()
        .find(|(p, _, _)| *p == path)
        .map(|&(_, ct, bytes)| (ct, bytes))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn serves_only_exact_names() {
        assert!(asset("/main.js").is_some());
        assert!(asset("/").is_some());
        for bad in [
            "/../Cargo.toml",
            "/main.js/..",
            "//main.js",
            "/./main.js",
            "main.js",
        ] {
            assert!(asset(bad).is_none(), "{bad}");
        }
    }

    /// Every file of viewer/ is served (a module the page imports but the binary lacks
    /// breaks the page with nothing but a 404).
    #[test]
    fn embeds_every_viewer_file() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../viewer");
        for entry in std::fs::read_dir(dir).unwrap() {
            let name = entry.unwrap().file_name().into_string().unwrap();
            assert!(
                asset(&format!("/{name}")).is_some(),
                "viewer/{name} is not embedded"
            );
        }
    }
}
