//! The synergistic family on the circle S1 (eq. (22), Section 4.1):
//! W(p) = 1 - <p*, p>, Φ_q(p) = exp((3/2 - q) W(p) S) p, V_q = W ∘ Φ_q, with
//! exp(aS) = [[cos a, sin a], [-sin a, cos a]] (NOTES conventions). δ-gap for δ ∈ (0, 1).

use nalgebra::{RealField, SVector, Vector2};

use super::{PotentialFamily, c};
use crate::math::manifold::exp_as;

/// {V_1, V_2} on S1 with target p*.
#[derive(Debug, Clone, Copy)]
pub struct CircleFamily {
    /// p*, a unit vector.
    pub target: Vector2<f64>,
}

impl CircleFamily {
    /// Φ_q(p) = exp((3/2 - q) W(p) S) p.
    pub fn phi_q<T: RealField + Copy>(&self, p: &SVector<T, 2>, q: usize) -> SVector<T, 2> {
        let a = c::<T>(1.5 - q as f64) * self.w(p);
        exp_as((a.cos(), a.sin()), p)
    }
}

impl PotentialFamily<2> for CircleFamily {
    fn v_q<T: RealField + Copy>(&self, p: &SVector<T, 2>, q: usize) -> T {
        self.w(&self.phi_q(p, q))
    }

    /// V_1 and V_2 rotate by a = ±W/2: sin(-a) = -sin a and cos(-a) = cos a (exactly, in IEEE
    /// arithmetic and in the math library), so one sine and cosine give both, bit for bit as
    /// `v_q` gives them.
    fn value_and_min(&self, p: &SVector<f64, 2>, q: usize) -> (f64, f64) {
        let a = 0.5 * self.w(p);
        let (s, c) = (a.sin(), a.cos());
        let (v1, v2) = (self.w(&exp_as((c, s), p)), self.w(&exp_as((c, -s), p)));
        let vq = match q {
            1 => v1,
            2 => v2,
            _ => f64::NAN,
        };
        (vq, f64::INFINITY.min(v1).min(v2))
    }

    fn w<T: RealField + Copy>(&self, p: &SVector<T, 2>) -> T {
        T::one() - (c::<T>(self.target[0]) * p[0] + c::<T>(self.target[1]) * p[1])
    }

    fn delta_range(&self) -> (f64, f64) {
        (0.0, 1.0)
    }
}

#[cfg(test)]
mod tests {
    use std::f64::consts::PI;

    use super::*;
    use crate::math::manifold::{Manifold, Sphere};
    use crate::math::synergy::{grad_v_q, mu, verify::gradient_error};

    fn family() -> CircleFamily {
        CircleFamily { target: Vector2::new(0.0, 1.0) }
    }

    fn at(angle: f64) -> Vector2<f64> {
        Vector2::new(angle.cos(), angle.sin())
    }

    #[test]
    fn phi_q_keeps_the_point_on_the_circle() {
        let f = family();
        for k in 0..100 {
            let p = at(2.0 * PI * k as f64 / 100.0);
            for q in 1..=2 {
                assert!((f.phi_q(&p, q).norm() - 1.0).abs() < 1e-14);
            }
        }
    }

    /// The shared sine and cosine give what each V_q gives alone, bit for bit.
    #[test]
    fn value_and_min_equals_the_modes_one_by_one() {
        let f = family();
        for k in 0..1000 {
            let p = at(2.0 * PI * k as f64 / 1000.0 + 0.001);
            let (v1, v2) = (f.v_q(&p, 1), f.v_q(&p, 2));
            assert_eq!(f.value_and_min(&p, 1), (v1, v1.min(v2)));
            assert_eq!(f.value_and_min(&p, 2), (v2, v1.min(v2)));
        }
    }

    #[test]
    fn gradient_agrees_with_central_differences() {
        let f = family();
        for k in 0..50 {
            let p = at(0.1 + 2.0 * PI * k as f64 / 50.0);
            let tangent = Vector2::new(-p[1], p[0]);
            for q in 1..=2 {
                let err = gradient_error(&f, &p, q, &[tangent, Vector2::x(), Vector2::y()]);
                assert!(err < 1e-8, "q = {q}, p = {p:?}: {err}");
            }
        }
    }

    /// Δ* of Definition 6 (item 4) on a fine grid: the critical points of each V_q on S1 other than
    /// p* are where the tangential derivative changes sign; μ there must exceed δ = 1/4. (The
    /// paper's display writes max over q̃; the definition of Mayhew's thesis, and μ of eq. (19),
    /// use the min, which is what is computed here.)
    #[test]
    fn synergy_gap_on_a_fine_grid_exceeds_delta() {
        let f = family();
        let n = 200_000;
        let mut gap = f64::INFINITY;
        let mut found = 0;
        for q in 1..=2 {
            let dv = |k: usize| {
                let p = at(2.0 * PI * k as f64 / n as f64);
                let g = Sphere.project_tangent(&p, &grad_v_q(&f, &p, q));
                g.dot(&Vector2::new(-p[1], p[0]))
            };
            let mut prev = dv(0);
            for k in 1..=n {
                let cur = dv(k);
                if prev.signum() != cur.signum() {
                    let p = at(2.0 * PI * (k as f64 - 0.5) / n as f64);
                    if (p - f.target).norm() > 1e-3 {
                        gap = gap.min(mu(&f, &p, q));
                        found += 1;
                    }
                }
                prev = cur;
            }
        }
        assert!(found >= 2, "each V_q has a critical point besides p*: found {found}");
        assert!(gap > 0.25, "Δ* = {gap} must exceed δ = 1/4");
    }
}
