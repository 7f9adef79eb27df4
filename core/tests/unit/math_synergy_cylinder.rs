//! The tests of `math::synergy::cylinder` (src/math/synergy/cylinder.rs), from outside the crate: they use its public API (and `synseek_core::internals`).

use nalgebra::Vector2;
use nalgebra::{Vector3, Vector5};
use synseek_core::math::synergy::{CircleFamily, PotentialFamily};

use synseek_core::math::manifold::{Cylinder, Manifold};
use synseek_core::math::synergy::grad_v_q;
use synseek_core::math::synergy::verify::{gradient_error, synergy_gap};
use synseek_core::math::synergy::*;

/// The paper's vehicles: z* = (0, 2) around the unit disk at 0, so ρ* = 0 and ϑ* = (0, 1).
fn family() -> CylinderFamily {
    CylinderFamily { rho_star: 0.0, circle: CircleFamily { target: Vector2::new(0.0, 1.0) } }
}

fn at(rho: f64, angle: f64) -> Vector3<f64> {
    Vector3::new(rho, angle.cos(), angle.sin())
}

fn basis(p: &Vector3<f64>) -> Vec<Vector3<f64>> {
    vec![Vector3::x(), Vector3::new(0.0, -p[2], p[1])]
}

#[test]
fn the_closed_form_at_a_few_points() {
    let f = family();
    // At p*, V_q = 0 for both q.
    for q in 1..=2 {
        assert!(PotentialFamily::<3>::v_q(&f, &at(0.0, std::f64::consts::FRAC_PI_2), q).abs() < 1e-15);
    }
    // At ρ = 1, ϑ = ϑ*: 1/2 + sqrt((e - 1)² + 1) - 1.
    let expected = 0.5 + ((1f64.exp() - 1.0).powi(2) + 1.0).sqrt() - 1.0;
    assert!((PotentialFamily::<3>::w(&f, &at(1.0, std::f64::consts::FRAC_PI_2)) - expected).abs() < 1e-14);
    // Straight behind the obstacle at ρ*, W = 2 (the circle's maximum).
    assert!((PotentialFamily::<3>::w(&f, &at(0.0, -std::f64::consts::FRAC_PI_2)) - 2.0).abs() < 1e-14);
}

#[test]
fn gradient_agrees_with_central_differences() {
    let f = family();
    for k in 0..60 {
        let p = at(-3.0 + 0.1 * k as f64, 0.3 + 0.77 * k as f64);
        for q in 1..=2 {
            let mut dirs = basis(&p);
            dirs.extend([Vector3::y(), Vector3::z()]);
            let err = gradient_error(&f, &p, q, &dirs);
            assert!(err < 1e-7, "q = {q}, p = {p:?}: {err}");
        }
    }
}

#[test]
fn the_heading_does_not_enter_v() {
    let f = family();
    let mu = at(0.4, 2.0);
    let with = |psi: f64| Vector5::new(mu[0], mu[1], mu[2], psi.cos(), psi.sin());
    for q in 1..=2 {
        let v3 = PotentialFamily::<3>::v_q(&f, &mu, q);
        assert_eq!(PotentialFamily::<5>::v_q(&f, &with(0.3), q), v3);
        assert_eq!(PotentialFamily::<5>::v_q(&f, &with(-2.0), q), v3);
        let g = grad_v_q(&f, &with(1.0), q);
        assert!(g[3] == 0.0 && g[4] == 0.0);
        assert!((Vector3::new(g[0], g[1], g[2]) - grad_v_q(&f, &mu, q)).norm() < 1e-15);
    }
}

#[test]
fn synergy_gap_exceeds_delta() {
    let f = family();
    let retract = |p: &Vector3<f64>| Manifold::<3>::retract(&Cylinder, p);
    let starts: Vec<Vector3<f64>> = (0..200).map(|k| at(-2.0 + 0.02 * k as f64, 0.1 + 0.631 * k as f64)).collect();
    let target = at(0.0, std::f64::consts::FRAC_PI_2);
    let found = synergy_gap(&f, &target, &starts, &basis, &retract);
    let (gap, found) = (found.delta_star, found.points.len());
    assert!(found >= 2, "each V_q has a critical point besides p*: found {found}");
    assert!(gap > 0.25, "Δ* = {gap} must exceed δ = 1/4");
}
