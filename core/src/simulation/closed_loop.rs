//! The closed loop of a plant, a controller, the q-logic and the θ schedule, as a hybrid system
//! (C, F, D, G) for the solver: eq. (12) for the oscillatory laws, eq. (8) for the averaged one.
//!
//! State: the continuous part is p ∈ M ⊂ R^N (the oscillators η_i are exact functions of t); the
//! discrete part is the logic mode q and the index k of the current θ interval. Jumps are the
//! q-logic's (μ >= δ, located by root finding) and θ's switches (at scheduled times, hit exactly).
//!
//! With `[noise]` (`uncertainty::noise`, the Corollary "Robustness"), the q-logic sees the logic
//! point p̃_L (μ in C and D, argmin in G) and the law measures at p̃_M, each held per interval.

use std::cell::{Cell, RefCell};

use nalgebra::{SVector, Vector2};

use crate::example::Example;
use crate::math::controller::{Drives, Law, MinimumSeeking, StageEtas, StepRotations, averaged_inputs, synergistic_inputs};
use crate::math::hybrid::{HybridSystem, State};
use crate::math::lanes::Real;
use crate::math::manifold::Manifold;
use crate::math::plant::{PerInput, Plant, drive, with_buffer};
use crate::math::synergy::{PotentialFamily, best_mode, grad_v_q, mu};
use crate::math::uncertainty::Schedule;
use crate::math::uncertainty::noise::HeldNoise;

/// The discrete state: logic mode q ∈ {1, ..., |Q|} and θ interval index k.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Mode {
    /// The logic mode q (1-based).
    pub q: usize,
    /// The index k of the current θ interval of the schedule.
    pub k: usize,
}

/// The closed loop H_cl (or H_V for the averaged law).
pub struct ClosedLoop<'a, const N: usize, E: Example<N>> {
    /// The example closed by the controller.
    pub example: &'a E,
    /// Its plant (manifold and b_i).
    pub plant: &'a E::Plant,
    /// Its synergistic family {V_q} and W.
    pub family: &'a E::Family,
    /// The controller.
    pub law: Law,
    /// The parameters of the law (11): γ, κ, ε, the oscillators and how they drive the inputs.
    pub es: &'a MinimumSeeking,
    /// δ of the q-logic (19).
    pub delta: f64,
    /// The θ schedule (the switching signal of eq. (14)).
    pub schedule: &'a Schedule,
    /// Amplitude a and radius r of the adversarial pull (the example says towards where and how).
    pub perturbation: Option<(f64, f64)>,
    /// Where the pull points instead of the example's p# (`perturbation.toward`).
    pub toward: Option<SVector<f64, N>>,
    /// Measurement noise, if any.
    pub noise: Option<HeldNoise>,
    /// The law's gains, worked out once.
    drives: Drives,
    /// η_k at the current step's stage times, by rotation (`StageEtas`): no sine or cosine per
    /// stage.
    etas: RefCell<StageEtas>,
    /// V(p, q) at the last (p, q) measured: the guards at a step's end and the next step's first
    /// stage measure the same state.
    v_memo: Cell<Option<(SVector<f64, N>, usize, f64)>>,
}

/// What the closed loop shows at a state, for recording and summaries.
#[derive(Debug, Clone)]
pub struct Measurement {
    /// The value the controller measures: V_q(p) with q-logic, W(p) without.
    pub v: f64,
    /// μ(p, q) of eq. (19).
    pub mu: f64,
    /// The inputs u_i, one per input of the plant (inline for the paper's examples: every sample
    /// measures).
    pub u: PerInput<f64>,
    /// |d(p)|, the size of the adversarial pull at the state.
    pub perturbation: f64,
}

impl<'a, const N: usize, E: Example<N>> ClosedLoop<'a, N, E> {
    /// The closed loop of `example` under `law`; refused (not a panic) where the law cannot drive
    /// the plant: not one input rule per input.
    /// (`simulation::run` checks the whole of the settings first, see `simulation::validate`.)
    pub fn new(example: &'a E, law: Law, es: &'a MinimumSeeking, delta: f64, schedule: &'a Schedule, perturbation: Option<(f64, f64)>) -> Result<Self, crate::error::InputError> {
        let inputs = example.plant().inputs();
        if es.inputs.len() != inputs {
            return Err(crate::error::InputError::new(
                "example",
                format!("the plant has {inputs} input(s) and the law {} input rule(s); the law (11) drives every input of the plant", es.inputs.len()),
            ));
        }
        Ok(ClosedLoop {
            example,
            plant: example.plant(),
            family: example.family(),
            law,
            es,
            delta,
            schedule,
            perturbation,
            toward: None,
            noise: None,
            drives: es.drives(),
            etas: RefCell::new(StageEtas::new(&es.oscillators)),
            v_memo: Cell::new(None),
        })
    }

