//! A system of a user's own, as someone registers it from an outside crate: a rigid rotor's unit
//! quaternion on S3 ⊂ R^4 with four inputs (b_1..b_3 the left multiplications by i, j, k, a frame
//! of every tangent space; b_4 the right multiplication by i), W(p) = 1 - <p, p*>. It writes no
//! scenario key beyond its name, its example and `[system]`; noise moves it through a
//! displacement of its own (a rotation of S3 in the tangent directions b_1..b_3); and with six
//! inputs (any number runs) it tracks its averaged system.

use std::sync::Arc;

use serde::Deserialize;
use synseek::error::InputError;
use synseek::example::scene::{Projection, Scene, SceneDim};
use synseek::example::{Example, Initial, StudyExample, TrackingMetric};
use synseek::math::controller::Law;
use synseek::math::manifold::{Manifold, UnitSphere};
use synseek::math::plant::Plant;
use synseek::math::synergy::PotentialFamily;
use synseek::math::uncertainty::Rng;
use synseek::math::uncertainty::displacement::Displacement;
use synseek::nalgebra::{RealField, SVector, Vector4};
use synseek::simulation::scenario::{Built, Checker, Registration, Registry, ScenarioConfig, system_params};

/// The left multiplication by the unit quaternion i, j or k (k = 0, 1, 2) and the right one by i
/// (k = 3), of p = (w, x, y, z): each a skew matrix, so b_k(p) is tangent to S3 at p.
fn b(p: &SVector<f64, 4>, k: usize) -> SVector<f64, 4> {
    let (w, x, y, z) = (p[0], p[1], p[2], p[3]);
    match k {
        0 => Vector4::new(-x, w, z, -y),
        1 => Vector4::new(-y, -z, w, x),
        2 => Vector4::new(-z, y, -x, w),
        _ => Vector4::new(-x, w, -z, y),
    }
}

/// The rotor's plant: `inputs` of the four directions b_k, repeated beyond four (b_5 = b_1, ...).
#[derive(Debug, Clone, Copy)]
struct Rotor {
    inputs: usize,
}

impl Plant<4> for Rotor {
    type M = UnitSphere;
    fn manifold(&self) -> &UnitSphere {
        &UnitSphere
    }
    fn inputs(&self) -> usize {
        self.inputs
    }
    fn b(&self, p: &SVector<f64, 4>, i: usize) -> SVector<f64, 4> {
        b(p, i % 4)
    }
}

/// One potential, W(p) = 1 - <p, p*>: a single mode, so μ ≡ 0 and the q-logic never jumps; any
/// δ > 0 is then "δ-gap synergistic" in the trivial sense that no jump is asked for.
#[derive(Debug, Clone, Copy)]
struct Height {
    target: Vector4<f64>,
}

impl PotentialFamily<4> for Height {
    fn modes(&self) -> usize {
        1
    }
    fn v_q<T: RealField + Copy>(&self, p: &SVector<T, 4>, _q: usize) -> T {
        self.w(p)
    }
    fn w<T: RealField + Copy>(&self, p: &SVector<T, 4>) -> T {
        let t: SVector<T, 4> = self.target.map(|x| synseek::nalgebra::convert(x));
        T::one() - p.dot(&t)
    }
    fn delta_range(&self) -> (f64, f64) {
        (0.0, 1.0)
    }
}

/// D(p, w) = exp(Σ w_k L_k) p with L_k the left multiplications by i, j, k: the left
/// multiplication by the unit quaternion (cos a, sin a · w/a), a = |w|, which moves p along a
/// great circle by exactly a. So |D(p, w) - p| = 2 sin(a/2) and r(b) = 2 asin(b/2), as on S2.
#[derive(Debug)]
struct Turn;

impl Displacement for Turn {
    fn dim(&self) -> usize {
        3
    }
    fn coordinates(&self) -> usize {
        4
    }
    fn radius(&self, budget: f64) -> f64 {
        2.0 * (budget / 2.0).min(1.0).asin()
    }
    fn apply(&self, p: &mut [f64], w: &[f64; 3]) {
        let a = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
        if a == 0.0 {
            return;
        }
        let (s, c) = a.sin_cos();
        let v = SVector::<f64, 4>::from_column_slice(p);
        let moved = v * c + (b(&v, 0) * w[0] + b(&v, 1) * w[1] + b(&v, 2) * w[2]) * (s / a);
        p.copy_from_slice(moved.as_slice());
    }
}

