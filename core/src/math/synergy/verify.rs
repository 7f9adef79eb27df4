//! Checking that a family is δ-gap synergistic (Definition 6): its critical points on M, found by
//! Newton's method on the tangential gradient from many starts, and Δ*, the smallest synergy gap
//! μ(p, q) = V_q(p) - min_q' V_q'(p) (eq. (19)) over the critical points p ≠ p* of every V_q. The
//! family is δ-gap synergistic for every δ in (0, Δ*) (item 4), given items 1-3 (V_q positive
//! definite with respect to p*, compact sublevel sets, p* an isolated critical point).
//!
//! The paper's display of Δ* writes max over q̃ where Mayhew's definition, and μ of eq. (19), use
//! min over q̃: what is computed here is the latter, the gap the q-logic acts on.
//!
//! Newton's method converges to minima, saddles and maxima alike, which is what item 4 needs; it
//! finds the critical points its starts lead to, so a check is as good as its starts (a grid
//! fine enough for the family's features).

use nalgebra::{DMatrix, DVector, SVector};

use super::{PotentialFamily, grad_v_q, mu};
use crate::math::manifold::Manifold;

/// A critical point of one V_q and its synergy gap there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CriticalPoint<const N: usize> {
    /// The mode q whose V_q is critical at `p`.
    pub q: usize,
    /// The point of M.
    pub p: SVector<f64, N>,
    /// μ(p, q) = V_q(p) - min_q' V_q'(p).
    pub mu: f64,
}

/// What a search found: Δ* and the critical points other than p* it was computed from.
#[derive(Debug, Clone, PartialEq)]
pub struct SynergyGap<const N: usize> {
    /// Δ* = min μ(p, q) over the critical points found (+∞ if none was found).
    pub delta_star: f64,
    /// Every distinct critical point p ≠ p* of every V_q found, with its μ.
    pub points: Vec<CriticalPoint<N>>,
}

impl<const N: usize> SynergyGap<N> {
    /// Whether the family is δ-gap synergistic for this δ by what was found: 0 < δ < Δ*.
    pub fn allows(&self, delta: f64) -> bool {
        delta > 0.0 && delta < self.delta_star
    }
}

/// An orthonormal basis of T_pM: the coordinate axes projected onto T_pM, orthonormalised
/// (Gram-Schmidt), the ones that add nothing dropped. It needs only `project_tangent`.
pub fn tangent_basis<const N: usize, M: Manifold<N>>(m: &M, p: &SVector<f64, N>) -> Vec<SVector<f64, N>> {
    let mut basis: Vec<SVector<f64, N>> = Vec::new();
    for i in 0..N {
        let mut axis = SVector::<f64, N>::zeros();
        axis[i] = 1.0;
        let mut v = m.project_tangent(p, &axis);
        for e in &basis {
            v -= e * e.dot(&v);
        }
        // A projected unit axis has norm <= 1; what is left after removing the basis so far is
        // either of order 1/sqrt(N) for at least one new direction or rounding noise.
        let n = v.norm();
        if n > 1e-6 {
            basis.push(v / n);
        }
    }
    basis
}

