//! The tests of `math::lanes::trig` (src/math/lanes/trig.rs), from outside the crate: they use its public API (and `synseek_core::internals`).

use synseek_core::math::lanes::Lanes;
use synseek_core::math::lanes::trig::*;

/// The distance in units in the last place between two doubles of the same sign.
fn ulps(a: f64, b: f64) -> u64 {
    if a == b {
        return 0;
    }
    let key = |x: f64| {
        let i = x.to_bits() as i64;
        if i < 0 { i64::MIN - i } else { i }
    };
    key(a).abs_diff(key(b))
}

/// Against the system's libm (an independent implementation, correctly rounded in this
/// range on glibc): at most 2 ulp (Cephes' stated peak relative error, 2.2e-16) over a
/// million arguments in [-64, 64], and at the octant boundaries k π/4, where the reduction is
/// hardest.
#[test]
fn within_two_ulp_of_libm() {
    let mut worst = (0u64, 0.0f64);
    let mut rng = synseek_core::math::rng::Rng::new(7);
    let mut check = |x: f64| {
        let (s, c) = sin_cos(x);
        // Near a zero of sin or cos the ulp is tiny; compare relative to 1 there (absolute
        // error below 2^-53), as the polynomial's claim is.
        for (got, want) in [(s, x.sin()), (c, x.cos())] {
            let u = if want.abs() < 1e-3 { ((got - want).abs() / f64::EPSILON * 2.0) as u64 } else { ulps(got, want) };
            if u > worst.0 {
                worst = (u, x);
            }
        }
    };
    for _ in 0..1_000_000 {
        check(128.0 * (rng.uniform() - 0.5));
    }
    for k in -81..=81 {
        let b = k as f64 * std::f64::consts::FRAC_PI_4;
        for d in [-1e-12, -f64::EPSILON, 0.0, f64::EPSILON, 1e-12] {
            check(b + d);
        }
    }
    eprintln!("sin_cos: worst {} ulp at x = {}", worst.0, worst.1);
    assert!(worst.0 <= 2, "{} ulp at x = {}", worst.0, worst.1);
}

#[test]
fn odd_and_even_exactly() {
    for x in [0.1, 0.7853981633974483, 2.0, 3.0, 17.5, 1e6] {
        let (s, c) = sin_cos(x);
        let (sm, cm) = sin_cos(-x);
        assert_eq!(sm.to_bits(), (-s).to_bits());
        assert_eq!(cm.to_bits(), c.to_bits());
    }
}

/// Sixteen lanes give the sixteen scalars, bit for bit.
#[test]
fn lanes_are_the_scalar() {
    let xs: [f64; 16] = std::array::from_fn(|l| (l as f64 - 7.3) * 0.917);
    let (s, c) = sin_cos(Lanes(xs));
    for l in 0..16 {
        let (ss, cs) = sin_cos(xs[l]);
        assert_eq!((s.0[l].to_bits(), c.0[l].to_bits()), (ss.to_bits(), cs.to_bits()));
    }
}
