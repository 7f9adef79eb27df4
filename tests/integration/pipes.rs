//! Pipes and machine-readable output: `run --stdout | inspect -` (the recording on standard
//! output, the tables on standard error), `inspect --json` and `list --json`.

use std::io::Write as _;
use std::process::{Command, Stdio};

const BIN: &str = env!("CARGO_BIN_EXE_synseek");

#[test]
fn run_stdout_pipes_a_recording_that_inspect_reads_from_stdin() {
    let dir = tempfile::tempdir().unwrap();
    let run = Command::new(BIN).args(["run", "circle", "sphere", "--t-end", "4", "--stdout", "--out", "o"]).current_dir(dir.path()).output().unwrap();
    assert_eq!(run.status.code(), Some(0), "{}", String::from_utf8_lossy(&run.stderr));
    let tables = String::from_utf8_lossy(&run.stderr);
    assert!(tables.contains("hybrid") && tables.contains("nonhybrid"), "the tables go to standard error: {tables}");
    assert!(!dir.path().join("o/circle.rrd").exists(), "no recording file with --stdout");
    assert!(dir.path().join("o/circle.summary.json").exists(), "the summaries are still written");

    let mut inspect = Command::new(BIN).args(["inspect", "-", "--json"]).stdin(Stdio::piped()).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
    inspect.stdin.take().unwrap().write_all(&run.stdout).unwrap();
    let o = inspect.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let rec = &json[0]["recording"];
    assert_eq!(json[0]["file"], "-");
    assert_eq!(rec["recording_id"], synseek::io::record::RecordOptions::of(&crate::prepared("circle", &["t_end=4"])).recording_id("circle").as_str(), "the first scenario's recording");
    assert_eq!(rec["recordings"], 2, "one stream holds both scenarios");
    let entities: Vec<&str> = rec["entities"].as_array().unwrap().iter().map(|e| e["path"].as_str().unwrap()).collect();
    for e in ["/hybrid/V", "/hybrid/state", "/world/S1"] {
        assert!(entities.contains(&e), "{e}: {entities:?}");
    }
    assert!(rec["blueprint"]["entity_count"].as_u64().unwrap() > 0, "the layout comes along");

    // The same stream as a file decodes the same way in text form.
    std::fs::write(dir.path().join("piped.rrd"), &run.stdout).unwrap();
    let text = Command::new(BIN).args(["inspect", "piped.rrd"]).current_dir(dir.path()).output().unwrap();
    assert_eq!(text.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&text.stdout).contains("recording circle-seed-1"));
}

#[test]
fn list_json_names_every_scenario_as_list_does() {
    let list = Command::new(BIN).args(["list", "--json"]).output().unwrap();
    assert_eq!(list.status.code(), Some(0));
    let json: serde_json::Value = serde_json::from_slice(&list.stdout).unwrap();
    let names: Vec<&str> = json.as_array().unwrap().iter().map(|s| s["name"].as_str().unwrap()).collect();
    assert!(names.contains(&"circle") && names.contains(&"so3"), "{names:?}");
    assert_eq!(json[0]["controllers"][0], "hybrid");
    let plain = Command::new(BIN).arg("list").output().unwrap();
    assert_eq!(String::from_utf8_lossy(&plain.stdout).lines().count(), names.len());
}

/// Progress bars are drawn on a terminal only: a study whose standard error is a pipe prints
/// nothing there.
#[test]
fn progress_bars_stay_off_a_pipe() {
    let dir = tempfile::tempdir().unwrap();
    for args in [
        &["sweep", "eps", "circle", "--factors", "1,0.5", "--t-end", "6", "--no-record", "--out", "o"][..],
        &["sweep", "monte-carlo", "circle", "--runs", "3", "--t-end", "4", "--no-record", "--out", "o"][..],
    ] {
        let o = Command::new(BIN).args(args).env_remove("RUST_LOG").current_dir(dir.path()).output().unwrap();
        assert_eq!(o.status.code(), Some(0), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
        assert!(o.stderr.is_empty(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
        assert!(!o.stdout.is_empty());
    }
}

/// The Rerun SDK's own messages reach standard error through its logger, as much as `RUST_LOG`
/// asks for; without it, only warnings and errors (none for a normal run).
#[test]
fn the_sdks_messages_follow_rust_log() {
    let dir = tempfile::tempdir().unwrap();
    let run = |log: Option<&str>| {
        let mut c = Command::new(BIN);
        c.args(["run", "circle", "--t-end", "2", "--out", "o"]).env_remove("RUST_LOG").current_dir(dir.path());
        if let Some(level) = log {
            c.env("RUST_LOG", level);
        }
        let o = c.output().unwrap();
        assert_eq!(o.status.code(), Some(0));
        String::from_utf8_lossy(&o.stderr).to_string()
    };
    assert_eq!(run(None), "", "a normal run prints nothing on standard error");
    let debug = run(Some("debug"));
    assert!(debug.contains("re_sdk::recording_stream"), "the SDK's debug messages: {debug}");
}
