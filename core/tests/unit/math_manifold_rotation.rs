//! The tests of `math::manifold::rotation` (src/math/manifold/rotation.rs), from outside the crate: they use its public API (and `synseek_core::internals`).

use nalgebra::{Matrix3, SVector};
use nalgebra::{Rotation3, Vector3};
use synseek_core::math::manifold::Manifold;

use synseek_core::math::manifold::rotation::*;

#[test]
fn retraction_returns_a_rotation_and_fixes_rotations() {
    let r = Rotation3::from_scaled_axis(Vector3::new(0.3, -1.2, 2.0)).into_inner();
    let p = vec(&r);
    assert!((SO3.retract(&p) - p).norm() < 1e-13);
    let noisy = p + SVector::<f64, 9>::from_fn(|i, _| 1e-3 * ((i as f64) * 1.7).sin());
    let back = unvec(&SO3.retract(&noisy));
    assert!((back.transpose() * back - Matrix3::identity()).norm() < 1e-13);
    assert!((back.determinant() - 1.0).abs() < 1e-13);
}

/// Newton's iteration near SO(3) and the SVD agree on the polar factor to a few ulp (the
/// SVD's own result is orthogonal to 1.1e-15 only, Newton's to 2.2e-16), on either side of
/// the reach; a reflection-near point and a far point go to the SVD.
#[test]
fn newton_and_svd_give_the_same_polar_factor() {
    let r = Rotation3::from_scaled_axis(Vector3::new(1.1, 0.4, -2.5)).into_inner();
    for (scale, near) in [(1e-9, true), (1e-5, true), (1e-3, true), (3e-3, true), (2e-2, false), (0.3, false)] {
        let p = vec(&r) + SVector::<f64, 9>::from_fn(|i, _| scale * ((i as f64) * 2.3 + 0.5).cos());
        let (newton, svd) = (SO3.retract(&p), retract_svd(&p));
        assert!((newton - svd).amax() < 1e-15, "scale {scale}: {:e}", (newton - svd).amax());
        assert_eq!(newton == svd, !near, "scale {scale}: Newton's side is {near}");
        let back = unvec(&newton);
        let orthogonal = (back.transpose() * back - Matrix3::identity()).amax();
        assert!(orthogonal < if near { 5e-16 } else { 4e-15 }, "scale {scale}: {orthogonal:e}");
    }
    let flip = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1.0));
    let reflection = vec(&(r * flip));
    assert_eq!(SO3.retract(&reflection), retract_svd(&reflection));
    assert!((unvec(&SO3.retract(&reflection)).determinant() - 1.0).abs() < 1e-13);
}

/// `retract_lanes` in 8 lanes is the scalar retraction lane by lane, bit for bit, with some
/// lanes on the SVD's side.
#[test]
fn the_retraction_in_lanes_is_the_scalar_one() {
    use synseek_core::math::lanes::Lanes;
    let points: Vec<SVector<f64, 9>> = (0..8)
        .map(|l| {
            let r = Rotation3::from_scaled_axis(Vector3::new(0.2 * l as f64, 1.0 - 0.3 * l as f64, 0.5)).into_inner();
            let scale = [1e-12, 1e-6, 5e-3, 0.05, 1e-4, 0.5, 0.0, 2e-3][l];
            vec(&r) + SVector::<f64, 9>::from_fn(|i, _| scale * ((i * (l + 1)) as f64).sin())
        })
        .collect();
    let lanes: [Lanes<8>; 9] = std::array::from_fn(|n| Lanes(std::array::from_fn(|l| points[l][n])));
    let out = SO3::retract_lanes(&lanes);
    for (l, p) in points.iter().enumerate() {
        let alone = SO3.retract(p);
        for n in 0..9 {
            assert_eq!(out[n].0[l].to_bits(), alone[n].to_bits(), "lane {l}, entry {n}");
        }
    }
}

#[test]
fn projection_lands_in_r_times_skew() {
    let r = Rotation3::from_scaled_axis(Vector3::new(-0.4, 0.9, 0.2)).into_inner();
    let v = SVector::<f64, 9>::from_fn(|i, _| (i as f64 + 1.0).cos());
    let pv = unvec(&SO3.project_tangent(&vec(&r), &v));
    let omega = r.transpose() * pv;
    assert!((omega + omega.transpose()).norm() < 1e-14);
    // Orthogonality: <v - Pv, Pv>_F = 0.
    let res = unvec(&v) - pv;
    assert!((res.component_mul(&pv)).sum().abs() < 1e-14);
}
