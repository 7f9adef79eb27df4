//! From a parsed scenario to something that runs: the example-specific checks (initial state on
//! the manifold, target, family data) and the common ones, then the example and run settings.

use nalgebra::{Matrix3, SVector, Vector2, Vector3};

use super::validate::{MAX_STEPS, Shape, num};
use super::{Checker, ExampleKind, ScenarioConfig, Source, validate_common};
use crate::controller::{Law, MinimumSeeking, Oscillator};
use crate::error::{InputError, refuse};
use crate::controller::EsInput;
use crate::example::{Circle, Example, Holonomic, Nonholonomic, RigidBody, Sphere2, Vehicle};
use crate::hybrid::{Priority, SolverOptions};
use crate::manifold::{Manifold, Rotations, Sphere};
use crate::obstacle::Obstacle;
use crate::scene::Scene;
use crate::simulation::{RunOutput, RunSettings, run_watched};
use crate::synergy::{CircleFamily, CylinderFamily, PotentialFamily, RotationFamily, SphereFamily};

/// One of the examples, concretely.
#[derive(Debug, Clone)]
pub enum AnyExample {
    Circle(Circle),
    Sphere(Sphere2),
    So3(RigidBody),
    Holonomic(Holonomic),
    Nonholonomic(Nonholonomic),
}

/// A scenario ready to run.
#[derive(Debug, Clone)]
pub struct Prepared {
    pub config: ScenarioConfig,
    pub origin: String,
    pub example: AnyExample,
    pub settings: RunSettings,
}

impl Prepared {
    pub fn name(&self) -> &str {
        &self.config.name
    }

    pub fn run(&self, law: Law) -> RunOutput {
        self.run_watched(law, None)
    }

    /// Runs `law`, showing the trace so far to `watch` as it grows (see `simulation::run_watched`).
    pub fn run_watched(&self, law: Law, watch: Option<&mut dyn FnMut(&crate::trace::Trace)>) -> RunOutput {
        match &self.example {
            AnyExample::Circle(e) => run_watched(e, law, &self.settings, watch),
            AnyExample::Sphere(e) => run_watched(e, law, &self.settings, watch),
            AnyExample::So3(e) => run_watched(e, law, &self.settings, watch),
            AnyExample::Holonomic(e) => run_watched(e, law, &self.settings, watch),
            AnyExample::Nonholonomic(e) => run_watched(e, law, &self.settings, watch),
        }
    }

    /// Whether this scenario's runs measure a clearance to an obstacle (the vehicles).
    pub fn has_obstacle(&self) -> bool {
        matches!(self.example, AnyExample::Holonomic(_) | AnyExample::Nonholonomic(_))
    }

    pub fn scene(&self) -> Scene {
        match &self.example {
            AnyExample::Circle(e) => e.scene(),
            AnyExample::Sphere(e) => e.scene(),
            AnyExample::So3(e) => e.scene(),
            AnyExample::Holonomic(e) => e.scene(),
            AnyExample::Nonholonomic(e) => e.scene(),
        }
    }
}

impl AnyExample {
    /// How the law (11) drives each input of this example.
    fn es_inputs(&self) -> Vec<EsInput> {
        match self {
            AnyExample::Circle(e) => e.es_inputs(),
            AnyExample::Sphere(e) => e.es_inputs(),
            AnyExample::So3(e) => e.es_inputs(),
            AnyExample::Holonomic(e) => e.es_inputs(),
            AnyExample::Nonholonomic(e) => e.es_inputs(),
        }
    }
}

