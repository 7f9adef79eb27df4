//! The gRPC stream of `synseek serve` that Rerun viewers watch (`rerun --connect
//! rerun+http://HOST:PORT/proxy`, or the web viewer of `serve --web`): Rerun's message-proxy
//! service, answered here so that it is what the README promises, a stream to watch and nothing
//! more.
//!
//! - **Read only.** `ReadMessages` sends what the runs logged, to any viewer; `WriteMessages` and
//!   `WriteTable` are refused (`PERMISSION_DENIED`): nobody who reaches the port can add a
//!   recording to those the server shows.
//! - **Whole runs.** What a viewer that connects late gets is kept per run (each run's live
//!   recording, with its layout); beyond the memory budget the oldest finished runs leave it
//!   whole, so a late viewer sees complete runs, never a run's tail without its beginning.
//!
//! The runs feed it through `Stream::sink`, a Rerun log sink per run, without a socket.

use std::collections::VecDeque;
use std::net::SocketAddr;
use std::pin::Pin;
use std::sync::{Arc, Mutex};
use std::time::Duration;

use anyhow::Context as _;
use re_protos::log_msg::v1alpha1::LogMsg as LogMsgProto;
use re_protos::sdk_comms::v1alpha1::message_proxy_service_server::{MessageProxyService, MessageProxyServiceServer};
use re_protos::sdk_comms::v1alpha1::{
    ReadMessagesRequest, ReadMessagesResponse, ReadTablesRequest, ReadTablesResponse, WriteMessagesRequest, WriteMessagesResponse, WriteTableRequest, WriteTableResponse,
};
use rerun::external::re_log_encoding::ToTransport as _;
use tokio_stream::StreamExt as _;

/// Messages a viewer may fall behind the newest before it is disconnected (it reconnects and
/// gets the history again).
const LAG: usize = 4096;
/// The largest message the service sends or takes (Rerun's own limit).
const MAX_MESSAGE: usize = 1 << 30;

/// One run's messages: those without time (its stores, its layout, its static data) apart from
/// the rest, so that a viewer that connects late gets them first, as Rerun's own proxy sends them
/// (the scene, logged at the start, must not wait behind every sample).
struct RunLog {
    timeless: Vec<Arc<LogMsgProto>>,
    messages: Vec<Arc<LogMsgProto>>,
    bytes: u64,
    /// Its sink is gone: nothing more will come, and the run may leave when memory is short.
    finished: bool,
    id: u64,
}

/// What every viewer gets when it connects, and the live feed after it.
struct Shared {
    history: Mutex<History>,
    live: tokio::sync::broadcast::Sender<Arc<LogMsgProto>>,
}

struct History {
    runs: VecDeque<RunLog>,
    bytes: u64,
    budget: u64,
    next: u64,
}

impl History {
    /// Drops the oldest finished runs until the history fits its budget (an unfinished run stays,
    /// whatever its size: the server's limits on a run's samples bound it).
    fn evict(&mut self) {
        while self.bytes > self.budget {
            let Some(k) = self.runs.iter().position(|r| r.finished) else { break };
            let gone = self.runs.remove(k).expect("a run at k");
            self.bytes -= gone.bytes;
        }
    }
}

