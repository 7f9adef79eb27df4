//! The simulation server against what the second hostile test and the trial under load did to
//! it: other sites' pages (DNS rebinding, cross-origin writes), slow and oversized clients, the
//! token's cookie, a closed standard output, folders it cannot write or that another server holds,
//! ids past r999999, requests that would crash it or cost the machine, writes into its stream,
//! thousands of runs (threads and mappings must stay flat), and what the page polls.

use std::io::{BufRead as _, BufReader, Read as _, Write as _};
use std::net::TcpStream;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use rerun::external::{re_grpc_client, re_uri};
use serde_json::{Value, json};

use crate::server::{Server, header, http};
use crate::{bin, free_port, stderr_of};

/// A request with a `Host` of our choosing (the helper `http` says 127.0.0.1).
fn raw(port: u16, request: &str) -> String {
    let mut s = TcpStream::connect(("127.0.0.1", port)).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(30))).unwrap();
    s.write_all(request.as_bytes()).unwrap();
    let mut all = Vec::new();
    let _ = s.read_to_end(&mut all);
    String::from_utf8_lossy(&all).to_string()
}

fn status_of(reply: &str) -> u16 {
    reply.split(' ').nth(1).and_then(|c| c.parse().ok()).unwrap_or(0)
}

/// A page of another site that a browser resolves to 127.0.0.1 presents its own name: refused,
/// reads and writes alike. A write from a page of another site (its `Origin`) is refused too;
/// one from the server's own page is taken.
#[test]
fn a_loopback_server_answers_only_to_its_own_names_and_its_own_pages_writes() {
    let out = tempfile::tempdir().unwrap();
    let server = Server::start(out.path(), &[]);
    let body = r#"{"scenario": "circle", "t_end": 0.5, "controllers": ["hybrid"]}"#;
    let post = |host: &str, extra: &str| raw(server.web, &format!("POST /api/runs HTTP/1.0\r\nHost: {host}\r\nContent-Type: application/json\r\n{extra}Content-Length: {}\r\n\r\n{body}", body.len()));
    let web = server.web;
    assert_eq!(status_of(&raw(web, &format!("GET / HTTP/1.0\r\nHost: evil.example:{web}\r\n\r\n"))), 403);
    assert_eq!(status_of(&post(&format!("evil.example:{web}"), "")), 403);
    assert_eq!(status_of(&post(&format!("127.0.0.1:{web}"), "Origin: http://evil.example\r\n")), 403);
    assert_eq!(status_of(&post(&format!("127.0.0.1:{web}"), "Sec-Fetch-Site: cross-site\r\n")), 403);
    assert_eq!(status_of(&post(&format!("127.0.0.1:{web}"), &format!("Origin: http://127.0.0.1:{web}\r\n"))), 202);
    assert_eq!(status_of(&post(&format!("localhost:{web}"), "")), 202, "a script without an Origin (curl) on loopback");
    assert_eq!(status_of(&raw(web, &format!("HEAD /api/runs HTTP/1.0\r\nHost: 127.0.0.1:{web}\r\n\r\n"))), 200, "HEAD where GET is allowed");
}

