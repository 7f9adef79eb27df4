//! The simulation server's API against a real `synseek serve --web` on loopback: every endpoint and
//! every status it answers, bad input refused with the CLI's message and nothing run, a run
//! cancelled mid-way with whole files, the queue's limit, the token, a restart that lists what
//! was finished, and the files equal to those `synseek run` writes with the same settings. The
//! browser, the fuzzing, the load and the SIGKILL fault are tests/server/*.py (run by .ci/run).

use std::io::{BufRead as _, BufReader, Read as _, Write as _};
use std::net::TcpStream;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use serde_json::{Value, json};

const BIN: &str = env!("CARGO_BIN_EXE_synseek");

use crate::free_port;

/// A server on free loopback ports, stopped (SIGINT) when dropped.
pub struct Server {
    pub child: Option<Child>,
    pub web: u16,
    pub grpc: u16,
    pub said: String,
}

impl Server {
    pub fn start(out: &Path, extra: &[&str]) -> Server {
        let (grpc, web) = (free_port(), free_port());
        let mut child = Command::new(crate::bin())
            .args(["serve", "--web", "--port", &grpc.to_string(), "--web-port", &web.to_string()])
            .arg("--out")
            .arg(out)
            .args(extra)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let mut lines = BufReader::new(child.stdout.take().unwrap()).lines();
        let mut said = String::new();
        while !said.contains("web viewer: open") {
            match lines.next() {
                Some(l) => said += &(l.unwrap() + "\n"),
                None => panic!("serve stopped: {said}"),
            }
        }
        std::thread::spawn(move || for _ in lines {});
        Server { child: Some(child), web, grpc, said }
    }

    pub fn call(&self, method: &str, path: &str, headers: &[(&str, &str)], body: &[u8]) -> (u16, Vec<(String, String)>, Vec<u8>) {
        http(self.web, method, path, headers, body)
    }

    pub fn json(&self, method: &str, path: &str, body: Option<Value>) -> (u16, Value) {
        let bytes = body.map(|b| b.to_string().into_bytes()).unwrap_or_default();
        let (status, _, body) = self.call(method, path, &[("Content-Type", "application/json")], &bytes);
        (status, serde_json::from_slice(&body).unwrap_or_else(|e| panic!("{method} {path}: not JSON ({e}): {}", String::from_utf8_lossy(&body))))
    }

    /// Submits a run and returns its id.
    pub fn submit(&self, body: Value) -> String {
        let (status, run) = self.json("POST", "/api/runs", Some(body.clone()));
        assert_eq!(status, 202, "{body}: {run}");
        run["id"].as_str().unwrap().to_string()
    }

    /// Polls a run until `done(status)`.
    pub fn wait(&self, id: &str, until: impl Fn(&str) -> bool) -> Value {
        let start = Instant::now();
        loop {
            let (code, run) = self.json("GET", &format!("/api/runs/{id}"), None);
            assert_eq!(code, 200, "{run}");
            if until(run["status"].as_str().unwrap()) {
                return run;
            }
            assert!(start.elapsed() < Duration::from_secs(120), "run {id} stays {}", run["status"]);
            std::thread::sleep(Duration::from_millis(50));
        }
    }

    /// SIGINT, then the exit code and standard error.
    pub fn stop(mut self) -> (Option<i32>, String) {
        crate::interrupt_and_wait(self.child.take().unwrap())
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        if let Some(mut c) = self.child.take() {
            let _ = c.kill();
            let _ = c.wait();
        }
    }
}

