//! What the binary does when things go wrong: each exit code (0, 1, 2, 3, 130), a run that
//! diverges, a jump map that chatters, schedules at the limits of (15a) and (15b), a signal during
//! `run all` or a sweep (once, and twice), an output folder that cannot be written, a full disk,
//! and messages that are never a Rust panic. After each, the output folder holds only complete
//! files: recordings that decode and summaries that parse, no temporary file.

use std::path::Path;
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

use synseek::math::controller::Law;
use synseek::math::hybrid::Termination;

use crate::prepared;

const BIN: &str = env!("CARGO_BIN_EXE_synseek");

fn synseek(args: &[&str], cwd: &Path) -> Output {
    Command::new(BIN).args(args).current_dir(cwd).env("RUST_BACKTRACE", "1").output().expect("runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).to_string()
}

/// Never a panic or a backtrace, whatever happened.
fn assert_no_panic(o: &Output) {
    let all = format!("{}{}", String::from_utf8_lossy(&o.stdout), stderr(o));
    for needle in ["panicked", "stack backtrace", "RUST_BACKTRACE", "internal error"] {
        assert!(!all.contains(needle), "{needle:?} in the output:\n{all}");
    }
}

/// The file names in `dir` (none if it does not exist), sorted.
fn names(dir: &Path) -> Vec<String> {
    let Ok(entries) = std::fs::read_dir(dir) else { return Vec::new() };
    let mut v: Vec<String> = entries.map(|e| e.unwrap().file_name().to_string_lossy().to_string()).collect();
    v.sort();
    v
}

/// No temporary file, every recording decodes and every JSON file parses; returns the names.
fn assert_complete(dir: &Path) -> Vec<String> {
    let files = names(dir);
    for f in &files {
        assert!(!f.starts_with('.') && !f.contains(".tmp-"), "a temporary file is left: {f} in {files:?}");
        let path = dir.join(f);
        if f.ends_with(".rrd") {
            synseek::io::record::inspect(&path).unwrap_or_else(|e| panic!("{f} does not decode: {e:#}"));
        } else if f.ends_with(".json") {
            let text = std::fs::read_to_string(&path).unwrap();
            serde_json::from_str::<serde_json::Value>(&text).unwrap_or_else(|e| panic!("{f} is not complete JSON: {e}"));
        }
    }
    files
}

fn spawn(args: &[&str], cwd: &Path) -> Child {
    Command::new(BIN).args(args).current_dir(cwd).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().expect("starts")
}

fn signal(child: &Child, name: &str) {
    let ok = Command::new("kill").args([&format!("-{name}"), &child.id().to_string()]).status().unwrap().success();
    assert!(ok, "kill -{name}");
}

/// Waits for the child, killing it (and failing) if it does not end within `limit`.
fn finish(mut child: Child, limit: Duration) -> Output {
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > limit {
            let _ = child.kill();
            panic!("the child did not stop within {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

/// The text logged at `entity` (the Display of its chunks holds their values).
fn logged_text(path: &Path, entity: &str) -> String {
    let mut file = std::fs::File::open(path).unwrap();
    let stores = rerun::ChunkStore::from_rrd_reader(&rerun::ChunkStoreConfig::DEFAULT, &mut file).unwrap();
    let (_, store) = stores.iter().find(|(id, _)| id.is_recording()).unwrap();
    store.iter_physical_chunks().filter(|c| c.entity_path().to_string() == entity).map(|c| c.to_string()).collect()
}

fn summary(dir: &Path, name: &str) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join(format!("{name}.summary.json"))).unwrap()).unwrap()
}

#[test]
fn every_exit_code() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("file"), b"a regular file").unwrap();
    // A port that cannot be listened on: one this test holds.
    let held = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let taken = held.local_addr().unwrap().port().to_string();
    let cases: &[(&[&str], i32)] = &[
        (&["run", "circle", "--t-end", "1", "--out", "ok"], 0),
        (&["--help"], 0),
        (&["run", "circle", "--set", "epsilon=-1", "--out", "bad"], 2),
        (&["run", "circle", "--no-such-flag"], 2),
        (&["run", "circle", "--t-end", "abc"], 2),
        (&["run", "circle", "--t-end", "nan", "--out", "bad"], 2),
        (&["serve", "circle", "--port", "0"], 2),
        (&["sweep", "merge", "missing.json"], 2),
        (&["run", "circle", "--t-end", "1", "--set", "gamma=1e9", "--out", "abnormal"], 3),
        (&["run", "circle", "--t-end", "1", "--out", "file/sub"], 1),
        (&["inspect", "file"], 1),
        (&["serve", "circle", "--t-end", "1", "--port", taken.as_str()], 1),
    ];
    for (args, code) in cases {
        let o = synseek(args, dir.path());
        assert_eq!(o.status.code(), Some(*code), "{args:?}: {}", stderr(&o));
        assert_no_panic(&o);
    }
    let o = synseek(&["run", "circle", "--t-end", "nan", "--out", "bad"], dir.path());
    assert!(stderr(&o).contains("t_end: must be a finite number, got NaN"), "{}", stderr(&o));
    assert!(!dir.path().join("bad").exists(), "bad input writes nothing");
}

