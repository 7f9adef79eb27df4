//! The checks a run's settings get when they are built in code rather than read from a scenario
//! file: the same limits and the same messages as `scenario::validate` (both use `checks`), with
//! the context "run settings" instead of a file's name. [`super::run`] applies them, so δ = 5 on
//! a family whose δ range is (0, 1) is refused there as it is in a file.
//!
//! Not checked here, because `RunSettings` does not carry them: the automaton's χ1, χ2 and T_0
//! of (15a)-(15b). A schedule built in code is checked for its form (times from 0, increasing,
//! entries in {-1, 0, 1}, one per direction); `uncertainty::check_bounds` checks the bounds.

use super::RunSettings;
use crate::error::{InputError, refuse};
use crate::example::Example;
use crate::math::controller::{EsInput, Law};
use crate::math::manifold::Manifold;
use crate::math::plant::Plant;
use crate::math::synergy::PotentialFamily;
use crate::simulation::checks::{self, Checker, check_steps, num};

/// The context every message names.
pub const ORIGIN: &str = "run settings";

/// Checks `settings` for running `law` on `example`; the first violation is the error.
pub fn validate<const N: usize, E: Example<N>>(example: &E, law: Law, settings: &RunSettings) -> Result<(), InputError> {
    let ck = Checker { origin: ORIGIN };
    let es = &settings.es;
    ck.positive("gamma", es.gamma)?;
    ck.positive("kappa", es.kappa)?;
    ck.positive("epsilon", es.epsilon)?;
    let family = example.family();
    let (lo, hi) = family.delta_range();
    ck.open("delta", settings.delta, lo, hi)?;
    if settings.q0 < 1 || settings.q0 > family.modes() {
        return refuse(ORIGIN, "q0", format!("must be a logic mode in 1..={}, got {}", family.modes(), settings.q0));
    }
    let plant = example.plant();
    if es.inputs.len() != plant.inputs() {
        return refuse(ORIGIN, "es.inputs", format!("the plant has {} input(s); got {} input rule(s)", plant.inputs(), es.inputs.len()));
    }
    for (i, input) in es.inputs.iter().enumerate() {
        if let EsInput::Dither { oscillator, .. } = input
            && *oscillator >= es.oscillators.len()
        {
            return refuse(ORIGIN, &format!("es.inputs[{i}]"), format!("drives input {} by oscillator {} of {}", i + 1, oscillator + 1, es.oscillators.len()));
        }
    }
    for (i, o) in es.oscillators.iter().enumerate() {
        ck.positive(&format!("periods[{i}]"), o.period)?;
        if es.oscillators[..i].iter().any(|p| p.period == o.period) {
            return refuse(ORIGIN, "periods", format!("the periods T_i must be distinct; {} appears twice", o.period));
        }
        let period = o.true_period();
        if !(period.is_finite() && period > 0.0) {
            return refuse(ORIGIN, "epsilon", format!("the true period T_{} epsilon² of oscillator {} is {}; it must be a finite number > 0", i + 1, i + 1, num(period)));
        }
    }
    let sch = &settings.schedule;
    let r = plant.directions();
    if sch.values.len() != sch.times.len() + 1 {
        return refuse(ORIGIN, "schedule", format!("has {} switch times and {} values; it needs one value more than times", sch.times.len(), sch.values.len()));
    }
    for (k, v) in sch.values.iter().enumerate() {
        if v.len() != r || v.iter().any(|x| !(-1..=1).contains(x)) {
            return refuse(ORIGIN, &format!("schedule.values[{k}]"), format!("must be {r} entries in {{-1, 0, 1}}, got {v:?}"));
        }
    }
    for (k, t) in sch.times.iter().enumerate() {
        let prev = if k == 0 { 0.0 } else { sch.times[k - 1] };
        if !(t.is_finite() && *t > prev) {
            return refuse(ORIGIN, &format!("schedule.times[{k}]"), format!("switch times must be finite and strictly increasing after 0; got {} after {}", num(*t), num(prev)));
        }
    }
    let s = &settings.solver;
    ck.positive("t_end", s.t_end)?;
    if law.is_oscillatory() {
        check_steps(ORIGIN, "solver.step", s.step, s.t_end, "the dither's step")?;
        let fastest = es.fastest_period();
        if s.step > fastest / 16.0 {
            return refuse(ORIGIN, "solver.step", format!("is {} s, more than 1/16 of the fastest true period {} s (RK4 needs 16 steps per period to resolve the dither)", num(s.step), num(fastest)));
        }
    } else {
        check_steps(ORIGIN, "smooth_step", settings.smooth_step, s.t_end, "smooth_step")?;
    }
    ck.positive("solver.zeno_window", s.zeno_window)?;
    checks::zeno_jumps(ORIGIN, "solver.zeno_jumps", s.zeno_jumps)?;
    ck.positive("samples_per_second", settings.samples_per_second)?;
    checks::samples(ORIGIN, "samples_per_second", s.t_end, settings.samples_per_second)?;
    if let Some((a, radius)) = settings.perturbation {
        ck.non_negative("perturbation.amplitude", a)?;
        ck.positive("perturbation.radius", radius)?;
    }
    if let Some(toward) = &settings.toward {
        ck.vector("toward", toward, N)?;
        let p = nalgebra::SVector::<f64, N>::from_column_slice(toward);
        ck.on_manifold("toward", plant.manifold().distance_to(&p), "the plant's manifold")?;
    }
    if let Some(n) = &settings.noise {
        ck.non_negative("noise.logic", n.logic)?;
        ck.non_negative("noise.measurement", n.measurement)?;
        ck.positive("noise.hold", n.hold)?;
        let step = if law.is_oscillatory() { s.step } else { settings.smooth_step };
        let ratio = n.hold / step;
        if !(ratio >= 1.0 - 1e-9 && (ratio - ratio.round()).abs() <= 1e-6 * ratio.max(1.0)) {
            return refuse(ORIGIN, "noise.hold", format!("must be a positive multiple of the solver step {} s, so that the noise changes on step boundaries; got {} s", num(step), num(n.hold)));
        }
        if example.displacement().is_none() {
            return refuse(ORIGIN, "noise", "this example gives no displacement for noise (Example::displacement)");
        }
    }
    let x0 = example.initial();
    ck.on_manifold("initial state", plant.manifold().distance_to(&x0), "the plant's manifold")?;
    Ok(())
}
