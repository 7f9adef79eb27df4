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
