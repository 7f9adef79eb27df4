//! `synseek bench`: the speed figures of the README, each a ratio or rate measured in one run.
//!
//! - solver overhead: `hybrid::simulate` on a closed loop against a plain fixed-step RK4 loop over
//!   the same vector field, step and horizon (`simulation::reference`: no guards, no event
//!   location, no observer); the θ index is advanced at the switch times, as the solver does.
//! - recording overhead: `run all` writing recordings against `--no-record`.
//! - throughput: solver steps per second for each scenario and controller, one thread.
//! - ensembles in SIMD lanes: each paper example's Monte Carlo study (its oscillatory laws) with
//!   each run alone and with runs in lanes, as solver steps per second per core, and their ratio.
//! - the goals: `run all` wall time, a Monte Carlo study of 1000 circle states (hybrid and
//!   nonhybrid), the circle eps-sweep down to 1/8, and the peak memory of `run all`.
//! - how cost grows: one run against its horizon, Monte Carlo against runs and threads, the
//!   eps-sweep against the factor (the step shrinks as ε², so the work grows as 1/f²), and the
//!   peak memory of Monte Carlo against the number of runs; each as a ratio to proportional.
//!
//! Every figure is the minimum over `repeats` runs (the least disturbed by the rest of the
//! machine).

use std::time::Instant;

use anyhow::Result;

use crate::app::run::RunRequest;
use crate::app::sweep::monte_carlo::{Shard, monte_carlo_in};
use crate::math::controller::Law;
use crate::simulation::lanes::LaneChoice;
use crate::simulation::reference::{Overhead, fastest};
use crate::simulation::scenario::{self, Prepared, Selection};

/// The eps-sweep's factors in the benchmark: `sweep eps`'s default, 1 to 1/8.
const EPS_FACTORS: [f64; 4] = [1.0, 0.5, 0.25, 0.125];

/// The solver against the plain loop for `law` on a prepared scenario.
fn overhead(p: &Prepared, law: Law, repeats: usize) -> Overhead {
    p.example.solver_overhead(law, &p.settings, repeats)
}

/// The variable a child of the benchmark finds the file to write its peak resident size in
/// (the command line writes it as it ends).
pub const PEAK_MEMORY_FILE: &str = "SYNSEEK_PEAK_MEMORY_FILE";

/// Runs this binary with `args` as a child process; returns its wall time (s) and its own peak
/// resident memory (kilobytes, VmHWM as the child reports it at its end: `wait4`'s figure would
/// include this process's resident size, which the child shares until `exec`; this round's
/// earlier tables showed that, 85 MB for every study size).
fn child(args: &[&str]) -> Result<(f64, i64)> {
    stop_if_asked()?;
    let exe = std::env::current_exe()?;
    let peak = crate::simulation::interrupt::TemporaryFile::new(std::env::temp_dir().join(format!("synseek-bench-peak-{}", std::process::id())));
    let _ = std::fs::remove_file(peak.path());
    let start = Instant::now();
    let mut command = std::process::Command::new(exe);
    command.args(args).env(PEAK_MEMORY_FILE, peak.path()).stdout(std::process::Stdio::null()).stderr(std::process::Stdio::null());
    let status = crate::simulation::interrupt::Child::spawn(&mut command)?.wait_or_stop()?;
    let secs = start.elapsed().as_secs_f64();
    anyhow::ensure!(status.success(), "synseek {} failed ({status})", args.join(" "));
    let kb = std::fs::read_to_string(peak.path())?.trim().parse()?;
    Ok((secs, kb))
}

/// [`Interrupted`](crate::simulation::interrupt::Interrupted) once a signal asked to stop: a
/// benchmark cut short measures runs that stopped at once, whose figures are worthless, so it
/// stops at the next measurement and writes nothing.
fn stop_if_asked() -> Result<()> {
    if crate::simulation::interrupt::requested() {
        return Err(crate::simulation::interrupt::Interrupted("the benchmark was stopped before its end, so nothing was written".into()).into());
    }
    Ok(())
}

