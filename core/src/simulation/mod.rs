//! Layer 3, one run. [`scenario`] turns a scenario file (or a registered one) into a checked
//! example and [`RunSettings`]; [`closed_loop`] closes the example with one law as a hybrid
//! system; this module solves it on the hybrid time domain and samples it into a [`trace::Trace`]
//! (the sampler is an observer of the solver, so the same code runs with or without a recording);
//! [`summary`] gives a run's verdict. [`checks`] are the value checks scenario files and settings
//! built in code share; [`interrupt`] the signal flag every run polls.

mod builder;
pub mod checks;
pub mod closed_loop;
pub mod defaults;
mod erased;
pub mod interrupt;
pub mod lanes;
pub mod reference;
pub mod scenario;
pub mod signals;
pub mod summary;
pub mod trace;
pub mod validate;

pub use builder::RunSettingsBuilder;
pub use erased::{Runnable, Typed};

use std::time::Instant;

use crate::example::Example;
use crate::math::controller::{Law, MinimumSeeking};
use crate::math::hybrid::{HybridTime, Observer, SolverOptions, State, Termination, simulate};
use crate::math::plant::Plant;
use crate::math::uncertainty::Schedule;
use crate::simulation::closed_loop::{ClosedLoop, Mode};
use crate::simulation::trace::{Event, EventKind, Trace};

/// The validated parameters a run needs besides the example.
#[derive(Debug, Clone)]
pub struct RunSettings {
    /// The parameters of the law (11).
    pub es: MinimumSeeking,
    /// δ of the q-logic (19).
    pub delta: f64,
    /// The θ schedule.
    pub schedule: Schedule,
    /// Amplitude a and radius r of the pull towards the example's p# (or `toward`).
    pub perturbation: Option<(f64, f64)>,
    /// The point the pull is towards, in the state's coordinates, if not the example's p#.
    pub toward: Option<Vec<f64>>,
    /// Measurement noise (`[noise]`), if any.
    pub noise: Option<crate::math::uncertainty::noise::NoiseSettings>,
    /// q(0).
    pub q0: usize,
    /// The solver's settings (the dither's step).
    pub solver: SolverOptions,
    /// Step of the non-oscillatory laws.
    pub smooth_step: f64,
    /// Samples per second of simulated time in the trace.
    pub samples_per_second: f64,
    /// What the run polls between steps to stop early (the process's signal flag, a server's cancel).
    pub interrupt: crate::simulation::interrupt::Stop,
}

/// The largest step <= `h` that divides the sample period, so that every run's samples fall on
/// solver steps at exactly k / rate, whatever the law (runs then compare at equal times).
pub(crate) fn dividing(sample: f64, h: f64) -> f64 {
    sample / (sample / h).ceil()
}

/// The result of one run: its samples and events, and its cost.
#[derive(Debug, Clone)]
pub struct RunOutput {
    /// The samples and events.
    pub trace: Trace,
    /// Wall-clock seconds the run took.
    pub wall_seconds: f64,
}

/// How often a watched run shows its trace so far (wall-clock time).
pub const WATCH_PERIOD: std::time::Duration = std::time::Duration::from_millis(250);

/// Runs `law` on `example`, after checking `settings` as a scenario file's values are checked
/// (see [`validate::validate`]): the entry point for systems built in code.
pub fn run<const N: usize, E: Example<N>>(example: &E, law: Law, settings: &RunSettings) -> Result<RunOutput, crate::error::InputError> {
    validate::validate(example, law, settings)?;
    Ok(run_watched(example, law, settings, None))
}

/// Runs `law` on `example`, calling `watch` with the trace so far at most every [`WATCH_PERIOD`]
/// (after a sample, so the trace's columns have equal lengths): a live viewer is fed this way
/// while the run proceeds. The complete trace is the returned one.
pub(crate) fn run_watched<const N: usize, E: Example<N>>(example: &E, law: Law, settings: &RunSettings, watch: Option<&mut dyn FnMut(&Trace)>) -> RunOutput {
    let system = closed_loop(example, law, settings);
    let solver = solver_options(law, settings);
    let mut sampler = Sampler::new(&system, example, law, settings, watch);
    let start = Instant::now();
    let solution = simulate(&system, initial(example, settings), &solver, &mut sampler);
    sampler.output(&solution, start.elapsed().as_secs_f64())
}

/// What a flow step's end does in the sampler, for the lanes (which take the steps where it does
/// nothing themselves, see `lanes::Fast`).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Quiet {
    /// From this time on, a step's end is sampled (the next sample instant, less the slack of
    /// `flow_step`).
    pub until: f64,
    /// The next sample instant and the period (how `flow_step` moves the one on by the other).
    pub next: f64,
    pub period: f64,
    /// For an example with a clearance: the disk (centre z, radius) of the points of the plane
    /// where a step's end changes nothing (radius -∞: every step's end needs the exact clearance).
    pub clear_within: Option<([f64; 2], f64)>,
}

