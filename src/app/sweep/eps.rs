//! `synseek sweep eps`: Theorem 2 says the ES closed loop tracks the ideal averaged closed loop H_V
//! on compact time intervals, closer as ε -> 0; Lie-bracket averaging predicts an error of first
//! order in ε. For each factor f, ε = f ε_paper; `hybrid` and `averaged` run from the same initial
//! state with the same θ schedule, and the tracking error is max_t |x_ES(t) - x_avg(t)| over the
//! interval on which both runs have had the same sequence of q (after the sequences differ, the
//! two solutions follow different potentials and need not be close).

use rayon::prelude::*;
use serde::Serialize;

use super::stats::slope;
use super::variant;
use crate::error::InputError;
use crate::example::TrackingMetric;
use crate::math::controller::Law;
use crate::simulation::lanes::LaneChoice;
use crate::simulation::scenario::{Prepared, Source};
use crate::simulation::trace::{EventKind, Trace};
use crate::simulation::{RunOutput, RunSettings, Runnable};

/// One factor's result.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct EpsRow {
    /// f of ε = f ε_paper.
    pub factor: f64,
    /// ε.
    pub epsilon: f64,
    /// max_t |x_ES(t) - x_avg(t)| over the common-q interval.
    pub error: f64,
    /// Length of the interval on which both runs had the same q sequence (seconds).
    pub interval: f64,
    /// Solver steps of the ES run.
    pub hybrid_steps: u64,
    /// The two runs' own wall-clock seconds, added: their work, not the sweep's elapsed time
    /// (the runs of a sweep go in parallel, so the rows add up to more than it took).
    pub wall_seconds: f64,
}

/// The sweep's result, `<out>/<scenario>.eps-sweep.json`.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct EpsSweep {
    /// The scenario's name.
    pub scenario: String,
    /// The seed of the θ schedule.
    pub seed: u64,
    /// The horizon (s).
    pub t_end: f64,
    /// The scenario's ε (factor 1).
    pub epsilon_paper: f64,
    /// What the error measures.
    pub metric: String,
    /// One row per factor.
    pub rows: Vec<EpsRow>,
    /// Least-squares slope of log e against log ε (about 1 for first-order tracking).
    pub slope: f64,
}

/// The error over time for one factor, for the recording.
#[derive(Debug, Clone)]
pub struct ErrorCurve {
    /// The factor f.
    pub factor: f64,
    /// Sample times.
    pub t: Vec<f64>,
    /// |x_ES(t) - x_avg(t)| at those times.
    pub error: Vec<f64>,
}

/// Checks `--factors` before anything runs (at least one, each finite and > 0, none twice).
pub fn check_factors(factors: &[f64]) -> Result<(), InputError> {
    super::check_list("--factors", factors, "factors", |f| f > 0.0, "finite and > 0")
}

/// Runs the sweep over `factors`.
pub fn eps_sweep(source: &Source, factors: &[f64]) -> Result<(EpsSweep, Vec<ErrorCurve>), InputError> {
    eps_sweep_with(source, factors, &|| {})
}

/// Runs the sweep over `factors`, calling `progress` after each run (two per factor).
pub fn eps_sweep_with(source: &Source, factors: &[f64], progress: &(dyn Fn() + Sync)) -> Result<(EpsSweep, Vec<ErrorCurve>), InputError> {
    let mut one = eps_sweeps(source, factors, &[source.config.seed], LaneChoice::auto(), progress)?;
    Ok(one.pop().expect("one sweep per seed"))
}

