//! Measurement noise: the perturbations d_1, d_2 and d_4 of the paper's Corollary "Robustness"
//! (the sets C, D, the flow map's argument, the jump map's argument), as a scenario's `[noise]`.
//!
//! Two perturbed copies of the state p ∈ M are made, each within its own budget of p (in the
//! example's distance: chord on S1 and S2, |R̃ - R|_F on SO(3), Euclidean in the plane for the
//! vehicles):
//!
//! - the **logic point** p̃_L, |p̃_L - p| <= `logic`: what the q-logic sees, μ(p̃_L, q) in the flow
//!   and jump sets of eq. (19) (d_1) and q⁺ ∈ argmin_q V_q(p̃_L) in the jump map (d_4);
//! - the **measured point** p̃_M, |p̃_M - p| <= `measurement`: where the law measures, V(p̃_M) in
//!   (11a) for the oscillatory laws, ∇V(p̃_M) for the averaged and model-based ones (d_2).
//!
//! **Held.** A perturbed point is p̃ = D(p, w) for a displacement w ∈ R^m (the example's
//! [`Displacement`](super::displacement): a rotation angle on S1, a rotation vector on S2, a body rotation vector on
//! SO(3), a shift in the plane), and w is held for `hold` seconds: on [k·hold, (k+1)·hold) the
//! same w_k. `hold` is a multiple of the solver's step, so the changes of w fall on step
//! boundaries: a step never straddles two w's (the closed loop takes a step's w from its start,
//! see `HybridSystem::begin_step`), and the guards of eq. (19) stay continuous within a step,
//! where the solver locates their crossings. Each D keeps the budget whatever p is: |w| <= r(b),
//! with r(b) = 2 asin(b/2) for a rotation of a unit sphere (chord 2 sin(α/2) <= 2 sin(|w|/2) for a
//! rotation by |w| about any axis), r(b) = 2 asin(b / (2√2)) on SO(3)
//! (|R exp(`[w]x`) - R|_F = 2√2 sin(|w|/2), exactly), and r(b) = b in the plane.
//!
//! **Kinds.**
//! - `uniform`: w_k uniform in the ball |w| <= r(b) of R^m (direction from m normals, radius
//!   r U^{1/m}); the draw of interval k is a pure function of (the run's seed, k), so every
//!   controller of a comparison, on any thread, sees the same realisation.
//! - `adversarial`: the worst case for the hysteresis. The logic jumps at p̃_L iff μ(p̃_L, q) >= δ,
//!   so the adversary that makes it jump whenever any point within the budget would is the
//!   maximiser of μ(·, q) over the ball: w_k = argmax_{|w| <= r(b)} μ(D(p, w), q), taken at the
//!   first instant of interval k from the state (p, q) there and held. Since μ = max(g, 0) with
//!   the smooth g(x) = V_q(x) - min_{q' ≠ q} V_q'(x), a maximiser of g is one of μ (where μ > 0
//!   somewhere in the ball; else every point is), and g has no flat plateau where a search would
//!   stall, so g is what is maximised. It is found numerically: g on a grid of the ball (w = 0, and radii r/3, 2r/3, r in every direction of a fixed set:
//!   ±1 on S1; 24 angles in the plane; the 26 directions of the cube's faces, edges and corners in
//!   R^3), then a compass search from the best grid point (steps r/4 halved to r/1000, kept in the
//!   ball). The measured point uses the same rule within its own budget (the adversary has one
//!   strategy: favour the switch). It is deterministic, so it too is identical across threads.

use std::sync::Arc;

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use super::Rng;
pub use super::displacement::{Displacement, LANE_MAP, UNMOVED};
use crate::math::lanes::Real;

/// Which noise: random in the ball, or the maximiser of μ over it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum NoiseKind {
    #[default]
    /// Uniform in the ball.
    Uniform,
    /// The maximiser of μ over the ball.
    Adversarial,
}

impl NoiseKind {
    /// The kind's name as scenario files write it.
    pub fn name(self) -> &'static str {
        match self {
            NoiseKind::Uniform => "uniform",
            NoiseKind::Adversarial => "adversarial",
        }
    }

    /// The kind named `name` ([`NoiseKind::name`]), if there is one.
    pub fn parse(name: &str) -> Option<NoiseKind> {
        [NoiseKind::Uniform, NoiseKind::Adversarial].into_iter().find(|k| k.name() == name)
    }
}

/// A scenario's `[noise]` table (absent: no noise).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoiseConfig {
    #[serde(default)]
    /// `uniform` or `adversarial`.
    pub kind: NoiseKind,
    /// Budget of the logic point p̃_L (d_1, d_4), in the example's distance.
    #[serde(default)]
    pub logic: f64,
    /// Budget of the measured point p̃_M (d_2).
    #[serde(default)]
    pub measurement: f64,
    /// Seconds each displacement is held (a multiple of the solver step; default one sample
    /// period, 1 / solver.samples_per_second).
    #[serde(default)]
    pub hold: Option<f64>,
}

