//! The linear oscillators of eq. (11b), η_i' = (2π / (T_i ε²)) S η_i on S1, used through their
//! exact solution η_i(t) = exp(ω_i t S) η_i(0), ω_i = 2π / (T_i ε²): nothing to integrate, no drift
//! off the circle, and no step-size error in the dither.

use nalgebra::Vector2;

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
        Vector2::new(c * self.eta0[0] + s * self.eta0[1], -s * self.eta0[0] + c * self.eta0[1])
    }

    /// The true period T_i ε² of η_i (what the solver step must resolve).
    pub fn true_period(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.omega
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
}
