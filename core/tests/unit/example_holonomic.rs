//! The tests of `example::holonomic` (src/example/holonomic.rs), from outside the crate: they use its public API (and `synseek_core::internals`).

use nalgebra::SVector;
use nalgebra::{Vector2, Vector3};
use synseek_core::example::scene::Scene;
use synseek_core::example::{Example, Vehicle};
use synseek_core::math::controller::EsInput;
use synseek_core::math::plant::Plant;
use synseek_core::math::synergy::CylinderFamily;

use synseek_core::example::*;
use synseek_core::math::obstacle::{Obstacle, ShapeConfig};

fn example() -> Holonomic {
    let o = Obstacle::new(ShapeConfig::Disk { center: [0.0, 0.0], radius: 1.0 }, 0.05);
    Holonomic::new(Vehicle::new(o, Vector2::new(0.0, -4.0), Vector2::new(0.0, 2.0)))
}

/// b_i is the push-forward of e_i: moving z along e_i moves p = φ(z) along b_i.
#[test]
fn b_i_pushes_the_plane_axes_forward() {
    let e = example();
    let chart = e.vehicle.chart;
    for z in [Vector2::new(0.3, -1.5), Vector2::new(-2.0, 0.7), Vector2::new(5.0, 4.0)] {
        let p = chart.phi(&z);
        for i in 0..2 {
            let h = 1e-6;
            let step = Vector2::ith(i, h);
            let fd = (chart.phi(&(z + step)) - chart.phi(&(z - step))) / (2.0 * h);
            assert!((fd - e.plant.b(&p, i)).norm() < 1e-6 * fd.norm(), "z = {z:?}, i = {i}");
        }
    }
}

/// `example` with every step's clearance computed exactly (no `clearance_point`, so no skip).
struct EveryStep(Holonomic);

impl Example<3> for EveryStep {
    type Plant = HolonomicPlant;
    type Family = CylinderFamily;
    fn plant(&self) -> &HolonomicPlant {
        self.0.plant()
    }
    fn family(&self) -> &CylinderFamily {
        self.0.family()
    }
    fn initial(&self) -> SVector<f64, 3> {
        self.0.initial()
    }
    fn target(&self) -> SVector<f64, 3> {
        self.0.target()
    }
    fn bad_point(&self) -> SVector<f64, 3> {
        self.0.bad_point()
    }
    fn distance(&self, p: &SVector<f64, 3>) -> f64 {
        self.0.distance(p)
    }
    fn display(&self, p: &SVector<f64, 3>) -> [f32; 3] {
        self.0.display(p)
    }
    fn scene(&self) -> Scene {
        self.0.scene()
    }
    fn perturbation_toward(&self, p: &SVector<f64, 3>, amplitude: f64, radius: f64, toward: &SVector<f64, 3>) -> SVector<f64, 3> {
        self.0.perturbation_toward(p, amplitude, radius, toward)
    }
    fn clearance(&self, p: &SVector<f64, 3>) -> Option<f64> {
        self.0.clearance(p)
    }
    fn es_inputs(&self) -> Vec<EsInput> {
        self.0.es_inputs()
    }
}

/// Skipping the exact clearance where the 1-Lipschitz bound rules out a new smallest one and a
/// collision changes nothing: a vehicle of radius 0.3 that starts 0.06 from the disk and is
/// sent to a target 0.2 from it (so that its smallest clearance falls, turns negative and the
/// run collides) gives the trace of the same run with every step's clearance computed.
#[test]
fn skipping_the_clearance_by_its_bound_changes_nothing() {
    let o = Obstacle::new(ShapeConfig::Disk { center: [0.0, 0.0], radius: 1.0 }, 0.3);
    let e = Holonomic::new(Vehicle::new(o, Vector2::new(0.3, -1.33), Vector2::new(0.0, 1.2)));
    let every = EveryStep(e.clone());
    for law in [synseek_core::math::controller::Law::Hybrid, synseek_core::math::controller::Law::Nonhybrid] {
        let settings = synseek_core::simulation::RunSettings::builder(20.0).epsilon(0.23).gamma(2.0).perturbation(1.5, 0.5).build(&e).unwrap();
        let skipped = synseek_core::simulation::run(&e, law, &settings).unwrap().trace;
        let exact = synseek_core::simulation::run(&every, law, &settings).unwrap().trace;
        assert_eq!(skipped, exact, "{law:?}");
        let min = skipped.min_clearance.expect("a clearance");
        assert!(min < 0.0 && skipped.collisions > 0, "{law:?}: the run grazes the disk (smallest clearance {min}, {} collisions)", skipped.collisions);
    }
}

/// Assumption 1 (span): b_1, b_2 span T_p(R × S1), so the averaged flow is a descent for V.
#[test]
fn the_inputs_span_the_tangent_space() {
    let e = example();
    let p = e.initial();
    let (b1, b2) = (e.plant.b(&p, 0), e.plant.b(&p, 1));
    let tangent_theta = Vector3::new(0.0, -p[2], p[1]);
    // Both tangent, and independent.
    for b in [b1, b2] {
        assert!((b[1] * p[1] + b[2] * p[2]).abs() < 1e-15);
    }
    let det = b1[0] * b2.dot(&tangent_theta) - b2[0] * b1.dot(&tangent_theta);
    assert!(det.abs() > 1e-3, "det = {det}");
}
