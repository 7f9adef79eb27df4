//! What a command leaves in a folder, under faults and beside other writers (the second hostile
//! test's data items): temporary names that say whose they are, so that only this host's dead
//! writers' files are removed; a run's or a study's files replaced as one set, so that a failed
//! write or two writers at once never leave files of two runs side by side; exports that would
//! overwrite each other, and concatenated copies of one recording, refused; and the commands
//! that wrote or said something wrong when stopped or pointed at a closed output.

use std::path::Path;
use std::process::{Command, Stdio};

use crate::{bin, dead_pid, names_in, shell_in, stderr_of, synseek_in};

/// The seed and recording id a run set's files name, checked to agree: the summary's seed, the
/// recording's id (if there is a recording), every sidecar's seed and recording id. Returns the
/// seed, or `None` if the folder holds none of the set's files. No temporary file is left.
fn one_run_set(dir: &Path, name: &str) -> Option<u64> {
    let files = names_in(dir);
    for f in &files {
        assert!(!f.starts_with('.'), "a temporary or lock file is left: {f} in {files:?}");
    }
    let summary = dir.join(format!("{name}.summary.json"));
    let mine: Vec<&String> = files.iter().filter(|f| f.starts_with(&format!("{name}."))).collect();
    if !summary.exists() {
        assert!(mine.is_empty(), "files of {name} without its summary: {mine:?}");
        return None;
    }
    let seed = serde_json::from_slice::<serde_json::Value>(&std::fs::read(&summary).unwrap()).unwrap()["seed"].as_u64().unwrap();
    let recording = dir.join(format!("{name}.rrd"));
    let id = recording.exists().then(|| {
        let info = synseek::io::record::inspect(&recording).unwrap_or_else(|e| panic!("{name}.rrd does not decode: {e:#}"));
        assert_eq!(synseek::io::record::scenario_and_seed(&info.recording_id), Some((name, seed)), "the recording is of another run than the summary ({})", info.recording_id);
        info.recording_id
    });
    for f in mine.iter().filter(|f| f.ends_with(".arc.json")) {
        let sidecar: serde_json::Value = serde_json::from_slice(&std::fs::read(dir.join(f)).unwrap()).unwrap();
        assert_eq!(sidecar["seed"].as_u64(), Some(seed), "{f} is of another run than the summary");
        if let Some(id) = &id {
            assert_eq!(sidecar["recording_id"].as_str(), Some(id.as_str()), "{f} names another recording");
        }
        let stem = f.trim_end_matches(".json");
        assert!(files.iter().any(|g| g.starts_with(stem) && !g.ends_with(".json")), "{f} without its arc");
    }
    Some(seed)
}

/// A temporary file of another host (a Slurm task on another node writing into a shared folder),
/// or a user's own dotfile that merely looks like one, is left alone; only this host's files of
/// processes that have ended (or are zombies) are removed.
#[test]
fn only_this_hosts_dead_writers_temporary_files_are_removed() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    std::fs::create_dir(&out).unwrap();
    let dead = dead_pid();
    let host = synseek::io::files::host_tag();
    let users = out.join(format!(".results.tmp-{dead}-backup.csv"));
    let other_host = out.join(format!(".circle.rrd.synseek-tmp.elsewhere-1.{dead}.0"));
    let stale = out.join(format!(".circle.rrd.synseek-tmp.{host}.{dead}.0"));
    // A zombie: a child that ended and was not waited for.
    let mut zombie = Command::new("true").spawn().unwrap();
    std::thread::sleep(std::time::Duration::from_millis(300));
    let of_zombie = out.join(format!(".circle.summary.json.synseek-tmp.{host}.{}.3", zombie.id()));
    let live = out.join(format!(".circle.rrd.synseek-tmp.{host}.{}.0", std::process::id()));
    for f in [&users, &other_host, &stale, &of_zombie, &live] {
        std::fs::write(f, b"being written").unwrap();
    }
    let o = synseek_in(&["run", "circle", "--t-end", "1", "--no-record", "--out", "o"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr_of(&o));
    let _ = zombie.wait();
    assert!(users.exists(), "a user's file is not synseek's");
    assert!(other_host.exists(), "another host's writer may be alive");
    assert!(live.exists(), "a live writer's file stays");
    assert!(!stale.exists(), "this host's dead writer's file is removed");
    assert!(!of_zombie.exists(), "a zombie writes no more: its file is removed");
}

