//! `synseek sweep monte-carlo`: global practical stability checked by sampling. N initial states
//! are drawn uniformly (Haar measure on the manifold; a random q(0)), or from the scenario's
//! `[start]` distribution (a ball, a file: `sweep::starts`), each with its own seeded θ schedule,
//! and every controller of the scenario runs from each with the perturbation on.
//!
//! Unless `--controllers` names the set, the command adds `fixed-mode` (the law (11) on V_{q0}
//! without the q-logic) to the scenario's controllers ([`with_ablation`]): the ablation that tells what the switching adds. Each
//! controller's summary counts its q-jumps per run (median, 90th percentile, share that jumped).
//!
//! Run i is a pure function of (scenario, seed, i): runs are computed in parallel, collected in
//! index order, and a study split into shards (`--shard K/N`) merges back to the same result.

use std::collections::BTreeMap;
use std::sync::Arc;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::starts::Starts;
use super::stats::{quantile, wilson};
use super::variant;
use crate::error::InputError;
use crate::example::Initial;
use crate::math::controller::Law;
use crate::math::uncertainty::Rng;
use crate::simulation::lanes::LaneChoice;
use crate::simulation::scenario::{Prepared, Source};
use crate::simulation::summary::summarize;
use crate::simulation::{RunSettings, Runnable};

/// One (initial state, controller) run.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct McRun {
    /// The index i of the initial state (0-based).
    pub index: usize,
    /// Seed of this initial state's θ schedule and draw.
    pub seed: u64,
    /// q(0).
    pub q0: usize,
    /// p(0) as the scenario file writes it (shared by the rows of one state: a study of 100,000
    /// states holds 200,000 rows).
    pub p0: Arc<[f64]>,
    /// The controller's name (one allocation for all its rows, see [`Names`]).
    pub controller: Arc<str>,
    /// The run's verdict (see `summary`).
    pub success: bool,
    /// Mean distance over the last 10% of the horizon.
    pub final_distance: f64,
    /// The first time after which the run stays within the tolerance.
    pub time_to_target: Option<f64>,
    /// The smallest clearance (vehicles).
    pub min_clearance: Option<f64>,
    /// Why the run stopped (one allocation per distinct reason, see [`Names`]).
    pub termination: Arc<str>,
    /// Solver steps.
    pub steps: u64,
    /// Jumps of the logic mode q in this run.
    #[serde(default)]
    pub q_jumps: usize,
    /// Where the example draws the initial state (its display projection), for the study's
    /// recording; not part of the result files.
    #[serde(skip)]
    pub start: [f32; 3],
}

impl McRun {
    /// The row of run `index` (its θ seed, q(0) and p(0), its `start` as displayed) from its
    /// summary, the names held once in `names`.
    #[allow(clippy::too_many_arguments)]
    pub fn of(index: usize, seed: u64, q0: usize, p0: Arc<[f64]>, start: [f32; 3], r: &crate::simulation::summary::RunSummary, names: &Names) -> McRun {
        McRun {
            index,
            seed,
            q0,
            p0,
            controller: names.get(&r.controller),
            success: r.success,
            final_distance: r.final_distance,
            time_to_target: r.time_to_target,
            min_clearance: r.min_clearance,
            termination: names.get(&r.termination),
            steps: r.steps,
            q_jumps: r.q_jumps,
            start,
        }
    }
}

/// The names that the rows of a study share, each held once: the controllers' and the
/// terminations' (a few distinct reasons over any number of runs).
#[derive(Default)]
pub struct Names(std::sync::Mutex<std::collections::HashSet<Arc<str>>>);

impl Names {
    /// The one copy of `name`.
    pub fn get(&self, name: &str) -> Arc<str> {
        let mut set = self.0.lock().unwrap_or_else(|e| e.into_inner());
        match set.get(name) {
            Some(shared) => shared.clone(),
            None => {
                let shared: Arc<str> = name.into();
                set.insert(shared.clone());
                shared
            }
        }
    }
}

