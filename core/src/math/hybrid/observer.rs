//! Observers watch a solution as the solver produces it (argmin's observer pattern): the recorder
//! and the summary are observers, so a run without recording is the same code without one.

use super::{HybridTime, State, Termination};

/// Hooks called by the solver; all default to doing nothing.
///
/// [`HybridArc`](super::HybridArc) keeps every row; an observer of one's own keeps what it needs:
///
/// ```
/// use nalgebra::Vector1;
/// use synseek_core::math::hybrid::{HybridTime, Observer, SolverOptions, State, simulate};
/// use synseek_core::math::hybrid::test_models::DecayTimer;
///
/// /// The times of the jumps, nothing else.
/// #[derive(Default)]
/// struct JumpTimes(Vec<f64>);
/// impl<const N: usize, D> Observer<N, D> for JumpTimes {
///     fn jump(&mut self, time: HybridTime, _before: &State<N, D>, _after: &State<N, D>) {
///         self.0.push(time.t);
///     }
/// }
///
/// let mut times = JumpTimes::default();
/// let opts = SolverOptions { step: 0.01, t_end: 1.0, ..Default::default() };
/// simulate(&DecayTimer { level: 0.5 }, State { x: Vector1::new(1.0), d: 0 }, &opts, &mut times);
/// assert_eq!(times.0.len(), 1);
/// assert!((times.0[0] - 2f64.ln()).abs() < 1e-9);
/// ```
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