/// The sweep over `factors` for the θ schedule of each of `seeds` (`sweep eps --seeds`), in
/// seed order; `progress` is called after each run (two per seed and factor). A factor's ES runs
/// of several seeds are stepped together in `lanes` (`simulation::lanes`) where the example has
/// a lane model: they have one ε and about as many steps, so the lanes stay full. One seed's
/// factors are not: their steps grow as 1/f² and a lone run is slower in a lane than alone, so
/// a factor with one seed runs alone. The result is the same for every lane width and thread
/// count; seeds go in groups of one ensemble per thread, so that at most a group's traces are held.
pub fn eps_sweeps(source: &Source, factors: &[f64], seeds: &[u64], lanes: LaneChoice, progress: &(dyn Fn() + Sync)) -> Result<Vec<(EpsSweep, Vec<ErrorCurve>)>, InputError> {
    let eps0 = source.config.epsilon;
    check_factors(factors)?;
    let metric = crate::simulation::scenario::prepare(source.clone())?.example.tracking_metric();
    let planar = metric == TrackingMetric::Display;
    // by_seed[s]: seed s's rows and curves, in factor order.
    let mut by_seed: Vec<Vec<(EpsRow, ErrorCurve)>> = Vec::with_capacity(seeds.len());
    // Groups of seeds that keep every thread busy with whole ensembles.
    let width = lanes.width.max(1);
    let group_size = width * rayon::current_num_threads().max(1);
    for group in seeds.chunks(group_size) {
        // prepared[f][s]: factor f, seed s of the group.
        let prepared: Vec<Vec<Prepared>> = factors
            .iter()
            .map(|f| {
                group
                    .iter()
                    .map(|&seed| {
                        variant(source, |c| {
                            c.epsilon = f * eps0;
                            c.seed = seed;
                            c.controllers = vec![Law::Hybrid, Law::Averaged];
                        })
                    })
                    .collect::<Result<Vec<_>, _>>()
            })
            .collect::<Result<_, _>>()?;
        // One task per ensemble of a factor's ES runs (`width` seeds) and per averaged run, the
        // most steps (the smallest factor) first so that the threads end together.
        let mut tasks: Vec<Task> = Vec::new();
        for f in 0..factors.len() {
            for start in (0..group.len()).step_by(width) {
                tasks.push(Task::Es { factor: f, seeds: start..(start + width).min(group.len()) });
            }
            tasks.extend((0..group.len()).map(|seed| Task::Averaged { factor: f, seed }));
        }
        let factor_of = |t: &Task| match t {
            Task::Es { factor, .. } | Task::Averaged { factor, .. } => factors[*factor],
        };
        tasks.sort_by(|a, b| factor_of(a).total_cmp(&factor_of(b)));
        let outputs: Vec<Vec<RunOutput>> = tasks
            .par_iter()
            .map(|task| {
                let out = match task {
                    Task::Es { factor, seeds } => {
                        let ensemble = &prepared[*factor][seeds.clone()];
                        let jobs: Vec<(&dyn Runnable, &RunSettings)> = ensemble.iter().map(|p| (p.example.as_ref(), &p.settings)).collect();
                        ensemble[0].example.run_many(Law::Hybrid, &jobs, lanes)
                    }
                    Task::Averaged { factor, seed } => vec![prepared[*factor][*seed].run(Law::Averaged)],
                };
                out.iter().for_each(|_| progress());
                out
            })
            .collect();
        let mut es: Vec<Vec<Option<RunOutput>>> = factors.iter().map(|_| group.iter().map(|_| None).collect()).collect();
        let mut avg = es.clone();
        for (task, outs) in tasks.iter().zip(outputs) {
            match task {
                Task::Es { factor, seeds } => seeds.clone().zip(outs).for_each(|(s, o)| es[*factor][s] = Some(o)),
                Task::Averaged { factor, seed } => avg[*factor][*seed] = outs.into_iter().next(),
            }
        }
        for s in 0..group.len() {
            let rows = (0..factors.len())
                .map(|f| {
                    let (es, avg) = (es[f][s].as_ref().expect("every ES run ran"), avg[f][s].as_ref().expect("every averaged run ran"));
                    row(&prepared[f][s], factors[f], es, avg, planar)
                })
                .collect();
            by_seed.push(rows);
        }
    }
    Ok(seeds
        .iter()
        .zip(by_seed)
        .map(|(&seed, results)| {
            let (rows, curves): (Vec<_>, Vec<_>) = results.into_iter().unzip();
            let x: Vec<f64> = rows.iter().map(|r: &EpsRow| r.epsilon.ln()).collect();
            let y: Vec<f64> = rows.iter().map(|r| r.error.max(1e-300).ln()).collect();
            let sweep = EpsSweep {
                scenario: source.config.name.clone(),
                seed,
                t_end: source.config.t_end,
                epsilon_paper: eps0,
                metric: metric.describe().into(),
                slope: if rows.len() >= 2 { slope(&x, &y) } else { f64::NAN },
                rows,
            };
            (sweep, curves)
        })
        .collect())
}

/// A piece of [`eps_sweeps`]' work: the ES runs of some seeds at one factor (one ensemble), or
/// one averaged run.
enum Task {
    Es { factor: usize, seeds: std::ops::Range<usize> },
    Averaged { factor: usize, seed: usize },
}