/// Sixteen clients that start a body and send nothing more, and clients that send half a header,
/// hold nobody up: the server answers another client meanwhile, and closes the silent ones. A
/// header of megabytes is refused at its limit without being held.
#[test]
fn slow_and_oversized_clients_hold_nobody_up() {
    let out = tempfile::tempdir().unwrap();
    let server = Server::start(out.path(), &[]);
    let web = server.web;
    let mut slow = Vec::new();
    for _ in 0..16 {
        let mut s = TcpStream::connect(("127.0.0.1", web)).unwrap();
        s.write_all(b"POST /api/runs HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\nTransfer-Encoding: chunked\r\n\r\n5\r\n{\"sce").unwrap();
        slow.push(s);
    }
    for _ in 0..4 {
        let mut s = TcpStream::connect(("127.0.0.1", web)).unwrap();
        s.write_all(b"GET /api/server HTTP/1.1\r\nHost: 127.0").unwrap();
        slow.push(s);
    }
    // Answered at once, not after the slow ones (the socket gives up after 10 s).
    let mut s = TcpStream::connect(("127.0.0.1", web)).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
    s.write_all(b"GET /api/server HTTP/1.0\r\nHost: 127.0.0.1\r\n\r\n").unwrap();
    let mut reply = Vec::new();
    s.read_to_end(&mut reply).expect("the server answers while slow clients hold connections");
    assert_eq!(status_of(&String::from_utf8_lossy(&reply)), 200);
    // A client that sends half a header and then nothing is closed.
    let mut silent = TcpStream::connect(("127.0.0.1", web)).unwrap();
    silent.write_all(b"GET / HTTP/1.1\r\nHost: 1").unwrap();
    silent.set_read_timeout(Some(Duration::from_secs(40))).unwrap();
    let mut rest = Vec::new();
    let _ = silent.read_to_end(&mut rest);
    let pid = server.child.as_ref().unwrap().id();
    let rss = || {
        std::fs::read_to_string(format!("/proc/{pid}/status")).unwrap().lines().find_map(|l| l.strip_prefix("VmRSS:").map(|v| v.trim().trim_end_matches("kB").trim().parse::<u64>().unwrap())).unwrap()
    };
    let before = rss();
    // Header lines of 100 MB: refused at the limit, not kept.
    for _ in 0..4 {
        let mut s = TcpStream::connect(("127.0.0.1", web)).unwrap();
        s.set_write_timeout(Some(Duration::from_secs(20))).unwrap();
        let _ = s.write_all(b"GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Big: ");
        let chunk = vec![b'a'; 1 << 20];
        for _ in 0..100 {
            if s.write_all(&chunk).is_err() {
                break;
            }
        }
    }
    // An 8 MB header: refused (431), or the connection closed, never answered as a request.
    let mut s = TcpStream::connect(("127.0.0.1", web)).unwrap();
    s.set_write_timeout(Some(Duration::from_secs(20))).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(20))).unwrap();
    let _ = s.write_all(b"GET /api/server HTTP/1.0\r\nHost: 127.0.0.1\r\nX-Eight: ");
    for _ in 0..8 {
        if s.write_all(&[b'b'; 1 << 20]).is_err() {
            break;
        }
    }
    let _ = s.write_all(b"\r\n\r\n");
    let mut reply = Vec::new();
    let _ = s.read_to_end(&mut reply);
    let reply = String::from_utf8_lossy(&reply);
    assert!(reply.is_empty() || status_of(&reply) == 431, "an 8 MB header is refused: {reply}");
    assert!(rss() < before + 64 * 1024, "the server holds no oversized header: {} kB then {} kB", before, rss());
    let (code, _, _) = http(web, "GET", "/api/server", &[], b"");
    assert_eq!(code, 200);
    drop(slow);
}

/// The token's cookie is set only to the token itself (a `?token=` of another value, on a request
/// authorised by its header, sets nothing, so nothing can be injected), its name carries the port,
/// the scheme `bearer` is taken in any case, the printed viewer URL carries the token, and the
/// token can come from the environment or a file instead of the command line (where `ps` shows it).
#[test]
fn the_token_sets_only_its_own_per_port_cookie_and_need_not_be_on_the_command_line() {
    let token = "0123456789abcdef-token";
    let out = tempfile::tempdir().unwrap();
    let (grpc, web) = (free_port(), free_port());
    let mut child = Command::new(bin())
        .args(["serve", "--web", "--port", &grpc.to_string(), "--web-port", &web.to_string()])
        .arg("--out")
        .arg(out.path())
        .env("SYNSEEK_TOKEN", token)
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let mut lines = BufReader::new(child.stdout.take().unwrap()).lines();
    let mut said = String::new();
    while !said.contains("web viewer: open") {
        said += &(lines.next().expect("serve says where").unwrap() + "\n");
    }
    std::thread::spawn(move || for _ in lines {});
    assert!(said.contains(&format!("/?token={token}")) && said.lines().any(|l| l.starts_with("web viewer") && l.contains(&format!("token={token}"))), "{said}");
    let cmdline = std::fs::read_to_string(format!("/proc/{}/cmdline", child.id())).unwrap();
    assert!(!cmdline.contains(token), "the token is not on the command line");
    let bearer = format!("Bearer {token}");
    let (code, headers, _) = http(web, "GET", "/?token=x;Path=/;Domain=evil", &[("Authorization", &bearer)], b"");
    assert_eq!(code, 200);
    assert_eq!(header(&headers, "set-cookie"), None, "no cookie for a query that is not the token");
    let (code, headers, _) = http(web, "GET", &format!("/?token={token}"), &[], b"");
    assert_eq!(code, 200);
    assert_eq!(header(&headers, "set-cookie"), Some(format!("synseek_token_{web}={token}; HttpOnly; SameSite=Strict; Path=/").as_str()));
    let lower = format!("bearer {token}");
    assert_eq!(http(web, "GET", "/api/server", &[("Authorization", &lower)], b"").0, 200, "the scheme in lower case");
    let other_port = format!("synseek_token_{}={token}", web + 1);
    assert_eq!(http(web, "GET", "/api/server", &[("Cookie", &other_port)], b"").0, 401, "another port's cookie");
    let _ = child.kill();
    let _ = child.wait();
    let file = out.path().join("token");
    std::fs::write(&file, format!("{token}\n")).unwrap();
    let server = Server::start(&out.path().join("second"), &["--token-file", file.to_str().unwrap()]);
    assert_eq!(http(server.web, "GET", "/api/server", &[("Authorization", &bearer)], b"").0, 200);
    assert_eq!(http(server.web, "GET", "/api/server", &[], b"").0, 401);
}

