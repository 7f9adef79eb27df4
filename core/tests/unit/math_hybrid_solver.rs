//! The tests of `math::hybrid::solver` (src/math/hybrid/solver.rs), from outside the crate: they use its public API (and `synseek_core::internals`).

use nalgebra::{Vector1, Vector2};
use synseek_core::math::hybrid::{HybridSystem, HybridTime, Observer, State, Termination};

use synseek_core::internals::grid_after;
use synseek_core::math::hybrid::HybridArc;
use synseek_core::math::hybrid::NoObserver;
use synseek_core::math::hybrid::test_models::{BouncingBall, DecayTimer, Harmonic, Switched, TextbookBall};
use synseek_core::math::hybrid::*;

/// Records jump times.
#[derive(Default)]
struct Jumps(Vec<f64>, Vec<f64>);
impl<const N: usize, D> Observer<N, D> for Jumps {
    fn jump(&mut self, time: HybridTime, _b: &State<N, D>, _a: &State<N, D>) {
        self.0.push(time.t);
    }
    fn flow_step(&mut self, time: HybridTime, _s: &State<N, D>) {
        self.1.push(time.t);
    }
}

#[test]
fn located_jump_matches_closed_form_crossing_time() {
    let sys = DecayTimer { level: 0.3 };
    let opts = SolverOptions { step: 0.01, t_end: 1.5, ..Default::default() };
    let mut obs = Jumps::default();
    let s0 = State { x: Vector1::new(1.0), d: 0 };
    let sol = simulate(&sys, s0, &opts, &mut obs);
    let exact = (1.0f64 / 0.3).ln();
    assert_eq!(sol.termination, Termination::TimeReached);
    assert_eq!(obs.0.len(), 1, "one crossing before t = 1.5");
    assert!((obs.0[0] - exact).abs() < 1e-9, "jump at {} vs ln(1/0.3) = {exact}", obs.0[0]);
}

#[test]
fn halving_the_step_divides_the_error_by_about_two_to_the_fourth() {
    let err = |h: f64| {
        let opts = SolverOptions { step: h, t_end: 5.0, ..Default::default() };
        let s0 = State { x: Vector2::new(1.0, 0.0), d: () };
        let sol = simulate(&Harmonic, s0, &opts, &mut NoObserver);
        let exact = Vector2::new(5.0f64.cos(), -5.0f64.sin());
        (sol.state.x - exact).norm()
    };
    let ratio = err(0.05) / err(0.025);
    // Classical RK4 has global order 4: the ratio tends to 2^4 = 16 as h -> 0.
    assert!((ratio - 16.0).abs() < 1.0, "error ratio {ratio}");
}

#[test]
fn scheduled_switches_are_hit_exactly() {
    let times = vec![0.123456789, 0.5, 0.75 + 1e-7];
    let sys = Switched { times: times.clone() };
    let opts = SolverOptions { step: 0.01, t_end: 1.0, ..Default::default() };
    let mut obs = Jumps::default();
    let sol = simulate(&sys, State { x: Vector1::new(0.0), d: 0 }, &opts, &mut obs);
    assert_eq!(obs.0, times, "jumps happen at the scheduled times, bit for bit");
    for ts in &times {
        assert!(obs.1.contains(ts), "a step ends exactly at {ts}");
    }
    // x' = 1, 2, 3, 4 on the four intervals: an exact piecewise-linear answer.
    let exact = times[0] + 2.0 * (times[1] - times[0]) + 3.0 * (times[2] - times[1]) + 4.0 * (1.0 - times[2]);
    assert!((sol.state.x[0] - exact).abs() < 1e-12);
}

#[test]
fn bouncing_ball_stops_with_the_zeno_cause_near_its_zeno_time() {
    let (g, e, v0) = (9.81, 0.5, 2.0);
    let sys = BouncingBall { gravity: g, restitution: e };
    let opts = SolverOptions { step: 1e-3, t_end: 10.0, ..Default::default() };
    let s0 = State { x: Vector2::new(0.0, v0), d: () };
    let sol = simulate(&sys, s0, &opts, &mut NoObserver);
    // The flight times 2 v0 e^k / g sum to t_Z.
    let t_zeno = 2.0 * v0 / g / (1.0 - e);
    assert!(matches!(sol.termination, Termination::Zeno { .. }), "{:?}", sol.termination);
    assert!((sol.time.t - t_zeno).abs() < 1e-3, "stopped at {} vs t_Z = {t_zeno}", sol.time.t);
}

