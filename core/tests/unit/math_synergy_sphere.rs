//! The tests of `math::synergy::sphere` (src/math/synergy/sphere.rs), from outside the crate: they use its public API (and `synseek_core::internals`).

use nalgebra::Vector3;
use synseek_core::math::manifold::{Manifold, UnitSphere};
use synseek_core::math::synergy::verify::{gradient_error, synergy_gap};
use synseek_core::math::synergy::*;

fn family() -> SphereFamily {
    SphereFamily { target: Vector3::z(), perp: Vector3::y() }
}

/// A near-uniform set of points on S2 (Fibonacci lattice).
fn fibonacci(n: usize) -> Vec<Vector3<f64>> {
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    (0..n)
        .map(|k| {
            let z = 1.0 - 2.0 * (k as f64 + 0.5) / n as f64;
            let r = (1.0 - z * z).sqrt();
            Vector3::new(r * (golden * k as f64).cos(), r * (golden * k as f64).sin(), z)
        })
        .collect()
}

fn basis(p: &Vector3<f64>) -> Vec<Vector3<f64>> {
    let a = if p.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
    let e1 = (a - p * p.dot(&a)).normalize();
    vec![e1, p.cross(&e1)]
}

#[test]
fn phi_q_maps_the_sphere_to_itself_and_gradients_match_central_differences() {
    let f = family();
    for p in fibonacci(300) {
        for q in 1..=2 {
            assert!((f.phi_q(&p, q).norm() - 1.0).abs() < 1e-14);
            let mut dirs = basis(&p);
            dirs.extend([Vector3::x(), Vector3::y(), Vector3::z()]);
            let err = gradient_error(&f, &p, q, &dirs);
            assert!(err < 1e-8, "q = {q}, p = {p:?}: {err}");
        }
    }
}

#[test]
fn synergy_gap_exceeds_delta() {
    let f = family();
    let retract = |p: &Vector3<f64>| Manifold::<3>::retract(&UnitSphere, p);
    let found = synergy_gap(&f, &f.target, &fibonacci(400), &basis, &retract);
    let (gap, found) = (found.delta_star, found.points.len());
    assert!(found >= 2, "each V_q has critical points besides p*: found {found}");
    assert!(gap > 0.2, "Δ* = {gap} must exceed δ = 1/5");
}
