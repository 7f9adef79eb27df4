//! The synergistic family of the vehicles on R × S1 (Section 4.2, the display after eq. (25); the
//! same family on μ in Section 4.5):
//! V_q(p) = (ρ - ρ*)²/2 + sqrt((e^ρ - e^ρ*)² + 1) - 1 + W_q(ϑ), with W_q the circle family of
//! eq. (22) for the target direction ϑ*, and the single potential W(p) the same with W(ϑ).
//! Both radial terms increase away from ρ*, so the critical points are (ρ*, crit W_q) and the gap is
//! the circle family's: δ-gap for δ ∈ (0, 1).
//!
//! Points are p = (ρ, ϑ_1, ϑ_2, ...) ∈ R^N, N >= 3: coordinates past the third (the nonholonomic
//! vehicle's heading ψ) do not enter V (eq. (secondefinitionVcontrollaw): V(x) = V_q(μ)).

use nalgebra::{RealField, SVector, Vector2};

use super::{CircleFamily, PotentialFamily, c};
use crate::math::lanes::Real;
use crate::math::lanes::exp::exp;

/// {V_1, V_2} on R × S1 with target p* = (ρ*, ϑ*).
#[derive(Debug, Clone, Copy)]
pub struct CylinderFamily {
    /// ρ* = log(|z* - z_O| - d0).
    pub rho_star: f64,
    /// The circle family {W_q} with target ϑ* = (z* - z_O) / |z* - z_O|.
    pub circle: CircleFamily,
}

impl CylinderFamily {
    /// (ρ - ρ*)²/2 + sqrt((e^ρ - e^ρ*)² + 1) - 1: the part of V_q that sees the distance to the obstacle.
    #[inline]
    fn radial<T: RealField + Copy>(&self, rho: T) -> T {
        let d = rho - c::<T>(self.rho_star);
        let e = rho.exp() - c::<T>(self.rho_star.exp());
        d * d * c::<T>(0.5) + (e * e + T::one()).sqrt() - T::one()
    }
}

impl CylinderFamily {
    /// The numbers the lane formulas read: ρ*, e^ρ* and ϑ*.
    pub fn constants(&self) -> [f64; 4] {
        [self.rho_star, exp(self.rho_star), self.circle.target[0], self.circle.target[1]]
    }

    /// The radial part in lanes (or for one value), as `radial` computes it but with
    /// `lanes::exp`; `k` is [`Self::constants`].
    #[inline(always)]
    fn radial_lanes<R: Real>(k: &[R; 4], rho: R) -> R {
        let d = rho - k[0];
        let e = exp(rho) - k[1];
        d * d * R::splat(0.5) + (e * e + R::splat(1.0)).sqrt() - R::splat(1.0)
    }

    /// W(p) in lanes: the radial part plus the circle's W.
    #[inline(always)]
    pub fn w_lanes<R: Real>(k: &[R; 4], p: &[R; 3]) -> R {
        Self::radial_lanes(k, p[0]) + CircleFamily::w_lanes(&[k[2], k[3]], &[p[1], p[2]])
    }

    /// (V_q(p), min(V_1, V_2)(p)) in lanes, q per lane: one radial part and the circle's lane
    /// formula (one sine and cosine for both modes); adding the same radial part to both keeps
    /// their order, so the minimum is the circle's plus it.
    #[inline(always)]
    pub fn value_and_min_lanes<R: Real>(k: &[R; 4], p: &[R; 3], q: R) -> (R, R) {
        let radial = Self::radial_lanes(k, p[0]);
        let (vq, min) = CircleFamily::value_and_min_lanes(&[k[2], k[3]], &[p[1], p[2]], q);
        (radial + vq, radial + min)
    }
}

impl<const N: usize> PotentialFamily<N> for CylinderFamily {
    #[inline]
    fn v_q<T: RealField + Copy>(&self, p: &SVector<T, N>, q: usize) -> T {
        self.radial(p[0]) + self.circle.v_q(&Vector2::new(p[1], p[2]), q)
    }

    /// The lane formula for one value ([`CylinderFamily::value_and_min_lanes`]).
    fn value(&self, p: &SVector<f64, N>, q: usize) -> f64 {
        self.value_and_min(p, q).0
    }

    /// The lane formula for one value: one exponential, sine and cosine for both modes.
    fn value_and_min(&self, p: &SVector<f64, N>, q: usize) -> (f64, f64) {
        Self::value_and_min_lanes(&self.constants(), &[p[0], p[1], p[2]], q as f64)
    }

