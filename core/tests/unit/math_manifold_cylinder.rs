//! The tests of `math::manifold::cylinder` (src/math/manifold/cylinder.rs), from outside the crate: they use its public API (and `synseek_core::internals`).

use nalgebra::{Vector3, Vector5};
use synseek_core::math::manifold::Manifold;

use synseek_core::math::manifold::*;

#[test]
fn retraction_normalises_each_circle_and_fixes_the_line() {
    let p = Vector5::new(-2.5, 3.0, 4.0, 0.0, -0.5);
    let r = Cylinder.retract(&p);
    assert_eq!(r, Vector5::new(-2.5, 0.6, 0.8, 0.0, -1.0));
    assert!(Manifold::<5>::distance_to(&Cylinder, &r) < 1e-15);
}

#[test]
fn projection_is_orthogonal_onto_the_tangent_space() {
    let p = Vector3::new(0.7, 0.6, -0.8);
    let v = Vector3::new(1.5, 2.0, -1.0);
    let pv = Cylinder.project_tangent(&p, &v);
    // Tangent: no component along ϑ; the line's component untouched.
    assert!((pv[1] * p[1] + pv[2] * p[2]).abs() < 1e-15);
    assert_eq!(pv[0], v[0]);
    // Orthogonal: the residual is along (0, ϑ).
    let res = v - pv;
    assert!(res[0] == 0.0 && (res[1] * p[2] - res[2] * p[1]).abs() < 1e-15);
    assert!((Cylinder.project_tangent(&p, &pv) - pv).norm() < 1e-15);
}
