//! The live viewer, on loopback only: `run --connect URL` streams to an in-process gRPC server of
//! the rerun crate (standing in for a viewer), and `synseek serve` is read back by an in-process
//! gRPC client, as `rerun --connect` would. Both check that the layout and every entity arrive,
//! with every row of the runs, and that a run is streamed in several pieces while it proceeds.

use std::collections::{BTreeMap, BTreeSet};
use std::net::{SocketAddr, TcpStream};
use std::process::Command;
use std::time::{Duration, Instant};

use re_log_channel::{DataSourceMessage, LogReceiver};
use rerun::external::{re_grpc_client, re_grpc_server, re_uri};
use rerun::log::{Chunk, LogMsg};
use synseek::math::controller::Law;

use crate::prepared;

const BIN: &str = env!("CARGO_BIN_EXE_synseek");

use crate::free_port;

fn wait_listening(addr: SocketAddr) {
    let start = Instant::now();
    while TcpStream::connect_timeout(&addr, Duration::from_millis(100)).is_err() {
        assert!(start.elapsed() < Duration::from_secs(20), "nothing listens at {addr}");
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// What arrived: per entity of the recordings, its rows on the timelines and its chunks, and the
/// recordings and blueprints seen.
#[derive(Debug, Default)]
struct Received {
    rows: BTreeMap<String, usize>,
    chunks: BTreeMap<String, usize>,
    entities: BTreeSet<String>,
    /// The termination logs, as their chunks print.
    text: BTreeMap<String, String>,
    recordings: BTreeSet<String>,
    blueprints: usize,
    /// The temporal chunks of every entity, in arrival order, to check that they do not overlap.
    pieces: BTreeMap<String, Vec<Chunk>>,
}

impl Received {
    /// Entities whose pieces, put together as the viewer's store compacts them (in row-id order,
    /// `Chunk::concat_and_sort`), are no longer sorted on a timeline: pieces that overlap.
    fn overlapping(&self) -> Vec<String> {
        let mut bad = Vec::new();
        for (path, pieces) in &self.pieces {
            let mut all = pieces[0].clone();
            for next in &pieces[1..] {
                assert!(all.concatenable(next), "{path}: pieces of different shapes");
                all = Chunk::concat_and_sort(&all, next).unwrap();
            }
            if let Some(timeline) = all.unsorted_timelines().next() {
                bad.push(format!("{path} ({timeline})"));
            }
        }
        bad
    }
}

impl Received {
    fn take(&mut self, msg: &LogMsg) {
        let LogMsg::ArrowMsg(store, arrow) = msg else { return };
        if store.is_blueprint() {
            self.blueprints += 1;
            return;
        }
        self.recordings.insert(store.recording_id().to_string());
        let chunk = Chunk::from_arrow_msg(arrow).unwrap();
        let path = chunk.entity_path().to_string();
        self.entities.insert(path.clone());
        if !chunk.is_static() {
            *self.rows.entry(path.clone()).or_default() += chunk.num_rows();
            *self.chunks.entry(path.clone()).or_default() += 1;
            self.pieces.entry(path.clone()).or_default().push(chunk.clone());
            if path.ends_with("/termination") {
                self.text.entry(path).or_default().push_str(&chunk.to_string());
            }
        }
    }
}

/// Reads `rx` until `done` holds, or until nothing arrived for `idle` once `done` is allowed.
fn drain(rx: &LogReceiver, received: &mut Received, until: impl Fn(&Received) -> bool) {
    let start = Instant::now();
    while !until(received) {
        assert!(start.elapsed() < Duration::from_secs(60), "the stream did not complete: {:?}", received.rows);
        if let Ok(msg) = rx.recv_timeout(Duration::from_millis(200))
            && let Some(DataSourceMessage::LogMsg(m)) = msg.data()
        {
            received.take(m);
        }
    }
}

/// The circle's runs, in-process, to know how many rows each must have.
fn expected_rows(sets: &[&str], laws: &[Law]) -> BTreeMap<String, usize> {
    let p = prepared("circle", sets);
    laws.iter().map(|&l| (format!("/{l}/V"), p.run(l).trace.len())).collect()
}

/// `run --connect`: a gRPC server of the rerun crate listens on loopback; the child streams to it
/// (and writes only its summary). The hybrid run lasts over a second, so it is streamed in pieces.
#[test]
fn run_connect_streams_every_row_of_every_run_while_it_proceeds() {
    let runtime = tokio::runtime::Builder::new_multi_thread().worker_threads(1).enable_all().build().unwrap();
    let port = free_port();
    let addr = SocketAddr::from(([127, 0, 0, 1], port));
    let (rx, _server) = {
        let _guard = runtime.enter();
        re_grpc_server::spawn_with_recv(addr, re_grpc_server::ServerOptions::default(), re_grpc_server::shutdown::never())
    };
    wait_listening(addr);
    let dir = tempfile::tempdir().unwrap();
    let url = format!("rerun+http://127.0.0.1:{port}/proxy");
    let sets = ["t_end=8000", "solver.samples_per_second=10"];
    let o = Command::new(BIN)
        .args(["run", "circle", "--controllers", "hybrid,averaged", "--no-record", "--out", "o", &format!("--connect={url}")])
        .args(sets.iter().flat_map(|s| ["--set", s]))
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(std::fs::read_dir(dir.path().join("o")).unwrap().count(), 1, "only the summary is written");

    let expected = expected_rows(&sets, &[Law::Hybrid, Law::Averaged]);
    let mut received = Received::default();
    drain(&rx, &mut received, |r| expected.iter().all(|(e, n)| r.rows.get(e) == Some(n)) && r.entities.contains("/averaged/termination") && r.entities.contains("/hybrid/termination"));
    assert_eq!(received.recordings.len(), 1, "{:?}", received.recordings);
    let first = received.recordings.first().unwrap().clone();
    let file_id = synseek::io::record::RecordOptions::of(&crate::prepared("circle", &[sets[0], sets[1], "controllers=[\"hybrid\", \"averaged\"]"])).recording_id("circle");
    assert!(first.starts_with(&format!("{file_id}-live-")), "the file's id ({file_id}), then the stream's own: {first}");
    assert!(received.blueprints > 0, "the layout is sent");
    for e in ["/world/S1", "/world/target", "/hybrid/path", "/hybrid/point", "/hybrid/theta", "/hybrid/events", "/averaged/q"] {
        assert!(received.entities.contains(e), "{e} missing: {:?}", received.entities);
    }
    assert!(received.chunks["/hybrid/V"] >= 2, "streamed in pieces, not at the end only: {:?}", received.chunks);
    assert!(received.text["/hybrid/termination"].contains("time reached"), "{}", received.text["/hybrid/termination"]);
    assert_eq!(received.overlapping(), Vec::<String>::new(), "the live stream's pieces overlap on a timeline");

    // The same scenario streamed again into the same viewer is a recording of its own: with the
    // same id its rows would be merged with the first stream's, and every timeline would become
    // unsorted (the viewer's "overlapping chunks" warning).
    let o = Command::new(BIN)
        .args(["run", "circle", "--controllers", "hybrid", "--t-end", "2", "--no-record", "--out", "o", &format!("--connect={url}")])
        .args(sets[1..].iter().flat_map(|s| ["--set", s]))
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    drain(&rx, &mut received, |r| r.recordings.len() == 2);
    assert!(received.recordings.iter().all(|id| id.starts_with("circle-seed-1-") && id.contains("-live-")), "{:?}", received.recordings);
}

/// A running viewer is required: without one, `--connect` fails before any run, and a URL that is
/// not a proxy URL is bad input.
#[test]
fn connect_without_a_viewer_or_with_a_bad_url_fails_before_running() {
    let dir = tempfile::tempdir().unwrap();
    let port = free_port();
    let run = |url: &str| Command::new(BIN).args(["run", "circle", "--out", "o", &format!("--connect={url}")]).current_dir(dir.path()).output().unwrap();
    let o = run(&format!("rerun+http://127.0.0.1:{port}/proxy"));
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no Rerun viewer listens"), "{}", String::from_utf8_lossy(&o.stderr));
    let o = run("http://127.0.0.1:9/x");
    assert_eq!(o.status.code(), Some(2));
    let o = Command::new(BIN).args(["run", "--connect", "circle"]).current_dir(dir.path()).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--connect=URL"), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(!dir.path().join("o").exists());
}

/// `serve`: the child runs the circle and serves it on a loopback port; a gRPC client reads it
/// back as a viewer would, even though it connects after the runs are done; SIGINT stops the
/// (idle) server with exit code 0, and the run's files are in its folder.
#[test]
fn serve_serves_the_runs_to_a_viewer_that_connects_later_until_interrupted() {
    let port = free_port();
    let (child, said, out) = crate::serve_until_done(&["circle", "--t-end", "4", "--port", &port.to_string()]);
    assert!(said.contains(&format!("rerun --connect rerun+http://127.0.0.1:{port}/proxy")), "{said}");

    let runtime = tokio::runtime::Builder::new_multi_thread().worker_threads(1).enable_all().build().unwrap();
    let uri: re_uri::RedapUri = format!("rerun+http://127.0.0.1:{port}/proxy").parse().unwrap();
    let re_uri::RedapUri::Proxy(uri) = uri else { panic!("a proxy URI") };
    let rx = re_grpc_client::read::stream(&re_async::AsyncRuntimeHandle::new_native(runtime.handle().clone()), uri);
    let laws = [Law::Hybrid, Law::Nonhybrid, Law::Averaged];
    let expected = expected_rows(&["t_end=4"], &laws);
    let mut received = Received::default();
    drain(&rx, &mut received, |r| expected.iter().all(|(e, n)| r.rows.get(e) == Some(n)) && laws.iter().all(|l| r.entities.contains(&format!("/{l}/termination"))));
    assert!(received.blueprints > 0);
    assert!(received.entities.contains("/world/S1"), "{:?}", received.entities);

    let (code, err) = crate::interrupt_and_wait(child);
    assert_eq!(code, Some(0), "{err}");
    let run = out.path().join("r000001");
    for f in ["circle.rrd", "circle.summary.json", "circle.hybrid.arc.csv", "circle.hybrid.arc.parquet", "status.json", "request.json"] {
        assert!(run.join(f).is_file(), "{f} is written");
    }
    let status: serde_json::Value = serde_json::from_slice(&std::fs::read(run.join("status.json")).unwrap()).unwrap();
    assert_eq!(status["status"], "done");
}
