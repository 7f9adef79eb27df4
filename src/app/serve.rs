//! Serving runs to Rerun viewers, the library form of `synseek serve`: the scenarios run while a
//! gRPC server of our own streams them (per step, see `live`), and it keeps serving until a
//! signal, so that viewers elsewhere can connect even after the runs are done; with `web`, the
//! Rerun web viewer is served beside it (see `record::web`), so that a browser will do.

use std::io::Write as _;
use std::net::{IpAddr, SocketAddr, TcpListener};
use std::sync::{Arc, Mutex};
use std::time::Duration;

use anyhow::{Context, Result};
use rayon::prelude::*;
use rerun::grpc_server::GrpcServerSink;

use crate::error::InputError;
use crate::simulation::interrupt::{self, Interrupted};
use crate::io::live::{DELIVERY_TIMEOUT, Sink, open, run_scenario};
use crate::io::record::LiveRecording;
use crate::app::run::{Outcome, prepare_all, scenario_summary};
use crate::simulation::scenario::Selection;
use crate::simulation::summary::table;

/// What `serve` is asked to do.
#[derive(Debug, Clone, PartialEq)]
pub struct ServeRequest {
    /// The scenarios and their overrides.
    pub selection: Selection,
    /// The address to listen on: 127.0.0.1 serves this machine only.
    pub bind: String,
    /// The port to listen on (the viewer's default is 9876).
    pub port: u16,
    /// Also serve the Rerun web viewer over HTTP on this port (pointed at the stream).
    pub web: Option<u16>,
}

/// `synseek serve`: runs the scenarios while serving them over gRPC, prints their tables, and
/// keeps serving until a signal. Returns how the runs ended (the signal that stops the server is
/// its normal end); a signal before the runs are done is an interruption.
pub fn serve(args: &ServeRequest) -> Result<Outcome> {
    let prepared = prepare_all(&args.selection)?;
    if args.port == 0 {
        return Err(InputError::new("--port", "must be in 1..=65535 (a viewer has to know the port)").into());
    }
    if let Some(web) = args.web
        && (web == 0 || web == args.port)
    {
        return Err(InputError::new("--web-port", format!("must be in 1..=65535 and differ from --port {} (a browser has to know the port)", args.port)).into());
    }
    let ip: IpAddr = args.bind.parse().map_err(|e| InputError::new("--bind", format!("`{}` is not an IP address ({e}); e.g. 127.0.0.1 (this machine only) or 0.0.0.0 (every interface)", args.bind)))?;
    let addr = SocketAddr::new(ip, args.port);
    // The server reports a failure to listen only to a log: try the address first.
    drop(TcpListener::bind(addr).with_context(|| format!("cannot listen on {addr}"))?);
    let server = GrpcServerSink::new(&args.bind, args.port, rerun::ServerOptions {
        // Everything stays available to a viewer that connects late (static data is never dropped).
        memory_limit: rerun::MemoryLimit::from_fraction_of_total(0.25),
        ..Default::default()
    })
    .with_context(|| format!("cannot serve on {addr}"))?;
    let shown = if ip.is_unspecified() { SocketAddr::new(IpAddr::from([127, 0, 0, 1]), args.port) } else { addr };
    let url = format!("rerun+http://{shown}/proxy");
    let web = args.web.map(|port| crate::io::record::host_web_viewer(ip, port, &url)).transpose()?;
    let ports: Vec<u16> = std::iter::once(args.port).chain(args.web).collect();
    if let Some(warning) = crate::io::record::exposure_warning(ip, &ports) {
        eprintln!("{warning}");
    }
    say(&format!("serving {} scenario(s) on {addr}: view them with `rerun --connect {url}`{}; stop with Ctrl-C\n", prepared.len(), if ip.is_unspecified() { " (or this machine's address)" } else { "" }))?;
    if let Some(web) = &web {
        say(&format!("web viewer: open {} in a browser\n", web.url))?;
    }
    let sink = Sink::Server(Arc::new(server));
    let lives: Vec<LiveRecording> = prepared.iter().map(|p| open(&sink, p)).collect::<Result<_>>()?;
    let failures = Mutex::new(Vec::new());
    let done: Vec<_> = prepared
        .par_iter()
        .zip(&lives)
        .map(|(p, live)| {
            let (outputs, streamed) = run_scenario(p, Some(live));
            if let Err(e) = streamed {
                failures.lock().unwrap_or_else(|e| e.into_inner()).push(e);
            }
            let summary = scenario_summary(p, &outputs);
            (summary, outputs.into_iter().map(|o| o.trace).collect::<Vec<_>>())
        })
        .collect();
    let mut outcome = Outcome::Completed;
    let mut printed = String::new();
    for (summary, _) in &done {
        if summary.runs.iter().any(|r| !r.termination_detail.is_normal()) {
            outcome = Outcome::Abnormal;
        }
        printed += &table(summary);
        printed += "\n";
    }
    say(&printed)?;
    for (live, (_, traces)) in lives.iter().zip(&done) {
        live.finish(traces.iter().flat_map(|tr| &tr.position), DELIVERY_TIMEOUT)?;
    }
    if let Some(e) = failures.into_inner().unwrap_or_else(|e| e.into_inner()).into_iter().next() {
        return Err(e);
    }
    if interrupt::requested() {
        return Err(Interrupted("the runs were stopped before their horizon; the server is closed".into()).into());
    }
    say(&format!("all runs done; still serving on {addr} until Ctrl-C\n"))?;
    while !interrupt::requested() {
        std::thread::sleep(Duration::from_millis(100));
    }
    drop(web);
    drop(lives);
    drop(sink); // the last handle on the server: it shuts down
    Ok(outcome)
}

/// Prints to standard output at once (a server's messages must not wait in a buffer).
fn say(text: &str) -> Result<()> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes()).and_then(|_| out.flush()).context("cannot write to standard output")
}