/// The running stream; dropping it stops it.
pub struct Stream {
    shared: Arc<Shared>,
    stop: Option<tokio::sync::oneshot::Sender<()>>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl Stream {
    /// Serves the stream on `addr`, keeping at most `budget` bytes of finished runs for viewers
    /// that connect later.
    pub fn start(addr: SocketAddr, budget: u64) -> anyhow::Result<Stream> {
        let listener = std::net::TcpListener::bind(addr).with_context(|| format!("cannot listen on {addr}"))?;
        listener.set_nonblocking(true)?;
        let (live, _) = tokio::sync::broadcast::channel(LAG);
        let shared = Arc::new(Shared { history: Mutex::new(History { runs: VecDeque::new(), bytes: 0, budget, next: 0 }), live });
        let runtime = tokio::runtime::Builder::new_multi_thread().worker_threads(2).thread_name("synseek-grpc").enable_all().build().context("the stream's runtime")?;
        let (stop, stopped) = tokio::sync::oneshot::channel::<()>();
        let service = MessageProxyServiceServer::new(ReadOnly(shared.clone())).max_decoding_message_size(MAX_MESSAGE).max_encoding_message_size(MAX_MESSAGE);
        let thread = std::thread::Builder::new().name("synseek-grpc-serve".into()).spawn(move || {
            runtime.block_on(async move {
                let Ok(listener) = tokio::net::TcpListener::from_std(listener) else { return };
                let incoming = tonic::transport::server::TcpIncoming::from(listener).with_nodelay(Some(true));
                let server = tonic::transport::Server::builder()
                    .accept_http1(true) // grpc-web, for the web viewer
                    .http2_keepalive_interval(Some(Duration::from_secs(10)))
                    .http2_keepalive_timeout(Some(Duration::from_secs(20)))
                    .layer(rerun::external::re_grpc_server::cors_layer(&[]))
                    .layer(tonic_web::GrpcWebLayer::new())
                    .add_service(service)
                    .serve_with_incoming(incoming);
                // Stopped: the viewers' streams never end by themselves, so they are not waited
                // for (a graceful shutdown would wait for ever); the runtime ends them below.
                tokio::select! {
                    served = server => if let Err(e) = served { eprintln!("synseek: the gRPC stream stopped: {e}") },
                    _ = stopped => {}
                }
            });
            runtime.shutdown_timeout(Duration::from_secs(1));
        })?;
        Ok(Stream { shared, stop: Some(stop), thread: Some(thread) })
    }

    /// The bytes of the runs kept for viewers that connect later, and how many runs.
    pub fn held(&self) -> (u64, usize) {
        let history = self.shared.history.lock().unwrap_or_else(|e| e.into_inner());
        (history.bytes, history.runs.len())
    }
}

impl crate::io::live::SinkSource for Stream {
    /// A log sink for one run's recording: what it is sent is kept with the run and sent to the
    /// viewers that watch; the run is finished when the sink is dropped (with its recording).
    fn sink(&self) -> Box<dyn rerun::sink::LogSink> {
        let mut history = self.shared.history.lock().unwrap_or_else(|e| e.into_inner());
        let id = history.next;
        history.next += 1;
        history.runs.push_back(RunLog { timeless: Vec::new(), messages: Vec::new(), bytes: 0, finished: false, id });
        Box::new(RunSink { shared: self.shared.clone(), id })
    }
}

impl Drop for Stream {
    fn drop(&mut self) {
        if let Some(stop) = self.stop.take() {
            let _ = stop.send(());
        }
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// The sink of one run (see [`Stream::sink`]).
struct RunSink {
    shared: Arc<Shared>,
    id: u64,
}

impl rerun::sink::LogSink for RunSink {
    fn send(&self, msg: rerun::log::LogMsg) {
        // As Rerun's own proxy keeps them: store infos, the layout (the blueprint store's chunks,
        // which are on the blueprint's own timeline, not static) and its activation, then static
        // data, go before the samples, in the order sent. (The layout's chunks behind the samples
        // left a late web viewer with an empty layout activated before its views arrived.)
        let timeless = match &msg {
            rerun::log::LogMsg::ArrowMsg(store, arrow) => store.kind() == rerun::StoreKind::Blueprint || rerun::log::Chunk::from_arrow_msg(arrow).is_ok_and(|c| c.is_static()),
            _ => true,
        };
        let Ok(proto) = msg.to_transport(rerun::external::re_log_encoding::rrd::Compression::LZ4) else { return };
        let proto: Arc<LogMsgProto> = Arc::new(proto.into());
        let bytes = prost::Message::encoded_len(proto.as_ref()) as u64;
        let mut history = self.shared.history.lock().unwrap_or_else(|e| e.into_inner());
        // Sent and kept under one lock: a viewer that connects meanwhile gets it once, from the
        // history or from the live feed.
        if let Some(run) = history.runs.iter_mut().find(|r| r.id == self.id) {
            if timeless {
                run.timeless.push(proto.clone())
            } else {
                run.messages.push(proto.clone())
            }
            run.bytes += bytes;
            history.bytes += bytes;
        }
        let _ = self.shared.live.send(proto);
    }

    fn flush_blocking(&self, _timeout: Duration) -> Result<(), rerun::sink::SinkFlushError> {
        Ok(()) // nothing is buffered here
    }

    fn default_batcher_config(&self) -> rerun::log::ChunkBatcherConfig {
        rerun::log::ChunkBatcherConfig::DEFAULT
    }
}

impl Drop for RunSink {
    fn drop(&mut self) {
        let mut history = self.shared.history.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(run) = history.runs.iter_mut().find(|r| r.id == self.id) {
            run.finished = true;
        }
        history.evict();
    }
}

/// The message-proxy service, reads only.
struct ReadOnly(Arc<Shared>);

type Messages = Pin<Box<dyn tokio_stream::Stream<Item = Result<ReadMessagesResponse, tonic::Status>> + Send>>;
type Tables = Pin<Box<dyn tokio_stream::Stream<Item = Result<ReadTablesResponse, tonic::Status>> + Send>>;

const READ_ONLY: &str = "this is synseek's stream of its runs: it can be watched, not written to";

#[tonic::async_trait]
impl MessageProxyService for ReadOnly {
    async fn write_messages(&self, _request: tonic::Request<tonic::Streaming<WriteMessagesRequest>>) -> Result<tonic::Response<WriteMessagesResponse>, tonic::Status> {
        Err(tonic::Status::permission_denied(READ_ONLY))
    }

    type ReadMessagesStream = Messages;

    async fn read_messages(&self, _request: tonic::Request<ReadMessagesRequest>) -> Result<tonic::Response<Messages>, tonic::Status> {
        // The history and the subscription are taken together (see `RunSink::send`).
        let (history, live) = {
            let history = self.0.history.lock().unwrap_or_else(|e| e.into_inner());
            let kept: Vec<Arc<LogMsgProto>> = history.runs.iter().flat_map(|r| r.timeless.iter().chain(&r.messages).cloned()).collect();
            (kept, self.0.live.subscribe())
        };
        let past = tokio_stream::iter(history.into_iter().map(|m| Ok(ReadMessagesResponse { log_msg: Some((*m).clone()) })));
        let now = tokio_stream::wrappers::BroadcastStream::new(live).map_while(|m| match m {
            Ok(m) => Some(Ok(ReadMessagesResponse { log_msg: Some((*m).clone()) })),
            // A viewer that fell too far behind would miss messages: its stream ends, with why.
            Err(_) => Some(Err(tonic::Status::resource_exhausted("this viewer fell too far behind the stream; reconnect to get it again"))),
        });
        Ok(tonic::Response::new(Box::pin(tokio_stream::StreamExt::chain(past, now)) as Messages))
    }

    async fn write_table(&self, _request: tonic::Request<WriteTableRequest>) -> Result<tonic::Response<WriteTableResponse>, tonic::Status> {
        Err(tonic::Status::permission_denied(READ_ONLY))
    }

    type ReadTablesStream = Tables;

    async fn read_tables(&self, _request: tonic::Request<ReadTablesRequest>) -> Result<tonic::Response<Tables>, tonic::Status> {
        // No tables are served; the stream stays open, as a viewer expects.
        Ok(tonic::Response::new(Box::pin(tokio_stream::pending()) as Tables))
    }
}
