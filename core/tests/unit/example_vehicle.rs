//! The tests of `example::vehicle` (src/example/vehicle.rs), from outside the crate: they use its public API (and `synseek_core::internals`).

use nalgebra::{Vector2, Vector3};
use synseek_core::example::*;
use synseek_core::math::obstacle::Obstacle;
use synseek_core::math::obstacle::ShapeConfig;
use synseek_core::math::perturbation::Perturbation;

fn paper() -> Vehicle {
    let o = Obstacle::new(ShapeConfig::Disk { center: [0.0, 0.0], radius: 1.0 }, 0.05);
    Vehicle::new(o, Vector2::new(0.0, -4.0), Vector2::new(0.0, 2.0))
}

#[test]
fn the_papers_target_and_bad_point() {
    let v = paper();
    assert!((v.mu_star() - Vector3::new(0.0, 0.0, 1.0)).norm() < 1e-15);
    assert!((v.chart.phi_inv(&v.bad_mu()) - Vector2::new(0.0, -2.0)).norm() < 1e-15, "NOTES: towards (0, -2)");
    assert!((v.distance(v.chart.phi(&v.z0).as_slice()) - 6.0).abs() < 1e-14);
    assert!((v.clearance(v.chart.phi(&v.z0).as_slice()) - (4.0 - 1.0 - 0.05)).abs() < 1e-9);
}

/// The chart's pull moves μ as the plane's pull moves z: φ(z + h d_z) ≈ μ + h d_μ.
#[test]
fn the_pull_is_the_planes_pushed_forward() {
    let v = paper();
    let z = Vector2::new(0.2, -2.3);
    let mu = v.chart.phi(&z);
    let bad = v.bad_mu();
    let d = v.perturbation(mu.as_slice(), 1.5, 0.5, bad.as_slice());
    let dz = Perturbation { amplitude: 1.5, radius: 0.5, toward: Vector2::new(0.0, -2.0) }.ambient(&z);
    assert!(dz.norm() > 0.1, "inside the pull's radius");
    let h = 1e-6;
    let fd = (v.chart.phi(&(z + dz * h)) - v.chart.phi(&(z - dz * h))) / (2.0 * h);
    assert!((fd - d).norm() < 1e-7 * d.norm(), "{fd:?} vs {d:?}");
    assert_eq!(v.perturbation(v.chart.phi(&Vector2::new(0.0, 3.0)).as_slice(), 1.5, 0.5, bad.as_slice()), Vector3::zeros());
}
