//! The binary end to end: exit codes and messages for bad input (and that nothing is written),
//! and `run all` writing one recording and one summary per scenario.

use std::path::Path;
use std::process::{Command, Output};

fn synseek(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_synseek")).args(args).current_dir(cwd).output().expect("runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).to_string()
}

/// Each bad input: exit code 2, a message naming the field and the allowed range, no file.
#[test]
fn bad_input_is_refused_with_the_field_named_and_nothing_written() {
    let cases: &[(&[&str], &[&str])] = &[
        (&["run", "nosuch"], &["unknown scenario `nosuch`", "circle"]),
        (&["run", "circle", "--set", "nosuchkey=1"], &["unknown field `nosuchkey`"]),
        (&["run", "circle", "--set", "epsilon=0"], &["epsilon", "> 0"]),
        (&["run", "circle", "--set", "kappa=-1"], &["kappa", "> 0"]),
        (&["run", "circle", "--set", "gamma=0"], &["gamma", "> 0"]),
        (&["run", "circle", "--set", "delta=1.5"], &["delta", "(0, 1)"]),
        (&["run", "so3", "--set", "delta=0.6"], &["delta", "(0, 0.5)"]),
        (&["run", "sphere", "--set", "periods=[1, 1, 2]"], &["periods", "distinct"]),
        (&["run", "circle", "--set", "periods=[-1]"], &["periods[0]", "> 0"]),
        (&["run", "circle", "--set", "chi_2=1"], &["chi_2", "(0, 1)"]),
        (&["run", "circle", "--set", "p0=[0, -1.1]"], &["p0", "unit sphere", "1e-6"]),
        (&["run", "circle", "--set", "gamma=nan"], &["gamma", "finite"]),
        (&["run", "circle", "--set", "schedule=[[0, 1], [0.5, -1], [1.0, 1]]", "--t-end", "5"], &["(15a)", "[0.5, 1]"]),
        (&["run", "circle", "--controllers", "magic"], &["--controllers", "magic"]),
        (&["run", "circle", "--set", "noequals"], &["--set", "key=value"]),
        (&["sweep", "eps", "circle", "--seeds", "1..3", "--lanes", "3"], &["--lanes", "[1, 2, 4, 8, 16]"]),
        (&["sweep", "monte-carlo", "circle", "--runs", "4", "--lanes", "0"], &["--lanes", "[1, 2, 4, 8, 16]"]),
        (&["sweep", "noise", "circle", "--runs", "2", "--lanes", "3"], &["--lanes", "[1, 2, 4, 8, 16]"]),
    ];
    for (args, needles) in cases {
        let dir = tempfile::tempdir().unwrap();
        let mut full: Vec<&str> = args.to_vec();
        full.extend(["--out", "out"]);
        let o = synseek(&full, dir.path());
        let msg = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {msg}");
        for n in *needles {
            assert!(msg.contains(n), "{args:?}: message {msg:?} should mention {n:?}");
        }
        assert!(!msg.contains("panicked"), "{msg}");
        assert!(!dir.path().join("out").exists(), "{args:?}: nothing is written");
    }
}

#[test]
fn run_all_writes_one_recording_and_one_summary_per_scenario() {
    let dir = tempfile::tempdir().unwrap();
    let o = synseek(&["run", "all", "--out", "rec"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let list = synseek(&["list"], dir.path());
    let names: Vec<String> = String::from_utf8_lossy(&list.stdout).lines().map(|l| l.split_whitespace().next().unwrap().to_string()).collect();
    assert!(names.len() >= 3, "{names:?}");
    let mut files: Vec<String> = std::fs::read_dir(dir.path().join("rec")).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().to_string()).collect();
    files.sort();
    let mut expected: Vec<String> = names.iter().flat_map(|n| [format!("{n}.rrd"), format!("{n}.summary.json")]).collect();
    expected.sort();
    assert_eq!(files, expected);
    for n in &names {
        let text = std::fs::read_to_string(dir.path().join("rec").join(format!("{n}.summary.json"))).unwrap();
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(v["scenario"], n.as_str());
        for key in ["seed", "t_end", "runs"] {
            assert!(!v[key].is_null(), "{n}: {key}");
        }
        for run in v["runs"].as_array().unwrap() {
            for key in ["controller", "final_distance", "time_to_target", "success", "q_jumps", "theta_switches", "steps", "wall_seconds", "termination"] {
                assert!(run.get(key).is_some(), "{n}: runs[].{key}");
            }
        }
        let inspect = synseek(&["inspect", &format!("rec/{n}.rrd")], dir.path());
        assert_eq!(inspect.status.code(), Some(0), "{}", stderr(&inspect));
    }
}

#[test]
fn a_user_schedule_and_the_no_record_flag_are_honoured() {
    let dir = tempfile::tempdir().unwrap();
    let o = synseek(&["run", "circle", "--no-record", "--t-end", "6", "--controllers", "hybrid", "--set", "schedule=[[0, 1], [1.5, 0], [3, -1], [4.5, 1]]", "--out", "o"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(!dir.path().join("o/circle.rrd").exists());
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.path().join("o/circle.summary.json")).unwrap()).unwrap();
    assert_eq!(v["runs"][0]["theta_switches"], 3);
    assert_eq!(v["runs"].as_array().unwrap().len(), 1);
}

#[test]
fn inspect_refuses_a_file_that_does_not_decode() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("bad.rrd"), b"garbage").unwrap();
    let o = synseek(&["inspect", "bad.rrd"], dir.path());
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("does not decode"));
}
