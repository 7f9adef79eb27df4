//! Ensembles in SIMD lanes: many runs of one example advanced in lockstep, one run per lane, for
//! the studies (Monte Carlo, the eps-sweep over several seeds). Every run keeps its own solver
//! ([`Stepper`]): its step lengths, θ schedule, cut steps, jumps and their location, samples and
//! termination are the scalar solver's own, and only the plain RK4 step of the closed loop (12)
//! with the guards at its end is computed for all lanes at once. A lane whose run ends takes the
//! next run, so no lane idles while runs remain.
//!
//! The lane formulas are the scalar ones, operation for operation (an example writes them once,
//! generic over [`Real`], in its [`LaneModel`]), and the sine is `lanes::trig::sin_cos` in both
//! paths: a run in a lane and the same run alone give the same trace bit for bit, whatever the
//! lane width or the instruction set (checked by the integration tests over whole studies).
//!
//! What stays scalar: the oscillatory laws only (the averaged and model-based laws are smooth and
//! cheap), a run that would be alone in its ensemble, and everything but the plain flow step.
//!
//! Measurement noise (`uncertainty::noise`) goes into the lanes where the example's displacement
//! has a lane formula ([`LaneModel::displace`]: S1, S2, SO(3)). Its displacements are held per
//! interval, so a lane holds the lane maps of its current interval, which its solver draws (or,
//! adversarial, computes from the state there) as it does alone. A step whose end is in the next
//! interval goes back to the solver: its guards at the end are those of the next interval's
//! logic point, which the solver computes, and so the next interval's displacements are the
//! solver's own.
//!
//! The vehicles' clearance to their obstacle is a parry query, which has no lane formula; it is
//! 1-Lipschitz in the vehicle's position, so a step whose end lies in the disk where that bound
//! rules out a new smallest clearance and a collision (`Sampler::clear_ball`) is plain, and the
//! others go to their run's sampler for the exact query, as on the scalar path.

use std::time::Instant;

use nalgebra::SVector;

use super::closed_loop::{ClosedLoop, Mode, combine_guards};
use super::{RunOutput, RunSettings, Sampler, closed_loop, initial, sample_slack, solver_options};
use crate::example::StudyExample;
use crate::math::controller::{CHAIN, Drive, Law, phase};
use crate::math::hybrid::{FlowStep, HybridSystem, Next, Observer, SolverOptions, Stages, State, Stepper, grid_after, rk4};
use crate::math::lanes::isa::{self, Isa, Kernel};
use crate::math::lanes::model::LANE_INPUTS;
use crate::math::lanes::model::{LaneModel, MAX_CONSTANTS, within};
use crate::math::lanes::{Lanes, Mask, Real, floor_nonneg};
use crate::math::manifold::exp_as_lanes;
use crate::math::plant::Plant;
use crate::math::uncertainty::displacement::{LANE_MAP, UNMOVED};
use crate::math::uncertainty::noise::interval_position;

thread_local! {
    /// Runs this thread has put into lanes (see [`entered_here`]).
    static ENTERED: std::cell::Cell<u64> = const { std::cell::Cell::new(0) };
}

/// How many runs this thread has put into lanes so far (an ensemble runs on the thread that
/// calls it): what a test or a benchmark reads to know that runs went into the lanes and not
/// alone, which their results cannot tell.
pub fn entered_here() -> u64 {
    ENTERED.with(|c| c.get())
}

/// Which lanes to run an ensemble in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LaneChoice {
    /// The instruction set the kernel is compiled for.
    pub isa: Isa,
    /// Lanes per ensemble: 1 (the scalar solver, one run after another), 2, 4, 8 or 16.
    pub width: usize,
}

impl LaneChoice {
    /// The widths an ensemble can have.
    pub const WIDTHS: [usize; 5] = [1, 2, 4, 8, 16];

    /// The widest this CPU runs well (two registers' worth).
    pub fn auto() -> LaneChoice {
        let isa = Isa::detect();
        LaneChoice { isa, width: isa.default_lanes() }
    }

    /// Each run alone, on the scalar solver.
    pub fn scalar() -> LaneChoice {
        LaneChoice { isa: Isa::Baseline, width: 1 }
    }

    /// `width` lanes on this CPU's widest instructions (`--lanes`): one of [`Self::WIDTHS`].
    pub fn with_width(width: usize) -> Result<LaneChoice, crate::error::InputError> {
        if !Self::WIDTHS.contains(&width) {
            return Err(crate::error::InputError::new("--lanes", format!("must be one of {:?} (1: each run alone), got {width}", Self::WIDTHS)));
        }
        Ok(LaneChoice { isa: if width == 1 { Isa::Baseline } else { Isa::detect() }, width })
    }

