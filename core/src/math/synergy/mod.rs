//! δ-gap synergistic families of potential functions {V_q}, q ∈ Q = {1, ..., N} (Definition 6), the
//! synergy gap μ and the q-logic of eq. (19): flow while μ(p, q) <= δ, jump to q⁺ ∈ argmin V_q(p)
//! when μ(p, q) >= δ.
//!
//! Families are written once over a generic real scalar so that the same formula gives values
//! (`f64`) and exact gradients (num-dual's forward-mode dual numbers): no hand-derived gradient
//! can drift from its potential.

mod circle;
mod cylinder;
mod product;
mod rotation;
mod sphere;
pub mod verify;

pub use circle::CircleFamily;
pub use cylinder::CylinderFamily;
pub use product::ProductFamily;
pub use rotation::{RotationFamily, exp_hat};
pub use sphere::{SphereFamily, rodrigues, rodrigues_sin_cos};

use nalgebra::{RealField, SVector};
use num_dual::DualSVec64;

/// A synergistic family {V_q} on a manifold in R^N, together with the single potential W it is
/// built from (used by the non-hybrid baseline). Modes are numbered 1..=modes, as in the paper.
///
/// The potentials are written once over a generic real scalar `T`, so that the same formula
/// gives values (`f64`) and exact gradients ([`grad_v_q`], forward-mode dual numbers).
///
/// # Example
///
/// A family of one's own on S1 with target p* = (1, 0): W(p) = 1 - p_1, tilted both ways,
/// V_q(p) = W(p) (1 ± k p_2). The maximum of W at (-1, 0) is not critical for either V_q, and each
/// V_q's own maximum is where the other is lower: the q-logic can leave it. [`verify`] finds Δ*.
///
/// ```
/// use synseek_core::nalgebra::{RealField, SVector, Vector2};
/// use synseek_core::math::manifold::UnitSphere;
/// use synseek_core::math::synergy::{PotentialFamily, best_mode, grad_v_q, mu, verify};
///
/// struct Tilted { k: f64 }
/// impl PotentialFamily<2> for Tilted {
///     fn v_q<T: RealField + Copy>(&self, p: &SVector<T, 2>, q: usize) -> T {
///         let k: T = synseek_core::math::synergy::c(if q == 1 { self.k } else { -self.k });
///         self.w(p) * (T::one() + k * p[1])
///     }
///     fn w<T: RealField + Copy>(&self, p: &SVector<T, 2>) -> T {
///         T::one() - p[0]
///     }
///     fn delta_range(&self) -> (f64, f64) {
///         (0.0, 0.4) // below the Δ* that `verify` finds
///     }
/// }
///
/// let f = Tilted { k: 0.5 };
/// let p = Vector2::new(-0.6, 0.8);
/// assert!((f.v_q(&p, 1) - 1.6 * 1.4f64).abs() < 1e-15);
/// assert_eq!(best_mode(&f, &p), 2);
/// assert!((mu(&f, &p, 1) - (1.6 * 1.4 - 1.6 * 0.6f64)).abs() < 1e-15);
/// // ∇V_2 = (-(1 - k p_2), -k W(p)).
/// assert!((grad_v_q(&f, &p, 2) - Vector2::new(-0.6, -0.8)).norm() < 1e-15);
/// let starts: Vec<_> = (0..32).map(|i| { let a = 0.1 + 0.196 * i as f64; Vector2::new(a.cos(), a.sin()) }).collect();
/// let gap = verify::synergy_gap_on(&f, &UnitSphere, &Vector2::new(1.0, 0.0), &starts);
/// assert!(gap.allows(f.delta_range().1), "Δ* = {}", gap.delta_star);
/// ```
pub trait PotentialFamily<const N: usize>: Sync {
    /// |Q|, the number of logic modes.
    fn modes(&self) -> usize {
        2
    }

    /// V_q(p), extended to a neighbourhood of M in R^N by the same formula.
    fn v_q<T: RealField + Copy>(&self, p: &SVector<T, N>, q: usize) -> T;

    /// V_q(p) as a run evaluates it (the law's measurement, μ, the reset q⁺): `v_q` by default. A
    /// family whose runs can be stepped in SIMD lanes (`simulation::lanes`) overrides it with its
    /// lane formula, whose sine is `lanes::trig::sin_cos` rather than the math library's, so that
    /// a run in a lane and the same run alone agree bit for bit; `v_q` stays the formula for
    /// gradients and pictures (the two differ by an ulp or so).
    fn value(&self, p: &SVector<f64, N>, q: usize) -> f64 {
        self.v_q(p, q)
    }

