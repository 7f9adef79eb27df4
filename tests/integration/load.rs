//! Load on `serve`: 32 gRPC clients connect at once on loopback while the runs proceed, and each
//! receives every row of every run; 8 more clients go away mid-stream and the others do not
//! notice; the server's peak resident memory stays below its buffer limit (a quarter of the
//! machine's memory), and every client is done within a bounded time.

use std::collections::BTreeMap;
use std::io::{BufRead as _, BufReader};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use re_log_channel::DataSourceMessage;
use rerun::external::{re_grpc_client, re_uri};
use rerun::log::{Chunk, LogMsg};
use synseek::controller::Law;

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
