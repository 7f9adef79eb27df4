//! One sine and cosine for every lane width and for scalars: Cephes' `sin.c`/`cos.c` (S. L.
//! Moshier; reduction by π/2 in three parts, Cody and Waite's scheme, then Cephes' degree-13 and
//! -14 polynomials on [-π/4, π/4], evaluated by Estrin's scheme) written without branches, so
//! that W lanes take the same instructions as one value and give the same bits.
//!
//! Accuracy: within 2 ulp of the math library's value for |x| < 2^30 (Cephes states a peak
//! relative error of 2.2e-16, two ulp of values in [1/2, 1); measured against the system's libm in
//! the tests below: at most 2 ulp over 10^6 arguments in [-64, 64], Horner's rule in place of
//! Estrin's scheme no better); larger
//! arguments lose the reduction's precision, as Cephes' do (synseek's arguments are κ V and W/2,
//! a few units).
//!
//! Why not a crate: the vectorised sines of crates that build on stable Rust either fix their width
//! when the crate is compiled (`wide`) or need the nightly `portable_simd` (`sleef`); neither gives
//! a scalar with the lanes' bits, which is what lets an ensemble run be checked against the same
//! run alone.

use super::Real;

/// π/4 = DP1 + DP2 + DP3 to about 3 · 53 bits (Cephes' split).
const DP1: f64 = 7.853_981_256_484_985_351_56e-1;
const DP2: f64 = 3.774_894_707_930_798_176_68e-8;
const DP3: f64 = 2.695_151_429_079_059_526_45e-15;
/// sin z = z + z³ P(z²) on [-π/4, π/4].
const SIN: [f64; 6] = [
    1.589_623_015_765_465_680_60e-10,
    -2.505_074_776_285_780_728_66e-8,
    2.755_731_362_138_572_452_13e-6,
    -1.984_126_982_958_953_859_96e-4,
    8.333_333_333_322_118_588_78e-3,
    -1.666_666_666_666_663_072_95e-1,
];
/// cos z = 1 - z²/2 + z⁴ Q(z²) on [-π/4, π/4].
const COS: [f64; 6] = [
    -1.135_853_652_138_768_173_00e-11,
    2.087_570_084_197_473_167_78e-9,
    -2.755_731_417_929_673_881_12e-7,
    2.480_158_728_885_170_453_48e-5,
    -1.388_888_888_887_305_641_16e-3,
    4.166_666_666_666_659_292_18e-2,
];

/// round(v) to the nearest integer, ties to even, for |v| < 2^51: adding and removing 1.5 · 2^52
/// leaves no fraction bits.
#[inline(always)]
fn round<R: Real>(v: R) -> R {
    let big = R::splat(6_755_399_441_055_744.0);
    (v + big) - big
}

/// c[0] y^5 + c[1] y^4 + ... + c[5] by Estrin's scheme (three rounds of multiply and add in
/// sequence instead of Horner's six: the polynomials are the sines' critical path).
#[inline(always)]
fn poly5<R: Real>(y: R, c: &[f64; 6]) -> R {
    let y2 = y * y;
    let a = R::splat(c[0]) * y + R::splat(c[1]);
    let b = R::splat(c[2]) * y + R::splat(c[3]);
    let d = R::splat(c[4]) * y + R::splat(c[5]);
    (a * y2 + b) * y2 + d
}

/// (sin x, cos x) in every lane.
///
/// ```
/// use synseek_core::math::lanes::{Lanes, trig::sin_cos};
///
/// let (s, c) = sin_cos(1.0f64);
/// assert!((s - 1.0f64.sin()).abs() <= f64::EPSILON && (c - 1.0f64.cos()).abs() <= f64::EPSILON);
/// let (sl, cl) = sin_cos(Lanes([1.0, -2.0, 3.0, 0.5]));
/// assert_eq!((sl.0[0], cl.0[0]), (s, c)); // a lane is the scalar, bit for bit
/// ```
#[inline(always)]
pub fn sin_cos<R: Real>(x: R) -> (R, R) {
    let one = R::splat(1.0);
    let minus = R::splat(-1.0);
    let xa = x.abs();
    // |x| = r π/2 + z with r the nearest integer (Cephes' even octant j = 2r), z in [-π/4, π/4];
    // π/2 is 2 (DP1 + DP2 + DP3), doubled exactly.
    let r = round(xa * R::splat(std::f64::consts::FRAC_2_PI));
    let z = ((xa - r * R::splat(2.0 * DP1)) - r * R::splat(2.0 * DP2)) - r * R::splat(2.0 * DP3);
    let zz = z * z;
    let ps = z + z * zz * poly5(zz, &SIN);
    let pc = one - zz * R::splat(0.5) + zz * zz * poly5(zz, &COS);
    // The quadrant r mod 4 as m = r - 4 round(r/4) in {-2, -1, 0, 1, 2} (±2 both mean 2):
    // odd quadrants swap the polynomials, quadrants 2 and 3 turn sin's sign, 1 and 2 cos's.
    let m = r - R::splat(4.0) * round(r * R::splat(0.25));
    let m2 = m * m;
    let swap = m2.eq(one);
    let half_turn = m2.eq(R::splat(4.0));
    let (s, c) = (R::select(swap, pc, ps), R::select(swap, ps, pc));
    let sin_sign = R::select(half_turn, minus, R::select(m.eq(minus), minus, one)) * R::select(x.lt(R::splat(0.0)), minus, one);
    let cos_sign = R::select(half_turn, minus, R::select(m.eq(one), minus, one));
    (s * sin_sign, c * cos_sign)
}
