//! Requests in, replies out: routing, bodies read with a size limit, and a handler that turns
//! a panic into a 500 so a bad request never takes the server down.

use super::api;
use super::assets::asset;
use super::reply::{Reply, percent_decode};
use super::state::State;
use std::io::Read;
use std::panic::{AssertUnwindSafe, catch_unwind};

/// A request's body, not yet read.
pub struct Incoming<'a> {
    /// Where the body's bytes come from.
    pub body: &'a mut dyn Read,
    /// Its `Content-Length` (0 when absent).
    pub content_length: usize,
}

/// The largest mesh upload accepted (64 MiB).
pub const UPLOAD_LIMIT: usize = 64 << 20;
/// The largest scene JSON accepted (4 MiB).
pub const SCENE_LIMIT: usize = 4 << 20;

/// Reads the body, refusing (413) one whose `Content-Length` is over `limit` without reading
/// it, and never reading past `Content-Length`.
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
    let mut body = Vec::with_capacity(incoming.content_length);
    incoming
        .body
        .take(incoming.content_length as u64)
        .read_to_end(&mut body)
        .map_err(|e| Reply::text(400, format!("error: cannot read the request: {e}")))?;
    if body.len() < incoming.content_length {
        return Err(Reply::text(400, "error: the request body ended early"));
    }
    Ok(body)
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
        ("POST", "/api/render") => post(SCENE_LIMIT, &|body| api::render(state, query, &body)),
        ("POST", "/api/toml") => post(SCENE_LIMIT, &|body| api::toml(&body)),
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
