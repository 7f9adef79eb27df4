//! The tests of `simulation::scenario::robustness` (src/simulation/scenario/robustness.rs), from outside the crate: they use its public API (and `synseek_core::internals`).

use nalgebra::{SVector, Vector3};
use synseek_core::example::Example;
use synseek_core::math::manifold::Manifold;
use synseek_core::math::plant::Plant;

use synseek_core::math::manifold::rotation::{hat, unvec};
use synseek_core::simulation::scenario::robustness::*;

/// An orthonormal basis of T_pM for each escape scenario's space.
fn sphere_basis<const N: usize>(p: &SVector<f64, N>) -> Vec<SVector<f64, N>> {
    (0..N)
        .map(|i| {
            let mut e = SVector::<f64, N>::zeros();
            e[i] = 1.0;
            e - p * p[i]
        })
        .fold(Vec::new(), |mut acc: Vec<SVector<f64, N>>, mut v| {
            for b in &acc {
                v -= b * b.dot(&v);
            }
            if v.norm() > 1e-6 {
                acc.push(v.normalize());
            }
            acc
        })
}

fn body_basis(p: &SVector<f64, 9>) -> Vec<SVector<f64, 9>> {
    let r = unvec(p);
    [Vector3::x(), Vector3::y(), Vector3::z()].iter().map(|e| synseek_core::math::manifold::rotation::vec(&(r * hat(e))) / 2f64.sqrt()).collect()
}

/// (ρ, ϑ) of R × S1 (and the heading, fixed: V does not depend on it).
fn cylinder_basis<const N: usize>(p: &SVector<f64, N>) -> Vec<SVector<f64, N>> {
    let mut e0 = SVector::<f64, N>::zeros();
    e0[0] = 1.0;
    let mut e1 = SVector::<f64, N>::zeros();
    e1[1] = -p[2];
    e1[2] = p[1];
    vec![e0, e1]
}

/// The checks of one escape start: the tangential gradient of V_{q0} vanishes to 1e-9, the start
/// is not the target, μ(p0, q0) > δ (the hybrid law must jump), the pull sits at p0, and Newton
/// from a start 0.05 away converges back to it (the file's numbers are the critical point, not
/// just a point of small slope).
fn check<const N: usize, E: Example<N>>(name: &str, e: &E, p: &synseek_core::simulation::scenario::Prepared, basis: &dyn Fn(&SVector<f64, N>) -> Vec<SVector<f64, N>>) {
    let q0 = p.settings.q0;
    let p0 = e.initial();
    let m = e.plant().manifold();
    let g = m.project_tangent(&p0, &synseek_core::math::synergy::grad_v_q(e.family(), &p0, q0));
    assert!(g.norm() < 1e-9, "{name}: |grad V_{q0}| = {:e} at p0", g.norm());
    assert!(e.distance(&p0) > 0.5, "{name}: p0 is not the target");
    let mu = synseek_core::math::synergy::mu(e.family(), &p0, q0);
    assert!(mu > p.settings.delta, "{name}: mu(p0, {q0}) = {mu} must exceed delta = {}", p.settings.delta);
    let toward = p.settings.toward.as_ref().expect("the pull has a `toward`");
    assert!((SVector::<f64, N>::from_column_slice(toward) - p0).norm() < 1e-12, "{name}: the pull sits at p0");
    let off = m.retract(&(p0 + basis(&p0)[0] * 0.05 + basis(&p0)[basis(&p0).len() - 1] * 0.03));
    let found = critical_point(e, q0, &off, basis).unwrap_or_else(|| panic!("{name}: Newton converges"));
    assert!((found - p0).norm() < 1e-9, "{name}: Newton finds {found:?}, the file says {p0:?}");
}

#[test]
fn every_escape_start_is_a_critical_point_of_v_q0_with_mu_above_delta() {
    for name in ["circle-escape", "sphere-escape", "so3-escape", "holonomic-escape", "nonholonomic-escape"] {
        let p = synseek_core::simulation::scenario::prepare(synseek_core::simulation::scenario::load(Some(name), None, &[]).unwrap()).unwrap();
        use synseek_core::example::{Circle, Holonomic, Nonholonomic, RigidBody, Sphere2};
        use synseek_core::simulation::Typed;
        let any = p.example.as_any();
        if let Some(e) = any.downcast_ref::<Typed<2, Circle>>().map(|t| &t.example) {
            check(name, e, &p, &sphere_basis::<2>);
        } else if let Some(e) = any.downcast_ref::<Typed<3, Sphere2>>().map(|t| &t.example) {
            check(name, e, &p, &sphere_basis::<3>);
        } else if let Some(e) = any.downcast_ref::<Typed<9, RigidBody>>().map(|t| &t.example) {
            check(name, e, &p, &body_basis);
        } else if let Some(e) = any.downcast_ref::<Typed<3, Holonomic>>().map(|t| &t.example) {
            check(name, e, &p, &cylinder_basis::<3>);
        } else if let Some(e) = any.downcast_ref::<Typed<5, Nonholonomic>>().map(|t| &t.example) {
            check(name, e, &p, &cylinder_basis::<5>);
        } else {
            panic!("{name}: an example this test does not know");
        }
    }
}

#[test]
fn toward_and_noise_are_checked_with_their_field_named() {
    let bad = |sets: &[&str]| {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        synseek_core::simulation::scenario::prepare(synseek_core::simulation::scenario::load(Some("circle"), None, &sets).unwrap()).unwrap_err()
    };
    assert!(bad(&["perturbation.toward=[0.5, 0.5]"]).context.ends_with("perturbation.toward"));
    assert!(bad(&["perturbation.toward=[0, 1, 0]"]).context.ends_with("perturbation.toward"));
    let e = bad(&["noise.logic=0.1", "noise.hold=0.0001"]);
    assert!(e.context.ends_with("noise.hold") && e.message.contains("multiple"), "{e}");
    assert!(bad(&["noise.logic=-0.1"]).context.ends_with("noise.logic"));
    let vehicle = synseek_core::simulation::scenario::prepare(synseek_core::simulation::scenario::load(Some("holonomic"), None, &["perturbation.toward=[0.2, 0.3]".into()]).unwrap()).unwrap_err();
    assert!(vehicle.context.ends_with("perturbation.toward") && vehicle.message.contains("outside"), "{vehicle}");
    // Accepted: the pull moves, and a [noise] table with the default hold (one sample period).
    let ok = synseek_core::simulation::scenario::prepare(synseek_core::simulation::scenario::load(Some("circle"), None, &["perturbation.toward=[1, 0]".into(), "noise.logic=0.05".into()]).unwrap())
        .unwrap();
    assert_eq!(ok.settings.toward, Some(vec![1.0, 0.0]));
    assert_eq!(ok.settings.noise.as_ref().map(|n| n.hold), Some(0.02));
}
