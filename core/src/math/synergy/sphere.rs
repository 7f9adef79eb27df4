//! The synergistic family on the sphere S2 (Section 4.3): W(p) = 1 - <p, p*>,
//! Φ_q(p) = exp((3/2 - q) W(p) [p*_⊥]x) p, V_q = W ∘ Φ_q, with p*_⊥ ⊥ p* a unit vector.
//! δ-gap for δ ∈ (0, 1).

use nalgebra::{RealField, SVector, Vector3};

use super::{PotentialFamily, c};
use crate::math::lanes::{Real, dot, trig::sin_cos};

/// {V_1, V_2} on S2 with target p* and rotation axis p*_⊥.
#[derive(Debug, Clone, Copy)]
pub struct SphereFamily {
    /// p*, a unit vector.
    pub target: Vector3<f64>,
    /// p*_⊥, a unit vector orthogonal to p*.
    pub perp: Vector3<f64>,
}

/// exp(a \[k\]x) p by Rodrigues' formula, for a unit axis k.
#[inline]
pub fn rodrigues<T: RealField + Copy>(k: &Vector3<f64>, a: T, p: &SVector<T, 3>) -> SVector<T, 3> {
    rodrigues_sin_cos(k, a.sin(), a.cos(), p)
}

/// [`rodrigues`] from sin a and cos a (so that the rotation by -a reuses them).
#[inline]
pub fn rodrigues_sin_cos<T: RealField + Copy>(k: &Vector3<f64>, s: T, co: T, p: &SVector<T, 3>) -> SVector<T, 3> {
    let k: SVector<T, 3> = k.map(c::<T>);
    p * co + k.cross(p) * s + k * (k.dot(p) * (T::one() - co))
}

impl SphereFamily {
    /// Φ_q(p).
    #[inline]
    pub fn phi_q<T: RealField + Copy>(&self, p: &SVector<T, 3>, q: usize) -> SVector<T, 3> {
        rodrigues(&self.perp, c::<T>(1.5 - q as f64) * self.w(p), p)
    }

    /// W(p) = 1 - <p, p*> in lanes, as `w` computes it.
    #[inline(always)]
    pub fn w_lanes<R: Real>(target: &[R; 3], p: &[R; 3]) -> R {
        R::splat(1.0) - dot(p, target)
    }

    /// (V_q(p), min(V_1, V_2)(p)) in lanes, q per lane (1.0 or 2.0): Φ_1 and Φ_2 rotate about p*_⊥
    /// by a = ±W/2, and `sin_cos` is odd and even bit for bit, so one sine and cosine give both,
    /// as `value` gives each.
    #[inline(always)]
    pub fn value_and_min_lanes<R: Real>(target: &[R; 3], perp: &[R; 3], p: &[R; 3], q: R) -> (R, R) {
        let a = R::splat(0.5) * Self::w_lanes(target, p);
        let (s, co) = sin_cos(a);
        let v1 = Self::w_lanes(target, &rodrigues_lanes(perp, co, s, p));
        let v2 = Self::w_lanes(target, &rodrigues_lanes(perp, co, -s, p));
        let vq = R::select(q.eq(R::splat(1.0)), v1, R::select(q.eq(R::splat(2.0)), v2, R::splat(f64::NAN)));
        (vq, R::splat(f64::INFINITY).min(v1).min(v2))
    }
}

/// `rodrigues` in lanes given (cos a, sin a): p cos a + (k × p) sin a + k <k, p> (1 - cos a), in
/// nalgebra's order of operations.
#[inline(always)]
fn rodrigues_lanes<R: Real>(k: &[R; 3], co: R, s: R, p: &[R; 3]) -> [R; 3] {
    let cross = [k[1] * p[2] - k[2] * p[1], k[2] * p[0] - k[0] * p[2], k[0] * p[1] - k[1] * p[0]];
    let along = dot(k, p) * (R::splat(1.0) - co);
    let mut out = *p;
    for n in 0..3 {
        out[n] = p[n] * co + cross[n] * s + k[n] * along;
    }
    out
}

impl PotentialFamily<3> for SphereFamily {
    #[inline]
    fn v_q<T: RealField + Copy>(&self, p: &SVector<T, 3>, q: usize) -> T {
        self.w(&self.phi_q(p, q))
    }

    #[inline]

    fn w<T: RealField + Copy>(&self, p: &SVector<T, 3>) -> T {
        T::one() - p.dot(&self.target.map(c::<T>))
    }

    /// The lane formula for one value ([`SphereFamily::value_and_min_lanes`]).
    fn value(&self, p: &SVector<f64, 3>, q: usize) -> f64 {
        self.value_and_min(p, q).0
    }

    /// The lane formula for one value: one sine and cosine for both modes.
    fn value_and_min(&self, p: &SVector<f64, 3>, q: usize) -> (f64, f64) {
        let (t, k) = (self.target, self.perp);
        Self::value_and_min_lanes(&[t[0], t[1], t[2]], &[k[0], k[1], k[2]], &[p[0], p[1], p[2]], q as f64)
    }

    fn delta_range(&self) -> (f64, f64) {
        (0.0, 1.0)
    }
}
