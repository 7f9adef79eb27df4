//! From a parsed scenario to something that runs: the example-specific checks (initial state on
//! the manifold, target, family data) and the common ones, then the example and run settings.

use std::sync::Arc;

use nalgebra::Vector2;

use super::Built;
use super::validate::num;
use super::{Checker, Dimensions, ScenarioConfig, Source, validate_common};
use crate::error::{InputError, refuse};
use crate::example::scene::{PaperLayout, PaperView, Scene, square_window};
use crate::math::controller::{Law, MinimumSeeking, Oscillator};
use crate::math::hybrid::{Priority, SolverOptions};
use crate::simulation::checks::check_steps;
use crate::simulation::{RunOutput, RunSettings, Runnable};

/// The longest scenario name: its outputs' names must stay within the 255 bytes of a file name.
/// The longest, a Monte Carlo shard's temporary file
/// `.NAME.monte-carlo.shard-K-of-N.json.synseek-tmp.HOST-NS.PID.K`, adds at most 122: K and N
/// of at most 8 digits (a study has at most 10^7 runs), HOST at most
/// 24 characters, NS (a 32-bit inode) 10 digits, PID (Linux's `pid_max` is at most 2^22) 7, K a
/// `u64`'s 20.
pub const MAX_NAME: usize = 128;

/// A scenario ready to run.
#[derive(Debug, Clone)]
pub struct Prepared {
    /// The scenario as checked.
    pub config: ScenarioConfig,
    /// Where it came from, for messages ("built-in scenario circle" or the file's path).
    pub origin: String,
    /// The example it instantiates, of whatever dimension.
    pub example: Arc<dyn Runnable>,
    /// The validated run parameters.
    pub settings: RunSettings,
    /// The registry it was loaded from.
    pub registry: super::Registry,
    /// The example's numbers of directions, oscillators and modes, and the family's δ range.
    pub shape: Dimensions,
}

impl Prepared {
    /// The scenario's name (the outputs' file name).
    pub fn name(&self) -> &str {
        &self.config.name
    }

    /// Runs `law`.
    pub fn run(&self, law: Law) -> RunOutput {
        self.run_watched(law, None)
    }

    /// Runs `law`, showing the trace so far to `watch` as it grows (see `simulation::run_watched`).
    pub fn run_watched(&self, law: Law, watch: Option<&mut dyn FnMut(&crate::simulation::trace::Trace)>) -> RunOutput {
        self.example.run_watched(law, &self.settings, watch)
    }

    /// Whether this scenario's runs measure a clearance to an obstacle (the vehicles).
    pub fn has_obstacle(&self) -> bool {
        self.example.has_obstacle()
    }

    /// The static picture the runs are drawn on.
    pub fn scene(&self) -> Scene {
        self.example.scene()
    }

    /// How the paper lays this example out (see `StudyExample::paper_layout`).
    pub fn paper_layout(&self) -> PaperLayout {
        self.example.paper_layout()
    }

    /// What the recordings' "as in the paper" tab draws: its layout, and for the plane the level
    /// sets of V_{q(0)} from the example's own family over the scene's extent (none if the example
    /// has no planar states, see `Example::from_display`).
    pub fn paper_view(&self) -> PaperView {
        let layout = self.paper_layout();
        let target = self.example.target_state();
        let mut level_sets = Vec::new();
        if layout == PaperLayout::Plane {
            // Around the scene and the start, with room for paths that swing wider.
            let start = self.example.display(&self.example.initial_state());
            let (x0, x1, y0, y1) = square_window(self.scene().points().chain([start]), 1.6, 1.0);
            level_sets = self.level_sets((x0, x1), (y0, y1), 120).into_iter().map(|l| l.into_iter().map(|(x, y)| [x as f32, y as f32, 0.0]).collect()).collect();
        }
        PaperView { layout, level_sets, initial: self.example.initial_state(), target_shown: self.example.display(&target), target, space: self.shape.manifold.to_string() }
    }

    /// The level sets of V_{q(0)} over [x0, x1] × [y0, y1] in the plane, sampled `n` × `n`, as
    /// polylines: 12 levels up to the 60% quantile of V there (none if the example has no planar
    /// states, see `Example::from_display`).
    pub fn level_sets(&self, x: (f64, f64), y: (f64, f64), n: usize) -> Vec<Vec<(f64, f64)>> {
        let grid = crate::math::level_sets::Grid::sample(x, y, n, |xs, ys| self.example.potential_grid(self.config.q0, xs, ys).unwrap_or_else(|| vec![f64::NAN; xs.len() * ys.len()]));
        grid.levels(12, 0.6).into_iter().flat_map(|level| crate::math::level_sets::polylines(&grid.level_set(level))).collect()
    }

    /// 16 hexadecimal digits of a digest (FNV-1a, 64 bits) of the whole scenario as checked: the
    /// same for the same inputs, different where any value differs.
    pub fn fingerprint(&self) -> String {
        let text = serde_json::to_string(&self.config).expect("a scenario is plain data");
        let hash = text.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3));
        format!("{hash:016x}")
    }
}

