//! A generic hybrid dynamical system H = (C, F, D, G) (paper, eq. (1)) and its numerical solver.
//!
//! As in the HyEQ toolbox, a system is its data: the flow map F, the jump map G, and the flow and
//! jump sets C and D given by guard functions (`x ∈ C ⇔ flow_guard(x) >= 0`), so that the solver can
//! locate the instant a guard crosses zero. Solutions live on hybrid time domains, indexed by
//! `(t, j)`: t grows during flows, j by one at every jump.

mod observer;
mod solver;
mod termination;
#[cfg(test)]
pub(crate) mod test_models;

pub use observer::{NoObserver, Observer};
pub use solver::{Priority, Solution, SolverOptions, simulate};
pub use termination::Termination;

use nalgebra::SVector;

/// Hybrid time (t, j): continuous time and number of jumps so far.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HybridTime {
    /// Continuous time.
    pub t: f64,
    /// Jumps so far.
    pub j: u64,
}

/// A state of the hybrid system: the continuous part `x` in R^N, integrated during flows, and a
/// discrete part `d` (logic modes, schedule indices) that only jumps change.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State<const N: usize, Dsc> {
    /// The continuous part.
    pub x: SVector<f64, N>,
    /// The discrete part.
    pub d: Dsc,
}

/// The data (C, F, D, G) of a hybrid system, possibly time-varying through exogenous signals
/// whose discontinuities the system announces in advance (`next_scheduled`).
pub trait HybridSystem<const N: usize> {
    /// The discrete part of the state, constant during flows.
    type Discrete: Copy + PartialEq + std::fmt::Debug;

    /// Flow map F: the derivative of `x` at time `t` with discrete state `d`.
    fn flow_map(&self, t: f64, x: &SVector<f64, N>, d: &Self::Discrete) -> SVector<f64, N>;

    /// Jump map G: the state after a jump from `s` at time `t`.
    fn jump_map(&self, t: f64, s: &State<N, Self::Discrete>) -> State<N, Self::Discrete>;

    /// Flow set C as a guard: `s ∈ C` iff the value is `>= 0`.
    fn flow_guard(&self, t: f64, s: &State<N, Self::Discrete>) -> f64;

    /// Jump set D as a guard: `s ∈ D` iff the value is `>= 0`. The solver locates the instant it
    /// crosses zero during a step by root finding.
    fn jump_guard(&self, t: f64, s: &State<N, Self::Discrete>) -> f64;

    /// Both guards at once, (flow, jump): systems whose guards share work (the q-logic's μ)
    /// override it so that the solver evaluates that work once per step.
    fn guards(&self, t: f64, s: &State<N, Self::Discrete>) -> (f64, f64) {
        (self.flow_guard(t, s), self.jump_guard(t, s))
    }

    /// The earliest time strictly after `t` at which the data change discontinuously in time (for
    /// example a switch of the unknown control directions). Steps are cut to land exactly on it.
    fn next_scheduled(&self, _t: f64) -> Option<f64> {
        None
    }

    /// Maps `x` back onto the manifold the system evolves on (a retraction); identity in R^N.
    fn retract(&self, x: &SVector<f64, N>) -> SVector<f64, N> {
        *x
    }
}
