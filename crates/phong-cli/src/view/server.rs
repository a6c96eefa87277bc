//! The HTTP/1.1 server: a loopback listener, a fixed pool of worker threads, one request per
//! connection. Request heads are parsed with `httparse`; bodies are read only up to their
//! `Content-Length`, which must be within the route's limit (checked before reading).

use super::http::{self, Incoming};
use super::reply::Reply;
use super::state::State;
use std::io::{BufRead, BufReader, Read, Write};
use std::net::{Shutdown, TcpListener, TcpStream};
use std::sync::mpsc::{Receiver, channel};
use std::sync::{Arc, Mutex};
use std::time::Duration;

/// Worker threads answering connections (an idle browser socket holds one for at most
/// [`READ_TIMEOUT`]).
pub const WORKERS: usize = 16;
/// The longest a client may take to send a request.
const READ_TIMEOUT: Duration = Duration::from_secs(10);
/// The largest request head accepted.
const MAX_HEAD: usize = 16 << 10;

/// Serves `listener` until the process ends.
pub fn serve(listener: TcpListener, state: Arc<State>) {
    let (tx, rx) = channel::<TcpStream>();
    let rx = Arc::new(Mutex::new(rx));
    for _ in 0..WORKERS {
        let (rx, state) = (Arc::clone(&rx), Arc::clone(&state));
        std::thread::spawn(move || worker(&rx, &state));
    }
    for stream in listener.incoming().flatten() {
        if tx.send(stream).is_err() {
            break;
        }
    }
}

fn worker(rx: &Mutex<Receiver<TcpStream>>, state: &State) {
    loop {
        let next = super::state::lock(rx).recv();
        let Ok(stream) = next else { return };
        let _ = connection(stream, state);
    }
}

/// Reads the head up to the blank line (at most [`MAX_HEAD`] bytes).
fn read_head(reader: &mut BufReader<TcpStream>) -> std::io::Result<Option<Vec<u8>>> {
    let mut head = Vec::new();
    loop {
        let n = reader.by_ref().take(1024).read_until(b'\n', &mut head)?;
        if n == 0 || head.len() > MAX_HEAD {
            return Ok(None);
        }
        if head.ends_with(b"\r\n\r\n") || head.ends_with(b"\n\n") {
            return Ok(Some(head));
        }
    }
}

/// Answers one request on `stream`, then closes it.
fn connection(stream: TcpStream, state: &State) -> std::io::Result<()> {
    stream.set_read_timeout(Some(READ_TIMEOUT))?;
    stream.set_write_timeout(Some(Duration::from_secs(30)))?;
    let mut reader = BufReader::new(stream.try_clone()?);
    let reply = match read_head(&mut reader)? {
        None => Reply::text(400, "error: malformed or oversized request head"),
        Some(head) => parse_and_route(&head, &mut reader, state),
    };
    let mut out = stream;
    write_reply(&mut out, &reply)?;
    out.flush()?;
    let _ = out.shutdown(Shutdown::Write);
    // Drain a little of what the client may still be sending (an over-limit body), so closing
    // does not reset the connection before it has read the reply.
    let _ = out.set_read_timeout(Some(Duration::from_millis(200)));
    let _ = std::io::copy(&mut reader.take(1 << 20), &mut std::io::sink());
    Ok(())
}

fn parse_and_route(head: &[u8], reader: &mut BufReader<TcpStream>, state: &State) -> Reply {
    let mut headers = [httparse::EMPTY_HEADER; 64];
    let mut req = httparse::Request::new(&mut headers);
    match req.parse(head) {
        Ok(httparse::Status::Complete(_)) => {}
        _ => return Reply::text(400, "error: malformed request"),
    }
    let (Some(method), Some(url)) = (req.method, req.path) else {
        return Reply::text(400, "error: malformed request");
    };
    let header = |name: &str| {
        req.headers
            .iter()
            .find(|h| h.name.eq_ignore_ascii_case(name))
            .map(|h| String::from_utf8_lossy(h.value).trim().to_string())
    };
    if header("Transfer-Encoding").is_some() {
        return Reply::text(411, "error: send the body with a Content-Length");
    }
    let content_length = match header("Content-Length").map(|v| v.parse::<usize>()) {
        None => 0,
        Some(Ok(n)) => n,
        Some(Err(_)) => return Reply::text(400, "error: bad Content-Length"),
    };
    let mut incoming = Incoming {
        body: reader,
        content_length,
    };
    http::handle(state, method, url, &mut incoming)
}

fn reason(status: u16) -> &'static str {
    match status {
        200 => "OK",
        400 => "Bad Request",
        404 => "Not Found",
        411 => "Length Required",
        413 => "Payload Too Large",
        503 => "Service Unavailable",
        _ => "Internal Server Error",
    }
}

fn write_reply(out: &mut TcpStream, reply: &Reply) -> std::io::Result<()> {
    let head = format!(
        "HTTP/1.1 {} {}\r\nContent-Type: {}\r\nContent-Length: {}\r\nCache-Control: no-store\r\nX-Content-Type-Options: nosniff\r\nConnection: close\r\n\r\n",
        reply.status,
        reason(reply.status),
        reply.content_type,
        reply.body.len()
    );
    out.write_all(head.as_bytes())?;
    out.write_all(&reply.body)
}