/// The textbook ball (C = {h >= 0}, D = {h <= 0, v <= 0}, G(h, v) = (h, -e v)) bounces 20 times
/// at the closed-form impact times. Each located time is within the event tolerance τ of the
/// numerical flow's crossing, and RK4 is exact on this quadratic flow, so the k-th impact time is
/// off by at most its own τ plus what earlier errors did: an error δ in an impact time changes the
/// rebound speed by g δ (times e), hence every later flight by 2 e δ e^i; summed, each located
/// time adds at most τ (1 + 2 e / (1 - e)) to all later impacts, k τ (1 + 2 e / (1 - e)) in all.
#[test]
fn textbook_ball_bounces_twenty_times_at_the_closed_form_impact_times() {
    let ball = TextbookBall { gravity: 9.81, restitution: 0.8 };
    let opts = SolverOptions { step: 1e-3, t_end: 10.0, j_max: 20, ..Default::default() };
    let mut arc = HybridArc::new();
    let sol = simulate(&ball, State { x: Vector2::new(1.0, 0.0), d: () }, &opts, &mut arc);
    assert_eq!(sol.termination, Termination::JumpsReached, "it must not leave C ∪ D");
    let exact = ball.impact_times(1.0, 20);
    let jumps: Vec<_> = arc.jumps().collect();
    assert_eq!(jumps.len(), 20);
    let e = ball.restitution;
    let mut worst = 0.0f64;
    for (k, ((before, after), t)) in jumps.iter().zip(&exact).enumerate() {
        let err = (before.time.t - t).abs();
        worst = worst.max(err);
        let bound = (k + 1) as f64 * opts.event_tolerance * (1.0 + 2.0 * e / (1.0 - e));
        assert!(err <= bound, "impact {}: t = {} vs {t}, error {err:e} > {bound:e}", k + 1, before.time.t);
        assert!(after.state.x[0] >= 0.0 && after.state.x[1] > 0.0, "after impact {}: {:?}", k + 1, after.state.x);
        assert_eq!(after.state.x[1], -e * before.state.x[1], "G is applied to the pre-jump row");
    }
    let on_both = jumps.iter().filter(|(b, _)| b.state.x[0] == 0.0).count();
    for w in arc.rows().windows(2) {
        assert!(w[1].time.t >= w[0].time.t && w[1].time.j >= w[0].time.j, "the arc runs forward in (t, j)");
    }
    eprintln!("textbook ball: largest impact-time error over 20 bounces {worst:e}; {on_both} jumps from h = 0 (C ∩ D), {} from h > 0 (before D)", 20 - on_both);
}

/// x' = -x on C = {x >= 0.3}, D = {0.2 <= x <= 0.3}, G(x) = -10: no point of the crossing has
/// an image in C ∪ D, so the jump is taken from the first point in D (at ln(1/0.3)) and the
/// solution ends there, left C ∪ D.
struct JumpOut;
impl HybridSystem<1> for JumpOut {
    type Discrete = ();
    fn flow_map(&self, _t: f64, x: &Vector1<f64>, _d: &()) -> Vector1<f64> {
        -x
    }
    fn jump_map(&self, _t: f64, _s: &State<1, ()>) -> State<1, ()> {
        State { x: Vector1::new(-10.0), d: () }
    }
    fn flow_guard(&self, _t: f64, s: &State<1, ()>) -> f64 {
        s.x[0] - 0.3
    }
    fn jump_guard(&self, _t: f64, s: &State<1, ()>) -> f64 {
        (0.3 - s.x[0]).min(s.x[0] - 0.2)
    }
}

#[test]
fn a_jump_whose_every_image_leaves_c_and_d_is_taken_from_the_first_point_in_d() {
    let opts = SolverOptions { step: 0.01, t_end: 5.0, ..Default::default() };
    let mut arc = HybridArc::new();
    let sol = simulate(&JumpOut, State { x: Vector1::new(1.0), d: () }, &opts, &mut arc);
    let exact = (1.0f64 / 0.3).ln();
    let Termination::LeftDomain { t } = sol.termination else { panic!("{:?}", sol.termination) };
    assert!((t - exact).abs() < 1e-9, "{t} vs {exact}");
    let jumps: Vec<_> = arc.jumps().collect();
    assert_eq!(jumps.len(), 1);
    assert!(jumps[0].0.state.x[0] <= 0.3, "from a point of D: {}", jumps[0].0.state.x[0]);
    assert_eq!(jumps[0].1.state.x[0], -10.0);
}

