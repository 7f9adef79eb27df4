//! The simulation server, the library form of `synseek serve`. It hosts a gRPC stream of its own
//! that Rerun viewers watch (`rerun --connect rerun+http://HOST:PORT/proxy`), runs what it is
//! given, each run as its own recording in that stream, and keeps every run's files under `out`.
//! With `web`, one HTTP port serves a control page, a JSON API that takes runs (`routes`, described
//! by `assets/server/openapi.json`) and Rerun's web viewer, so that a browser is all a user needs.
//!
//! The parts: `runs` (the queue, the workers and the table of runs, on disk whole), `studies`
//! (the same for studies, each with a stop of its own), `submit` (a
//! request body read into the `Selection` that `run` checks), `catalogue` (the scenarios and their
//! parameters), `routes` (the answers), `http` (the socket) and `auth` (the token).

pub mod auth;
pub mod catalogue;
pub mod http;
pub mod routes;
pub mod runs;
pub mod stream;
pub mod studies;
pub mod submit;

use std::io::Write as _;
use std::net::{IpAddr, SocketAddr};
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;

use anyhow::{Context, Result};

use crate::app::run::{Outcome, prepare_all};
use crate::error::InputError;
use crate::io::live::Sink;
use crate::simulation::interrupt::{self, Interrupted};
use crate::simulation::scenario::Selection;
use runs::{Limits, Runs};

/// What `serve` is asked to do.
#[derive(Debug, Clone, PartialEq)]
pub struct ServeRequest {
    /// The scenarios to run at once (none: only what the API is given).
    pub selection: Selection,
    /// The address to listen on: 127.0.0.1 serves this machine only.
    pub bind: String,
    /// The gRPC stream's port (the viewer's default is 9876).
    pub port: u16,
    /// Also serve the page, the API and the web viewer over HTTP on this port.
    pub web: Option<u16>,
    /// The token of the page and the API (required beyond loopback: generated if not given).
    pub token: Option<String>,
    /// Where every run's folder goes.
    pub out: PathBuf,
    /// The queue, the runs at once, what stays in memory, the body limit.
    pub limits: Limits,
}

