//! [`RunSettings`] built in code, with the defaults the scenario files use, so that a system of
//! one's own runs without writing out the law's oscillators, the solver's step or the θ schedule.
//! What it builds is checked by [`super::run`] as a scenario file's values are.

use nalgebra::Vector2;

use super::{RunSettings, defaults};
use crate::error::InputError;
use crate::example::Example;
use crate::math::controller::{MinimumSeeking, Oscillator, oscillators_used};
use crate::math::hybrid::SolverOptions;
use crate::math::plant::Plant;
use crate::math::uncertainty::{AutomatonParams, check_bounds, generate};
use crate::simulation::checks::Checker;

/// The parameters of a run, with the defaults of [`super::defaults`] (a scenario file's): the law (11) with γ = 1, κ = 4, ε = 1/sqrt(4π) (the
/// circle's), periods T_i = 1, 2, ... (one per oscillator the example's inputs use), δ = 1/4;
/// θ from the automaton (14) with χ1 = 1, χ2 = 1/2, T_0 = 1, seed 1, every direction switching;
/// q(0) = 1, no pull, and the solver's defaults (64 steps per shortest period, 50 samples per
/// second, 1e-3 s for the smooth laws). `t_end` is the only value without a default.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSettingsBuilder {
    gamma: f64,
    kappa: f64,
    epsilon: f64,
    delta: f64,
    periods: Option<Vec<f64>>,
    chi: (f64, f64, f64),
    theta0: Option<Vec<i8>>,
    seed: u64,
    t_end: f64,
    q0: usize,
    pull: Option<(f64, f64)>,
    steps_per_period: f64,
    samples_per_second: f64,
    smooth_step: f64,
}

impl RunSettings {
    /// A run of `t_end` seconds with the defaults of [`RunSettingsBuilder`].
    pub fn builder(t_end: f64) -> RunSettingsBuilder {
        RunSettingsBuilder {
            gamma: defaults::GAMMA,
            kappa: defaults::KAPPA,
            epsilon: defaults::EPSILON,
            delta: defaults::DELTA,
            periods: None,
            chi: (defaults::CHI_1, defaults::CHI_2, defaults::T_0),
            theta0: None,
            seed: defaults::SEED,
            t_end,
            q0: defaults::Q0,
            pull: None,
            steps_per_period: defaults::STEPS_PER_PERIOD,
            samples_per_second: defaults::SAMPLES_PER_SECOND,
            smooth_step: defaults::SMOOTH_STEP,
        }
    }
}

impl RunSettingsBuilder {
    /// γ of (11).
    pub fn gamma(mut self, v: f64) -> Self {
        self.gamma = v;
        self
    }
    /// κ of (11).
    pub fn kappa(mut self, v: f64) -> Self {
        self.kappa = v;
        self
    }
    /// ε of (11): the oscillators' true periods are T_i ε².
    pub fn epsilon(mut self, v: f64) -> Self {
        self.epsilon = v;
        self
    }
    /// δ of the q-logic (19).
    pub fn delta(mut self, v: f64) -> Self {
        self.delta = v;
        self
    }
    /// The oscillator periods T_i, one per oscillator.
    pub fn periods(mut self, v: &[f64]) -> Self {
        self.periods = Some(v.to_vec());
        self
    }
    /// χ1, χ2 and T_0 of the automaton (14).
    pub fn automaton(mut self, chi_1: f64, chi_2: f64, t_0: f64) -> Self {
        self.chi = (chi_1, chi_2, t_0);
        self
    }
    /// θ(0) (default all ones).
    pub fn theta0(mut self, v: &[i8]) -> Self {
        self.theta0 = Some(v.to_vec());
        self
    }
    /// The seed of the θ schedule.
    pub fn seed(mut self, v: u64) -> Self {
        self.seed = v;
        self
    }
    /// q(0).
    pub fn q0(mut self, v: usize) -> Self {
        self.q0 = v;
        self
    }
    /// The adversarial pull towards the example's p#: amplitude a and radius r (NOTES).
    pub fn perturbation(mut self, amplitude: f64, radius: f64) -> Self {
        self.pull = Some((amplitude, radius));
        self
    }
    /// RK4 steps per shortest true oscillator period.
    pub fn steps_per_period(mut self, v: f64) -> Self {
        self.steps_per_period = v;
        self
    }
    /// Samples per second of simulated time in the trace.
    pub fn samples_per_second(mut self, v: f64) -> Self {
        self.samples_per_second = v;
        self
    }

    /// The settings for `example`: its oscillators (as many as its inputs use), the solver's step
    /// (the largest that resolves the dither and divides the sample period, as scenario files get
    /// it), and the θ schedule of the seed, checked against (15a)-(15b). Values out of range are
    /// refused by [`super::run`], naming the field, as a scenario file's are.
    pub fn build<const N: usize, E: Example<N>>(self, example: &E) -> Result<RunSettings, InputError> {
        let ck = Checker { origin: super::validate::ORIGIN };
        let inputs = example.es_inputs();
        let count = oscillators_used(&inputs);
        let periods = self.periods.unwrap_or_else(|| super::defaults::periods(count));
        let oscillators = periods.iter().map(|&t| Oscillator::new(t, self.epsilon, Vector2::new(1.0, 0.0))).collect();
        let es = MinimumSeeking { gamma: self.gamma, kappa: self.kappa, epsilon: self.epsilon, oscillators, inputs };
        let sample = 1.0 / ck.positive("samples_per_second", self.samples_per_second)?;
        let t_end = ck.positive("t_end", self.t_end)?;
        let (chi_1, chi_2, t_0) = self.chi;
        ck.positive("chi_1", chi_1)?;
        ck.open("chi_2", chi_2, 0.0, 1.0)?;
        ck.positive("t_0", t_0)?;
        ck.switches(chi_1, t_end)?;
        let r = example.plant().directions();
        let theta0 = ck.theta0(self.theta0.as_deref(), r)?;
        let params = AutomatonParams { chi_1, chi_2, t_0, theta0, switching: vec![true; r] };
        let schedule = generate(&params, t_end, self.seed);
        check_bounds(&schedule, chi_1, chi_2, t_0, t_end).map_err(|e| InputError::new(format!("{}: schedule", ck.origin), e.to_string()))?;
        let step = super::dividing(sample, es.fastest_period() / self.steps_per_period);
        let settings = RunSettings {
            es,
            delta: self.delta,
            schedule,
            perturbation: self.pull,
            toward: None,
            noise: None,
            q0: self.q0,
            solver: SolverOptions { step, t_end, ..SolverOptions::default() },
            smooth_step: super::dividing(sample, self.smooth_step),
            samples_per_second: self.samples_per_second,
            interrupt: crate::simulation::interrupt::Stop::default(),
        };
        // The settings of every law, checked as `simulation::run` checks them: what is built is
        // what runs (a plant with more inputs than the law drives is refused here, not in a run).
        for law in [crate::math::controller::Law::Hybrid, crate::math::controller::Law::Averaged] {
            super::validate::validate(example, law, &settings)?;
        }
        Ok(settings)
    }
}
