//! The tests of `math::perturbation` (src/math/perturbation.rs), from outside the crate: they use its public API (and `synseek_core::internals`).

use nalgebra::Vector2;

use synseek_core::math::manifold::UnitSphere;
use synseek_core::math::perturbation::*;

#[test]
fn vanishes_outside_its_radius_and_pulls_towards_p_sharp() {
    let d = Perturbation { amplitude: 3.0, radius: 0.3, toward: Vector2::new(0.0, -1.0) };
    let far = Vector2::new(1.0, 0.0);
    assert_eq!(d.at(&UnitSphere, &far), Vector2::zeros());
    let a = 0.1f64;
    let near = Vector2::new(a.sin(), -a.cos());
    let v = d.at(&UnitSphere, &near);
    assert!(v.dot(&near).abs() < 1e-15, "tangent");
    assert!(v[0] < 0.0, "towards p# = (0, -1)");
    assert_eq!(d.at(&UnitSphere, &d.toward), Vector2::zeros(), "p# is an equilibrium of d");
}
