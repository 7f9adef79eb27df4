//! The server's HTTP/1.1 socket, on hyper and tokio (both already in the tree through Rerun's
//! gRPC server): every connection is a task, not a thread, so a client that sends its headers or
//! its body slowly, or nothing at all, holds nobody else up. Each request's headers must arrive
//! within [`HEADER_TIMEOUT`] and fit in [`HEADER_LIMIT`] bytes (else `408` or `431` and the
//! connection closes), a body over the limit is refused with `413` before it is read, and a body
//! must arrive within [`BODY_TIMEOUT`]. The routes (`routes`) are plain functions and run on the
//! blocking pool; a panic in one (a bug) is a `500`, never a dead server.

use std::convert::Infallible;
use std::net::SocketAddr;
use std::pin::Pin;
use std::sync::Arc;
use std::task::{Context, Poll};
use std::time::Duration;

use anyhow::Context as _;
use bytes::Bytes;
use http_body_util::BodyExt as _;
use hyper::body::{Body as HttpBody, Frame, Incoming};

use super::routes::{Api, Body, Reply, Request, handle};

/// The most bytes of a request's line and headers together.
pub const HEADER_LIMIT: usize = 64 * 1024;
/// How long a client has for a request's headers (and an idle connection for its next request).
pub const HEADER_TIMEOUT: Duration = Duration::from_secs(10);
/// How long a client has for a request's body, once its headers are in.
pub const BODY_TIMEOUT: Duration = Duration::from_secs(30);
/// Connections served at once; more wait to be accepted.
pub const MAX_CONNECTIONS: usize = 512;
/// The slices a file or the viewer's wasm is sent in.
const SLICE: usize = 64 * 1024;