/// Largest difference between the gradient of V_q (automatic differentiation) and a central
/// difference of V_q along each of `directions`, at `p`: a check of a family's formula.
pub fn gradient_error<const N: usize, F: PotentialFamily<N>>(f: &F, p: &SVector<f64, N>, q: usize, directions: &[SVector<f64, N>]) -> f64 {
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

/// A critical point of V_q on M by Newton's method on the tangential gradient, from `p0`, with
/// `basis(p)` an orthonormal basis of T_pM and `retract` the map back onto M; `None` if Newton
/// does not converge in 60 steps (steps are capped at 0.3).
pub fn newton_critical<const N: usize, F: PotentialFamily<N>>(
    f: &F,
    q: usize,
    p0: &SVector<f64, N>,
    basis: &dyn Fn(&SVector<f64, N>) -> Vec<SVector<f64, N>>,
    retract: &dyn Fn(&SVector<f64, N>) -> SVector<f64, N>,
) -> Option<SVector<f64, N>> {
    let along = |p: &SVector<f64, N>, e: &[SVector<f64, N>], c: &DVector<f64>| retract(&(p + e.iter().zip(c.iter()).fold(SVector::zeros(), |a, (ek, ck)| a + ek * *ck)));
    let mut p = *p0;
    for _ in 0..60 {
        let e = basis(&p);
        let m = e.len();
        let at = |c: &DVector<f64>| {
            let x = along(&p, &e, c);
            let g = grad_v_q(f, &x, q);
            // The tangential gradient at x, in the basis at p (close to T_x near p).
            let gt = basis(&x).iter().fold(SVector::<f64, N>::zeros(), |a, ek| a + ek * g.dot(ek));
            DVector::from_iterator(m, e.iter().map(|ek| gt.dot(ek)))
        };
        let zero = DVector::zeros(m);
        let g0 = at(&zero);
        if g0.norm() < 1e-11 {
            return Some(p);
        }
        let h = 1e-6;
        let mut jac = DMatrix::zeros(m, m);
        for k in 0..m {
            let mut c = zero.clone();
            c[k] = h;
            let plus = at(&c);
            c[k] = -h;
            let minus = at(&c);
            jac.set_column(k, &((plus - minus) / (2.0 * h)));
        }
        let step = jac.lu().solve(&(-g0))?;
        let step = &step * (0.3 / step.norm()).min(1.0);
        p = along(&p, &e, &step);
    }
    None
}

/// Δ* of Definition 6 (item 4) from the critical points p ≠ p* of each V_q that Newton finds from
/// `starts`, with a tangent basis and a retraction given as functions.
pub fn synergy_gap<const N: usize, F: PotentialFamily<N>>(
    f: &F,
    target: &SVector<f64, N>,
    starts: &[SVector<f64, N>],
    basis: &dyn Fn(&SVector<f64, N>) -> Vec<SVector<f64, N>>,
    retract: &dyn Fn(&SVector<f64, N>) -> SVector<f64, N>,
) -> SynergyGap<N> {
    let mut points: Vec<CriticalPoint<N>> = Vec::new();
    for q in 1..=f.modes() {
        for s in starts {
            let Some(p) = newton_critical(f, q, s, basis, retract) else { continue };
            if (p - target).norm() < 1e-6 || points.iter().any(|c| c.q == q && (c.p - p).norm() < 1e-6) {
                continue;
            }
            points.push(CriticalPoint { q, p, mu: mu(f, &p, q) });
        }
    }
    let delta_star = points.iter().map(|c| c.mu).fold(f64::INFINITY, f64::min);
    SynergyGap { delta_star, points }
}

/// [`synergy_gap`] on a [`Manifold`]: its own retraction, and the basis of [`tangent_basis`].
///
/// ```
/// use nalgebra::Vector2;
/// use synseek_core::math::manifold::UnitSphere;
/// use synseek_core::math::synergy::{CircleFamily, verify};
///
/// let family = CircleFamily { target: Vector2::new(0.0, 1.0) };
/// let starts: Vec<Vector2<f64>> =
///     (0..64).map(|k| { let a = 0.05 + k as f64 * 0.098; Vector2::new(a.cos(), a.sin()) }).collect();
/// let gap = verify::synergy_gap_on(&family, &UnitSphere, &family.target, &starts);
/// assert!(gap.points.len() >= 2);
/// assert!(gap.allows(0.25), "the paper's δ = 1/4 is below Δ* = {}", gap.delta_star);
/// ```
pub fn synergy_gap_on<const N: usize, F: PotentialFamily<N>, M: Manifold<N>>(f: &F, m: &M, target: &SVector<f64, N>, starts: &[SVector<f64, N>]) -> SynergyGap<N> {
    synergy_gap(f, target, starts, &|p| tangent_basis(m, p), &|p| m.retract(p))
}
