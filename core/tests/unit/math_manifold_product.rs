//! The tests of `math::manifold::product` (src/math/manifold/product.rs), from outside the crate: they use its public API (and `synseek_core::internals`).

use nalgebra::{Vector2, Vector3, Vector5};
use synseek_core::math::manifold::Manifold;

use synseek_core::math::manifold::product::*;
use synseek_core::math::manifold::{Cylinder, UnitSphere};

#[test]
fn blocks_act_alone_as_on_each_factor() {
    // S1 × (R × S1) in R^5: the same as the cylinder R × S1 × S1 with its blocks reordered.
    let m = Product::<UnitSphere, Cylinder, 2, 3>::new(UnitSphere, Cylinder);
    let p = Vector5::new(0.0, 2.0, -1.5, 3.0, 4.0);
    let r = m.retract(&p);
    assert_eq!(r, Vector5::new(0.0, 1.0, -1.5, 0.6, 0.8));
    let v = Vector5::new(1.0, 2.0, 3.0, 4.0, 5.0);
    let pv = m.project_tangent(&r, &v);
    assert_eq!(split::<f64, 2, 3, 5>(&pv).0, Manifold::<2>::project_tangent(&UnitSphere, &Vector2::new(0.0, 1.0), &Vector2::new(1.0, 2.0)));
    assert_eq!(split::<f64, 2, 3, 5>(&pv).1, Manifold::<3>::project_tangent(&Cylinder, &Vector3::new(-1.5, 0.6, 0.8), &Vector3::new(3.0, 4.0, 5.0)));
    // An orthogonal projection: idempotent, and the residual is normal to the result.
    assert!((m.project_tangent(&r, &pv) - pv).norm() < 1e-15);
    assert!((v - pv).dot(&pv).abs() < 1e-14);
}