/// `--set gamma=1e9`: the averaged flow's gain makes the state blow up at once; the run stops
/// with the cause, the others go on, and the summary, the table and the recording all say so.
#[test]
fn a_divergent_run_stops_with_its_cause_in_the_summary_and_the_recording() {
    let out = prepared("circle", &["gamma=1e9"]).run(Law::Averaged);
    assert!(matches!(out.trace.termination, Termination::NonFinite { .. }), "{:?}", out.trace.termination);

    let dir = tempfile::tempdir().unwrap();
    let o = synseek(&["run", "circle", "--set", "gamma=1e9", "--out", "o"], dir.path());
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    assert!(stderr(&o).contains("ended abnormally"), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("non-finite or divergent state at t ="));
    let out_dir = dir.path().join("o");
    assert_eq!(assert_complete(&out_dir), ["circle.rrd", "circle.summary.json"]);
    let v = summary(&out_dir, "circle");
    let averaged = v["runs"].as_array().unwrap().iter().find(|r| r["controller"] == "averaged").unwrap();
    assert_eq!(averaged["termination"], "non-finite state");
    assert_eq!(averaged["termination_detail"]["cause"], "non_finite");
    assert!(averaged["termination_detail"]["t"].as_f64().unwrap() < 0.1);
    assert_eq!(averaged["success"], false);
    let text = logged_text(&out_dir.join("circle.rrd"), "/averaged/termination");
    assert!(text.contains("non-finite or divergent state"), "{text}");
    assert!(logged_text(&out_dir.join("circle.rrd"), "/hybrid/termination").contains("time reached"));
}

/// A Zeno guard of 2 jumps within 10^6 s: the third jump of θ counts as chatter, so every run
/// stops there, with the guard named.
#[test]
fn the_zeno_guard_stops_a_chattering_run_with_its_cause_recorded() {
    let dir = tempfile::tempdir().unwrap();
    let o = synseek(&["run", "circle", "--set", "solver.zeno_jumps=2", "--set", "solver.zeno_window=1e6", "--out", "o"], dir.path());
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    let out_dir = dir.path().join("o");
    assert_complete(&out_dir);
    for run in summary(&out_dir, "circle")["runs"].as_array().unwrap() {
        assert_eq!(run["termination"], "Zeno guard", "{run}");
        assert_eq!(run["termination_detail"]["jumps"], 2);
    }
    let text = logged_text(&out_dir.join("circle.rrd"), "/hybrid/termination");
    assert!(text.contains("Zeno guard") && text.contains("more than 2 jumps"), "{text}");
}