/// A server whose standard output is closed (`serve --web | head -1`) goes on serving.
#[test]
fn a_server_whose_standard_output_closes_goes_on_serving() {
    let out = tempfile::tempdir().unwrap();
    let (grpc, web) = (free_port(), free_port());
    let mut child = Command::new("bash")
        .arg("-c")
        .arg(format!("\"$SYNSEEK\" serve --web --port {grpc} --web-port {web} --out out | head -1"))
        .env("SYNSEEK", bin())
        .current_dir(out.path())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while TcpStream::connect(("127.0.0.1", web)).is_err() {
        assert!(start.elapsed() < Duration::from_secs(30), "the server did not start");
        std::thread::sleep(Duration::from_millis(50));
    }
    // Its later messages (the page's URL) meet the closed pipe; it must still answer.
    std::thread::sleep(Duration::from_secs(1));
    let (code, _, _) = http(web, "GET", "/api/server", &[], b"");
    assert_eq!(code, 200);
    let _ = Command::new("pkill").args(["-INT", "-f", "--", &format!("web-port {web}")]).status();
    let _ = child.wait();
}

/// A folder another server holds, and a read-only folder, are refused when the server starts
/// (they took runs and answered every one with 500).
#[test]
fn a_folder_another_server_holds_or_that_cannot_be_written_is_refused_at_the_start() {
    let out = tempfile::tempdir().unwrap();
    let first = Server::start(out.path(), &[]);
    let o = Command::new(bin()).args(["serve", "--web", "--port", &free_port().to_string(), "--web-port", &free_port().to_string()]).arg("--out").arg(out.path()).output().unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", stderr_of(&o));
    assert!(stderr_of(&o).contains("another synseek serve"), "{}", stderr_of(&o));
    drop(first);
    let ro = out.path().join("ro");
    std::fs::create_dir(&ro).unwrap();
    if !Command::new("mount").args(["-t", "tmpfs", "-o", "ro,size=64k", "tmpfs"]).arg(&ro).stderr(Stdio::null()).status().is_ok_and(|s| s.success()) {
        eprintln!("skipped the read-only folder: cannot mount a tmpfs here");
        return;
    }
    let o = Command::new(bin()).args(["serve", "--web", "--port", &free_port().to_string(), "--web-port", &free_port().to_string()]).arg("--out").arg(&ro).output().unwrap();
    let _ = Command::new("umount").arg(&ro).status();
    assert_eq!(o.status.code(), Some(1), "{}", stderr_of(&o));
    assert!(stderr_of(&o).contains("cannot write into the output folder"), "{}", stderr_of(&o));
}

