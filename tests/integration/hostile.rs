//! The defects a hostile but fair user found, one test each: what was lost or mixed without a word
//! (two outputs with one name, shards of different studies merged, runs dropped by `export`,
//! truncated recordings called fine by `inspect`).

use std::path::Path;
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_synseek");

fn synseek(args: &[&str], cwd: &Path) -> Output {
    Command::new(BIN).args(args).current_dir(cwd).output().expect("runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).to_string()
}

/// Two scenarios of one command with one name would write one set of files: refused with exit 2
/// before anything is written, naming both.
#[test]
fn two_outputs_with_one_name_are_refused_before_anything_is_written() {
    let dir = tempfile::tempdir().unwrap();
    for args in [&["run", "circle", "circle", "--t-end", "1", "--out", "d"][..], &["run", "circle", "sphere", "--set", "name=\"foo\"", "--t-end", "1", "--out", "d"]] {
        let o = synseek(args, dir.path());
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        let e = stderr(&o);
        assert!(e.contains("scenario 1") && e.contains("scenario 2") && e.contains("both named"), "{e}");
        assert!(!dir.path().join("d").exists(), "{args:?}: nothing is written");
    }
}

/// Every write of a file has its own temporary name, even two writes of one path in one process.
#[test]
fn every_write_has_its_own_temporary_name() {
    let p = Path::new("/tmp/x/circle.rrd");
    let (a, b) = (synseek::io::files::temporary_name(p), synseek::io::files::temporary_name(p));
    assert_ne!(a, b);
    let name = a.file_name().unwrap().to_string_lossy().to_string();
    assert!(name.starts_with(".circle.rrd.synseek-tmp."), "{name}");
    assert_eq!(synseek::io::files::temporary_owner(&name), Some((synseek::io::files::host_tag(), std::process::id())), "{name} says whose it is");
}

/// Shards of studies that differ in anything (the horizon, ε, the number of runs) are refused by
/// `sweep merge`, naming the first field that differs; a whole result given with one of its own
/// shards is named as overlapping; the shards of one study merge into the single-machine result.
#[test]
fn sweep_merge_refuses_shards_of_different_studies_and_overlaps() {
    let dir = tempfile::tempdir().unwrap();
    let mc = |extra: &[&str], out: &str| {
        let mut args = vec!["sweep", "monte-carlo", "circle", "--runs", "4", "--t-end", "2", "--no-record", "--out", out];
        args.extend_from_slice(extra);
        let o = synseek(&args, dir.path());
        assert_eq!(o.status.code(), Some(0), "{args:?}: {}", stderr(&o));
    };
    mc(&["--shard", "1/2"], "a");
    mc(&["--shard", "2/2"], "a");
    mc(&["--shard", "2/2", "--set", "epsilon=0.2"], "b");
    mc(&[], "whole");
    let merge = |files: &[&str]| {
        let mut args = vec!["sweep", "merge", "--out", "merged"];
        args.extend_from_slice(files);
        synseek(&args, dir.path())
    };
    let o = merge(&["a/circle.monte-carlo.shard-1-of-2.json", "b/circle.monte-carlo.shard-2-of-2.json"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("scenario.epsilon") && stderr(&o).contains("different studies"), "{}", stderr(&o));
    let o = merge(&["whole/circle.monte-carlo.json", "a/circle.monte-carlo.shard-2-of-2.json"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("overlapping"), "{}", stderr(&o));
    assert!(!dir.path().join("merged").exists(), "a refused merge writes nothing");
    let o = merge(&["a/circle.monte-carlo.shard-1-of-2.json", "a/circle.monte-carlo.shard-2-of-2.json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let read = |p: &str| serde_json::from_str::<serde_json::Value>(&std::fs::read_to_string(dir.path().join(p)).unwrap()).unwrap();
    assert_eq!(read("merged/circle.monte-carlo.json"), read("whole/circle.monte-carlo.json"));
}

/// `export` of a stream of several recordings writes every run of every recording; of a file cut
/// short it writes nothing and exits 1, unless `--salvage` asks for what it holds.
#[test]
fn export_writes_every_recording_of_a_stream_and_refuses_a_cut_file() {
    let dir = tempfile::tempdir().unwrap();
    let o = Command::new(BIN).args(["run", "circle", "sphere", "--t-end", "1", "--stdout", "--out", "p"]).current_dir(dir.path()).output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    std::fs::write(dir.path().join("both.rrd"), &o.stdout).unwrap();
    let o = synseek(&["export", "both.rrd", "--out", "arcs"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    for scenario in ["circle", "sphere"] {
        for controller in ["hybrid", "nonhybrid", "averaged"] {
            assert!(dir.path().join(format!("arcs/{scenario}.{controller}.arc.csv")).exists(), "{scenario} {controller}");
        }
    }
    let bytes = std::fs::read(dir.path().join("both.rrd")).unwrap();
    std::fs::write(dir.path().join("cut.rrd"), &bytes[..bytes.len() * 2 / 3]).unwrap();
    let o = synseek(&["export", "cut.rrd", "--out", "cut"], dir.path());
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("not complete") && stderr(&o).contains("--salvage"), "{}", stderr(&o));
    assert!(!dir.path().join("cut").exists(), "nothing is exported");
    let o = synseek(&["export", "cut.rrd", "--out", "cut", "--salvage"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(dir.path().join("cut/circle.hybrid.arc.csv").exists());
}

/// `inspect` exits 1 for a recording cut anywhere short of its end (the footer is missing), and 0
/// for the whole file.
#[test]
fn inspect_refuses_a_recording_cut_short_anywhere() {
    let dir = tempfile::tempdir().unwrap();
    let o = synseek(&["run", "circle", "--t-end", "2", "--out", "."], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let bytes = std::fs::read(dir.path().join("circle.rrd")).unwrap();
    assert_eq!(synseek(&["inspect", "circle.rrd"], dir.path()).status.code(), Some(0));
    for keep in [1000, bytes.len() / 10, bytes.len() / 2, bytes.len() - 100, bytes.len() - 1] {
        std::fs::write(dir.path().join("cut.rrd"), &bytes[..keep]).unwrap();
        let o = synseek(&["inspect", "cut.rrd"], dir.path());
        assert_eq!(o.status.code(), Some(1), "cut at {keep} of {}: {}", bytes.len(), String::from_utf8_lossy(&o.stdout));
    }
}

/// Bad input that once ran (for minutes, or to a wrong result) is refused at once with exit 2,
/// naming the flag or field and the allowed range.
#[test]
fn out_of_range_input_is_refused_at_once_naming_the_range() {
    let dir = tempfile::tempdir().unwrap();
    let cases: &[(&[&str], &[&str])] = &[
        (&["sweep", "monte-carlo", "circle", "--runs", "4", "--threads", "100000000", "--no-record", "--out", "o"], &["--threads", "1..="]),
        (&["sweep", "monte-carlo", "circle", "--runs", "18446744073709551615", "--no-record", "--out", "o"], &["--runs", "1..=10000000"]),
        (&["sweep", "noise", "circle", "--runs", "18446744073709551615", "--no-record", "--out", "o"], &["--runs", "1..=1000000"]),
        (&["run", "circle", "--stdout", "--no-record", "--out", "o"], &["--stdout", "--no-record"]),
        (&["bench", "--repeats", "0"], &["--repeats", "at least 1"]),
        (&["run", "circle", "--set", "schedule=[[0, 1], [30, -1]]", "--out", "o"], &["schedule[1]", "t_end"]),
        (&["run", "circle", "--seed", "18446744073709551615", "--out", "o"], &["--seed", "9223372036854775807"]),
        (&["run", "circle", "--export", "xlsx", "--out", "o"], &["--export", "csv or parquet"]),
        (&["run", "circle", "--set", "name=\"círculo\"", "--out", "o"], &["name", "ASCII"]),
        (&["run", "circle", "--set", "p0=[0, 0]", "--out", "o"], &["system.p0", "origin"]),
    ];
    for (args, needles) in cases {
        let start = std::time::Instant::now();
        let o = synseek(args, dir.path());
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
        assert!(start.elapsed().as_secs() < 30, "{args:?} is refused before any work");
        for n in *needles {
            assert!(e.contains(n), "{args:?}: {n:?} in {e}");
        }
        assert!(!e.contains("--format"), "{args:?} names the flag given: {e}");
        assert!(!dir.path().join("o").exists(), "{args:?}: nothing is written");
    }
    let o = Command::new(BIN)
        .args(["sweep", "monte-carlo", "circle", "--runs", "4", "--no-record", "--out", "o"])
        .env("SLURM_ARRAY_TASK_ID", "1")
        .env("SLURM_ARRAY_TASK_COUNT", "2")
        .env("SLURM_ARRAY_TASK_MIN", "1")
        .env("SLURM_ARRAY_TASK_STEP", "0")
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("SLURM_ARRAY_TASK_STEP"), "{}", stderr(&o));
}

/// A name too long for the outputs' file names, or a README without its block, is refused before
/// any work (exit 2, nothing written); a file missing a field names the file and the field, and
/// calls `--t-end` no `--set`.
#[test]
fn paths_and_files_are_checked_before_the_work() {
    let dir = tempfile::tempdir().unwrap();
    let long = format!("name=\"{}\"", "n".repeat(200));
    let o = synseek(&["run", "circle", "--set", &long, "--out", "o"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("name") && stderr(&o).contains("at most 128"), "{}", stderr(&o));
    let start = std::time::Instant::now();
    let o = synseek(&["report", "--seeds", "1..1", "--readme", "/nonexistent/README.md", "--out", "o"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--readme") && start.elapsed().as_secs() < 20, "{}", stderr(&o));
    std::fs::write(dir.path().join("plain.md"), "# no block\n").unwrap();
    let o = synseek(&["bench", "--repeats", "1", "--readme", "plain.md"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("no generated block"), "{}", stderr(&o));
    assert!(!dir.path().join("o").exists());
    std::fs::write(dir.path().join("empty.toml"), "").unwrap();
    let o = synseek(&["run", "--config", "empty.toml", "--t-end", "1", "--out", "o"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains("empty.toml") && e.contains(": name: missing field `name`") && !e.contains("--set"), "{e}");
}

/// A temporary file left by a process that was killed (SIGKILL cannot be handled) is removed by
/// the next command writing into that folder; one of a live process is left alone.
#[test]
fn stale_temporary_files_of_dead_processes_are_removed() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    std::fs::create_dir(&out).unwrap();
    let dead = (4_000_000u32..).find(|pid| !Path::new(&format!("/proc/{pid}")).exists()).unwrap();
    let host = synseek::io::files::host_tag();
    let stale = out.join(format!(".circle.rrd.synseek-tmp.{host}.{dead}.0"));
    let live = out.join(format!(".circle.rrd.synseek-tmp.{host}.{}.0", std::process::id()));
    std::fs::write(&stale, b"partial").unwrap();
    std::fs::write(&live, b"being written").unwrap();
    let o = synseek(&["run", "circle", "--t-end", "1", "--no-record", "--out", "o"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(!stale.exists(), "the dead process's temporary file is removed");
    assert!(live.exists(), "a live process's is not");
}

/// A run that jumps at t = 0 (every escape scenario's hybrid law) has one pre-jump and one
/// post-jump row there, as every other jump: (0, 0) then (0, 1).
#[test]
fn a_jump_at_t_0_has_one_pre_jump_and_one_post_jump_row() {
    let dir = tempfile::tempdir().unwrap();
    let o = synseek(&["run", "circle-escape", "--t-end", "1", "--controllers", "hybrid", "--export", "csv", "--no-record", "--out", "o"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let csv = std::fs::read_to_string(dir.path().join("o/circle-escape.hybrid.arc.csv")).unwrap();
    let at_zero: Vec<&str> = csv.lines().skip(1).filter(|l| l.starts_with("0.000000000,") || l.starts_with("0,")).map(|l| l.split(',').nth(1).unwrap()).collect();
    assert_eq!(at_zero, ["0", "1"], "rows at t = 0: {at_zero:?}");
}

mod pairs {
    //! Random pairs of scenarios and names run into one folder: the folder then holds only whole
    //! files (every recording complete, every JSON parsed, no temporary file), or the command was
    //! refused with exit 2 and wrote nothing.
    use proptest::prelude::*;

    use super::{BIN, stderr};

    const SCENARIOS: &[&str] = &["circle", "sphere", "so3", "holonomic", "circle-escape"];
    const NAMES: &[Option<&str>] = &[None, Some("a"), Some("b")];

    proptest! {
        #![proptest_config(ProptestConfig { cases: 8, ..ProptestConfig::default() })]
        #[test]
        fn a_pair_writes_whole_files_or_is_refused_and_writes_nothing(
            first in prop::sample::select(SCENARIOS), second in prop::sample::select(SCENARIOS),
            name in prop::sample::select(NAMES), export in any::<bool>(),
        ) {
            let dir = tempfile::tempdir().unwrap();
            let mut args = vec!["run", first, second, "--t-end", "0.5", "--out", "o"];
            let set = name.map(|n| format!("name=\"{n}\""));
            if let Some(set) = &set {
                args.extend(["--set", set.as_str()]);
            }
            if export {
                args.extend(["--export", "csv"]);
            }
            let o = std::process::Command::new(BIN).args(&args).current_dir(dir.path()).output().unwrap();
            let out = dir.path().join("o");
            let same_name = first == second || name.is_some();
            if same_name {
                prop_assert_eq!(o.status.code(), Some(2), "{:?}: {}", args, stderr(&o));
                prop_assert!(!out.exists(), "{:?}: a refused command writes nothing", args);
            } else {
                prop_assert_eq!(o.status.code(), Some(0), "{:?}: {}", args, stderr(&o));
                for entry in std::fs::read_dir(&out).unwrap() {
                    let path = entry.unwrap().path();
                    let f = path.file_name().unwrap().to_string_lossy().to_string();
                    prop_assert!(!f.starts_with('.'), "{:?}: a temporary file is left: {}", args, f);
                    if f.ends_with(".rrd") {
                        prop_assert!(synseek::io::record::inspect(&path).is_ok(), "{:?}: {} is not whole", args, f);
                    } else if f.ends_with(".json") {
                        prop_assert!(serde_json::from_str::<serde_json::Value>(&std::fs::read_to_string(&path).unwrap()).is_ok(), "{:?}: {}", args, f);
                    }
                }
                let recordings = std::fs::read_dir(&out).unwrap().filter(|e| e.as_ref().unwrap().path().extension().is_some_and(|x| x == "rrd")).count();
                prop_assert_eq!(recordings, 2);
            }
        }
    }
}

/// Failures are one line: no colour codes when standard error is not a terminal, no cause said
/// twice; a reader that closes standard output early (`| head -c 1000`) ends the command quietly
/// with the status SIGPIPE gives (141).
#[test]
fn failures_are_one_plain_line_and_a_closed_pipe_ends_quietly() {
    use std::io::Read as _;
    let dir = tempfile::tempdir().unwrap();
    let full = std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
    let o = Command::new(BIN).args(["run", "circle", "--t-end", "2", "--stdout", "--out", "p"]).current_dir(dir.path()).stdout(full).output().unwrap();
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(!e.contains('\u{1b}'), "no colour codes in a file: {e:?}");
    assert_eq!(e.lines().count(), 1, "one line: {e}");
    let last = e.lines().last().unwrap_or_default();
    assert!(last.starts_with("synseek: error:"), "{e}");
    let parts: Vec<&str> = last.split(": ").collect();
    for w in parts.windows(2) {
        assert_ne!(w[0], w[1], "a cause said twice: {last}");
    }
    let mut child = Command::new(BIN)
        .args(["run", "circle", "sphere", "--t-end", "5", "--stdout", "--out", "p"])
        .current_dir(dir.path())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut head = [0u8; 1000];
    child.stdout.take().unwrap().read_exact(&mut head).unwrap(); // then the pipe is closed
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(141), "{}", stderr(&o));
    assert!(!stderr(&o).contains("error"), "quiet: {}", stderr(&o));
}