/// One HTTP/1.0 request on loopback: the status, the headers and the body.
pub fn http(port: u16, method: &str, path: &str, headers: &[(&str, &str)], body: &[u8]) -> (u16, Vec<(String, String)>, Vec<u8>) {
    let mut s = TcpStream::connect(("127.0.0.1", port)).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(60))).unwrap();
    let mut head = format!("{method} {path} HTTP/1.0\r\nHost: 127.0.0.1\r\nContent-Length: {}\r\n", body.len());
    for (k, v) in headers {
        head += &format!("{k}: {v}\r\n");
    }
    head += "\r\n";
    s.write_all(head.as_bytes()).unwrap();
    // A server that refuses a long body before reading it may close early: not an error here.
    let _ = s.write_all(body);
    let mut all = Vec::new();
    let _ = s.read_to_end(&mut all);
    let split = all.windows(4).position(|w| w == b"\r\n\r\n").unwrap_or_else(|| panic!("{method} {path}: no HTTP response: {}", String::from_utf8_lossy(&all)));
    let head = String::from_utf8_lossy(&all[..split]).to_string();
    let mut lines = head.lines();
    let status = lines.next().unwrap().split(' ').nth(1).unwrap().parse().unwrap();
    let headers = lines.filter_map(|l| l.split_once(':')).map(|(k, v)| (k.trim().to_ascii_lowercase(), v.trim().to_string())).collect();
    (status, headers, all[split + 4..].to_vec())
}

pub fn header<'a>(headers: &'a [(String, String)], name: &str) -> Option<&'a str> {
    headers.iter().find(|(k, _)| k == name).map(|(_, v)| v.as_str())
}

