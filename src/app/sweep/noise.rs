//! `synseek sweep noise`: the hysteresis of the q-logic under measurement noise (the Corollary
//! "Robustness", perturbations d_1, d_2, d_4; `uncertainty::noise`). For each δ and each noise
//! level b (the budget of both the logic point and the measured point), N runs of the hybrid law
//! from the scenario's initial state, run i with its own seed (θ schedule and noise), report the
//! success rate with its 95% Wilson interval, the q-jumps per run and per second (median and 90th
//! percentile) and the abnormal terminations (the Zeno guard among them).
//!
//! The hypothesis, from the theory of hysteresis: a jump needs μ(p̃_L, q) >= δ, and right after a
//! jump μ(p̃_L, q⁺) = 0, so a second jump within one held interval is impossible and between
//! intervals it needs μ to rise by δ, which noise alone can do only if its budget is of the order
//! of δ / L, L a Lipschitz constant of μ (with respect to the example's distance). Noise well
//! below δ / L should not make the logic chatter; as δ -> 0 the jump count should grow sharply
//! with the noise. The sweep reports an estimate of L (the largest difference quotient of μ over
//! pairs of nearby points along the runs of the first cell) so that b can be read against δ / L.
//!
//! Run (δ, b, i) is a pure function of the scenario, δ, b, the study's seed and i, so the result
//! does not depend on the thread count.

use std::collections::BTreeMap;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::monte_carlo::run_seed;
use super::stats::{quantile, wilson};
use super::variant;
use crate::error::InputError;
use crate::math::controller::Law;
use crate::math::uncertainty::noise::{NoiseConfig, NoiseKind};
use crate::simulation::lanes::LaneChoice;
use crate::simulation::scenario::{Prepared, Source};
use crate::simulation::summary::summarize;
use crate::simulation::trace::{EventKind, Trace};
use crate::simulation::{RunSettings, Runnable};

/// One run of the sweep.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct NoiseRun {
    /// δ of the q-logic (19).
    pub delta: f64,
    /// The noise level: the budget of the logic point and of the measured point.
    pub level: f64,
    /// The run i of the cell (0-based).
    pub index: usize,
    /// The seed (of the run: its θ schedule and noise; of a study: its first run).
    pub seed: u64,
    /// Whether the run succeeded (the summary's rule).
    pub success: bool,
    /// The summary's final distance.
    pub final_distance: f64,
    /// Jumps of q in the run.
    pub q_jumps: usize,
    /// q-jumps per second of the run's duration.
    pub jumps_per_second: f64,
    /// Why the run stopped.
    pub termination: String,
}

/// The statistics of one (δ, level) cell.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct NoiseCell {
    /// δ of the q-logic (19).
    pub delta: f64,
    /// The noise level: the budget of the logic point and of the measured point.
    pub level: f64,
    /// The runs (of a cell: their number; of the study: every run; of a request: runs per cell).
    pub runs: usize,
    /// Successful runs.
    pub successes: usize,
    /// successes / runs.
    pub success_rate: f64,
    /// 95% Wilson score interval of the success rate.
    pub wilson_95: (f64, f64),
    /// Median q-jumps per run.
    pub jumps_median: f64,
    /// 90th percentile of the q-jumps per run.
    pub jumps_p90: f64,
    /// Median q-jumps per second.
    pub jumps_per_second_median: f64,
    /// 90th percentile of the q-jumps per second.
    pub jumps_per_second_p90: f64,
    /// Terminations other than "time reached", with their counts (the Zeno guard is "zeno").
    pub abnormal: BTreeMap<String, usize>,
}

/// The study, `<out>/<scenario>.noise-sweep.json`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct NoiseSweep {
    /// The scenario's name.
    pub scenario: String,
    /// The seed (of the run: its θ schedule and noise; of a study: its first run).
    pub seed: u64,
    /// The law of the runs (hybrid).
    pub controller: String,
    /// `uniform` or `adversarial`.
    pub kind: String,
    /// Seconds each displacement is held.
    pub hold: f64,
    /// The horizon of each run (s).
    pub t_end: f64,
    /// The success tolerance of the scenario.
    pub tolerance: f64,
    /// The δ of the sweep.
    pub deltas: Vec<f64>,
    /// The noise levels of the sweep.
    pub levels: Vec<f64>,
    /// An estimate of the Lipschitz constant L of μ(·, q) along the runs (see the module doc).
    pub lipschitz_estimate: f64,
    /// One cell per (δ, level), δ major.
    pub cells: Vec<NoiseCell>,
    /// The runs (of a cell: their number; of the study: every run; of a request: runs per cell).
    pub runs: Vec<NoiseRun>,
}