/// A displacement that does not fit S3: it moves only three of the four coordinates and scales
/// them, off the sphere.
#[derive(Debug)]
struct Stretch;

impl Displacement for Stretch {
    fn dim(&self) -> usize {
        3
    }
    fn coordinates(&self) -> usize {
        3
    }
    fn radius(&self, budget: f64) -> f64 {
        budget
    }
    fn apply(&self, p: &mut [f64], w: &[f64; 3]) {
        for k in 0..3 {
            p[k] *= 1.0 + w[k];
        }
    }
}

/// The rotor example, with its displacement (`Turn`, `Stretch` or none).
#[derive(Debug, Clone)]
struct S3 {
    plant: Rotor,
    family: Height,
    p0: Vector4<f64>,
    displacement: Option<Arc<dyn Displacement>>,
}

impl Example<4> for S3 {
    type Plant = Rotor;
    type Family = Height;
    fn plant(&self) -> &Rotor {
        &self.plant
    }
    fn family(&self) -> &Height {
        &self.family
    }
    fn initial(&self) -> SVector<f64, 4> {
        self.p0
    }
    fn target(&self) -> SVector<f64, 4> {
        self.family.target
    }
    fn bad_point(&self) -> SVector<f64, 4> {
        -self.family.target
    }
    fn display(&self, p: &SVector<f64, 4>) -> [f32; 3] {
        [p[1] as f32, p[2] as f32, p[3] as f32]
    }
    fn scene(&self) -> Scene {
        Scene { dim: SceneDim::Three, items: Vec::new(), rigid_body: false }
    }
    fn displacement(&self) -> Option<Arc<dyn Displacement>> {
        self.displacement.clone()
    }
}

