//! The linear oscillators of eq. (11b), η_i' = (2π / (T_i ε²)) S η_i on S1, used through their
//! exact solution η_i(t) = exp(ω_i t S) η_i(0), ω_i = 2π / (T_i ε²): nothing to integrate, no drift
//! off the circle, and no step-size error in the dither.
//!
//! [`StageEtas`] gives the same solution at a flow step's RK4 stage times by the exact rotation
//! η(t + τ) = exp(ω τ S) η(t), instead of a sine and a cosine at every stage.

use nalgebra::Vector2;

use crate::math::manifold::exp_as;
use smallvec::smallvec;

use crate::math::plant::PerInput;

/// One oscillator η_i with its period T_i (in units of ε², i.e. its true period is T_i ε²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Oscillator {
    /// T_i: the true period is T_i ε².
    pub period: f64,
    /// ω_i = 2π / (T_i ε²).
    pub omega: f64,
    /// η_i(0), a unit vector.
    pub eta0: Vector2<f64>,
}

impl Oscillator {
    /// The oscillator of period T_i = `period` for ε = `epsilon`, starting at `eta0`.
    pub fn new(period: f64, epsilon: f64, eta0: Vector2<f64>) -> Self {
        Oscillator { period, omega: 2.0 * std::f64::consts::PI / (period * epsilon * epsilon), eta0 }
    }

    /// η(t) = exp(ω t S) η(0), with exp(aS) = [[cos a, sin a], [-sin a, cos a]].
    pub fn eta(&self, t: f64) -> Vector2<f64> {
        let (s, c) = (self.omega * t).sin_cos();
        exp_as((c, s), &self.eta0)
    }

    /// The true period T_i ε² of η_i (what the solver step must resolve).
    pub fn true_period(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.omega
    }
}

/// Steps chained by rotation between two evaluations of the closed form. Each chained step adds
/// a few rounding errors (about 1e-16) to η, so 64 of them stay near 1e-14, below the rounding of
/// the closed form's own angle ω t (its last bit is worth about 2e-13 at the circle's ω t ≈ 2000),
/// while the closed form costs a sine and cosine only once every 64 steps.
pub(crate) const CHAIN: u32 = 64;

/// exp(ω h/2 S) and exp(ω h S) of every oscillator, as (cos, sin), for one step length h.
#[derive(Debug, Clone)]
pub struct StepRotations {
    /// The step length h (NaN: none yet).
    pub h: f64,
    /// exp(ω_k h/2 S) of each oscillator k.
    pub half: PerInput<(f64, f64)>,
    /// exp(ω_k h S) of each oscillator k.
    pub full: PerInput<(f64, f64)>,
}

/// The oscillators η_k at the stage times of the current flow step, t, t + h/2 and t + h (as
/// RK4 computes them), by exact rotation from the step's start. The start is the previous step's
/// end rotated on when the step continues it, and the closed form otherwise (after a jump, a
/// root-finding trial, or every 64 steps), so rounding cannot build up over a long
/// horizon. A step cut short at a θ switch gets its own rotations (the last two step lengths are
/// kept, so the regular step's survive it). Any other time gets the closed form.
#[derive(Debug, Clone)]
pub struct StageEtas {
    oscillators: Vec<Oscillator>,
    /// The stage times as RK4 computes them, t, t + 0.5 h, t + h.
    times: [f64; 3],
    /// η_k at those times.
    etas: [PerInput<Vector2<f64>>; 3],
    /// The current step's length (its start is `times[0]`).
    h: f64,
    /// Steps since the closed form was last used.
    chained: u32,
    rotations: [StepRotations; 2],
}

impl StageEtas {
    /// The stage oscillators of `oscillators` (any number), before any step.
    pub fn new(oscillators: &[Oscillator]) -> Self {
        let n = oscillators.len();
        let none = StepRotations { h: f64::NAN, half: smallvec![(1.0, 0.0); n], full: smallvec![(1.0, 0.0); n] };
        let zeros: PerInput<Vector2<f64>> = smallvec![Vector2::zeros(); n];
        StageEtas { oscillators: oscillators.to_vec(), times: [f64::NAN; 3], etas: [zeros.clone(), zeros.clone(), zeros], h: f64::NAN, chained: 0, rotations: [none.clone(), none] }
    }