/// What the sweep asks for.
#[derive(Debug, Clone)]
pub struct NoiseRequest {
    /// The noise levels of the sweep.
    pub levels: Vec<f64>,
    /// The δ of the sweep.
    pub deltas: Vec<f64>,
    /// The runs (of a cell: their number; of the study: every run; of a request: runs per cell).
    pub runs: usize,
    /// `uniform` or `adversarial`.
    pub kind: NoiseKind,
    /// Seconds each displacement is held.
    pub hold: Option<f64>,
}

/// `uniform` or `adversarial`, as `--kind` spells them (the Python front's `kind=` too).
pub fn parse_kind(text: &str) -> Result<NoiseKind, InputError> {
    NoiseKind::parse(text).ok_or_else(|| InputError::new("--kind", format!("must be `uniform` or `adversarial`, got `{text}`")))
}

/// The most runs per (δ, level) cell of a noise sweep.
pub const MAX_CELL_RUNS: usize = 1_000_000;

/// The most runs of a whole noise sweep (cells × runs per cell): each keeps a row of about 100
/// bytes in memory and in the JSON, so the largest sweep holds about 100 MB.
pub const MAX_SWEEP_RUNS: usize = 1_000_000;

/// Checks the request's lists and counts before anything is prepared: each refusal names its flag.
pub fn check_request(req: &NoiseRequest) -> Result<(), InputError> {
    if req.runs == 0 || req.runs > MAX_CELL_RUNS {
        return Err(InputError::new("--runs", format!("must be in 1..={MAX_CELL_RUNS} runs per (delta, level), got {}", req.runs)));
    }
    crate::app::sweep::check_list("--levels", &req.levels, "noise levels", |l| l >= 0.0, "finite and >= 0")?;
    crate::app::sweep::check_list("--deltas", &req.deltas, "deltas", |d| d > 0.0, "finite and > 0")?;
    let total = req.levels.len().saturating_mul(req.deltas.len()).saturating_mul(req.runs);
    if total > MAX_SWEEP_RUNS {
        return Err(InputError::new(
            "--runs",
            format!(
                "{} levels × {} deltas × {} runs is {total} runs; a sweep holds at most {MAX_SWEEP_RUNS} (a row each in memory and in its JSON): fewer runs per cell, or several sweeps",
                req.levels.len(),
                req.deltas.len(),
                req.runs
            ),
        ));
    }
    if let Some(h) = req.hold
        && !(h.is_finite() && h > 0.0)
    {
        return Err(InputError::new("--hold", format!("must be a finite number of seconds > 0, got {}", crate::simulation::checks::num(h))));
    }
    Ok(())
}

/// The sweep's result, and the hybrid trace of run 0 at the largest level for each δ (for the
/// recording).
pub fn noise_sweep(source: &Source, req: &NoiseRequest) -> Result<(NoiseSweep, Vec<Trace>), InputError> {
    noise_sweep_with(source, req, &|| {})
}

/// [`noise_sweep`], calling `progress` after each of its `deltas × levels × runs` runs.
pub fn noise_sweep_with(source: &Source, req: &NoiseRequest, progress: &(dyn Fn() + Sync)) -> Result<(NoiseSweep, Vec<Trace>), InputError> {
    noise_sweep_in(source, req, LaneChoice::auto(), progress)
}

