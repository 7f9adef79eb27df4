//! The tests of `example::custom` (src/example/custom.rs), from outside the crate: they use its public API (and `synseek_core::internals`).

use nalgebra::{SVector, Vector3};
use std::collections::BTreeMap;
use std::sync::Arc;
use synseek_core::math::expression::Set;
use synseek_core::math::manifold::catalogue::Catalogued;
use synseek_core::math::synergy::PotentialFamily;
use synseek_core::math::uncertainty::Rng;

use synseek_core::example::custom::*;
use synseek_core::math::expression::Names;
use synseek_core::math::synergy::grad_v_q_dual;

fn system<const N: usize>(manifold: &str, w: &str, family: impl FnOnce(Names<'_>) -> FamilyForm) -> Custom<N> {
    let (constants, definitions) = (BTreeMap::new(), BTreeMap::from([("a".to_string(), "(1 - p2) / 2".to_string())]));
    let points = BTreeMap::new();
    let names = Names { coordinates: N, constants: &constants, definitions: &definitions, points: &points, definitions_key: "system.define" };
    let spec = Spec {
        manifold: Catalogued::parse(manifold).unwrap(),
        manifold_name: "test",
        fields: Fields::Tangent,
        w: Set::compile(names, &[("system.W".into(), w.into())]).unwrap(),
        family: family(names),
        delta_range: (0.0, 1.0),
        display: vec![0, 1],
        spread: 1.0,
    };
    Custom { spec: Arc::new(spec), p0: SVector::zeros(), target: SVector::zeros(), bad: SVector::zeros() }
}

/// The closed-form chain rule of the rotation family and the reverse sweep of a typed family
/// against forward-mode dual numbers through `v_q` (num-dual's derivatives, another route),
/// at points of M and off it (the gradient is the ambient one).
fn agrees<const N: usize>(f: &Custom<N>, points: usize) {
    let mut rng = Rng::new(7);
    for _ in 0..points {
        let mut p = SVector::<f64, N>::from_fn(|_, _| 2.0 * rng.uniform() - 1.0);
        if rng.uniform() < 0.5 {
            f.spec.manifold.retract_slice(p.as_mut_slice());
        }
        for q in 1..=f.modes() {
            let (closed, dual) = (f.gradient(&p, q), grad_v_q_dual(f, &p, q));
            assert!((closed - dual).norm() < 1e-12 * (1.0 + dual.norm()), "{} q = {q} at {p:?}: {closed:?} vs {dual:?}", f.spec.manifold.name());
        }
    }
}

#[test]
fn the_typed_families_gradients_are_the_dual_numbers_ones() {
    let rotation = |gains: Vec<f64>, axis: Vector3<f64>| move |_: Names<'_>| FamilyForm::Rotation { gains, axis };
    agrees(&system::<2>("S1", "1 - p2 + 0.3 * p1 * p2", rotation(vec![0.5, -0.5], Vector3::zeros())), 50);
    agrees(&system::<3>("S2", "1 - p3 + 0.2 * p1^2", rotation(vec![0.5, -0.5], Vector3::new(0.0, 0.6, 0.8))), 50);
    agrees(&system::<9>("SO3", "0.9 * (1 - p1) + 1.1 * (1 - p5) + (1 - p9) + 0.1 * p2 * p4", rotation(vec![0.25, -0.25], Vector3::new(11.0, 12.0, 13.0).normalize())), 50);
    let typed = |names: Names<'_>| {
        let v = ["1 - (-sin(a) * p1 + cos(a) * p2)", "1 - (sin(a) * p1 + cos(a) * p2)"];
        FamilyForm::Expressions(Set::compile(names, &v.iter().enumerate().map(|(i, t)| (format!("system.V[{i}]"), t.to_string())).collect::<Vec<_>>()).unwrap())
    };
    agrees(&system::<2>("S1", "1 - p2", typed), 50);
    agrees(&system::<2>("S1", "1 - p2", |_| FamilyForm::Single), 10);
}
