//! The scenario fields of the robustness studies: `perturbation.toward` (where the adversarial pull
//! points, e.g. a critical point of V_q rather than of W) and the `[noise]` table (measurement
//! noise, `uncertainty::noise`), checked and converted to what a run uses.

use nalgebra::SVector;

use super::registration::Registration;
use super::validate::num;
use super::{Checker, ScenarioConfig};
use crate::error::{InputError, refuse};
use crate::example::Example;
use crate::math::manifold::Manifold;
use crate::math::plant::Plant;
use crate::math::uncertainty::noise::NoiseSettings;

/// `perturbation.toward` as a state of the example: written as `p0` is (a unit vector on S1 and
/// S2, R row by row on SO(3), a position in the plane outside the obstacle's bounding ball for the
/// vehicles) and checked by the example's own builder as `p0` is, its state then taken as the
/// built example's initial state (for the nonholonomic vehicle with the initial heading).
pub fn toward(ck: &Checker, c: &ScenarioConfig, registration: &Registration) -> Result<Option<Vec<f64>>, InputError> {
    let Some(v) = &c.perturbation.toward else { return Ok(None) };
    let mut as_start = c.clone();
    as_start.set_system_vector("p0", v);
    let built = (registration.build)(&as_start, ck).map_err(|e| {
        let what = e.context.rsplit(": ").next().unwrap_or("system.p0").to_string();
        InputError::new(format!("{}: perturbation.toward", ck.origin), format!("{} (checked as {what} is)", e.message.replace("the start z(0)", "the point")))
    })?;
    Ok(Some(built.example.initial_state()))
}

/// The `[noise]` table: budgets >= 0 (finite), a hold that is a positive multiple of every solver
/// step the scenario's laws use (so that the held noise changes on step boundaries). A table whose
/// budgets are both 0 is no noise.
pub fn noise(ck: &Checker, c: &ScenarioConfig, steps: &[(&str, f64)]) -> Result<Option<NoiseSettings>, InputError> {
    let Some(n) = &c.noise else { return Ok(None) };
    let logic = ck.non_negative("noise.logic", n.logic)?;
    let measurement = ck.non_negative("noise.measurement", n.measurement)?;
    let hold = match n.hold {
        Some(h) => ck.positive("noise.hold", h)?,
        None => 1.0 / c.solver.samples_per_second,
    };
    for (what, step) in steps {
        let ratio = hold / step;
        if !(ratio.is_finite() && ratio >= 1.0 - 1e-9 && (ratio - ratio.round()).abs() <= 1e-6 * ratio.max(1.0)) {
            return refuse(
                ck.origin,
                "noise.hold",
                format!("must be a positive multiple of the solver step {} s ({what}), so that the noise changes on step boundaries; got {} s ({} steps)", num(*step), num(hold), num(ratio)),
            );
        }
    }
    if c.t_end / hold > crate::simulation::checks::MAX_SAMPLES {
        return refuse(ck.origin, "noise.hold", format!("t_end / hold = {} noise intervals; at most {:e} are allowed (a longer hold)", num(c.t_end / hold), crate::simulation::checks::MAX_SAMPLES));
    }
    if logic == 0.0 && measurement == 0.0 {
        return Ok(None);
    }
    Ok(Some(NoiseSettings { kind: n.kind, logic, measurement, hold, seed: c.seed }))
}