/// The slack of a sample instant: a step that ends this little before an instant k / rate (a
/// rounding error of t) samples it, for one run and in the lanes alike.
#[inline(always)]
pub(crate) fn sample_slack<R: crate::math::lanes::Real>(period: R) -> R {
    R::splat(1e-9) * period
}

/// The closed loop of a run (with its pull and noise).
fn closed_loop<'a, const N: usize, E: Example<N>>(example: &'a E, law: Law, settings: &'a RunSettings) -> ClosedLoop<'a, N, E> {
    let mut system = ClosedLoop::new(example, law, &settings.es, settings.delta, &settings.schedule, settings.perturbation).expect("the settings were validated");
    system.toward = settings.toward.as_deref().map(nalgebra::SVector::<f64, N>::from_column_slice);
    // An example without a displacement takes no noise (the scenario checks refuse it).
    system.noise = settings.noise.clone().zip(example.displacement()).map(|(n, d)| crate::math::uncertainty::noise::HeldNoise::new(n, d));
    system
}

/// The solver's settings of a run: the dither's step, or the smooth laws' one.
fn solver_options(law: Law, settings: &RunSettings) -> SolverOptions {
    let mut solver = settings.solver.clone();
    if !law.is_oscillatory() {
        // No dither to resolve: the averaged and model-based flows are smooth.
        solver.step = settings.smooth_step;
    }
    solver
}

/// (p(0), q(0)) at the start of the first θ interval.
fn initial<const N: usize, E: Example<N>>(example: &E, settings: &RunSettings) -> State<N, Mode> {
    State { x: example.initial(), d: Mode { q: settings.q0, k: 0 } }
}

/// Samples the closed loop at the display rate, and at every jump (before and after).
struct Sampler<'a, 'w, const N: usize, E: Example<N>> {
    system: &'a ClosedLoop<'a, N, E>,
    example: &'a E,
    trace: Trace,
    period: f64,
    next: f64,
    interrupt: &'a crate::simulation::interrupt::Stop,
    /// Whether the vehicle was clear of the obstacle at the last step.
    clear: bool,
    /// The last clearance computed exactly, and the point z it was computed at
    /// (`Example::clearance_point`): the bound that lets later steps skip the query.
    measured: Option<([f64; 2], f64)>,
    watch: Option<&'w mut dyn FnMut(&Trace)>,
    /// When `watch` was last called.
    watched: Instant,
}

impl<'a, 'w, const N: usize, E: Example<N>> Sampler<'a, 'w, N, E> {
    fn new(system: &'a ClosedLoop<'a, N, E>, example: &'a E, law: Law, settings: &'a RunSettings, watch: Option<&'w mut dyn FnMut(&Trace)>) -> Self {
        let plant = example.plant();
        Sampler {
            system,
            example,
            trace: Trace::new(law.name(), plant.inputs(), plant.directions()),
            period: 1.0 / settings.samples_per_second,
            next: 0.0,
            interrupt: &settings.interrupt,
            clear: true,
            measured: None,
            watch,
            watched: Instant::now(),
        }
    }

    /// Until when a flow step's end does nothing here but what the lanes can check themselves
    /// (see [`Quiet`]); `None` if someone watches the run (every step may call them).
    fn quiet(&self) -> Option<Quiet> {
        if self.watch.is_some() {
            return None;
        }
        // A run with a clearance has its smallest from the start on.
        let clear_within = self.trace.min_clearance.is_some().then(|| self.clear_ball().unwrap_or(([0.0; 2], f64::NEG_INFINITY)));
        Some(Quiet { until: self.next - sample_slack(self.period), next: self.next, period: self.period, clear_within })
    }

    /// The disk of points z where the clearance can neither be a new minimum nor a collision,
    /// by the 1-Lipschitz bound clearance(z) >= c - |z - z_c| from the last exact clearance c at
    /// z_c: the radius is c - max(smallest so far, 0), less a margin for the rounding of parry's
    /// distances and of |z - z_c| (about 1e-15 of the coordinates; the margin is a million times
    /// that). `None` while the vehicle is not clear (the next clear step must be seen).
    fn clear_ball(&self) -> Option<([f64; 2], f64)> {
        let (z, c) = self.measured?;
        let floor = self.trace.min_clearance?.max(0.0);
        let margin = 1e-9 * (1.0 + z[0].abs().max(z[1].abs()) + c.abs());
        self.clear.then_some((z, c - floor - margin))
    }

    /// The run's output once `solution` has ended it.
    fn output(self, solution: &crate::math::hybrid::Solution<N, Mode>, wall_seconds: f64) -> RunOutput {
        let mut trace = self.trace;
        trace.steps = solution.steps;
        trace.termination = solution.termination.clone();
        RunOutput { trace, wall_seconds }
    }

