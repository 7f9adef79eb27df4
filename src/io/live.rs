//! Watching runs live in a Rerun viewer. `run --connect [URL]` streams each scenario to a viewer
//! that listens (the viewer's gRPC proxy, by default `rerun+http://127.0.0.1:9876/proxy`); `serve`
//! hosts a gRPC server of its own that viewers connect to (`rerun --connect
//! rerun+http://HOST:PORT/proxy`), for a headless machine. Both stream per step, not per run: the
//! solver's sampler hands each run's trace to the stream every quarter of a second of wall time,
//! and the stream sends the rows gained since (see `record::live`), so a long run is watched as it
//! proceeds. The `serve` command itself is `serve`.

use std::net::{SocketAddr, TcpStream, ToSocketAddrs};
#[cfg(feature = "cli")]
use std::sync::Arc;
use std::time::Duration;

use anyhow::{Context, Result};
use rayon::prelude::*;
#[cfg(feature = "cli")]
use rerun::grpc_server::GrpcServerSink;
#[cfg(feature = "cli")]
use rerun::sink::{LogSink, SinkFlushError};

use crate::error::InputError;
use crate::io::record::{LiveRecording, RecordOptions, live_builder};
use crate::simulation::scenario::Prepared;
use crate::simulation::RunOutput;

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
    #[cfg(feature = "cli")]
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
    open_as(sink, p, None)
}

/// The same, with `tag` appended to the scenario's live recording id (a server's runs of one
/// scenario and seed are distinct recordings in the viewer, so each is tagged with its run's id).
pub fn open_as(sink: &Sink, p: &Prepared, tag: Option<&str>) -> Result<LiveRecording> {
    let names: Vec<&str> = p.config.controllers.iter().map(|l| l.name()).collect();
    let options = RecordOptions { seed: p.config.seed, ..RecordOptions::default() };
    let mut builder = live_builder(p.name(), &p.scene(), &names, p.has_obstacle(), &options)?;
    if let Some(tag) = tag {
        builder = builder.recording_id(format!("{}-{tag}", crate::io::record::live_recording_id(p.name(), &options)));
    }
    let rec = match sink {
        Sink::Viewer(url) => builder.connect_grpc_opts(url.as_str()).with_context(|| format!("cannot stream to {url}"))?,
        #[cfg(feature = "cli")]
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
    run_scenario_reporting(p, live, &|_, _| {})
}

/// The same, telling `reached(k, t)` the simulated time t that controller k has reached, as the
/// run proceeds (every [`WATCH_PERIOD`](crate::simulation::WATCH_PERIOD)) and at its end: a
/// server shows it as the run's progress. Watching does not change the runs.
pub fn run_scenario_reporting(p: &Prepared, live: Option<&LiveRecording>, reached: &(dyn Fn(usize, f64) + Sync)) -> (Vec<RunOutput>, Result<()>) {
    let results: Vec<(RunOutput, Result<()>)> = p
        .config
        .controllers
        .par_iter()
        .enumerate()
        .map(|(k, &law)| {
            let mut run = live.map(|l| l.run());
            let out = p.run_watched(
                law,
                Some(&mut |tr| {
                    if let Some(&t) = tr.t.last() {
                        reached(k, t);
                    }
                    if let Some(run) = run.as_mut() {
                        run.update(tr);
                    }
                }),
            );
            if let Some(&t) = out.trace.t.last() {
                reached(k, t);
            }
            let streamed = run.map_or(Ok(()), |run| run.finish(&out.trace));
            (out, streamed)
        })
        .collect();
    let (outputs, streamed): (Vec<RunOutput>, Vec<Result<()>>) = results.into_iter().unzip();
    (outputs, streamed.into_iter().collect())
}

/// One gRPC server shared by the recordings of several scenarios: each recording stream owns its
/// sink, so they get a handle each, and the server stops when the last handle goes.
#[cfg(feature = "cli")]
struct Shared(Arc<GrpcServerSink>);

#[cfg(feature = "cli")]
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
