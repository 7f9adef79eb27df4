//! δ-gap synergistic families of potential functions {V_q}, q ∈ Q = {1, ..., N} (Definition 6), the
//! synergy gap μ and the q-logic of eq. (19): flow while μ(p, q) <= δ, jump to q⁺ ∈ argmin V_q(p)
//! when μ(p, q) >= δ.
//!
//! Families are written once over a generic real scalar so that the same formula gives values
//! (`f64`) and exact gradients (num-dual's forward-mode dual numbers): no hand-derived gradient
//! can drift from its potential.

mod circle;
mod rotation;
mod sphere;

pub use circle::CircleFamily;
pub use rotation::RotationFamily;
pub use sphere::SphereFamily;

use nalgebra::{RealField, SVector};
use num_dual::DualSVec64;

/// A synergistic family {V_q} on a manifold in R^N, together with the single potential W it is
/// built from (used by the non-hybrid baseline). Modes are numbered 1..=modes, as in the paper.
pub trait PotentialFamily<const N: usize>: Sync {
    /// |Q|, the number of logic modes.
    fn modes(&self) -> usize {
        2
    }

    /// V_q(p), extended to a neighbourhood of M in R^N by the same formula.
    fn v_q<T: RealField + Copy>(&self, p: &SVector<T, N>, q: usize) -> T;

    /// The single potential W(p) (no synergy), e.g. W(p) = 1 - <p*, p>.
    fn w<T: RealField + Copy>(&self, p: &SVector<T, N>) -> T;

    /// The open interval of δ for which the family is δ-gap synergistic (Definition 6, item 4).
    fn delta_range(&self) -> (f64, f64);
}

/// Converts an `f64` constant into the generic scalar.
pub(crate) fn c<T: RealField + Copy>(x: f64) -> T {
    nalgebra::convert(x)
}

/// μ(p, q) = V_q(p) - min_q' V_q'(p), eq. (19).
pub fn mu<const N: usize, F: PotentialFamily<N>>(f: &F, p: &SVector<f64, N>, q: usize) -> f64 {
    let vq = f.v_q(p, q);
    vq - min_value(f, p)
}

/// min_q V_q(p).
pub fn min_value<const N: usize, F: PotentialFamily<N>>(f: &F, p: &SVector<f64, N>) -> f64 {
    (1..=f.modes()).map(|q| f.v_q(p, q)).fold(f64::INFINITY, f64::min)
}

/// The jump map of the q-logic, q⁺ ∈ argmin_q V_q(p); ties go to the smallest q.
pub fn best_mode<const N: usize, F: PotentialFamily<N>>(f: &F, p: &SVector<f64, N>) -> usize {
    let mut best = (1, f.v_q(p, 1));
    for q in 2..=f.modes() {
        let v = f.v_q(p, q);
        if v < best.1 {
            best = (q, v);
        }
    }
    best.0
}

/// The ambient gradient ∇V_q(p) by forward-mode automatic differentiation.
pub fn grad_v_q<const N: usize, F: PotentialFamily<N>>(
    f: &F,
    p: &SVector<f64, N>,
    q: usize,
) -> SVector<f64, N> {
    num_dual::gradient(|x: SVector<DualSVec64<N>, N>| f.v_q(&x, q), p).1
}

/// The ambient gradient ∇W(p).
pub fn grad_w<const N: usize, F: PotentialFamily<N>>(f: &F, p: &SVector<f64, N>) -> SVector<f64, N> {
    num_dual::gradient(|x: SVector<DualSVec64<N>, N>| f.w(&x), p).1
}

#[cfg(test)]
pub(crate) mod checks {
    //! Checks shared by every family's tests: gradients against central differences.
    use super::*;

    /// Largest difference between the AD gradient and a central difference of V_q, along the
    /// tangent directions given, at `p`.
    pub fn gradient_error<const N: usize, F: PotentialFamily<N>>(
        f: &F,
        p: &SVector<f64, N>,
        q: usize,
        directions: &[SVector<f64, N>],
    ) -> f64 {
        let g = grad_v_q(f, p, q);
        let h = 1e-6;
        directions
            .iter()
            .map(|d| {
                let fd = (f.v_q(&(p + d * h), q) - f.v_q(&(p - d * h), q)) / (2.0 * h);
                (fd - g.dot(d)).abs()
            })
            .fold(0.0, f64::max)
    }
}
