//! The HTTP/1.1 server: hyper on a tokio runtime. A connection costs a small task, not a
//! thread, so idle sockets (a browser's preconnects, keep-alive) cost nothing; every request
//! head must arrive within the head timeout (`phong view --head-timeout-ms`, 10 s by default:
//! hyper's header read timeout, which also closes a connection left idle that long) and every
//! body within [`BODY_TIMEOUT`]; keep-alive works.
//!
//! Work is split by what it waits on: the page's files and the scene JSON are answered on the
//! runtime's threads at once; everything that loads, simplifies or renders runs on a bounded
//! pool of blocking threads ([`BLOCKING_THREADS`]), where the render slots of
//! [`State::render_slot`] keep at most two CPU renders running. What the server holds is
//! bounded: at most [`MAX_CONNECTIONS`] connections (more wait in the listen backlog), at most
//! [`BODIES_AT_ONCE`] request bodies being read or handled at once (the others get 503 after
//! [`BODY_WAIT`]), each within its route's limit (413 from the `Content-Length` alone).

use super::http::{self, Incoming, body_limit};
use super::reply::Reply;
use super::state::State;
use http_body_util::{BodyExt, Full, Limited};
use hyper::body::{Bytes, Incoming as Body};
use hyper::header::{CACHE_CONTROL, CONTENT_LENGTH, CONTENT_TYPE, HeaderValue, TRANSFER_ENCODING};
use hyper::server::conn::http1;
use hyper::service::service_fn;
use hyper::{Request, Response, StatusCode};
use hyper_util::rt::{TokioIo, TokioTimer};
use std::convert::Infallible;
use std::net::TcpListener;
use std::sync::Arc;
use std::time::Duration;
use tokio::sync::Semaphore;

/// The longest a client may take to send a request body.
const BODY_TIMEOUT: Duration = Duration::from_secs(60);
/// The largest request head accepted (hyper's read buffer).
const MAX_HEAD: usize = 16 << 10;
/// Connections served at once.
const MAX_CONNECTIONS: usize = 2048;
/// Threads for requests that load, simplify or render.
const BLOCKING_THREADS: usize = 16;
/// Request bodies read or handled at once (each at most its route's limit).
const BODIES_AT_ONCE: usize = 8;
/// How long a request with a body waits for one of the [`BODIES_AT_ONCE`] before it gets 503.
const BODY_WAIT: Duration = Duration::from_secs(5);
/// Runtime threads: accepting, parsing, and answering what needs no blocking thread.
const RUNTIME_THREADS: usize = 2;

/// What every connection task shares.
struct Shared {
    state: Arc<State>,
    connections: Arc<Semaphore>,
    bodies: Semaphore,
    /// The longest a client may take to send a request head.
    head_timeout: Duration,
}

/// Serves `listener` until the process ends, each request head due within `head_timeout`.
pub fn serve(
    listener: TcpListener,
    state: Arc<State>,
    head_timeout: Duration,
) -> Result<(), String> {
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(RUNTIME_THREADS)
        .max_blocking_threads(BLOCKING_THREADS)
        .enable_io()
        .enable_time()
        .build()
        .map_err(|e| format!("cannot start the server: {e}"))?;
    let shared = Arc::new(Shared {
        state,
        connections: Arc::new(Semaphore::new(MAX_CONNECTIONS)),
        bodies: Semaphore::new(BODIES_AT_ONCE),
        head_timeout,
    });
    runtime.block_on(accept_loop(listener, shared))
}

async fn accept_loop(listener: TcpListener, shared: Arc<Shared>) -> Result<(), String> {
    listener
        .set_nonblocking(true)
        .map_err(|e| format!("cannot serve: {e}"))?;
    let listener =
        tokio::net::TcpListener::from_std(listener).map_err(|e| format!("cannot serve: {e}"))?;
    loop {
        let Ok(permit) = Arc::clone(&shared.connections).acquire_owned().await else {
            return Ok(());
        };
        let stream = match listener.accept().await {
            Ok((stream, _)) => stream,
            // Out of file descriptors or a connection reset before it was accepted: the
            // listener is fine; try again shortly.
            Err(_) => {
                tokio::time::sleep(Duration::from_millis(20)).await;
                continue;
            }
        };
        let _ = stream.set_nodelay(true);
        let shared = Arc::clone(&shared);
        tokio::spawn(async move {
            let service = service_fn(|request| answer(Arc::clone(&shared), request));
            let _ = http1::Builder::new()
                .timer(TokioTimer::new())
                .header_read_timeout(shared.head_timeout)
                .max_buf_size(MAX_HEAD)
                .keep_alive(true)
                .serve_connection(TokioIo::new(stream), service)
                .await;
            drop(permit);
        });
    }
}