#[test]
fn every_endpoint_answers_as_described_and_the_files_equal_those_of_synseek_run() {
    let out = tempfile::tempdir().unwrap();
    let server = Server::start(out.path(), &[]);
    assert!(server.said.contains(&format!("control page: open http://127.0.0.1:{}/ in a browser", server.web)), "{}", server.said);

    let (code, _, page) = server.call("GET", "/", &[], b"");
    assert_eq!(code, 200);
    let page = String::from_utf8(page).unwrap();
    assert!(page.contains("/api/runs") && !page.contains("https://"), "the page is served from the binary and fetches nothing from elsewhere");
    let (code, info) = server.json("GET", "/api/server", None);
    assert_eq!(code, 200);
    assert!(info["viewer"].as_str().unwrap().starts_with("/viewer/?url=rerun%2Bhttp"), "{info}");
    let (code, headers, wasm) = server.call("GET", "/viewer/re_viewer_bg.wasm", &[], b"");
    assert_eq!((code, &wasm[..4]), (200, &b"\0asm"[..]));
    assert_eq!(header(&headers, "content-length"), Some(wasm.len().to_string().as_str()));

    let (code, catalogue) = server.json("GET", "/api/scenarios", None);
    assert_eq!(code, 200);
    let names: Vec<&str> = catalogue["scenarios"].as_array().unwrap().iter().map(|s| s["name"].as_str().unwrap()).collect();
    assert_eq!(names, synseek::simulation::scenario::Registry::builtin().scenario_names());

    // A run with a changed ε, and the same run by `synseek run`.
    let id = server.submit(json!({"scenario": "circle", "set": {"epsilon": 0.1}, "t_end": 5, "seed": 3, "controllers": ["hybrid", "nonhybrid"]}));
    let run = server.wait(&id, |s| s == "done");
    assert_eq!((run["outcome"].as_str(), run["t"].as_f64()), (Some("completed"), Some(5.0)), "{run}");
    let cli = tempfile::tempdir().unwrap();
    let o = Command::new(BIN)
        .args(["run", "circle", "--set", "epsilon=0.1", "--t-end", "5", "--seed", "3", "--controllers", "hybrid,nonhybrid", "--export", "csv"])
        .arg("--out")
        .arg(cli.path())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for c in ["hybrid", "nonhybrid"] {
        let (code, headers, csv) = server.call("GET", &format!("/api/runs/{id}/arcs/{c}.csv"), &[], b"");
        assert_eq!(code, 200);
        assert_eq!(header(&headers, "content-type"), Some("text/csv"));
        assert_eq!(csv, std::fs::read(cli.path().join(format!("circle.{c}.arc.csv"))).unwrap(), "{c}: the CSV equals that of `synseek run --export csv`");
        let (code, _, parquet) = server.call("GET", &format!("/api/runs/{id}/arcs/{c}.parquet"), &[], b"");
        assert_eq!((code, &parquet[..4]), (200, &b"PAR1"[..]));
    }
    // The summaries agree but for the wall-clock seconds.
    let (code, summary) = server.json("GET", &format!("/api/runs/{id}/summary.json"), None);
    assert_eq!(code, 200);
    let mut theirs: Value = serde_json::from_slice(&std::fs::read(cli.path().join("circle.summary.json")).unwrap()).unwrap();
    let mut ours = summary.clone();
    for s in [&mut ours, &mut theirs] {
        for r in s["runs"].as_array_mut().unwrap() {
            r["wall_seconds"] = json!(0);
        }
    }
    assert_eq!(ours, theirs);
    assert_eq!(run["summary"], summary, "the run's status carries the summary file's content");
    // The recording holds the same arcs: exported again, they equal the CLI's CSV.
    let (code, _, rrd) = server.call("GET", &format!("/api/runs/{id}/recording.rrd"), &[], b"");
    assert_eq!(code, 200);
    let again = tempfile::tempdir().unwrap();
    std::fs::write(again.path().join("r.rrd"), &rrd).unwrap();
    let o = Command::new(BIN).arg("export").arg(again.path().join("r.rrd")).args(["--format", "csv", "--out"]).arg(again.path()).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(std::fs::read(again.path().join("circle.hybrid.arc.csv")).unwrap(), std::fs::read(cli.path().join("circle.hybrid.arc.csv")).unwrap());

    // A user's whole scenario as TOML text.
    let toml = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/assets/scenarios/circle.toml")).unwrap().replace("name = \"circle\"", "name = \"mine\"");
    let mine = server.submit(json!({"toml": toml, "t_end": 1, "controllers": ["hybrid"]}));
    assert_eq!(server.wait(&mine, |s| s == "done")["scenario"], "mine");

    // The list, newest first; unknown runs, files and methods.
    let (code, list) = server.json("GET", "/api/runs", None);
    assert_eq!(code, 200);
    let ids: Vec<&str> = list["runs"].as_array().unwrap().iter().map(|r| r["id"].as_str().unwrap()).collect();
    assert_eq!(ids, [mine.as_str(), id.as_str()]);
    for (method, path, want) in [
        ("GET", "/api/runs/r999999", 404),
        ("GET", "/api/runs/nonsense", 404),
        ("GET", &format!("/api/runs/{id}/arcs/averaged.csv") as &str, 404),
        ("GET", &format!("/api/runs/{id}/arcs/hybrid.txt"), 404),
        ("GET", "/api/nothing", 404),
        ("PUT", "/api/runs", 405),
        ("POST", &format!("/api/runs/{id}"), 405),
        ("DELETE", "/api/scenarios", 405),
        ("DELETE", &format!("/api/runs/{id}"), 409),
    ] {
        let (code, headers, body) = server.call(method, path, &[], b"");
        assert_eq!(code, want, "{method} {path}: {}", String::from_utf8_lossy(&body));
        let v: Value = serde_json::from_slice(&body).unwrap();
        assert!(v["error"].is_string(), "{method} {path}: {v}");
        if want == 405 {
            assert!(header(&headers, "allow").is_some());
        }
    }
    let (code, _, _) = server.call("POST", "/api/runs", &[("Content-Type", "text/plain")], br#"{"scenario": "circle"}"#);
    assert_eq!(code, 415, "a run is JSON (which also keeps other sites' forms out)");
    let (code, _) = server.json("POST", "/api/runs", Some(json!({"scenario": "circle", "set": {"name": "x".repeat(2 << 20)}})));
    assert_eq!(code, 413);
    let (code, err) = server.stop();
    assert_eq!(code, Some(0), "an idle server stops with 0 on SIGINT: {err}");
}

