//! Inputs the second hostile test found taken silently, crashing, hanging or named wrongly, each
//! now refused before any work with the flag or key named (or, for the solver, run to its end).

use std::process::{Command, Stdio};
use std::time::Duration;

use crate::{bin, shell_in, stderr_of, synseek_in};

/// Runs `args` and expects bad input (exit 2) whose message contains each of `says`.
fn refused(args: &[&str], says: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let o = synseek_in(args, dir.path());
    let e = stderr_of(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
    for s in says {
        assert!(e.contains(s), "{args:?}: `{s}` not in: {e}");
    }
    assert!(!e.contains("panicked") && !e.contains("internal error"), "{args:?}: {e}");
    assert!(!dir.path().join("recordings").exists(), "{args:?}: nothing written");
    assert!(e.lines().all(|l| l.len() < 600), "{args:?}: a line of the message is too long: {e}");
}

/// A value given twice would run its cell twice and count it double: refused, naming the flag.
#[test]
fn a_value_given_twice_in_a_studys_list_is_refused() {
    refused(&["sweep", "noise", "circle", "--deltas", "0.25,0.25", "--runs", "1"], &["--deltas", "twice"]);
    refused(&["sweep", "noise", "circle", "--levels", "0,0.1,0", "--runs", "1"], &["--levels", "twice"]);
    refused(&["sweep", "eps", "circle", "--factors", "1,1,0.5"], &["--factors", "twice"]);
    refused(&["sweep", "eps", "circle", "--factors", "1,0.5", "--seeds", "1..2", "--factors", "0.5"], &["--factors", "twice"]);
}

/// A split into more parts than the study has initial states would run nothing in some parts
/// (and print a rate of nothing): refused.
#[test]
fn a_shard_of_no_runs_is_refused() {
    refused(&["sweep", "monte-carlo", "circle", "--runs", "3", "--shard", "5/10"], &["--shard", "3"]);
}

/// Keys and values thousands of levels deep (which overflowed the stack and aborted the
/// process), a line break in `--set` (whose second line was dropped), and an integer beyond
/// TOML's (called "invalid type: string") are refused with what is wrong.
#[test]
fn deep_keys_line_breaks_and_huge_integers_in_set_are_refused() {
    let deep = format!("{}=1", vec!["a"; 5000].join("."));
    refused(&["run", "circle", "--set", &deep], &["--set", "dotted parts"]);
    let nested = format!("system.p0={}1{}", "[".repeat(5000), "]".repeat(5000));
    refused(&["run", "circle", "--set", &nested], &["--set", "nested"]);
    refused(&["run", "circle", "--set", "epsilon=0.28\ngamma=1e9"], &["--set", "line break"]);
    refused(&["run", "circle", "--set", "seed=18446744073709551615"], &["seed", "2^63"]);
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("deep.toml");
    std::fs::write(&file, format!("{}\n", deep)).unwrap();
    refused(&["run", "--config", file.to_str().unwrap()], &["dotted parts"]);
}

/// `all` with other names (which were ignored) is refused.
#[test]
fn all_with_other_names_is_refused() {
    refused(&["run", "all", "bogus"], &["all", "bogus"]);
    refused(&["run", "all", "circle"], &["all", "circle"]);
}

/// Seed ranges that cannot be held (an overflow of the count, or an allocation of a hundred
/// million runs' worth) are refused with the flag named.
#[test]
fn seed_ranges_beyond_the_limit_are_refused() {
    refused(&["report", "--seeds", "0..18446744073709551615"], &["--seeds"]);
    refused(&["report", "--seeds", "1..100000000"], &["--seeds", "at most"]);
    refused(&["sweep", "eps", "circle", "--seeds", "0..18446744073709551615"], &["--seeds"]);
}

/// A noise sweep whose cells hold more runs than fit (a million per cell over 12 cells needed
/// 41 GB) is refused with the count; a hold of 0 names `--hold`. (Under a memory limit, so that a
/// build that tries fails rather than exhausting the machine.)
#[test]
fn a_noise_sweep_too_large_to_hold_and_a_zero_hold_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let o = shell_in("ulimit -v 4000000; exec \"$SYNSEEK\" sweep noise circle --runs 1000000 --out o", dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr_of(&o));
    assert!(stderr_of(&o).contains("--runs") && stderr_of(&o).contains("12000000"), "{}", stderr_of(&o));
    refused(&["sweep", "noise", "circle", "--hold", "0", "--runs", "1"], &["--hold"]);
}

