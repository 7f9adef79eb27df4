//! The unknown, switching control directions θ ∈ E = {-1, 0, 1}^r (Section 4, eq. (14)-(15)).
//!
//! A simulation needs one solution of the set-valued automaton (14): `automaton` draws one from a
//! seed, or the user gives the switch times and values. Either way the schedule is checked against
//! the dwell-time bound (15a) and the activation-time bound (15b) over every window (`bounds`).
//! `noise` is the other uncertainty of the Corollary "Robustness": perturbed measurements.

mod automaton;
pub(crate) mod bounds;
pub mod displacement;
pub mod noise;

pub use crate::math::rng::Rng;
pub use automaton::{AutomatonParams, generate};
pub use bounds::{BoundViolation, check_bounds};

/// A piecewise-constant θ(t): `values[0]` on `[0, times[0])`, `values[k]` on `[times[k-1], times[k])`.
/// Each switch is a jump of the closed loop (θ⁺ ∈ E \ {θ}).
#[derive(Debug, Clone, PartialEq)]
pub struct Schedule {
    /// Switch times, strictly increasing, all > 0.
    pub times: Vec<f64>,
    /// θ on each interval; `values.len() == times.len() + 1`.
    pub values: Vec<Vec<i8>>,
}

impl Schedule {
    /// A constant θ (no switches).
    pub fn constant(theta: Vec<i8>) -> Self {
        Schedule { times: Vec::new(), values: vec![theta] }
    }

    /// The number r of directions.
    pub fn directions(&self) -> usize {
        self.values[0].len()
    }

    /// θ on the k-th interval.
    pub fn theta(&self, k: usize) -> &[i8] {
        &self.values[k.min(self.values.len() - 1)]
    }

    /// The interval index at time t (number of switches at or before t).
    pub fn index_at(&self, t: f64) -> usize {
        self.times.partition_point(|&s| s <= t)
    }

    /// Whether θ has a zero entry (θ ∈ E_b, some direction has no control authority).
    pub fn is_degenerate(theta: &[i8]) -> bool {
        theta.contains(&0)
    }

    /// The schedule as user rows `[t, θ_1, ..., θ_r]`, the first at t = 0.
    pub fn rows(&self) -> Vec<Vec<f64>> {
        std::iter::once(0.0).chain(self.times.iter().copied()).zip(&self.values).map(|(t, v)| std::iter::once(t).chain(v.iter().map(|&x| x as f64)).collect()).collect()
    }
}
