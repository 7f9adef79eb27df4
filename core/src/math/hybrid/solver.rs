//! The solver of a hybrid system: fixed-step classical Runge-Kutta (order 4) during flows,
//! state-triggered jumps located by root finding on the jump guard, time-triggered discontinuities
//! hit exactly, and the termination causes of HyEQ plus numerical guards.
//!
//! A state-triggered jump inside a step is found by Illinois (regula falsi) on
//! `sigma -> jump_guard(t + sigma, RK4(x, sigma))`: the guard is evaluated along the integrator's own
//! one-step solution, so the located crossing is as accurate as the flow itself.

use std::collections::VecDeque;

use nalgebra::SVector;

use super::{HybridSystem, HybridTime, Observer, State, Termination};
use crate::math::lanes::{Real, floor_nonneg};

/// What to do on C ∩ D, where both flowing and jumping are allowed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Priority {
    /// Jump whenever the state is in D (HyEQ's `rule = 1`, the default).
    #[default]
    Jump,
    /// Flow while the state is in C; jump only from D \ C (HyEQ's `rule = 2`).
    Flow,
}

/// Numerical settings of [`simulate`].
#[derive(Debug, Clone, PartialEq)]
pub struct SolverOptions {
    /// Fixed step h of the integrator (seconds): steps end on the grid k·h, and are only ever
    /// shortened, to land on t_end, on a scheduled discontinuity or on a located jump.
    pub step: f64,
    /// Stop at this time.
    pub t_end: f64,
    /// Stop before the jump that would exceed this count.
    pub j_max: u64,
    /// What to do on C ∩ D.
    pub priority: Priority,
    /// Zeno guard: stop if more than `zeno_jumps` jumps happen within `zeno_window` seconds.
    pub zeno_jumps: usize,
    /// The window (seconds) of the Zeno guard.
    pub zeno_window: f64,
    /// Width of the time bracket at which jump location stops (seconds).
    pub event_tolerance: f64,
    /// A state with a component larger than this in magnitude is treated as divergent.
    pub divergence_bound: f64,
}

impl Default for SolverOptions {
    fn default() -> Self {
        SolverOptions { step: 1e-3, t_end: 1.0, j_max: u64::MAX, priority: Priority::Jump, zeno_jumps: 100, zeno_window: 1e-6, event_tolerance: 1e-11, divergence_bound: 1e12 }
    }
}

/// The end of a simulated solution.
#[derive(Debug, Clone)]
pub struct Solution<const N: usize, Dsc> {
    /// The hybrid time (t, j) at the end.
    pub time: HybridTime,
    /// The state at the end.
    pub state: State<N, Dsc>,
    /// Why the solution stopped.
    pub termination: Termination,
    /// Flow steps taken (including the shortened ones and not counting root-finding trials).
    pub steps: u64,
}

/// One classical RK4 step of length `h` from `(t, x)` with discrete state `d`, then retracted: [`rk4`]
/// with F at the stage times t, t + h/2, t + h/2, t + h.
pub fn rk4_step<const N: usize, H: HybridSystem<N>>(sys: &H, t: f64, x: &SVector<f64, N>, d: &H::Discrete, h: f64) -> SVector<f64, N> {
    let mut flow = Flow { sys, times: [t, t + 0.5 * h, t + 0.5 * h, t + h], d };
    let sum = rk4(&x.data.0[0], h, &mut flow);
    sys.retract(&SVector::from(sum))
}

/// F of a hybrid system at [`rk4_step`]'s stage times.
struct Flow<'a, H: HybridSystem<N>, const N: usize> {
    sys: &'a H,
    times: [f64; 4],
    d: &'a H::Discrete,
}

impl<H: HybridSystem<N>, const N: usize> Stages<f64, N> for Flow<'_, H, N> {
    #[inline(always)]
    fn slope(&mut self, stage: usize, y: &[f64; N]) -> [f64; N] {
        self.sys.flow_map(self.times[stage], &SVector::from(*y), self.d).data.0[0]
    }
}

