//! The product of two synergistic families: on M1 × M2 ⊂ R^(N1 + N2), with p = (p1, p2),
//! V_(q1, q2)(p1, p2) = V1_q1(p1) + V2_q2(p2) over the |Q1| |Q2| pairs of modes, and the single
//! potential W = W1 + W2 (Definition 6 for both factors, eq. (19) for μ).
//!
//! Why it is synergistic, with gap min(Δ1*, Δ2*): a critical point (c1, c2) of V_(q1, q2) has c1
//! critical for V1_q1 and c2 for V2_q2, since the gradient splits into the factors' gradients. The
//! minimum over pairs splits too, so μ((c1, c2), (q1, q2)) = μ1(c1, q1) + μ2(c2, q2). Away from the
//! target one factor, say c1, is not its target, so μ >= μ1(c1, q1) >= Δ1* (μ2 >= 0). When every
//! V2_q shares the minimum value at p2* (μ2(p2*, q2) = 0, as for the paper's families), the point
//! (c1, p2*) attains it, so Δ* = min(Δ1*, Δ2*) exactly. `tests` checks it numerically with
//! [`verify`](super::verify).

use nalgebra::{RealField, SVector};

use super::PotentialFamily;
use crate::math::manifold::product::split;

/// {V1_q1 + V2_q2} on M1 × M2; mode q ∈ 1..=|Q1| |Q2| stands for the pair
/// (q1, q2) = ((q - 1) / |Q2| + 1, (q - 1) % |Q2| + 1), see [`ProductFamily::modes_of`].
///
/// ```
/// use nalgebra::{Vector2, Vector4};
/// use synseek_core::math::synergy::{CircleFamily, PotentialFamily, ProductFamily};
///
/// // Two joint angles on the torus T² ⊂ R^4, each with the circle family of eq. (22).
/// let joint = CircleFamily { target: Vector2::new(1.0, 0.0) };
/// let arm = ProductFamily::<_, _, 2, 2>::new(joint, joint);
/// assert_eq!(PotentialFamily::<4>::modes(&arm), 4);
/// assert_eq!(arm.modes_of(3), (2, 1));
/// let p = Vector4::new(0.0, 1.0, -1.0, 0.0);
/// let v = PotentialFamily::<4>::v_q(&arm, &p, 3);
/// assert_eq!(v, joint.v_q(&Vector2::new(0.0, 1.0), 2) + joint.v_q(&Vector2::new(-1.0, 0.0), 1));
/// assert_eq!(PotentialFamily::<4>::w(&arm, &p), 1.0 + 2.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProductFamily<F1, F2, const N1: usize, const N2: usize> {
    /// {V1_q1} on M1 ⊂ R^N1.
    pub first: F1,
    /// {V2_q2} on M2 ⊂ R^N2.
    pub second: F2,
}

impl<F1: PotentialFamily<N1>, F2: PotentialFamily<N2>, const N1: usize, const N2: usize> ProductFamily<F1, F2, N1, N2> {
    /// The product family of `first` and `second`.
    pub fn new(first: F1, second: F2) -> Self {
        ProductFamily { first, second }
    }

    /// The pair (q1, q2) that mode q stands for, both 1-based.
    pub fn modes_of(&self, q: usize) -> (usize, usize) {
        let m2 = self.second.modes();
        ((q - 1) / m2 + 1, (q - 1) % m2 + 1)
    }

    /// The mode q that stands for (q1, q2).
    pub fn mode(&self, q1: usize, q2: usize) -> usize {
        (q1 - 1) * self.second.modes() + q2
    }
}

impl<F1, F2, const N1: usize, const N2: usize, const N: usize> PotentialFamily<N> for ProductFamily<F1, F2, N1, N2>
where
    F1: PotentialFamily<N1>,
    F2: PotentialFamily<N2>,
{
    /// |Q1| |Q2|.
    fn modes(&self) -> usize {
        self.first.modes() * self.second.modes()
    }

    /// V_(q1, q2)(p) = V1_q1(p1) + V2_q2(p2).
    #[inline]
    fn v_q<T: RealField + Copy>(&self, p: &SVector<T, N>, q: usize) -> T {
        let (q1, q2) = self.modes_of(q);
        let (p1, p2) = split::<T, N1, N2, N>(p);
        self.first.v_q(&p1, q1) + self.second.v_q(&p2, q2)
    }

    /// W(p) = W1(p1) + W2(p2).
    #[inline]
    fn w<T: RealField + Copy>(&self, p: &SVector<T, N>) -> T {
        let (p1, p2) = split::<T, N1, N2, N>(p);
        self.first.w(&p1) + self.second.w(&p2)
    }

    /// The δ both factors allow: (max of the lower ends, min of the upper ends), since
    /// Δ* = min(Δ1*, Δ2*).
    fn delta_range(&self) -> (f64, f64) {
        let ((a1, b1), (a2, b2)) = (self.first.delta_range(), self.second.delta_range());
        (a1.max(a2), b1.min(b2))
    }
}
