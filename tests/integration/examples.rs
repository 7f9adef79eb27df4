//! The paper's claims on the circle (Sec. 4.1), the sphere (4.3) and SO(3) (4.4), for seeds 1-5:
//! the hybrid law and the averaged flow reach the target from p# despite the adversarial pull,
//! the non-hybrid law stays trapped; and invariants of the simulation itself.

use nalgebra::SVector;
use synseek::example::Example;
use synseek::example::{Circle, RigidBody, Sphere2};
use synseek::math::controller::Law;
use synseek::math::hybrid::{HybridTime, Observer, State, simulate};
use synseek::math::manifold::Manifold;
use synseek::math::plant::Plant;
use synseek::simulation::Typed;
use synseek::simulation::closed_loop::{ClosedLoop, Mode};
use synseek::simulation::summary::{RunSummary, summarize};

use crate::prepared;

fn verdicts(name: &str, seed: u64) -> Vec<RunSummary> {
    let p = prepared(name, &[&format!("seed={seed}")]);
    p.config
        .controllers
        .iter()
        .map(|&law| {
            let out = p.run(law);
            summarize(&out.trace, p.config.t_end, p.config.tolerance, out.wall_seconds)
        })
        .collect()
}

/// Hybrid and averaged succeed (final distance <= tolerance), non-hybrid ends at least `trapped`
/// away (p# is 2 away on a sphere, 2√2 on SO(3) in |R - I|_F).
fn check_example(name: &str, trapped: f64) {
    for seed in 1..=5 {
        for r in verdicts(name, seed) {
            let ctx = format!("{name}, seed {seed}, {}: final distance {:.4}", r.controller, r.final_distance);
            assert_eq!(r.termination, "time reached", "{ctx}");
            match r.controller.as_str() {
                "hybrid" | "averaged" => assert!(r.success, "{ctx}"),
                "nonhybrid" => assert!(r.final_distance >= trapped, "{ctx}: should stay trapped at p#"),
                other => panic!("unexpected controller {other}"),
            }
        }
    }
}

#[test]
fn circle_hybrid_escapes_and_nonhybrid_stays_trapped() {
    check_example("circle", 1.5);
}

#[test]
fn sphere_hybrid_escapes_and_nonhybrid_stays_trapped() {
    check_example("sphere", 1.5);
}

#[test]
fn so3_hybrid_escapes_and_nonhybrid_stays_trapped() {
    check_example("so3", 2.0);
}

/// Watches every solver step: the largest distance of p from M, and the potential along flows.
struct Watch<'a, const N: usize, E: Example<N>> {
    system: &'a ClosedLoop<'a, N, E>,
    drift: f64,
    /// The largest increase of V between consecutive flow steps.
    rise: f64,
    last_v: Option<f64>,
}

impl<const N: usize, E: Example<N>> Observer<N, Mode> for Watch<'_, N, E> {
    fn flow_step(&mut self, _time: HybridTime, s: &State<N, Mode>) {
        let m = self.system.plant.manifold();
        self.drift = self.drift.max(m.distance_to(&s.x));
        let v = self.system.potential(&s.x, s.d.q);
        if let Some(prev) = self.last_v {
            self.rise = self.rise.max(v - prev);
        }
        self.last_v = Some(v);
    }
    fn jump(&mut self, _time: HybridTime, _b: &State<N, Mode>, a: &State<N, Mode>) {
        // V may only drop at a q-jump (by at least δ); restart the comparison after it.
        self.last_v = Some(self.system.potential(&a.x, a.d.q));
    }
}

