//! Watching runs live in a Rerun viewer. `run --connect [URL]` streams each scenario to a viewer
//! that listens (the viewer's gRPC proxy, by default `rerun+http://127.0.0.1:9876/proxy`); `serve`
//! hosts a gRPC server of its own that viewers connect to (`rerun --connect
//! rerun+http://HOST:PORT/proxy`), for a headless machine. Both stream per step, not per run: the
//! solver's sampler hands each run's trace to the stream every quarter of a second of wall time,
//! and the stream sends the rows gained since (see `record::live`), so a long run is watched as it
//! proceeds. The `serve` command itself is `serve`.

use std::net::{SocketAddr, TcpStream, ToSocketAddrs};
use std::sync::Arc;
use std::time::Duration;

use anyhow::{Context, Result};
use rayon::prelude::*;

use crate::error::InputError;
use crate::io::record::{LiveRecording, live_builder};
use crate::simulation::RunOutput;
use crate::simulation::scenario::Prepared;

/// Where a viewer listens unless told otherwise (the Rerun viewer's default).
pub const DEFAULT_URL: &str = "rerun+http://127.0.0.1:9876/proxy";

/// How long the end of a stream may take to leave once the runs are done.
pub const DELIVERY_TIMEOUT: Duration = Duration::from_secs(30);

/// Where live recordings go.
#[derive(Clone)]
pub enum Sink {
    /// A viewer's (or any Rerun server's) gRPC proxy, as a URL.
    Viewer(String),
    /// A log sink of its own for each recording, from a server of ours (`serve`'s stream).
    Server(Arc<dyn SinkSource>),
}

/// What gives each live recording its own log sink (the server's stream keeps each recording's
/// messages apart, to let whole runs go when memory is short).
pub trait SinkSource: Send + Sync {
    /// The sink of one new recording.
    fn sink(&self) -> Box<dyn rerun::sink::LogSink>;
}

/// The socket address of a `rerun+http://HOST:PORT/proxy` URL.
pub fn proxy_address(url: &str) -> Result<SocketAddr, InputError> {
    let bad = |why: String| InputError::new("--connect", format!("{why}; expected a Rerun proxy URL such as {DEFAULT_URL} (write --connect=URL, or put --connect after the scenario names)"));
    let uri: rerun::external::re_uri::RedapUri = url.parse().map_err(|e| bad(format!("`{url}` is not a Rerun URL ({e})")))?;
    let rerun::external::re_uri::RedapUri::Proxy(proxy) = uri else {
        return Err(bad(format!("`{url}` is not a proxy URL (it must end in /proxy)")));
    };
    let host = format!("{}:{}", proxy.origin.format_host(), proxy.origin.port);
    host.to_socket_addrs().map_err(|e| bad(format!("cannot resolve {host}: {e}")))?.next().ok_or_else(|| bad(format!("{host} resolves to no address")))
}

