//! What the server answers, as a function of the request alone (no socket): the control page,
//! Rerun's web viewer, and the JSON API described by `assets/server/openapi.json`. Bad input is a
//! `400` with the message `synseek run` would print, and nothing runs.

use std::path::PathBuf;
use std::sync::Arc;

use serde_json::{Value, json};

use super::auth;
use super::runs::{Artifact, Refusal, Runs};
use super::studies::{self, Studies};
use super::submit;
use crate::error::InputError;
use crate::io::export::Format;
use crate::simulation::scenario::{self, Registry};

/// The control page (plain HTML and a little JavaScript, no build step).
pub const PAGE: &str = include_str!("../../../assets/server/index.html");
/// The API's description, kept true by the tests.
pub const OPENAPI: &str = include_str!("../../../assets/server/openapi.json");

/// A request as the routes see it.
#[derive(Debug, Clone, Copy, Default)]
pub struct Request<'a> {
    /// `GET`, `POST`, ...
    pub method: &'a str,
    /// The path, without the query.
    pub path: &'a str,
    /// The query (after `?`).
    pub query: Option<&'a str>,
    /// The `Authorization`, `Cookie` and `Content-Type` headers.
    pub authorization: Option<&'a str>,
    /// The `Cookie` header.
    pub cookie: Option<&'a str>,
    /// The `Content-Type` header.
    pub content_type: Option<&'a str>,
    /// The `Host` header: the name the client used for the server (see [`Api::allowed_hosts`]).
    pub host: Option<&'a str>,
    /// The `Origin` header of a browser's request (see [`cross_origin`]).
    pub origin: Option<&'a str>,
    /// The `Sec-Fetch-Site` header of a browser's request.
    pub fetch_site: Option<&'a str>,
    /// The client's address.
    pub peer: Option<std::net::SocketAddr>,
    /// The body (at most the body limit; the HTTP layer refuses longer ones).
    pub body: &'a [u8],
}

/// What a reply carries.
#[derive(Debug)]
pub enum Body {
    /// Bytes made for this reply.
    Bytes(Vec<u8>),
    /// Bytes of the binary (the page, the viewer).
    Static(&'static [u8]),
    /// A run's file.
    File(PathBuf),
    /// One file of Rerun's web viewer.
    Viewer(Arc<re_web_viewer_server::WebViewerData>, fn(&re_web_viewer_server::WebViewerData) -> &[u8]),
}

/// A reply.
#[derive(Debug)]
pub struct Reply {
    /// The HTTP status.
    pub status: u16,
    /// Its `Content-Type`.
    pub content_type: &'static str,
    /// Other headers.
    pub headers: Vec<(String, String)>,
    /// The body.
    pub body: Body,
}

impl Reply {
    /// A JSON reply.
    pub fn json(status: u16, value: &Value) -> Reply {
        Reply { status, content_type: "application/json", headers: Vec::new(), body: Body::Bytes(serde_json::to_vec_pretty(value).expect("plain JSON")) }
    }

    /// `{"error": message}`.
    pub fn error(status: u16, message: impl std::fmt::Display) -> Reply {
        Reply::json(status, &json!({ "error": message.to_string() }))
    }

