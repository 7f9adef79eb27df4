//! The bounds every solution of the automaton (14) satisfies, checked on a concrete schedule over
//! every window [t1, t2] ⊂ [0, t_end]:
//! (15a) N(t1, t2) <= χ1 (t2 - t1) + 1, N the number of switches in (t1, t2);
//! (15b) T(t1, t2) <= χ2 (t2 - t1) + T_0, T the time θ spends with a zero entry.

use super::Schedule;

/// Slack for rounding in the sums (seconds or counts).
pub const ROUNDING: f64 = 1e-9;

/// A window in which a schedule breaks (15a) or (15b).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BoundViolation {
    /// Too many switches in a window: (15a) fails.
    #[error(
        "the schedule breaks the dwell-time bound (15a) N(t1, t2) <= chi_1 (t2 - t1) + 1 on the window \
         [{t1}, {t2}]: {switches} switches, but chi_1 = {chi_1} allows at most {allowed:.3}"
    )]
    DwellTime {
        /// The window's start.
        t1: f64,
        /// The window's end.
        t2: f64,
        /// N(t1, t2), the switches in it.
        switches: usize,
        /// χ1.
        chi_1: f64,
        /// χ1 (t2 - t1) + 1.
        allowed: f64,
    },
    /// Too long with a zero entry in a window: (15b) fails.
    #[error(
        "the schedule breaks the activation-time bound (15b) T(t1, t2) <= chi_2 (t2 - t1) + t_0 on the \
         window [{t1}, {t2}]: theta has a zero entry for {zero_time:.4} s, but chi_2 = {chi_2}, t_0 = {t_0} \
         allow at most {allowed:.4} s"
    )]
    ActivationTime {
        /// The window's start.
        t1: f64,
        /// The window's end.
        t2: f64,
        /// T(t1, t2), the time θ has a zero entry in it.
        zero_time: f64,
        /// χ2.
        chi_2: f64,
        /// T_0.
        t_0: f64,
        /// χ2 (t2 - t1) + T_0.
        allowed: f64,
    },
}

/// Checks (15a) and (15b) on [0, t_end]; the worst window is named in the error.
pub fn check_bounds(s: &Schedule, chi_1: f64, chi_2: f64, t_0: f64, t_end: f64) -> Result<(), BoundViolation> {
    check_dwell(s, chi_1)?;
    check_activation(s, chi_2, t_0, t_end)
}

/// (15a): for switches a <= b, an open window just wider than [s_a, s_b] holds b - a + 1 of them,
/// so the bound over all windows is b - a <= χ1 (s_b - s_a). The worst pair is reported.
///
/// The excess is h(b) - h(a) with h(k) = k - χ1 s_k, so for each b the worst a is the argmin of h
/// before it: one pass, not a pass per pair (a long schedule has 10^5 switches or more). The excess
/// of the chosen pair is recomputed from differences, which do not lose digits to large k and s_k.
pub fn check_dwell(s: &Schedule, chi_1: f64) -> Result<(), BoundViolation> {
    let h = |k: usize| k as f64 - chi_1 * s.times[k];
    let mut worst: Option<(f64, usize, usize)> = None;
    let mut argmin = 0usize;
    for b in 1..s.times.len() {
        if h(b - 1) < h(argmin) {
            argmin = b - 1;
        }
        let a = argmin;
        let excess = (b - a) as f64 - chi_1 * (s.times[b] - s.times[a]);
        if excess > ROUNDING && worst.is_none_or(|w| excess > w.0) {
            worst = Some((excess, a, b));
        }
    }
    match worst {
        None => Ok(()),
        Some((_, a, b)) => Err(BoundViolation::DwellTime { t1: s.times[a], t2: s.times[b], switches: b - a + 1, chi_1, allowed: chi_1 * (s.times[b] - s.times[a]) + 1.0 }),
    }
}

/// (15b): with g(t) = T(0, t) - χ2 t, the bound is max_{t1 <= t2} g(t2) - g(t1) <= T_0; g is
/// piecewise linear, so the extremes are at switch times and the ends.
fn check_activation(s: &Schedule, chi_2: f64, t_0: f64, t_end: f64) -> Result<(), BoundViolation> {
    let mut breaks: Vec<f64> = vec![0.0];
    breaks.extend(s.times.iter().copied().filter(|&t| t < t_end));
    breaks.push(t_end);
    let mut zero = vec![0.0];
    for k in 1..breaks.len() {
        let dt = breaks[k] - breaks[k - 1];
        let degenerate = Schedule::is_degenerate(s.theta(k - 1));
        zero.push(zero[k - 1] + if degenerate { dt } else { 0.0 });
    }
    let g = |k: usize| zero[k] - chi_2 * breaks[k];
    let (mut min_k, mut worst) = (0usize, (f64::NEG_INFINITY, 0usize, 0usize));
    for k in 1..breaks.len() {
        if g(k - 1) < g(min_k) {
            min_k = k - 1;
        }
        let rise = g(k) - g(min_k);
        if rise > worst.0 {
            worst = (rise, min_k, k);
        }
    }
    let (rise, a, b) = worst;
    if rise <= t_0 + ROUNDING {
        return Ok(());
    }
    let span = breaks[b] - breaks[a];
    Err(BoundViolation::ActivationTime { t1: breaks[a], t2: breaks[b], zero_time: zero[b] - zero[a], chi_2, t_0, allowed: chi_2 * span + t_0 })
}
