//! The scenario file: one TOML document per scenario with the paper's names spelled out. A file
//! states only what differs from [`crate::simulation::defaults`]; the built-in scenarios live in
//! `assets/scenarios/*.toml` and are embedded in the binary; `--config FILE` replaces them and
//! `--set key=value` overrides single values.

use serde::{Deserialize, Serialize};

use crate::math::controller::Law;
use crate::simulation::defaults;

/// Everything a scenario file may say. Unknown keys are refused; only `name` and `example` are
/// required, every other key has the default of [`crate::simulation::defaults`] (the builder's).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioConfig {
    /// Short name, also the recording's file name.
    pub name: String,
    /// One line shown by `synseek list`.
    #[serde(default)]
    pub description: String,
    /// The example it instantiates: a registered name (`circle`, `sphere`, `so3`, `holonomic`,
    /// `nonholonomic`; see `scenario::registry`).
    pub example: String,
    /// Controllers run side by side, in this order (default: hybrid and nonhybrid).
    #[serde(default = "default_controllers")]
    pub controllers: Vec<Law>,
    /// γ of (11), the gain of the averaged flow.
    #[serde(default = "default_gamma")]
    pub gamma: f64,
    /// κ of (11), the dither phase gain.
    #[serde(default = "default_kappa")]
    pub kappa: f64,
    /// ε of (11): the oscillators' periods are T_i ε².
    #[serde(default = "default_epsilon")]
    pub epsilon: f64,
    /// δ of (19): jump when μ >= δ.
    #[serde(default = "default_delta")]
    pub delta: f64,
    /// The oscillator periods T_i (distinct, positive); empty or absent: 1, 2, ..., one per
    /// oscillator the example's inputs use.
    #[serde(default)]
    pub periods: Vec<f64>,
    /// η_i(0) on S1, one per oscillator (default (1, 0)).
    #[serde(default)]
    pub eta0: Option<Vec<[f64; 2]>>,
    /// χ1 of (14)-(15a): at most χ1 switches per second (plus one).
    #[serde(default = "default_chi_1")]
    pub chi_1: f64,
    /// χ2 of (14)-(15b): the long-run fraction of time θ may have a zero entry.
    #[serde(default = "default_chi_2")]
    pub chi_2: f64,
    /// T_0 of (14)-(15b): the time budget with a zero entry.
    #[serde(default = "default_t_0")]
    pub t_0: f64,
    /// θ(0) (default all ones).
    #[serde(default)]
    pub theta0: Option<Vec<i8>>,
    /// A user schedule of rows [t, θ_1, ..., θ_r] (first row at t = 0); replaces the generator.
    #[serde(default)]
    pub schedule: Option<Vec<Vec<f64>>>,
    /// Horizon (seconds).
    #[serde(default = "default_t_end")]
    pub t_end: f64,
    /// Seed of the θ generator.
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// A run succeeds if its mean distance to the target over the last 10% of the horizon is at
    /// most this.
    #[serde(default = "default_tolerance")]
    pub tolerance: f64,
    /// Initial logic mode q(0).
    #[serde(default = "default_q0")]
    pub q0: usize,
    /// The example's own parameters (its initial state, target, family data, obstacle...), parsed
    /// by the example's builder into its own type (see `scenario::system_params`).
    #[serde(default)]
    pub system: toml::Table,
    /// The adversarial pull towards p# (default: none).
    #[serde(default)]
    pub perturbation: PerturbationConfig,
    /// Measurement noise (`uncertainty::noise`); absent: none.
    #[serde(default)]
    pub noise: Option<crate::math::uncertainty::noise::NoiseConfig>,
    /// Where a study (`sweep monte-carlo`, `sweep grid --runs`) draws its initial states; absent:
    /// uniformly on the manifold. A single run starts at `p0` whatever this says.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start: Option<StartConfig>,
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