impl StudyExample<4> for S3 {
    fn draw_initial(&self, rng: &mut Rng) -> Initial {
        let v: Vec<f64> = (0..4).map(|_| rng.normal()).collect();
        let n = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        Initial { p0: v.iter().map(|x| x / n).collect(), psi0: None }
    }
    fn projection(&self) -> Projection {
        Projection::SphereSide
    }
    fn tracking_metric(&self) -> TrackingMetric {
        TrackingMetric::State
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Params {
    p0: Vec<f64>,
    /// "turn" (the default), "stretch" or "none".
    #[serde(default)]
    displacement: Option<String>,
    /// How many inputs (default 4; beyond four they repeat b_1, b_2, ...).
    #[serde(default)]
    inputs: Option<usize>,
}

const TARGET: [f64; 4] = [1.0, 0.0, 0.0, 0.0];

fn rotor(p0: Vector4<f64>, inputs: usize, displacement: Option<Arc<dyn Displacement>>) -> S3 {
    S3 { plant: Rotor { inputs }, family: Height { target: Vector4::from(TARGET) }, p0, displacement }
}

fn build(c: &ScenarioConfig, ck: &Checker) -> Result<Built, InputError> {
    let params: Params = system_params(c, ck)?;
    let p0 = ck.vector("system.p0", &params.p0, 4)?;
    ck.on_manifold("system.p0", (p0.iter().map(|x| x * x).sum::<f64>().sqrt() - 1.0).abs(), "S3 (a unit quaternion)")?;
    let displacement: Option<Arc<dyn Displacement>> = match params.displacement.as_deref().unwrap_or("turn") {
        "turn" => Some(Arc::new(Turn)),
        "stretch" => Some(Arc::new(Stretch)),
        _ => None,
    };
    Built::new::<4, _>(rotor(Vector4::from_column_slice(&p0), params.inputs.unwrap_or(4), displacement), "S3")
}

/// A scenario file as short as the format allows.
const MINIMAL: &str = "name = \"s3\"\nexample = \"s3\"\n[system]\np0 = [0.0, 0.0, 0.6, 0.8]\n";

fn registry() -> Registry {
    Registry::empty().with(Registration::new("s3", "A rotor's quaternion on S3 with four inputs.", build).scenario("s3", MINIMAL)).expect("registers")
}

fn prepare(sets: &[&str]) -> Result<synseek::simulation::scenario::Prepared, InputError> {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    synseek::simulation::scenario::prepare(registry().load(Some("s3"), None, &sets)?)
}

#[test]
fn a_scenario_of_name_example_and_system_alone_takes_the_builders_defaults_and_runs() {
    let p = prepare(&[]).expect("the minimal file is a valid scenario");
    let c = &p.config;
    // The defaults of `simulation::defaults`, written out here as the documentation states them.
    assert_eq!((c.gamma, c.kappa, c.delta), (1.0, 4.0, 0.25));
    assert_eq!(c.epsilon, 1.0 / (4.0 * std::f64::consts::PI).sqrt());
    assert_eq!(c.periods, vec![1.0, 2.0, 3.0, 4.0], "one period per input's oscillator");
    assert_eq!((c.chi_1, c.chi_2, c.t_0, c.seed, c.q0), (1.0, 0.5, 1.0, 1, 1));
    assert_eq!(c.controllers, vec![Law::Hybrid, Law::Nonhybrid]);
    assert_eq!(c.perturbation.amplitude, 0.0);
    // The same settings as the library's builder gives the example.
    let e = rotor(Vector4::new(0.0, 0.0, 0.6, 0.8), 4, Some(Arc::new(Turn)));
    let built = synseek::simulation::RunSettings::builder(c.t_end).build(&e).expect("the builder's defaults are valid");
    assert_eq!(built.es.gamma, p.settings.es.gamma);
    assert_eq!(built.es.epsilon, p.settings.es.epsilon);
    assert_eq!(built.es.oscillators.iter().map(|o| o.period).collect::<Vec<_>>(), c.periods);
    assert_eq!(built.solver.step, p.settings.solver.step);
    assert_eq!(built.schedule, p.settings.schedule, "the same θ schedule from the same seed and automaton");
    for law in [Law::Hybrid, Law::Nonhybrid] {
        let out = p.run(law);
        assert!(out.trace.termination.is_normal(), "{law:?}: {}", out.trace.termination);
        for s in &out.trace.state {
            assert!((Vector4::from_column_slice(s).norm() - 1.0).abs() < 1e-9, "{law:?} leaves S3");
        }
        // From W = 0.6... the ES law descends W: it ends nearer the target than it starts.
        let end = *out.trace.distance.last().unwrap();
        assert!(end < 0.5 * out.trace.distance[0], "{law:?}: from {:.3} to {end:.3}", out.trace.distance[0]);
    }
}

#[test]
fn noise_moves_the_rotor_through_its_own_displacement_within_the_budget() {
    let clean = prepare(&[]).unwrap().run(Law::Nonhybrid).trace;
    let noisy = prepare(&["noise.measurement=0.05", "noise.logic=0.05"]).expect("noise on S3 is accepted").run(Law::Nonhybrid).trace;
    assert!(noisy.termination.is_normal(), "{}", noisy.termination);
    assert_ne!(clean.state, noisy.state, "the noise changes the run");
    let d: &dyn Displacement = &Turn;
    let mut rng = Rng::new(5);
    for _ in 0..200 {
        let p = Vector4::from_column_slice(&StudyExample::draw_initial(&rotor(Vector4::from(TARGET), 4, None), &mut rng).p0);
        let w = [rng.normal(), rng.normal(), rng.normal()];
        let n = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
        let r = d.radius(0.05);
        let w = w.map(|x| x * r / n);
        let q = d.displaced(&p, &w);
        assert!((q.norm() - 1.0).abs() < 1e-12 && d.between(&p, &q) <= 0.05 + 1e-12);
    }
    let sweep = synseek::cli::run(
        registry(),
        ["s3", "sweep", "noise", "s3", "--levels", "0,0.05", "--deltas", "0.25", "--runs", "2", "--t-end", "4", "--out", tempfile::tempdir().unwrap().path().to_str().unwrap()],
    );
    assert_eq!(sweep, 0, "sweep noise runs on S3");
}

#[test]
fn an_example_without_a_displacement_refuses_noise_and_a_misfit_displacement_is_refused_at_registration() {
    let none = prepare(&["system.displacement=\"none\"", "noise.measurement=0.05"]).unwrap_err();
    assert!(none.to_string().contains("noise") && none.to_string().contains("displacement"), "{none}");
    let misfit = prepare(&["system.displacement=\"stretch\""]).unwrap_err();
    assert!(misfit.to_string().contains("displacement") && misfit.to_string().contains("leaves the manifold"), "{misfit}");
    let e = rotor(Vector4::from(TARGET), 4, Some(Arc::new(Stretch)));
    let off = |q: &SVector<f64, 4>| Manifold::<4>::distance_to(&UnitSphere, q);
    assert!(synseek::math::uncertainty::displacement::check(&Stretch, &[e.initial()], &off).is_err());
    assert!(synseek::math::uncertainty::displacement::check(&Turn, &[e.initial(), Vector4::new(0.5, 0.5, 0.5, 0.5)], &off).is_ok());
}

/// Any number of inputs: the rotor with six, its fifth and sixth repeating b_1 and b_2 (redundant
/// inputs, each with an oscillator of its own, periods 1..6). Its ES run on W tracks the averaged
/// system of all six inputs, eq. (8)-(9), to within the dither itself: input i moves p by at most
/// its integrated amplitude ε sqrt(γ T_i / (π κ)) (u_i of (11a) integrated over one period of ω_i),
/// so the six together by their sum; a run that dropped or mis-drove an input would follow another
/// averaged flow (the four-input rotor's ends 0.1 and more away, measured below).
#[test]
fn a_plant_of_six_inputs_runs_and_tracks_its_averaged_system() {
    let sets = ["system.inputs=6", "epsilon=0.05", "t_end=3"];
    let p = prepare(&sets).expect("a six-input rotor is a valid scenario");
    assert_eq!(p.config.periods, vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0], "one oscillator per input");
    let es = p.run(Law::Nonhybrid).trace;
    let avg = p.run(Law::Averaged).trace;
    assert!(es.termination.is_normal() && avg.termination.is_normal(), "{} / {}", es.termination, avg.termination);
    assert_eq!(es.u.len(), 6, "six inputs recorded");
    assert!(es.u.iter().all(|u| u.iter().any(|&x| x.abs() > 1.0)), "every input is driven");
    let (gamma, kappa, eps) = (p.config.gamma, p.config.kappa, p.config.epsilon);
    let dither: f64 = p.config.periods.iter().map(|t| eps * (gamma * t / (std::f64::consts::PI * kappa)).sqrt()).sum();
    let at = |tr: &synseek::simulation::trace::Trace, t: f64| {
        let i = tr.t.iter().position(|&s| s >= t).expect("sampled");
        Vector4::from_column_slice(&tr.state[i])
    };
    let mut worst = 0.0f64;
    for k in 1..=30 {
        let t = 0.1 * k as f64;
        let (a, b) = (at(&es, t), at(&avg, t));
        assert!((a.norm() - 1.0).abs() < 1e-9, "the ES run leaves S3 at t = {t}");
        worst = worst.max((a - b).norm());
    }
    assert!(worst < dither, "ES is {worst:.4} from the averaged system of six inputs, beyond the dither's {dither:.4}");
    // The averaged flow of the first four inputs alone ends elsewhere: the comparison can fail.
    let four = prepare(&["system.inputs=4", "epsilon=0.05", "t_end=3"]).unwrap().run(Law::Averaged).trace;
    let apart = (at(&four, 1.0) - at(&avg, 1.0)).norm();
    assert!(apart > worst, "four inputs' averaged flow is {apart:.4} from six's at t = 1, the ES run {worst:.4}");
}

/// Settings built for a plant of four inputs, run on one of five: refused with the counts named,
/// not a panic, on the builder's path and on `simulation::run`'s.
#[test]
fn settings_for_another_number_of_inputs_are_refused_with_a_message() {
    let five = rotor(Vector4::new(0.0, 0.0, 0.6, 0.8), 5, None);
    let settings = synseek::simulation::RunSettings::builder(10.0).build(&rotor(Vector4::new(0.0, 0.0, 0.6, 0.8), 4, None)).unwrap();
    let run = synseek::simulation::run(&five, Law::Hybrid, &settings).unwrap_err();
    assert!(run.to_string().contains("5 input(s)") && run.to_string().contains("4 input rule(s)"), "{run}");
    assert!(synseek::simulation::RunSettings::builder(10.0).build(&five).is_ok(), "the builder gives five inputs five rules");
}