    /// The measured potential V(x): V_q(p) with q-logic, W(p) without (memoised for one state).
    pub fn potential(&self, p: &SVector<f64, N>, q: usize) -> f64 {
        let key = if self.law.uses_family() { q } else { 0 };
        if let Some((x, k, v)) = self.v_memo.get() {
            if k == key && x == *p {
                return v;
            }
        }
        let v = if self.law.uses_family() { self.family.value(p, q) } else { self.family.w_value(p) };
        self.v_memo.set(Some((*p, key, v)));
        v
    }

    /// The noise's interval at time t (0 without noise).
    fn interval(&self, t: f64) -> u64 {
        self.noise.as_ref().map_or(0, |n| n.settings.interval(t))
    }

    /// The held displacements of interval k (computed from (p, q) if they are adversarial and new).
    fn held(&self, k: u64, p: &SVector<f64, N>, q: usize) -> Option<crate::math::uncertainty::noise::Held> {
        // The adversary maximises g = V_q - min_{q' != q} V_q' (μ = max(g, 0), `uncertainty::noise`).
        let gap = |x: &SVector<f64, N>| {
            let others = (1..=self.family.modes()).filter(|&m| m != q).map(|m| self.family.value(x, m)).fold(f64::INFINITY, f64::min);
            self.family.value(x, q) - others
        };
        self.noise.as_ref().map(|n| n.held(k, p, &gap))
    }

    /// The held displacements of interval k, computed from (p, q) if they are adversarial and not
    /// met yet (what the lanes load for a step, as its first stage would ask).
    pub(crate) fn held_at(&self, k: u64, p: &SVector<f64, N>, q: usize) -> crate::math::uncertainty::noise::Held {
        self.held(k, p, q).expect("the run has noise")
    }

    /// The noise's held displacements of interval k, if they were met (for observers and tests).
    pub fn noise_held(&self, k: u64) -> Option<crate::math::uncertainty::noise::Held> {
        self.noise.as_ref().and_then(|n| n.cached(k))
    }

    /// p̃_L, the point the q-logic sees at time t (p without noise).
    pub fn logic_point(&self, t: f64, p: &SVector<f64, N>, q: usize) -> SVector<f64, N> {
        match (&self.noise, self.held(self.interval(t), p, q)) {
            (Some(n), Some(h)) if n.settings.logic > 0.0 => n.displacement.displaced(p, &h.logic),
            _ => *p,
        }
    }

    /// p̃_M, the point the law measures at in noise interval k (p without noise).
    fn measured_point(&self, k: u64, p: &SVector<f64, N>, q: usize) -> SVector<f64, N> {
        match (&self.noise, self.held(k, p, q)) {
            (Some(n), Some(h)) if n.settings.measurement > 0.0 => n.displacement.displaced(p, &h.measurement),
            _ => *p,
        }
    }

    /// The inputs u_i the controller applies at (t, p, q).
    /// (Inline, not a Vec, for the paper's examples: this runs at every integrator stage.)
    pub fn inputs(&self, t: f64, p: &SVector<f64, N>, d: &Mode) -> PerInput<f64> {
        let mut u: PerInput<f64> = smallvec::smallvec![0.0; self.plant.inputs()];
        self.inputs_in(t, p, d, self.interval(t), &mut u);
        u
    }

    /// The inputs in noise interval k into `u` (one per input): the law measures at p̃_M.
    fn inputs_in(&self, t: f64, x: &SVector<f64, N>, d: &Mode, k: u64, u: &mut [f64]) {
        let pm = self.measured_point(k, x, d.q);
        let p = &pm;
        match self.law {
            Law::Hybrid | Law::Nonhybrid | Law::FixedMode => {
                let phase = self.es.phase(self.potential(p, d.q));
                self.etas.borrow().with_at(t, |etas| self.drives.inputs_into(phase, etas, u));
            }
            // Shown for reference; the averaged flow is the plant's averaged field.
            Law::Averaged => averaged_inputs(self.plant, x, &grad_v_q(self.family, p, d.q), self.schedule.theta(d.k), self.es.gamma, u),
            Law::Synergistic => synergistic_inputs(self.plant, x, &grad_v_q(self.family, p, d.q), self.es.gamma, u),
        }
    }

    /// What the closed loop shows at (t, s): V, μ, the inputs and |d|.
    pub fn measure(&self, t: f64, s: &State<N, Mode>) -> Measurement {
        let d = self.perturbation(&s.x);
        Measurement {
            v: self.potential(&s.x, s.d.q),
            // μ is shown for fixed-mode too: where it exceeds δ the logic it lacks would jump.
            mu: if self.law.uses_family() { mu(self.family, &s.x, s.d.q) } else { 0.0 },
            u: self.inputs(t, &s.x, &s.d),
            perturbation: d.norm(),
        }
    }

    fn perturbation(&self, p: &SVector<f64, N>) -> SVector<f64, N> {
        self.perturbation.map_or(SVector::zeros(), |(a, r)| match &self.toward {
            Some(toward) => self.example.perturbation_toward(p, a, r, toward),
            None => self.example.perturbation(p, a, r),
        })
    }