/// `synseek serve`: serves until a signal. Returns how the runs named at the start ended (the
/// signal that stops an idle server is its normal end); a signal that cuts runs is an
/// interruption (exit 130), after the cut runs' files are written.
pub fn serve(args: &ServeRequest) -> Result<Outcome> {
    args.limits.check()?;
    if args.port == 0 {
        return Err(InputError::new("--port", "must be in 1..=65535 (a viewer has to know the port)").into());
    }
    if let Some(web) = args.web
        && (web == 0 || web == args.port)
    {
        return Err(InputError::new("--web-port", format!("must be in 1..=65535 and differ from --port {} (a browser has to know the port)", args.port)).into());
    }
    let ip: IpAddr =
        args.bind.parse().map_err(|e| InputError::new("--bind", format!("`{}` is not an IP address ({e}); e.g. 127.0.0.1 (this machine only) or 0.0.0.0 (every interface)", args.bind)))?;
    if let Some(t) = &args.token {
        auth::check_token(t)?;
    }
    let named = !args.selection.names.is_empty() || args.selection.config.is_some() || args.selection.config_text.is_some();
    if !named && args.web.is_none() {
        return Err(InputError::new("scenarios", "name the scenarios to serve (see `synseek list`), or give --web to take runs from a browser or the HTTP API").into());
    }
    let prepared = if named { prepare_all(&args.selection)? } else { Vec::new() };
    for p in &prepared {
        args.limits.check_cost(p)?;
    }
    let addr = SocketAddr::new(ip, args.port);
    let token = match (&args.token, ip.is_loopback()) {
        (Some(t), _) => Some(t.clone()),
        (None, false) if args.web.is_some() => Some(auth::generate()?),
        (None, _) => None,
    };
    // The folder first (a second server on it, or one that cannot be written, is refused before
    // anything listens), then the ports.
    let runs = Runs::open(&args.out, args.limits)?;
    let stream = Arc::new(stream::Stream::start(addr, args.limits.stream as u64)?);
    let runs = runs.with_sink(Sink::Server(stream.clone()));
    let studies = studies::Studies::open(&args.out, args.limits, args.selection.registry.clone())?;
    let http_addr = args.web.map(|port| SocketAddr::new(ip, port));
    let workers = runs.start_workers();
    let study_workers = if args.web.is_some() { studies.start_workers() } else { Vec::new() };
    let shown = crate::io::record::shown(addr);
    let grpc_url = format!("rerun+http://{shown}/proxy");
    if let Some(warning) = crate::io::record::exposure_warning(ip, args.port) {
        eprintln!("{warning}");
    }
    say(&format!("serving on {addr}: view the runs with `rerun --connect {grpc_url}`{}; stop with Ctrl-C\n", if ip.is_unspecified() { " (or this machine's address)" } else { "" }));
    let http = match http_addr {
        Some(a) => {
            let viewer = Arc::new(re_web_viewer_server::WebViewerData::load(None).context("the web viewer's files")?);
            let api = routes::Api {
                runs: runs.clone(),
                studies: studies.clone(),
                registry: args.selection.registry.clone(),
                catalogue: catalogue::catalogue(&args.selection.registry)?,
                grpc_url: grpc_url.clone(),
                token: token.clone(),
                cookie: auth::cookie_name(a.port()),
                allowed_hosts: routes::allowed_hosts(ip),
                viewer_index: routes::patched_viewer_index(viewer.index_html()),
                viewer,
            };
            let viewer = api.viewer_path();
            let server = http::HttpServer::start(a, Arc::new(api), args.limits.body)?;
            let page = crate::io::record::shown(a);
            // The token in both URLs: opening either sets the page's cookie.
            say(&format!("control page: open http://{page}/{} in a browser\n", token.as_ref().map(|t| format!("?token={t}")).unwrap_or_default()));
            say(&format!("web viewer: open http://{page}{viewer}{} in a browser\n", token.as_ref().map(|t| format!("&token={t}")).unwrap_or_default()));
            Some(server)
        }
        None => None,
    };
    // The runs named at the start: accepted whatever the queue's limit, run in order.
    let mut ids = Vec::new();
    for p in prepared {
        ids.push(runs.submit(p, serde_json::json!("the command line"), true)?.id);
    }
    let mut outcome = Outcome::Completed;
    if !ids.is_empty() {
        let ended = runs.wait_for(&ids, interrupt::requested);
        let mut printed = String::new();
        for info in &ended {
            if info.outcome.as_deref() == Some("abnormal") {
                outcome = Outcome::Abnormal;
            }
            printed += &(info.line() + "\n");
        }
        say(&printed);
        if ended.iter().all(|i| i.status.is_final()) && !interrupt::requested() {
            say(&format!("all runs done; still serving on {addr} until Ctrl-C\n"));
        }
    }
    while !interrupt::requested() {
        std::thread::sleep(Duration::from_millis(100));
    }
    // A signal: the running runs stop at their next step (they poll it) and write what they
    // have; the queued ones end cancelled; then the workers end.
    drop(http);
    let running = runs.running_ids();
    let studying = studies.running_ids();
    let queued = runs.close();
    let studies_queued = studies.close();
    for w in workers.into_iter().chain(study_workers) {
        let _ = w.join();
    }
    let studies_cut = studying.iter().filter(|id| studies.get(id).is_ok_and(|i| i.status == runs::Status::Cancelled)).count();
    // A run that was only writing its files when the signal came ends done, not cut.
    let cut = running.iter().filter(|id| runs.get(id).is_ok_and(|i| i.status == runs::Status::Cancelled)).count();
    drop(runs);
    drop(stream);
    if cut + queued > 0 || studies_cut + studies_queued > 0 {
        return Err(Interrupted(format!(
            "{cut} running run(s) stopped and {queued} queued run(s) cancelled (what they computed is written under {}); {studies_cut} running and {studies_queued} queued studies cancelled",
            args.out.display()
        ))
        .into());
    }
    Ok(outcome)
}

/// Prints to standard output at once (a server's messages must not wait in a buffer). A server
/// whose standard output was closed (`serve ... | head -1`) goes on serving: it says so once on
/// standard error, where its later messages go.
fn say(text: &str) {
    use std::sync::atomic::{AtomicBool, Ordering};
    static CLOSED: AtomicBool = AtomicBool::new(false);
    if !CLOSED.load(Ordering::Relaxed) {
        let mut out = std::io::stdout().lock();
        if out.write_all(text.as_bytes()).and_then(|_| out.flush()).is_ok() {
            return;
        }
        CLOSED.store(true, Ordering::Relaxed);
        eprintln!("synseek: standard output was closed; the server goes on, and says what it has to say here");
    }
    eprint!("{text}");
}