/// A running HTTP server; dropping it stops it.
pub struct HttpServer {
    stop: Option<tokio::sync::oneshot::Sender<()>>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl HttpServer {
    /// Listens on `addr` and answers from `api`, refusing bodies over `body_limit` bytes.
    pub fn start(addr: SocketAddr, api: Arc<Api>, body_limit: usize) -> anyhow::Result<HttpServer> {
        let listener = std::net::TcpListener::bind(addr).with_context(|| format!("cannot listen on {addr}"))?;
        listener.set_nonblocking(true)?;
        let runtime = tokio::runtime::Builder::new_multi_thread().worker_threads(2).thread_name("synseek-http").enable_all().build().context("the HTTP server's runtime")?;
        let (stop, stopped) = tokio::sync::oneshot::channel();
        let thread = std::thread::Builder::new().name("synseek-http-accept".into()).spawn(move || {
            runtime.block_on(accept(listener, api, body_limit, stopped));
            // Connections still open are dropped with the runtime.
            runtime.shutdown_timeout(Duration::from_secs(1));
        })?;
        Ok(HttpServer { stop: Some(stop), thread: Some(thread) })
    }
}

impl Drop for HttpServer {
    fn drop(&mut self) {
        if let Some(stop) = self.stop.take() {
            let _ = stop.send(());
        }
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// Accepts connections until `stopped`, each served by a task of its own.
async fn accept(listener: std::net::TcpListener, api: Arc<Api>, body_limit: usize, mut stopped: tokio::sync::oneshot::Receiver<()>) {
    let Ok(listener) = tokio::net::TcpListener::from_std(listener) else { return };
    let places = Arc::new(tokio::sync::Semaphore::new(MAX_CONNECTIONS));
    loop {
        let place = tokio::select! {
            _ = &mut stopped => return,
            place = places.clone().acquire_owned() => match place { Ok(p) => p, Err(_) => return },
        };
        let (stream, peer) = tokio::select! {
            _ = &mut stopped => return,
            accepted = listener.accept() => match accepted {
                Ok(a) => a,
                // Out of file descriptors, say: try again shortly rather than spin.
                Err(_) => { tokio::time::sleep(Duration::from_millis(50)).await; continue }
            },
        };
        let api = api.clone();
        tokio::spawn(async move {
            let _place = place;
            let service = hyper::service::service_fn(move |rq| respond(api.clone(), rq, body_limit, peer));
            let _ = hyper::server::conn::http1::Builder::new()
                .timer(hyper_util::rt::TokioTimer::new())
                .header_read_timeout(HEADER_TIMEOUT)
                .max_buf_size(HEADER_LIMIT)
                .serve_connection(hyper_util::rt::TokioIo::new(stream), service)
                .await;
        });
    }
}

/// Reads one request's body (within the limit and the time), routes it on the blocking pool and
/// answers.
async fn respond(api: Arc<Api>, rq: hyper::Request<Incoming>, body_limit: usize, peer: SocketAddr) -> Result<hyper::Response<Sent>, Infallible> {
    let (parts, body) = rq.into_parts();
    let declared = parts.headers.get(hyper::header::CONTENT_LENGTH).and_then(|v| v.to_str().ok()).and_then(|v| v.parse::<u64>().ok());
    let reply = if declared.is_some_and(|n| n > body_limit as u64) {
        too_large(body_limit)
    } else {
        match tokio::time::timeout(BODY_TIMEOUT, http_body_util::Limited::new(body, body_limit).collect()).await {
            Err(_) => closing(Reply::error(408, format!("the request body did not arrive within {} s", BODY_TIMEOUT.as_secs()))),
            Ok(Err(e)) if e.downcast_ref::<http_body_util::LengthLimitError>().is_some() => too_large(body_limit),
            Ok(Err(e)) => closing(Reply::error(400, format!("cannot read the request body: {e}"))),
            Ok(Ok(collected)) => {
                let body = collected.to_bytes();
                let routed = tokio::task::spawn_blocking(move || {
                    let header = |name: &str| parts.headers.get(name).and_then(|v| v.to_str().ok()).map(str::to_string);
                    let (authorization, cookie, content_type, host, origin, fetch_site) =
                        (header("authorization"), header("cookie"), header("content-type"), header("host"), header("origin"), header("sec-fetch-site"));
                    let method = parts.method.as_str().to_ascii_uppercase();
                    let request = Request {
                        method: &method,
                        path: parts.uri.path(),
                        query: parts.uri.query(),
                        authorization: authorization.as_deref(),
                        cookie: cookie.as_deref(),
                        content_type: content_type.as_deref(),
                        host: host.as_deref(),
                        origin: origin.as_deref(),
                        fetch_site: fetch_site.as_deref(),
                        peer: Some(peer),
                        body: &body,
                    };
                    std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| handle(&api, &request)))
                        .unwrap_or_else(|_| Reply::error(500, "internal error (this is a bug; the message is on the server's standard error)"))
                })
                .await;
                routed.unwrap_or_else(|_| Reply::error(500, "internal error (this is a bug; the message is on the server's standard error)"))
            }
        }
    };
    Ok(response(reply))
}

/// `413`, and the connection closed (its body was not read).
fn too_large(limit: usize) -> Reply {
    closing(Reply::error(413, format!("the request body is over the limit of {limit} bytes (--body-limit)")))
}

fn closing(mut r: Reply) -> Reply {
    r.headers.push(("Connection".into(), "close".into()));
    r
}

/// `reply` as hyper's response, with its length (never chunked, so that a download knows its
/// size); hyper leaves the body out of an answer to `HEAD`.
fn response(reply: Reply) -> hyper::Response<Sent> {
    let (body, length): (Sent, u64) = match reply.body {
        Body::Bytes(b) => {
            let n = b.len() as u64;
            (Sent::Whole(Some(Bytes::from(b))), n)
        }
        Body::Static(b) => (Sent::Whole(Some(Bytes::from_static(b))), b.len() as u64),
        Body::Viewer(data, pick) => {
            let n = pick(&data).len() as u64;
            (Sent::Sliced(Box::new(Shared { data, pick, at: 0 }), n), n)
        }
        Body::File(path) => match std::fs::File::open(&path).and_then(|f| f.metadata().map(|m| (f, m.len()))) {
            Ok((f, n)) => (Sent::Sliced(Box::new(f), n), n),
            Err(e) => return response(Reply::error(404, format!("cannot read {}: {e}", path.display()))),
        },
    };
    let mut builder = hyper::Response::builder().status(reply.status).header("Content-Type", reply.content_type).header("X-Content-Type-Options", "nosniff").header("Content-Length", length);
    for (k, v) in &reply.headers {
        if let (Ok(k), Ok(v)) = (hyper::header::HeaderName::from_bytes(k.as_bytes()), hyper::header::HeaderValue::from_str(v)) {
            builder = builder.header(k, v);
        }
    }
    builder.body(body).unwrap_or_else(|_| hyper::Response::new(Sent::Whole(None)))
}

/// A reply's body: bytes at once, or a reader sent in slices.
pub enum Sent {
    /// The whole body (taken when sent).
    Whole(Option<Bytes>),
    /// A file or a file of the viewer, and the bytes left to send.
    Sliced(Box<dyn std::io::Read + Send + Sync>, u64),
}

impl HttpBody for Sent {
    type Data = Bytes;
    type Error = std::io::Error;

    fn poll_frame(self: Pin<&mut Self>, _cx: &mut Context<'_>) -> Poll<Option<Result<Frame<Bytes>, std::io::Error>>> {
        match self.get_mut() {
            Sent::Whole(b) => Poll::Ready(b.take().map(|b| Ok(Frame::data(b)))),
            Sent::Sliced(_, 0) => Poll::Ready(None),
            Sent::Sliced(reader, left) => {
                // Local files and memory: a slice reads at once.
                let mut buf = vec![0u8; SLICE.min(*left as usize)];
                match reader.read(&mut buf) {
                    Ok(0) => Poll::Ready(Some(Err(std::io::Error::new(std::io::ErrorKind::UnexpectedEof, "the file got shorter while it was sent")))),
                    Ok(n) => {
                        buf.truncate(n);
                        *left -= n as u64;
                        Poll::Ready(Some(Ok(Frame::data(Bytes::from(buf)))))
                    }
                    Err(e) => Poll::Ready(Some(Err(e))),
                }
            }
        }
    }

    fn is_end_stream(&self) -> bool {
        matches!(self, Sent::Whole(None) | Sent::Sliced(_, 0))
    }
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