/// Checks that something listens at `url`, so that a missing viewer is reported before any run
/// rather than after the last (the SDK would buffer and retry silently).
pub fn check_viewer(url: &str) -> Result<()> {
    let addr = proxy_address(url)?;
    TcpStream::connect_timeout(&addr, Duration::from_secs(3)).with_context(|| format!("no Rerun viewer listens at {url} ({addr}); start one (`rerun`) or drop --connect"))?;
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
    let mut options = crate::io::record::RecordOptions::stream_of(&p);
    if let (Some(tag), Some(name)) = (tag, options.name.as_mut()) {
        *name = format!("{name}, run {tag}");
    }
    let (mut builder, layout) = live_builder(p.name(), &p.scene(), &names, p.has_obstacle(), &options)?;
    if let Some(tag) = tag {
        builder = builder.recording_id(format!("{}-{tag}", crate::io::record::live_recording_id(p.name(), &options)));
    }
    let state = Arc::new(crate::io::record::DeliveryState::default());
    let rec = match sink {
        Sink::Viewer(url) => {
            let uri: rerun::external::re_uri::RedapUri = url.parse().with_context(|| format!("cannot stream to {url}"))?;
            let rerun::external::re_uri::RedapUri::Proxy(uri) = uri else { anyhow::bail!("cannot stream to {url}: not a proxy URL") };
            let rec = builder.buffered()?;
            rec.set_sink(Box::new(Delivery::new(rerun::sink::GrpcSink::new(uri), state.clone())));
            rec
        }
        Sink::Server(server) => {
            // Buffered until the sink is set: the layout and the stream's header go first.
            let rec = builder.buffered()?;
            rec.set_sink(server.sink());
            rec
        }
    };
    crate::io::record::send_layout(&rec, layout)?;
    LiveRecording::start_giving_up(rec, p.name(), &p.scene(), state)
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

/// The sink of a stream to a viewer: Rerun's gRPC sink in a thread of its own behind a queue, so
/// that neither sending nor flushing nor closing waits for ever. (The gRPC client blocks a
/// sender once 100 messages wait for a viewer that does not answer, the stream asks its sink for
/// flushes without a time limit, and the client's close waits for ever for the viewer's answer.)
/// Every wait ends when the stream gives up, a signal comes or the stream's deadline passes
/// (`DeliveryState`); what is left then goes with the process.
struct Delivery {
    queue: Option<std::sync::mpsc::Sender<Item>>,
    forwarder: Option<std::thread::JoinHandle<()>>,
    state: Arc<crate::io::record::DeliveryState>,
}

/// What the forwarding thread is handed.
enum Item {
    Message(rerun::log::LogMsg),
    Flush(std::sync::mpsc::Sender<Result<(), rerun::sink::SinkFlushError>>),
}

/// How long the forwarding thread waits for the client to flush (its callers wait as long as
/// they asked, or until the stream stops waiting).
const CLIENT_FLUSH: Duration = Duration::from_secs(24 * 3600);

impl Delivery {
    fn new(inner: rerun::sink::GrpcSink, state: Arc<crate::io::record::DeliveryState>) -> Self {
        use std::sync::atomic::Ordering;
        state.background.store(true, Ordering::SeqCst);
        let (queue, rx) = std::sync::mpsc::channel::<Item>();
        let forwarder = {
            let state = state.clone();
            std::thread::Builder::new()
                .name("synseek-delivery".into())
                .spawn(move || {
                    for item in rx {
                        if state.gave_up.load(Ordering::SeqCst) {
                            continue;
                        }
                        match item {
                            Item::Message(msg) => rerun::sink::LogSink::send(&inner, msg),
                            Item::Flush(done) => {
                                let flushed = rerun::sink::LogSink::flush_blocking(&inner, CLIENT_FLUSH);
                                if flushed.is_ok() {
                                    state.flushed.store(true, Ordering::SeqCst);
                                }
                                let _ = done.send(flushed);
                            }
                        }
                    }
                    if state.gave_up.load(Ordering::SeqCst) {
                        // The client's close would wait for a viewer that is not there.
                        std::mem::forget(inner);
                    } else {
                        // The client's close: it returns once the viewer has answered.
                        drop(inner);
                        state.confirmed.store(true, Ordering::SeqCst);
                    }
                })
                .ok()
        };
        Delivery { queue: Some(queue), forwarder, state }
    }
}

impl rerun::sink::LogSink for Delivery {
    fn send(&self, msg: rerun::log::LogMsg) {
        if let Some(q) = &self.queue
            && !self.state.gave_up.load(std::sync::atomic::Ordering::SeqCst)
        {
            let _ = q.send(Item::Message(msg));
        }
    }

    fn flush_blocking(&self, timeout: Duration) -> Result<(), rerun::sink::SinkFlushError> {
        use rerun::sink::SinkFlushError;
        // Given up: what is left is let go, as the stream's own error says.
        if self.state.gave_up.load(std::sync::atomic::Ordering::SeqCst) {
            return Ok(());
        }
        let (done, result) = std::sync::mpsc::channel();
        if self.queue.as_ref().is_none_or(|q| q.send(Item::Flush(done)).is_err()) {
            return Err(SinkFlushError::failed("the stream's delivery thread ended"));
        }
        // `Duration::MAX` (what the stream asks of its sink) has no deadline of its own.
        let deadline = std::time::Instant::now().checked_add(timeout);
        loop {
            match result.recv_timeout(Duration::from_millis(50)) {
                Ok(r) => return r,
                Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => return Err(SinkFlushError::failed("the stream's delivery thread ended")),
                Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {
                    if self.state.stop_waiting() {
                        return Ok(());
                    }
                    if deadline.is_some_and(|d| std::time::Instant::now() >= d) {
                        return Err(SinkFlushError::Timeout);
                    }
                }
            }
        }
    }

    fn default_batcher_config(&self) -> rerun::log::ChunkBatcherConfig {
        rerun::log::ChunkBatcherConfig::LOW_LATENCY
    }
}

impl Drop for Delivery {
    /// Closes the stream: waits for the thread (and the client's close in it) until the stream
    /// stops waiting; then lets it go.
    fn drop(&mut self) {
        drop(self.queue.take());
        if let Some(f) = self.forwarder.take() {
            loop {
                if f.is_finished() {
                    let _ = f.join();
                    break;
                }
                if self.state.stop_waiting() {
                    self.state.gave_up.store(true, std::sync::atomic::Ordering::SeqCst);
                    break;
                }
                std::thread::sleep(Duration::from_millis(20));
            }
        }
    }
}
