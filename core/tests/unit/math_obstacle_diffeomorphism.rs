//! The tests of `math::obstacle::diffeomorphism` (src/math/obstacle/diffeomorphism.rs), from outside the crate: they use its public API (and `synseek_core::internals`).

use nalgebra::{Vector2, Vector3};
use synseek_core::math::obstacle::diffeomorphism::*;

fn chart() -> Diffeomorphism {
    Diffeomorphism { center: Vector2::new(0.3, -0.7), d0: 1.2 }
}

/// Points on rings from just outside the ball to far away, all around it.
fn points() -> Vec<Vector2<f64>> {
    let c = chart();
    (0..200)
        .map(|k| {
            let a = 0.731 * k as f64;
            let r = c.d0 + 1e-3 * (1.07f64).powi(k as i32 % 120) + 0.01 * (k / 120) as f64;
            c.center + Vector2::new(a.cos(), a.sin()) * r
        })
        .collect()
}

#[test]
fn phi_inv_undoes_phi_and_lands_on_r_times_s1() {
    let c = chart();
    for z in points() {
        let p = c.phi(&z);
        assert!((p[1].hypot(p[2]) - 1.0).abs() < 1e-14);
        assert!((c.phi_inv(&p) - z).norm() < 1e-12 * (1.0 + z.norm()), "{z:?}");
    }
    // The target of the paper: z* = (0, 2) around the unit disk at 0 is p* = (0, 0, 1).
    let paper = Diffeomorphism { center: Vector2::zeros(), d0: 1.0 };
    assert!((paper.phi(&Vector2::new(0.0, 2.0)) - Vector3::new(0.0, 0.0, 1.0)).norm() < 1e-15);
}

#[test]
fn the_jacobian_agrees_with_central_differences() {
    let c = chart();
    for z in points() {
        let j = c.jacobian(&z);
        // A step small against the distance to the ball, where φ has its scale e^ρ.
        let h = 1e-4 * ((z - c.center).norm() - c.d0);
        for i in 0..2 {
            let mut e = Vector2::zeros();
            e[i] = h;
            let fd = (c.phi(&(z + e)) - c.phi(&(z - e))) / (2.0 * h);
            let scale = 1.0 + fd.norm();
            assert!((fd - j.column(i)).norm() < 1e-6 * scale, "z = {z:?}, column {i}: {fd:?} vs {:?}", j.column(i));
        }
    }
}
