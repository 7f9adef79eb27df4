//! Observers watch a solution as the solver produces it (argmin's observer pattern): the recorder
//! and the summary are observers, so a run without recording is the same code without one.

use super::{HybridTime, State, Termination};

/// Hooks called by the solver; all default to doing nothing.
pub trait Observer<const N: usize, Dsc> {
    /// The initial state at (0, 0).
    fn start(&mut self, _time: HybridTime, _s: &State<N, Dsc>) {}
    /// After every flow step, at the step's end.
    fn flow_step(&mut self, _time: HybridTime, _s: &State<N, Dsc>) {}
    /// At a jump: the state just before (at `(t, j)`) and just after (at `(t, j + 1)`).
    fn jump(&mut self, _time: HybridTime, _before: &State<N, Dsc>, _after: &State<N, Dsc>) {}
    /// Once, when the solution stops.
    fn finish(&mut self, _time: HybridTime, _s: &State<N, Dsc>, _why: &Termination) {}
    /// Polled between steps: return true to stop the run (e.g. on SIGINT).
    fn should_stop(&self) -> bool {
        false
    }
}

/// An observer that watches nothing.
pub struct NoObserver;

impl<const N: usize, Dsc> Observer<N, Dsc> for NoObserver {}