/// [`noise_sweep_with`] in `lanes`: a cell's runs (one δ and level, their seeds differing) are
/// stepped together in SIMD lanes where the example displaces in lanes (`simulation::lanes`);
/// the result is the same for any lanes. A run's scenario is prepared only when its ensemble
/// runs (each holds the whole scenario, a few kilobytes), so memory does not grow with the runs
/// beyond their result rows.
pub fn noise_sweep_in(source: &Source, req: &NoiseRequest, lanes: LaneChoice, progress: &(dyn Fn() + Sync)) -> Result<(NoiseSweep, Vec<Trace>), InputError> {
    check_request(req)?;
    let seed = source.config.seed;
    let top = req.levels.iter().copied().fold(f64::MIN, f64::max);
    let cells: Vec<(f64, f64)> = req.deltas.iter().flat_map(|&d| req.levels.iter().map(move |&l| (d, l))).collect();
    let run_of = |(delta, level): (f64, f64), i: usize| {
        variant(source, |c| {
            c.delta = delta;
            c.seed = run_seed(seed, i);
            c.controllers = vec![Law::Hybrid];
            c.noise = Some(NoiseConfig { kind: req.kind, logic: level, measurement: level, hold: req.hold.or(c.noise.as_ref().and_then(|n| n.hold)) });
        })
        .map_err(|e| {
            // A hold the step does not divide is --hold's, whatever the cell.
            if e.context.ends_with("noise.hold") && req.hold.is_some() {
                InputError::new("--hold", e.message)
            } else {
                InputError::new(format!("--deltas {delta} / --levels {level}: {}", e.context), e.message)
            }
        })
    };
    // Every cell checked first (δ in the family's range, the hold a multiple of the step): a
    // cell's runs differ only in their seeds.
    let first: Vec<Prepared> = cells.iter().map(|&cell| run_of(cell, 0)).collect::<Result<_, _>>()?;
    let hold = first[0].settings.noise.as_ref().map_or(1.0 / source.config.solver.samples_per_second, |n| n.hold);
    // Ensembles of one cell's runs, `lanes.width` at most, in cell order.
    let width = lanes.width.max(1);
    let ensembles: Vec<(usize, std::ops::Range<usize>)> = (0..cells.len()).flat_map(|c| (0..req.runs).step_by(width).map(move |a| (c, a..(a + width).min(req.runs)))).collect();
    let outputs: Vec<Vec<(NoiseRun, Option<Trace>)>> = ensembles
        .par_iter()
        .map(|(c, range)| {
            let (delta, level) = cells[*c];
            let prepared: Vec<Prepared> = range.clone().map(|i| run_of(cells[*c], i)).collect::<Result<_, _>>()?;
            let runs: Vec<(&dyn Runnable, &RunSettings)> = prepared.iter().map(|p| (p.example.as_ref(), &p.settings)).collect();
            let outs = prepared[0].example.run_many(Law::Hybrid, &runs, lanes);
            Ok(range
                .clone()
                .zip(prepared.iter().zip(outs))
                .map(|(i, (p, out))| {
                    let r = summarize(&out.trace, p.config.t_end, p.config.tolerance, out.wall_seconds);
                    let duration = out.trace.t.last().copied().unwrap_or(0.0);
                    let q_jumps = out.trace.events.iter().filter(|e| matches!(e.kind, EventKind::QJump { .. })).count();
                    let run = NoiseRun {
                        delta,
                        level,
                        index: i,
                        seed: p.config.seed,
                        success: r.success,
                        final_distance: r.final_distance,
                        q_jumps,
                        jumps_per_second: if duration > 0.0 { q_jumps as f64 / duration } else { 0.0 },
                        termination: r.termination,
                    };
                    let keep = (i == 0 && level == top).then(|| {
                        let mut t = out.trace;
                        t.controller = format!("delta-{}", format!("{delta}").replace('.', "_"));
                        t
                    });
                    progress();
                    (run, keep)
                })
                .collect())
        })
        .collect::<Result<_, InputError>>()?;
    let lipschitz_estimate = lipschitz(&first[0]);
    let (runs, traces): (Vec<NoiseRun>, Vec<Option<Trace>>) = outputs.into_iter().flatten().unzip();
    let cells = cells.iter().map(|&(delta, level)| cell(delta, level, &runs)).collect();
    let sweep = NoiseSweep {
        scenario: source.config.name.clone(),
        seed,
        controller: Law::Hybrid.name().into(),
        kind: req.kind.name().into(),
        hold,
        t_end: source.config.t_end,
        tolerance: source.config.tolerance,
        deltas: req.deltas.clone(),
        levels: req.levels.clone(),
        lipschitz_estimate,
        cells,
        runs,
    };
    Ok((sweep, traces.into_iter().flatten().collect()))
}