    fn with(mut self, name: &str, value: impl Into<String>) -> Reply {
        self.headers.push((name.to_string(), value.into()));
        self
    }
}

/// What the routes serve from.
pub struct Api {
    /// The runs.
    pub runs: Arc<Runs>,
    /// The studies.
    pub studies: Arc<Studies>,
    /// Where scenarios are looked up.
    pub registry: Registry,
    /// `GET /api/scenarios`, computed once.
    pub catalogue: Value,
    /// The gRPC stream's URL (`rerun+http://HOST:PORT/proxy`).
    pub grpc_url: String,
    /// The token every request must present, if any.
    pub token: Option<String>,
    /// The cookie that carries the token, named for the server's port (a second server on another
    /// port of the host has a cookie of its own; browsers share cookies between the ports of a
    /// host).
    pub cookie: String,
    /// The `Host` names the server answers to (`None`: any, for a server bound to every
    /// interface, which the token guards). A server on loopback answers only to names of
    /// loopback: a page on another site that a browser resolves to 127.0.0.1 (DNS rebinding)
    /// presents its own name and is refused.
    pub allowed_hosts: Option<Vec<String>>,
    /// Rerun's web viewer.
    pub viewer: Arc<re_web_viewer_server::WebViewerData>,
    /// The viewer's page as served: without its fonts from the internet (its own fallback fonts
    /// are used), pointed at an examples list of this server's (empty) instead of rerun.io's.
    pub viewer_index: Vec<u8>,
}

/// The `Host` names a server bound to `bind` answers to (see [`Api::allowed_hosts`]): the names
/// of loopback and its own address, with any port (the name is what a rebinding page cannot
/// choose: its own).
pub fn allowed_hosts(bind: std::net::IpAddr) -> Option<Vec<String>> {
    if bind.is_unspecified() {
        return None;
    }
    let mut names = vec!["localhost".to_string(), "127.0.0.1".to_string(), "[::1]".to_string()];
    let own = match bind {
        std::net::IpAddr::V6(v6) => format!("[{v6}]"),
        v4 => v4.to_string(),
    };
    if !names.contains(&own) {
        names.push(own);
    }
    Some(names)
}

/// The name of a `Host` header, without its port (`[::1]:9090` is `[::1]`).
fn host_name(host: &str) -> &str {
    match host.rsplit_once(':') {
        Some((name, port)) if port.bytes().all(|b| b.is_ascii_digit()) && (!name.starts_with('[') || name.ends_with(']')) => name,
        _ => host,
    }
}

/// The viewer's `index.html` as this server serves it (see [`Api::viewer_index`]).
pub fn patched_viewer_index(original: &[u8]) -> Vec<u8> {
    let text = String::from_utf8_lossy(original);
    let kept: Vec<&str> = text.lines().filter(|l| !(l.contains("fonts.googleapis.com") || l.contains("fonts.gstatic.com"))).collect();
    let mut page = kept.join("\n");
    // A stylesheet link spans lines: drop what is left of it.
    page = page.replace("<link\n      rel=\"stylesheet\"\n    />", "");
    page.into_bytes()
}

/// Whether a browser's request comes from another site: its `Origin` is not this server's own
/// (`http://` and the `Host` it used), or the browser says so (`Sec-Fetch-Site: cross-site`).
/// Writes from another site are refused whatever they carry (a cookie, say).
pub fn cross_origin(rq: &Request) -> bool {
    let foreign_origin = rq.origin.is_some_and(|o| match rq.host {
        Some(host) => !o.eq_ignore_ascii_case(&format!("http://{host}")),
        None => true,
    });
    foreign_origin || rq.fetch_site.is_some_and(|s| s.eq_ignore_ascii_case("cross-site"))
}

impl Api {
    /// The viewer's page pointed at the stream.
    pub fn viewer_path(&self) -> String {
        crate::io::record::viewer_path(&self.grpc_url)
    }
}

/// Answers one request.
pub fn handle(api: &Api, rq: &Request) -> Reply {
    if let (Some(allowed), Some(host)) = (&api.allowed_hosts, rq.host)
        && !allowed.iter().any(|a| a.eq_ignore_ascii_case(host_name(host)))
    {
        return Reply::error(403, format!("this server answers to {} only, not to Host {host:?} (a page of another site reaching it through DNS?)", allowed.join(", ")));
    }
    if matches!(rq.method, "POST" | "PUT" | "DELETE" | "PATCH") && cross_origin(rq) {
        return Reply::error(403, "a write from a page of another site is refused (its Origin is not this server's)");
    }
    // Rerun's web viewer is public: its files are Rerun's own, and the stream it reads needs no
    // token. So the page can embed it from another site's name for this host (its own process in
    // the browser: a viewer that ingests a long stream does not block the page), where no cookie
    // of this site is sent.
    let public = rq.path == "/viewer" || rq.path.starts_with("/viewer/") || rq.path == "/signed-in" || rq.path == "/signed-out";
    if let Some(token) = &api.token
        && !public
        && !auth::allows(token, &api.cookie, &auth::Presented { authorization: rq.authorization, query: rq.query, cookie: rq.cookie })
    {
        return Reply::error(401, "this server needs its token: open the URL it printed (with ?token=...), or send `Authorization: Bearer TOKEN`").with("WWW-Authenticate", "Bearer");
    }
    let segments: Vec<&str> = rq.path.trim_start_matches('/').split('/').collect();
    match segments.as_slice() {
        [""] | ["index.html"] => only(rq, &["GET"], || page(api, rq)),
        ["viewer"] => only(rq, &["GET"], || {
            let to = format!("/viewer/{}", rq.query.map(|q| format!("?{q}")).unwrap_or_default());
            Reply { status: 308, content_type: "text/plain", headers: vec![("Location".into(), to)], body: Body::Bytes(Vec::new()) }
        }),
        ["viewer", file] => only(rq, &["GET"], || with_cookie(api, rq, viewer(api, file))),
        // The viewer asks for these two at the root.
        ["signed-in"] => only(rq, &["GET"], || viewer_file(api, "text/html", |v| v.signed_in_html())),
        ["signed-out"] => only(rq, &["GET"], || viewer_file(api, "text/html", |v| v.signed_out_html())),
        ["api", "openapi.json"] => only(rq, &["GET"], || static_file("application/json", OPENAPI.as_bytes())),
        ["api", "server"] => only(rq, &["GET"], || server_info(api)),
        ["api", "scenarios"] => only(rq, &["GET"], || Reply::json(200, &api.catalogue)),
        ["api", "runs"] => match rq.method {
            "GET" | "HEAD" => list_runs(api, rq),
            "POST" => submit_run(api, rq),
            _ => not_allowed(&["GET", "POST"]),
        },
        ["api", "runs", id] => match rq.method {
            "GET" | "HEAD" => refused(api.runs.get(id).map(|info| Reply::json(200, &json!(info)))),
            "DELETE" => refused(api.runs.cancel(id).map(|info| Reply::json(202, &json!(info)))),
            _ => not_allowed(&["GET", "DELETE"]),
        },
        ["api", "runs", id, "recording.rrd"] => only(rq, &["GET"], || file(api, id, &Artifact::Recording, "application/octet-stream")),
        ["api", "runs", id, "summary.json"] => only(rq, &["GET"], || file(api, id, &Artifact::Summary, "application/json")),
        ["api", "runs", id, "arcs", name] => only(rq, &["GET"], || {
            let arc = |stem: &str, format| Artifact::Arc(stem.to_string(), format);
            match (name.strip_suffix(".csv"), name.strip_suffix(".parquet")) {
                (Some(c), _) => file(api, id, &arc(c, Format::Csv), "text/csv"),
                (_, Some(c)) => file(api, id, &arc(c, Format::Parquet), "application/vnd.apache.parquet"),
                _ => Reply::error(404, format!("an arc is CONTROLLER.csv or CONTROLLER.parquet, not {name}")),
            }
        }),
        ["api", "studies"] => match rq.method {
            "GET" | "HEAD" => Reply::json(200, &json!({ "studies": api.studies.list() })),
            "POST" => submit_study(api, rq),
            _ => not_allowed(&["GET", "POST"]),
        },
        ["api", "studies", id] => match rq.method {
            "GET" | "HEAD" => refused(api.studies.get(id).map(|info| Reply::json(200, &json!(info)))),
            "DELETE" => refused(api.studies.cancel(id).map(|info| Reply::json(202, &json!(info)))),
            _ => not_allowed(&["GET", "DELETE"]),
        },
        ["api", "studies", id, "files", name] => only(rq, &["GET"], || refused(api.studies.file(id, name).map(|path| attachment(id, path, content_type_of(name))))),
        _ => Reply::error(404, format!("no such page or API path: {}", rq.path)),
    }
}

/// The `Content-Type` of a study's file, by its extension.
fn content_type_of(name: &str) -> &'static str {
    match name.rsplit_once('.').map(|(_, e)| e) {
        Some("json") => "application/json",
        Some("csv") => "text/csv",
        Some("parquet") => "application/vnd.apache.parquet",
        Some("svg") => "image/svg+xml",
        _ => "application/octet-stream",
    }
}