/// The vector field at the four stages of [`rk4`]. A trait with an `#[inline(always)]` method
/// rather than a closure: the ensembles' kernel is compiled per instruction set
/// (`lanes::isa::Kernel`), and a closure is a function of its own that LLVM may leave out of
/// line, compiled for the baseline instruction set (it did: the lanes ran at half speed).
pub trait Stages<R: Real, const N: usize> {
    /// F at stage `stage` (0: x itself; 1, 2: x + h/2 k1, x + h/2 k2; 3: x + h k3) at `y`.
    fn slope(&mut self, stage: usize, y: &[R; N]) -> [R; N];
}

/// The classical Runge-Kutta combination x + h/6 (k1 + 2 k2 + 2 k3 + k4), before retraction:
/// `stages.slope(stage, y)` is F at stage 0 (x itself), 1 and 2 (x + h/2 k1, x + h/2 k2) and 3 (x + h k3).
/// Written once over the lanes' [`Real`], so that the scalar solver ([`rk4_step`]) and the
/// ensembles' kernel (`simulation::lanes`, one run per SIMD lane) step with the same operations in
/// the same order, bit for bit. The stages are a loop, not written out: a kernel's closed loop is
/// then compiled once instead of four times.
#[inline(always)]
pub fn rk4<R: Real, const N: usize, S: Stages<R, N>>(x: &[R; N], h: R, stages: &mut S) -> [R; N] {
    let (half, two) = (R::splat(0.5) * h, R::splat(2.0));
    let mut k = [R::splat(0.0); N];
    let mut acc = k;
    for stage in 0..4 {
        let mut y = *x;
        if stage > 0 {
            let by = if stage == 3 { h } else { half };
            for n in 0..N {
                y[n] = x[n] + k[n] * by;
            }
        }
        k = stages.slope(stage, &y);
        for n in 0..N {
            acc[n] = match stage {
                0 => k[n],
                3 => acc[n] + k[n],
                _ => acc[n] + k[n] * two,
            };
        }
    }
    let sixth = h / R::splat(6.0);
    let mut sum = *x;
    for n in 0..N {
        sum[n] = x[n] + acc[n] * sixth;
    }
    sum
}

/// Simulates `sys` from `s0` at (0, 0) until a termination cause, reporting to `observer`.
///
/// Each pass either jumps or flows one step, as HyEQ's solver does: from a state in D it jumps
/// (with [`Priority::Jump`]; with [`Priority::Flow`] only from D \ C), from a state in C it flows,
/// and from a state in neither the solution ends with [`Termination::LeftDomain`].
///
/// # Where a located jump happens (the jump-location contract)
///
/// When a flow step ends inside D but started outside it, the solver locates the crossing time
/// t* to within [`SolverOptions::event_tolerance`] on the integrator's own one-step solution, and
/// the jump map G is applied at t* to one of these points, the first whose image G(x) lies in
/// C ∪ D (so that the solution can go on):
///
/// 1. x_b, the first located point in D (`jump_guard >= 0`): what the jump map sees normally;
/// 2. a point of the crossing that both guards allow (in C ∩ D), found by bisecting the bracket
///    down to adjacent floating-point times, the latest such point;
/// 3. x_a, the last located point before D (at most `event_tolerance` earlier, on C's side), as
///    DifferentialEquations.jl's default `LeftRootFind` does; G then sees a point that is in D
///    only up to the event tolerance.
///
/// If no image lies in C ∪ D, the jump is taken from x_b and the solution ends after it. (With
/// [`Priority::Flow`] this applies only when x_b is outside C; from x_b ∈ C ∩ D the solution
/// flows on.) The
/// second and third points matter for sets whose boundaries meet where the flow crosses them, as
/// in the textbook bouncing ball, C = {h >= 0}, D = {h <= 0, v <= 0}, G(h, v) = (h, -e v): x_b has
/// h ≈ -1e-12 < 0, so G(x_b) is in neither set, while G of a point with h = 0 (or of x_a, h > 0) is
/// in C. Systems whose jump map moves the state into C (the q-logic, which resets μ to 0) always
/// jump from x_b.
///
/// # Example
///
/// The textbook bouncing ball with its textbook sets, dropped from 1 m: its first impact is at
/// sqrt(2 h0 / g), and it goes on bouncing.
///
/// ```
/// use nalgebra::Vector2;
/// use synseek_core::math::hybrid::{HybridArc, SolverOptions, State, Termination, simulate};
/// use synseek_core::math::hybrid::test_models::TextbookBall;
///
/// let ball = TextbookBall { gravity: 9.81, restitution: 0.8 };
/// let opts = SolverOptions { step: 1e-3, t_end: 10.0, j_max: 5, ..Default::default() };
/// let mut arc = HybridArc::new();
/// let end = simulate(&ball, State { x: Vector2::new(1.0, 0.0), d: () }, &opts, &mut arc);
/// assert_eq!(end.termination, Termination::JumpsReached);
/// let first = arc.jumps().next().unwrap();
/// assert!((first.0.time.t - (2.0f64 / 9.81).sqrt()).abs() < 1e-10);
/// ```
pub fn simulate<const N: usize, H, O>(sys: &H, s0: State<N, H::Discrete>, opts: &SolverOptions, observer: &mut O) -> Solution<N, H::Discrete>
where
    H: HybridSystem<N>,
    O: Observer<N, H::Discrete>,
{
    let mut run = Stepper::start(sys, s0, observer);
    loop {
        match run.advance(sys, opts, observer) {
            Next::Flow(step) => {
                let x = rk4_step(sys, step.t, &run.state().x, &run.state().d, step.h);
                let guards = sys.guards(step.t_next, &State { x, d: run.state().d });
                run.flowed(sys, opts, observer, x, guards);
            }
            Next::Done(solution) => return solution,
        }
    }
}

