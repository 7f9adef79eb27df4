//! The tests of `math::controller::minimum_seeking` (src/math/controller/minimum_seeking.rs), from outside the crate: they use its public API (and `synseek_core::internals`).

use nalgebra::Vector2;
use synseek_core::math::controller::Oscillator;
use synseek_core::math::controller::*;

/// The Lie-bracket average of (11) on p' = θ u with V(p) = p²/2 is p' = -γ θ² V'(p) = -γ p
/// (NOTES, "the averaged closed loop"), so p(1) ≈ p(0) e^-1. The ES solution differs from it
/// by O(ε): the dither alone moves p by about ε sqrt(π γ / (T κ)) / π ≈ 0.006 at ε = 0.02, so a
/// gap of 0.02 (three dither amplitudes) separates "tracks the average" from a wrong gain or
/// sign (a sign error ascends, a factor 2 ends at 0.5 e^-2 = 0.068, both far outside).
#[test]
fn the_dither_descends_like_the_averaged_flow() {
    let eps = 0.02;
    let law = MinimumSeeking {
        gamma: 1.0,
        kappa: 4.0,
        epsilon: eps,
        oscillators: vec![Oscillator::new(1.0, eps, Vector2::new(1.0, 0.0))],
        inputs: vec![EsInput::Dither { oscillator: 0, quadrature: false }],
    };
    let h = law.fastest_period() / 100.0;
    let n = (1.0 / h).round() as usize;
    let h = 1.0 / n as f64;
    let mut p: f64 = 0.5;
    let f = |t: f64, p: f64| law.input(0, 0.5 * p * p, t);
    for k in 0..n {
        let t = k as f64 * h;
        let k1 = f(t, p);
        let k2 = f(t + h / 2.0, p + h / 2.0 * k1);
        let k3 = f(t + h / 2.0, p + h / 2.0 * k2);
        let k4 = f(t + h, p + h * k3);
        p += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    let averaged = 0.5 * (-1.0f64).exp();
    assert!((p - averaged).abs() < 0.02, "ES {p} vs averaged {averaged}");
}
