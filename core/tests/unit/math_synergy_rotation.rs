//! The tests of `math::synergy::rotation` (src/math/synergy/rotation.rs), from outside the crate: they use its public API (and `synseek_core::internals`).

use nalgebra::Rotation3;
use nalgebra::{Matrix3, SVector, Vector3};
use synseek_core::math::synergy::PotentialFamily;

use synseek_core::math::manifold::rotation::{hat, unvec, vec};
use synseek_core::math::manifold::{Manifold, SO3};
use synseek_core::math::synergy::verify::{gradient_error, synergy_gap};
use synseek_core::math::synergy::*;
use synseek_core::math::uncertainty::Rng;

fn family() -> RotationFamily {
    RotationFamily::from_weights(Vector3::new(11.0, 12.0, 13.0))
}

/// Haar-random rotations (uniform unit quaternions from four normals).
fn haar(n: usize, seed: u64) -> Vec<SVector<f64, 9>> {
    let mut rng = Rng::new(seed);
    (0..n)
        .map(|_| {
            let q = nalgebra::Quaternion::new(rng.normal(), rng.normal(), rng.normal(), rng.normal());
            vec(nalgebra::UnitQuaternion::from_quaternion(q).to_rotation_matrix().matrix())
        })
        .collect()
}

/// vec(R ê_i) / sqrt(2): orthonormal in the Frobenius metric.
fn basis(p: &SVector<f64, 9>) -> Vec<SVector<f64, 9>> {
    let r = unvec(p);
    [Vector3::x(), Vector3::y(), Vector3::z()].iter().map(|e| vec(&(r * hat(e))) / 2f64.sqrt()).collect()
}

#[test]
fn the_papers_matrix_a_is_diag_11_12_13_over_12() {
    let f = family();
    assert!((f.a - Vector3::new(11.0, 12.0, 13.0) / 12.0).norm() < 1e-15);
}

#[test]
fn phi_q_maps_so3_to_itself_and_gradients_match_central_differences() {
    let f = family();
    for p in haar(100, 3) {
        for q in 1..=2 {
            let r = f.phi_q(&p, q);
            assert!((r.transpose() * r - Matrix3::identity()).norm() < 1e-13);
            assert!((r.determinant() - 1.0).abs() < 1e-13);
            let mut dirs = basis(&p);
            dirs.push(SVector::<f64, 9>::from_fn(|i, _| (i as f64 * 0.7).sin()));
            let err = gradient_error(&f, &p, q, &dirs);
            assert!(err < 1e-8, "q = {q}: {err}");
        }
    }
}

/// The lane formula of V_q (the measured value) is the libm-based V_q of the gradients and
/// pictures within a few ulp, and its minimum is the smaller mode's.
#[test]
fn the_lane_value_is_v_q_to_rounding() {
    let f = family();
    let mut worst = 0.0f64;
    for p in haar(500, 5) {
        for q in 1..=2 {
            let (v, min) = f.value_and_min(&p, q);
            worst = worst.max((v - f.v_q(&p, q)).abs() / f.v_q(&p, q).abs().max(1.0));
            assert_eq!(min, f.value(&p, 1).min(f.value(&p, 2)));
        }
    }
    assert!(worst < 1e-14, "relative difference {worst:e}");
}

/// The closed-form gradient is the dual numbers' to rounding, also off SO(3) (V_q is
/// extended to R^9 by its formula).
#[test]
fn the_closed_form_gradient_is_the_dual_numbers_one() {
    let f = family();
    let mut worst = 0.0f64;
    for (n, p) in haar(200, 9).into_iter().enumerate() {
        let off = p + SVector::<f64, 9>::from_fn(|i, _| 0.05 * ((i + n) as f64).sin());
        for x in [p, off] {
            for q in 1..=2 {
                let (closed, dual) = (f.gradient(&x, q), synseek_core::math::synergy::grad_v_q_dual(&f, &x, q));
                worst = worst.max((closed - dual).amax() / dual.amax().max(1.0));
            }
        }
    }
    assert!(worst < 1e-14, "relative difference {worst:e}");
}

#[test]
fn synergy_gap_exceeds_delta() {
    let f = family();
    let retract = |p: &SVector<f64, 9>| SO3.retract(p);
    let mut starts = haar(300, 11);
    // Include the critical points of W itself (rotations by π about each axis).
    for axis in [Vector3::x(), Vector3::y(), Vector3::z()] {
        starts.push(vec(Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), std::f64::consts::PI).matrix()));
    }
    let target = vec(&Matrix3::identity());
    let found = synergy_gap(&f, &target, &starts, &basis, &retract);
    let (gap, found) = (found.delta_star, found.points.len());
    assert!(found >= 6, "each V_q has at least three critical points besides I: found {found}");
    assert!(gap > 0.2, "Δ* = {gap} must exceed δ = 1/5");
}