/// A disk that fills up while a run's files are replaced (a file size limit: the arcs fit, the
/// recording does not): the command fails, and the folder still holds the earlier run's files,
/// all of them, unchanged; no arc of the new run sits beside the old recording.
#[test]
fn a_failed_write_leaves_the_earlier_runs_files_whole() {
    let dir = tempfile::tempdir().unwrap();
    let o = synseek_in(&["run", "circle", "--export", "csv", "--out", "o"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr_of(&o));
    let before: Vec<(String, Vec<u8>)> = names_in(&dir.path().join("o")).into_iter().map(|f| (f.clone(), std::fs::read(dir.path().join("o").join(&f)).unwrap())).collect();
    let arc = before.iter().find(|(f, _)| f.ends_with(".arc.csv")).map(|(_, b)| b.len()).unwrap();
    let rrd = before.iter().find(|(f, _)| f.ends_with(".rrd")).map(|(_, b)| b.len()).unwrap();
    assert!(rrd > 2 * arc, "the recording ({rrd} B) is larger than an arc ({arc} B)");
    // A limit between the arc's size and the recording's, in blocks of 1024 bytes.
    let limit = (arc + rrd) / 2 / 1024;
    let o = shell_in(&format!("ulimit -f {limit}; trap '' XFSZ; exec \"$SYNSEEK\" run circle --seed 2 --export csv --out o"), dir.path());
    assert_eq!(o.status.code(), Some(1), "{}", stderr_of(&o));
    let after: Vec<(String, Vec<u8>)> = names_in(&dir.path().join("o")).into_iter().map(|f| (f.clone(), std::fs::read(dir.path().join("o").join(&f)).unwrap())).collect();
    assert_eq!(after.iter().map(|(f, _)| f).collect::<Vec<_>>(), before.iter().map(|(f, _)| f).collect::<Vec<_>>());
    assert!(after == before, "the earlier run's files are unchanged");
    assert_eq!(one_run_set(&dir.path().join("o"), "circle"), Some(1));
}

/// The same for a study: its JSON, CSV and recording are replaced together or not at all.
#[test]
fn a_failed_write_leaves_the_earlier_studys_files_whole() {
    let dir = tempfile::tempdir().unwrap();
    let o = synseek_in(&["sweep", "monte-carlo", "circle", "--runs", "40", "--t-end", "3", "--out", "o"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr_of(&o));
    let read = || -> Vec<(String, Vec<u8>)> { names_in(&dir.path().join("o")).into_iter().map(|f| (f.clone(), std::fs::read(dir.path().join("o").join(&f)).unwrap())).collect() };
    let before = read();
    let csv = before.iter().find(|(f, _)| f.ends_with(".csv")).map(|(_, b)| b.len()).unwrap();
    let json = before.iter().find(|(f, _)| f.ends_with(".json")).map(|(_, b)| b.len()).unwrap();
    let rrd = before.iter().find(|(f, _)| f.ends_with(".rrd")).map(|(_, b)| b.len()).unwrap();
    assert!(rrd > csv.max(json), "the study's recording ({rrd} B) is its largest file");
    let limit = (csv.max(json) + rrd) / 2 / 1024 + 1;
    let o = shell_in(&format!("ulimit -f {limit}; trap '' XFSZ; exec \"$SYNSEEK\" sweep monte-carlo circle --runs 40 --t-end 3 --seed 9 --out o"), dir.path());
    assert_eq!(o.status.code(), Some(1), "{}", stderr_of(&o));
    assert!(read() == before, "the earlier study's files are unchanged");
}

/// Eight runs of one scenario with different seeds into one folder at once: afterwards the folder
/// holds one whole run's files (the summary, the recording and every arc of one seed), never
/// files of two seeds side by side.
#[test]
fn writers_of_one_set_at_once_leave_one_whole_set() {
    for round in 0..3 {
        let dir = tempfile::tempdir().unwrap();
        let children: Vec<_> = (1..=8)
            .map(|seed| {
                Command::new(bin())
                    .args(["run", "circle", "--t-end", "2", "--export", "csv", "--seed", &seed.to_string(), "--out", "o"])
                    .current_dir(dir.path())
                    .stdout(Stdio::null())
                    .stderr(Stdio::piped())
                    .spawn()
                    .unwrap()
            })
            .collect();
        for c in children {
            let o = c.wait_with_output().unwrap();
            assert_eq!(o.status.code(), Some(0), "round {round}: {}", stderr_of(&o));
        }
        assert!(one_run_set(&dir.path().join("o"), "circle").is_some(), "round {round}");
    }
}

/// A run without a recording (`--no-record`, or another set of controllers) replaces the earlier
/// run's set: the earlier recording and arcs, which the new summary does not describe, go.
#[test]
fn a_run_replaces_every_file_of_the_earlier_run() {
    let dir = tempfile::tempdir().unwrap();
    let o = synseek_in(&["run", "circle", "--t-end", "1", "--export", "csv", "--out", "o"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr_of(&o));
    let o = synseek_in(&["run", "circle", "--t-end", "1", "--seed", "5", "--controllers", "hybrid", "--no-record", "--out", "o"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr_of(&o));
    assert_eq!(names_in(&dir.path().join("o")), ["circle.summary.json"]);
    assert_eq!(one_run_set(&dir.path().join("o"), "circle"), Some(5));
}

/// Two recordings of one scenario exported into one folder would write the same files: refused
/// (bad input), nothing written. Two files of one recording concatenated hold every sample twice:
/// refused even with `--salvage`. Two different recordings concatenated are a stream of two.
#[test]
fn exports_that_would_collide_and_concatenated_copies_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    for (out, seed) in [("a", "1"), ("b", "2")] {
        let o = synseek_in(&["run", "circle", "--t-end", "1", "--seed", seed, "--out", out], dir.path());
        assert_eq!(o.status.code(), Some(0), "{}", stderr_of(&o));
    }
    let o = synseek_in(&["export", "a/circle.rrd", "b/circle.rrd", "--out", "x"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr_of(&o));
    assert!(stderr_of(&o).contains("a/circle.rrd") && stderr_of(&o).contains("b/circle.rrd"), "{}", stderr_of(&o));
    assert_eq!(names_in(&dir.path().join("x")), Vec::<String>::new(), "nothing written");
    // Each into its own folder is fine.
    let o = synseek_in(&["export", "a/circle.rrd", "b/circle.rrd"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr_of(&o));

    let a = std::fs::read(dir.path().join("a/circle.rrd")).unwrap();
    std::fs::write(dir.path().join("twice.rrd"), [a.clone(), a.clone()].concat()).unwrap();
    for args in [&["export", "twice.rrd", "--salvage", "--out", "y"][..], &["export", "twice.rrd", "--out", "y"], &["inspect", "twice.rrd"]] {
        let o = synseek_in(args, dir.path());
        assert_eq!(o.status.code(), Some(1), "{args:?}: {}", stderr_of(&o));
        assert!(stderr_of(&o).contains("twice"), "{args:?}: {}", stderr_of(&o));
    }
    assert_eq!(names_in(&dir.path().join("y")), Vec::<String>::new());
    let o = synseek_in(&["run", "sphere", "--t-end", "1", "--out", "s"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr_of(&o));
    let s = std::fs::read(dir.path().join("s/sphere.rrd")).unwrap();
    std::fs::write(dir.path().join("two.rrd"), [a, s].concat()).unwrap();
    let o = synseek_in(&["inspect", "two.rrd"], dir.path());
    assert_eq!(o.status.code(), Some(0), "two complete recordings one after the other: {}", stderr_of(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("2 recordings"), "{}", String::from_utf8_lossy(&o.stdout));
}

/// `run --stdout` with standard output closed (`>&-`) has nowhere to write the recordings: an
/// error (the recording would be lost without a word otherwise).
#[test]
fn a_closed_standard_output_for_stdout_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let o = shell_in("\"$SYNSEEK\" run circle --t-end 1 --stdout --out o >&-", dir.path());
    assert_eq!(o.status.code(), Some(1), "{}", stderr_of(&o));
    assert!(stderr_of(&o).contains("standard output is closed"), "{}", stderr_of(&o));
}

/// `bench --readme` stopped by SIGINT writes nothing into the README, ends soon (its runs stop,
/// and so does a child it started) and leaves no scratch folder; a second SIGINT stops it at once,
/// with the same guarantees.
#[test]
fn an_interrupted_bench_writes_nothing_and_leaves_nothing() {
    for signals in [1, 2] {
        let dir = tempfile::tempdir().unwrap();
        let readme = dir.path().join("R.md");
        let text = "# R\n\n<!-- bench:begin (output of synseek bench) -->\nold\n<!-- bench:end -->\n";
        std::fs::write(&readme, text).unwrap();
        let mut child = Command::new(bin()).args(["bench", "--repeats", "1", "--readme", "R.md"]).current_dir(dir.path()).stdout(Stdio::null()).stderr(Stdio::piped()).spawn().unwrap();
        std::thread::sleep(std::time::Duration::from_secs(4));
        let pid = child.id();
        for _ in 0..signals {
            assert!(Command::new("kill").args(["-INT", &pid.to_string()]).status().unwrap().success());
            std::thread::sleep(std::time::Duration::from_millis(200));
        }
        let start = std::time::Instant::now();
        let status = loop {
            if let Some(s) = child.try_wait().unwrap() {
                break s;
            }
            assert!(start.elapsed() < std::time::Duration::from_secs(60), "the benchmark goes on after SIGINT");
            std::thread::sleep(std::time::Duration::from_millis(50));
        };
        assert_eq!(status.code(), Some(130), "{signals} signal(s)");
        assert_eq!(std::fs::read_to_string(&readme).unwrap(), text, "nothing written into the README");
        assert!(!std::env::temp_dir().join(format!("synseek-bench-{pid}")).exists(), "the scratch folder is removed");
        let children = Command::new("pgrep").args(["-P", &pid.to_string()]).output().unwrap();
        assert!(children.stdout.is_empty(), "no child of the benchmark is left: {}", String::from_utf8_lossy(&children.stdout));
    }
}

/// A README whose generated block ends before it begins (or has a marker twice) is refused before
/// any work, and left as it is.
#[test]
fn a_readme_with_misplaced_markers_is_refused_and_left_as_it_is() {
    let dir = tempfile::tempdir().unwrap();
    let readme = dir.path().join("R.md");
    for text in [
        "<!-- results:end -->\nx\n<!-- results:begin (generated by synseek report --readme README.md; do not edit) -->\n",
        "<!-- results:begin (generated by synseek report --readme README.md; do not edit) -->\n<!-- results:end -->\n<!-- results:end -->\n",
    ] {
        std::fs::write(&readme, text).unwrap();
        let o = synseek_in(&["report", "--seeds", "1", "--readme", "R.md", "--out", "rep"], dir.path());
        assert_eq!(o.status.code(), Some(2), "{}", stderr_of(&o));
        assert!(stderr_of(&o).contains("R.md"), "{}", stderr_of(&o));
        assert_eq!(std::fs::read_to_string(&readme).unwrap(), text);
        assert!(!dir.path().join("rep").exists(), "nothing ran");
    }
}

mod writers {
    //! Random commands into one folder, at once and on a full disk: whatever happens, each
    //! scenario's files in the folder are one run's (or absent).
    use proptest::prelude::*;

    use super::one_run_set;
    use crate::{bin, stderr_of};

    const SCENARIOS: &[&str] = &["circle", "sphere"];

    proptest! {
        #![proptest_config(ProptestConfig { cases: 6, ..ProptestConfig::default() })]
        #[test]
        fn concurrent_writers_and_a_full_disk_leave_whole_sets(
            commands in prop::collection::vec((prop::sample::select(SCENARIOS), 1u64..5, any::<bool>(), any::<bool>()), 2..5),
            limit in prop::option::of(64usize..4096),
        ) {
            let dir = tempfile::tempdir().unwrap();
            let children: Vec<_> = commands.iter().map(|(name, seed, export, record)| {
                let mut args = vec!["run".to_string(), name.to_string(), "--t-end".into(), "1".into(), "--seed".into(), seed.to_string(), "--out".into(), "o".into()];
                if *export { args.extend(["--export".into(), "csv".into()]); }
                if !*record { args.push("--no-record".into()); }
                let script = match limit { Some(k) => format!("ulimit -f {k}; trap '' XFSZ; exec \"$SYNSEEK\" \"$@\""), None => "exec \"$SYNSEEK\" \"$@\"".to_string() };
                std::process::Command::new("bash").arg("-c").arg(script).arg("synseek").args(&args).env("SYNSEEK", bin())
                    .current_dir(dir.path()).stdout(std::process::Stdio::null()).stderr(std::process::Stdio::piped()).spawn().unwrap()
            }).collect();
            for c in children {
                let o = c.wait_with_output().unwrap();
                prop_assert!(matches!(o.status.code(), Some(0 | 1)), "{}", stderr_of(&o));
            }
            for name in SCENARIOS {
                one_run_set(&dir.path().join("o"), name);
            }
        }
    }
}
