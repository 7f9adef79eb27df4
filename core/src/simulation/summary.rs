//! What a run achieved, reduced from its trace: the numbers of the summary JSON and the table.

use serde::Serialize;

use crate::math::hybrid::Termination;
use crate::simulation::trace::{EventKind, Trace};

/// One run's verdict.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct RunSummary {
    /// The controller's name.
    pub controller: String,
    /// Mean distance to the target over the last 10% of the horizon.
    pub final_distance: f64,
    /// The first time after which the run stays within the tolerance (None if it never does).
    pub time_to_target: Option<f64>,
    /// final_distance <= tolerance, and the run reached its horizon.
    pub success: bool,
    /// Jumps of the logic mode q.
    pub q_jumps: usize,
    /// Switches of θ.
    pub theta_switches: usize,
    /// Solver steps.
    pub steps: u64,
    /// Wall-clock seconds.
    pub wall_seconds: f64,
    /// The largest |d(p)| along the run.
    pub max_perturbation: f64,
    /// Why the run stopped, in words.
    pub termination: String,
    /// The smallest clearance to the obstacle's true shape at any solver step (vehicles only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min_clearance: Option<f64>,
    /// Entries into the obstacle (vehicles only); a collision makes the run a failure.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub collisions: Option<usize>,
    /// The termination with its data (time of the cause, ...).
    pub termination_detail: Termination,
}

/// A scenario's summary file, `<out>/<scenario>.summary.json`.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ScenarioSummary {
    /// The scenario's name.
    pub scenario: String,
    /// The seed of its θ schedule.
    pub seed: u64,
    /// The horizon (s).
    pub t_end: f64,
    /// The success threshold on `final_distance`.
    pub tolerance: f64,
    /// One summary per controller, in the scenario's order.
    pub runs: Vec<RunSummary>,
}

/// Reduces a trace to its summary.
pub fn summarize(trace: &Trace, t_end: f64, tolerance: f64, wall_seconds: f64) -> RunSummary {
    let tail_start = 0.9 * t_end;
    let tail: Vec<f64> = trace.t.iter().zip(&trace.distance).filter(|(t, _)| **t >= tail_start).map(|(_, d)| *d).collect();
    let final_distance = if tail.is_empty() || !trace.termination.is_normal() { trace.distance.last().copied().unwrap_or(f64::NAN) } else { tail.iter().sum::<f64>() / tail.len() as f64 };
    let time_to_target = match trace.distance.iter().rposition(|d| !(*d <= tolerance)) {
        None => trace.t.first().copied(),
        Some(k) if k + 1 < trace.len() => Some(trace.t[k + 1]),
        Some(_) => None,
    };
    let count = |f: fn(&EventKind) -> bool| trace.events.iter().filter(|e| f(&e.kind)).count();
    RunSummary {
        controller: trace.controller.clone(),
        final_distance,
        time_to_target,
        success: trace.termination.is_normal() && final_distance <= tolerance && trace.collisions == 0,
        q_jumps: count(|k| matches!(k, EventKind::QJump { .. })),
        theta_switches: count(|k| matches!(k, EventKind::ThetaSwitch { .. })),
        steps: trace.steps,
        wall_seconds,
        max_perturbation: trace.perturbation.iter().copied().fold(0.0, f64::max),
        termination: trace.termination.name().to_string(),
        min_clearance: trace.min_clearance,
        collisions: trace.min_clearance.map(|_| trace.collisions),
        termination_detail: trace.termination.clone(),
    }
}

/// The table printed after a scenario runs.
pub fn table(s: &ScenarioSummary) -> String {
    use crate::simulation::checks::num;
    let mut out = format!(
        "{} (seed {}, t_end {} s, tolerance {})\n{:<12} {:>9} {:>9} {:>8} {:>7} {:>8} {:>9} {:>9} {:>8}  {}\n",
        s.scenario,
        s.seed,
        num(s.t_end),
        num(s.tolerance),
        "controller",
        "final d",
        "t_target",
        "success",
        "q jumps",
        "switches",
        "max |d|",
        "steps",
        "wall s",
        "termination"
    );
    for r in &s.runs {
        let ttt = r.time_to_target.map_or("never".to_string(), |t| format!("{t:.2}"));
        // An abnormal run has no final distance (its summary says null): a dash, not NaN.
        let fd = if r.final_distance.is_finite() { format!("{:.4}", r.final_distance) } else { "-".to_string() };
        out += &format!(
            "{:<12} {:>9} {:>9} {:>8} {:>7} {:>8} {:>9.3} {:>9} {:>8.3}  {}\n",
            r.controller,
            fd,
            ttt,
            if r.success { "yes" } else { "no" },
            r.q_jumps,
            r.theta_switches,
            r.max_perturbation,
            r.steps,
            r.wall_seconds,
            r.termination_detail
        );
    }
    out
}