/// Per-controller statistics.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct McController {
    /// The controller's name.
    pub controller: String,
    /// Its runs.
    pub runs: usize,
    /// Its successful runs.
    pub successes: usize,
    /// successes / runs.
    pub success_rate: f64,
    /// 95% Wilson score interval of the success rate.
    pub wilson_95: (f64, f64),
    /// Median and 90th percentile of time_to_target over the runs that reach the target.
    pub median_time_to_target: Option<f64>,
    /// 90th percentile of time_to_target over the successful runs.
    pub p90_time_to_target: Option<f64>,
    /// The smallest clearance over all runs (vehicles).
    pub worst_min_clearance: Option<f64>,
    /// Terminations other than "time reached", with their counts.
    pub abnormal: BTreeMap<String, usize>,
    /// q-jumps per run: median, 90th percentile, and the share of runs with at least one.
    #[serde(default)]
    pub q_jumps_median: f64,
    #[serde(default)]
    /// The 90th percentile of the q-jumps per run.
    pub q_jumps_p90: f64,
    #[serde(default)]
    /// The share of runs with at least one q-jump.
    pub share_jumped: f64,
}

/// The study, `<out>/<scenario>.monte-carlo.json`; `runs` holds every run so shards can merge.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct MonteCarlo {
    /// The scenario's name.
    pub scenario: String,
    /// The study's seed.
    pub seed: u64,
    /// The total number of initial states of the study (all shards).
    pub initial_states: usize,
    /// Statistics per controller.
    pub controllers: Vec<McController>,
    /// Every run, by initial state and controller.
    pub runs: Vec<McRun>,
    /// Which shard of the study this is (absent for a whole or a merged study), so that
    /// `sweep merge` can name missing and duplicated shards.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<Shard>,
    /// Everything that defines the study, as dotted keys: every value of the resolved scenario
    /// (`scenario.<key>`), the number of initial states and synseek's version, so that
    /// `sweep merge` refuses parts of different studies, naming the first key that differs.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub study: BTreeMap<String, serde_json::Value>,
}

/// The fingerprint of the study of `config` with `runs` initial states (see [`MonteCarlo::study`]).
pub fn fingerprint(config: &crate::simulation::scenario::ScenarioConfig, runs: usize) -> BTreeMap<String, serde_json::Value> {
    fn flatten(prefix: &str, v: &serde_json::Value, out: &mut BTreeMap<String, serde_json::Value>) {
        match v {
            serde_json::Value::Object(map) => map.iter().for_each(|(k, v)| flatten(&format!("{prefix}.{k}"), v, out)),
            other => {
                out.insert(prefix.to_string(), other.clone());
            }
        }
    }
    let mut out = BTreeMap::new();
    flatten("scenario", &serde_json::to_value(config).unwrap_or_default(), &mut out);
    out.insert("initial_states".into(), runs.into());
    out.insert("synseek".into(), env!("CARGO_PKG_VERSION").into());
    out
}

/// Which part of a study to run: initial states i with i mod count == index - 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// K, 1-based.
    pub index: usize,
    /// N, the number of parts.
    pub count: usize,
}

impl Shard {
    /// The whole study (1/1).
    pub const WHOLE: Shard = Shard { index: 1, count: 1 };