/// How cost grows with the work: one run against its horizon, Monte Carlo against the number of
/// runs and threads, the eps-sweep against the factor, and the peak memory of Monte Carlo against
/// the number of runs; each with the ratio to the proportional prediction.
fn growth(repeats: usize, dir: &std::path::Path) -> Result<String> {
    let repeats = repeats.min(3);
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build()?;
    let mut md = String::from(
        "\nHow cost grows (the fastest of each; ratio = measured / (the first row's time × the work's factor)):\n\n| what | work | factor | seconds | ratio to proportional |\n|---|---|---|---|---|\n",
    );
    let mut rows = |what: &str, work: &str, factor: f64, secs: f64, base: &mut Option<f64>| {
        let b = *base.get_or_insert(secs / factor);
        md += &format!("| {what} | {work} | {factor} | {secs:.3} | {:.2} |\n", secs / (b * factor));
    };
    let mut base = None;
    for k in [1.0, 2.0, 4.0] {
        stop_if_asked()?;
        let p = scenario::prepare(scenario::load(Some("circle"), None, &[format!("t_end={}", 25.0 * k)])?)?;
        let (secs, _) = one.install(|| fastest(repeats, || p.run(Law::Hybrid)));
        rows("one circle run (hybrid, 1 thread)", &format!("t_end = {} s", 25.0 * k), k, secs, &mut base);
    }
    let circle = scenario::load(Some("circle"), None, &["controllers=[\"hybrid\", \"nonhybrid\"]".to_string()])?;
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build()?;
        let mut base = None;
        for n in [250, 500, 1000, 2000] {
            stop_if_asked()?;
            let (secs, _) = pool.install(|| fastest(repeats, || crate::app::sweep::monte_carlo::monte_carlo(&circle, n, crate::app::sweep::monte_carlo::Shard::WHOLE, &|| ())));
            rows(&format!("Monte Carlo, circle, hybrid + nonhybrid, {threads} thread(s)"), &format!("{n} runs"), n as f64 / 250.0, secs, &mut base);
        }
    }
    let circle_all = scenario::load(Some("circle"), None, &["controllers=[\"hybrid\", \"averaged\"]".to_string()])?;
    let mut base = None;
    for f in EPS_FACTORS {
        stop_if_asked()?;
        let (secs, _) = one.install(|| fastest(repeats, || crate::app::sweep::eps::eps_sweep(&circle_all, &[f])));
        rows("eps-sweep, circle, one factor (1 thread)", &format!("f = {f}"), 1.0 / (f * f), secs, &mut base);
    }
    let mut base = None;
    let out = dir.to_string_lossy().to_string();
    md += "\nMonte Carlo as a child process up to 100,000 states (circle, hybrid + nonhybrid, no recording; its JSON and streamed CSV written): peak resident memory and time, with the time per 1000 states (the slope):\n\n| runs | seconds | s per 1000 runs | peak MB | memory ratio to the first |\n|---|---|---|---|---|\n";
    for n in [1000, 10_000, 100_000] {
        let (secs, kb) = child(&["sweep", "monte-carlo", "circle", "--runs", &n.to_string(), "--controllers", "hybrid,nonhybrid", "--no-record", "--out", &out])?;
        let b = *base.get_or_insert(kb as f64);
        md += &format!("| {n} | {secs:.2} | {:.3} | {:.0} | {:.2} |\n", secs / n as f64 * 1000.0, kb as f64 / 1024.0, kb as f64 / b);
    }
    Ok(md)
}

/// The benchmark's sections, in the order a whole run takes them (`synseek bench --only`).
pub const SECTIONS: [&str; 7] = ["solver", "throughput", "typed", "lanes", "recording", "goals", "growth"];

