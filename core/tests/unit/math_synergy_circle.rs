//! The tests of `math::synergy::circle` (src/math/synergy/circle.rs), from outside the crate: they use its public API (and `synseek_core::internals`).

use nalgebra::Vector2;
use std::f64::consts::PI;
use synseek_core::math::synergy::PotentialFamily;

use synseek_core::math::manifold::{Manifold, UnitSphere};
use synseek_core::math::synergy::*;
use synseek_core::math::synergy::{grad_v_q, mu, verify::gradient_error};

fn family() -> CircleFamily {
    CircleFamily { target: Vector2::new(0.0, 1.0) }
}

fn at(angle: f64) -> Vector2<f64> {
    Vector2::new(angle.cos(), angle.sin())
}

#[test]
fn phi_q_keeps_the_point_on_the_circle() {
    let f = family();
    for k in 0..100 {
        let p = at(2.0 * PI * k as f64 / 100.0);
        for q in 1..=2 {
            assert!((f.phi_q(&p, q).norm() - 1.0).abs() < 1e-14);
        }
    }
}

/// The runs' values (one shared `lanes::trig::sin_cos` for both modes) are the formula (22)
/// with the math library's sine and cosine to within the rounding of a few operations (V is
/// at most 2 here, so 4 ulps of 2 is 1.8e-15), and the minimum is the smaller mode's.
#[test]
fn the_runs_values_are_the_formula_with_the_math_library() {
    let f = family();
    let mut worst = 0.0f64;
    for k in 0..1000 {
        let p = at(2.0 * PI * k as f64 / 1000.0 + 0.001);
        let (v1, v2) = (f.value(&p, 1), f.value(&p, 2));
        worst = worst.max((v1 - f.v_q(&p, 1)).abs()).max((v2 - f.v_q(&p, 2)).abs());
        assert_eq!(f.value_and_min(&p, 1), (v1, v1.min(v2)));
        assert_eq!(f.value_and_min(&p, 2), (v2, v1.min(v2)));
    }
    assert!(worst <= 4.0 * 2.0 * f64::EPSILON, "{worst:e}");
}

#[test]
fn gradient_agrees_with_central_differences() {
    let f = family();
    for k in 0..50 {
        let p = at(0.1 + 2.0 * PI * k as f64 / 50.0);
        let tangent = Vector2::new(-p[1], p[0]);
        for q in 1..=2 {
            let err = gradient_error(&f, &p, q, &[tangent, Vector2::x(), Vector2::y()]);
            assert!(err < 1e-8, "q = {q}, p = {p:?}: {err}");
        }
    }
}

/// Δ* of Definition 6 (item 4) on a fine grid: the critical points of each V_q on S1 other than
/// p* are where the tangential derivative changes sign; μ there must exceed δ = 1/4. (The
/// paper's display writes max over q̃; the definition of Mayhew's thesis, and μ of eq. (19),
/// use the min, which is what is computed here.)
#[test]
fn synergy_gap_on_a_fine_grid_exceeds_delta() {
    let f = family();
    let n = 200_000;
    let mut gap = f64::INFINITY;
    let mut found = 0;
    for q in 1..=2 {
        let dv = |k: usize| {
            let p = at(2.0 * PI * k as f64 / n as f64);
            let g = UnitSphere.project_tangent(&p, &grad_v_q(&f, &p, q));
            g.dot(&Vector2::new(-p[1], p[0]))
        };
        let mut prev = dv(0);
        for k in 1..=n {
            let cur = dv(k);
            if prev.signum() != cur.signum() {
                let p = at(2.0 * PI * (k as f64 - 0.5) / n as f64);
                if (p - f.target).norm() > 1e-3 {
                    gap = gap.min(mu(&f, &p, q));
                    found += 1;
                }
            }
            prev = cur;
        }
    }
    assert!(found >= 2, "each V_q has a critical point besides p*: found {found}");
    assert!(gap > 0.25, "Δ* = {gap} must exceed δ = 1/4");
}
