//! One solution of the hybrid automaton (14) that generates θ: a dwell timer θ_{r+1} with rate in
//! [0, χ1] switches θ when it reaches 1 (so consecutive switches are at least 1/χ1 apart), and a
//! time-ratio monitor θ_{r+2} ∈ [0, T_0] with rate in [0, χ2] - 1[θ ∈ E_b] forbids staying with a zero
//! entry for longer than the budget it holds.
//!
//! The generator picks, at each switch, a new value uniformly in E \ {θ} (only among the directions
//! allowed to switch) and a dwell 1/χ1 · (1 + U[0, 1)); the monitor always recharges at its largest
//! rate χ2 (capped at T_0), and a value with a zero entry is only picked if the monitor can pay
//! for at least the minimal dwell, which is then cut to what it can pay. Every solution of (14)
//! satisfies (15a)-(15b); `bounds::check_bounds` checks it anyway.

use super::{Rng, Schedule};

/// The constants of (14) and which directions may switch.
#[derive(Debug, Clone, PartialEq)]
pub struct AutomatonParams {
    /// χ1 of (14)-(15a).
    pub chi_1: f64,
    /// χ2 of (14)-(15b).
    pub chi_2: f64,
    /// T_0 of (14)-(15b).
    pub t_0: f64,
    /// θ(0).
    pub theta0: Vec<i8>,
    /// `switching[i]` is false for a direction held at θ_i(0) (e.g. θ_2 = 1 in Section 4.2).
    pub switching: Vec<bool>,
}

/// Draws a schedule on [0, t_end] from `seed`.
pub fn generate(params: &AutomatonParams, t_end: f64, seed: u64) -> Schedule {
    let mut rng = Rng::new(seed);
    let min_dwell = 1.0 / params.chi_1;
    let candidates = |current: &[i8]| -> Vec<Vec<i8>> { values(&params.theta0, &params.switching).into_iter().filter(|v| v != current).collect() };
    let mut theta = params.theta0.clone();
    let mut monitor = params.t_0;
    let mut t = 0.0;
    let mut schedule = Schedule { times: Vec::new(), values: vec![theta.clone()] };
    let mut dwell = dwell_for(&mut rng, min_dwell, &theta, monitor, params);
    if candidates(&theta).is_empty() {
        return schedule;
    }
    loop {
        // Flow for `dwell`: the monitor spends 1 - χ2 per second with a zero entry, else recharges.
        monitor = advance_monitor(monitor, &theta, dwell, params);
        t += dwell;
        if t >= t_end {
            break;
        }
        let all = candidates(&theta);
        let affordable: Vec<&Vec<i8>> = all.iter().filter(|v| !Schedule::is_degenerate(v) || monitor / (1.0 - params.chi_2) >= min_dwell).collect();
        let pool: Vec<&Vec<i8>> = if affordable.is_empty() { all.iter().collect() } else { affordable };
        theta = pool[rng.below(pool.len())].clone();
        schedule.times.push(t);
        schedule.values.push(theta.clone());
        dwell = dwell_for(&mut rng, min_dwell, &theta, monitor, params);
    }
    schedule
}

/// A dwell of at least 1/χ1; with a zero entry, no longer than the monitor can pay for.
fn dwell_for(rng: &mut Rng, min: f64, theta: &[i8], monitor: f64, p: &AutomatonParams) -> f64 {
    let dwell = min * (1.0 + rng.uniform());
    if Schedule::is_degenerate(theta) { dwell.min((monitor / (1.0 - p.chi_2)).max(min)) } else { dwell }
}

fn advance_monitor(monitor: f64, theta: &[i8], dwell: f64, p: &AutomatonParams) -> f64 {
    if Schedule::is_degenerate(theta) { (monitor - (1.0 - p.chi_2) * dwell).max(0.0) } else { (monitor + p.chi_2 * dwell).min(p.t_0) }
}

/// Every θ ∈ {-1, 0, 1}^r that agrees with `theta0` on the directions that do not switch.
fn values(theta0: &[i8], switching: &[bool]) -> Vec<Vec<i8>> {
    let mut out = vec![Vec::new()];
    for (i, start) in theta0.iter().enumerate() {
        let choices: &[i8] = if switching[i] { &[-1, 0, 1] } else { std::slice::from_ref(start) };
        out = out
            .into_iter()
            .flat_map(|prefix| {
                choices.iter().map(move |&c| {
                    let mut v = prefix.clone();
                    v.push(c);
                    v
                })
            })
            .collect();
    }
    out
}