#[test]
fn bad_input_is_a_400_with_the_cli_s_message_and_nothing_runs() {
    let out = tempfile::tempdir().unwrap();
    let server = Server::start(out.path(), &[]);
    let cli = |args: &[&str]| {
        let o = Command::new(BIN).arg("run").args(args).args(["--no-record", "--out"]).arg(out.path().join("cli")).output().unwrap();
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        String::from_utf8(o.stderr).unwrap().trim().strip_prefix("synseek: ").unwrap().to_string()
    };
    // Each body, and the command line that says the same thing (or a phrase of the message).
    let schedule: Vec<Vec<f64>> = (0..40).map(|k| vec![k as f64 * 0.01, if k % 2 == 0 { 1.0 } else { -1.0 }]).collect();
    let cases: Vec<(Value, Option<Vec<String>>, &str)> = vec![
        (json!({"scenario": "circle", "set": {"epsilon": -1}}), Some(vec!["circle".into(), "--set".into(), "epsilon=-1".into()]), "epsilon"),
        (json!({"scenario": "nowhere"}), Some(vec!["nowhere".into()]), "nowhere"),
        (json!({"scenario": "circle", "controllers": ["pid"]}), Some(vec!["circle".into(), "--controllers".into(), "pid".into()]), "pid"),
        (json!({"scenario": "circle", "set": {"no_such_key": 1}}), Some(vec!["circle".into(), "--set".into(), "no_such_key=1".into()]), "no_such_key"),
        (json!({"scenario": "circle", "set": {"delta": 10}}), Some(vec!["circle".into(), "--set".into(), "delta=10".into()]), "delta"),
        (json!({"scenario": "circle", "t_end": 1e12}), Some(vec!["circle".into(), "--t-end".into(), "1e12".into()]), "t_end"),
        (json!({"scenario": "circle", "set": {"schedule": schedule}}), None, "(15a)"),
        (json!({"toml": "this is = = not toml"}), None, "TOML"),
        (json!({"scenario": "circle", "epsilon": 0.1}), None, "unknown field `epsilon`"),
    ];
    for (body, args, says) in cases {
        let (code, v) = server.json("POST", "/api/runs", Some(body.clone()));
        assert_eq!(code, 400, "{body}: {v}");
        let message = v["error"].as_str().unwrap();
        assert!(message.contains(says), "{body}: {message}");
        if let Some(args) = args {
            let args: Vec<&str> = args.iter().map(String::as_str).collect();
            assert_eq!(message, cli(&args), "{body}: the API says what the command line says");
        }
    }
    let (code, _, _) = server.call("POST", "/api/runs", &[("Content-Type", "application/json")], b"{\"scenario\": ");
    assert_eq!(code, 400, "malformed JSON");
    let (_, list) = server.json("GET", "/api/runs", None);
    assert_eq!(list["runs"], json!([]), "nothing ran");
    assert!(
        out.path().read_dir().unwrap().all(|e| {
            let n = e.unwrap().file_name();
            n == "cli" || n == ".synseek-serve.lock"
        }),
        "no run folder was made"
    );
    drop(server);
}

