//! The tests of `math::lanes::exp` (src/math/lanes/exp.rs), from outside the crate: they use its public API (and `synseek_core::internals`).

use synseek_core::internals::{MAX_ARG, MIN_ARG};
use synseek_core::math::lanes::Lanes;
use synseek_core::math::lanes::exp::*;

/// The distance in units in the last place between two non-negative doubles.
fn ulps(a: f64, b: f64) -> u64 {
    a.to_bits().abs_diff(b.to_bits())
}

/// Against the system's libm (an independent implementation): at most 2 ulp over a million
/// arguments in the range of finite results, a million in [-20, 20] (where synseek's ρ lives),
/// the subnormal results, and the ends of the range.
#[test]
fn within_two_ulp_of_libm() {
    let mut worst = (0u64, 0.0f64);
    let mut rng = synseek_core::math::rng::Rng::new(11);
    let mut check = |x: f64| {
        let u = ulps(exp(x), x.exp());
        if u > worst.0 {
            worst = (u, x);
        }
    };
    for _ in 0..1_000_000 {
        check(MIN_ARG + (MAX_ARG - MIN_ARG) * rng.uniform());
        check(40.0 * (rng.uniform() - 0.5));
    }
    for x in [0.0, -0.0, 1e-300, -1e-300, 1e-17, 0.5 * std::f64::consts::LN_2, 709.78, 709.782_712_893_383, -708.39, -708.4, -720.0, -745.0, -745.13] {
        check(x);
    }
    eprintln!("exp: worst {} ulp at x = {}", worst.0, worst.1);
    assert!(worst.0 <= 2, "{} ulp at x = {}", worst.0, worst.1);
}

#[test]
fn the_ends_and_nan() {
    assert_eq!(exp(0.0), 1.0);
    assert_eq!(exp(710.0), f64::INFINITY);
    assert_eq!(exp(f64::INFINITY), f64::INFINITY);
    assert_eq!(exp(-746.0), 0.0);
    assert_eq!(exp(f64::NEG_INFINITY), 0.0);
    assert!(exp(f64::NAN).is_nan());
    assert!(exp(-745.0) > 0.0, "a subnormal, as libm's {}", (-745.0f64).exp());
}

/// Sixteen lanes give the sixteen scalars, bit for bit, the clamped lanes beside the others.
#[test]
fn lanes_are_the_scalar() {
    let mut xs: [f64; 16] = std::array::from_fn(|l| (l as f64 - 7.3) * 3.917);
    xs[3] = 800.0;
    xs[4] = -800.0;
    xs[5] = f64::NAN;
    let e = exp(Lanes(xs));
    for l in 0..16 {
        assert_eq!(e.0[l].to_bits(), exp(xs[l]).to_bits(), "lane {l}");
    }
}