/// Checks a parsed scenario and builds it.
pub fn prepare(source: Source) -> Result<Prepared, InputError> {
    let c = &source.config;
    let ck = Checker { origin: &source.origin };
    if c.name.is_empty() || !c.name.chars().all(|ch| ch.is_ascii_alphanumeric() || ch == '-' || ch == '_') {
        return refuse(&source.origin, "name", format!("must be a non-empty file name of letters, digits, '-' and '_', got {:?}", c.name));
    }
    let (example, shape) = match c.example {
        ExampleKind::Circle => {
            let p0 = unit::<2>(&ck, "p0", &c.p0)?;
            let target = unit::<2>(&ck, "target", &c.target)?;
            let family = CircleFamily { target };
            (AnyExample::Circle(Circle { family, p0 }), shape(1, 1, &family, "the circle S1"))
        }
        ExampleKind::Sphere => {
            let p0 = unit::<3>(&ck, "p0", &c.p0)?;
            let target = unit::<3>(&ck, "target", &c.target)?;
            let Some(perp) = &c.target_perp else {
                return refuse(&source.origin, "target_perp", "the sphere family needs p*_perp, a unit vector orthogonal to the target");
            };
            let perp = unit::<3>(&ck, "target_perp", perp)?;
            if perp.dot(&target).abs() > 1e-6 {
                return refuse(&source.origin, "target_perp", format!("must be orthogonal to the target; <p*_perp, p*> = {:.3e}", perp.dot(&target)));
            }
            let family = SphereFamily { target, perp };
            (AnyExample::Sphere(Sphere2 { family, p0 }), shape(3, 3, &family, "the sphere S2"))
        }
        ExampleKind::So3 => {
            let r0 = rotation(&ck, "p0", &c.p0)?;
            let target = rotation(&ck, "target", &c.target)?;
            if (target - Matrix3::identity()).norm() > 1e-9 {
                return refuse(&source.origin, "target", "the SO(3) family targets R* = I (rows [1,0,0, 0,1,0, 0,0,1]); rotate the problem to the identity");
            }
            let w = c.weights.clone().unwrap_or_else(|| vec![11.0, 12.0, 13.0]);
            let w = ck.vector("weights", &w, 3)?;
            if w.iter().any(|x| *x <= 0.0) {
                return refuse(&source.origin, "weights", format!("w~ must have positive entries, got {w:?}"));
            }
            let family = RotationFamily::from_weights(Vector3::from_column_slice(&w));
            (AnyExample::So3(RigidBody { family, r0 }), shape(3, 3, &family, "SO(3)"))
        }
        ExampleKind::Holonomic => {
            if c.psi0.is_some() {
                return refuse(&source.origin, "psi0", "the holonomic vehicle has no heading; psi0 is for example = \"nonholonomic\"");
            }
            if c.theta0.as_ref().is_some_and(|t| t.get(1) != Some(&1)) {
                return refuse(&source.origin, "theta0", "theta_2 = 1 in the holonomic example (Section 4.2); only theta_1 switches: give [theta_1, 1]");
            }
            let v = vehicle(&ck, c)?;
            let mut sh = shape::<3, CylinderFamily>(2, 1, &v.family, "R x S1 (the plane outside the obstacle's bounding ball)");
            sh.switching = vec![true, false];
            (AnyExample::Holonomic(Holonomic::new(v)), sh)
        }
        ExampleKind::Nonholonomic => {
            let psi0 = c.psi0.clone().unwrap_or_else(|| vec![1.0, 0.0]);
            let psi0 = unit::<2>(&ck, "psi0", &psi0)?;
            let v = vehicle(&ck, c)?;
            let sh = shape::<5, CylinderFamily>(1, 1, &v.family, "R x S1 x S1 (position outside the obstacle's bounding ball, heading)");
            (AnyExample::Nonholonomic(Nonholonomic::new(v, psi0, c.epsilon)), sh)
        }
    };
    if !matches!(c.example, ExampleKind::Holonomic | ExampleKind::Nonholonomic) {
        for (field, given) in [("obstacle", c.obstacle.is_some()), ("vehicle_radius", c.vehicle_radius.is_some()), ("psi0", c.psi0.is_some())] {
            if given {
                return refuse(&source.origin, field, "only the vehicle examples (holonomic, nonholonomic) have an obstacle, a vehicle radius and a heading");
            }
        }
    }
    let schedule = validate_common(c, &source.origin, &shape)?;
    let eta0 = c.eta0.clone().unwrap_or_else(|| vec![[1.0, 0.0]; c.periods.len()]);
    let oscillators: Vec<Oscillator> = c
        .periods
        .iter()
        .zip(&eta0)
        .map(|(t, e)| Oscillator::new(*t, c.epsilon, Vector2::new(e[0], e[1]).normalize()))
        .collect();
    for (i, o) in oscillators.iter().enumerate() {
        let period = o.true_period();
        if !(period.is_finite() && period > 0.0) {
            return refuse(
                &source.origin,
                "epsilon",
                format!("the true period periods[{i}] × epsilon² = {} × {}² of oscillator {} is {}; it must be a finite number > 0 (epsilon is too small or too large)", num(c.periods[i]), num(c.epsilon), i + 1, num(period)),
            );
        }
    }
    let inputs = example.es_inputs();
    let es = MinimumSeeking { gamma: c.gamma, kappa: c.kappa, epsilon: c.epsilon, oscillators, inputs };
    let s = &c.solver;
    let sample = 1.0 / s.samples_per_second;
    let solver = SolverOptions {
        step: dividing(sample, es.fastest_period() / s.steps_per_period),
        t_end: c.t_end,
        j_max: s.j_max,
        priority: if s.priority == "flow" { Priority::Flow } else { Priority::Jump },
        zeno_jumps: s.zeno_jumps,
        zeno_window: s.zeno_window,
        ..SolverOptions::default()
    };
    let smooth_step = dividing(sample, s.smooth_step);
    check_steps(&source.origin, "solver.steps_per_period", solver.step, c.t_end, "the dither's step (fastest period T_i epsilon² / steps_per_period)")?;
    if c.controllers.iter().any(|l| !l.is_oscillatory()) {
        check_steps(&source.origin, "solver.smooth_step", smooth_step, c.t_end, "smooth_step")?;
    }
    let perturbation = (c.perturbation.amplitude > 0.0).then_some((c.perturbation.amplitude, c.perturbation.radius));
    if c.perturbation.toward.is_some() {
        return refuse(&source.origin, "perturbation.toward", "is not supported for this example yet; the pull is towards its bad point p#");
    }
    let settings = RunSettings {
        es,
        delta: c.delta,
        schedule,
        perturbation,
        q0: c.q0,
        solver,
        smooth_step,
        samples_per_second: s.samples_per_second,
        // Every run stops on the process's interrupt flag, which only the binary's signal
        // handler sets (see `interrupt`).
        interrupt: Some(&crate::interrupt::INTERRUPTED),
    };
    Ok(Prepared { config: source.config.clone(), origin: source.origin.clone(), example, settings })
}