/// An output folder that cannot be written is refused before the work, not after it: here under
/// a CPU-time limit that the work would exceed, so a study that ran first is killed by the limit.
#[test]
fn output_folders_are_checked_before_any_study_runs() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("plain"), b"a file, not a folder").unwrap();
    for args in [
        "sweep monte-carlo circle --runs 100000 --out plain/o",
        "sweep eps circle --factors 1,0.5,0.25,0.125,0.0625 --out plain/o",
        "sweep noise circle --runs 2000 --out plain/o",
        "report --seeds 1..50 --out plain/o",
    ] {
        let o = shell_in(&format!("ulimit -t 3; exec \"$SYNSEEK\" {args}"), dir.path());
        assert_eq!(o.status.code(), Some(1), "{args}: {}", stderr_of(&o));
        assert!(stderr_of(&o).contains("plain/o"), "{args}: {}", stderr_of(&o));
    }
}

/// Messages: the run table shows an abnormal run's missing final distance as `-` (not NaN); a
/// tiny horizon is written short; `inspect` says a file's cause once.
#[test]
fn messages_say_each_thing_once_and_in_few_digits() {
    let dir = tempfile::tempdir().unwrap();
    let o = synseek_in(&["run", "circle", "--t-end", "2", "--set", "gamma=1e9", "--no-record", "--out", "o"], dir.path());
    assert_eq!(o.status.code(), Some(3), "{}", stderr_of(&o));
    let table = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(!table.contains("NaN"), "{table}");
    let o = synseek_in(&["run", "circle", "--t-end", "1e-300", "--no-record", "--out", "o"], dir.path());
    let said = String::from_utf8_lossy(&o.stdout).to_string() + &stderr_of(&o);
    assert!(said.contains("1e-300") && said.lines().all(|l| l.len() < 200), "{said}");
    let o = synseek_in(&["run", "circle", "--t-end", "1", "--out", "o"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr_of(&o));
    let whole = std::fs::read(dir.path().join("o/circle.rrd")).unwrap();
    std::fs::write(dir.path().join("cut.rrd"), &whole[..whole.len() / 2]).unwrap();
    let o = synseek_in(&["inspect", "cut.rrd"], dir.path());
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(stderr_of(&o).matches("cut.rrd").count(), 1, "{}", stderr_of(&o));
}

/// `inspect -` of something that is not a recording stops at its first bytes (it read all of its
/// input first, 1.8 GB of `yes`).
#[test]
fn inspect_of_a_stream_that_is_not_a_recording_stops_at_once() {
    let dir = tempfile::tempdir().unwrap();
    let o = shell_in("yes | timeout 60 \"$SYNSEEK\" inspect -", dir.path());
    assert_eq!(o.status.code(), Some(1), "{}", stderr_of(&o));
    assert!(stderr_of(&o).contains("RRD header"), "{}", stderr_of(&o));
}

/// `run --connect` to an endpoint that accepts and never answers stops on the first SIGTERM,
/// with what it computed written.
#[test]
fn connect_to_a_silent_endpoint_stops_on_the_first_signal() {
    let listener = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let port = listener.local_addr().unwrap().port();
    // Accept and hold every connection, never answering.
    std::thread::spawn(move || {
        let mut held = Vec::new();
        for s in listener.incoming() {
            held.push(s);
        }
    });
    let dir = tempfile::tempdir().unwrap();
    let url = format!("--connect=rerun+http://127.0.0.1:{port}/proxy");
    let mut child = Command::new(bin()).args(["run", "circle", "--t-end", "1", &url, "--out", "o"]).current_dir(dir.path()).stdout(Stdio::null()).stderr(Stdio::piped()).spawn().unwrap();
    std::thread::sleep(Duration::from_secs(3));
    assert!(Command::new("kill").args(["-TERM", &child.id().to_string()]).status().unwrap().success());
    let start = std::time::Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if start.elapsed() > Duration::from_secs(20) {
            let _ = child.kill();
            panic!("run --connect ignores the first SIGTERM");
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    assert!(matches!(status.code(), Some(1 | 130)), "{status:?}");
    assert!(dir.path().join("o/circle.summary.json").exists(), "what was computed is written");
}

/// A horizon past 2^14 s, where the solver's grid once stopped advancing (steps of length 0 at
/// t = 16384.0024 s on the sphere): the run reaches its horizon.
#[test]
fn a_horizon_past_two_to_the_fourteen_seconds_is_reached() {
    let dir = tempfile::tempdir().unwrap();
    let o = shell_in("timeout 600 \"$SYNSEEK\" run sphere --t-end 16400 --controllers hybrid --no-record --set solver.samples_per_second=0.5 --out o", dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr_of(&o));
    let summary: serde_json::Value = serde_json::from_slice(&std::fs::read(dir.path().join("o/sphere.summary.json")).unwrap()).unwrap();
    assert_eq!(summary["runs"][0]["termination"], "time reached", "{summary}");
}

/// A plant of five inputs (more than the lanes hold) runs on the library path; settings built for
/// four inputs are refused on it by `simulation::run`, with a message (it once panicked in the
/// closed loop after the builder said Ok).
#[test]
fn a_five_input_plant_runs_and_settings_for_four_are_refused_on_the_library_path() {
    use synseek::prelude::*;
    let five = five::Five;
    let settings = RunSettings::builder(1.0).build(&five).expect("five inputs, five oscillators");
    assert!(synseek::simulation::run(&five, synseek::math::controller::Law::Hybrid, &settings).unwrap().trace.termination.is_normal());
    let four = five::Four;
    let settings = RunSettings::builder(1.0).build(&four).unwrap();
    let e = synseek::simulation::run(&five, synseek::math::controller::Law::Hybrid, &settings).unwrap_err();
    assert!(e.to_string().contains("5 input(s)") && e.to_string().contains("4 input rule(s)"), "{e}");
}

mod five {
    //! Plants with every tangent direction of S^4 as an input (five) and four of them.
    use nalgebra::{RealField, SVector};
    use synseek::example::scene::{Scene, SceneDim};
    use synseek::math::manifold::UnitSphere;
    use synseek::prelude::*;

    /// b_i(p) = e_i - <p, e_i> p for the first `inputs` axes of R^5.
    pub struct Tangent(pub usize);

    impl Plant<5> for Tangent {
        type M = UnitSphere;
        fn manifold(&self) -> &UnitSphere {
            &UnitSphere
        }
        fn inputs(&self) -> usize {
            self.0
        }
        fn b(&self, p: &SVector<f64, 5>, i: usize) -> SVector<f64, 5> {
            SVector::<f64, 5>::from_fn(|k, _| if k == i { 1.0 } else { 0.0 }) - p * p[i]
        }
    }

    /// W = 1 - p_5 for both modes (enough for checks that come before any run).
    pub struct Flat;

    impl synseek::math::synergy::PotentialFamily<5> for Flat {
        fn v_q<T: RealField + Copy>(&self, p: &SVector<T, 5>, _q: usize) -> T {
            self.w(p)
        }
        fn w<T: RealField + Copy>(&self, p: &SVector<T, 5>) -> T {
            T::one() - p[4]
        }
        fn delta_range(&self) -> (f64, f64) {
            (0.0, 1.0)
        }
    }

    macro_rules! example {
        ($name:ident, $inputs:expr) => {
            pub struct $name;
            impl Example<5> for $name {
                type Plant = Tangent;
                type Family = Flat;
                fn plant(&self) -> &Tangent {
                    const P: Tangent = Tangent($inputs);
                    &P
                }
                fn family(&self) -> &Flat {
                    &Flat
                }
                fn initial(&self) -> SVector<f64, 5> {
                    SVector::<f64, 5>::new(1.0, 0.0, 0.0, 0.0, 0.0)
                }
                fn target(&self) -> SVector<f64, 5> {
                    SVector::<f64, 5>::new(0.0, 0.0, 0.0, 0.0, 1.0)
                }
                fn bad_point(&self) -> SVector<f64, 5> {
                    -self.target()
                }
                fn display(&self, p: &SVector<f64, 5>) -> [f32; 3] {
                    [p[0] as f32, p[1] as f32, p[2] as f32]
                }
                fn scene(&self) -> Scene {
                    Scene { dim: SceneDim::Three, items: Vec::new(), rigid_body: false }
                }
            }
        };
    }
    example!(Five, 5);
    example!(Four, 4);
}

/// `NO_COLOR=` (set, empty) means no colour on a terminal, for clap's messages and the SDK's log
/// alike; on the same terminal without it the message is coloured (so the check can fail). The
/// terminal is `script`'s pseudo-terminal (util-linux).
#[test]
fn an_empty_no_color_turns_colour_off_on_a_terminal() {
    let on_terminal = |env: &str| {
        let line = format!("env -u NO_COLOR {env} RUST_LOG=debug '{}' run circle --no-such-flag", bin());
        let o = Command::new("script").args(["-qec", &line, "/dev/null"]).stdin(Stdio::null()).output().expect("util-linux `script` runs");
        String::from_utf8_lossy(&o.stdout).into_owned()
    };
    let coloured = on_terminal("");
    assert!(coloured.contains("--no-such-flag") && coloured.contains('\u{1b}'), "a terminal without NO_COLOR is coloured: {coloured:?}");
    let plain = on_terminal("NO_COLOR=");
    assert!(plain.contains("--no-such-flag") && !plain.contains('\u{1b}'), "NO_COLOR= is plain: {plain:?}");
}
