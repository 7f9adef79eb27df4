//! The synergistic family on the circle S1 (eq. (22), Section 4.1):
//! W(p) = 1 - <p*, p>, Φ_q(p) = exp((3/2 - q) W(p) S) p, V_q = W ∘ Φ_q, with
//! exp(aS) = [[cos a, sin a], [-sin a, cos a]] (NOTES conventions). δ-gap for δ ∈ (0, 1).

use nalgebra::{RealField, SVector, Vector2};

use super::{PotentialFamily, c};
use crate::math::lanes::{Real, trig::sin_cos};
use crate::math::manifold::{exp_as, exp_as_lanes};

/// {V_1, V_2} on S1 with target p*.
#[derive(Debug, Clone, Copy)]
pub struct CircleFamily {
    /// p*, a unit vector.
    pub target: Vector2<f64>,
}

impl CircleFamily {
    /// Φ_q(p) = exp((3/2 - q) W(p) S) p.
    #[inline]
    pub fn phi_q<T: RealField + Copy>(&self, p: &SVector<T, 2>, q: usize) -> SVector<T, 2> {
        let a = c::<T>(1.5 - q as f64) * self.w(p);
        exp_as((a.cos(), a.sin()), p)
    }

    /// W(p) = 1 - <p*, p> in lanes (`target` is p* per lane), as `w` computes it.
    #[inline(always)]
    pub fn w_lanes<R: Real>(target: &[R; 2], p: &[R; 2]) -> R {
        R::splat(1.0) - (target[0] * p[0] + target[1] * p[1])
    }

    /// (V_q(p), min(V_1, V_2)(p)) in lanes, q per lane (1.0 or 2.0; anything else gives NaN for
    /// V_q): V_1 and V_2 rotate by a = ±W/2, and sin(-a) = -sin a, cos(-a) = cos a exactly
    /// (`sin_cos` is odd and even bit for bit), so one sine and cosine give both.
    #[inline(always)]
    pub fn value_and_min_lanes<R: Real>(target: &[R; 2], p: &[R; 2], q: R) -> (R, R) {
        let a = R::splat(0.5) * Self::w_lanes(target, p);
        let (s, c) = sin_cos(a);
        let v1 = Self::w_lanes(target, &exp_as_lanes(c, s, p));
        let v2 = Self::w_lanes(target, &exp_as_lanes(c, -s, p));
        let vq = R::select(q.eq(R::splat(1.0)), v1, R::select(q.eq(R::splat(2.0)), v2, R::splat(f64::NAN)));
        (vq, R::splat(f64::INFINITY).min(v1).min(v2))
    }
}

impl PotentialFamily<2> for CircleFamily {
    #[inline]
    fn v_q<T: RealField + Copy>(&self, p: &SVector<T, 2>, q: usize) -> T {
        self.w(&self.phi_q(p, q))
    }

    /// The lane formula for one value ([`CircleFamily::value_and_min_lanes`]).
    fn value(&self, p: &SVector<f64, 2>, q: usize) -> f64 {
        self.value_and_min(p, q).0
    }

    /// The lane formula for one value: one sine and cosine for both modes.
    fn value_and_min(&self, p: &SVector<f64, 2>, q: usize) -> (f64, f64) {
        let target = [self.target[0], self.target[1]];
        Self::value_and_min_lanes(&target, &[p[0], p[1]], q as f64)
    }

    #[inline]

    fn w<T: RealField + Copy>(&self, p: &SVector<T, 2>) -> T {
        T::one() - (c::<T>(self.target[0]) * p[0] + c::<T>(self.target[1]) * p[1])
    }

    fn delta_range(&self) -> (f64, f64) {
        (0.0, 1.0)
    }
}