/// D everywhere and G the identity: a jump map that chatters, with no flow in between.
struct Chatter;
impl HybridSystem<1> for Chatter {
    type Discrete = ();
    fn flow_map(&self, _t: f64, _x: &Vector1<f64>, _d: &()) -> Vector1<f64> {
        Vector1::new(1.0)
    }
    fn jump_map(&self, _t: f64, s: &State<1, ()>) -> State<1, ()> {
        *s
    }
    fn flow_guard(&self, _t: f64, _s: &State<1, ()>) -> f64 {
        1.0
    }
    fn jump_guard(&self, _t: f64, _s: &State<1, ()>) -> f64 {
        1.0
    }
}

#[test]
fn a_jump_map_that_chatters_stops_at_the_zeno_guard() {
    let opts = SolverOptions { step: 0.01, t_end: 1.0, zeno_jumps: 10, ..Default::default() };
    let mut obs = Jumps::default();
    let sol = simulate(&Chatter, State { x: Vector1::new(0.0), d: () }, &opts, &mut obs);
    assert_eq!(sol.termination, Termination::Zeno { t: 0.0, jumps: 10, window: opts.zeno_window });
    assert_eq!(obs.0.len(), 11, "the jump that exceeds the guard is the last");
    // Flow priority on C ∩ D: the same data flow to the horizon instead.
    let flow = SolverOptions { priority: Priority::Flow, ..opts };
    assert_eq!(simulate(&Chatter, State { x: Vector1::new(0.0), d: () }, &flow, &mut NoObserver).termination, Termination::TimeReached);
}

/// x' = x² from 1 blows up at t = 1: the run stops there with the non-finite cause.
struct BlowUp;
impl HybridSystem<1> for BlowUp {
    type Discrete = ();
    fn flow_map(&self, _t: f64, x: &Vector1<f64>, _d: &()) -> Vector1<f64> {
        Vector1::new(x[0] * x[0])
    }
    fn jump_map(&self, _t: f64, s: &State<1, ()>) -> State<1, ()> {
        *s
    }
    fn flow_guard(&self, _t: f64, _s: &State<1, ()>) -> f64 {
        1.0
    }
    fn jump_guard(&self, _t: f64, _s: &State<1, ()>) -> f64 {
        -1.0
    }
}

#[test]
fn a_finite_time_blow_up_stops_with_the_non_finite_cause() {
    let opts = SolverOptions { step: 1e-3, t_end: 2.0, ..Default::default() };
    let sol = simulate(&BlowUp, State { x: Vector1::new(1.0), d: () }, &opts, &mut NoObserver);
    let Termination::NonFinite { t } = sol.termination else { panic!("{:?}", sol.termination) };
    assert!((t - 1.0).abs() < 0.01, "stopped at t = {t}, the blow-up is at 1");
}

/// Every grid point found lies after t, over horizons far beyond 2^14 s and for the steps of
/// every built-in example (where the solver once stopped advancing at t = 16384.0024 s).
#[test]
fn the_next_grid_point_is_after_t_at_every_horizon() {
    let steps: Vec<f64> = synseek_core::simulation::scenario::builtin_names()
        .into_iter()
        .map(|n| synseek_core::simulation::scenario::prepare(synseek_core::simulation::scenario::load(Some(n), None, &[]).unwrap()).unwrap().settings.solver.step)
        .chain([1e-3, 1e-4, 3.7e-5])
        .collect();
    for h in steps {
        for t0 in [0.0, 1.0, 16_383.9, 16_384.0, 65_536.0, 1e6] {
            let mut t = t0;
            for _ in 0..2000 {
                let next = grid_after(t, h);
                assert!(next > t, "h = {h}: grid_after({t}) = {next}");
                assert!(next - t <= h * (1.0 + 1e-6) + t * f64::EPSILON * 4.0, "h = {h}: a step of {} from {t}", next - t);
                t = next;
            }
        }
    }
}

#[test]
fn jump_priority_on_the_intersection_of_c_and_d() {
    // At x = level the state is in C ∩ D: jump-first jumps at once, flow-first flows on.
    let sys = DecayTimer { level: 1.0 };
    let s0 = State { x: Vector1::new(1.0), d: 0 };
    let jump = SolverOptions { step: 0.01, t_end: 0.0, j_max: 1, ..Default::default() };
    let sol = simulate(&sys, s0, &jump, &mut NoObserver);
    assert_eq!(sol.state.d, 1);
    let flow = SolverOptions { priority: Priority::Flow, ..jump };
    let sol = simulate(&sys, s0, &flow, &mut NoObserver);
    assert_eq!(sol.state.d, 0);
}