    /// `--lanes` if given, else [`Self::auto`].
    pub fn from_option(width: Option<usize>) -> Result<LaneChoice, crate::error::InputError> {
        width.map_or(Ok(Self::auto()), Self::with_width)
    }
}

/// An example's ensembles, as the erased examples call them (`Runnable::run_many`): runs every
/// job under a law in lanes (see [`run_ensemble`]). `Built::with_lanes` stores it for the
/// example's type.
pub type RunMany<const N: usize, E> = fn(Law, &[(&E, &RunSettings)], LaneChoice) -> Vec<RunOutput>;

/// Runs `jobs` under `law` in `lanes`; outputs in job order, each what `run_watched` gives alone.
pub fn run_ensemble<const N: usize, E: LaneModel<N> + StudyExample<N>>(law: Law, jobs: &[(&E, &RunSettings)], lanes: LaneChoice) -> Vec<RunOutput> {
    let mut out: Vec<Option<RunOutput>> = (0..jobs.len()).map(|_| None).collect();
    let mut in_lanes: Vec<bool> = jobs.iter().map(|&job| lanes.width > 1 && takes(law, jobs[0], job)).collect();
    // A run alone in an ensemble is slower than on the scalar solver (the kernel's work is the
    // same for one lane as for all).
    if in_lanes.iter().filter(|&&l| l).count() < 2 {
        in_lanes.fill(false);
    }
    let lane_jobs: Vec<usize> = (0..jobs.len()).filter(|&i| in_lanes[i]).collect();
    for (i, slot) in out.iter_mut().enumerate() {
        if !in_lanes[i] {
            *slot = Some(super::run_watched(jobs[i].0, law, jobs[i].1, None));
        }
    }
    if !lane_jobs.is_empty() {
        let outputs = match lanes.width {
            2 => Lockstep::<N, E, 2>::run(law, jobs, &lane_jobs, lanes.isa),
            4 => Lockstep::<N, E, 4>::run(law, jobs, &lane_jobs, lanes.isa),
            8 => Lockstep::<N, E, 8>::run(law, jobs, &lane_jobs, lanes.isa),
            16 => Lockstep::<N, E, 16>::run(law, jobs, &lane_jobs, lanes.isa),

            w => panic!("no ensemble of {w} lanes (one of {:?})", LaneChoice::WIDTHS),
        };
        for (i, o) in lane_jobs.into_iter().zip(outputs) {
            out[i] = Some(o);
        }
    }
    out.into_iter().map(|o| o.expect("every job ran")).collect()
}

/// Whether a job runs in lanes beside `first`: an oscillatory law, with the same drives
/// (oscillator and quadrature of each input) as the ensemble's first job, and with noise if and
/// only if the first has it (and then where the example displaces in lanes).
fn takes<const N: usize, E: LaneModel<N> + StudyExample<N>>(law: Law, first: (&E, &RunSettings), job: (&E, &RunSettings)) -> bool {
    let shape = |s: &RunSettings| {
        s.es.drives()
            .as_slice()
            .iter()
            .map(|d| match *d {
                Drive::Dither { oscillator, quadrature, .. } => (oscillator, quadrature, false),
                Drive::Constant(_) => (0, false, true),
            })
            .collect::<Vec<_>>()
    };
    let noise = match &job.1.noise {
        None => true,
        Some(_) => E::DISPLACES && job.0.displacement().is_some_and(|d| d.lane_map(&[0.0; 3]).is_some()),
    };
    law.is_oscillatory()
        && noise
        && job.1.noise.is_some() == first.1.noise.is_some()
        && job.1.es.oscillators.len() <= LANE_INPUTS
        && job.0.plant().inputs() <= LANE_INPUTS
        && shape(job.1) == shape(first.1)
}

/// A run in a lane: its closed loop, sampler and solver.
struct Run<'a, const N: usize, E: LaneModel<N> + StudyExample<N>> {
    job: usize,
    system: &'a ClosedLoop<'a, N, E>,
    sampler: Sampler<'a, 'static, N, E>,
    stepper: Stepper<N, Mode>,
    options: SolverOptions,
    started: Instant,
    /// The flow step the run waits for.
    step: Option<FlowStep>,
}

