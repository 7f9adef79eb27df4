//! The one set of defaults of a run, shared by [`RunSettings::builder`](super::RunSettings::builder)
//! and the scenario files (a file states only what differs from them). The values are the
//! circle's of the paper's Sec. 4.1 (NOTES, table "The five examples"), a working start for a
//! system of one's own.

/// γ of (11), the gain of the averaged flow.
pub const GAMMA: f64 = 1.0;
/// κ of (11), the dither phase gain.
pub const KAPPA: f64 = 4.0;
/// ε of (11), 1/sqrt(4π): the oscillators' true periods are T_i ε².
pub const EPSILON: f64 = 0.282_094_791_773_878_14;
/// δ of (19): the hybrid law jumps when μ >= δ (the circle's family is δ-gap synergistic for
/// δ in (0, 1)).
pub const DELTA: f64 = 0.25;
/// χ1 of (14)-(15a): at most χ1 switches of θ per second (plus one).
pub const CHI_1: f64 = 1.0;
/// χ2 of (14)-(15b): the long-run fraction of time θ may have a zero entry.
pub const CHI_2: f64 = 0.5;
/// T_0 of (14)-(15b): the time budget with a zero entry.
pub const T_0: f64 = 1.0;
/// Seed of the θ generator.
pub const SEED: u64 = 1;
/// q(0), the initial logic mode.
pub const Q0: usize = 1;
/// The horizon, seconds (the circle's).
pub const T_END: f64 = 25.0;
/// The success tolerance: the mean distance to the target over the last 10% of the horizon (the
/// circle's; its dither alone keeps the runs about 0.1 away).
pub const TOLERANCE: f64 = 0.15;
/// The pull's radius r (its amplitude is 0 by default: no pull).
pub const PULL_RADIUS: f64 = 0.3;
/// RK4 steps per shortest true oscillator period T_i ε².
pub const STEPS_PER_PERIOD: f64 = 64.0;
/// Step of the non-oscillatory laws (averaged, synergistic), seconds.
pub const SMOOTH_STEP: f64 = 1e-3;
/// Samples per second of simulated time in the recording and the summary.
pub const SAMPLES_PER_SECOND: f64 = 50.0;

/// The oscillator periods T_i = 1, 2, ..., one per oscillator the example's inputs use.
pub fn periods(oscillators: usize) -> Vec<f64> {
    (1..=oscillators).map(|k| k as f64).collect()
}
