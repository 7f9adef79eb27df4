//! The unit sphere S^{N-1} = {p ∈ R^N : |p| = 1}: the circle S1 (N = 2) of Section 4.1 and the
//! sphere S2 (N = 3) of Section 4.3.

use nalgebra::{RealField, SVector, Vector2};

use super::Manifold;
use crate::math::lanes::{Real, build, dot};

/// exp(a S) p on R², with S = [[0, 1], [-1, 0]] (NOTES conventions), given (cos a, sin a): the
/// rotation of S1 that the circle's family (22) and the oscillators of (11b) are written with.
pub fn exp_as<T: RealField + Copy>((c, s): (T, T), p: &SVector<T, 2>) -> SVector<T, 2> {
    Vector2::new(c * p[0] + s * p[1], -s * p[0] + c * p[1])
}

/// [`exp_as`] in lanes (or for one value), operation for operation: (c p1 + s p2, -s p1 + c p2).
#[inline(always)]
pub fn exp_as_lanes<R: Real>(c: R, s: R, p: &[R; 2]) -> [R; 2] {
    [c * p[0] + s * p[1], -s * p[0] + c * p[1]]
}

/// S^{N-1}, with T_pS = {v : <v, p> = 0}.
#[derive(Debug, Clone, Copy, Default)]
pub struct UnitSphere;

impl UnitSphere {
    /// `project_tangent` in lanes (operation for operation).
    #[inline(always)]
    pub fn project_tangent_lanes<R: Real, const N: usize>(p: &[R; N], v: &[R; N]) -> [R; N] {
        let d = dot(p, v);
        build(d, |n| v[n] - p[n] * d)
    }

    /// `retract` in lanes: p / |p|.
    #[inline(always)]
    pub fn retract_lanes<R: Real, const N: usize>(p: &[R; N]) -> [R; N] {
        let norm = dot(p, p).sqrt();
        build(norm, |n| p[n] / norm)
    }
}

impl<const N: usize> Manifold<N> for UnitSphere {
    /// v - <p, v> p ([`UnitSphere::project_tangent_lanes`]).
    fn project_tangent(&self, p: &SVector<f64, N>, v: &SVector<f64, N>) -> SVector<f64, N> {
        SVector::from(Self::project_tangent_lanes(&p.data.0[0], &v.data.0[0]))
    }

    /// p / |p| ([`UnitSphere::retract_lanes`]).
    fn retract(&self, p: &SVector<f64, N>) -> SVector<f64, N> {
        SVector::from(Self::retract_lanes(&p.data.0[0]))
    }
}