/// The critical point of V_q nearest `start` on the example's manifold (Newton's method on the
/// tangential gradient): how the escape scenarios' starts were found, and how their test checks
/// them. `None` if Newton does not converge to 1e-12.
pub fn critical_point<const N: usize, E: Example<N>>(e: &E, q: usize, start: &SVector<f64, N>, basis: &dyn Fn(&SVector<f64, N>) -> Vec<SVector<f64, N>>) -> Option<SVector<f64, N>> {
    let m = e.plant().manifold();
    let grad = |p: &SVector<f64, N>| {
        let g = m.project_tangent(p, &crate::math::synergy::grad_v_q(e.family(), p, q));
        nalgebra::DVector::from_iterator(basis(p).len(), basis(p).iter().map(|b| b.dot(&g)))
    };
    let mut p = m.retract(start);
    for _ in 0..100 {
        let g = grad(&p);
        if g.norm() < 1e-13 {
            return Some(p);
        }
        let e0 = basis(&p);
        let k = e0.len();
        let h = 1e-6;
        let mut jac = nalgebra::DMatrix::zeros(k, k);
        for j in 0..k {
            let plus = grad(&m.retract(&(p + e0[j] * h)));
            let minus = grad(&m.retract(&(p - e0[j] * h)));
            jac.set_column(j, &((plus - minus) / (2.0 * h)));
        }
        let step = jac.lu().solve(&(-g))?;
        p = m.retract(&(p + e0.iter().zip(step.iter()).fold(SVector::zeros(), |a, (b, s)| a + b * *s)));
    }
    (grad(&p).norm() < 1e-12).then_some(p)
}

#[cfg(test)]
mod tests {
    use nalgebra::{SVector, Vector3};

    use super::*;
    use crate::math::manifold::rotation::{hat, unvec};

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
        [Vector3::x(), Vector3::y(), Vector3::z()].iter().map(|e| crate::math::manifold::rotation::vec(&(r * hat(e))) / 2f64.sqrt()).collect()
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
    fn check<const N: usize, E: Example<N>>(name: &str, e: &E, p: &crate::simulation::scenario::Prepared, basis: &dyn Fn(&SVector<f64, N>) -> Vec<SVector<f64, N>>) {
        let q0 = p.settings.q0;
        let p0 = e.initial();
        let m = e.plant().manifold();
        let g = m.project_tangent(&p0, &crate::math::synergy::grad_v_q(e.family(), &p0, q0));
        assert!(g.norm() < 1e-9, "{name}: |grad V_{q0}| = {:e} at p0", g.norm());
        assert!(e.distance(&p0) > 0.5, "{name}: p0 is not the target");
        let mu = crate::math::synergy::mu(e.family(), &p0, q0);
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
            let p = crate::simulation::scenario::prepare(crate::simulation::scenario::load(Some(name), None, &[]).unwrap()).unwrap();
            use crate::example::{Circle, Holonomic, Nonholonomic, RigidBody, Sphere2};
            use crate::simulation::Typed;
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
            crate::simulation::scenario::prepare(crate::simulation::scenario::load(Some("circle"), None, &sets).unwrap()).unwrap_err()
        };
        assert!(bad(&["perturbation.toward=[0.5, 0.5]"]).context.ends_with("perturbation.toward"));
        assert!(bad(&["perturbation.toward=[0, 1, 0]"]).context.ends_with("perturbation.toward"));
        let e = bad(&["noise.logic=0.1", "noise.hold=0.0001"]);
        assert!(e.context.ends_with("noise.hold") && e.message.contains("multiple"), "{e}");
        assert!(bad(&["noise.logic=-0.1"]).context.ends_with("noise.logic"));
        let vehicle = crate::simulation::scenario::prepare(crate::simulation::scenario::load(Some("holonomic"), None, &["perturbation.toward=[0.2, 0.3]".into()]).unwrap()).unwrap_err();
        assert!(vehicle.context.ends_with("perturbation.toward") && vehicle.message.contains("outside"), "{vehicle}");
        // Accepted: the pull moves, and a [noise] table with the default hold (one sample period).
        let ok = crate::simulation::scenario::prepare(crate::simulation::scenario::load(Some("circle"), None, &["perturbation.toward=[1, 0]".into(), "noise.logic=0.05".into()]).unwrap()).unwrap();
        assert_eq!(ok.settings.toward, Some(vec![1.0, 0.0]));
        assert_eq!(ok.settings.noise.as_ref().map(|n| n.hold), Some(0.02));
    }
}
