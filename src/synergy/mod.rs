//! δ-gap synergistic families of potential functions {V_q}, q ∈ Q = {1, ..., N} (Definition 6), the
//! synergy gap μ and the q-logic of eq. (19): flow while μ(p, q) <= δ, jump to q⁺ ∈ argmin V_q(p)
//! when μ(p, q) >= δ.
//!
//! Families are written once over a generic real scalar so that the same formula gives values
//! (`f64`) and exact gradients (num-dual's forward-mode dual numbers): no hand-derived gradient
//! can drift from its potential.

mod circle;
mod cylinder;
mod rotation;
mod sphere;

pub use circle::CircleFamily;
pub use cylinder::CylinderFamily;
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
    // One evaluation per mode (this runs at every solver step).
    let (mut vq, mut min) = (f64::NAN, f64::INFINITY);
    for m in 1..=f.modes() {
        let v = f.v_q(p, m);
        if m == q {
            vq = v;
        }
        min = min.min(v);
    }
    vq - min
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

    /// Finds a critical point of V_q on M by Newton's method on the tangential gradient, from `p0`.
    /// `basis(p)` gives an orthonormal basis of T_pM and `retract` maps back onto M. Newton's
    /// method converges to minima, saddles and maxima alike, which is what Definition 6 needs.
    pub fn newton_critical<const N: usize, F: PotentialFamily<N>>(
        f: &F,
        q: usize,
        p0: &SVector<f64, N>,
        basis: &dyn Fn(&SVector<f64, N>) -> Vec<SVector<f64, N>>,
        retract: &dyn Fn(&SVector<f64, N>) -> SVector<f64, N>,
    ) -> Option<SVector<f64, N>> {
        let mut p = *p0;
        for _ in 0..60 {
            let e = basis(&p);
            let m = e.len();
            let at = |c: &nalgebra::DVector<f64>| {
                let x = retract(&(p + e.iter().zip(c.iter()).fold(SVector::zeros(), |a, (ek, ck)| a + ek * *ck)));
                let g = grad_v_q(f, &x, q);
                // The tangential gradient at x, in the basis at p (close to T_x near p).
                let ex = basis(&x);
                let gt = ex.iter().fold(SVector::<f64, N>::zeros(), |a, ek| a + ek * g.dot(ek));
                nalgebra::DVector::from_iterator(m, e.iter().map(|ek| gt.dot(ek)))
            };
            let zero = nalgebra::DVector::zeros(m);
            let g0 = at(&zero);
            if g0.norm() < 1e-11 {
                return Some(p);
            }
            let h = 1e-6;
            let mut jac = nalgebra::DMatrix::zeros(m, m);
            for k in 0..m {
                let mut c = zero.clone();
                c[k] = h;
                let plus = at(&c);
                c[k] = -h;
                let minus = at(&c);
                jac.set_column(k, &((plus - minus) / (2.0 * h)));
            }
            let step = jac.lu().solve(&(-g0))?;
            let scale = (0.3 / step.norm()).min(1.0);
            let step = step * scale;
            p = retract(&(p + e.iter().zip(step.iter()).fold(SVector::zeros(), |a, (ek, ck)| a + ek * *ck)));
        }
        None
    }

    /// Δ* of Definition 6 (item 4): the smallest μ(p, q) over the critical points p ≠ p* of each
    /// V_q found by Newton from `starts`. (The paper's display writes max over q̃; Mayhew's
    /// definition and μ of eq. (19) use min_q̃, which is what is computed.) Returns (Δ*, how many
    /// distinct critical points other than p* were found).
    pub fn synergy_gap<const N: usize, F: PotentialFamily<N>>(
        f: &F,
        target: &SVector<f64, N>,
        starts: &[SVector<f64, N>],
        basis: &dyn Fn(&SVector<f64, N>) -> Vec<SVector<f64, N>>,
        retract: &dyn Fn(&SVector<f64, N>) -> SVector<f64, N>,
    ) -> (f64, usize) {
        let mut found: Vec<(usize, SVector<f64, N>)> = Vec::new();
        let mut gap = f64::INFINITY;
        for q in 1..=f.modes() {
            for s in starts {
                let Some(p) = newton_critical(f, q, s, basis, retract) else { continue };
                if (p - target).norm() < 1e-6 || found.iter().any(|(qq, x)| *qq == q && (x - p).norm() < 1e-6) {
                    continue;
                }
                gap = gap.min(mu(f, &p, q));
                found.push((q, p));
            }
        }
        (gap, found.len())
    }
}