/// A flow step that [`Stepper::advance`] asks for: RK4 of length `h` from the current state at
/// `t`, ending at `t_next` (which `t + h` need not equal to the last bit). `begin_step(t, h)` has
/// been called.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlowStep {
    /// The step's start.
    pub t: f64,
    /// Its length.
    pub h: f64,
    /// Its end, where the guards are evaluated.
    pub t_next: f64,
}

/// What a solution in progress needs next.
#[derive(Debug, Clone)]
pub enum Next<const N: usize, Dsc> {
    /// A flow step, to be computed and handed to [`Stepper::flowed`].
    Flow(FlowStep),
    /// The solution has ended.
    Done(Solution<N, Dsc>),
}

/// [`simulate`] as a machine that stops before each plain flow step, so that the steps of many
/// solutions can be computed together (the ensembles of `simulation::lanes`, one solution per
/// SIMD lane) while everything else, jumps and their location included, runs here, the same for
/// all. Fed with `rk4_step` and `guards` of the step it asks for, it is [`simulate`] exactly.
#[derive(Debug, Clone)]
pub struct Stepper<const N: usize, Dsc> {
    time: HybridTime,
    s: State<N, Dsc>,
    steps: u64,
    recent_jumps: VecDeque<f64>,
    /// The guards at the end of the last flow step, which are those of the current state.
    cached: Option<(f64, f64)>,
    /// The jump decided at the end of the last flow step (a located crossing): its image and the
    /// image's guards, so that neither is computed twice.
    located: Option<(State<N, Dsc>, (f64, f64))>,
    /// `next_scheduled` as last asked, with the jump count it was asked at.
    scheduled: Option<(u64, Option<f64>)>,
    /// The step asked for: it, whether it starts in D, whether it ends on a scheduled instant.
    asked: Option<(FlowStep, bool, bool)>,
}

impl<const N: usize, Dsc: Copy + PartialEq + std::fmt::Debug> Stepper<N, Dsc> {
    /// A solution of `sys` from `s0` at (0, 0) (retracted onto the manifold), started on `observer`.
    pub fn start<H, O>(sys: &H, s0: State<N, Dsc>, observer: &mut O) -> Self
    where
        H: HybridSystem<N, Discrete = Dsc>,
        O: Observer<N, Dsc>,
    {
        let time = HybridTime { t: 0.0, j: 0 };
        let s = State { x: sys.retract(&s0.x), d: s0.d };
        observer.start(time, &s);
        Stepper { time, s, steps: 0, recent_jumps: VecDeque::new(), cached: None, located: None, scheduled: None, asked: None }
    }