/// Refuses a solver step that is not a finite positive number or that would take more than
/// [`MAX_STEPS`] steps to reach t_end.
fn check_steps(origin: &str, field: &str, step: f64, t_end: f64, what: &str) -> Result<(), InputError> {
    let steps = t_end / step;
    if !(step.is_finite() && step > 0.0) {
        return refuse(origin, field, format!("gives a solver step of {} s for {what}; it must be a finite number > 0", num(step)));
    }
    if steps > MAX_STEPS {
        return refuse(
            origin,
            field,
            format!("gives a solver step of {} s for {what}, so t_end = {} s takes {} steps; at most {MAX_STEPS:e} are allowed (a larger step or a shorter t_end)", num(step), num(t_end), num(steps)),
        );
    }
    Ok(())
}

/// The largest step <= `h` that divides the sample period, so that every run's samples fall on
/// solver steps at exactly k / rate, whatever the law (runs then compare at equal times).
fn dividing(sample: f64, h: f64) -> f64 {
    sample / (sample / h).ceil()
}

fn shape<const N: usize, F: PotentialFamily<N>>(r: usize, osc: usize, f: &F, manifold: &'static str) -> Shape {
    Shape { directions: r, switching: vec![true; r], oscillators: osc, delta_range: f.delta_range(), modes: f.modes(), manifold }
}

