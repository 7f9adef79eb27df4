//! Load on `serve`: 32 gRPC clients connect at once on loopback while the runs proceed, and each
//! receives every row of every run; 8 more clients go away mid-stream and the others do not
//! notice; the server's peak resident memory stays below a quarter of the machine's memory (its stream
//! keeps at most `--stream-memory`, 512 MiB by default), and every client is done within a bounded time.

use std::collections::BTreeMap;
use std::io::{BufRead as _, BufReader};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use re_log_channel::DataSourceMessage;
use rerun::external::{re_grpc_client, re_uri};
use rerun::log::{Chunk, LogMsg};
use synseek::math::controller::Law;

use crate::prepared;

const CLIENTS: usize = 32;
const LEAVERS: usize = 8;
/// A client that has not received everything by then has failed.
const DEADLINE: Duration = Duration::from_secs(120);

/// Resident memory of process `pid`: (current, peak) in KiB, from /proc.
fn memory_kib(pid: u32) -> (u64, u64) {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).unwrap();
    let field = |name: &str| status.lines().find(|l| l.starts_with(name)).and_then(|l| l.split_whitespace().nth(1)).and_then(|v| v.parse().ok()).unwrap();
    (field("VmRSS:"), field("VmHWM:"))
}

fn total_memory_kib() -> u64 {
    let info = std::fs::read_to_string("/proc/meminfo").unwrap();
    info.lines().find(|l| l.starts_with("MemTotal:")).and_then(|l| l.split_whitespace().nth(1)).and_then(|v| v.parse().ok()).unwrap()
}

#[test]
fn thirty_two_clients_at_once_each_get_every_row_and_leavers_hurt_no_one() {
    let port = std::net::TcpListener::bind("127.0.0.1:0").unwrap().local_addr().unwrap().port();
    let sets = ["t_end=400"];
    let out = tempfile::tempdir().unwrap();
    let mut child = Command::new(BIN)
        .args(["serve", "circle", "--port", &port.to_string()])
        .arg("--out")
        .arg(out.path())
        .args(sets.iter().flat_map(|s| ["--set", s]))
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let mut lines = BufReader::new(child.stdout.take().unwrap()).lines();
    while !lines.next().expect("serve says where it serves").unwrap().starts_with("serving") {}

    let laws = [Law::Hybrid, Law::Nonhybrid, Law::Averaged];
    let p = prepared("circle", &sets);
    let expected: BTreeMap<String, usize> = laws.iter().map(|&l| (format!("/{l}/V"), p.run(l).trace.len())).collect();

    let runtime = tokio::runtime::Builder::new_multi_thread().worker_threads(2).enable_all().build().unwrap();
    let handle = re_async::AsyncRuntimeHandle::new_native(runtime.handle().clone());
    let uri: re_uri::RedapUri = format!("rerun+http://127.0.0.1:{port}/proxy").parse().unwrap();
    let re_uri::RedapUri::Proxy(uri) = uri else { panic!("a proxy URI") };
    // Everyone connects at once, while the runs are still computed.
    let receivers: Vec<_> = (0..CLIENTS + LEAVERS).map(|_| re_grpc_client::read::stream(&handle, uri.clone())).collect();
    let start = Instant::now();
    let clients: Vec<_> = receivers
        .into_iter()
        .enumerate()
        .map(|(k, rx)| {
            let expected = expected.clone();
            std::thread::spawn(move || {
                let mut rows: BTreeMap<String, usize> = BTreeMap::new();
                let mut messages = 0usize;
                while rows != expected {
                    if k >= CLIENTS && messages >= 20 {
                        return None; // a client that goes away mid-stream (its receiver is dropped)
                    }
                    assert!(start.elapsed() < DEADLINE, "client {k} got only {rows:?} of {expected:?}");
                    if let Ok(msg) = rx.recv_timeout(Duration::from_millis(200))
                        && let Some(DataSourceMessage::LogMsg(LogMsg::ArrowMsg(store, arrow))) = msg.data()
                    {
                        messages += 1;
                        let chunk = Chunk::from_arrow_msg(arrow).unwrap();
                        let path = chunk.entity_path().to_string();
                        if !store.is_blueprint() && !chunk.is_static() && expected.contains_key(&path) {
                            *rows.entry(path).or_default() += chunk.num_rows();
                        }
                    }
                }
                Some(start.elapsed())
            })
        })
        .collect();
    let done: Vec<Option<Duration>> = clients.into_iter().map(|c| c.join().expect("a client failed")).collect();
    let finished: Vec<Duration> = done.iter().flatten().copied().collect();
    assert_eq!(finished.len(), CLIENTS, "every staying client received every row");
    let (rss, peak) = memory_kib(child.id());
    let limit = total_memory_kib() / 4;
    eprintln!("load: {CLIENTS} clients done in at most {:?}; server RSS {rss} KiB, peak {peak} KiB (limit {limit} KiB)", finished.iter().max().unwrap());
    assert!(peak < limit, "the server's peak memory {peak} KiB exceeds its limit {limit} KiB");

    // A late client still gets everything after the others (and the leavers) are gone.
    let rx = re_grpc_client::read::stream(&handle, uri);
    let mut rows: BTreeMap<String, usize> = BTreeMap::new();
    let late = Instant::now();
    while rows != expected {
        assert!(late.elapsed() < DEADLINE, "the late client got only {rows:?}");
        if let Ok(msg) = rx.recv_timeout(Duration::from_millis(200))
            && let Some(DataSourceMessage::LogMsg(LogMsg::ArrowMsg(store, arrow))) = msg.data()
        {
            let chunk = Chunk::from_arrow_msg(arrow).unwrap();
            let path = chunk.entity_path().to_string();
            if !store.is_blueprint() && !chunk.is_static() && expected.contains_key(&path) {
                *rows.entry(path).or_default() += chunk.num_rows();
            }
        }
    }
    assert!(Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap().success());
    assert_eq!(child.wait().unwrap().code(), Some(0));
}