/// Switches exactly 1/χ1 apart, and a zero entry for exactly χ2 (t2 - t1) + T_0, are allowed and
/// run to the horizon; a hair more of either is refused, naming the bound and its window.
#[test]
fn schedules_at_the_limits_of_15a_and_15b() {
    let dir = tempfile::tempdir().unwrap();
    let run = |schedule: &str, t_0: &str| {
        synseek(
            &["run", "circle", "--t-end", "5", "--no-record", "--set", &format!("schedule={schedule}"), "--set", "chi_1=1", "--set", "chi_2=0.5", "--set", &format!("t_0={t_0}"), "--out", "o"],
            dir.path(),
        )
    };
    // (15a): switches at 1, 2, 3, 4 with chi_1 = 1.
    let o = run("[[0, 1], [1, -1], [2, 1], [3, -1], [4, 1]]", "1");
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(summary(&dir.path().join("o"), "circle")["runs"][0]["theta_switches"], 4);
    let o = run("[[0, 1], [1, -1], [1.999999, 1], [3, -1], [4, 1]]", "1");
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("(15a)") && stderr(&o).contains("[1, 1.999999]"), "{}", stderr(&o));
    // (15b): theta = 0 on [1, 2.5], 1.5 s, with chi_2 = 0.5: T_0 = 0.75 allows exactly 1.5 s.
    let o = run("[[0, 1], [1, 0], [2.5, 1]]", "0.75");
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let o = run("[[0, 1], [1, 0], [2.5, 1]]", "0.7499");
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("(15b)") && stderr(&o).contains("[1, 2.5]"), "{}", stderr(&o));
    assert_no_panic(&o);
}

/// SIGINT during `run all` with a horizon that would take hours: the runs stop, every scenario's
/// recording and summary are written whole (the runs marked interrupted), and the exit code is
/// 130. A low display rate keeps the files small.
#[test]
fn interrupting_run_all_writes_complete_files_and_exits_130() {
    let dir = tempfile::tempdir().unwrap();
    let child = spawn(&["run", "all", "--t-end", "100000", "--set", "solver.samples_per_second=5", "--out", "o"], dir.path());
    std::thread::sleep(Duration::from_millis(1500));
    signal(&child, "INT");
    let o = finish(child, Duration::from_secs(60));
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
    assert_no_panic(&o);
    assert!(stderr(&o).contains("interrupted"), "{}", stderr(&o));
    let out_dir = dir.path().join("o");
    let files = assert_complete(&out_dir);
    for name in synseek::simulation::scenario::builtin_names() {
        let v = summary(&out_dir, name);
        let runs = v["runs"].as_array().unwrap();
        assert_eq!(runs.len(), prepared(name, &[]).config.controllers.len(), "{name}");
        assert!(runs.iter().any(|r| r["termination"] == "interrupted"), "{name}: {v}");
        assert!(files.contains(&format!("{name}.rrd")), "{files:?}");
        let text = logged_text(&out_dir.join(format!("{name}.rrd")), &format!("/{}/termination", runs[0]["controller"].as_str().unwrap()));
        assert!(text.contains("interrupted") || text.contains("time reached"), "{name}: {text}");
    }
}

/// SIGTERM during a Monte Carlo study: its statistics would be wrong, so nothing is written.
#[test]
fn terminating_a_sweep_writes_nothing_and_exits_130() {
    let dir = tempfile::tempdir().unwrap();
    let child = spawn(&["sweep", "monte-carlo", "circle", "--runs", "2000", "--t-end", "200", "--out", "o"], dir.path());
    std::thread::sleep(Duration::from_millis(1500));
    signal(&child, "TERM");
    let o = finish(child, Duration::from_secs(60));
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
    assert!(stderr(&o).contains("nothing was written"), "{}", stderr(&o));
    assert_eq!(names(&dir.path().join("o")), Vec::<String>::new());
}

/// A second SIGINT does not wait for the files: it removes the temporary ones and exits at once.
#[test]
fn a_second_interrupt_stops_at_once_and_leaves_no_temporary_file() {
    let dir = tempfile::tempdir().unwrap();
    let child = spawn(&["run", "circle", "sphere", "--t-end", "100000", "--out", "o"], dir.path());
    std::thread::sleep(Duration::from_millis(1500));
    signal(&child, "INT");
    std::thread::sleep(Duration::from_millis(150));
    signal(&child, "INT");
    let o = finish(child, Duration::from_secs(60));
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
    assert_no_panic(&o);
    assert_complete(&dir.path().join("o"));
}

