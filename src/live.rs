//! Watching runs live in a Rerun viewer. `run --connect [URL]` streams each scenario to a viewer
//! that listens (the viewer's gRPC proxy, by default `rerun+http://127.0.0.1:9876/proxy`); `serve`
//! hosts a gRPC server of its own that viewers connect to (`rerun --connect
//! rerun+http://HOST:PORT/proxy`), for a headless machine. Both stream per step, not per run: the
//! solver's sampler hands each run's trace to the stream every quarter of a second of wall time,
//! and the stream sends the rows gained since (see `record::live`), so a long run is watched as it
//! proceeds.

use std::io::Write as _;
use std::net::{IpAddr, SocketAddr, TcpListener, TcpStream, ToSocketAddrs};
use std::sync::{Arc, Mutex};
use std::time::Duration;

use anyhow::{Context, Result};
use rayon::prelude::*;
use rerun::grpc_server::GrpcServerSink;
use rerun::sink::{LogSink, SinkFlushError};

use crate::app::{Outcome, prepare_all, scenario_summary};
use crate::cli::{RunArgs, ServeArgs};
use crate::error::InputError;
use crate::interrupt::{self, Interrupted};
use crate::record::{LiveRecording, RecordOptions, live_builder};
use crate::scenario::Prepared;
use crate::simulation::RunOutput;
use crate::summary::table;

/// Where a viewer listens unless told otherwise (the Rerun viewer's default).
pub const DEFAULT_URL: &str = "rerun+http://127.0.0.1:9876/proxy";

/// How long the end of a stream may take to leave once the runs are done.
pub const DELIVERY_TIMEOUT: Duration = Duration::from_secs(30);

/// Where live recordings go.
#[derive(Clone)]
pub enum Sink {
    /// A viewer's (or any Rerun server's) gRPC proxy, as a URL.
    Viewer(String),
    /// Our own gRPC server, shared by every scenario's recording.
    Server(Arc<GrpcServerSink>),
}

/// The socket address of a `rerun+http://HOST:PORT/proxy` URL.
pub fn proxy_address(url: &str) -> Result<SocketAddr, InputError> {
    let bad = |why: String| InputError::new("--connect", format!("{why}; expected a Rerun proxy URL such as {DEFAULT_URL} (write --connect=URL, or put --connect after the scenario names)"));
    let uri: rerun::external::re_uri::RedapUri = url.parse().map_err(|e| bad(format!("`{url}` is not a Rerun URL ({e})")))?;
    let rerun::external::re_uri::RedapUri::Proxy(proxy) = uri else {
        return Err(bad(format!("`{url}` is not a proxy URL (it must end in /proxy)")));
    };
    let host = format!("{}:{}", proxy.origin.format_host(), proxy.origin.port);
    host.to_socket_addrs()
        .map_err(|e| bad(format!("cannot resolve {host}: {e}")))?
        .next()
        .ok_or_else(|| bad(format!("{host} resolves to no address")))
}

/// Checks that something listens at `url`, so that a missing viewer is reported before any run
/// rather than after the last (the SDK would buffer and retry silently).
pub fn check_viewer(url: &str) -> Result<()> {
    let addr = proxy_address(url)?;
    TcpStream::connect_timeout(&addr, Duration::from_secs(3))
        .with_context(|| format!("no Rerun viewer listens at {url} ({addr}); start one (`rerun`) or drop --connect"))?;
    Ok(())
}

/// Opens the live recording of `p` on `sink`: its layout, then its scene.
pub fn open(sink: &Sink, p: &Prepared) -> Result<LiveRecording> {
    let names: Vec<&str> = p.config.controllers.iter().map(|l| l.name()).collect();
    let options = RecordOptions { seed: p.config.seed, ..RecordOptions::default() };
    let builder = live_builder(p.name(), &p.scene(), &names, p.has_obstacle(), &options)?;
    let rec = match sink {
        Sink::Viewer(url) => builder.connect_grpc_opts(url.as_str()).with_context(|| format!("cannot stream to {url}"))?,
        Sink::Server(server) => {
            // Buffered until the shared sink is set: the layout and the stream's header go first.
            let rec = builder.buffered()?;
            rec.set_sink(Box::new(Shared(server.clone())));
            rec
        }
    };
    LiveRecording::start(rec, p.name(), &p.scene())
}

/// Runs every controller of `p` in parallel, feeding `live` (if any) as the runs proceed. The
/// outputs come in the scenario's order; a streaming failure does not stop the runs, and is
/// returned beside them.
pub fn run_scenario(p: &Prepared, live: Option<&LiveRecording>) -> (Vec<RunOutput>, Result<()>) {
    let Some(live) = live else {
        return (p.config.controllers.par_iter().map(|&l| p.run(l)).collect(), Ok(()));
    };
    let results: Vec<(RunOutput, Result<()>)> = p
        .config
        .controllers
        .par_iter()
        .map(|&law| {
            let mut run = live.run();
            let out = p.run_watched(law, Some(&mut |tr| run.update(tr)));
            let streamed = run.finish(&out.trace);
            (out, streamed)
        })
        .collect();
    let (outputs, streamed): (Vec<RunOutput>, Vec<Result<()>>) = results.into_iter().unzip();
    (outputs, streamed.into_iter().collect())
}

/// `synseek serve`: runs the scenarios while serving them over gRPC, prints their tables, and
/// keeps serving until a signal. Returns how the runs ended (the signal that stops the server is
/// its normal end); a signal before the runs are done is an interruption.
pub fn serve(args: &ServeArgs) -> Result<Outcome> {
    let run_args = RunArgs {
        scenarios: args.scenarios.clone(),
        controllers: args.controllers.clone(),
        seed: args.seed,
        t_end: args.t_end,
        config: args.config.clone(),
        sets: args.sets.clone(),
        out: "unused".into(),
        no_record: true,
    };
    let prepared = prepare_all(&run_args)?;
    if args.port == 0 {
        return Err(InputError::new("--port", "must be in 1..=65535 (a viewer has to know the port)").into());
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
    say(&format!("serving {} scenario(s) on {addr}: view them with `rerun --connect {url}`{}; stop with Ctrl-C\n", prepared.len(), if ip.is_unspecified() { " (or this machine's address)" } else { "" }))?;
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
    drop(lives);
    drop(sink); // the last handle on the server: it shuts down
    Ok(outcome)
}

/// Prints to standard output at once (a server's messages must not wait in a buffer).
fn say(text: &str) -> Result<()> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes()).and_then(|_| out.flush()).context("cannot write to standard output")
}

/// One gRPC server shared by the recordings of several scenarios: each recording stream owns its
/// sink, so they get a handle each, and the server stops when the last handle goes.
struct Shared(Arc<GrpcServerSink>);

impl LogSink for Shared {
    fn send(&self, msg: rerun::log::LogMsg) {
        self.0.send(msg);
    }

    fn flush_blocking(&self, timeout: Duration) -> Result<(), SinkFlushError> {
        self.0.flush_blocking(timeout)
    }

    fn default_batcher_config(&self) -> rerun::log::ChunkBatcherConfig {
        self.0.default_batcher_config()
    }
}
