//! `synseek bench`: the speed figures of the README, each a ratio or rate measured in one run.
//!
//! - solver overhead: `hybrid::simulate` on a closed loop against a plain fixed-step RK4 loop over
//!   the same vector field, step and horizon, written here (no guards, no event location, no
//!   observer); the θ index is advanced at the switch times, as the solver does.
//! - recording overhead: `run all` writing recordings against `--no-record`.
//! - throughput: solver steps per second for each scenario and controller, one thread.
//! - the goals: `run all` wall time, a Monte Carlo study of 1000 circle states (hybrid and
//!   nonhybrid), the circle eps-sweep down to 1/8, and the peak memory of `run all`.
//!
//! Every figure is the minimum over `repeats` runs (the least disturbed by the rest of the
//! machine).

use std::time::Instant;

use anyhow::Result;

use crate::controller::Law;
use crate::run::RunRequest;
use crate::scenario::{self, Prepared, Selection};
use crate::simulation::reference::{Overhead, fastest};

fn overhead(p: &Prepared, law: Law, repeats: usize) -> Overhead {
    p.example.solver_overhead(law, &p.settings, repeats)
}

/// The peak resident memory of a child process running `synseek run all` (kilobytes).
fn peak_memory_of_run_all(out: &std::path::Path) -> Result<(f64, i64)> {
    let exe = std::env::current_exe()?;
    let start = Instant::now();
    let status = std::process::Command::new(exe).args(["run", "all", "--out"]).arg(out).stdout(std::process::Stdio::null()).status()?;
    let secs = start.elapsed().as_secs_f64();
    anyhow::ensure!(status.success(), "run all failed: {status}");
    // SAFETY: getrusage only writes into the struct we pass.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    unsafe { libc::getrusage(libc::RUSAGE_CHILDREN, &mut usage) };
    Ok((secs, usage.ru_maxrss))
}

/// Runs the benchmarks; returns the Markdown the README's "Performance" section shows.
pub fn bench(repeats: usize) -> Result<String> {
    let mut md = String::new();
    let machine = std::fs::read_to_string("/proc/cpuinfo").ok().and_then(|c| c.lines().find(|l| l.starts_with("model name")).map(|l| l.split(':').nth(1).unwrap_or("").trim().to_string())).unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    md += &format!("Measured by `synseek bench --readme README.md` (release build, {cores} cores, {machine}); each figure is the fastest of {repeats} runs.\n\n");

    md += "Solver overhead: `hybrid::simulate` (guards, jump location, scheduled switches) against a plain fixed-step RK4 loop over the same vector field and step, hybrid law, one thread:\n\n| scenario | solver steps | plain steps | solver ms | plain ms | ratio (goal <= 1.3) |\n|---|---|---|---|---|---|\n";
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build()?;
    for name in ["circle", "so3"] {
        let p = scenario::prepare(scenario::load(Some(name), None, &[])?)?;
        let Overhead { solver_seconds: s, plain_seconds: pl, solver_steps: ss, plain_steps: ps } = pool.install(|| overhead(&p, Law::Hybrid, repeats));
        md += &format!("| {name} | {ss} | {ps} | {:.2} | {:.2} | {:.2} |\n", s * 1e3, pl * 1e3, s / pl);
    }

    md += "\nThroughput, one thread (solver steps per second, recording samples included):\n\n| scenario | controller | steps | ms | steps/s |\n|---|---|---|---|---|\n";
    for name in scenario::builtin_names() {
        let p = scenario::prepare(scenario::load(Some(name), None, &[])?)?;
        for &law in &p.config.controllers {
            let (secs, out) = pool.install(|| fastest(repeats, || p.run(law)));
            md += &format!("| {name} | {law} | {} | {:.2} | {:.2e} |\n", out.trace.steps, secs * 1e3, out.trace.steps as f64 / secs);
        }
    }

    let dir = tempfile_dir()?;
    let args = |record: bool| RunRequest { record, ..RunRequest::new(Selection::builtin("all"), dir.clone()) };
    let (with, _) = fastest(repeats, || crate::run::run(&args(true)).map(|_| ()));
    let (without, _) = fastest(repeats, || crate::run::run(&args(false)).map(|_| ()));
    md += &format!("\nRecording overhead: `run all` in-process with recordings {:.1} ms, with `--no-record` {:.1} ms: ratio {:.2} (goal <= 1.25).\n", with * 1e3, without * 1e3, with / without);

    let (child_secs, peak_kb) = peak_memory_of_run_all(&dir)?;
    let circle = scenario::load(Some("circle"), None, &["controllers=[\"hybrid\", \"nonhybrid\"]".to_string()])?;
    let (mc, _) = fastest(repeats, || crate::sweep::monte_carlo::monte_carlo(&circle, 1000, crate::sweep::monte_carlo::Shard::WHOLE, &|| ()));
    let circle_all = scenario::load(Some("circle"), None, &[])?;
    let (eps, _) = fastest(repeats, || crate::sweep::eps::eps_sweep(&circle_all, &[1.0, 0.5, 0.25, 0.125]));
    md += &format!(
        "\nGoals ({cores} cores):\n\n| task | measured | goal |\n|---|---|---|\n| `synseek run all` (five scenarios, recordings written; a fresh process) | {child_secs:.2} s | <= 1 s |\n| Monte Carlo, 1000 circle states, hybrid and nonhybrid | {mc:.2} s | <= 5 s |\n| circle eps-sweep, factors 1 to 1/8 | {eps:.2} s | <= 3 s |\n| peak memory of `run all` | {:.0} MB | <= 200 MB |\n",
        peak_kb as f64 / 1024.0
    );
    let _ = std::fs::remove_dir_all(&dir);
    Ok(md)
}

fn tempfile_dir() -> Result<std::path::PathBuf> {
    let dir = std::env::temp_dir().join(format!("synseek-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir)?;
    Ok(dir)
}