/// Whether the request's body is declared JSON (also what keeps another site's form from
/// submitting with a visitor's cookie).
fn json_body(rq: &Request) -> bool {
    rq.content_type.is_some_and(|c| c.split(';').next().is_some_and(|m| m.trim().eq_ignore_ascii_case("application/json")))
}

fn submit_study(api: &Api, rq: &Request) -> Reply {
    if !json_body(rq) {
        return Reply::error(415, "send the study as JSON with Content-Type: application/json");
    }
    let spec = match studies::parse(rq.body) {
        Ok(s) => s,
        Err(e) => return bad_input(&e),
    };
    let asked: Value = serde_json::from_slice(rq.body).unwrap_or_default();
    match api.studies.submit(&spec, asked) {
        Ok(info) => Reply::json(202, &json!(info)).with("Location", info.this.clone()),
        Err(e) => accepted_or_not(e),
    }
}

/// The reply to a submission that was not accepted: a refusal, bad input, or a disk that would
/// not take its request.
fn accepted_or_not(e: anyhow::Error) -> Reply {
    match e.downcast::<Refusal>() {
        Ok(r) => refused(Err(r)),
        Err(e) => match e.downcast::<InputError>() {
            Ok(input) => bad_input(&input),
            Err(e) => Reply::error(507, format!("it could not be accepted, and was not: {}", crate::error::one_line(&e))),
        },
    }
}