/// An output folder under a regular file cannot be created (whoever runs the tests, even root).
#[test]
fn an_output_folder_that_cannot_be_created_is_an_error_and_nothing_is_written() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("plain"), b"x").unwrap();
    for args in [&["run", "circle", "--t-end", "1", "--out", "plain/o"][..], &["sweep", "eps", "circle", "--t-end", "1", "--factors", "1,0.5", "--out", "plain/o"]] {
        let o = synseek(args, dir.path());
        assert_eq!(o.status.code(), Some(1), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains("cannot create the output folder plain/o"), "{}", stderr(&o));
        assert_no_panic(&o);
        assert_eq!(names(dir.path()), ["plain"]);
    }
    // A missing folder, on the other hand, is created.
    let o = synseek(&["run", "circle", "--t-end", "1", "--out", "a/b/c"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(assert_complete(&dir.path().join("a/b/c")), ["circle.rrd", "circle.summary.json"]);
}

/// A disk that fills up while the recording is written, simulated by a file size limit (with
/// SIGXFSZ ignored, as a full disk gives an error rather than a signal): a clear error, and
/// neither the recording nor its temporary file is left.
#[test]
fn a_file_size_limit_is_an_error_and_leaves_no_partial_file() {
    let dir = tempfile::tempdir().unwrap();
    let script = format!("ulimit -f 64; trap '' XFSZ; exec '{BIN}' run circle --out o");
    let o = Command::new("sh").args(["-c", &script]).current_dir(dir.path()).output().unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("cannot write the recording o/circle.rrd"), "{}", stderr(&o));
    assert_no_panic(&o);
    assert_eq!(names(&dir.path().join("o")), Vec::<String>::new());
    // One line: the SDK's encoder retries its footer when it is dropped after the failure, and
    // its warnings about that same failure are not printed.
    assert_eq!(stderr(&o).lines().count(), 1, "one line: {}", stderr(&o));
    assert!(!stderr(&o).contains("WARN"), "{}", stderr(&o));
}

/// A real full disk: a 256 KiB tmpfs (needs root; skipped, saying so, where it cannot be mounted).
#[test]
fn a_full_disk_is_an_error_and_leaves_no_partial_file() {
    let dir = tempfile::tempdir().unwrap();
    let mnt = dir.path().join("small");
    std::fs::create_dir(&mnt).unwrap();
    let mounted = Command::new("mount").args(["-t", "tmpfs", "-o", "size=256k", "tmpfs"]).arg(&mnt).stderr(Stdio::null()).status().is_ok_and(|s| s.success());
    if !mounted {
        eprintln!("skipped: cannot mount a tmpfs here");
        return;
    }
    struct Unmount<'a>(&'a Path);
    impl Drop for Unmount<'_> {
        fn drop(&mut self) {
            let _ = Command::new("umount").arg(self.0).status();
        }
    }
    let _unmount = Unmount(&mnt);
    let o = synseek(&["run", "circle", "--out", "small/o"], dir.path());
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("cannot write"), "{}", stderr(&o));
    assert_no_panic(&o);
    assert_eq!(names(&mnt.join("o")), Vec::<String>::new());
    // Summaries only (small) fit; then a disk filled to the brim refuses them too, and keeps the
    // complete one written before.
    let o = synseek(&["run", "circle", "--no-record", "--out", "small/o"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let before = std::fs::read(mnt.join("o/circle.summary.json")).unwrap();
    let _ = std::fs::write(mnt.join("fill"), vec![0u8; 512 * 1024]);
    let o = synseek(&["run", "circle", "--no-record", "--t-end", "2", "--out", "small/o"], dir.path());
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("No space left on device"), "{}", stderr(&o));
    assert_eq!(names(&mnt.join("o")), ["circle.summary.json"]);
    assert_eq!(std::fs::read(mnt.join("o/circle.summary.json")).unwrap(), before);
}

/// Closed standard output (`synseek list | true`): an error or success, never a panic.
#[test]
fn a_closed_standard_output_is_not_a_panic() {
    let mut child = Command::new(BIN).arg("list").stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
    drop(child.stdout.take());
    let o = child.wait_with_output().unwrap();
    assert!(matches!(o.status.code(), Some(0 | 141)), "a closed pipe ends quietly with 141 (or 0 if it was written first): {}", stderr(&o));
    assert_no_panic(&o);
}