    /// V_q(p) and min_q' V_q'(p) together (what μ of eq. (19) needs, at every solver step), as
    /// `value` gives them. By default every V_q' once; a family whose potentials share work
    /// overrides it (the circle's two rotations by ±W/2 share one sine and cosine).
    fn value_and_min(&self, p: &SVector<f64, N>, q: usize) -> (f64, f64) {
        value_and_min_by_mode(self, p, q)
    }

    /// The ambient gradient ∇V_q(p) (what the averaged and model-based laws follow): by
    /// forward-mode automatic differentiation of `v_q` ([`grad_v_q_dual`]) unless a family has
    /// a closed form (SO(3)'s: its averaged run took 5.5 ms with it, 67 ms with dual numbers).
    #[inline]
    fn gradient(&self, p: &SVector<f64, N>, q: usize) -> SVector<f64, N>
    where
        Self: Sized,
    {
        grad_v_q_dual(self, p, q)
    }

    /// The single potential W(p) (no synergy), e.g. W(p) = 1 - <p*, p>.
    fn w<T: RealField + Copy>(&self, p: &SVector<T, N>) -> T;

    /// W(p) as a run evaluates it (the non-hybrid law's measurement): `w` by default, a lane
    /// formula where the family has one (as `value` is for V_q).
    fn w_value(&self, p: &SVector<f64, N>) -> f64 {
        self.w(p)
    }

    /// The open interval of δ for which the family is δ-gap synergistic (Definition 6, item 4).
    fn delta_range(&self) -> (f64, f64);
}

/// Converts an `f64` constant into the generic scalar.
pub fn c<T: RealField + Copy>(x: f64) -> T {
    nalgebra::convert(x)
}

/// V_q(p) and min_q' V_q'(p) from every V_q' once, by `value` (the default of
/// [`PotentialFamily::value_and_min`], for a family that overrides it only for some forms).
pub fn value_and_min_by_mode<const N: usize, F: PotentialFamily<N> + ?Sized>(f: &F, p: &SVector<f64, N>, q: usize) -> (f64, f64) {
    let (mut vq, mut min) = (f64::NAN, f64::INFINITY);
    for m in 1..=f.modes() {
        let v = f.value(p, m);
        if m == q {
            vq = v;
        }
        min = min.min(v);
    }
    (vq, min)
}

/// μ(p, q) = V_q(p) - min_q' V_q'(p), eq. (19).
pub fn mu<const N: usize, F: PotentialFamily<N>>(f: &F, p: &SVector<f64, N>, q: usize) -> f64 {
    let (vq, min) = f.value_and_min(p, q);
    vq - min
}

/// min_q V_q(p).
pub fn min_value<const N: usize, F: PotentialFamily<N>>(f: &F, p: &SVector<f64, N>) -> f64 {
    (1..=f.modes()).map(|q| f.value(p, q)).fold(f64::INFINITY, f64::min)
}

/// The jump map of the q-logic, q⁺ ∈ argmin_q V_q(p); ties go to the smallest q.
pub fn best_mode<const N: usize, F: PotentialFamily<N>>(f: &F, p: &SVector<f64, N>) -> usize {
    let mut best = (1, f.value(p, 1));
    for q in 2..=f.modes() {
        let v = f.value(p, q);
        if v < best.1 {
            best = (q, v);
        }
    }
    best.0
}

/// The ambient gradient ∇V_q(p), as the family computes it ([`PotentialFamily::gradient`]).
pub fn grad_v_q<const N: usize, F: PotentialFamily<N>>(f: &F, p: &SVector<f64, N>, q: usize) -> SVector<f64, N> {
    f.gradient(p, q)
}

/// The ambient gradient ∇V_q(p) by forward-mode automatic differentiation of `v_q`.
#[inline]
pub fn grad_v_q_dual<const N: usize, F: PotentialFamily<N>>(f: &F, p: &SVector<f64, N>, q: usize) -> SVector<f64, N> {
    num_dual::gradient(|x: SVector<DualSVec64<N>, N>| f.v_q(&x, q), p).1
}

/// The ambient gradient ∇W(p).
#[inline]
pub fn grad_w<const N: usize, F: PotentialFamily<N>>(f: &F, p: &SVector<f64, N>) -> SVector<f64, N> {
    num_dual::gradient(|x: SVector<DualSVec64<N>, N>| f.w(&x), p).1
}
