//! A generic hybrid dynamical system H = (C, F, D, G) (paper, eq. (1)) and its numerical solver.
//!
//! As in the HyEQ toolbox, a system is its data: the flow map F, the jump map G, and the flow and
//! jump sets C and D given by guard functions (`x ∈ C ⇔ flow_guard(x) >= 0`), so that the solver can
//! locate the instant a guard crosses zero. Solutions live on hybrid time domains, indexed by
//! `(t, j)`: t grows during flows, j by one at every jump.

mod arc;
mod observer;
pub(crate) mod solver;
mod termination;
pub mod test_models;

pub use arc::{ArcRow, HybridArc};
pub use observer::{NoObserver, Observer};
pub(crate) use solver::grid_after;
pub use solver::{FlowStep, Next, Priority, Solution, SolverOptions, Stages, Stepper, rk4, rk4_step, simulate};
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
///
/// The sets are closed sets given by guards, `x ∈ C ⇔ flow_guard(x) >= 0` and
/// `x ∈ D ⇔ jump_guard(x) >= 0`, so that the solver can locate where a flow enters D. Such a
/// located point is only known to within the solver's event tolerance: the jump map is applied to
/// the first located point in D, unless G would map it out of C ∪ D, in which case the solver
/// moves the jump to a located point of C ∩ D, or to the last one before D (the jump-location
/// contract, stated on [`simulate`]). A user's G may therefore keep a state's coordinates as the
/// textbook writes them, e.g. the bouncing ball's G(h, v) = (h, -e v) with C = {h >= 0}.
///
/// # Example
///
/// A clock that counts to one and resets: x' = 1 on C = {x <= 1}, x⁺ = 0 on D = {x >= 1}, with the
/// number of resets as its discrete state.
///
/// ```
/// use nalgebra::Vector1;
/// use synseek_core::math::hybrid::{HybridSystem, NoObserver, SolverOptions, State, simulate};
///
/// struct Clock;
/// impl HybridSystem<1> for Clock {
///     type Discrete = u32;
///     fn flow_map(&self, _t: f64, _x: &Vector1<f64>, _d: &u32) -> Vector1<f64> {
///         Vector1::new(1.0)
///     }
///     fn jump_map(&self, _t: f64, s: &State<1, u32>) -> State<1, u32> {
///         State { x: Vector1::new(0.0), d: s.d + 1 }
///     }
///     fn flow_guard(&self, _t: f64, s: &State<1, u32>) -> f64 {
///         1.0 - s.x[0]
///     }
///     fn jump_guard(&self, _t: f64, s: &State<1, u32>) -> f64 {
///         s.x[0] - 1.0
///     }
/// }
///
/// let opts = SolverOptions { step: 0.03, t_end: 3.5, ..Default::default() };
/// let end = simulate(&Clock, State { x: Vector1::new(0.0), d: 0 }, &opts, &mut NoObserver);
/// assert_eq!(end.state.d, 3);
/// assert!((end.state.x[0] - 0.5).abs() < 1e-9);
/// ```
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
    /// The solver asks again only once that instant is reached or after a jump, so the answer
    /// may depend on t and on the discrete state, but not on x during a flow.
    fn next_scheduled(&self, _t: f64) -> Option<f64> {
        None
    }

    /// The state-triggered part of D as a guard (`jump_guard` by default). A system whose D also
    /// holds the instants of `next_scheduled` (a due switch) returns the rest of D here: a step
    /// that ends on a scheduled instant already lands on it exactly, so the solver locates a
    /// crossing inside the step only if this guard says the state itself entered D.
    fn state_jump_guard(&self, t: f64, s: &State<N, Self::Discrete>) -> f64 {
        self.jump_guard(t, s)
    }

    /// Called before every flow step from its start time t, with the step's length h (its
    /// root-finding trials start at t too, with shorter lengths): a system whose inputs are sampled
    /// and held over intervals that end on step boundaries uses it to hold them for the whole
    /// step, whose last stage lies on the boundary; one whose flow map follows a known signal of
    /// time can prepare it at the RK4 stage times t, t + h/2 and t + h.
    fn begin_step(&self, _t: f64, _h: f64) {}

    /// Maps `x` back onto the manifold the system evolves on (a retraction); identity in R^N.
    fn retract(&self, x: &SVector<f64, N>) -> SVector<f64, N> {
        *x
    }
}