/// The validated noise of a run: kind, budgets as displacement radii, hold, seed.
#[derive(Debug, Clone, PartialEq)]
pub struct NoiseSettings {
    /// `uniform` or `adversarial`.
    pub kind: NoiseKind,
    /// The logic point's budget (d_1, d_4), or its held displacement.
    pub logic: f64,
    /// The measured point's budget (d_2), or its held displacement.
    pub measurement: f64,
    /// Seconds each displacement is held.
    pub hold: f64,
    /// The run's seed (the θ schedule's), from which the noise's own stream is derived.
    pub seed: u64,
}

/// The pair of displacements held on one interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Held {
    /// The logic point's budget (d_1, d_4), or its held displacement.
    pub logic: [f64; 3],
    /// The measured point's budget (d_2), or its held displacement.
    pub measurement: [f64; 3],
}

/// The seed of interval k's uniform draw: SplitMix64 of the run's seed, a constant and k.
/// t / hold with the rounding slack of [`NoiseSettings::interval`]: the interval index is its floor,
/// for one run and for an ensemble's lanes alike.
#[inline(always)]
pub(crate) fn interval_position<R: Real>(t: R, hold: R) -> R {
    t / hold + R::splat(1e-9)
}

fn interval_seed(seed: u64, k: u64) -> u64 {
    let mut z = seed ^ 0x6e6f_6973_655f_7631; // "noise_v1"
    z = z.wrapping_add(k.wrapping_mul(0x9E37_79B9_7F4A_7C15));
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl NoiseSettings {
    /// The interval index of time t: k with k·hold <= t < (k+1)·hold (a rounding slack of 1e-9
    /// hold, so that t on a step boundary that equals (k+1)·hold is in interval k+1).
    pub fn interval(&self, t: f64) -> u64 {
        crate::math::lanes::floor(interval_position(t, self.hold)).max(0.0) as u64
    }

    /// The uniform draw of interval k: a pure function of (seed, k).
    pub fn uniform(&self, d: &dyn Displacement, k: u64) -> Held {
        let mut rng = Rng::new(interval_seed(self.seed, k));
        let logic = d.uniform(&mut rng, d.radius(self.logic));
        let measurement = d.uniform(&mut rng, d.radius(self.measurement));
        Held { logic, measurement }
    }

    /// The adversarial pair at (p, q): the maximisers of `gap` = g(·) = V_q - min_{q' ≠ q} V_q' (see
    /// the module doc) over each ball.
    pub fn adversarial<const N: usize>(&self, d: &dyn Displacement, p: &SVector<f64, N>, gap: &dyn Fn(&SVector<f64, N>) -> f64) -> Held {
        let f = |w: &[f64; 3]| gap(&d.displaced(p, w));
        let logic = d.maximise(d.radius(self.logic), &f);
        let measurement = if self.measurement == self.logic { logic } else { d.maximise(d.radius(self.measurement), &f) };
        Held { logic, measurement }
    }
}

/// The noise of one run as the closed loop uses it: the held displacements of the intervals met
/// so far (the last few; a step and its root finding touch at most two) and the interval of the
/// current flow step.
#[derive(Debug)]
pub struct HeldNoise {
    /// Kind, budgets, hold and seed.
    pub settings: NoiseSettings,
    /// How the example displaces its points.
    pub displacement: Arc<dyn Displacement>,
    cache: std::cell::RefCell<[(u64, Held); 4]>,
    step: std::cell::Cell<u64>,
}

impl HeldNoise {
    /// The held noise of a run, before its first interval.
    pub fn new(settings: NoiseSettings, displacement: Arc<dyn Displacement>) -> Self {
        let empty = (u64::MAX, Held { logic: [0.0; 3], measurement: [0.0; 3] });
        HeldNoise { settings, displacement, cache: std::cell::RefCell::new([empty; 4]), step: std::cell::Cell::new(0) }
    }

    /// A flow step starts at t: its stages all use the displacement of t's interval.
    pub fn begin_step(&self, t: f64) {
        self.step.set(self.settings.interval(t));
    }

    /// The interval of the current flow step.
    pub fn step_interval(&self) -> u64 {
        self.step.get()
    }

    /// The displacements of interval k if they were computed already.
    pub fn cached(&self, k: u64) -> Option<Held> {
        self.cache.borrow().iter().find(|(i, _)| *i == k).map(|(_, h)| *h)
    }

    /// The displacements of interval k; an adversarial pair is computed at the first request, from
    /// the state p there and `gap` = g(·) of the module doc for the current q.
    pub fn held<const N: usize>(&self, k: u64, p: &SVector<f64, N>, gap: &dyn Fn(&SVector<f64, N>) -> f64) -> Held {
        if let Some(h) = self.cached(k) {
            return h;
        }
        let h = match self.settings.kind {
            NoiseKind::Uniform => self.settings.uniform(&*self.displacement, k),
            NoiseKind::Adversarial => self.settings.adversarial(&*self.displacement, p, gap),
        };
        let mut cache = self.cache.borrow_mut();
        // Replace the oldest interval (an empty slot has index u64::MAX, so it goes first).
        let slot = (0..4).min_by_key(|&i| if cache[i].0 == u64::MAX { 0 } else { cache[i].0.wrapping_add(1) }).unwrap_or(0);
        cache[slot] = (k, h);
        h
    }
}