    #[inline]

    fn w<T: RealField + Copy>(&self, p: &SVector<T, N>) -> T {
        self.radial(p[0]) + self.circle.w(&Vector2::new(p[1], p[2]))
    }

    /// The lane formula for one value ([`CylinderFamily::w_lanes`]).
    fn w_value(&self, p: &SVector<f64, N>) -> f64 {
        Self::w_lanes(&self.constants(), &[p[0], p[1], p[2]])
    }

    fn delta_range(&self) -> (f64, f64) {
        (0.0, 1.0)
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::{Vector3, Vector5};

    use super::*;
    use crate::math::manifold::{Cylinder, Manifold};
    use crate::math::synergy::grad_v_q;
    use crate::math::synergy::verify::{gradient_error, synergy_gap};

    /// The paper's vehicles: z* = (0, 2) around the unit disk at 0, so ρ* = 0 and ϑ* = (0, 1).
    fn family() -> CylinderFamily {
        CylinderFamily { rho_star: 0.0, circle: CircleFamily { target: Vector2::new(0.0, 1.0) } }
    }

    fn at(rho: f64, angle: f64) -> Vector3<f64> {
        Vector3::new(rho, angle.cos(), angle.sin())
    }

    fn basis(p: &Vector3<f64>) -> Vec<Vector3<f64>> {
        vec![Vector3::x(), Vector3::new(0.0, -p[2], p[1])]
    }

    #[test]
    fn the_closed_form_at_a_few_points() {
        let f = family();
        // At p*, V_q = 0 for both q.
        for q in 1..=2 {
            assert!(PotentialFamily::<3>::v_q(&f, &at(0.0, std::f64::consts::FRAC_PI_2), q).abs() < 1e-15);
        }
        // At ρ = 1, ϑ = ϑ*: 1/2 + sqrt((e - 1)² + 1) - 1.
        let expected = 0.5 + ((1f64.exp() - 1.0).powi(2) + 1.0).sqrt() - 1.0;
        assert!((PotentialFamily::<3>::w(&f, &at(1.0, std::f64::consts::FRAC_PI_2)) - expected).abs() < 1e-14);
        // Straight behind the obstacle at ρ*, W = 2 (the circle's maximum).
        assert!((PotentialFamily::<3>::w(&f, &at(0.0, -std::f64::consts::FRAC_PI_2)) - 2.0).abs() < 1e-14);
    }

    #[test]
    fn gradient_agrees_with_central_differences() {
        let f = family();
        for k in 0..60 {
            let p = at(-3.0 + 0.1 * k as f64, 0.3 + 0.77 * k as f64);
            for q in 1..=2 {
                let mut dirs = basis(&p);
                dirs.extend([Vector3::y(), Vector3::z()]);
                let err = gradient_error(&f, &p, q, &dirs);
                assert!(err < 1e-7, "q = {q}, p = {p:?}: {err}");
            }
        }
    }

    #[test]
    fn the_heading_does_not_enter_v() {
        let f = family();
        let mu = at(0.4, 2.0);
        let with = |psi: f64| Vector5::new(mu[0], mu[1], mu[2], psi.cos(), psi.sin());
        for q in 1..=2 {
            let v3 = PotentialFamily::<3>::v_q(&f, &mu, q);
            assert_eq!(PotentialFamily::<5>::v_q(&f, &with(0.3), q), v3);
            assert_eq!(PotentialFamily::<5>::v_q(&f, &with(-2.0), q), v3);
            let g = grad_v_q(&f, &with(1.0), q);
            assert!(g[3] == 0.0 && g[4] == 0.0);
            assert!((Vector3::new(g[0], g[1], g[2]) - grad_v_q(&f, &mu, q)).norm() < 1e-15);
        }
    }

    #[test]
    fn synergy_gap_exceeds_delta() {
        let f = family();
        let retract = |p: &Vector3<f64>| Manifold::<3>::retract(&Cylinder, p);
        let starts: Vec<Vector3<f64>> = (0..200).map(|k| at(-2.0 + 0.02 * k as f64, 0.1 + 0.631 * k as f64)).collect();
        let target = at(0.0, std::f64::consts::FRAC_PI_2);
        let found = synergy_gap(&f, &target, &starts, &basis, &retract);
        let (gap, found) = (found.delta_star, found.points.len());
        assert!(found >= 2, "each V_q has a critical point besides p*: found {found}");
        assert!(gap > 0.25, "Δ* = {gap} must exceed δ = 1/4");
    }
}