/// The lanes' inputs and outputs for the RK4 steps of every lane.
struct Batch<const N: usize, const W: usize> {
    law: Law,
    /// Per lane: p*, ... (`LaneModel::constants`).
    k: [Lanes<W>; MAX_CONSTANTS],
    kappa: Lanes<W>,
    delta: Lanes<W>,
    /// The drive of each input: its gain (or constant value), its oscillator and quadrature.
    gain: [Lanes<W>; LANE_INPUTS],
    drives: [Drive; LANE_INPUTS],
    inputs: usize,
    oscillators: usize,
    /// The pull: amplitude (0 without), radius, towards.
    pull: (Lanes<W>, Lanes<W>, [Lanes<W>; N]),
    /// Whether any run of the ensemble has a pull (without, its formula, zero in every lane, is
    /// not computed: for a vehicle it is the chart's inverse at the state and at `toward`).
    pulls: bool,
    // The step of each lane: from (t, x) by h to t_next.
    x: [Lanes<W>; N],
    t: Lanes<W>,
    h: Lanes<W>,
    t_next: Lanes<W>,
    q: Lanes<W>,
    /// θ_σ(i) of each input.
    theta: [Lanes<W>; LANE_INPUTS],
    /// η_k at the three stage times t, t + h/2, t + h: [stage][oscillator][component].
    eta: [[[Lanes<W>; 2]; LANE_INPUTS]; 3],
    /// V at x where `v0_known`: where the lane's state is the last step's end (the guard
    /// measured it), the first stage takes it, as the scalar path takes its memo.
    v0: Lanes<W>,
    v0_known: Mask<W>,
    // What decides whether a lane's next step is plain (see `Fast`).
    fast: Fast<W>,
    // What the last step gives.
    x_next: [Lanes<W>; N],
    /// μ - δ at x_next (the q-logic's guard), -∞ without q-logic.
    logic: Lanes<W>,
    /// V_q at x_next, from the guard (with q-logic).
    v_next: Lanes<W>,
    /// With measurement noise (all lanes, or none): per lane its hold, the interval whose
    /// displacements it holds, and their lane maps, [logic point, measured point].
    noise: bool,
    hold: Lanes<W>,
    interval: Lanes<W>,
    held: [[Lanes<W>; LANE_MAP]; 2],
    /// Per lane: the samples the kernel took since its solver last loaded it.
    sampled: Lanes<W>,
    samples: [Sample<N, W>; SAMPLES],
    /// Steps taken by the last kernel call.
    steps: usize,
    /// Per lane: steps computed since its solver last loaded it (the last one not yet taken).
    taken: Lanes<W>,
    /// Per lane: its last step waits for its solver (it was not plain, or the call ended).
    waits: [bool; W],
}

/// What the solver would check between two steps, per lane, so that the kernel can take the
/// next step itself where it is plain: the last step ended in C \ D (no jump to locate or take),
/// finite, before t_end and the next scheduled instant (a sample due at its end the kernel
/// keeps for the sampler, [`SAMPLES`] at most), within the disk
/// where the clearance (if any) changes nothing, and the oscillators' next rotation is one
/// `StageEtas` holds. A step that is not plain in some lane ends
/// the call; that lane's solver takes over, and the other lanes stay in the kernel, moved on.
#[derive(Clone, Copy)]
struct Fast<const W: usize> {
    /// The solver's step (the grid k·h).
    grid: Lanes<W>,
    t_end: Lanes<W>,
    /// The end of the current θ interval (+∞ in the last); the solver's next scheduled instant.
    switch: Lanes<W>,
    scheduled: Lanes<W>,
    /// The time from which the sampler samples (its next instant less its slack); -∞ where the
    /// sampler looks at every step (a watched run).
    sample: Lanes<W>,
    /// The sampler's next instant and its period, for the samples the kernel takes itself.
    next_sample: Lanes<W>,
    period: Lanes<W>,
    /// The disk of the plane where a step's end needs no exact clearance (`Sampler::clear_ball`;
    /// radius +∞ without a clearance, -∞ where every step needs it).
    clear_z: [Lanes<W>; 2],
    clear_r: Lanes<W>,
    bound: Lanes<W>,
    /// Steps chained by rotation since the oscillators' closed form, and the two rotations kept.
    chained: Lanes<W>,
    rot_h: [Lanes<W>; 2],
    rot: [[[Lanes<W>; 2]; LANE_INPUTS]; 4],
    /// The lanes with a run (an idle one never holds the others back).
    busy: Mask<W>,
}

/// The most samples a lane takes in the kernel before its solver sees them (a lane leaves at
/// least every `CHAIN` = 64 steps, and the paper's rates sample every 17 steps or more).
const SAMPLES: usize = 4;

/// A sample the kernel took at the end of a plain step (`Sampler::flow_step` would have taken
/// it there): the step (t, h, t_next), the state at its end and η there, so that the lane's
/// sampler takes it when the lane goes back to its solver, as it would have then.
#[derive(Clone, Copy)]
struct Sample<const N: usize, const W: usize> {
    t: Lanes<W>,
    h: Lanes<W>,
    t_next: Lanes<W>,
    x: [Lanes<W>; N],
    eta: [[Lanes<W>; 2]; LANE_INPUTS],
}