#[test]
fn a_cancelled_run_ends_cancelled_with_whole_files_and_a_full_queue_answers_429() {
    let out = tempfile::tempdir().unwrap();
    // Limits raised for a run long enough to cancel mid-way.
    let server = Server::start(out.path(), &["--jobs", "1", "--queue", "1", "--max-samples", "5000000", "--max-steps", "1000000000"]);
    // Long enough to be cancelled mid-way (the circle runs about 5,000 simulated seconds per second).
    let long = json!({"scenario": "circle", "t_end": 100000, "controllers": ["hybrid"]});
    let running = server.submit(long.clone());
    let run = server.wait(&running, |s| s == "running");
    assert!(run["finished"].is_null());
    let queued = server.submit(long.clone());
    let (code, headers, body) = server.call("POST", "/api/runs", &[("Content-Type", "application/json")], long.to_string().as_bytes());
    assert_eq!(code, 429, "{}", String::from_utf8_lossy(&body));
    assert!(header(&headers, "retry-after").is_some_and(|s| s.parse::<u64>().is_ok_and(|n| n >= 1)));
    let (code, _, _) = server.call("GET", &format!("/api/runs/{running}/recording.rrd"), &[], b"");
    assert_eq!(code, 409, "no files before the run ends");

    // The queued one ends at once, the running one at its next step, with its files whole.
    let (code, v) = server.json("DELETE", &format!("/api/runs/{queued}"), None);
    assert_eq!((code, v["status"].as_str()), (202, Some("cancelled")));
    std::thread::sleep(Duration::from_millis(500));
    let (code, _) = server.json("DELETE", &format!("/api/runs/{running}"), None);
    assert_eq!(code, 202);
    let run = server.wait(&running, |s| s != "running");
    assert_eq!(run["status"], "cancelled", "{run}");
    let t = run["t"].as_f64().unwrap();
    assert!(t > 0.0 && t < 100000.0, "it stopped mid-way, at t = {t}");
    assert_eq!(run["summary"]["runs"][0]["termination"], "interrupted");
    let (code, _, rrd) = server.call("GET", &format!("/api/runs/{running}/recording.rrd"), &[], b"");
    assert_eq!(code, 200);
    let file = out.path().join("cut.rrd");
    std::fs::write(&file, rrd).unwrap();
    let o = Command::new(BIN).arg("inspect").arg(&file).output().unwrap();
    assert!(o.status.success(), "the cut run's recording is whole: {}", String::from_utf8_lossy(&o.stderr));
    let (code, _, csv) = server.call("GET", &format!("/api/runs/{running}/arcs/hybrid.csv"), &[], b"");
    assert_eq!(code, 200);
    let last: f64 = String::from_utf8(csv).unwrap().lines().last().unwrap().split(',').next().unwrap().parse().unwrap();
    assert!((last - t).abs() < 1.0, "the arc ends where the run stopped ({last} vs {t})");
    let (code, err) = server.stop();
    assert_eq!(code, Some(0), "{err}");

    // A restart lists both as they ended, and continues the numbering.
    let again = Server::start(out.path(), &[]);
    let (_, list) = again.json("GET", "/api/runs", None);
    let seen: Vec<(&str, &str)> = list["runs"].as_array().unwrap().iter().map(|r| (r["id"].as_str().unwrap(), r["status"].as_str().unwrap())).collect();
    assert_eq!(seen, [(queued.as_str(), "cancelled"), (running.as_str(), "cancelled")]);
    let next = again.submit(json!({"scenario": "circle", "t_end": 1, "controllers": ["hybrid"]}));
    assert_eq!(next, "r000003");
    again.wait(&next, |s| s == "done");
}

#[test]
fn sigterm_cancels_what_runs_writes_it_and_exits_130() {
    let out = tempfile::tempdir().unwrap();
    let mut server = Server::start(out.path(), &["--jobs", "1", "--max-samples", "5000000", "--max-steps", "1000000000"]);
    let id = server.submit(json!({"scenario": "circle", "t_end": 100000, "controllers": ["hybrid"]}));
    let queued = server.submit(json!({"scenario": "circle", "t_end": 1, "controllers": ["hybrid"]}));
    server.wait(&id, |s| s == "running");
    std::thread::sleep(Duration::from_millis(300));
    let mut child = server.child.take().unwrap();
    assert!(Command::new("kill").args(["-TERM", &child.id().to_string()]).status().unwrap().success());
    let status = child.wait().unwrap();
    let mut err = String::new();
    child.stderr.take().unwrap().read_to_string(&mut err).unwrap();
    assert_eq!(status.code(), Some(130), "{err}");
    for (run, cut) in [(&id, true), (&queued, false)] {
        let info: Value = serde_json::from_slice(&std::fs::read(out.path().join(run).join("status.json")).unwrap()).unwrap();
        assert_eq!(info["status"], "cancelled", "{info}");
        assert_eq!(out.path().join(run).join("circle.rrd").is_file(), cut, "{run}");
    }
    let leftovers: Vec<_> = walk(out.path()).into_iter().filter(|p| p.file_name().unwrap().to_string_lossy().contains(".tmp")).collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

fn walk(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut all = Vec::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() { all.extend(walk(&p)) } else { all.push(p) }
    }
    all
}

