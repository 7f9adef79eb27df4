//! The synergistic family of the vehicles on R × S1 (Section 4.2, the display after eq. (25); the
//! same family on μ in Section 4.5):
//! V_q(p) = (ρ - ρ*)²/2 + sqrt((e^ρ - e^ρ*)² + 1) - 1 + W_q(ϑ), with W_q the circle family of
//! eq. (22) for the target direction ϑ*, and the single potential W(p) the same with W(ϑ).
//! Both radial terms increase away from ρ*, so the critical points are (ρ*, crit W_q) and the gap is
//! the circle family's: δ-gap for δ ∈ (0, 1).
//!
//! Points are p = (ρ, ϑ_1, ϑ_2, ...) ∈ R^N, N >= 3: coordinates past the third (the nonholonomic
//! vehicle's heading ψ) do not enter V (eq. (secondefinitionVcontrollaw): V(x) = V_q(μ)).

use nalgebra::{RealField, SVector, Vector2};

use super::{CircleFamily, PotentialFamily, c};
use crate::math::lanes::Real;
use crate::math::lanes::exp::exp;

/// {V_1, V_2} on R × S1 with target p* = (ρ*, ϑ*).
#[derive(Debug, Clone, Copy)]
pub struct CylinderFamily {
    /// ρ* = log(|z* - z_O| - d0).
    pub rho_star: f64,
    /// The circle family {W_q} with target ϑ* = (z* - z_O) / |z* - z_O|.
    pub circle: CircleFamily,
}

impl CylinderFamily {
    /// (ρ - ρ*)²/2 + sqrt((e^ρ - e^ρ*)² + 1) - 1: the part of V_q that sees the distance to the obstacle.
    #[inline]
    fn radial<T: RealField + Copy>(&self, rho: T) -> T {
        let d = rho - c::<T>(self.rho_star);
        let e = rho.exp() - c::<T>(self.rho_star.exp());
        d * d * c::<T>(0.5) + (e * e + T::one()).sqrt() - T::one()
    }
}

impl CylinderFamily {
    /// The numbers the lane formulas read: ρ*, e^ρ* and ϑ*.
    pub fn constants(&self) -> [f64; 4] {
        [self.rho_star, exp(self.rho_star), self.circle.target[0], self.circle.target[1]]
    }

    /// The radial part in lanes (or for one value), as `radial` computes it but with
    /// `lanes::exp`; `k` is [`Self::constants`].
    #[inline(always)]
    fn radial_lanes<R: Real>(k: &[R; 4], rho: R) -> R {
        let d = rho - k[0];
        let e = exp(rho) - k[1];
        d * d * R::splat(0.5) + (e * e + R::splat(1.0)).sqrt() - R::splat(1.0)
    }

    /// W(p) in lanes: the radial part plus the circle's W.
    #[inline(always)]
    pub fn w_lanes<R: Real>(k: &[R; 4], p: &[R; 3]) -> R {
        Self::radial_lanes(k, p[0]) + CircleFamily::w_lanes(&[k[2], k[3]], &[p[1], p[2]])
    }

    /// (V_q(p), min(V_1, V_2)(p)) in lanes, q per lane: one radial part and the circle's lane
    /// formula (one sine and cosine for both modes); adding the same radial part to both keeps
    /// their order, so the minimum is the circle's plus it.
    #[inline(always)]
    pub fn value_and_min_lanes<R: Real>(k: &[R; 4], p: &[R; 3], q: R) -> (R, R) {
        let radial = Self::radial_lanes(k, p[0]);
        let (vq, min) = CircleFamily::value_and_min_lanes(&[k[2], k[3]], &[p[1], p[2]], q);
        (radial + vq, radial + min)
    }
}

impl<const N: usize> PotentialFamily<N> for CylinderFamily {
    #[inline]
    fn v_q<T: RealField + Copy>(&self, p: &SVector<T, N>, q: usize) -> T {
        self.radial(p[0]) + self.circle.v_q(&Vector2::new(p[1], p[2]), q)
    }

    /// The lane formula for one value ([`CylinderFamily::value_and_min_lanes`]).
    fn value(&self, p: &SVector<f64, N>, q: usize) -> f64 {
        self.value_and_min(p, q).0
    }

    /// The lane formula for one value: one exponential, sine and cosine for both modes.
    fn value_and_min(&self, p: &SVector<f64, N>, q: usize) -> (f64, f64) {
        Self::value_and_min_lanes(&self.constants(), &[p[0], p[1], p[2]], q as f64)
    }

    #[inline]

    fn w<T: RealField + Copy>(&self, p: &SVector<T, N>) -> T {
        self.radial(p[0]) + self.circle.w(&Vector2::new(p[1], p[2]))
    }

    /// The lane formula for one value ([`CylinderFamily::w_lanes`]).
    fn w_value(&self, p: &SVector<f64, N>) -> f64 {
        Self::w_lanes(&self.constants(), &[p[0], p[1], p[2]])
    }

    fn delta_range(&self) -> (f64, f64) {
        (0.0, 1.0)
    }
}