/// The most steps one kernel call takes (a bound on the work between the solvers' looks; the
/// sampler's instants come first at the paper's rates).
const MAX_FAST_STEPS: usize = 256;

/// The closed loop's field at the RK4 stages of a step in every lane (see `hybrid::Stages`: no
/// closure, so that it stays inside the kernel's instruction set).
struct KernelStages<'a, const N: usize, const W: usize, E> {
    batch: &'a Batch<N, W>,
    /// Where V at the first stage's x is known: the guard's, where the lane goes on from its last
    /// step.
    known: Mask<W>,
    example: std::marker::PhantomData<E>,
}

impl<const N: usize, const W: usize, E: LaneModel<N>> Stages<Lanes<W>, N> for KernelStages<'_, N, W, E> {
    #[inline(always)]
    fn slope(&mut self, stage: usize, y: &[Lanes<W>; N]) -> [Lanes<W>; N] {
        let b = self.batch;
        let v = if Lanes::all(self.known) {
            b.v0
        } else {
            let m = b.measured::<E>(y);
            if Lanes::all(!self.known) { m } else { Lanes::select(self.known, b.v0, m) }
        };
        self.known = Mask::splat(false);
        b.field::<E>([0, 1, 1, 2][stage], y, v)
    }
}

impl<const N: usize, const W: usize> Batch<N, W> {
    /// F(t, x) of eq. (12) at oscillator stage `stage` (0: t, 1: t + h/2, 2: t + h), as
    /// `ClosedLoop::flow_map` computes it (each u_i by `Drive::value_with`, Σ b_i θ u_i by the
    /// example's `drive`), with `v` the measured V at x.
    #[inline(always)]
    fn field<E: LaneModel<N>>(&self, stage: usize, x: &[Lanes<W>; N], v: Lanes<W>) -> [Lanes<W>; N] {
        let phase = phase(self.kappa, v);
        let mut w = [Lanes::<W>::splat(0.0); LANE_INPUTS];
        for i in 0..self.inputs {
            let u = self.drives[i].value_with(self.gain[i], phase, |o| self.eta[stage][o]);
            w[i] = self.theta[i] * u;
        }
        let f = E::drive(&self.k, x, &w);
        let mut out = f;
        if self.pulls {
            let d = E::perturbation(&self.k, x, self.pull.0, self.pull.1, &self.pull.2);
            for n in 0..N {
                out[n] = f[n] + d[n];
            }
        } else {
            // The closed loop adds its zero disturbance (which turns a -0 into 0).
            for n in 0..N {
                out[n] = f[n] + Lanes::splat(0.0);
            }
        }
        out
    }

    /// The measured value at x: V_q(p̃_M) with q-logic (and fixed-mode), W(p̃_M) without, p̃_M
    /// the measured point (x without noise), as `ClosedLoop::inputs_in` measures.
    #[inline(always)]
    fn measured<E: LaneModel<N>>(&self, x: &[Lanes<W>; N]) -> Lanes<W> {
        let p = if self.noise { E::displace(&self.held[1], x) } else { *x };
        if self.law.uses_family() { E::value_and_min(&self.k, &p, self.q).0 } else { E::w(&self.k, &p) }
    }

    /// One RK4 step from (t, x) by h in every lane (`hybrid::rk4`, as `hybrid::rk4_step`), then
    /// the q-logic's guard at its end.
    #[inline(always)]
    fn step<E: LaneModel<N>>(&mut self) {
        let mut stages = KernelStages::<N, W, E> { batch: self, known: self.v0_known, example: std::marker::PhantomData };
        let sum = rk4(&self.x, self.h, &mut stages);
        self.x_next = E::retract(&sum);
        if self.law.has_logic() {
            // μ at the logic point p̃_L, as `ClosedLoop::logic_guard` measures.
            let at = if self.noise { E::displace(&self.held[0], &self.x_next) } else { self.x_next };
            let (vq, min) = E::value_and_min(&self.k, &at, self.q);
            self.logic = vq - min - self.delta;
            self.v_next = vq;
        } else {
            self.logic = Lanes::splat(f64::NEG_INFINITY);
        }
    }