/// Runs the benchmarks (every section, or those of `only`); returns the Markdown the README's
/// "Performance" section shows.
pub fn bench(repeats: usize, only: &[String]) -> Result<String> {
    if let Some(bad) = only.iter().find(|s| !SECTIONS.contains(&s.as_str())) {
        return Err(crate::error::InputError::new("--only", format!("`{bad}` is not a section; the sections are {}", SECTIONS.join(", "))).into());
    }
    let wants = |section: &str| only.is_empty() || only.iter().any(|s| s == section);
    let mut md = String::new();
    let machine = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|c| c.lines().find(|l| l.starts_with("model name")).map(|l| l.split(':').nth(1).unwrap_or("").trim().to_string()))
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    md += &format!("Measured by `synseek bench --readme README.md` (release build, {cores} cores, {machine}); each figure is the fastest of {repeats} runs.\n\n");

    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build()?;
    if wants("solver") {
        md += &solver(&pool, repeats)?;
    }
    if wants("throughput") {
        md += &throughput(&pool, repeats)?;
    }
    stop_if_asked()?;
    if wants("typed") {
        md += &typed(repeats)?;
    }
    stop_if_asked()?;
    if wants("lanes") {
        md += &lanes(repeats)?;
    }
    stop_if_asked()?;
    let guard = tempfile_dir()?;
    let dir = guard.path().to_path_buf();
    if wants("recording") {
        md += &recording(repeats, &dir)?;
    }
    if wants("goals") {
        md += &goals(repeats, &dir, cores)?;
    }
    stop_if_asked()?;
    if wants("growth") {
        md += &growth(repeats, &dir)?;
    }
    stop_if_asked()?;
    drop(guard);
    Ok(md)
}

/// The solver's own cost against a plain RK4 loop.
fn solver(pool: &rayon::ThreadPool, repeats: usize) -> Result<String> {
    let mut md = String::new();
    md += "Solver overhead: `hybrid::simulate` (guards, jump location, scheduled switches) against a plain fixed-step RK4 loop over the same vector field and step, hybrid law, one thread:\n\n| scenario | solver steps | plain steps | solver ms | plain ms | ratio (goal <= 1.15) |\n|---|---|---|---|---|---|\n";
    for name in ["circle", "so3"] {
        let p = scenario::prepare(scenario::load(Some(name), None, &[])?)?;
        let Overhead { solver_seconds: s, plain_seconds: pl, solver_steps: ss, plain_steps: ps } = pool.install(|| overhead(&p, Law::Hybrid, repeats));
        md += &format!("| {name} | {ss} | {ps} | {:.2} | {:.2} | {:.2} |\n", s * 1e3, pl * 1e3, s / pl);
    }
    Ok(md)
}

/// Every built-in scenario's runs, one thread.
fn throughput(pool: &rayon::ThreadPool, repeats: usize) -> Result<String> {
    let mut md = String::new();
    md += "\nThroughput, one thread (solver steps per second, recording samples included):\n\n| scenario | controller | steps | ms | steps/s |\n|---|---|---|---|---|\n";
    for name in scenario::builtin_names() {
        let p = scenario::prepare(scenario::load(Some(name), None, &[])?)?;
        for &law in &p.config.controllers {
            stop_if_asked()?;
            let (secs, out) = pool.install(|| fastest(repeats, || p.run(law)));
            md += &format!("| {name} | {law} | {} | {:.2} | {:.2e} |\n", out.trace.steps, secs * 1e3, out.trace.steps as f64 / secs);
        }
    }
    Ok(md)
}