    /// The current state.
    pub fn state(&self) -> &State<N, Dsc> {
        &self.s
    }

    /// The current hybrid time.
    pub fn time(&self) -> HybridTime {
        self.time
    }

    /// The next scheduled instant as the solver last asked `next_scheduled` (what cuts its
    /// steps), if any.
    pub fn scheduled(&self) -> Option<f64> {
        self.scheduled.and_then(|(_, ts)| ts)
    }

    /// Takes over `extra` plain flow steps computed elsewhere after the one asked for (the
    /// lanes of `simulation::lanes`, which take them only where `advance` and `flowed` would
    /// have done nothing but step: no jump, cut, sample or termination): the state is now `x` at
    /// `step.t`, and `step` is the flow step asked for, whose start is in C \ D.
    pub(crate) fn take_plain_steps(&mut self, extra: u64, x: SVector<f64, N>, step: FlowStep) {
        assert!(self.asked.is_some(), "a flow step was asked for");
        self.time.t = step.t;
        self.s.x = x;
        self.steps += extra;
        self.cached = None;
        self.asked = Some((step, false, false));
    }

    /// Takes the jumps that are due and checks the termination causes, up to the next flow step
    /// (after `begin_step`) or the end.
    pub fn advance<H, O>(&mut self, sys: &H, opts: &SolverOptions, observer: &mut O) -> Next<N, Dsc>
    where
        H: HybridSystem<N, Discrete = Dsc>,
        O: Observer<N, Dsc>,
    {
        assert!(self.asked.is_none(), "the last flow step asked for was not handed back");
        let (time, s) = (&mut self.time, &mut self.s);
        let termination = loop {
            if observer.should_stop() {
                break Termination::Interrupted { t: time.t };
            }
            if !is_finite(&s.x, opts.divergence_bound) {
                break Termination::NonFinite { t: time.t };
            }
            let pending = self.located.take();
            // The guards at the end of the last flow step are those of this state: reuse them.
            let (g_c, g_d) = self.cached.take().unwrap_or_else(|| sys.guards(time.t, s));
            let (in_c, in_d) = (g_c >= 0.0, g_d >= 0.0);
            if pending.is_some() || (in_d && (opts.priority == Priority::Jump || !in_c)) {
                if time.j >= opts.j_max {
                    break Termination::JumpsReached;
                }
                let (after, after_guards) = match pending {
                    Some((after, g)) => (after, Some(g)),
                    None => (sys.jump_map(time.t, s), None),
                };
                observer.jump(*time, s, &after);
                *s = after;
                time.j += 1;
                self.cached = after_guards;
                self.recent_jumps.push_back(time.t);
                if self.recent_jumps.len() > opts.zeno_jumps {
                    let oldest = self.recent_jumps.pop_front().unwrap_or(time.t);
                    if time.t - oldest <= opts.zeno_window {
                        break Termination::Zeno { t: time.t, jumps: opts.zeno_jumps, window: opts.zeno_window };
                    }
                }
                continue;
            }
            if !in_c {
                break Termination::LeftDomain { t: time.t };
            }
            if time.t >= opts.t_end {
                break Termination::TimeReached;
            }

            // One flow step to the next point k·h of the global grid (so that runs with the same
            // step sample at the same instants even after a jump inside a step), cut short to
            // land exactly on t_end or on the next scheduled change.
            let mut t_next = grid_after(time.t, opts.step).min(opts.t_end);
            let mut on_schedule = false;
            // The next scheduled instant only changes once it is reached, or with a jump.
            if self.scheduled.is_none_or(|(since, ts)| since != time.j || ts.is_some_and(|ts| time.t >= ts)) {
                self.scheduled = Some((time.j, sys.next_scheduled(time.t)));
            }
            if let Some((_, Some(ts))) = self.scheduled {
                if ts <= t_next {
                    t_next = ts;
                    on_schedule = true;
                }
            }
            let h = t_next - time.t;
            sys.begin_step(time.t, h);
            let step = FlowStep { t: time.t, h, t_next };
            self.asked = Some((step, in_d, on_schedule));
            return Next::Flow(step);
        };
        observer.finish(*time, s, &termination);
        Next::Done(Solution { time: *time, state: *s, termination, steps: self.steps })
    }

