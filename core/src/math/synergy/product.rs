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

#[cfg(test)]
mod tests {
    use std::f64::consts::PI;

    use nalgebra::{Vector2, Vector4};

    use super::*;
    use crate::math::manifold::{Product, UnitSphere};
    use crate::math::synergy::verify::{gradient_error, synergy_gap_on, tangent_basis};
    use crate::math::synergy::{CircleFamily, best_mode, mu};

    fn at(a: f64) -> Vector2<f64> {
        Vector2::new(a.cos(), a.sin())
    }

    fn torus_point(a1: f64, a2: f64) -> Vector4<f64> {
        Vector4::new(a1.cos(), a1.sin(), a2.cos(), a2.sin())
    }

    /// k V_q: the same critical points, k times the gap.
    #[derive(Clone, Copy)]
    struct Scaled(CircleFamily, f64);
    impl PotentialFamily<2> for Scaled {
        #[inline]
        fn v_q<T: RealField + Copy>(&self, p: &SVector<T, 2>, q: usize) -> T {
            self.0.v_q(p, q) * crate::math::synergy::c::<T>(self.1)
        }
        #[inline]
        fn w<T: RealField + Copy>(&self, p: &SVector<T, 2>) -> T {
            self.0.w(p) * crate::math::synergy::c::<T>(self.1)
        }
        fn delta_range(&self) -> (f64, f64) {
            (0.0, self.1)
        }
    }

    /// Two different families on S1 (other targets, and one scaled by 0.6), so that the factors'
    /// Δ* and critical points are not copies of each other and the minimum is a real choice.
    fn factors() -> (CircleFamily, Scaled) {
        (CircleFamily { target: at(0.0) }, Scaled(CircleFamily { target: at(2.0) }, 0.6))
    }

    const TORUS: Product<UnitSphere, UnitSphere, 2, 2> = Product { first: UnitSphere, second: UnitSphere };

    /// Δ* of the product, found by Newton from a grid on T² with no knowledge of the factors, is
    /// min(Δ1*, Δ2*) of the factors found the same way on S1; and every critical point of the
    /// product has a non-target factor critical for its own mode with μ = μ1 + μ2.
    #[test]
    fn the_product_is_synergistic_with_the_smaller_gap_of_its_factors() {
        let (f1, f2) = factors();
        let circle_starts: Vec<Vector2<f64>> = (0..48).map(|k| at(0.05 + 2.0 * PI * k as f64 / 48.0)).collect();
        let g1 = synergy_gap_on(&f1, &UnitSphere, &f1.target, &circle_starts);
        let g2 = synergy_gap_on(&f2, &UnitSphere, &f2.0.target, &circle_starts);
        assert!((g2.delta_star - 0.6 * g1.delta_star).abs() < 1e-9, "scaling V scales Δ*: {} vs {}", g2.delta_star, g1.delta_star);
        assert!(g1.points.len() >= 2 && g2.points.len() >= 2, "{} {}", g1.points.len(), g2.points.len());

        let product = ProductFamily::<_, _, 2, 2>::new(f1, f2);
        let target = torus_point(0.0, 2.0);
        let n = 16;
        let starts: Vec<Vector4<f64>> = (0..n * n).map(|k| torus_point(0.05 + 2.0 * PI * (k / n) as f64 / n as f64, 0.05 + 2.0 * PI * (k % n) as f64 / n as f64)).collect();
        let g = synergy_gap_on(&product, &TORUS, &target, &starts);
        let expected = g1.delta_star.min(g2.delta_star);
        eprintln!("Δ1* = {}, Δ2* = {}, product Δ* = {} from {} critical points", g1.delta_star, g2.delta_star, g.delta_star, g.points.len());
        assert!((g.delta_star - expected).abs() < 1e-9, "Δ* = {} vs min(Δ1*, Δ2*) = min({}, {})", g.delta_star, g1.delta_star, g2.delta_star);

        // The critical points of each V_(q1, q2) are the pairs of the factors' critical points
        // (their own and the target): count them, and check μ = μ1 + μ2 at each.
        let crit = |target: Vector2<f64>, gap: &crate::math::synergy::verify::SynergyGap<2>, q: usize| -> Vec<Vector2<f64>> {
            std::iter::once(target).chain(gap.points.iter().filter(|c| c.q == q).map(|c| c.p)).collect()
        };
        for q in 1..=4 {
            let (q1, q2) = product.modes_of(q);
            let (c1, c2) = (crit(f1.target, &g1, q1), crit(f2.0.target, &g2, q2));
            let found: Vec<_> = g.points.iter().filter(|c| c.q == q).collect();
            assert_eq!(found.len(), c1.len() * c2.len() - 1, "mode {q}: critical points of the product");
            for c in found {
                let (p1, p2) = split::<f64, 2, 2, 4>(&c.p);
                assert!(c1.iter().any(|x| (x - p1).norm() < 1e-6) && c2.iter().any(|x| (x - p2).norm() < 1e-6), "{:?}", c.p);
                assert!((c.mu - (mu(&f1, &p1, q1) + mu(&f2, &p2, q2))).abs() < 1e-12);
                assert!(c.mu >= expected - 1e-12);
            }
        }
        assert!(g.allows(0.25) && PotentialFamily::<4>::delta_range(&product) == (0.0, 0.6));
    }

    #[test]
    fn gradient_splits_into_the_factors_and_the_reset_picks_both_best_modes() {
        let (f1, f2) = factors();
        let product = ProductFamily::<_, _, 2, 2>::new(f1, f2);
        for k in 0..40 {
            let (a1, a2) = (0.3 + 0.71 * k as f64, -1.0 + 0.37 * k as f64);
            let p = torus_point(a1, a2);
            for q in 1..=4 {
                let dirs = tangent_basis(&TORUS, &p);
                assert_eq!(dirs.len(), 2);
                assert!(gradient_error(&product, &p, q, &dirs) < 1e-8);
            }
            let (q1, q2) = product.modes_of(best_mode(&product, &p));
            assert_eq!((q1, q2), (best_mode(&f1, &at(a1)), best_mode(&f2, &at(a2))));
            assert!((PotentialFamily::<4>::w(&product, &p) - f1.w(&at(a1)) - f2.w(&at(a2))).abs() < 1e-15);
        }
        for q in 1..=4 {
            let (q1, q2) = product.modes_of(q);
            assert_eq!(product.mode(q1, q2), q);
        }
    }
}