#[test]
fn beyond_loopback_every_call_needs_the_token_and_the_page_sets_its_cookie() {
    let out = tempfile::tempdir().unwrap();
    let token = "0123456789abcdef-token";
    let server = Server::start(out.path(), &["--bind", "0.0.0.0", "--token", token]);
    assert!(server.said.contains(&format!("/?token={token} in a browser")), "{}", server.said);
    for path in ["/", "/api/server", "/api/runs", "/api/openapi.json"] {
        let (code, headers, _) = server.call("GET", path, &[], b"");
        assert_eq!(code, 401, "{path}");
        assert_eq!(header(&headers, "www-authenticate"), Some("Bearer"));
        let (code, _, _) = server.call("GET", path, &[("Authorization", "Bearer 0123456789abcdef-tokex")], b"");
        assert_eq!(code, 401, "{path}: a wrong token");
        let (code, _, _) = server.call("GET", path, &[("Authorization", &format!("Bearer {token}"))], b"");
        assert_eq!(code, 200, "{path}");
    }
    let (code, headers, _) = server.call("GET", &format!("/?token={token}"), &[], b"");
    assert_eq!(code, 200);
    let cookie = header(&headers, "set-cookie").unwrap().split(';').next().unwrap().to_string();
    assert_eq!(cookie, format!("synseek_token_{}={token}", server.web), "the cookie is named for the port");
    // Rerun's web viewer is public (its files are Rerun's, its stream needs no token), so that the
    // page can embed it from another name for the host, in a process of its own.
    assert_eq!(server.call("GET", "/viewer/", &[], b"").0, 200);
    assert!(header(&headers, "set-cookie").unwrap().contains("HttpOnly"));
    let (code, _, _) = server.call("GET", "/api/runs", &[("Cookie", &cookie)], b"");
    assert_eq!(code, 200, "the page's own requests carry the cookie");
    let (code, err) = server.stop();
    assert_eq!(code, Some(0), "{err}");

    // Beyond loopback without --token, one is generated and printed.
    let out = tempfile::tempdir().unwrap();
    let server = Server::start(out.path(), &["--bind", "0.0.0.0"]);
    let url = server.said.lines().find_map(|l| l.strip_prefix("control page: open ")).unwrap();
    let generated = url.split("?token=").nth(1).unwrap().split(' ').next().unwrap();
    assert_eq!(generated.len(), 48);
    let (code, _, _) = server.call("GET", "/api/runs", &[], b"");
    assert_eq!(code, 401);
    let (code, _, _) = server.call("GET", &format!("/api/runs?token={generated}"), &[], b"");
    assert_eq!(code, 200);
    let (code, _) = server.stop();
    assert_eq!(code, Some(0));
    let o = Command::new(BIN).args(["serve", "--web", "--token", "short"]).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--token"));
}