    /// η_k(t) of every oscillator by the closed form.
    pub fn exact(&self, t: f64) -> PerInput<Vector2<f64>> {
        self.oscillators.iter().map(|o| o.eta(t)).collect()
    }

    /// The index of the rotations of step length h in `rotations` (computed once per distinct
    /// length, two kept).
    fn rotations(&mut self, h: f64) -> usize {
        if let Some(i) = self.rotations.iter().position(|r| r.h == h) {
            return i;
        }
        let mut r = StepRotations { h, half: PerInput::with_capacity(self.oscillators.len()), full: PerInput::with_capacity(self.oscillators.len()) };
        for o in &self.oscillators {
            let (s, c) = (o.omega * (0.5 * h)).sin_cos();
            r.half.push((c, s));
            let (s, c) = (o.omega * h).sin_cos();
            r.full.push((c, s));
        }
        self.rotations.swap(0, 1);
        self.rotations[0] = r;
        0
    }

    /// A flow step of length h starts at t: prepare η_k at its three stage times.
    pub fn begin_step(&mut self, t: f64, h: f64) {
        // t minus the last start is exact here (Sterbenz: the solver's step ends are within a
        // factor 2 of their starts), so equality means this step starts where the last one ended.
        let continues = t - self.times[0] == self.h && self.chained < CHAIN;
        if continues {
            self.chained += 1;
            let [first, _, end] = &mut self.etas;
            std::mem::swap(first, end);
        } else {
            self.chained = 0;
            self.etas[0] = self.exact(t);
        }
        let r = self.rotations(h);
        self.times = [t, t + 0.5 * h, t + h];
        let r = &self.rotations[r];
        let [first, half, end] = &mut self.etas;
        for k in 0..self.oscillators.len() {
            half[k] = exp_as(r.half[k], &first[k]);
            end[k] = exp_as(r.full[k], &first[k]);
        }
        self.h = h;
    }

    /// How many steps have been chained since the closed form, and the two step rotations kept:
    /// what decides the next `begin_step` (for the lanes of `simulation::lanes`, which take plain
    /// steps themselves).
    pub fn chain(&self) -> (u32, &[StepRotations; 2]) {
        (self.chained, &self.rotations)
    }

    /// Takes over `extra` more chained steps computed elsewhere, by the rotations `chain` gave
    /// (so no rotation is new): the current step is from t by h, with stage values `eta(stage,
    /// k)` of each oscillator k.
    pub fn take_chained(&mut self, extra: u32, t: f64, h: f64, eta: impl Fn(usize, usize) -> Vector2<f64>) {
        self.chained += extra;
        self.times = [t, t + 0.5 * h, t + h];
        for (stage, etas) in self.etas.iter_mut().enumerate() {
            for (k, e) in etas.iter_mut().enumerate() {
                *e = eta(stage, k);
            }
        }
        self.h = h;
    }

    /// η_k at stage `i` (0: t, 1: t + h/2, 2: t + h) of the step `begin_step` prepared.
    pub fn stage(&self, i: usize) -> &[Vector2<f64>] {
        &self.etas[i]
    }

    /// `f` of η_k(t) (as [`Self::at`] gives it), without a copy at a stage time.
    #[inline]
    pub fn with_at<R>(&self, t: f64, f: impl FnOnce(&[Vector2<f64>]) -> R) -> R {
        match self.times.iter().position(|&s| s == t) {
            Some(i) => f(&self.etas[i]),
            None => crate::math::plant::with_buffer(self.oscillators.len(), |e: &mut [Vector2<f64>]| {
                for (ek, o) in e.iter_mut().zip(&self.oscillators) {
                    *ek = o.eta(t);
                }
                f(e)
            }),
        }
    }

    /// η_k(t): the prepared value at a stage time of the current step, else the closed form.
    pub fn at(&self, t: f64) -> PerInput<Vector2<f64>> {
        self.with_at(t, PerInput::from_slice)
    }
}