/// The distribution of a study's initial states (`[start]`, or `--start`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum StartConfig {
    /// Uniform on the manifold (the Haar measure; the example's own sampler), q(0) uniform.
    Uniform,
    /// Uniform in the ball of `radius` around `center`, q(0) uniform: the example's uniform
    /// starts within that ambient distance of the centre (the distance the pull's radius uses:
    /// the chord on spheres, Frobenius on SO(3), the plane for the vehicles).
    Ball {
        /// `"target"` (p*), `"bad"` (p#, the bad critical point), or a point as `p0` is written.
        center: StartCenter,
        /// The ball's radius, > 0.
        radius: f64,
    },
    /// The starts of a CSV or Parquet file, one per row, in order: columns `p0` (the numbers
    /// separated by spaces, or a list in Parquet) or `p0_1`, `p0_2`, ...; optional `q0` and `psi0`
    /// (as `p0`). A Monte Carlo's CSV (or its table in Python, saved as Parquet) is such a file.
    File {
        /// The file, relative to the current directory.
        path: String,
    },
}

/// The centre of a [`StartConfig::Ball`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum StartCenter {
    /// `"target"` or `"bad"`.
    Named(String),
    /// A point as `p0` is written.
    Point(Vec<f64>),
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
            steps_per_period: defaults::STEPS_PER_PERIOD,
            smooth_step: defaults::SMOOTH_STEP,
            samples_per_second: defaults::SAMPLES_PER_SECOND,
            j_max: 100_000,
            zeno_jumps: 100,
            zeno_window: 1e-6,
            priority: "jump".into(),
        }
    }
}

impl Default for PerturbationConfig {
    fn default() -> Self {
        PerturbationConfig { amplitude: 0.0, radius: defaults::PULL_RADIUS, toward: None }
    }
}

/// A scenario of every default: a name and an example are all it still needs.
impl Default for ScenarioConfig {
    fn default() -> Self {
        ScenarioConfig {
            name: String::new(),
            description: String::new(),
            example: String::new(),
            controllers: default_controllers(),
            gamma: defaults::GAMMA,
            kappa: defaults::KAPPA,
            epsilon: defaults::EPSILON,
            delta: defaults::DELTA,
            periods: Vec::new(),
            eta0: None,
            chi_1: defaults::CHI_1,
            chi_2: defaults::CHI_2,
            t_0: defaults::T_0,
            theta0: None,
            schedule: None,
            t_end: defaults::T_END,
            seed: defaults::SEED,
            tolerance: defaults::TOLERANCE,
            q0: defaults::Q0,
            system: toml::Table::new(),
            perturbation: PerturbationConfig::default(),
            noise: None,
            start: None,
            solver: SolverConfig::default(),
        }
    }
}

// serde's defaults are functions; each is the constant of `defaults`.
fn default_controllers() -> Vec<Law> {
    vec![Law::Hybrid, Law::Nonhybrid]
}
fn default_gamma() -> f64 {
    defaults::GAMMA
}
fn default_kappa() -> f64 {
    defaults::KAPPA
}
fn default_epsilon() -> f64 {
    defaults::EPSILON
}
fn default_delta() -> f64 {
    defaults::DELTA
}
fn default_chi_1() -> f64 {
    defaults::CHI_1
}
fn default_chi_2() -> f64 {
    defaults::CHI_2
}
fn default_t_0() -> f64 {
    defaults::T_0
}
fn default_t_end() -> f64 {
    defaults::T_END
}
fn default_seed() -> u64 {
    defaults::SEED
}
fn default_tolerance() -> f64 {
    defaults::TOLERANCE
}
fn default_q0() -> usize {
    defaults::Q0
}

impl ScenarioConfig {
    /// Sets key `key` of the example's own table `[system]` to the vector `v` (a Monte Carlo
    /// study's drawn start, `p0` and `psi0`).
    pub fn set_system_vector(&mut self, key: &str, v: &[f64]) {
        self.system.insert(key.to_string(), toml::Value::Array(v.iter().map(|x| toml::Value::Float(*x)).collect()));
    }
}
