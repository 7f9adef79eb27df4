//! The adversarial perturbation (NOTES, "what we chose"): a bounded, localized pull towards the bad
//! critical point p#, d(p) = a β(|p - p#| / r) P_T(p) (p# - p), β(s) = (1 - s²)² for s < 1, else 0.
//! It "locally stabilizes p# in the absence of switching" (Sections 4.1, 4.3-4.5) and is added to the
//! flow of every controller of a comparison, identically.

use nalgebra::SVector;

use crate::math::lanes::{Real, dot};
use crate::math::manifold::Manifold;

/// a β(|p - p#| / r) (p# - p), β(s) = (1 - s²)² for s < 1, else 0: the pull before projection, for
/// one point ([`Perturbation::ambient`]) and in lanes. |p - p#|² is summed left to right
/// (`lanes::dot`; nalgebra's own order for up to three components, not for the nine of SO(3)).
#[inline(always)]
pub fn ambient_lanes<R: Real, const N: usize>(p: &[R; N], amplitude: R, radius: R, toward: &[R; N]) -> [R; N] {
    let (zero, one) = (R::splat(0.0), R::splat(1.0));
    let mut offset = *p;
    for n in 0..N {
        offset[n] = p[n] - toward[n];
    }
    let squared = dot(&offset, &offset);
    let s = squared.sqrt() / radius;
    let left = one - s * s;
    let gain = amplitude * (left * left);
    let bound = radius * radius * R::splat(1.0 + 1e-9);
    let mut out = offset;
    for n in 0..N {
        let v = (toward[n] - p[n]) * gain;
        let v = R::select(one.lt(s), zero, R::select(s.eq(one), zero, v));
        out[n] = R::select(amplitude.eq(zero), zero, R::select(bound.lt(squared), zero, v));
    }
    out
}

/// d(p) with amplitude a, radius r, towards p#.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Perturbation<const N: usize> {
    /// a: the pull's largest gain.
    pub amplitude: f64,
    /// r: the distance to p# beyond which it vanishes.
    pub radius: f64,
    /// p#, the point it pulls towards.
    pub toward: SVector<f64, N>,
}

impl<const N: usize> Perturbation<N> {
    /// d(p), tangent to M at p.
    pub fn at<M: Manifold<N>>(&self, m: &M, p: &SVector<f64, N>) -> SVector<f64, N> {
        m.project_tangent(p, &self.ambient(p))
    }

    /// The pull before projection, a β(|p - p#| / r) (p# - p): d itself in a flat space (the
    /// vehicles' plane).
    pub fn ambient(&self, p: &SVector<f64, N>) -> SVector<f64, N> {
        let offset = p - self.toward;
        let squared: f64 = dot(&offset.data.0[0], &offset.data.0[0]);
        // Clearly outside the ball (the margin covers the rounding of the norm and the division):
        // zero, as the formula gives it, without its square root, as almost everywhere along a run.
        if self.amplitude == 0.0 || squared > self.radius * self.radius * (1.0 + 1e-9) {
            return SVector::zeros();
        }
        SVector::from(ambient_lanes(&p.data.0[0], self.amplitude, self.radius, &self.toward.data.0[0]))
    }
}