    /// Clearance is checked at every solver step, not only at samples, so that no collision
    /// between two samples goes unseen; a collision is an entry into penetration, kept as an event.
    fn watch_clearance(&mut self, time: HybridTime, x: &nalgebra::SVector<f64, N>) {
        let point = self.example.clearance_point(x);
        // Within the disk of `clear_ball` the exact query would change nothing.
        if let (Some(z), Some((centre, radius))) = (point, self.clear_ball())
            && crate::math::lanes::model::within(&z, &centre, radius)
        {
            return;
        }
        if let Some(c) = self.example.clearance(x) {
            self.measured = point.map(|z| (z, c));
            let tr = &mut self.trace;
            let was_clear = tr.min_clearance.is_none_or(|_| self.clear);
            tr.min_clearance = Some(tr.min_clearance.map_or(c, |m| m.min(c)));
            self.clear = c > 0.0;
            if was_clear && !self.clear {
                tr.collisions += 1;
                tr.events.push(Event { t: time.t, j: time.j as i64, position: self.example.display(x), kind: EventKind::Collision });
            }
        }
    }

    fn sample(&mut self, time: HybridTime, s: &State<N, Mode>) {
        let m = self.system.measure(time.t, s);
        let tr = &mut self.trace;
        tr.t.push(time.t);
        tr.j.push(time.j as i64);
        tr.state.push(s.x.as_slice().to_vec());
        tr.position.push(self.example.display(&s.x));
        if let Some(att) = self.example.attitude(&s.x) {
            tr.attitude.get_or_insert_with(Vec::new).push(att);
        }
        if let Some(h) = self.example.heading(&s.x) {
            tr.heading.get_or_insert_with(Vec::new).push(h);
        }
        tr.v.push(m.v);
        tr.q.push(s.d.q as f64);
        tr.mu.push(m.mu);
        let theta = self.system.schedule.theta(s.d.k);
        for (i, col) in tr.theta.iter_mut().enumerate() {
            col.push(theta[i] as f64);
        }
        for (i, col) in tr.u.iter_mut().enumerate() {
            col.push(m.u[i]);
        }
        tr.distance.push(self.example.distance(&s.x));
        tr.perturbation.push(m.perturbation);
        if let Some(c) = self.example.clearance(&s.x) {
            tr.clearance.get_or_insert_with(Vec::new).push(c);
        }
        if let Some(watch) = self.watch.as_mut()
            && self.watched.elapsed() >= WATCH_PERIOD
        {
            watch(&self.trace);
            self.watched = Instant::now();
        }
    }
}

impl<const N: usize, E: Example<N>> Observer<N, Mode> for Sampler<'_, '_, N, E> {
    fn start(&mut self, time: HybridTime, s: &State<N, Mode>) {
        self.watch_clearance(time, &s.x);
        self.sample(time, s);
        self.next = self.period;
    }

    fn flow_step(&mut self, time: HybridTime, s: &State<N, Mode>) {
        self.watch_clearance(time, &s.x);
        // A small slack so that samples at k/rate are not lost to rounding of t.
        if time.t >= self.next - sample_slack(self.period) {
            self.sample(time, s);
            while self.next <= time.t + sample_slack(self.period) {
                self.next += self.period;
            }
        }
    }

    /// HyEQ's convention: one pre-jump row (j) and one post-jump row (j + 1) per jump. The pre-jump
    /// row is not written again where the last sample is already at (t, j) (a jump at t = 0 from
    /// the start, or at a sample instant).
    fn jump(&mut self, time: HybridTime, before: &State<N, Mode>, after: &State<N, Mode>) {
        if self.trace.t.last() != Some(&time.t) || self.trace.j.last() != Some(&(time.j as i64)) {
            self.sample(time, before);
        }
        let after_time = HybridTime { t: time.t, j: time.j + 1 };
        self.sample(after_time, after);
        let kind = if after.d.k != before.d.k {
            let sch = self.system.schedule;
            EventKind::ThetaSwitch { from: sch.theta(before.d.k).to_vec(), to: sch.theta(after.d.k).to_vec() }
        } else {
            EventKind::QJump { from: before.d.q, to: after.d.q }
        };
        self.trace.events.push(Event { t: time.t, j: after_time.j as i64, position: self.example.display(&before.x), kind });
    }

    fn finish(&mut self, time: HybridTime, s: &State<N, Mode>, _why: &Termination) {
        if self.trace.t.last() != Some(&time.t) || self.trace.j.last() != Some(&(time.j as i64)) {
            self.sample(time, s);
        }
    }

    fn should_stop(&self) -> bool {
        self.interrupt.requested()
    }
}