fn cell(delta: f64, level: f64, runs: &[NoiseRun]) -> NoiseCell {
    let mine: Vec<&NoiseRun> = runs.iter().filter(|r| r.delta == delta && r.level == level).collect();
    let successes = mine.iter().filter(|r| r.success).count();
    let jumps: Vec<f64> = mine.iter().map(|r| r.q_jumps as f64).collect();
    let rates: Vec<f64> = mine.iter().map(|r| r.jumps_per_second).collect();
    let mut abnormal = BTreeMap::new();
    for r in mine.iter().filter(|r| r.termination != "time reached") {
        *abnormal.entry(r.termination.clone()).or_insert(0) += 1;
    }
    NoiseCell {
        delta,
        level,
        runs: mine.len(),
        successes,
        success_rate: successes as f64 / mine.len().max(1) as f64,
        wilson_95: wilson(successes, mine.len()),
        jumps_median: quantile(&jumps, 0.5).unwrap_or(0.0),
        jumps_p90: quantile(&jumps, 0.9).unwrap_or(0.0),
        jumps_per_second_median: quantile(&rates, 0.5).unwrap_or(0.0),
        jumps_per_second_p90: quantile(&rates, 0.9).unwrap_or(0.0),
        abnormal,
    }
}

/// L of μ(·, q), estimated along a noiseless hybrid run of `p`'s scenario (see `Runnable::mu_lipschitz`).
fn lipschitz(p: &Prepared) -> f64 {
    let mut quiet = p.clone();
    quiet.settings.noise = None;
    let trace = quiet.run(Law::Hybrid).trace;
    p.example.mu_lipschitz(&trace)
}

/// One CSV row per cell.
pub fn csv(s: &NoiseSweep) -> String {
    let mut out = String::from("delta,level,runs,successes,success_rate,wilson_low,wilson_high,jumps_median,jumps_p90,jumps_per_second_median,jumps_per_second_p90,abnormal\n");
    for c in &s.cells {
        let abnormal: Vec<String> = c.abnormal.iter().map(|(k, v)| format!("{k}: {v}")).collect();
        out += &format!(
            "{},{},{},{},{:.4},{:.4},{:.4},{},{},{:.4},{:.4},\"{}\"\n",
            c.delta,
            c.level,
            c.runs,
            c.successes,
            c.success_rate,
            c.wilson_95.0,
            c.wilson_95.1,
            c.jumps_median,
            c.jumps_p90,
            c.jumps_per_second_median,
            c.jumps_per_second_p90,
            abnormal.join("; ")
        );
    }
    out
}

/// One row per cell as an Arrow batch: the columns of [`csv`], in its order, at full precision.
pub fn cells_batch(s: &NoiseSweep) -> crate::io::export::arrow::RecordBatch {
    let c = &s.cells;
    crate::io::export::arrow::Columns::default()
        .f64("delta", c.iter().map(|c| c.delta))
        .f64("level", c.iter().map(|c| c.level))
        .u64("runs", c.iter().map(|c| c.runs as u64))
        .u64("successes", c.iter().map(|c| c.successes as u64))
        .f64("success_rate", c.iter().map(|c| c.success_rate))
        .f64("wilson_low", c.iter().map(|c| c.wilson_95.0))
        .f64("wilson_high", c.iter().map(|c| c.wilson_95.1))
        .f64("jumps_median", c.iter().map(|c| c.jumps_median))
        .f64("jumps_p90", c.iter().map(|c| c.jumps_p90))
        .f64("jumps_per_second_median", c.iter().map(|c| c.jumps_per_second_median))
        .f64("jumps_per_second_p90", c.iter().map(|c| c.jumps_per_second_p90))
        .str("abnormal", c.iter().map(|c| c.abnormal.iter().map(|(k, v)| format!("{k}: {v}")).collect::<Vec<_>>().join("; ")))
        .finish([("synseek.scenario".into(), s.scenario.clone()), ("synseek.seed".into(), s.seed.to_string())].into())
}

