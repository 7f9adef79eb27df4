//! The tests of `math::synergy::product` (src/math/synergy/product.rs), from outside the crate: they use its public API (and `synseek_core::internals`).

use nalgebra::{RealField, SVector};
use std::f64::consts::PI;
use synseek_core::math::manifold::product::split;
use synseek_core::math::synergy::PotentialFamily;

use nalgebra::{Vector2, Vector4};

use synseek_core::math::manifold::{Product, UnitSphere};
use synseek_core::math::synergy::verify::{gradient_error, synergy_gap_on, tangent_basis};
use synseek_core::math::synergy::*;
use synseek_core::math::synergy::{CircleFamily, best_mode, mu};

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
        self.0.v_q(p, q) * synseek_core::math::synergy::c::<T>(self.1)
    }
    #[inline]
    fn w<T: RealField + Copy>(&self, p: &SVector<T, 2>) -> T {
        self.0.w(p) * synseek_core::math::synergy::c::<T>(self.1)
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
    let crit = |target: Vector2<f64>, gap: &synseek_core::math::synergy::verify::SynergyGap<2>, q: usize| -> Vec<Vector2<f64>> {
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
