//! The tests of `example::nonholonomic` (src/example/nonholonomic.rs), from outside the crate: they use its public API (and `synseek_core::internals`).

use nalgebra::{SVector, Vector2};
use synseek_core::example::*;
use synseek_core::example::{Example, Vehicle};
use synseek_core::internals::nonholonomic_mu as mu;
use synseek_core::math::obstacle::{Obstacle, ShapeConfig};
use synseek_core::math::plant::Plant;
use synseek_core::math::plant::drive;

fn example() -> Nonholonomic {
    let o = Obstacle::new(ShapeConfig::Disk { center: [0.0, 0.0], radius: 1.0 }, 0.05);
    Nonholonomic::new(Vehicle::new(o, Vector2::new(0.0, -3.0), Vector2::new(0.0, 2.0)), Vector2::new(1.0, 0.0), 0.1)
}

/// In the plane the vehicle moves along its heading with speed θ_1 u_1 and turns at rate u_2:
/// the chart's velocity is Dφ of that, and the heading's derivative is u_2 S ψ.
#[test]
fn the_chart_velocity_is_the_pushforward_of_the_unicycle() {
    let e = example();
    let chart = e.vehicle.chart;
    let z = Vector2::new(1.5, -0.5);
    let a = 0.4f64;
    let m = chart.phi(&z);
    let p = SVector::<f64, 5>::new(m[0], m[1], m[2], a.cos(), a.sin());
    let (u1, u2) = (0.7, -2.0);
    for theta in [-1i8, 0, 1] {
        let v = drive(&e.plant, &p, &[theta], &[u1, u2]);
        let zdot = Vector2::new(a.cos(), a.sin()) * (theta as f64 * u1);
        let h = 1e-6;
        let fd = (chart.phi(&(z + zdot * h)) - chart.phi(&(z - zdot * h))) / (2.0 * h);
        assert!((mu(&v) - fd).norm() < 1e-7, "θ = {theta}");
        assert!((Vector2::new(v[3], v[4]) - Vector2::new(a.sin(), -a.cos()) * u2).norm() < 1e-15);
    }
}

/// The averaged flow is half the holonomic one (same b_i, gain γ/2), and descends V.
#[test]
fn the_averaged_flow_is_half_the_holonomic_and_leaves_the_heading() {
    let e = example();
    let hol = synseek_core::example::HolonomicPlant { chart: e.vehicle.chart };
    let p = e.initial();
    let grad = synseek_core::math::synergy::grad_v_q(e.family(), &p, 1);
    let f = e.plant.averaged_flow(&p, &grad, &[-1], 2.0);
    let g3 = mu(&grad);
    let fh = hol.averaged_flow(&mu(&p), &g3, &[1, 1], 2.0);
    assert!((mu(&f) * 2.0 - fh).norm() < 1e-14);
    assert_eq!((f[3], f[4]), (0.0, 0.0));
    assert!(grad.dot(&f) < 0.0);
    assert_eq!(e.plant.averaged_flow(&p, &grad, &[0], 2.0), SVector::<f64, 5>::zeros());
}