    /// Ends the flow step [`Self::advance`] asked for, given its RK4 result `x_next` and the
    /// guards `end` there: locates a jump inside the step, if the flow entered D.
    pub fn flowed<H, O>(&mut self, sys: &H, opts: &SolverOptions, observer: &mut O, mut x_next: SVector<f64, N>, end: (f64, f64))
    where
        H: HybridSystem<N, Discrete = Dsc>,
        O: Observer<N, Dsc>,
    {
        let (FlowStep { h, mut t_next, .. }, in_d, on_schedule) = self.asked.take().expect("a flow step was asked for");
        let (time, s) = (&mut self.time, &mut self.s);
        self.steps += 1;
        let next = State { x: x_next, d: s.d };
        self.cached = Some(end);
        // A step cut at a scheduled instant ends in D by the schedule alone unless the state
        // entered D too: only then is there a crossing inside the step to locate. (Locating it
        // anyway ends on the step's end after some 35 trial steps, with the same jump.)
        let entered = end.1 >= 0.0 && !in_d && (!on_schedule || sys.state_jump_guard(t_next, &next) >= 0.0);
        if entered {
            // The flow entered D inside this step: move to the crossing.
            let (sigma_a, sigma_b) = locate_crossing(sys, time.t, s, h, opts.event_tolerance);
            if sigma_b < h {
                t_next = time.t + sigma_b;
                x_next = rk4_step(sys, time.t, &s.x, &s.d, sigma_b);
                self.cached = None;
            }
            let b = State { x: x_next, d: s.d };
            let guards_b = self.cached.unwrap_or_else(|| sys.guards(t_next, &b));
            self.cached = Some(guards_b);
            if guards_b.1 >= 0.0 && (opts.priority == Priority::Jump || guards_b.0 < 0.0) {
                let jump = place_jump(sys, time.t, s, (sigma_a, sigma_b), (t_next, b, guards_b));
                t_next = jump.t;
                x_next = jump.before.x;
                self.cached = Some(jump.before_guards);
                self.located = Some((jump.after, jump.after_guards));
            }
        }
        time.t = t_next;
        s.x = x_next;
        observer.flow_step(*time, s);
    }
}

/// Whether guards (flow, jump) put a state in C ∪ D.
fn in_c_or_d((c, d): (f64, f64)) -> bool {
    c >= 0.0 || d >= 0.0
}

/// A located jump: the point it is taken from (at time `t`), G's image of it, and both guards.
struct PlacedJump<const N: usize, Dsc> {
    t: f64,
    before: State<N, Dsc>,
    before_guards: (f64, f64),
    after: State<N, Dsc>,
    after_guards: (f64, f64),
}

