//! Checks of single values, with messages that name the field, the allowed range and the value
//! given: shared by scenario files (`scenario::validate`) and by settings built in code
//! (`simulation::validate`), so that both refuse the same value with the same words.

use crate::error::{InputError, refuse};

/// Most samples one run may record (t_end × samples_per_second): each sample holds the state and
/// every signal, so 10^7 of them already take gigabytes per run.
pub const MAX_SAMPLES: f64 = 1e7;
/// Most switches a generated θ schedule may have (about χ1 t_end): the schedule is drawn and
/// checked before the runs start.
pub const MAX_SWITCHES: f64 = 1e6;
/// Most solver steps one run may take (t_end / step): beyond this a run takes days, and its step
/// is so small next to t that time would stop advancing in floating point.
pub const MAX_STEPS: f64 = 1e9;
/// Largest Zeno guard: the solver keeps this many recent jump times.
pub const MAX_ZENO_JUMPS: usize = 1_000_000;

/// A number as a message shows it: plain when of moderate size, in exponent form otherwise (Rust's
/// `{}` writes 1e-200 with two hundred zeros).
pub fn num(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-4..1e7).contains(&v.abs()) { format!("{v}") } else { format!("{v:e}") }
}

/// Checks fields of one scenario, naming `origin` in every message.
pub struct Checker<'a> {
    /// The file or built-in scenario named in every message.
    pub origin: &'a str,
}

impl Checker<'_> {
    /// v finite.
    pub fn finite(&self, field: &str, v: f64) -> Result<f64, InputError> {
        if v.is_finite() { Ok(v) } else { refuse(self.origin, field, format!("must be a finite number, got {}", num(v))) }
    }

    /// v in (0, ∞).
    pub fn positive(&self, field: &str, v: f64) -> Result<f64, InputError> {
        self.finite(field, v)?;
        if v > 0.0 { Ok(v) } else { refuse(self.origin, field, format!("must be > 0, got {}", num(v))) }
    }

    /// v in [0, ∞).
    pub fn non_negative(&self, field: &str, v: f64) -> Result<f64, InputError> {
        self.finite(field, v)?;
        if v >= 0.0 { Ok(v) } else { refuse(self.origin, field, format!("must be >= 0, got {}", num(v))) }
    }

    /// v in the open interval (lo, hi).
    pub fn open(&self, field: &str, v: f64, lo: f64, hi: f64) -> Result<f64, InputError> {
        self.finite(field, v)?;
        if v > lo && v < hi { Ok(v) } else { refuse(self.origin, field, format!("must be in the open interval ({lo}, {hi}), got {}", num(v))) }
    }

    /// A vector of exactly `n` finite entries.
    pub fn vector(&self, field: &str, v: &[f64], n: usize) -> Result<Vec<f64>, InputError> {
        if v.len() != n {
            return refuse(self.origin, field, format!("must have {n} entries, got {}", v.len()));
        }
        for (i, x) in v.iter().enumerate() {
            self.finite(&format!("{field}[{i}]"), *x)?;
        }
        Ok(v.to_vec())
    }

    /// θ(0): `given` (r entries in {-1, 0, 1}) or all ones.
    pub fn theta0(&self, given: Option<&[i8]>, r: usize) -> Result<Vec<i8>, InputError> {
        match given {
            Some(t) if t.len() != r || t.iter().any(|x| !(-1..=1).contains(x)) => refuse(self.origin, "theta0", format!("must be {r} entries in {{-1, 0, 1}}, got {t:?}")),
            Some(t) => Ok(t.to_vec()),
            None => Ok(vec![1; r]),
        }
    }

    /// At most [`MAX_SWITCHES`] switches of a generated schedule, about χ1 t_end.
    pub fn switches(&self, chi_1: f64, t_end: f64) -> Result<(), InputError> {
        let switches = chi_1 * t_end;
        if switches > MAX_SWITCHES {
            return refuse(
                self.origin,
                "chi_1",
                format!(
                    "chi_1 × t_end = {} × {} = {}: the generated schedule would switch up to that many times; at most {MAX_SWITCHES:e} are allowed (lower chi_1 or t_end)",
                    num(chi_1),
                    num(t_end),
                    num(switches)
                ),
            );
        }
        Ok(())
    }

    /// A distance from the manifold at most 1e-6.
    pub fn on_manifold(&self, field: &str, off: f64, manifold: &str) -> Result<(), InputError> {
        if off <= 1e-6 { Ok(()) } else { refuse(self.origin, field, format!("must lie on {manifold} (within 1e-6); it is {off:.3e} away")) }
    }
}

/// Refuses a solver step that is not a finite positive number or that would take more than
/// [`MAX_STEPS`] steps to reach t_end.
pub fn check_steps(origin: &str, field: &str, step: f64, t_end: f64, what: &str) -> Result<(), InputError> {
    let steps = t_end / step;
    if !(step.is_finite() && step > 0.0) {
        return refuse(origin, field, format!("gives a solver step of {} s for {what}; it must be a finite number > 0", num(step)));
    }
    if steps > MAX_STEPS {
        return refuse(
            origin,
            field,
            format!("gives a solver step of {} s for {what}, so t_end = {} s takes {} steps; at most {MAX_STEPS:e} are allowed (a larger step or a shorter t_end)", num(step), num(t_end), num(steps)),
        );
    }
    Ok(())
}

/// The Zeno guard's jump count: in 2..=[`MAX_ZENO_JUMPS`] (the solver keeps that many jump times).
pub fn zeno_jumps(origin: &str, field: &str, jumps: usize) -> Result<(), InputError> {
    if (2..=MAX_ZENO_JUMPS).contains(&jumps) { Ok(()) } else { refuse(origin, field, format!("must be in 2..={MAX_ZENO_JUMPS}, got {jumps}")) }
}

/// At most [`MAX_SAMPLES`] samples per run at `rate` samples per second up to `t_end`.
pub fn samples(origin: &str, field: &str, t_end: f64, rate: f64) -> Result<(), InputError> {
    let samples = t_end * rate;
    if samples > MAX_SAMPLES {
        return refuse(
            origin,
            field,
            format!("t_end × samples_per_second = {} × {} = {} samples per run; at most {MAX_SAMPLES:e} are allowed (lower one of them)", num(t_end), num(rate), num(samples)),
        );
    }
    Ok(())
}