/// Past r999999 the ids go on (r1000000 is served), and a restart neither hides nor reuses them.
#[test]
fn run_ids_past_r999999_are_served_and_never_reused() {
    let out = tempfile::tempdir().unwrap();
    let server = Server::start(out.path(), &[]);
    let first = server.submit(json!({"scenario": "circle", "t_end": 0.5, "controllers": ["hybrid"]}));
    server.wait(&first, |s| s == "done");
    drop(server);
    // That run, numbered as the millionth.
    let dir = out.path().join("r999999");
    std::fs::rename(out.path().join(&first), &dir).unwrap();
    let status = std::fs::read_to_string(dir.join("status.json")).unwrap().replace(&first, "r999999");
    std::fs::write(dir.join("status.json"), status).unwrap();
    let server = Server::start(out.path(), &[]);
    let id = server.submit(json!({"scenario": "circle", "t_end": 0.5, "controllers": ["hybrid"]}));
    assert_eq!(id, "r1000000");
    server.wait(&id, |s| s == "done");
    assert_eq!(server.json("GET", "/api/runs/r1000000", None).0, 200);
    drop(server);
    let server = Server::start(out.path(), &[]);
    assert_eq!(server.json("GET", "/api/runs/r1000000", None).0, 200, "listed after a restart");
    assert_eq!(server.submit(json!({"scenario": "circle", "t_end": 0.5, "controllers": ["hybrid"]})), "r1000001", "not reused");
}

/// A key of thousands of dotted levels (which overflowed a thread's stack and aborted the server)
/// and runs that would take the machine's memory and disk are refused before they are accepted;
/// the server goes on.
#[test]
fn requests_that_would_crash_or_exhaust_the_server_are_refused() {
    let out = tempfile::tempdir().unwrap();
    let server = Server::start(out.path(), &[]);
    let deep = vec!["a"; 5000].join(".");
    let (code, reply) = server.json("POST", "/api/runs", Some(json!({"scenario": "circle", "set": {deep: 1}})));
    assert_eq!(code, 400, "{reply}");
    let (code, reply) = server.json("POST", "/api/runs", Some(json!({"scenario": "circle", "set": {"solver.samples_per_second": 1e7, "t_end": 1}})));
    assert_eq!(code, 400, "{reply}");
    assert!(reply["error"].as_str().unwrap().contains("--max-samples"), "{reply}");
    let (code, reply) = server.json("POST", "/api/runs", Some(json!({"scenario": "circle", "t_end": 100000, "set": {"solver.samples_per_second": 1}})));
    assert_eq!(code, 400, "{reply}");
    assert!(reply["error"].as_str().unwrap().contains("--max-steps"), "{reply}");
    assert_eq!(server.json("GET", "/api/server", None).0, 200);
    assert_eq!(server.json("GET", "/api/runs", None).1["total"], 0, "nothing was accepted");
}

/// The stream is watched, not written to: a recording another program logs into the server's
/// gRPC port is refused, and no viewer sees it beside the server's runs.
#[test]
fn nobody_can_write_into_the_servers_stream() {
    let out = tempfile::tempdir().unwrap();
    let server = Server::start(out.path(), &[]);
    let url = format!("rerun+http://127.0.0.1:{}/proxy", server.grpc);
    {
        let rec = rerun::RecordingStreamBuilder::new("intruder").recording_id("intruder-1").connect_grpc_opts(url.as_str()).unwrap();
        rec.log("/intruder", &rerun::TextLog::new("not a run")).unwrap();
        let _ = rec.flush_with_timeout(Duration::from_secs(5));
    }
    let id = server.submit(json!({"scenario": "circle", "t_end": 0.5, "controllers": ["hybrid"]}));
    server.wait(&id, |s| s == "done");
    let runtime = tokio::runtime::Builder::new_multi_thread().worker_threads(1).enable_all().build().unwrap();
    let handle = re_async::AsyncRuntimeHandle::new_native(runtime.handle().clone());
    let uri: re_uri::RedapUri = url.parse().unwrap();
    let re_uri::RedapUri::Proxy(uri) = uri else { panic!("a proxy URI") };
    let rx = re_grpc_client::read::stream(&handle, uri);
    let mut apps = std::collections::BTreeSet::new();
    let start = Instant::now();
    while start.elapsed() < Duration::from_secs(5) {
        if let Ok(msg) = rx.recv_timeout(Duration::from_millis(200))
            && let Some(re_log_channel::DataSourceMessage::LogMsg(rerun::log::LogMsg::SetStoreInfo(info))) = msg.data()
        {
            apps.insert(info.info.store_id.application_id().to_string());
        }
    }
    assert!(apps.iter().any(|a| a.contains("circle")), "the server's run is there: {apps:?}");
    assert!(!apps.contains("intruder"), "{apps:?}");
}

