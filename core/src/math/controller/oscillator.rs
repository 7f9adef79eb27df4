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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_solution_solves_the_oscillator_equation() {
        let o = Oscillator::new(2.0, 0.3, Vector2::new(0.6, 0.8));
        let (t, h) = (0.37, 1e-6);
        let deriv = (o.eta(t + h) - o.eta(t - h)) / (2.0 * h);
        let s_eta = Vector2::new(o.eta(t)[1], -o.eta(t)[0]); // S η
        assert!((deriv - s_eta * o.omega).norm() < 1e-6 * o.omega);
        assert!((o.eta(t).norm() - 1.0).abs() < 1e-15);
        assert!((o.eta(o.true_period()) - o.eta0).norm() < 1e-12);
    }

    /// η at the real time hi + lo (lo below hi's last bit) with ω t in double-double arithmetic:
    /// the closed form without the rounding of its angle, to about 1e-16 (a reference, not the
    /// code under test: the code rounds ω t to one double).
    fn reference(o: &Oscillator, hi: f64, lo: f64) -> Vector2<f64> {
        let a = o.omega * hi;
        let a_lo = o.omega.mul_add(hi, -a) + o.omega * lo;
        let (s, c) = a.sin_cos();
        let (s, c) = (s + a_lo * c, c - a_lo * s);
        Vector2::new(c * o.eta0[0] + s * o.eta0[1], -s * o.eta0[0] + c * o.eta0[1])
    }

    /// The largest distance from the reference at the real stage times (t, t + h/2, t + h) over
    /// `steps` steps on the grid k·h, with a step cut short (as at a θ switch) every `cut` steps
    /// and a jump inside a step (the next step starting off the last one's end) every `jump`.
    fn worst_drift(o: Oscillator, h: f64, steps: usize, cut: usize, jump: usize) -> (f64, f64) {
        let mut bank = StageEtas::new(&[o]);
        let (mut t, mut worst) = (0.0f64, 0.0f64);
        for n in 0..steps {
            let grid = ((t / h + 1e-9).floor() + 1.0) * h;
            let step = if n % cut == cut - 1 { 0.37 * (grid - t) } else { grid - t };
            bank.begin_step(t, step);
            let half = t + 0.5 * step;
            let half_lo = (t - half) + 0.5 * step; // two-sum: half + half_lo = t + step/2 exactly
            let end = t + step;
            let end_lo = (t - end) + step;
            for (key, hi, lo) in [(t, t, 0.0), (half, half, half_lo), (end, end, end_lo)] {
                worst = worst.max((bank.at(key)[0] - reference(&o, hi, lo)).norm());
            }
            t = if n % jump == jump - 1 { t + 0.5 * step } else { end };
        }
        (worst, t)
    }

    /// Over a million steps with θ-switch cuts and jumps inside steps, the stage values stay on
    /// the exact solution at the real stage times. Two errors add up: the closed form at each
    /// restart rounds its angle ω t (up to ω t 2⁻⁵³), and each chained step adds a few rounding
    /// errors of 1e-16, at most 64 in a row. With ω t up to 100 the first is 1e-14 (measured
    /// worst: 3.2e-15); for a fast oscillator over a long horizon, ω t up to 7.4e4, the first dominates (7.3e-12 of
    /// 8.3e-12). A rotation for the wrong step length (the cut steps') errs by 6e-5. Chaining
    /// without restarts drifts like a random walk, 3e-14 after 250,000 steps: the restarts keep
    /// that from growing with the horizon.
    #[test]
    fn stage_values_stay_on_the_exact_solution_over_long_horizons_and_at_switches() {
        for (o, h) in [(Oscillator::new(2.0 * std::f64::consts::PI, 1.0, Vector2::new(0.6, 0.8)), 1e-4), (Oscillator::new(1.0, 0.05, Vector2::new(0.6, 0.8)), 0.0025 / 85.0)] {
            let (worst, t_max) = worst_drift(o, h, 1_000_000, 997, 250_007);
            let bound = o.omega * t_max * f64::EPSILON / 2.0 + 1e-13;
            assert!(worst < bound, "drift {worst:e} exceeds {bound:e}");
            assert!(worst > 0.0, "the rotation is not the closed form bit for bit");
        }
    }

    #[test]
    fn times_other_than_the_stages_get_the_closed_form_bit_for_bit() {
        let o = Oscillator::new(2.0, 0.3, Vector2::new(0.6, 0.8));
        let mut bank = StageEtas::new(&[o, Oscillator::new(3.0, 0.3, Vector2::new(0.0, 1.0))]);
        bank.begin_step(0.5, 0.01);
        for t in [0.5025, 0.507, 0.51 + 1e-9] {
            assert_eq!(bank.at(t), bank.exact(t));
            assert_eq!(bank.at(t)[0], o.eta(t));
        }
        assert_eq!(bank.at(0.5), bank.exact(0.5), "a step off the chain starts from the closed form");
    }
}