/// `GET /api/runs`: the newest runs (`limit`, default 100, at most 1000; older ones with
/// `before=<id>`), how many there are, and the version of the table; with `since=<version>`,
/// only the runs that changed after that version (and those running), so that a page that polls
/// each second gets what changed, not every run each time.
fn list_runs(api: &Api, rq: &Request) -> Reply {
    let param = |name: &str| rq.query.and_then(|q| q.split('&').find_map(|kv| kv.strip_prefix(name).and_then(|v| v.strip_prefix('='))));
    let number = |name: &str| -> Result<Option<u64>, Reply> {
        param(name).map(|v| v.parse::<u64>().map_err(|_| Reply::error(400, format!("bad input: {name}: must be a non-negative integer, got {v:?}")))).transpose()
    };
    let (since, limit) = match (number("since"), number("limit")) {
        (Ok(s), Ok(l)) => (s, l.unwrap_or(100)),
        (Err(r), _) | (_, Err(r)) => return r,
    };
    if !(1..=1000).contains(&limit) {
        return Reply::error(400, format!("bad input: limit: must be in 1..=1000, got {limit}"));
    }
    let before = match param("before") {
        None => None,
        Some(id) => match super::runs::number_of(id) {
            Some(n) => Some(n),
            None => return Reply::error(400, format!("bad input: before: must be a run's id such as r000012, got {id:?}")),
        },
    };
    match since {
        Some(v) => {
            let (runs, version) = api.runs.changed_since(v);
            Reply::json(200, &json!({ "runs": runs, "version": version }))
        }
        None => {
            let version = api.runs.version();
            let (runs, total) = api.runs.page(before, limit as usize);
            Reply::json(200, &json!({ "runs": runs, "total": total, "version": version }))
        }
    }
}

/// Runs `answer` if the method is one of `methods`, else `405`.
fn only(rq: &Request, methods: &[&str], answer: impl FnOnce() -> Reply) -> Reply {
    if methods.contains(&rq.method) || (rq.method == "HEAD" && methods.contains(&"GET")) { answer() } else { not_allowed(methods) }
}

fn not_allowed(methods: &[&str]) -> Reply {
    Reply::error(405, format!("allowed: {}", methods.join(", "))).with("Allow", methods.join(", "))
}

fn refused(result: Result<Reply, Refusal>) -> Reply {
    result.unwrap_or_else(|r| match r {
        Refusal::NotFound(why) => Reply::error(404, why),
        Refusal::Conflict(why) => Reply::error(409, why),
        Refusal::Full(waiting, after) => Reply::error(429, format!("the queue is full ({waiting} wait); try again in {after} s")).with("Retry-After", after.to_string()),
    })
}

fn static_file(content_type: &'static str, bytes: &'static [u8]) -> Reply {
    Reply { status: 200, content_type, headers: Vec::new(), body: Body::Static(bytes) }
}

/// The page; opened with a valid `?token=`, it also sets the cookie that its own requests (and
/// the viewer's) carry from then on.
fn page(api: &Api, rq: &Request) -> Reply {
    let reply = Reply { status: 200, content_type: "text/html; charset=utf-8", headers: vec![("Cache-Control".into(), "no-store".into())], body: Body::Static(PAGE.as_bytes()) };
    with_cookie(api, rq, reply)
}