/// One factor's row and error curve from its ES and averaged runs.
fn row(p: &Prepared, factor: f64, es: &RunOutput, avg: &RunOutput, planar: bool) -> (EpsRow, ErrorCurve) {
    let interval = common_q_interval(&es.trace, &avg.trace, p.config.t_end);
    let (t, error) = tracking_error(&es.trace, &avg.trace, interval, planar);
    let row = EpsRow { factor, epsilon: p.config.epsilon, error: error.iter().copied().fold(0.0, f64::max), interval, hybrid_steps: es.trace.steps, wall_seconds: es.wall_seconds + avg.wall_seconds };
    (row, ErrorCurve { factor, t, error })
}

/// The time until which both runs have made the same q-jumps (the horizon if they never differ).
pub fn common_q_interval(a: &Trace, b: &Trace, t_end: f64) -> f64 {
    let jumps = |t: &Trace| -> Vec<(f64, usize)> { t.events.iter().filter_map(|e| if let EventKind::QJump { to, .. } = e.kind { Some((e.t, to)) } else { None }).collect() };
    let (ja, jb) = (jumps(a), jumps(b));
    let same = ja.iter().zip(&jb).take_while(|(x, y)| x.1 == y.1).count();
    let first_diff = |j: &[(f64, usize)]| j.get(same).map_or(t_end, |e| e.0);
    first_diff(&ja).min(first_diff(&jb)).min(t_end)
}

/// |x_a(t) - x_b(t)| at the sample times the two traces share, up to `until`. Samples are at
/// k / rate in both runs (the solver steps divide the sample period); at a jump the state after it
/// is taken.
pub fn tracking_error(a: &Trace, b: &Trace, until: f64, planar: bool) -> (Vec<f64>, Vec<f64>) {
    let (mut i, mut k) = (0, 0);
    let (mut ts, mut es) = (Vec::new(), Vec::new());
    while i < a.len() && k < b.len() {
        let (ta, tb) = (a.t[i], b.t[k]);
        if (ta - tb).abs() <= 1e-9 {
            // Advance both to the last sample at this instant (after any jumps).
            while i + 1 < a.len() && (a.t[i + 1] - ta).abs() <= 1e-9 {
                i += 1;
            }
            while k + 1 < b.len() && (b.t[k + 1] - tb).abs() <= 1e-9 {
                k += 1;
            }
            if ta > until + 1e-9 {
                break;
            }
            let d = if planar {
                let (pa, pb) = (a.position[i], b.position[k]);
                (0..3).map(|m| (pa[m] as f64 - pb[m] as f64).powi(2)).sum::<f64>().sqrt()
            } else {
                a.state[i].iter().zip(&b.state[k]).map(|(x, y)| (x - y).powi(2)).sum::<f64>().sqrt()
            };
            ts.push(ta);
            es.push(d);
            i += 1;
            k += 1;
        } else if ta < tb {
            i += 1;
        } else {
            k += 1;
        }
    }
    (ts, es)
}

/// One row per factor as an Arrow batch (the JSON's `rows`, in their order).
pub fn batch(s: &EpsSweep) -> crate::io::export::arrow::RecordBatch {
    let r = &s.rows;
    crate::io::export::arrow::Columns::default()
        .f64("factor", r.iter().map(|r| r.factor))
        .f64("epsilon", r.iter().map(|r| r.epsilon))
        .f64("error", r.iter().map(|r| r.error))
        .f64("interval", r.iter().map(|r| r.interval))
        .u64("hybrid_steps", r.iter().map(|r| r.hybrid_steps))
        .f64("wall_seconds", r.iter().map(|r| r.wall_seconds))
        .finish([("synseek.scenario".into(), s.scenario.clone()), ("synseek.seed".into(), s.seed.to_string())].into())
}

/// The table printed by `sweep eps`.
pub fn table(s: &EpsSweep) -> String {
    let mut out = format!(
        "eps-sweep {} (seed {}, t_end {} s, eps_paper {:.6}; error = max |x_ES - x_avg| while the q sequences agree)\n{:>8} {:>10} {:>10} {:>10} {:>10} {:>8}\n",
        s.scenario, s.seed, s.t_end, s.epsilon_paper, "factor", "epsilon", "error", "interval", "steps", "runs' s"
    );
    for r in &s.rows {
        out += &format!("{:>8.4} {:>10.5} {:>10.5} {:>10.2} {:>10} {:>8.3}\n", r.factor, r.epsilon, r.error, r.interval, r.hybrid_steps, r.wall_seconds);
    }
    out += &format!("slope of log e against log eps: {:.3} (first-order averaging predicts about 1)\n", s.slope);
    out
}
