//! Requests in, replies out: routing, bodies read with a size limit, and a handler that turns
//! a panic into a 500 so a bad request never takes the server down.

use super::api::{self, SCENE_LIMIT, UPLOAD_LIMIT};
use super::assets::asset;
use super::reply::{Reply, percent_decode};
use super::state::State;
use std::panic::{AssertUnwindSafe, catch_unwind};

/// A request's body as the server received it.
pub struct Incoming<'a> {
    /// The bytes read: all of them, or none when `content_length` is over the route's limit
    /// (such a body is never read).
    pub body: &'a [u8],
    /// Its `Content-Length` (0 when absent).
    pub content_length: usize,
}

impl Incoming<'_> {
    /// No body.
    pub fn empty() -> Incoming<'static> {
        Incoming {
            body: &[],
            content_length: 0,
        }
    }
}

/// The body, refusing (413) one whose `Content-Length` is over `limit` (the server has not
/// read it), and never past `Content-Length`.
fn read_body(incoming: &mut Incoming, limit: usize) -> Result<Vec<u8>, Reply> {
    if incoming.content_length > limit {
        return Err(Reply::text(
            413,
            format!(
                "error: the request body is over the limit of {} MiB",
                limit >> 20
            ),
        ));
    }
    if incoming.body.len() < incoming.content_length {
        return Err(Reply::text(400, "error: the request body ended early"));
    }
    Ok(incoming.body[..incoming.content_length].to_vec())
}

/// The largest body route `method path` reads (0 for those that read none).
pub fn body_limit(method: &str, path: &str) -> usize {
    match (method, path) {
        ("POST", p) if p.starts_with("/api/upload/") || p.starts_with("/api/upload-set/") => {
            UPLOAD_LIMIT
        }
        ("POST", "/api/render" | "/api/toml" | "/api/check") => SCENE_LIMIT,
        _ => 0,
    }
}

/// Routes one request to its handler.
fn route(state: &State, method: &str, url: &str, incoming: &mut Incoming) -> Reply {
    let (raw_path, query) = url.split_once('?').unwrap_or((url, ""));
    let Some(path) = percent_decode(raw_path) else {
        return Reply::not_found();
    };
    let mut post = |limit, f: &dyn Fn(Vec<u8>) -> Reply| match read_body(incoming, limit) {
        Ok(body) => f(body),
        Err(reply) => reply,
    };
    match (method, path.as_str()) {
        ("GET", "/api/scene") => api::scene(state),
        ("GET", "/api/limits") => api::limits(),
        ("GET", p) if p.starts_with("/api/primitive/") => {
            api::primitive(&p["/api/primitive/".len()..], query)
        }
        ("GET", p) if p.starts_with("/api/mesh/") => {
            api::mesh(state, &p["/api/mesh/".len()..], query)
        }
        ("GET", p) if p.starts_with("/api/texture/") => {
            api::texture(state, &p["/api/texture/".len()..])
        }
        ("POST", p) if p.starts_with("/api/upload/") => {
            let name = &p["/api/upload/".len()..];
            post(UPLOAD_LIMIT, &|body| api::upload(state, name, &body))
        }
        ("POST", p) if p.starts_with("/api/upload-set/") => {
            let name = &p["/api/upload-set/".len()..];
            post(UPLOAD_LIMIT, &|body| api::upload_set(state, name, &body))
        }
        ("POST", "/api/render") => post(SCENE_LIMIT, &|body| api::render(state, query, &body)),
        ("POST", "/api/toml") => post(SCENE_LIMIT, &|body| api::toml(&body)),
        ("POST", "/api/check") => post(SCENE_LIMIT, &|body| api::check(state, &body)),
        ("GET", p) => asset(p).map_or_else(Reply::not_found, |(ct, bytes)| {
            Reply::ok(ct, bytes.to_vec())
        }),
        _ => Reply::not_found(),
    }
}

/// Answers one request; a panic in a handler becomes a 500, never a dead server.
pub fn handle(state: &State, method: &str, url: &str, incoming: &mut Incoming) -> Reply {
    catch_unwind(AssertUnwindSafe(|| route(state, method, url, incoming)))
        .unwrap_or_else(|_| Reply::text(500, "error: internal error"))
}
