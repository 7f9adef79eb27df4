//! The manifolds of the vehicles (Sections 4.2 and 4.5): R × S1 ⊂ R^3, with p = (ρ, ϑ_1, ϑ_2) the
//! image of the plane outside the obstacle's bounding ball under φ of eq. (24), and
//! R × S1 × S1 ⊂ R^5 for the nonholonomic vehicle, p = (μ, ψ) with its heading ψ ∈ S1. Both are
//! R × (S1)^k ⊂ R^{1+2k}: coordinate 0 is the line, each following pair a unit circle.

use nalgebra::SVector;

use super::Manifold;
use crate::math::lanes::{Real, dot};

/// R × (S1)^k in R^N, N = 1 + 2k (N = 3: R × S1; N = 5: R × S1 × S1).
#[derive(Debug, Clone, Copy, Default)]
pub struct Cylinder;

impl<const N: usize> Manifold<N> for Cylinder {
    /// T_p = R × T_ϑS1 × ...: the line's component is kept, each circle's loses its radial part.
    fn project_tangent(&self, p: &SVector<f64, N>, v: &SVector<f64, N>) -> SVector<f64, N> {
        debug_assert!(N % 2 == 1, "R x (S1)^k lives in an odd dimension, got {N}");
        let mut out = *v;
        for k in (1..N).step_by(2) {
            let (a, b) = (p[k], p[k + 1]);
            let n2 = a * a + b * b;
            let radial = (v[k] * a + v[k + 1] * b) / n2;
            out[k] -= radial * a;
            out[k + 1] -= radial * b;
        }
        out
    }

    /// Normalises each circle's pair; the line's coordinate is free.
    fn retract(&self, p: &SVector<f64, N>) -> SVector<f64, N> {
        SVector::from(Cylinder::retract_lanes(&p.data.0[0]))
    }
}

impl Cylinder {
    /// The retraction in lanes (or for one value), each circle's pair divided by its norm
    /// sqrt(a² + b²): what [`Manifold::retract`] computes, written once for both.
    #[inline(always)]
    pub fn retract_lanes<R: Real, const N: usize>(p: &[R; N]) -> [R; N] {
        let mut out = *p;
        let mut k = 1;
        while k + 1 < N {
            let pair = [p[k], p[k + 1]];
            let n = dot(&pair, &pair).sqrt();
            out[k] = p[k] / n;
            out[k + 1] = p[k + 1] / n;
            k += 2;
        }
        out
    }
}