/// What writing recordings adds to `run all`, and what each part of a recording costs.
fn recording(repeats: usize, dir: &std::path::Path) -> Result<String> {
    let mut md = String::new();
    let args = |record: bool| RunRequest { record, ..RunRequest::new(Selection::builtin("all"), dir.to_path_buf()) };
    // The goal's measure: the median of five of each, taken in turns so that the machine's drift
    // falls on both.
    let (mut with, mut without) = (Vec::new(), Vec::new());
    for _ in 0..5 {
        with.push(fastest(1, || crate::app::run::run(&args(true)).map(|_| ())).0);
        without.push(fastest(1, || crate::app::run::run(&args(false)).map(|_| ())).0);
    }
    let median = |xs: &[f64]| crate::app::sweep::stats::quantile(xs, 0.5).unwrap_or(f64::NAN);
    let (with, without) = (median(&with), median(&without));
    md += &format!(
        "\nRecording overhead: `run all` in-process with recordings {:.1} ms, with `--no-record` {:.1} ms (medians of five): ratio {:.2} (goal <= 1.25).\n",
        with * 1e3,
        without * 1e3,
        with / without
    );
    md += &recording_costs(repeats, dir)?;
    Ok(md)
}

/// The whole-task goals: `run all` as a fresh process, a Monte Carlo study, an ε-sweep.
fn goals(repeats: usize, dir: &std::path::Path, cores: usize) -> Result<String> {
    let mut md = String::new();
    let (child_secs, peak_kb) = child(&["run", "all", "--out", &dir.to_string_lossy()])?;
    let circle = scenario::load(Some("circle"), None, &["controllers=[\"hybrid\", \"nonhybrid\"]".to_string()])?;
    let (mc, _) = fastest(repeats, || crate::app::sweep::monte_carlo::monte_carlo(&circle, 1000, crate::app::sweep::monte_carlo::Shard::WHOLE, &|| ()));
    let circle_all = scenario::load(Some("circle"), None, &[])?;
    let (eps, _) = fastest(repeats, || crate::app::sweep::eps::eps_sweep(&circle_all, &EPS_FACTORS));
    md += &sincos_floor(&circle, repeats)?;
    md += &format!(
        "\nGoals ({cores} cores):\n\n| task | measured | goal |\n|---|---|---|\n| `synseek run all` (every built-in scenario, recordings written; a fresh process) | {child_secs:.2} s | <= 1 s |\n| Monte Carlo, 1000 circle states, hybrid and nonhybrid | {mc:.2} s | <= 1.0 s |\n| circle eps-sweep, factors 1 to 1/8 | {eps:.2} s | <= 3 s |\n| peak memory of `run all` | {:.0} MB | <= 200 MB |\n",
        peak_kb as f64 / 1024.0
    );
    Ok(md)
}

