//! From a parsed scenario to something that runs: the example-specific checks (initial state on
//! the manifold, target, family data) and the common ones, then the example and run settings.

use nalgebra::{Matrix3, SVector, Vector2, Vector3};

use super::validate::Shape;
use super::{Checker, ExampleKind, ScenarioConfig, Source, validate_common};
use crate::controller::{Law, MinimumSeeking, Oscillator};
use crate::error::{InputError, refuse};
use crate::example::{Circle, Example, RigidBody, Sphere2};
use crate::hybrid::{Priority, SolverOptions};
use crate::manifold::{Manifold, Rotations, Sphere};
use crate::scene::Scene;
use crate::simulation::{RunOutput, RunSettings, run};
use crate::synergy::{CircleFamily, PotentialFamily, RotationFamily, SphereFamily};

/// One of the examples, concretely.
#[derive(Debug, Clone)]
pub enum AnyExample {
    Circle(Circle),
    Sphere(Sphere2),
    So3(RigidBody),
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
        match &self.example {
            AnyExample::Circle(e) => run(e, law, &self.settings),
            AnyExample::Sphere(e) => run(e, law, &self.settings),
            AnyExample::So3(e) => run(e, law, &self.settings),
        }
    }

    pub fn scene(&self) -> Scene {
        match &self.example {
            AnyExample::Circle(e) => e.scene(),
            AnyExample::Sphere(e) => e.scene(),
            AnyExample::So3(e) => e.scene(),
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
    };
    let schedule = validate_common(c, &source.origin, &shape)?;
    let eta0 = c.eta0.clone().unwrap_or_else(|| vec![[1.0, 0.0]; c.periods.len()]);
    let oscillators: Vec<Oscillator> = c
        .periods
        .iter()
        .zip(&eta0)
        .map(|(t, e)| Oscillator::new(*t, c.epsilon, Vector2::new(e[0], e[1]).normalize()))
        .collect();
    let inputs = match &example {
        AnyExample::Circle(e) => e.es_inputs(),
        AnyExample::Sphere(e) => e.es_inputs(),
        AnyExample::So3(e) => e.es_inputs(),
    };
    let es = MinimumSeeking { gamma: c.gamma, kappa: c.kappa, epsilon: c.epsilon, oscillators, inputs };
    let s = &c.solver;
    let solver = SolverOptions {
        step: es.fastest_period() / s.steps_per_period,
        t_end: c.t_end,
        j_max: s.j_max,
        priority: if s.priority == "flow" { Priority::Flow } else { Priority::Jump },
        zeno_jumps: s.zeno_jumps,
        zeno_window: s.zeno_window,
        ..SolverOptions::default()
    };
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
        smooth_step: s.smooth_step,
        samples_per_second: s.samples_per_second,
        interrupt: None,
    };
    Ok(Prepared { config: source.config.clone(), origin: source.origin.clone(), example, settings })
}

fn shape<const N: usize, F: PotentialFamily<N>>(r: usize, osc: usize, f: &F, manifold: &'static str) -> Shape {
    Shape { directions: r, switching: vec![true; r], oscillators: osc, delta_range: f.delta_range(), modes: f.modes(), manifold }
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
