//! The server's HTTP/1.1 socket (tiny_http, the server Rerun's own web viewer uses): a few threads
//! take requests, refuse bodies over the limit (`413`) before reading them, hand the rest to
//! `routes`, and write the reply. A panic in a route (a bug) is a `500`, never a dead thread.

use std::io::Read as _;
use std::net::SocketAddr;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::thread::JoinHandle;

use anyhow::Context as _;

use super::routes::{Api, Body, Reply, Request, handle};

/// Threads that answer requests: a download of the viewer's wasm (40 MB) holds one, and the page,
/// its polls and a few downloads must still be answered meanwhile.
pub const THREADS: usize = 16;

/// A running HTTP server; dropping it stops it.
pub struct HttpServer {
    server: Arc<tiny_http::Server>,
    stop: Arc<AtomicBool>,
    threads: Vec<JoinHandle<()>>,
}

impl HttpServer {
    /// Listens on `addr` and answers from `api`, refusing bodies over `body_limit` bytes.
    pub fn start(addr: SocketAddr, api: Arc<Api>, body_limit: usize) -> anyhow::Result<HttpServer> {
        let server = Arc::new(tiny_http::Server::http(addr).map_err(|e| anyhow::anyhow!("{e}")).with_context(|| format!("cannot listen on {addr}"))?);
        let stop = Arc::new(AtomicBool::new(false));
        let threads = (0..THREADS)
            .map(|k| {
                let (server, stop, api) = (server.clone(), stop.clone(), api.clone());
                std::thread::Builder::new()
                    .name(format!("synseek-http-{k}"))
                    .spawn(move || {
                        while let Ok(rq) = server.recv() {
                            if stop.load(Ordering::SeqCst) {
                                break;
                            }
                            answer(&api, rq, body_limit);
                        }
                    })
                    .expect("a thread for the HTTP server")
            })
            .collect();
        Ok(HttpServer { server, stop, threads })
    }
}

impl Drop for HttpServer {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::SeqCst);
        for _ in &self.threads {
            self.server.unblock();
        }
        for t in self.threads.drain(..) {
            let _ = t.join();
        }
    }
}

/// Reads, routes and answers one request.
fn answer(api: &Api, mut rq: tiny_http::Request, body_limit: usize) {
    let header = |name: &'static str| rq.headers().iter().find(|h| h.field.equiv(name)).map(|h| h.value.as_str().to_string());
    let (authorization, cookie, content_type) = (header("Authorization"), header("Cookie"), header("Content-Type"));
    let method = rq.method().as_str().to_ascii_uppercase();
    let url = rq.url().to_string();
    let (path, query) = match url.split_once('?') {
        Some((p, q)) => (p.to_string(), Some(q.to_string())),
        None => (url.clone(), None),
    };
    let reply = if rq.body_length().is_some_and(|n| n > body_limit) {
        too_large(body_limit)
    } else {
        let mut body = Vec::new();
        match rq.as_reader().take(body_limit as u64 + 1).read_to_end(&mut body) {
            Err(e) => Reply::error(400, format!("cannot read the request body: {e}")),
            Ok(_) if body.len() > body_limit => too_large(body_limit),
            Ok(_) => {
                let request = Request {
                    method: &method,
                    path: &path,
                    query: query.as_deref(),
                    authorization: authorization.as_deref(),
                    cookie: cookie.as_deref(),
                    content_type: content_type.as_deref(),
                    body: &body,
                };
                std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| handle(api, &request)))
                    .unwrap_or_else(|_| Reply::error(500, "internal error (this is a bug; the message is on the server's standard error)"))
            }
        }
    };
    // A client that went away is no failure of the server.
    let _ = respond(rq, reply);
}

fn too_large(limit: usize) -> Reply {
    let mut r = Reply::error(413, format!("the request body is over the limit of {limit} bytes (--body-limit)"));
    r.headers.push(("Connection".into(), "close".into()));
    r
}

/// Writes `reply`, with its length (never chunked, so that a download knows its size); tiny_http
/// leaves the body out of an answer to `HEAD`.
fn respond(rq: tiny_http::Request, reply: Reply) -> std::io::Result<()> {
    let mut headers = vec![header("Content-Type", reply.content_type), header("X-Content-Type-Options", "nosniff")];
    headers.extend(reply.headers.iter().map(|(k, v)| header(k, v)));
    let (reader, length): (Box<dyn std::io::Read + Send>, usize) = match reply.body {
        Body::Bytes(b) => {
            let n = b.len();
            (Box::new(std::io::Cursor::new(b)), n)
        }
        Body::Static(b) => (Box::new(b), b.len()),
        Body::Viewer(data, pick) => {
            let n = pick(&data).len();
            (Box::new(Shared { data, pick, at: 0 }), n)
        }
        Body::File(path) => match std::fs::File::open(&path).and_then(|f| f.metadata().map(|m| (f, m.len() as usize))) {
            Ok((f, n)) => (Box::new(f), n),
            Err(e) => {
                let r = Reply::error(404, format!("cannot read {}: {e}", path.display()));
                return respond(rq, r);
            }
        },
    };
    let response = tiny_http::Response::new(tiny_http::StatusCode(reply.status), headers, reader, Some(length), None).with_chunked_threshold(usize::MAX);
    rq.respond(response)
}

fn header(name: &str, value: &str) -> tiny_http::Header {
    tiny_http::Header::from_bytes(name.as_bytes(), value.as_bytes()).unwrap_or_else(|()| tiny_http::Header::from_bytes(&b"X-Invalid-Header"[..], &b"1"[..]).expect("a valid header"))
}

/// A file of the viewer, read from the data the server holds (no copy of its 40 MB).
struct Shared {
    data: Arc<re_web_viewer_server::WebViewerData>,
    pick: fn(&re_web_viewer_server::WebViewerData) -> &[u8],
    at: usize,
}

impl std::io::Read for Shared {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let bytes = (self.pick)(&self.data);
        let n = buf.len().min(bytes.len() - self.at);
        buf[..n].copy_from_slice(&bytes[self.at..self.at + n]);
        self.at += n;
        Ok(n)
    }
}