/// (drift from M over the run, largest rise of V along flows) for `law` without perturbation.
fn watch<const N: usize, E: Example<N>>(e: &E, p: &synseek::simulation::scenario::Prepared, law: Law) -> (f64, f64) {
    let st = &p.settings;
    let system = ClosedLoop::new(e, law, &st.es, st.delta, &st.schedule, None).unwrap();
    let mut solver = st.solver.clone();
    if !law.is_oscillatory() {
        solver.step = st.smooth_step;
    }
    let mut w = Watch { system: &system, drift: 0.0, rise: 0.0, last_v: None };
    let s0 = State { x: e.initial() + SVector::<f64, N>::zeros(), d: Mode { q: st.q0, k: 0 } };
    simulate(&system, s0, &solver, &mut w);
    (w.drift, w.rise)
}

fn watch_any(name: &str, law: Law) -> (f64, f64) {
    let p = prepared(name, &[]);
    let any = p.example.as_any();
    if let Some(e) = any.downcast_ref::<Typed<2, Circle>>().map(|t| &t.example) {
        watch(e, &p, law)
    } else if let Some(e) = any.downcast_ref::<Typed<3, Sphere2>>().map(|t| &t.example) {
        watch(e, &p, law)
    } else if let Some(e) = any.downcast_ref::<Typed<9, RigidBody>>().map(|t| &t.example) {
        watch(e, &p, law)
    } else {
        panic!("{name} is not one of the three manifold examples")
    }
}

#[test]
fn states_stay_on_their_manifold_over_a_whole_run() {
    for name in ["circle", "sphere", "so3"] {
        for law in [Law::Hybrid, Law::Averaged] {
            let (drift, _) = watch_any(name, law);
            assert!(drift < 1e-9, "{name} {law}: drift {drift:e}");
        }
    }
}

/// Along the averaged flow (the ideal closed loop H_V, no perturbation) V = V_q is a Lyapunov
/// function: it does not increase during flows (eq. (7b)); RK4 rounding allows 1e-12 per step.
#[test]
fn along_the_averaged_flow_v_does_not_increase() {
    for name in ["circle", "sphere", "so3"] {
        let (_, rise) = watch_any(name, Law::Averaged);
        assert!(rise < 1e-12, "{name}: V rose by {rise:e} between two steps");
    }
}

/// The q-logic at work: at the maximum of V_1 on S1 (angle about 5.548 rad, where V_1 = 2 and
/// μ = 1.1 > δ; located here by bisection on V_1's tangential derivative) a continuous descent of
/// V_1 cannot start, so the hybrid law must jump to q = 2 at once, then reach the target.
#[test]
fn from_a_critical_point_of_v1_the_hybrid_law_jumps_to_q2_and_escapes() {
    use synseek::math::synergy::{CircleFamily, grad_v_q, mu};
    use synseek::simulation::trace::EventKind;
    let family = CircleFamily { target: nalgebra::Vector2::new(0.0, 1.0) };
    let at = |a: f64| nalgebra::Vector2::new(a.cos(), a.sin());
    let slope = |a: f64| {
        let p = at(a);
        grad_v_q(&family, &p, 1).dot(&nalgebra::Vector2::new(-p[1], p[0]))
    };
    let (mut lo, mut hi) = (5.5, 5.6);
    assert!(slope(lo) * slope(hi) < 0.0, "a critical point of V_1 lies in [5.5, 5.6]");
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if slope(lo) * slope(mid) <= 0.0 { hi = mid } else { lo = mid }
    }
    let p0 = at(0.5 * (lo + hi));
    assert!(mu(&family, &p0, 1) > 0.25, "μ = {}", mu(&family, &p0, 1));
    let set = format!("p0=[{:?}, {:?}]", p0[0], p0[1]);
    let p = prepared("circle", &[&set, "q0=1"]);
    let out = p.run(Law::Hybrid);
    let first = out.trace.events.iter().find(|e| matches!(e.kind, EventKind::QJump { .. })).expect("a q-jump");
    assert_eq!(first.kind, EventKind::QJump { from: 1, to: 2 });
    assert_eq!(first.t, 0.0);
    let r = summarize(&out.trace, p.config.t_end, p.config.tolerance, out.wall_seconds);
    assert!(r.success, "final distance {}", r.final_distance);
}
