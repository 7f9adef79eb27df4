//! The scenario file: one TOML document per scenario with the paper's names spelled out. The
//! defaults of the built-in scenarios live in `assets/scenarios/*.toml` and are embedded in the
//! binary; `--config FILE` replaces them and `--set key=value` overrides single values.

use serde::{Deserialize, Serialize};

use crate::math::controller::Law;

/// Everything a scenario file may say. Unknown keys are refused.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioConfig {
    /// Short name, also the recording's file name.
    pub name: String,
    /// One line shown by `synseek list`.
    pub description: String,
    /// The example it instantiates: a registered name (`circle`, `sphere`, `so3`, `holonomic`,
    /// `nonholonomic`; see `scenario::registry`).
    pub example: String,
    /// Controllers run side by side, in this order.
    pub controllers: Vec<Law>,
    /// γ of (11), the gain of the averaged flow.
    pub gamma: f64,
    /// κ of (11), the dither phase gain.
    pub kappa: f64,
    /// ε of (11): the oscillators' periods are T_i ε².
    pub epsilon: f64,
    /// δ of (19): jump when μ >= δ.
    pub delta: f64,
    /// The oscillator periods T_i (distinct, positive).
    pub periods: Vec<f64>,
    /// η_i(0) on S1, one per oscillator (default (1, 0)).
    #[serde(default)]
    pub eta0: Option<Vec<[f64; 2]>>,
    /// χ1 of (14)-(15a): at most χ1 switches per second (plus one).
    pub chi_1: f64,
    /// χ2 of (14)-(15b): the long-run fraction of time θ may have a zero entry.
    pub chi_2: f64,
    /// T_0 of (14)-(15b): the time budget with a zero entry.
    pub t_0: f64,
    /// θ(0) (default all ones).
    #[serde(default)]
    pub theta0: Option<Vec<i8>>,
    /// A user schedule of rows [t, θ_1, ..., θ_r] (first row at t = 0); replaces the generator.
    #[serde(default)]
    pub schedule: Option<Vec<Vec<f64>>>,
    /// Horizon (seconds).
    pub t_end: f64,
    /// Seed of the θ generator.
    pub seed: u64,
    /// A run succeeds if its mean distance to the target over the last 10% of the horizon is at
    /// most this.
    pub tolerance: f64,
    /// Initial logic mode q(0).
    pub q0: usize,
    /// The example's own parameters (its initial state, target, family data, obstacle...), parsed
    /// by the example's builder into its own type (see `scenario::system_params`).
    #[serde(default)]
    pub system: toml::Table,
    /// The adversarial pull towards p#.
    pub perturbation: PerturbationConfig,
    /// Measurement noise (`uncertainty::noise`); absent: none.
    #[serde(default)]
    pub noise: Option<crate::math::uncertainty::noise::NoiseConfig>,
    #[serde(default)]
    /// Numerical settings (defaults if absent).
    pub solver: SolverConfig,
}

/// The adversarial pull towards p# (NOTES).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PerturbationConfig {
    /// a: the pull's largest gain (0 turns it off).
    pub amplitude: f64,
    /// r: the ambient distance to p# beyond which it vanishes (for the vehicles, the distance in
    /// the plane to z# = φ^-1(ρ*, -ϑ*)).
    pub radius: f64,
    /// p#, the point it pulls towards (default: the example's bad critical point).
    #[serde(default)]
    pub toward: Option<Vec<f64>>,
}

/// Numerical settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SolverConfig {
    /// Integrator steps per shortest oscillator period T_i ε² (at least 16).
    pub steps_per_period: f64,
    /// Step of the non-oscillatory laws (averaged, synergistic), seconds.
    pub smooth_step: f64,
    /// Samples per second of simulated time in the recording and the summary.
    pub samples_per_second: f64,
    /// Stop after this many jumps.
    pub j_max: u64,
    /// Zeno guard: stop after more than `zeno_jumps` jumps within `zeno_window` seconds.
    pub zeno_jumps: usize,
    /// The window (seconds) of the Zeno guard.
    pub zeno_window: f64,
    /// "jump" (default) or "flow": what happens on C ∩ D.
    pub priority: String,
}

impl Default for SolverConfig {
    fn default() -> Self {
        SolverConfig {
            steps_per_period: 64.0,
            smooth_step: 1e-3,
            samples_per_second: 50.0,
            j_max: 100_000,
            zeno_jumps: 100,
            zeno_window: 1e-6,
            priority: "jump".into(),
        }
    }
}

impl ScenarioConfig {
    /// Sets key `key` of the example's own table `[system]` to the vector `v` (a Monte Carlo
    /// study's drawn start, `p0` and `psi0`).
    pub fn set_system_vector(&mut self, key: &str, v: &[f64]) {
        self.system.insert(key.to_string(), toml::Value::Array(v.iter().map(|x| toml::Value::Float(*x)).collect()));
    }
}
