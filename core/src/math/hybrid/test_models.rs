//! Small hybrid systems with known answers (closed forms), for testing and benchmarking a solver
//! or an observer: the solver's own tests, the integration tests and the benchmarks share them
//! (as diffsol's `test_models` do). Each says what its exact solution is.

use nalgebra::{SVector, Vector1, Vector2};

use super::{HybridSystem, State};

/// x' = -x (so x(t) = x0 e^-t), jump when x falls to `level`, reset to 1: the first crossing time
/// is ln(x0 / level), a closed form the located jump must match.
pub struct DecayTimer {
    /// The level in (0, x0) at which x jumps back to 1.
    pub level: f64,
}

impl HybridSystem<1> for DecayTimer {
    type Discrete = u32;
    fn flow_map(&self, _t: f64, x: &Vector1<f64>, _d: &u32) -> Vector1<f64> {
        -x
    }
    fn jump_map(&self, _t: f64, s: &State<1, u32>) -> State<1, u32> {
        State { x: Vector1::new(1.0), d: s.d + 1 }
    }
    fn flow_guard(&self, _t: f64, s: &State<1, u32>) -> f64 {
        s.x[0] - self.level
    }
    fn jump_guard(&self, _t: f64, s: &State<1, u32>) -> f64 {
        self.level - s.x[0]
    }
}

/// The harmonic oscillator x'' = -x (no jumps): x(t) = (cos t, -sin t) from (1, 0).
pub struct Harmonic;

impl HybridSystem<2> for Harmonic {
    type Discrete = ();
    fn flow_map(&self, _t: f64, x: &Vector2<f64>, _d: &()) -> Vector2<f64> {
        Vector2::new(x[1], -x[0])
    }
    fn jump_map(&self, _t: f64, s: &State<2, ()>) -> State<2, ()> {
        *s
    }
    fn flow_guard(&self, _t: f64, _s: &State<2, ()>) -> f64 {
        1.0
    }
    fn jump_guard(&self, _t: f64, _s: &State<2, ()>) -> f64 {
        -1.0
    }
}

/// A flow map that switches at given times (x' = k-th rate on [t_k, t_{k+1})), announced through
/// `next_scheduled`, with a jump at each switch that advances the index.
pub struct Switched {
    /// The switch times, strictly increasing.
    pub times: Vec<f64>,
}

impl HybridSystem<1> for Switched {
    type Discrete = usize;
    fn flow_map(&self, _t: f64, _x: &Vector1<f64>, d: &usize) -> Vector1<f64> {
        Vector1::new(*d as f64 + 1.0)
    }
    fn jump_map(&self, _t: f64, s: &State<1, usize>) -> State<1, usize> {
        State { x: s.x, d: s.d + 1 }
    }
    fn flow_guard(&self, _t: f64, _s: &State<1, usize>) -> f64 {
        1.0
    }
    fn jump_guard(&self, t: f64, s: &State<1, usize>) -> f64 {
        self.times.get(s.d).map_or(-1.0, |ts| t - ts)
    }
    fn next_scheduled(&self, t: f64) -> Option<f64> {
        self.times.iter().copied().find(|&ts| ts > t)
    }
}

/// The bouncing ball (height, velocity) with restitution `e < 1`: its jump times accumulate at
/// t_Z = (v0 / g) (1 + e) / (1 - e) from height 0, the textbook Zeno solution. Its jump map sets the
/// height to 0 (see [`TextbookBall`] for the map that keeps it).
pub struct BouncingBall {
    /// g > 0 (m/s²).
    pub gravity: f64,
    /// e in (0, 1).
    pub restitution: f64,
}

impl HybridSystem<2> for BouncingBall {
    type Discrete = ();
    fn flow_map(&self, _t: f64, x: &SVector<f64, 2>, _d: &()) -> SVector<f64, 2> {
        Vector2::new(x[1], -self.gravity)
    }
    fn jump_map(&self, _t: f64, s: &State<2, ()>) -> State<2, ()> {
        State { x: Vector2::new(0.0, -self.restitution * s.x[1]), d: () }
    }
    fn flow_guard(&self, _t: f64, s: &State<2, ()>) -> f64 {
        s.x[0]
    }
    fn jump_guard(&self, _t: f64, s: &State<2, ()>) -> f64 {
        (-s.x[0]).min(-s.x[1])
    }
}

/// The textbook bouncing ball, with the sets and jump map a HyEQ user writes: x = (h, v),
/// F(h, v) = (v, -g) on C = {h >= 0}, G(h, v) = (h, -e v) on D = {h <= 0, v <= 0}. The jump map
/// keeps the height, so the solver must jump from a point that G maps into C ∪ D (the
/// jump-location contract of [`simulate`](super::simulate)). Its impact times have a closed form,
/// [`TextbookBall::impact_times`].
#[derive(Debug, Clone, Copy)]
pub struct TextbookBall {
    /// g > 0 (m/s²).
    pub gravity: f64,
    /// e in (0, 1).
    pub restitution: f64,
}

impl TextbookBall {
    /// The first `n` impact times from rest at height `h0 > 0`: t_1 = sqrt(2 h0 / g) with impact
    /// speed v_1 = g t_1; the k-th impact sends it up at e^k v_1 for a flight of 2 e^k v_1 / g, so
    /// t_(k+1) = t_k + 2 e^k v_1 / g.
    pub fn impact_times(&self, h0: f64, n: usize) -> Vec<f64> {
        let t1 = (2.0 * h0 / self.gravity).sqrt();
        let v1 = self.gravity * t1;
        let mut times = Vec::with_capacity(n);
        let mut t = t1;
        for k in 0..n {
            times.push(t);
            t += 2.0 * self.restitution.powi(k as i32 + 1) * v1 / self.gravity;
        }
        times
    }
}

impl HybridSystem<2> for TextbookBall {
    type Discrete = ();
    fn flow_map(&self, _t: f64, x: &Vector2<f64>, _d: &()) -> Vector2<f64> {
        Vector2::new(x[1], -self.gravity)
    }
    fn jump_map(&self, _t: f64, s: &State<2, ()>) -> State<2, ()> {
        State { x: Vector2::new(s.x[0], -self.restitution * s.x[1]), d: () }
    }
    /// C = {h >= 0}.
    fn flow_guard(&self, _t: f64, s: &State<2, ()>) -> f64 {
        s.x[0]
    }
    /// D = {h <= 0, v <= 0}.
    fn jump_guard(&self, _t: f64, s: &State<2, ()>) -> f64 {
        (-s.x[0]).min(-s.x[1])
    }
}