    /// Moves each lane whose next step is plain (see [`Fast`]) on to it, as the solver and
    /// `StageEtas::begin_step` would, and marks the others as waiting for their solvers; whether
    /// every busy lane moved on. Each decision is the scalar path's own formula: the guards
    /// (`closed_loop::combine_guards`), the grid (`hybrid::grid_after`), a sample's slack
    /// (`simulation::sample_slack`), the noise's interval (`noise::interval_position`).
    #[inline(always)]
    fn next_plain<E: LaneModel<N>>(&mut self) -> bool {
        let f = &mut self.fast;
        let one = Lanes::<W>::splat(1.0);
        let zero = Lanes::<W>::splat(0.0);
        let t = self.t_next;
        // The guards at the step's end; the solver's next step, to the grid or t_end.
        let (g_c, g_d) = combine_guards(t - f.switch, self.logic);
        let t_new = grid_after(t, f.grid).min(f.t_end);
        let h_new = t_new - t;
        let mut ok = zero.le(g_c) & g_d.lt(zero) & t.lt(f.t_end) & t_new.lt(f.scheduled);
        // A sample due at the step's end (`Sampler::flow_step`: t >= next - slack) is kept for
        // the sampler where a slot is free and the sampler samples by its instants (not a
        // watched run), and the next instant moves on as the sampler's loop moves it, once; a
        // second time (never at the paper's rates) goes to the solver.
        let due = !t.lt(f.sample);
        let slack = sample_slack(f.period);
        let limit = t + slack;
        let moved = Lanes::select(f.next_sample.le(limit), f.next_sample + f.period, f.next_sample);
        let keeps = self.sampled.lt(Lanes::splat(SAMPLES as f64)) & Lanes::splat(f64::NEG_INFINITY).lt(f.sample) & !moved.le(limit);
        ok = ok & (!due | keeps);
        ok = ok & f.chained.lt(Lanes::splat(f64::from(CHAIN)));
        if E::WATCHES {
            ok = ok & within(&E::watched(&self.k, &self.x_next), &f.clear_z, f.clear_r);
        }
        if self.noise {
            // The next step's end is in the interval the lane holds (`NoiseSettings::interval`).
            ok = ok & floor_nonneg(interval_position(t_new, self.hold)).eq(self.interval);
        }
        let first = h_new.eq(f.rot_h[0]);
        ok = ok & (first | h_new.eq(f.rot_h[1]));
        for n in 0..N {
            ok = ok & self.x_next[n].abs().le(f.bound);
        }
        // Only lanes with a run move on (an idle one waits, for nothing), and idle lanes never
        // hold the others back.
        let moves = ok & f.busy;
        let go_on = Lanes::all(ok | !f.busy);
        // The samples kept: the step that ends at t, before the lane moves on from it.
        let keep = due & moves;
        for (slot, sample) in self.samples.iter_mut().enumerate() {
            let here = keep & self.sampled.eq(Lanes::splat(slot as f64));
            sample.t = Lanes::select(here, self.t, sample.t);
            sample.h = Lanes::select(here, self.h, sample.h);
            sample.t_next = Lanes::select(here, t, sample.t_next);
            for n in 0..N {
                sample.x[n] = Lanes::select(here, self.x_next[n], sample.x[n]);
            }
            for o in 0..self.oscillators {
                for c in 0..2 {
                    sample.eta[o][c] = Lanes::select(here, self.eta[2][o][c], sample.eta[o][c]);
                }
            }
        }
        self.sampled = Lanes::select(keep, self.sampled + one, self.sampled);
        f.next_sample = Lanes::select(keep, moved, f.next_sample);
        f.sample = Lanes::select(keep, moved - slack, f.sample);
        // `begin_step(t, h_new)`: the stages rotate on from the last step's end by the rotation
        // kept for h_new (the first of the two that matches).
        let pick = |r0: Lanes<W>, r1: Lanes<W>| Lanes::select(first, r0, r1);
        for o in 0..self.oscillators {
            let start = self.eta[2][o];
            let (hc, hs) = (pick(f.rot[0][o][0], f.rot[1][o][0]), pick(f.rot[0][o][1], f.rot[1][o][1]));
            let (fc, fs) = (pick(f.rot[2][o][0], f.rot[3][o][0]), pick(f.rot[2][o][1], f.rot[3][o][1]));
            let (mid, end) = (exp_as_lanes(hc, hs, &start), exp_as_lanes(fc, fs, &start));
            for c in 0..2 {
                self.eta[0][o][c] = Lanes::select(moves, start[c], self.eta[0][o][c]);
                self.eta[1][o][c] = Lanes::select(moves, mid[c], self.eta[1][o][c]);
                self.eta[2][o][c] = Lanes::select(moves, end[c], self.eta[2][o][c]);
            }
        }
        f.chained = Lanes::select(moves, f.chained + one, f.chained);
        for n in 0..N {
            self.x[n] = Lanes::select(moves, self.x_next[n], self.x[n]);
        }
        self.t = Lanes::select(moves, t, self.t);
        self.h = Lanes::select(moves, h_new, self.h);
        self.t_next = Lanes::select(moves, t_new, self.t_next);
        // With noise the guard measured the logic point, not the measured one.
        if self.law.has_logic() && !self.noise {
            self.v0 = Lanes::select(moves, self.v_next, self.v0);
            self.v0_known = self.v0_known | moves;
        }
        for l in 0..W {
            self.waits[l] = !moves[l];
        }
        go_on
    }
}