/// One row per run as an Arrow batch (the JSON's `runs`).
pub fn runs_batch(s: &NoiseSweep) -> crate::io::export::arrow::RecordBatch {
    let r = &s.runs;
    crate::io::export::arrow::Columns::default()
        .f64("delta", r.iter().map(|r| r.delta))
        .f64("level", r.iter().map(|r| r.level))
        .u64("index", r.iter().map(|r| r.index as u64))
        .u64("seed", r.iter().map(|r| r.seed))
        .bool("success", r.iter().map(|r| r.success))
        .f64("final_distance", r.iter().map(|r| r.final_distance))
        .u64("q_jumps", r.iter().map(|r| r.q_jumps as u64))
        .f64("jumps_per_second", r.iter().map(|r| r.jumps_per_second))
        .str("termination", r.iter().map(|r| &r.termination))
        .finish([("synseek.scenario".into(), s.scenario.clone()), ("synseek.seed".into(), s.seed.to_string())].into())
}

/// The table printed by `sweep noise` (Markdown, so that it can go into the README as it is).
pub fn table(s: &NoiseSweep) -> String {
    let mut out = format!(
        "noise sweep {} ({} noise held {} s, {} runs per cell of the {} law, seeds from {}, t_end {} s; L of mu estimated {:.2})\n\n| delta | noise level | delta / L | success | 95% Wilson | q-jumps median | q-jumps p90 | jumps/s median | jumps/s p90 | abnormal |\n|---|---|---|---|---|---|---|---|---|---|\n",
        s.scenario,
        s.kind,
        s.hold,
        s.cells.first().map_or(0, |c| c.runs),
        s.controller,
        s.seed,
        s.t_end,
        s.lipschitz_estimate
    );
    for c in &s.cells {
        let abnormal = if c.abnormal.is_empty() { "-".to_string() } else { c.abnormal.iter().map(|(k, v)| format!("{k}: {v}")).collect::<Vec<_>>().join(", ") };
        out += &format!(
            "| {} | {} | {:.4} | {}/{} | [{:.2}, {:.2}] | {} | {:.1} | {:.3} | {:.3} | {} |\n",
            c.delta,
            c.level,
            c.delta / s.lipschitz_estimate,
            c.successes,
            c.runs,
            c.wilson_95.0,
            c.wilson_95.1,
            c.jumps_median,
            c.jumps_p90,
            c.jumps_per_second_median,
            c.jumps_per_second_p90,
            abnormal
        );
    }
    out
}

/// The REPORT.md section of the noise sweeps found under `<out>/noise/<kind>/` (written there by
/// the commands it shows; the report does not run them, they take a minute or more each).
pub fn report_section(out: &std::path::Path) -> String {
    let mut md = String::new();
    for kind in ["uniform", "adversarial"] {
        let dir = out.join("noise").join(kind);
        let Ok(entries) = std::fs::read_dir(&dir) else { continue };
        let mut files: Vec<_> = entries.filter_map(|e| e.ok()).map(|e| e.path()).filter(|p| p.to_string_lossy().ends_with(".noise-sweep.json")).collect();
        files.sort();
        for f in files {
            let Some(s) = std::fs::read_to_string(&f).ok().and_then(|t| serde_json::from_str::<NoiseSweep>(&t).ok()) else { continue };
            if md.is_empty() {
                md += "## Measurement noise: the hysteresis of the q-logic\n\nThe sweeps below are read from `noise/<kind>/`; each was written by the command above its table. A q-jump needs mu(p~_L, q) >= delta and right after it mu(p~_L, q+) = 0, so with the noise held over an interval a second jump needs the next interval's logic point to raise mu by delta: impossible unless the noise level b reaches delta / (2 L) (the logic point moves by at most 2b between intervals, L a Lipschitz constant of mu). `delta / L` is in each table.\n\n";
            }
            let levels: Vec<String> = s.levels.iter().map(|v| v.to_string()).collect();
            let deltas: Vec<String> = s.deltas.iter().map(|v| v.to_string()).collect();
            md += &format!(
                "`synseek sweep noise {} --kind {} --levels {} --deltas {} --runs {} --out docs/noise/{}`\n\n{}\n![{} {}](noise/{}/{}.noise-sweep.svg)\n\n",
                s.scenario,
                s.kind,
                levels.join(","),
                deltas.join(","),
                s.cells.first().map_or(0, |c| c.runs),
                s.kind,
                table(&s),
                s.scenario,
                s.kind,
                s.kind,
                s.scenario
            );
        }
    }
    md
}