/// The vehicles' plane: the obstacle (its shape checked), the start z(0) and the target z*, both
/// outside the ball z_O + d0 B that bounds the obstacle (where φ of eq. (24) is defined; for the
/// target this is Assumption 6) and with the vehicle's disk clear of the true shape.
fn vehicle(ck: &Checker, c: &ScenarioConfig) -> Result<Vehicle, InputError> {
    let Some(shape) = &c.obstacle else {
        return refuse(
            ck.origin,
            "obstacle",
            "the vehicle examples need an [obstacle] table: shape = \"disk\" (center, radius), \"box\" (center, half_extents, rotation), \"convex_polygon\" (points) or \"compound\" (parts)",
        );
    };
    shape.validate().map_err(|e| InputError::new(format!("{}: obstacle.{}", ck.origin, e.field), e.message))?;
    let rv = ck.non_negative("vehicle_radius", c.vehicle_radius.unwrap_or(0.05))?;
    let obstacle = Obstacle::new(shape.clone(), rv);
    let (zo, d0) = (obstacle.center, obstacle.radius);
    let f = |v: f64| if v.abs() < 1e7 { format!("{v:.4}") } else { num(v) };
    let ball = format!("the ball that bounds the obstacle (z_O = ({}, {}), d0 = {})", f(zo[0]), f(zo[1]), f(d0));
    let z0 = Vector2::from_column_slice(&ck.vector("p0", &c.p0, 2)?);
    let target = Vector2::from_column_slice(&ck.vector("target", &c.target, 2)?);
    let target_r = (target - zo).norm();
    if !(target_r > d0) {
        return refuse(ck.origin, "target", format!("violates Assumption 6: z* must lie outside {ball}, i.e. |z* - z_O| > d0; here |z* - z_O| = {target_r:.4}"));
    }
    let start_r = (z0 - zo).norm();
    if !(start_r > d0) {
        return refuse(ck.origin, "p0", format!("the start z(0) must lie outside {ball}, where φ of eq. (24) is defined, i.e. |z(0) - z_O| > d0; here |z(0) - z_O| = {start_r:.4}"));
    }
    for (field, z, what) in [("target", target, "the target"), ("p0", z0, "the start")] {
        if obstacle.penetrates(&z) {
            return refuse(ck.origin, field, format!("the vehicle (radius vehicle_radius = {rv}) at {what} overlaps the obstacle: clearance {:.4} must be > 0", obstacle.clearance(&z)));
        }
    }
    Ok(Vehicle::new(obstacle, z0, target))
}

/// A point of S^{N-1} given in R^N, within 1e-6 of the sphere, then normalised.
fn unit<const N: usize>(ck: &Checker, field: &str, v: &[f64]) -> Result<SVector<f64, N>, InputError> {
    let p = SVector::<f64, N>::from_column_slice(&ck.vector(field, v, N)?);
    ck.on_manifold(field, Manifold::<N>::distance_to(&Sphere, &p), "the unit sphere")?;
    Ok(Manifold::<N>::retract(&Sphere, &p))
}

/// A rotation given as 9 numbers, row by row, within 1e-6 of SO(3), then projected onto it.
fn rotation(ck: &Checker, field: &str, v: &[f64]) -> Result<Matrix3<f64>, InputError> {
    let r = Matrix3::from_row_slice(&ck.vector(field, v, 9)?);
    let p = crate::manifold::rotation::vec(&r);
    ck.on_manifold(field, Rotations.distance_to(&p), "SO(3) (R^T R = I, det R = 1)")?;
    Ok(crate::manifold::rotation::unvec(&Rotations.retract(&p)))
}