    /// Parses `K/N` with 1 <= K <= N.
    pub fn parse(text: &str) -> Result<Shard, InputError> {
        let bad = || InputError::new("--shard", format!("expected K/N with 1 <= K <= N, got {text:?}"));
        let (k, n) = text.split_once('/').ok_or_else(bad)?;
        let (index, count): (usize, usize) = (k.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
        if index < 1 || index > count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }

    /// Refuses a split into more parts than the study has initial states: some shard would run
    /// nothing (and print a rate of 0 runs as if it had), and its merge would be all but empty.
    pub fn check(&self, runs: usize) -> Result<(), InputError> {
        if self.count > runs {
            return Err(InputError::new(
                "--shard",
                format!("{}/{} splits a study of {runs} initial state(s) into {} parts, so some parts would run nothing; split into at most {runs} parts", self.index, self.count, self.count),
            ));
        }
        Ok(())
    }

    /// How many of the initial states `0..runs` are in this shard.
    pub fn len(&self, runs: usize) -> usize {
        (runs + self.count - self.index) / self.count
    }

    /// Whether initial state `i` is in this shard.
    pub fn contains(&self, i: usize) -> bool {
        i % self.count == self.index - 1
    }
}

/// The most initial states one Monte Carlo study may have (its results are kept in memory and in
/// its JSON, a row per run); a larger study is split into shards on a cluster.
pub const MAX_RUNS: usize = 10_000_000;

/// `--runs`: in 1..=[`MAX_RUNS`].
pub fn check_runs(runs: usize) -> Result<(), InputError> {
    if runs == 0 || runs > MAX_RUNS {
        return Err(InputError::new("--runs", format!("must be in 1..={MAX_RUNS} initial states (each keeps a result row per controller), got {runs}")));
    }
    Ok(())
}

/// The seed of initial state i of a study with seed `seed` (SplitMix64's increment, so that
/// nearby studies do not share draws).
pub fn run_seed(seed: u64, i: usize) -> u64 {
    seed.wrapping_mul(0x9E37_79B9_7F4A_7C15).wrapping_add(i as u64).wrapping_add(1)
}

/// A uniform initial state for the scenario's example (its own sampler, see
/// `StudyExample::draw_initial`), then q(0) uniform on {1, ..., |Q|} ([`Starts::Uniform`]).
pub fn draw_initial(base: &Prepared, rng: &mut Rng) -> (Initial, usize) {
    Starts::Uniform.draw(base, 0, rng).expect("a uniform draw always succeeds")
}

/// The scenario with `fixed-mode` among its controllers (the command's default set).
pub fn with_ablation(source: &Source) -> Source {
    let mut s = source.clone();
    if !s.config.controllers.contains(&Law::FixedMode) {
        s.config.controllers.push(Law::FixedMode);
    }
    s
}

/// Runs `runs` initial states (those of `shard`), every controller from each; `progress` is called
/// after each initial state. Runs are stepped in the CPU's widest SIMD lanes where the example
/// has a lane model ([`monte_carlo_in`] chooses them).
pub fn monte_carlo(source: &Source, runs: usize, shard: Shard, progress: &(dyn Fn() + Sync)) -> Result<MonteCarlo, InputError> {
    monte_carlo_in(source, runs, shard, LaneChoice::auto(), progress)
}

/// [`monte_carlo`] in the given lanes (the result is the same for every choice).
pub fn monte_carlo_in(source: &Source, runs: usize, shard: Shard, lanes: LaneChoice, progress: &(dyn Fn() + Sync)) -> Result<MonteCarlo, InputError> {
    check_runs(runs)?;
    shard.check(runs)?;
    let seed = source.config.seed;
    let base = crate::simulation::scenario::prepare(source.clone())?;
    // Every initial state is drawn first (a few numbers each) and every variant is checked before
    // any run, so that a bad scenario fails first; the prepared variants are not kept, because
    // each holds the whole scenario (about 4 KB) and 100,000 of them would hold 400 MB.
    let starts = Starts::resolve(&base, source.config.start.as_ref())?;
    if let Some(rows) = starts.len()
        && runs > rows
    {
        return Err(InputError::new("--runs", format!("{runs} initial states, but the file of starts has {rows} rows")));
    }
    let draws: Vec<(usize, u64, Initial, usize)> = (0..runs)
        .filter(|i| shard.contains(*i))
        // A signal stops the set-up too (the study then writes nothing, see `study`).
        .take_while(|_| !source.stop.requested())
        .map(|i| {
            let s = run_seed(seed, i);
            let (init, q0) = starts.draw(&base, i, &mut Rng::new(s))?;
            Ok((i, s, init, q0))
        })
        .collect::<Result<_, InputError>>()?;
    let prepare = |(_, s, init, q0): &(usize, u64, Initial, usize)| {
        variant(source, |c| {
            c.set_system_vector("p0", &init.p0);
            c.q0 = *q0;
            c.seed = *s;
            if let Some(psi0) = &init.psi0 {
                c.set_system_vector("psi0", psi0);
            }
        })
    };
    draws.par_iter().try_for_each(|d| if source.stop.requested() { Ok(()) } else { prepare(d).map(drop) })?;
    // The states go in chunks of one ensemble's worth, each chunk's runs of one controller
    // stepped together in SIMD lanes (`simulation::lanes`) where the example has a lane model;
    // each run is summarised as soon as its controller's ensemble ends, so that at most one
    // ensemble's traces are held per thread.
    let chunk = lanes.width.max(1);
    let names = Names::default();
    let rows: Vec<Vec<McRun>> = draws
        .par_chunks(chunk)
        .map(|ds| {
            // After a signal the study is discarded (see `study`): the states left are not even
            // prepared, so that it stops at once rather than after preparing each of them.
            if source.stop.requested() {
                return Ok(Vec::new());
            }
            let prepared: Vec<Prepared> = ds.iter().map(prepare).collect::<Result<_, _>>()?;
            let jobs: Vec<(&dyn Runnable, &RunSettings)> = prepared.iter().map(|p| (p.example.as_ref(), &p.settings)).collect();
            let laws = &prepared[0].config.controllers;
            // by_law[law][state]
            let by_law: Vec<Vec<crate::simulation::summary::RunSummary>> = laws
                .iter()
                .map(|&law| {
                    let outputs = prepared[0].example.run_many(law, &jobs, lanes);
                    outputs.into_iter().zip(&prepared).map(|(o, p)| summarize(&o.trace, p.config.t_end, p.config.tolerance, o.wall_seconds)).collect()
                })
                .collect();
            let mut by_law: Vec<std::vec::IntoIter<_>> = by_law.into_iter().map(Vec::into_iter).collect();
            let rows: Vec<McRun> = ds
                .iter()
                .zip(&prepared)
                .flat_map(|((i, s, init, q0), p)| {
                    let start = p.example.display(&p.example.initial_state());
                    let p0: Arc<[f64]> = init.p0.as_slice().into();
                    let out: Vec<McRun> = by_law
                        .iter_mut()
                        .map(|summaries| {
                            let r = summaries.next().expect("one summary per state");
                            McRun::of(*i, *s, *q0, p0.clone(), start, &r, &names)
                        })
                        .collect();
                    progress();
                    out
                })
                .collect();
            Ok(rows)
        })
        .collect::<Result<_, InputError>>()?;
    drop(draws);
    // Flattened into a vector of the exact size, each state's rows freed as they move, so that
    // the rows are not held twice at the peak.
    let mut flat = Vec::with_capacity(rows.iter().map(Vec::len).sum());
    for r in rows {
        flat.extend(r);
    }
    let controllers: Vec<String> = source.config.controllers.iter().map(|l| l.name().to_string()).collect();
    let mut mc = summarise(&source.config.name, seed, runs, &controllers, flat);
    mc.shard = (shard != Shard::WHOLE).then_some(shard);
    mc.study = fingerprint(&source.config, runs);
    Ok(mc)
}

/// The statistics of a set of runs (also what `sweep merge` recomputes).
pub fn summarise(scenario: &str, seed: u64, initial_states: usize, controllers: &[String], mut runs: Vec<McRun>) -> MonteCarlo {
    runs.sort_by(|a, b| (a.index, controllers.iter().position(|c| **c == *a.controller)).cmp(&(b.index, controllers.iter().position(|c| **c == *b.controller))));
    let stats = controllers
        .iter()
        .map(|c| {
            let mine: Vec<&McRun> = runs.iter().filter(|r| *r.controller == **c).collect();
            let successes = mine.iter().filter(|r| r.success).count();
            let times: Vec<f64> = mine.iter().filter(|r| r.success).filter_map(|r| r.time_to_target).collect();
            let mut abnormal = BTreeMap::new();
            for r in mine.iter().filter(|r| &*r.termination != "time reached") {
                *abnormal.entry(r.termination.to_string()).or_insert(0) += 1;
            }
            let jumps: Vec<f64> = mine.iter().map(|r| r.q_jumps as f64).collect();
            McController {
                controller: c.clone(),
                runs: mine.len(),
                successes,
                success_rate: if mine.is_empty() { 0.0 } else { successes as f64 / mine.len() as f64 },
                wilson_95: wilson(successes, mine.len()),
                median_time_to_target: quantile(&times, 0.5),
                p90_time_to_target: quantile(&times, 0.9),
                worst_min_clearance: mine.iter().filter_map(|r| r.min_clearance).reduce(f64::min),
                abnormal,
                q_jumps_median: quantile(&jumps, 0.5).unwrap_or(0.0),
                q_jumps_p90: quantile(&jumps, 0.9).unwrap_or(0.0),
                share_jumped: if mine.is_empty() { 0.0 } else { mine.iter().filter(|r| r.q_jumps > 0).count() as f64 / mine.len() as f64 },
            }
        })
        .collect();
    MonteCarlo { scenario: scenario.to_string(), seed, initial_states, controllers: stats, runs, shard: None, study: BTreeMap::new() }
}

/// Merges shards of one study; refuses parts of different studies and overlapping shards.
pub fn merge(parts: &[MonteCarlo]) -> Result<MonteCarlo, InputError> {
    let Some(first) = parts.first() else {
        return Err(InputError::new("sweep merge", "give at least one file"));
    };
    let controllers: Vec<String> = first.controllers.iter().map(|c| c.controller.clone()).collect();
    let mut runs = Vec::new();
    let mut seen = std::collections::BTreeSet::new();
    let names = Names::default();
    for p in parts {
        let cs: Vec<String> = p.controllers.iter().map(|c| c.controller.clone()).collect();
        if p.scenario != first.scenario || p.seed != first.seed || p.initial_states != first.initial_states || cs != controllers {
            return Err(InputError::new(
                "sweep merge",
                format!("the parts are of different studies ({} seed {} N {} vs {} seed {} N {})", p.scenario, p.seed, p.initial_states, first.scenario, first.seed, first.initial_states),
            ));
        }
        for r in &p.runs {
            if !seen.insert((r.index, r.controller.clone())) {
                return Err(InputError::new("sweep merge", format!("run {} ({}) appears in two parts", r.index, r.controller)));
            }
            runs.push(McRun { controller: names.get(&r.controller), termination: names.get(&r.termination), ..r.clone() });
        }
    }
    let mut merged = summarise(&first.scenario, first.seed, first.initial_states, &controllers, runs);
    merged.study = first.study.clone();
    Ok(merged)
}

/// One CSV row per run.
pub fn csv(mc: &MonteCarlo) -> String {
    let mut out = Vec::new();
    write_csv(mc, &mut out).expect("writing to memory");
    String::from_utf8(out).expect("the rows are UTF-8")
}

/// [`csv`], written row by row to `w` (a large study is not held twice in memory).
pub fn write_csv(mc: &MonteCarlo, w: &mut dyn std::io::Write) -> std::io::Result<()> {
    writeln!(w, "index,seed,q0,p0,controller,success,final_distance,time_to_target,min_clearance,termination,steps,q_jumps")?;
    for r in &mc.runs {
        let p0: Vec<String> = r.p0.iter().map(|x| format!("{x:.9}")).collect();
        writeln!(
            w,
            "{},{},{},\"{}\",{},{},{:.6},{},{},{},{},{}",
            r.index,
            r.seed,
            r.q0,
            p0.join(" "),
            r.controller,
            r.success,
            r.final_distance,
            r.time_to_target.map_or(String::new(), |t| format!("{t:.4}")),
            r.min_clearance.map_or(String::new(), |c| format!("{c:.6}")),
            r.termination,
            r.steps,
            r.q_jumps
        )?;
    }
    Ok(())
}

/// One row per run as an Arrow batch: the columns of [`csv`], in its order, at full precision
/// (`p0` a list); the schema's metadata names the scenario and the seed.
pub fn batch(mc: &MonteCarlo) -> crate::io::export::arrow::RecordBatch {
    let r = &mc.runs;
    crate::io::export::arrow::Columns::default()
        .u64("index", r.iter().map(|r| r.index as u64))
        .u64("seed", r.iter().map(|r| r.seed))
        .u64("q0", r.iter().map(|r| r.q0 as u64))
        .list_f64("p0", r.iter().map(|r| &r.p0[..]))
        .str("controller", r.iter().map(|r| &r.controller))
        .bool("success", r.iter().map(|r| r.success))
        .f64("final_distance", r.iter().map(|r| r.final_distance))
        .opt_f64("time_to_target", r.iter().map(|r| r.time_to_target))
        .opt_f64("min_clearance", r.iter().map(|r| r.min_clearance))
        .str("termination", r.iter().map(|r| &r.termination))
        .u64("steps", r.iter().map(|r| r.steps))
        .u64("q_jumps", r.iter().map(|r| r.q_jumps as u64))
        .finish([("synseek.scenario".into(), mc.scenario.clone()), ("synseek.seed".into(), mc.seed.to_string())].into())
}

/// The table printed by `sweep monte-carlo`.
pub fn table(mc: &MonteCarlo) -> String {
    let mut out = format!(
        "monte-carlo {} (seed {}, {} initial states)\n{:<12} {:>9} {:>17} {:>9} {:>9} {:>12} {:>9} {:>9} {:>8}  {}\n",
        mc.scenario, mc.seed, mc.initial_states, "controller", "success", "95% Wilson", "median t", "p90 t", "min clear.", "q-jumps", "p90 jumps", "jumped", "abnormal"
    );
    for c in &mc.controllers {
        let f = |x: Option<f64>| x.map_or("-".to_string(), |v| format!("{v:.2}"));
        out += &format!(
            "{:<12} {:>8.1}% {:>17} {:>9} {:>9} {:>12} {:>9} {:>9.1} {:>7.1}%  {:?}\n",
            c.controller,
            100.0 * c.success_rate,
            format!("[{:.3}, {:.3}]", c.wilson_95.0, c.wilson_95.1),
            f(c.median_time_to_target),
            f(c.p90_time_to_target),
            c.worst_min_clearance.map_or("-".into(), |v| format!("{v:.4}")),
            c.q_jumps_median,
            c.q_jumps_p90,
            100.0 * c.share_jumped,
            c.abnormal
        );
    }
    out
}