#[test]
fn the_openapi_description_names_every_route_and_status_the_server_answers() {
    let doc: Value = serde_json::from_str(synseek::app::serve::routes::OPENAPI).unwrap();
    assert!(doc["openapi"].as_str().unwrap().starts_with("3."));
    assert_eq!(doc["info"]["version"], env!("CARGO_PKG_VERSION"), "the description's version is the program's");
    let paths = doc["paths"].as_object().unwrap();
    // The routes of `routes::handle` under /api, with the statuses each can answer.
    let routes: [(&str, &str, &[&str]); 15] = [
        ("/api/server", "get", &["200"]),
        ("/api/scenarios", "get", &["200"]),
        ("/api/runs", "get", &["200"]),
        ("/api/runs", "post", &["202", "400", "413", "415", "429"]),
        ("/api/runs/{id}", "get", &["200", "404"]),
        ("/api/runs/{id}", "delete", &["202", "404", "409"]),
        ("/api/runs/{id}/recording.rrd", "get", &["200", "404", "409"]),
        ("/api/runs/{id}/summary.json", "get", &["200", "404", "409"]),
        ("/api/runs/{id}/arcs/{controller}.csv", "get", &["200", "404", "409"]),
        ("/api/runs/{id}/arcs/{controller}.parquet", "get", &["200", "404", "409"]),
        ("/api/studies", "get", &["200"]),
        ("/api/studies", "post", &["202", "400", "413", "415", "429"]),
        ("/api/studies/{id}", "get", &["200", "404"]),
        ("/api/studies/{id}", "delete", &["202", "404", "409"]),
        ("/api/studies/{id}/files/{name}", "get", &["200", "404", "409"]),
    ];
    for (path, method, statuses) in routes {
        let op = &paths.get(path).unwrap_or_else(|| panic!("{path} is not described"))[method];
        assert!(op.is_object(), "{method} {path} is not described");
        for s in statuses.iter().chain(&["401", "405"]) {
            assert!(op["responses"][s].is_object(), "{method} {path} answers {s}, which is not described");
        }
    }
    assert!(paths.contains_key("/api/openapi.json"));
    assert_eq!(paths.len(), 12, "every described path is a route: {:?}", paths.keys().collect::<Vec<_>>());
}

/// A system typed in expressions, sent whole as a JSON object (`config`): it runs, with the
/// scenario file's verdicts; a bad expression is a 400 naming its key and position, and nothing
/// runs for it.
#[test]
fn a_typed_system_sent_as_an_object_runs_and_a_bad_expression_is_refused() {
    let out = tempfile::tempdir().unwrap();
    let server = Server::start(out.path(), &[]);
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/assets/scenarios/s3-rotor.toml")).unwrap();
    let table: toml::Table = toml::from_str(&text).unwrap();
    let object: Value = serde_json::to_value(&table).unwrap();
    let id = server.submit(json!({"config": object, "controllers": ["hybrid", "nonhybrid"]}));
    let done = server.wait(&id, |s| s == "done" || s == "failed");
    assert_eq!(done["status"], "done", "{done}");
    assert_eq!(done["scenario"], "s3-rotor");
    let (code, summary) = server.json("GET", &format!("/api/runs/{id}/summary.json"), None);
    assert_eq!(code, 200);
    let success: Vec<bool> = summary["runs"].as_array().unwrap().iter().map(|r| r["success"].as_bool().unwrap()).collect();
    assert_eq!(success, [true, false], "hybrid reaches p*, the non-hybrid law stays trapped: {summary}");

    let mut bad = object.clone();
    bad["system"]["W"] = json!("1 - p1 +");
    let (code, v) = server.json("POST", "/api/runs", Some(json!({"config": bad})));
    assert_eq!(code, 400, "{v}");
    let message = v["error"].as_str().unwrap();
    assert!(message.contains("system.W") && message.contains("at character 9 of `1 - p1 +`"), "{message}");
    let (code, v) = server.json("POST", "/api/runs", Some(json!({"config": {"name": "x", "example": "custom", "system": {"W": null}}})));
    assert_eq!(code, 400, "{v}");
    assert!(v["error"].as_str().unwrap().contains("config.system"), "{v}");
    let (_, list) = server.json("GET", "/api/runs", None);
    assert_eq!(list["runs"].as_array().unwrap().len(), 1, "only the good run ran");
    drop(server);
}
