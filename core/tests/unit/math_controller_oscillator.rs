//! The tests of `math::controller::oscillator` (src/math/controller/oscillator.rs), from outside the crate: they use its public API (and `synseek_core::internals`).

use nalgebra::Vector2;
use synseek_core::math::controller::*;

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
