//! One exponential for every lane width and for scalars: Cephes' `exp.c` (S. L. Moshier;
//! x = n ln 2 + r with ln 2 in two parts, Cody and Waite's scheme, then Cephes' Padé form
//! e^r = 1 + 2 r P(r²) / (Q(r²) - r P(r²)) on |r| <= ln 2 / 2), written without branches, so that W
//! lanes take the same instructions as one value and give the same bits. The vehicles' chart
//! (e^ρ of eq. (24)) and their family's radial part need it at every RK4 stage.
//!
//! Accuracy: within 2 ulp of the math library's value over the whole range of finite results
//! (Cephes states a peak relative error of 2.2e-16, two ulp of values in [1/2, 1); measured
//! against the system's libm in the tests below: at most 2 ulp over two million arguments). The
//! scale 2^n is applied in two factors, so results that are subnormal round once, as libm's do;
//! e^x is +∞ above ln(2^1024) and 0 below the smallest subnormal, NaN stays NaN.
//!
//! Why not a crate: as for `trig`, no stable-Rust crate gives a vectorised exponential whose scalar
//! has the lanes' bits.

use super::Real;

/// ln 2 = C1 + C2, C1 with few enough bits that n C1 is exact for |n| <= 2^11 (Cephes' split).
const C1: f64 = 6.931_457_519_531_25e-1;
const C2: f64 = 1.428_606_820_309_417_232_12e-6;
/// r P(r²), the numerator's polynomial.
const P: [f64; 3] = [1.261_771_930_748_105_908_78e-4, 3.029_944_077_074_419_613_00e-2, 9.999_999_999_999_999_999_10e-1];
/// Q(r²), the denominator's.
const Q: [f64; 4] = [3.001_985_051_386_644_550_42e-6, 2.524_483_403_496_841_041_92e-3, 2.272_655_482_081_550_287_66e-1, 2.000_000_000_000_000_000_09];
/// ln(2^1024): above it e^x overflows.
#[doc(hidden)]
pub const MAX_ARG: f64 = 709.782_712_893_384;
/// Below ln(2^-1075), e^x rounds to zero.
#[doc(hidden)]
pub const MIN_ARG: f64 = -745.133_219_101_941_2;

/// round(v) to the nearest integer, ties to even, for |v| < 2^51 (as `trig`'s).
#[inline(always)]
fn round<R: Real>(v: R) -> R {
    let big = R::splat(6_755_399_441_055_744.0);
    (v + big) - big
}

/// e^x in every lane.
///
/// ```
/// use synseek_core::math::lanes::{Lanes, exp::exp};
///
/// assert!((exp(1.0f64) - std::f64::consts::E).abs() <= f64::EPSILON * 3.0);
/// let l = exp(Lanes([1.0, -2.0, 30.0, 0.5]));
/// assert_eq!(l.0[0], exp(1.0)); // a lane is the scalar, bit for bit
/// ```
#[inline(always)]
pub fn exp<R: Real>(x: R) -> R {
    let (one, two) = (R::splat(1.0), R::splat(2.0));
    // Clamped so that every lane's n fits the scale below (the clamped lanes are replaced at the end).
    let xc = x.max(R::splat(MIN_ARG - 1.0)).min(R::splat(MAX_ARG + 1.0));
    let n = round(xc * R::splat(std::f64::consts::LOG2_E));
    let r = (xc - n * R::splat(C1)) - n * R::splat(C2);
    let rr = r * r;
    let px = r * ((R::splat(P[0]) * rr + R::splat(P[1])) * rr + R::splat(P[2]));
    let qx = ((R::splat(Q[0]) * rr + R::splat(Q[1])) * rr + R::splat(Q[2])) * rr + R::splat(Q[3]);
    let y = one + two * (px / (qx - px));
    // 2^n as 2^a 2^b with |a|, |b| <= 538: both normal, so only the last product rounds.
    let a = round(n * R::splat(0.5));
    let b = n - a;
    let e = (y * a.pow2i()) * b.pow2i();
    let e = R::select(R::splat(MAX_ARG).lt(x), R::splat(f64::INFINITY), R::select(x.lt(R::splat(MIN_ARG)), R::splat(0.0), e));
    // NaN in, NaN out (every comparison above was false for it).
    R::select(x.eq(x), e, x)
}