/// Chooses the point of a located crossing that G is applied to (the contract on [`simulate`]):
/// x_b if G(x_b) ∈ C ∪ D, else the latest point of C ∩ D in the bracket whose image is, else x_a
/// if its image is, else x_b. `bracket` holds the step lengths (σ_a, σ_b) from `s` at `t`.
fn place_jump<const N: usize, H: HybridSystem<N>>(
    sys: &H,
    t: f64,
    s: &State<N, H::Discrete>,
    (sigma_a, sigma_b): (f64, f64),
    (t_b, b, guards_b): (f64, State<N, H::Discrete>, (f64, f64)),
) -> PlacedJump<N, H::Discrete> {
    let jump_from = |tp: f64, p: State<N, H::Discrete>, gp: (f64, f64)| {
        let after = sys.jump_map(tp, &p);
        let after_guards = sys.guards(tp, &after);
        PlacedJump { t: tp, before: p, before_guards: gp, after, after_guards }
    };
    let at_b = jump_from(t_b, b, guards_b);
    if in_c_or_d(at_b.after_guards) {
        return at_b;
    }
    let point = |sigma: f64| {
        let p = State { x: rk4_step(sys, t, &s.x, &s.d, sigma), d: s.d };
        let g = sys.guards(t + sigma, &p);
        (p, g)
    };
    // Bisect on the jump guard down to adjacent floating-point step lengths, keeping the latest
    // trial point that both guards allow.
    let (mut lo, mut hi) = (sigma_a, sigma_b);
    let mut both: Option<(f64, State<N, H::Discrete>, (f64, f64))> = None;
    for _ in 0..128 {
        let mid = 0.5 * (lo + hi);
        if !(mid > lo && mid < hi) {
            break;
        }
        let (p, g) = point(mid);
        if g.0 >= 0.0 && g.1 >= 0.0 && both.as_ref().is_none_or(|(sb, _, _)| mid > *sb) {
            both = Some((mid, p, g));
        }
        if g.1 >= 0.0 { hi = mid } else { lo = mid }
    }
    if let Some((sigma, p, g)) = both {
        let jump = jump_from(t + sigma, p, g);
        if in_c_or_d(jump.after_guards) {
            return jump;
        }
    }
    let (a, guards_a) = point(sigma_a);
    let at_a = jump_from(t + sigma_a, a, guards_a);
    if in_c_or_d(at_a.after_guards) {
        return at_a;
    }
    at_b
}

/// The smallest step length `sigma` in (0, h] (to within `tol`) at which the one-step solution
/// from `s` enters D, given that it is outside D at 0 and inside at h, as the bracket (σ_a, σ_b):
/// the state at σ_a is outside D, the state at σ_b inside, and σ_b - σ_a <= tol (or the bracket
/// could not shrink further).
fn locate_crossing<const N: usize, H: HybridSystem<N>>(sys: &H, t: f64, s: &State<N, H::Discrete>, h: f64, tol: f64) -> (f64, f64) {
    let guard = |sigma: f64| {
        let x = rk4_step(sys, t, &s.x, &s.d, sigma);
        sys.jump_guard(t + sigma, &State { x, d: s.d })
    };
    // Bracket [a, b] with guard(a) < 0 <= guard(b); Illinois keeps it shrinking from both sides.
    let (mut a, mut b) = (0.0, h);
    let (mut ga, mut gb) = (sys.jump_guard(t, s), guard(h));
    let mut side = 0i8;
    for _ in 0..200 {
        if b - a <= tol {
            break;
        }
        let mut c = if ga.is_finite() && gb.is_finite() && gb != ga { b - gb * (b - a) / (gb - ga) } else { 0.5 * (a + b) };
        if !(c > a && c < b) {
            c = 0.5 * (a + b);
        }
        let gc = guard(c);
        if gc >= 0.0 {
            b = c;
            gb = gc;
            if side == 1 {
                ga *= 0.5;
            }
            side = 1;
        } else {
            a = c;
            ga = gc;
            if side == -1 {
                gb *= 0.5;
            }
            side = -1;
        }
    }
    (a, b)
}

/// The first grid point k·h after t (by more than a rounding error), for the solver and the
/// ensembles' kernel alike. The slack 1e-9 on t / h keeps a t that fell a rounding error short of
/// a grid point from taking a step of that rounding error; where t / h is so large that 1e-9 is
/// below its own rounding (t = 16384 s with h = 1e-4 s: t / h = 1.6e8, whose last bit is 3e-8), the
/// point found can be t itself, and the solver would take steps of length 0 for ever: there the
/// next point is taken (one is enough while h is more than the rounding of t).
#[inline(always)]
pub fn grid_after<R: Real>(t: R, h: R) -> R {
    let k = floor_nonneg(t / h + R::splat(GRID_SLACK)) + R::splat(1.0);
    let point = k * h;
    R::select(point.le(t), (k + R::splat(1.0)) * h, point)
}

/// The relative slack of [`grid_after`].
const GRID_SLACK: f64 = 1e-9;

fn is_finite<const N: usize>(x: &SVector<f64, N>, bound: f64) -> bool {
    x.iter().all(|v| v.is_finite() && v.abs() <= bound)
}
