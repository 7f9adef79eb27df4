//! The benchmark's reference: the same closed loop integrated by a plain fixed-step RK4 loop
//! (no guards, no jump location, no scheduled switches, no observer), against which the solver's
//! overhead is measured.

use std::time::Instant;

use super::RunSettings;
use crate::example::Example;
use crate::math::controller::Law;
use crate::math::hybrid::{HybridSystem, NoObserver, State, rk4_step, simulate};
use crate::simulation::closed_loop::{ClosedLoop, Mode};

/// The solver's and the plain loop's fastest times (seconds) and their step counts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Overhead {
    /// `hybrid::simulate` with no observer.
    pub solver_seconds: f64,
    /// The plain RK4 loop over the same vector field and step.
    pub plain_seconds: f64,
    /// Steps the solver took.
    pub solver_steps: u64,
    /// Steps the plain loop took.
    pub plain_steps: u64,
}

/// The fastest of `repeats` calls of `f` (seconds) and the last result.
pub fn fastest<T>(repeats: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    let mut best = f64::INFINITY;
    let mut last = None;
    for _ in 0..repeats.max(1) {
        let start = Instant::now();
        let out = f();
        best = best.min(start.elapsed().as_secs_f64());
        last = Some(out);
        // Repeating runs that a signal stops at once would only take time.
        if crate::simulation::interrupt::requested() {
            break;
        }
    }
    (best, last.expect("at least one repeat"))
}

/// Integrates the closed loop from `x0` in mode `q` with plain RK4 steps of `h` up to `t_end`,
/// reading θ's interval from the schedule at each step (what a hand-written loop would do). Each
/// step is the solver's own `rk4_step` (the same stages and retraction), so that the comparison
/// measures what the solver adds around it.
fn plain_loop<const N: usize, E: Example<N>>(system: &ClosedLoop<'_, N, E>, x0: nalgebra::SVector<f64, N>, q: usize, h: f64, t_end: f64) -> (u64, nalgebra::SVector<f64, N>) {
    let (mut t, mut x, mut steps) = (0.0, x0, 0u64);
    let n = (t_end / h).round() as u64;
    for k in 0..n {
        // Each step ends on the grid (k + 1) h, as the solver's do; its length is the exact
        // difference, and the closed loop prepares its oscillators for it.
        let t_next = (k + 1) as f64 * h;
        let h = t_next - t;
        let d = Mode { q, k: system.schedule.index_at(t) };
        system.begin_step(t, h);
        x = rk4_step(system, t, &x, &d, h);
        t = t_next;
        steps += 1;
    }
    (steps, x)
}

/// The solver against the plain loop for `law` on `example`, each the fastest of `repeats`.
pub fn overhead<const N: usize, E: Example<N>>(example: &E, law: Law, st: &RunSettings, repeats: usize) -> Overhead {
    let system = ClosedLoop::new(example, law, &st.es, st.delta, &st.schedule, st.perturbation).expect("a scenario's settings");
    let s0 = State { x: example.initial(), d: Mode { q: st.q0, k: 0 } };
    let (solver_seconds, sol) = fastest(repeats, || simulate(&system, s0, &st.solver, &mut NoObserver));
    let (plain_seconds, (plain_steps, _)) = fastest(repeats, || plain_loop(&system, example.initial(), st.q0, st.solver.step, st.solver.t_end));
    Overhead { solver_seconds, plain_seconds, solver_steps: sol.steps, plain_steps }
}
