//! The tests of `math::manifold::catalogue` (src/math/manifold/catalogue.rs), from outside the crate: they use its public API (and `synseek_core::internals`).

use nalgebra::{SVector, Vector3};
use synseek_core::math::manifold::Manifold;
use synseek_core::math::rng::Rng;

use synseek_core::math::manifold::UnitSphere;
use synseek_core::math::manifold::catalogue::*;

#[test]
fn names_read_as_their_factors() {
    assert_eq!(Catalogued::parse("S2").unwrap().factors(), &[Factor::Sphere(2)]);
    assert_eq!(Catalogued::parse("SO(3)").unwrap().ambient(), 9);
    assert_eq!(Catalogued::parse("T^2").unwrap().factors(), &[Factor::Sphere(1), Factor::Sphere(1)]);
    let m = Catalogued::parse("S2 x R1").unwrap();
    assert_eq!((m.ambient(), m.dim(), m.name()), (4, 3, "S2 x R1".to_string()));
    for bad in ["S0", "Q3", "R", "", "S2 x", "SO4"] {
        assert!(Catalogued::parse(bad).is_err(), "{bad}");
    }
}

/// A catalogued S2 projects and retracts as `UnitSphere` does, bit for bit; a product's blocks
/// are each tangent and each on their factor.
#[test]
fn spheres_match_the_built_in_and_products_act_by_block() {
    let s2 = Catalogued::parse("S2").unwrap();
    let p = Vector3::new(1.0, 2.0, 2.0) / 3.0;
    let v = Vector3::new(0.3, -1.0, 0.7);
    assert_eq!(Manifold::<3>::project_tangent(&s2, &p, &v), UnitSphere.project_tangent(&p, &v));
    assert_eq!(Manifold::<3>::retract(&s2, &(p * 1.3)), UnitSphere.retract(&(p * 1.3)));
    let m = Catalogued::parse("S1 x R1 x SO3").unwrap();
    let r = nalgebra::Rotation3::from_scaled_axis(Vector3::new(0.3, -1.2, 2.0)).into_inner();
    let mut x = SVector::<f64, 12>::zeros();
    x[0] = 0.6;
    x[1] = 0.8;
    x[2] = 5.0;
    x.fixed_rows_mut::<9>(3).copy_from_slice(r.as_slice());
    let v = SVector::<f64, 12>::from_fn(|i, _| (i as f64 * 0.7).sin());
    let t = Manifold::<12>::project_tangent(&m, &x, &v);
    assert!((t[0] * 0.6 + t[1] * 0.8).abs() < 1e-15, "tangent to S1");
    assert_eq!(t[2], v[2], "R1 is unconstrained");
    let omega = r.transpose() * nalgebra::Matrix3::from_column_slice(&t.as_slice()[3..]);
    assert!((omega + omega.transpose()).norm() < 1e-14, "R^T V is skew on SO(3)");
    assert!(Manifold::<12>::distance_to(&m, &x) < 1e-12);
    let mut off = x;
    off[0] = 1.2;
    // (1.2, 0.8) is radial: its distance to S1 is its norm less 1.
    assert!((Manifold::<12>::distance_to(&m, &off) - (2.08f64.sqrt() - 1.0)).abs() < 1e-12);
}

#[test]
fn draws_lie_on_the_manifold() {
    let m = Catalogued::parse("S3 x SO3 x R2").unwrap();
    let mut rng = Rng::new(3);
    for _ in 0..50 {
        let p = m.draw(&mut rng, &[0.0; 15], 1.0);
        assert_eq!(p.len(), 15);
        assert!(m.distance_slices(&p) < 1e-12);
        assert!(p[13].abs() <= 1.0 && p[14].abs() <= 1.0);
    }
}