    /// η_k at stage `i` of the prepared step (what `etas` gives at its stage times).
    pub(crate) fn stage_etas(&self, i: usize) -> PerInput<Vector2<f64>> {
        PerInput::from_slice(self.etas.borrow().stage(i))
    }

    /// The oscillators' chain (see `StageEtas::chain`).
    pub(crate) fn etas_chain(&self) -> (u32, [StepRotations; 2]) {
        let etas = self.etas.borrow();
        let (chained, rotations) = etas.chain();
        (chained, rotations.clone())
    }

    /// Takes over chained oscillator steps (see `StageEtas::take_chained`).
    pub(crate) fn take_chained_etas(&self, extra: u32, t: f64, h: f64, eta: impl Fn(usize, usize) -> Vector2<f64>) {
        self.etas.borrow_mut().take_chained(extra, t, h, eta)
    }

    /// The law's gains, worked out once.
    pub(crate) fn drives(&self) -> &Drives {
        &self.drives
    }

    /// t minus the end of θ interval k (-∞ in the last one).
    pub(crate) fn schedule_guard(&self, t: f64, k: usize) -> f64 {
        self.schedule.times.get(k).map_or(f64::NEG_INFINITY, |&ts| t - ts)
    }

    /// μ(p̃_L, q) - δ, eq. (19): every V_q' once, keeping V_q for the next flow evaluation.
    fn logic_guard(&self, t: f64, s: &State<N, Mode>) -> f64 {
        if !self.law.has_logic() {
            return f64::NEG_INFINITY;
        }
        let x = self.logic_point(t, &s.x, s.d.q);
        let (vq, min) = self.family.value_and_min(&x, s.d.q);
        self.v_memo.set(Some((x, s.d.q, vq)));
        vq - min - self.delta
    }
}

/// The guards (C, D) of the closed loop from the θ schedule's part `sched` (t less the end of the
/// current interval) and the q-logic's part `logic` (μ - δ, -∞ without q-logic): C where neither
/// is due, D where either is; for one run or for an ensemble's lanes.
#[inline(always)]
pub(crate) fn combine_guards<R: Real>(sched: R, logic: R) -> (R, R) {
    ((-sched).min(-logic), sched.max(logic))
}

impl<const N: usize, E: Example<N>> HybridSystem<N> for ClosedLoop<'_, N, E> {
    type Discrete = Mode;

    fn flow_map(&self, t: f64, p: &SVector<f64, N>, d: &Mode) -> SVector<f64, N> {
        let theta = self.schedule.theta(d.k);
        let k = self.noise.as_ref().map_or(0, HeldNoise::step_interval);
        let flow = match self.law {
            Law::Averaged => {
                let g = grad_v_q(self.family, &self.measured_point(k, p, d.q), d.q);
                self.plant.averaged_flow(p, &g, theta, self.es.gamma)
            }
            _ => with_buffer(self.plant.inputs(), |u: &mut [f64]| {
                self.inputs_in(t, p, d, k, u);
                drive(self.plant, p, theta, u)
            }),
        };
        flow + self.perturbation(p)
    }

    /// G: a due θ switch first (k + 1), else the q-logic's reset q⁺ ∈ argmin V_q(p̃_L).
    fn jump_map(&self, t: f64, s: &State<N, Mode>) -> State<N, Mode> {
        let mut d = s.d;
        if self.schedule_guard(t, d.k) >= 0.0 {
            d.k += 1;
        } else {
            d.q = best_mode(self.family, &self.logic_point(t, &s.x, s.d.q));
        }
        State { x: s.x, d }
    }

    /// C: μ <= δ (eq. (19)) and the dwell timer has not passed its switch time.
    fn flow_guard(&self, t: f64, s: &State<N, Mode>) -> f64 {
        (-self.schedule_guard(t, s.d.k)).min(-self.logic_guard(t, s))
    }

    /// D: μ >= δ, or a θ switch is due.
    fn jump_guard(&self, t: f64, s: &State<N, Mode>) -> f64 {
        self.schedule_guard(t, s.d.k).max(self.logic_guard(t, s))
    }

    /// μ is computed once for both guards.
    fn guards(&self, t: f64, s: &State<N, Mode>) -> (f64, f64) {
        combine_guards(self.schedule_guard(t, s.d.k), self.logic_guard(t, s))
    }

    /// The held noise of a step is that of its start; the oscillators are prepared at its stages.
    fn begin_step(&self, t: f64, h: f64) {
        if let Some(n) = &self.noise {
            n.begin_step(t);
        }
        if self.law.is_oscillatory() {
            self.etas.borrow_mut().begin_step(t, h);
        }
    }

    /// The q-logic's part of D (a due θ switch is landed on by the solver, not located).
    fn state_jump_guard(&self, t: f64, s: &State<N, Mode>) -> f64 {
        self.logic_guard(t, s)
    }

    fn next_scheduled(&self, t: f64) -> Option<f64> {
        let k = self.schedule.index_at(t);
        self.schedule.times.get(k).copied()
    }

    fn retract(&self, x: &SVector<f64, N>) -> SVector<f64, N> {
        self.plant.manifold().retract(x)
    }
}