const BIN: &str = env!("CARGO_BIN_EXE_synseek");

/// Load on the simulation server: 16 clients submit 200 short runs in all over HTTP (a full queue
/// answers 429, and the client tries again after its Retry-After) while 8 gRPC viewers watch the
/// stream. Every accepted run reaches `done`, every viewer receives every run (its recording with
/// each controller's termination), `GET /api/runs/{id}` answers at the 99th percentile within
/// half of a run's mean time under this load (a poll that waited for a run, the fault this guards
/// against, would take about a run's time; both scale alike with how busy the machine is, where a
/// fixed bound in milliseconds failed on a shared machine), and the server's peak resident memory stays below a quarter of the machine's
/// memory (its stream keeps at most `--stream-memory`, 512 MiB by default). The figures are printed for the README.
#[test]
fn sixteen_clients_submit_two_hundred_runs_while_eight_viewers_watch() {
    const SUBMITTERS: usize = 16;
    const RUNS: usize = 200;
    const VIEWERS: usize = 8;
    let (grpc, web) = (crate::free_port(), crate::free_port());
    let out = tempfile::tempdir().unwrap();
    let mut child = Command::new(BIN)
        .args(["serve", "--web", "--port", &grpc.to_string(), "--web-port", &web.to_string(), "--jobs", "2", "--queue", "16"])
        .arg("--out")
        .arg(out.path())
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let mut lines = BufReader::new(child.stdout.take().unwrap()).lines();
    while !lines.next().expect("serve says where it serves").unwrap().starts_with("web viewer") {}
    std::thread::spawn(move || for _ in lines {});

    let runtime = tokio::runtime::Builder::new_multi_thread().worker_threads(2).enable_all().build().unwrap();
    let handle = re_async::AsyncRuntimeHandle::new_native(runtime.handle().clone());
    let uri: re_uri::RedapUri = format!("rerun+http://127.0.0.1:{grpc}/proxy").parse().unwrap();
    let re_uri::RedapUri::Proxy(uri) = uri else { panic!("a proxy URI") };
    let laws = ["hybrid", "nonhybrid", "averaged"];
    let watching = Instant::now();
    // Each viewer: the recordings in which it saw every controller's termination, until it has
    // seen all of them (or the deadline).
    let viewers: Vec<_> = (0..VIEWERS)
        .map(|_| {
            let rx = re_grpc_client::read::stream(&handle, uri.clone());
            std::thread::spawn(move || {
                let mut ended: BTreeMap<String, usize> = BTreeMap::new();
                while ended.values().filter(|n| **n >= laws.len()).count() < RUNS && watching.elapsed() < Duration::from_secs(600) {
                    if let Ok(msg) = rx.recv_timeout(Duration::from_millis(100))
                        && let Some(DataSourceMessage::LogMsg(LogMsg::ArrowMsg(store, arrow))) = msg.data()
                    {
                        let chunk = Chunk::from_arrow_msg(arrow).unwrap();
                        if !store.is_blueprint() && laws.iter().any(|l| chunk.entity_path().to_string() == format!("/{l}/termination")) {
                            *ended.entry(store.recording_id().to_string()).or_default() += 1;
                        }
                    }
                }
                ended.into_iter().filter(|(_, n)| *n >= laws.len()).count()
            })
        })
        .collect();

    let start = Instant::now();
    let next = std::sync::Arc::new(std::sync::atomic::AtomicUsize::new(0));
    let clients: Vec<_> = (0..SUBMITTERS)
        .map(|_| {
            let next = next.clone();
            std::thread::spawn(move || {
                let (mut refused, mut latencies) = (0usize, Vec::new());
                let mut ids = Vec::new();
                while next.fetch_add(1, std::sync::atomic::Ordering::SeqCst) < RUNS {
                    let body = serde_json::json!({"scenario": "circle", "t_end": 2}).to_string();
                    loop {
                        let (code, headers, reply) = crate::server::http(web, "POST", "/api/runs", &[("Content-Type", "application/json")], body.as_bytes());
                        if code == 202 {
                            ids.push(serde_json::from_slice::<serde_json::Value>(&reply).unwrap()["id"].as_str().unwrap().to_string());
                            break;
                        }
                        assert_eq!(code, 429, "{}", String::from_utf8_lossy(&reply));
                        refused += 1;
                        let after: u64 = headers.iter().find(|(k, _)| k == "retry-after").unwrap().1.parse().unwrap();
                        std::thread::sleep(Duration::from_secs(after).min(Duration::from_millis(500)));
                    }
                }
                let mut statuses = Vec::new();
                for id in &ids {
                    loop {
                        let asked = Instant::now();
                        let (code, _, reply) = crate::server::http(web, "GET", &format!("/api/runs/{id}"), &[], b"");
                        latencies.push(asked.elapsed());
                        assert_eq!(code, 200);
                        let status = serde_json::from_slice::<serde_json::Value>(&reply).unwrap()["status"].as_str().unwrap().to_string();
                        if status != "queued" && status != "running" {
                            statuses.push(status);
                            break;
                        }
                        assert!(start.elapsed() < Duration::from_secs(600), "run {id} did not end");
                        std::thread::sleep(Duration::from_millis(20));
                    }
                }
                (ids, statuses, refused, latencies)
            })
        })
        .collect();
    let (mut ids, mut statuses, mut refused, mut latencies) = (Vec::new(), Vec::new(), 0, Vec::new());
    for c in clients {
        let (i, s, r, l) = c.join().expect("a client failed");
        ids.extend(i);
        statuses.extend(s);
        refused += r;
        latencies.extend(l);
    }
    let wall = start.elapsed();
    assert_eq!(ids.len(), RUNS);
    assert!(statuses.iter().all(|s| s == "done"), "every accepted run is done: {statuses:?}");
    let seen: Vec<usize> = viewers.into_iter().map(|v| v.join().unwrap()).collect();
    let (_, peak) = memory_kib(child.id());
    latencies.sort();
    let pct = |p: f64| latencies[((latencies.len() - 1) as f64 * p).round() as usize].as_secs_f64() * 1e3;
    let limit = total_memory_kib() / 4;
    eprintln!(
        "server load: {RUNS} runs from {SUBMITTERS} clients in {:.1} s, {refused} answered 429 (then accepted), {} polls of GET /api/runs/{{id}}: p50 {:.2} ms, p99 {:.2} ms, max {:.2} ms; {VIEWERS} viewers saw {seen:?} whole runs; server peak RSS {} MiB (limit {} MiB)",
        wall.as_secs_f64(),
        latencies.len(),
        pct(0.5),
        pct(0.99),
        pct(1.0),
        peak / 1024,
        limit / 1024
    );
    assert!(seen.iter().all(|&n| n == RUNS), "every viewer saw every run: {seen:?}");
    // `--jobs 2`: two runs at a time, so a run's mean time is 2 · wall / RUNS.
    let run_ms = 2.0 * wall.as_secs_f64() * 1e3 / RUNS as f64;
    assert!(pct(0.99) < run_ms / 2.0, "p99 {:.2} ms of GET /api/runs/{{id}}, a run's mean time {run_ms:.1} ms", pct(0.99));
    assert!(peak < limit, "peak {peak} KiB, limit {limit} KiB");
    let _ = child.kill();
    let _ = child.wait();
}