/// `reply` with the token's cookie set, if the request's query carries the server's token (only
/// that: `handle` has checked it, and only a valid token, whose characters `auth::check_token`
/// limits, is ever written into a header).
fn with_cookie(api: &Api, rq: &Request, reply: Reply) -> Reply {
    match (&api.token, auth::query_token(rq.query)) {
        (Some(token), Some(given)) if auth::same(token, given) => reply.with("Set-Cookie", format!("{}={token}; HttpOnly; SameSite=Strict; Path=/", api.cookie)),
        _ => reply,
    }
}

/// Picks one file of the viewer's data.
type Pick = fn(&re_web_viewer_server::WebViewerData) -> &[u8];

fn viewer(api: &Api, file: &str) -> Reply {
    let (content_type, pick): (&'static str, Pick) = match file {
        "" | "index.html" => {
            return Reply { status: 200, content_type: "text/html", headers: Vec::new(), body: Body::Bytes(api.viewer_index.clone()) }.with("rerun-final-length", api.viewer_index.len().to_string());
        }
        // The viewer asks for the examples it lists on its welcome screen (by default from
        // rerun.io; the served page points it here): none.
        "examples_manifest.json" => return static_file("application/json", b"[]"),
        "favicon.ico" => ("image/x-icon", |v| v.favicon()),
        "apple-touch-icon.png" => ("image/png", |v| v.apple_touch_icon()),
        "sw.js" => ("text/javascript", |v| v.sw_js()),
        "re_viewer.js" => ("text/javascript", |v| v.viewer_js()),
        "re_viewer_bg.wasm" => ("application/wasm", |v| v.viewer_wasm()),
        _ => return Reply::error(404, format!("the web viewer has no file {file}")),
    };
    viewer_file(api, content_type, pick)
}

/// One file of the viewer, with the length header its page reads.
fn viewer_file(api: &Api, content_type: &'static str, pick: Pick) -> Reply {
    let length = pick(&api.viewer).len();
    Reply { status: 200, content_type, headers: Vec::new(), body: Body::Viewer(api.viewer.clone(), pick) }.with("rerun-final-length", length.to_string())
}

fn server_info(api: &Api) -> Reply {
    let limits = api.runs.limits();
    let (queued, running) = api.runs.load();
    Reply::json(
        200,
        &json!({
            "version": env!("CARGO_PKG_VERSION"),
            "grpc_url": api.grpc_url,
            "viewer": api.viewer_path(),
            "jobs": limits.jobs,
            "queue": limits.queue,
            "keep": limits.keep,
            "body_limit": limits.body,
            "queued": queued,
            "running": running,
        }),
    )
}

fn submit_run(api: &Api, rq: &Request) -> Reply {
    if !json_body(rq) {
        return Reply::error(415, "send the run as JSON with Content-Type: application/json");
    }
    let prepared = submit::parse(rq.body).and_then(|spec| {
        let selection = submit::selection(&api.registry, &spec)?;
        let prepared = scenario::prepare(selection.load_one("run")?)?;
        api.runs.limits().check_cost(&prepared)?;
        Ok((spec, prepared))
    });
    let (spec, prepared) = match prepared {
        Ok(x) => x,
        Err(e) => return bad_input(&e),
    };
    let asked = json!({"scenario": spec.scenario, "toml": spec.toml, "config": spec.config, "set": spec.set, "controllers": spec.controllers, "seed": spec.seed, "t_end": spec.t_end});
    match api.runs.submit(prepared, asked, false) {
        Ok(info) => Reply::json(202, &json!(info)).with("Location", info.urls.this.clone()),
        Err(e) => accepted_or_not(e),
    }
}

/// `400` with the message `synseek run` prints for the same input.
pub fn bad_input(e: &InputError) -> Reply {
    Reply::error(400, format!("bad input: {e}"))
}

fn file(api: &Api, id: &str, which: &Artifact, content_type: &'static str) -> Reply {
    refused(api.runs.artifact(id, which).map(|path| attachment(id, path, content_type)))
}

/// A run's or a study's file, downloaded as `<id>-<name>`.
fn attachment(id: &str, path: PathBuf, content_type: &'static str) -> Reply {
    let name = path.file_name().map(|n| n.to_string_lossy().to_string()).unwrap_or_default();
    let disposition = format!("attachment; filename=\"{id}-{name}\"");
    Reply { status: 200, content_type, headers: vec![("Content-Disposition".into(), disposition)], body: Body::File(path) }
}
