//! The tests of `math::manifold::sphere` (src/math/manifold/sphere.rs), from outside the crate: they use its public API (and `synseek_core::internals`).

use nalgebra::Vector3;
use synseek_core::math::manifold::Manifold;

use synseek_core::math::manifold::*;

#[test]
fn projection_is_tangent_and_idempotent() {
    let p = Vector3::new(1.0, 2.0, 2.0) / 3.0;
    let v = Vector3::new(0.3, -1.0, 0.7);
    let pv = UnitSphere.project_tangent(&p, &v);
    assert!(pv.dot(&p).abs() < 1e-15);
    assert!((UnitSphere.project_tangent(&p, &pv) - pv).norm() < 1e-15);
    assert!((UnitSphere.retract(&(p * 1.3)) - p).norm() < 1e-15);
}