/// Answers one request.
async fn answer(
    shared: Arc<Shared>,
    request: Request<Body>,
) -> Result<Response<Full<Bytes>>, Infallible> {
    let reply = route(&shared, request).await;
    Ok(response(reply))
}

async fn route(shared: &Arc<Shared>, request: Request<Body>) -> Reply {
    let method = request.method().as_str().to_string();
    let target = request.uri().path_and_query().map_or_else(
        || request.uri().path().to_string(),
        |pq| pq.as_str().to_string(),
    );
    let path = target.split('?').next().unwrap_or("");
    let limit = body_limit(&method, path);
    if request.headers().contains_key(TRANSFER_ENCODING) {
        return Reply::text(411, "error: send the body with a Content-Length");
    }
    let content_length = match request
        .headers()
        .get(CONTENT_LENGTH)
        .map(|v| v.to_str().ok().and_then(|s| s.trim().parse::<usize>().ok()))
    {
        None => 0,
        Some(Some(n)) => n,
        Some(None) => return Reply::text(400, "error: bad Content-Length"),
    };
    if content_length == 0 && !needs_blocking(&method, path) {
        // The page's files and the scene: nothing to read, nothing to wait for.
        return http::handle(&shared.state, &method, &target, &mut Incoming::empty());
    }
    if content_length > limit {
        // Refused from the Content-Length alone (the handler says which limit).
        let mut incoming = Incoming {
            body: &[],
            content_length,
        };
        return http::handle(&shared.state, &method, &target, &mut incoming);
    }
    let Ok(Ok(_body_permit)) = tokio::time::timeout(BODY_WAIT, shared.bodies.acquire()).await
    else {
        return Reply::text(503, "error: the server is busy; try again");
    };
    let body = if content_length == 0 {
        Bytes::new()
    } else {
        let read = Limited::new(request.into_body(), content_length).collect();
        match tokio::time::timeout(BODY_TIMEOUT, read).await {
            Ok(Ok(collected)) => collected.to_bytes(),
            Ok(Err(e)) => return Reply::text(400, format!("error: cannot read the request: {e}")),
            Err(_) => return Reply::text(408, "error: the request body took too long"),
        }
    };
    let shared = Arc::clone(shared);
    let work = tokio::task::spawn_blocking(move || {
        let mut incoming = Incoming {
            body: &body,
            content_length,
        };
        http::handle(&shared.state, &method, &target, &mut incoming)
    });
    work.await
        .unwrap_or_else(|_| Reply::text(500, "error: internal error"))
}

/// Whether a bodiless request loads, simplifies or renders (and so runs on a blocking thread).
fn needs_blocking(method: &str, path: &str) -> bool {
    method != "GET"
        || ["/api/mesh/", "/api/primitive/", "/api/texture/"]
            .iter()
            .any(|p| path.starts_with(p))
}

fn response(reply: Reply) -> Response<Full<Bytes>> {
    let status = StatusCode::from_u16(reply.status).unwrap_or(StatusCode::INTERNAL_SERVER_ERROR);
    let mut response = Response::new(Full::new(Bytes::from(reply.body)));
    *response.status_mut() = status;
    let headers = response.headers_mut();
    headers.insert(CONTENT_TYPE, HeaderValue::from_static(reply.content_type));
    headers.insert(CACHE_CONTROL, HeaderValue::from_static("no-store"));
    headers.insert(
        hyper::header::X_CONTENT_TYPE_OPTIONS,
        HeaderValue::from_static("nosniff"),
    );
    response
}