/// The steps of every lane up to the first one that is not plain in some lane (see `next_plain`).
struct Steps<'b, const N: usize, const W: usize, E> {
    batch: &'b mut Batch<N, W>,
    example: std::marker::PhantomData<E>,
}

impl<const N: usize, const W: usize, E: LaneModel<N> + StudyExample<N>> Kernel for Steps<'_, N, W, E> {
    #[inline(always)]
    fn compute(&mut self) {
        let b = &mut *self.batch;
        let one = Lanes::splat(1.0);
        b.steps = 0;
        // One call site of `step` (it is most of the kernel's code).
        loop {
            b.step::<E>();
            b.taken = b.taken + one;
            b.waits = [true; W];
            b.steps += 1;
            if b.steps >= MAX_FAST_STEPS || !b.next_plain::<E>() {
                break;
            }
        }
    }
}

/// The ensemble of W lanes.
struct Lockstep<const N: usize, E, const W: usize>(std::marker::PhantomData<E>);

impl<const N: usize, E: LaneModel<N> + StudyExample<N>, const W: usize> Lockstep<N, E, W> {
    fn run(law: Law, jobs: &[(&E, &RunSettings)], which: &[usize], isa: Isa) -> Vec<RunOutput> {
        // The closed loops live here for the whole ensemble; the samplers borrow them.
        let systems: Vec<ClosedLoop<'_, N, E>> = which.iter().map(|&i| closed_loop(jobs[i].0, law, jobs[i].1)).collect();
        let first = &systems[0];
        let zero = Lanes::<W>::splat(0.0);
        let mut batch = Batch::<N, W> {
            law,
            k: [zero; MAX_CONSTANTS],
            kappa: zero,
            delta: zero,
            gain: [zero; LANE_INPUTS],
            drives: [Drive::Constant(0.0); LANE_INPUTS],
            inputs: first.plant.inputs(),
            pull: (zero, Lanes::splat(1.0), [zero; N]),
            pulls: systems.iter().any(|s| s.perturbation.is_some()),
            oscillators: first.es.oscillators.len(),
            x: [Lanes::splat(1.0); N],
            t: zero,
            h: zero,
            t_next: zero,
            q: Lanes::splat(1.0),
            theta: [zero; LANE_INPUTS],
            eta: [[[zero; 2]; LANE_INPUTS]; 3],
            v0: zero,
            v0_known: Mask::splat(false),
            fast: Fast {
                grid: Lanes::splat(1.0),
                t_end: zero,
                switch: zero,
                scheduled: zero,
                sample: zero,
                next_sample: zero,
                period: Lanes::splat(1.0),
                clear_z: [zero; 2],
                clear_r: zero,
                bound: zero,
                chained: zero,
                rot_h: [zero; 2],
                rot: [[[zero; 2]; LANE_INPUTS]; 4],
                busy: Mask::splat(false),
            },
            x_next: [zero; N],
            logic: zero,
            v_next: zero,
            noise: first.noise.is_some(),
            hold: Lanes::splat(1.0),
            interval: zero,
            held: [[zero; LANE_MAP]; 2],
            sampled: zero,
            samples: [Sample { t: zero, h: zero, t_next: zero, x: [zero; N], eta: [[zero; 2]; LANE_INPUTS] }; SAMPLES],
            steps: 0,
            taken: zero,
            waits: [true; W],
        };
        // Per lane: the state and q the last step ended in, if its V is in `v_next`.
        let mut ended: [Option<(SVector<f64, N>, usize)>; W] = [None; W];
        batch.drives[..first.drives().as_slice().len()].copy_from_slice(first.drives().as_slice());
        let mut outputs: Vec<Option<RunOutput>> = (0..which.len()).map(|_| None).collect();
        let mut lanes: [Option<Run<'_, N, E>>; W] = std::array::from_fn(|_| None);
        let mut queued = 0..which.len();
        loop {
            let mut busy = false;
            for (l, lane) in lanes.iter_mut().enumerate() {
                // A lane that the kernel moved on needs nothing from its solver.
                if !batch.waits[l] {
                    busy = true;
                    continue;
                }
                // Ask the lane's run for its next flow step; a run that ends gives its lane to the next.
                loop {
                    if lane.is_none() {
                        let Some(j) = queued.next() else { break };
                        *lane = Some(Self::enter(&mut batch, l, j, jobs[which[j]].0, jobs[which[j]].1, &systems[j]));
                        ended[l] = None;
                    }
                    let run = lane.as_mut().expect("a run is in the lane");
                    match run.stepper.advance(run.system, &run.options, &mut run.sampler) {
                        Next::Flow(step) => {
                            Self::load(&mut batch, l, run, step);
                            busy = true;
                            break;
                        }
                        Next::Done(solution) => {
                            let run = lane.take().expect("the run ended");
                            let wall = run.started.elapsed().as_secs_f64();
                            outputs[run.job] = Some(run.sampler.output(&solution, wall));
                        }
                    }
                }
                match lane {
                    // V at the start of the lane's step is known if it goes on from the last
                    // step's end.
                    Some(run) => {
                        let carried = law.has_logic() && !batch.noise && ended[l].is_some_and(|(x, q)| x == run.stepper.state().x && q == run.stepper.state().d.q);
                        batch.v0.0[l] = batch.v_next.0[l];
                        batch.v0_known.0[l] = carried;
                    }
                    None => {
                        // An idle lane computes a harmless step that nobody reads.
                        batch.h.0[l] = 0.0;
                        batch.fast.busy.0[l] = false;
                        batch.v0_known.0[l] = true;
                    }
                }
            }
            if !busy {
                break;
            }
            isa::run::<W, _>(isa, &mut Steps::<N, W, E> { batch: &mut batch, example: std::marker::PhantomData });
            for (l, lane) in lanes.iter_mut().enumerate() {
                ended[l] = None;
                if !batch.waits[l] {
                    continue;
                }
                if let Some(run) = lane.as_mut() {
                    let mut step = run.step.take().expect("the lane's step was loaded");
                    Self::replay_samples(&mut batch, l, run);
                    let extra = batch.taken.0[l] as u64 - 1;
                    if extra > 0 {
                        // The kernel went on with plain steps: the run is at the last one's start.
                        step = FlowStep { t: batch.t.0[l], h: batch.h.0[l], t_next: batch.t_next.0[l] };
                        let x = SVector::<f64, N>::from_fn(|n, _| batch.x[n].0[l]);
                        run.stepper.take_plain_steps(extra, x, step);
                        run.system.take_chained_etas(extra as u32, step.t, step.h, |stage, o| nalgebra::Vector2::new(batch.eta[stage][o][0].0[l], batch.eta[stage][o][1].0[l]));
                    }
                    let x = SVector::<f64, N>::from_fn(|n, _| batch.x_next[n].0[l]);
                    ended[l] = Some((x, run.stepper.state().d.q));
                    let d = run.stepper.state().d;
                    let crossed = run.system.noise.as_ref().is_some_and(|n| n.settings.interval(step.t_next) != n.settings.interval(step.t));
                    let guards = if crossed {
                        // The guards at the end are the next interval's (see the module's notes).
                        run.system.guards(step.t_next, &State { x, d })
                    } else {
                        combine_guards(run.system.schedule_guard(step.t_next, d.k), batch.logic.0[l])
                    };
                    run.stepper.flowed(run.system, &run.options, &mut run.sampler, x, guards);
                }
            }
        }
        outputs.into_iter().map(|o| o.expect("every run of the ensemble ended")).collect()
    }

    /// Hands the samples the kernel kept in lane `l` to its run's sampler, in order, each with
    /// the oscillators of its step as the sampler would have found them (`StageEtas::at` at the
    /// step's end).
    fn replay_samples(batch: &mut Batch<N, W>, l: usize, run: &mut Run<'_, N, E>) {
        let (time, d) = (run.stepper.time(), run.stepper.state().d);
        for sample in &batch.samples[..batch.sampled.0[l] as usize] {
            run.system.take_chained_etas(0, sample.t.0[l], sample.h.0[l], |_, o| nalgebra::Vector2::new(sample.eta[o][0].0[l], sample.eta[o][1].0[l]));
            let x = SVector::<f64, N>::from_fn(|n, _| sample.x[n].0[l]);
            run.sampler.flow_step(crate::math::hybrid::HybridTime { t: sample.t_next.0[l], j: time.j }, &State { x, d });
        }
        batch.sampled.0[l] = 0.0;
    }

    /// Puts run `j` into lane `l`: its constants, gains and pull.
    fn enter<'a>(batch: &mut Batch<N, W>, l: usize, j: usize, example: &'a E, settings: &'a RunSettings, system: &'a ClosedLoop<'a, N, E>) -> Run<'a, N, E> {
        let k = example.constants();
        for (c, v) in batch.k.iter_mut().zip(k) {
            c.0[l] = v;
        }
        batch.kappa.0[l] = settings.es.kappa;
        batch.delta.0[l] = settings.delta;
        for (i, d) in system.drives().as_slice().iter().enumerate() {
            batch.gain[i].0[l] = match *d {
                Drive::Constant(u) => u,
                Drive::Dither { gain, .. } => gain,
            };
        }
        let (a, r) = system.perturbation.unwrap_or((0.0, 1.0));
        let toward = system.toward.unwrap_or_else(|| example.bad_point());
        batch.pull.0.0[l] = a;
        batch.pull.1.0[l] = r;
        for n in 0..N {
            batch.pull.2[n].0[l] = toward[n];
        }
        ENTERED.with(|c| c.set(c.get() + 1));
        let mut sampler = Sampler::new(system, example, batch.law, settings, None);
        let stepper = Stepper::start(system, initial(example, settings), &mut sampler);
        Run { job: j, system, sampler, stepper, options: solver_options(batch.law, settings), started: Instant::now(), step: None }
    }

    /// Loads lane `l` with the state, θ, q and the stage oscillators of `run`'s step.
    fn load(batch: &mut Batch<N, W>, l: usize, run: &mut Run<'_, N, E>, step: FlowStep) {
        let s = run.stepper.state();
        for n in 0..N {
            batch.x[n].0[l] = s.x[n];
        }
        batch.t.0[l] = step.t;
        batch.h.0[l] = step.h;
        batch.t_next.0[l] = step.t_next;
        batch.q.0[l] = s.d.q as f64;
        // What the solver checks between steps (see `Fast`).
        let f = &mut batch.fast;
        f.busy.0[l] = true;
        f.grid.0[l] = run.options.step;
        f.t_end.0[l] = run.options.t_end;
        f.bound.0[l] = run.options.divergence_bound;
        f.switch.0[l] = run.system.schedule.times.get(s.d.k).copied().unwrap_or(f64::INFINITY);
        f.scheduled.0[l] = run.stepper.scheduled().unwrap_or(f64::INFINITY);
        let quiet = run.sampler.quiet();
        f.sample.0[l] = quiet.map_or(f64::NEG_INFINITY, |q| q.until);
        f.next_sample.0[l] = quiet.map_or(f64::INFINITY, |q| q.next);
        f.period.0[l] = quiet.map_or(1.0, |q| q.period);
        match quiet.and_then(|q| q.clear_within) {
            // A clearance the lane model cannot watch: every step goes to the sampler.
            Some(_) if !E::WATCHES => f.sample.0[l] = f64::NEG_INFINITY,
            Some((z, r)) => {
                f.clear_z[0].0[l] = z[0];
                f.clear_z[1].0[l] = z[1];
                f.clear_r.0[l] = r;
            }
            None => f.clear_r.0[l] = f64::INFINITY,
        }
        let (chained, rotations) = run.system.etas_chain();
        f.chained.0[l] = chained as f64;
        for (e, r) in rotations.iter().enumerate() {
            f.rot_h[e].0[l] = r.h;
            for (o, (half, full)) in r.half.iter().zip(&r.full).enumerate() {
                f.rot[e][o][0].0[l] = half.0;
                f.rot[e][o][1].0[l] = half.1;
                f.rot[2 + e][o][0].0[l] = full.0;
                f.rot[2 + e][o][1].0[l] = full.1;
            }
        }
        let theta = run.system.schedule.theta(s.d.k);
        for i in 0..batch.inputs {
            batch.theta[i].0[l] = run.system.plant.direction_of(i).map_or(1.0, |k| theta[k] as f64);
        }
        // At the stage times as `rk4_step` computes them, t, t + 0.5 h and t + h, which
        // `begin_step` prepared.
        for stage in 0..3 {
            let etas = run.system.stage_etas(stage);
            for (o, e) in etas.iter().enumerate() {
                batch.eta[stage][o][0].0[l] = e[0];
                batch.eta[stage][o][1].0[l] = e[1];
            }
        }
        if let Some(n) = &run.system.noise {
            // The displacements of the step's interval, as its first stage would ask for them.
            let k = n.settings.interval(step.t);
            let held = run.system.held_at(k, &s.x, s.d.q);
            let map = |budget: f64, w: &[f64; 3]| if budget > 0.0 { n.displacement.lane_map(w).expect("`takes` checked the lane map") } else { UNMOVED };
            let maps = [map(n.settings.logic, &held.logic), map(n.settings.measurement, &held.measurement)];
            for (lanes, m) in batch.held.iter_mut().zip(maps) {
                for (c, v) in lanes.iter_mut().zip(m) {
                    c.0[l] = v;
                }
            }
            batch.hold.0[l] = n.settings.hold;
            batch.interval.0[l] = k as f64;
        }
        batch.taken.0[l] = 0.0;
        run.step = Some(step);
    }
}