/// Checks a parsed scenario and builds it: the example's own checks (its registered builder),
/// then the checks every example shares.
pub fn prepare(mut source: Source) -> Result<Prepared, InputError> {
    let c = &source.config;
    let ck = Checker { origin: &source.origin };
    if c.name.len() > MAX_NAME {
        return refuse(
            &source.origin,
            "name",
            format!(
                "has {} characters; at most {MAX_NAME} are allowed, because the outputs' file names add up to {} more (e.g. `.NAME.monte-carlo.shard-K-of-N.json.synseek-tmp.HOST-NS.PID.K`) and file systems allow 255",
                c.name.len(),
                255 - MAX_NAME
            ),
        );
    }
    if c.name.is_empty() || !c.name.chars().all(|ch| ch.is_ascii_alphanumeric() || ch == '-' || ch == '_') {
        return refuse(&source.origin, "name", format!("must be a non-empty file name of ASCII letters and digits, '-' and '_' (no accents, spaces or other characters), got {:?}", c.name));
    }
    let registration = source.registry.find(&c.example).map_err(|why| InputError::new(format!("{}: example", source.origin), why))?;
    let Built { example, shape } = (registration.build)(c, &ck).map_err(|e| {
        // `Built::new` knows the example, not the file.
        if e.context == "example" { InputError::new(format!("{}: example", source.origin), e.message) } else { e }
    })?;
    // Absent periods are the defaults' 1, 2, ..., one per oscillator: known only now, from the
    // example's inputs. (The checked scenario, and so its fingerprint, holds them.)
    if source.config.periods.is_empty() {
        source.config.periods = crate::simulation::defaults::periods(shape.oscillators);
    }
    let c = &source.config;
    let schedule = validate_common(c, &source.origin, &shape)?;
    let eta0 = c.eta0.clone().unwrap_or_else(|| vec![[1.0, 0.0]; c.periods.len()]);
    let oscillators: Vec<Oscillator> = c.periods.iter().zip(&eta0).map(|(t, e)| Oscillator::new(*t, c.epsilon, Vector2::new(e[0], e[1]).normalize())).collect();
    for (i, o) in oscillators.iter().enumerate() {
        let period = o.true_period();
        if !(period.is_finite() && period > 0.0) {
            return refuse(
                &source.origin,
                "epsilon",
                format!(
                    "the true period periods[{i}] × epsilon² = {} × {}² of oscillator {} is {}; it must be a finite number > 0 (epsilon is too small or too large)",
                    num(c.periods[i]),
                    num(c.epsilon),
                    i + 1,
                    num(period)
                ),
            );
        }
    }
    let inputs = example.es_inputs();
    let es = MinimumSeeking { gamma: c.gamma, kappa: c.kappa, epsilon: c.epsilon, oscillators, inputs };
    let s = &c.solver;
    let sample = 1.0 / s.samples_per_second;
    let solver = SolverOptions {
        step: crate::simulation::dividing(sample, es.fastest_period() / s.steps_per_period),
        t_end: c.t_end,
        j_max: s.j_max,
        priority: if s.priority == "flow" { Priority::Flow } else { Priority::Jump },
        zeno_jumps: s.zeno_jumps,
        zeno_window: s.zeno_window,
        ..SolverOptions::default()
    };
    let smooth_step = crate::simulation::dividing(sample, s.smooth_step);
    // The step is T_i ε² / steps_per_period: any of the three can make it too small.
    check_steps(&source.origin, "periods, epsilon and solver.steps_per_period", solver.step, c.t_end, "the dither's step (fastest period T_i epsilon² / steps_per_period)")?;
    if c.controllers.iter().any(|l| !l.is_oscillatory()) {
        check_steps(&source.origin, "solver.smooth_step", smooth_step, c.t_end, "smooth_step")?;
    }
    let perturbation = (c.perturbation.amplitude > 0.0).then_some((c.perturbation.amplitude, c.perturbation.radius));
    let toward = super::robustness::toward(&ck, c, registration)?;
    let mut steps = vec![("the dither's step", solver.step)];
    if c.controllers.iter().any(|l| !l.is_oscillatory()) {
        steps.push(("solver.smooth_step", smooth_step));
    }
    let noise = super::robustness::noise(&ck, c, &steps)?;
    let settings = RunSettings {
        es,
        delta: c.delta,
        schedule,
        perturbation,
        toward,
        noise,
        q0: c.q0,
        solver,
        smooth_step,
        samples_per_second: s.samples_per_second,
        // The scenario's stop: the process's interrupt flag, which only the binary's signal
        // handler sets (see `interrupt`), or a call's own.
        interrupt: source.stop.clone(),
    };
    Ok(Prepared { config: source.config.clone(), origin: source.origin.clone(), example, settings, registry: source.registry.clone(), shape })
}