/// Two runs of one scenario and seed that differ in ε are two recordings (the viewer merged
/// them, every curve twice); a recording has a name, and an application id per scenario and set
/// of controllers (whose layout the viewer applies to every recording of the application).
#[test]
fn recordings_of_different_runs_have_their_own_ids_names_and_layouts() {
    let dir = tempfile::tempdir().unwrap();
    for (out, eps) in [("a", "0.2"), ("b", "0.1")] {
        let o = crate::synseek_in(&["run", "circle", "--t-end", "1", "--set", &format!("epsilon={eps}"), "--out", out], dir.path());
        assert_eq!(o.status.code(), Some(0), "{}", stderr_of(&o));
    }
    let o = crate::synseek_in(&["run", "sphere", "--t-end", "1", "--controllers", "hybrid", "--out", "c"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr_of(&o));
    let info = |f: &str| synseek::io::record::inspect(&dir.path().join(f)).unwrap();
    let (a, b, c) = (info("a/circle.rrd"), info("b/circle.rrd"), info("c/sphere.rrd"));
    assert_ne!(a.recording_id, b.recording_id);
    assert_eq!(a.application_id, "synseek circle [hybrid nonhybrid averaged]");
    assert_eq!(c.application_id, "synseek sphere [hybrid]");
    assert!(a.entities.iter().any(|e| e.path.starts_with("/__properties")), "a recording has its name: {:?}", a.entities.iter().map(|e| &e.path).collect::<Vec<_>>());
}

/// The page polls what changed since its last poll, not every run; the viewer's page fetches no
/// fonts and no examples from the internet.
#[test]
fn the_page_polls_what_changed_and_the_viewer_fetches_nothing_from_elsewhere() {
    let out = tempfile::tempdir().unwrap();
    let server = Server::start(out.path(), &[]);
    let ids: Vec<String> = (0..3).map(|_| server.submit(json!({"scenario": "circle", "t_end": 0.5, "controllers": ["hybrid"]}))).collect();
    for id in &ids {
        server.wait(id, |s| s == "done");
    }
    let (_, all) = server.json("GET", "/api/runs", None);
    assert_eq!(all["total"], 3);
    let version = all["version"].as_u64().unwrap();
    let (_, none) = server.json("GET", &format!("/api/runs?since={version}"), None);
    assert_eq!(none["runs"].as_array().unwrap().len(), 0, "nothing changed: {none}");
    let id = server.submit(json!({"scenario": "circle", "t_end": 0.5, "controllers": ["hybrid"]}));
    server.wait(&id, |s| s == "done");
    let (_, one) = server.json("GET", &format!("/api/runs?since={version}"), None);
    let changed: Vec<&str> = one["runs"].as_array().unwrap().iter().map(|r| r["id"].as_str().unwrap()).collect();
    assert_eq!(changed, [id.as_str()]);
    let (_, page) = server.json("GET", "/api/runs?limit=2", None);
    assert_eq!(page["runs"].as_array().unwrap().len(), 2);
    let (_, info) = server.json("GET", "/api/server", None);
    assert!(info["viewer"].as_str().unwrap().contains("manifest_url="), "{info}");
    let (code, _, index) = http(server.web, "GET", "/viewer/", &[], b"");
    assert_eq!(code, 200);
    let index = String::from_utf8_lossy(&index);
    assert!(!index.contains("fonts.googleapis.com") && !index.contains("fonts.gstatic.com"), "the viewer's page loads no fonts from the internet");
    let (code, _, manifest) = http(server.web, "GET", "/viewer/examples_manifest.json", &[], b"");
    assert_eq!((code, manifest.as_slice()), (200, &b"[]"[..]));
}

/// Thousands of short runs: the server's threads and memory mappings stay flat (each run left
/// two recording streams and two batcher threads behind, and about 4,000 runs aborted it), and
/// so does its memory beyond the stream's budget.
#[test]
fn threads_and_mappings_stay_flat_over_five_thousand_runs() {
    const RUNS: usize = 5000;
    let out = tempfile::tempdir().unwrap();
    let server = Server::start(out.path(), &["--jobs", "2", "--queue", "64", "--keep", "50", "--stream-memory", "67108864"]);
    let pid = server.child.as_ref().unwrap().id();
    let threads = || std::fs::read_dir(format!("/proc/{pid}/task")).unwrap().count();
    let maps = || std::fs::read_to_string(format!("/proc/{pid}/maps")).unwrap().lines().count();
    let rss = || {
        std::fs::read_to_string(format!("/proc/{pid}/status")).unwrap().lines().find_map(|l| l.strip_prefix("VmRSS:").map(|v| v.trim().trim_end_matches("kB").trim().parse::<u64>().unwrap())).unwrap()
    };
    let body = json!({"scenario": "circle", "t_end": 0.05, "controllers": ["hybrid"]}).to_string();
    let mut samples = Vec::new();
    for k in 0..RUNS {
        loop {
            let (code, headers, reply) = http(server.web, "POST", "/api/runs", &[("Content-Type", "application/json")], body.as_bytes());
            if code == 202 {
                break;
            }
            assert_eq!(code, 429, "{}", String::from_utf8_lossy(&reply));
            let after: u64 = header(&headers, "retry-after").unwrap().parse().unwrap();
            std::thread::sleep(Duration::from_millis(20).max(Duration::from_secs(after).min(Duration::from_millis(100))));
        }
        if k == 500 || k == RUNS - 1 {
            // Let the queue drain before counting.
            let start = Instant::now();
            while server.json("GET", "/api/server", None).1["queued"].as_u64().unwrap() + server.json("GET", "/api/server", None).1["running"].as_u64().unwrap() > 0 {
                assert!(start.elapsed() < Duration::from_secs(300));
                std::thread::sleep(Duration::from_millis(100));
            }
            // Then past the 10 s for which tokio keeps an idle thread of its blocking pool (each
            // request is routed on one, and how many are alive depends on the requests' timing,
            // not on the runs): what is left is what the runs left. Measured after 0.5 s, the
            // count differed by 3 between the two samples in one CI run of ten.
            std::thread::sleep(Duration::from_secs(11));
            samples.push((threads(), maps(), rss()));
        }
    }
    let ((t0, m0, r0), (t1, m1, r1)) = (samples[0], samples[1]);
    eprintln!("after 500 runs: {t0} threads, {m0} mappings, {r0} kB; after {RUNS}: {t1} threads, {m1} mappings, {r1} kB");
    assert!(t1 <= t0 + 2, "threads grow with the runs: {t0} then {t1}");
    // The leak this guards against left about 16 mappings per run (72,000 over these 4,500). The
    // allowance is glibc's: its malloc opens arenas (up to 8 per core, a mapping or two each) as
    // threads first allocate, which added 8 mappings in one run of this test and none in another.
    let arenas = 2 * 8 * std::thread::available_parallelism().map_or(2, |n| n.get());
    assert!(m1 <= m0 + arenas, "memory mappings grow with the runs: {m0} then {m1} (allowance {arenas} for malloc's arenas)");
    assert!(r1 <= r0 + 128 * 1024, "memory grows with the runs beyond the stream's budget: {r0} kB then {r1} kB");
    let (_, list) = server.json("GET", "/api/runs?limit=1", None);
    assert_eq!(list["total"].as_u64(), Some(RUNS as u64));
    // Idle, it does nothing (leaked threads ticked: 1.2 CPU-s per 10 s after 570 runs).
    let cpu = || -> u64 {
        let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).unwrap();
        let fields: Vec<&str> = stat.rsplit_once(')').unwrap().1.split_whitespace().collect();
        fields[11].parse::<u64>().unwrap() + fields[12].parse::<u64>().unwrap()
    };
    let before = cpu();
    std::thread::sleep(Duration::from_secs(5));
    let ticks = cpu() - before;
    assert!(ticks < 25, "an idle server used {ticks} clock ticks in 5 s");
    let _ = Value::Null;
}