/// The paper's circle, sphere and SO(3) typed in their scenario files (`example = "custom"`:
/// expressions evaluated by `math::expression`, the catalogue's manifold) against the built-in
/// examples (compiled Rust), one run of each controller, one thread: the typed system's cost.
fn typed(repeats: usize) -> Result<String> {
    const FILES: [(&str, &str); 3] = [
        ("circle", include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/assets/scenarios/custom-circle.toml"))),
        ("sphere", include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/assets/scenarios/custom-sphere.toml"))),
        ("so3", include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/assets/scenarios/custom-so3.toml"))),
    ];
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build()?;
    let mut md = String::from(
        "\nSystems typed in the scenario file (`assets/scenarios/custom-*.toml`: the same systems as expressions and from the catalogue) against the built-in examples, one run, one thread:\n\n| scenario | controller | built-in ms | typed ms | typed / built-in (goal <= 3) |\n|---|---|---|---|---|\n",
    );
    for (name, text) in FILES {
        let builtin = scenario::prepare(scenario::load(Some(name), None, &[])?)?;
        let typed = scenario::prepare(scenario::Registry::builtin().load_text(text, &[])?)?;
        for &law in &builtin.config.controllers {
            stop_if_asked()?;
            let (a, _) = one.install(|| fastest(repeats, || builtin.run(law)));
            let (b, _) = one.install(|| fastest(repeats, || typed.run(law)));
            md += &format!("| {name} | {law} | {:.2} | {:.2} | {:.2} |\n", a * 1e3, b * 1e3, b / a);
        }
    }
    Ok(md)
}

/// The paper's five examples' Monte Carlo studies (their oscillatory laws, the ones lanes take;
/// `STATES` states, one thread) with each run alone and in the CPU's lanes: solver steps per
/// second per core, and lanes over alone.
fn lanes(repeats: usize) -> Result<String> {
    const STATES: usize = 64;
    let auto = LaneChoice::auto();
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build()?;
    let mut md = format!(
        "\nEnsembles in SIMD lanes: each example's Monte Carlo study of {STATES} states (its oscillatory laws), one thread, each run alone (the scalar solver) and {} runs at a time in lanes ({}, chosen at run time); steps per second per core:\n\n| scenario | laws | steps | alone steps/s | lanes steps/s | lanes / alone |\n|---|---|---|---|---|---|\n",
        auto.width,
        crate::math::lanes::isa::effective(auto.width, auto.isa).name()
    );
    for name in ["circle", "sphere", "so3", "holonomic", "nonholonomic"] {
        stop_if_asked()?;
        let loaded = scenario::load(Some(name), None, &[])?;
        let laws: Vec<String> = loaded.config.controllers.iter().filter(|l| l.is_oscillatory()).map(|l| format!("\"{}\"", l.name())).collect();
        let source = scenario::load(Some(name), None, &[format!("controllers=[{}]", laws.join(", "))])?;
        let has_lanes = scenario::prepare(source.clone())?.example.has_lanes();
        let study = |lanes: LaneChoice| one.install(|| fastest(repeats.min(3), || monte_carlo_in(&source, STATES, Shard::WHOLE, lanes, &|| ())));
        let (alone, mc) = study(LaneChoice::scalar());
        let steps: u64 = mc?.runs.iter().map(|r| r.steps).sum();
        let (together, again) = study(auto);
        again?;
        let note = if has_lanes { "" } else { " (no lane model: alone)" };
        md += &format!("| {name} | {} | {steps} | {:.2e} | {:.2e} | {:.2}{note} |\n", laws.join(", ").replace('"', ""), steps as f64 / alone, steps as f64 / together, alone / together);
    }
    // The eps-sweep over seeds: a factor's ES runs of the seeds in one ensemble.
    const SEEDS: u64 = 16;
    let seeds: Vec<u64> = (1..=SEEDS).collect();
    let circle = scenario::load(Some("circle"), None, &[])?;
    let sweep = |lanes: LaneChoice| one.install(|| fastest(repeats.min(2), || crate::app::sweep::eps_seeds::eps_sweep_seeds_in(&circle, &EPS_FACTORS, &seeds, lanes, &|| ())));
    let (alone, a) = sweep(LaneChoice::scalar());
    let (together, b) = sweep(auto);
    stop_if_asked()?;
    if a? != b? {
        anyhow::bail!("the eps-sweep over seeds differs in lanes from its runs alone");
    }
    md += &format!(
        "\nThe circle's eps-sweep over {SEEDS} seeds (`sweep eps circle --seeds 1..{SEEDS}`, factors 1 to 1/8, hybrid in lanes and averaged alone), one thread: each run alone {alone:.2} s, in lanes {together:.2} s ({:.2} times faster; the same result).\n",
        alone / together
    );
    // The noise sweep: a cell's runs (one δ and level) in one ensemble.
    let request =
        crate::app::sweep::noise::NoiseRequest { levels: vec![0.0, 0.02, 0.05, 0.1], deltas: vec![0.25, 0.05, 0.001], runs: 16, kind: crate::math::uncertainty::noise::NoiseKind::Uniform, hold: None };
    let noise = |lanes: LaneChoice| one.install(|| fastest(repeats.min(2), || crate::app::sweep::noise::noise_sweep_in(&circle, &request, lanes, &|| ())));
    let (alone, a) = noise(LaneChoice::scalar());
    let (together, b) = noise(auto);
    stop_if_asked()?;
    if a?.0 != b?.0 {
        anyhow::bail!("the noise sweep differs in lanes from its runs alone");
    }
    md += &format!(
        "The circle's noise sweep (`sweep noise circle --runs 16`: 4 levels, 3 deltas, uniform noise held one sample period), one thread: each run alone {alone:.2} s, in lanes {together:.2} s ({:.2} times faster; the same result).\n",
        alone / together
    );
    Ok(md)
}

/// What one recording costs whatever its length (the stream and its threads, the blueprint, the
/// scene, the footer, the rename and fsync: a circle recording with no run in it), and what the
/// recordings of `run all` hold (bytes on disk, rows).
fn recording_costs(repeats: usize, dir: &std::path::Path) -> Result<String> {
    let p = scenario::prepare(scenario::load(Some("circle"), None, &[])?)?;
    let path = dir.join("empty.rrd");
    let options = crate::io::record::RecordOptions::default();
    let (fixed, _) = fastest(repeats.max(5), || crate::io::record::write_recording(&path, "circle", &p.scene(), &[], &options));
    let (mut files, mut bytes) = (0, 0);
    for entry in std::fs::read_dir(dir)? {
        let path = entry?.path();
        if path.extension().is_some_and(|e| e == "rrd") && path.file_name().is_some_and(|n| n != "empty.rrd") {
            files += 1;
            bytes += std::fs::metadata(&path)?.len();
        }
    }
    let _ = std::fs::remove_file(&path);
    Ok(format!(
        "Fixed cost of one recording (stream, threads, blueprint, scene, footer, fsync; no run in it): {:.2} ms; `run all` writes {files} recordings, {:.1} MB compressed.\n",
        fixed * 1e3,
        bytes as f64 / 1e6
    ))
}

/// The circle study's lower bound from sine and cosine alone: at every RK4 stage the hybrid law
/// evaluates V_q (a rotation by W/2: a sine and cosine of the state) and then the phase of (11a)
/// (a sine and cosine of κ V_q), the non-hybrid law the phase only; each needs the one before, so
/// a step costs at least (2 + 1) × 4 × the latency of one dependent `sin_cos` for the pair.
fn sincos_floor(circle: &crate::simulation::scenario::Source, repeats: usize) -> Result<String> {
    let n = 2_000_000u64;
    let (secs, x) = fastest(repeats, || {
        let mut x = 0.1f64;
        for _ in 0..n {
            let (s, c) = crate::math::lanes::trig::sin_cos(std::hint::black_box(x));
            x = 0.5 + 0.4 * s * c;
        }
        x
    });
    std::hint::black_box(x);
    let latency = secs / n as f64;
    let (libm, y) = fastest(repeats, || {
        let mut x = 0.1f64;
        for _ in 0..n {
            let (s, c) = std::hint::black_box(x).sin_cos();
            x = 0.5 + 0.4 * s * c;
        }
        x
    });
    std::hint::black_box(y);
    let p = scenario::prepare(circle.clone())?;
    let steps = p.run(crate::math::controller::Law::Hybrid).trace.steps as f64;
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get()) as f64;
    let floor = 1000.0 * steps * 4.0 * 3.0 * latency / cores;
    Ok(format!(
        "\nA dependent `sin_cos` takes {:.1} ns here (`lanes::trig`, the one both paths use; libm's {:.1} ns). The circle's hybrid law needs two in a row per RK4 stage and the non-hybrid law one, so 1000 states of {steps:.0} steps cost at least {floor:.2} s on {cores} cores in sine and cosine alone, one run at a time; lanes take them {} at once.\n",
        latency * 1e9,
        libm / n as f64 * 1e9,
        LaneChoice::auto().width
    ))
}

/// The benchmark's scratch folder, removed when dropped (and by a second signal).
fn tempfile_dir() -> Result<crate::simulation::interrupt::TemporaryFile> {
    let dir = crate::simulation::interrupt::TemporaryFile::new(std::env::temp_dir().join(format!("synseek-bench-{}", std::process::id())));
    std::fs::create_dir_all(dir.path())?;
    Ok(dir)
}
