//! Arithmetic on one value ([`f64`]) or on W values at once ([`Lanes<W>`], one run of an
//! ensemble per lane), written once in the [`Real`] trait: a formula generic over `R: Real` is the
//! same sequence of IEEE operations in every lane as for a scalar, so a run stepped in a lane and
//! the same run stepped alone agree bit for bit (nothing here fuses a multiply and an add, and
//! the compiler may not contract them either).
//!
//! [`trig::sin_cos`] is the one sine and cosine both paths use, [`exp::exp`] the one exponential; [`isa`] picks the widest lanes
//! the CPU has at run time (AVX-512, AVX2, or SSE2 on any x86-64; two lanes elsewhere).

pub mod exp;
pub mod isa;
pub mod model;
pub mod trig;

use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

/// A number, or W numbers in lockstep: what lane-generic formulas are written in.
pub trait Real: Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self> + Neg<Output = Self> {
    /// The comparison result, one bool per lane (`bool` for one value, [`Mask`] for lanes),
    /// combined with `&`, `|` and `!`.
    type Mask: Copy + BitAnd<Output = Self::Mask> + BitOr<Output = Self::Mask> + Not<Output = Self::Mask>;
    /// The same value in every lane.
    fn splat(x: f64) -> Self;
    /// self < other, per lane.
    fn lt(self, other: Self) -> Self::Mask;
    /// self <= other, per lane.
    fn le(self, other: Self) -> Self::Mask;
    /// self == other, per lane.
    fn eq(self, other: Self) -> Self::Mask;
    /// Whether `m` holds in every lane.
    fn all(m: Self::Mask) -> bool;
    /// Where `m`, `a`, else `b`.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
    /// The square root (correctly rounded, as `f64::sqrt`).
    fn sqrt(self) -> Self;
    /// |self| (exact).
    fn abs(self) -> Self;
    /// The smaller, as `f64::min` (a NaN loses to a number).
    fn min(self, other: Self) -> Self;
    /// The larger, as `f64::max` (a NaN loses to a number).
    fn max(self, other: Self) -> Self;
    /// 2^self for an integer self in [-1022, 1023] (exact; anything else gives garbage).
    fn pow2i(self) -> Self;
    /// How many lanes one value has (1 for `f64`).
    const WIDTH: usize;
    /// The value in lane `l`: for the rare lane that leaves a formula for a scalar one.
    fn lane(self, l: usize) -> f64;
    /// Sets lane `l` to `v`.
    fn set_lane(&mut self, l: usize, v: f64);
    /// Whether `m` holds in lane `l`.
    fn holds(m: Self::Mask, l: usize) -> bool;
}

impl Real for f64 {
    type Mask = bool;
    #[inline(always)]
    fn splat(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn lt(self, other: Self) -> bool {
        self < other
    }
    #[inline(always)]
    fn le(self, other: Self) -> bool {
        self <= other
    }
    #[inline(always)]
    fn eq(self, other: Self) -> bool {
        self == other
    }
    #[inline(always)]
    fn all(m: bool) -> bool {
        m
    }
    #[inline(always)]
    fn select(m: bool, a: Self, b: Self) -> Self {
        if m { a } else { b }
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn min(self, other: Self) -> Self {
        f64::min(self, other)
    }
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        f64::max(self, other)
    }
    #[inline(always)]
    fn pow2i(self) -> Self {
        pow2i(self)
    }
    const WIDTH: usize = 1;
    #[inline(always)]
    fn lane(self, _l: usize) -> f64 {
        self
    }
    #[inline(always)]
    fn set_lane(&mut self, _l: usize, v: f64) {
        *self = v;
    }
    #[inline(always)]
    fn holds(m: bool, _l: usize) -> bool {
        m
    }
}

/// 2^v for an integer v in [-1022, 1023], from the bits alone (a shift, which vectorises; no
/// conversion to an integer register): v + 1023 + 2^52 has v + 1023 in its low bits, and moved
/// into the exponent field they are 2^v.
#[inline(always)]
fn pow2i(v: f64) -> f64 {
    f64::from_bits((v + (1023.0 + 4_503_599_627_370_496.0)).to_bits() << 52)
}

/// floor(v) for 0 <= v < 2^52, without a rounding instruction (SSE2 has none, and `f64::floor`
/// is then a call into libm): adding and removing 2^52 rounds to the nearest integer, and one is
/// taken off where that went up. Exact.
#[inline(always)]
pub fn floor_nonneg<R: Real>(v: R) -> R {
    let big = R::splat(4_503_599_627_370_496.0);
    let r = (v + big) - big;
    r - R::select(v.lt(r), R::splat(1.0), R::splat(0.0))
}

/// `f64::floor`, by [`floor_nonneg`] where that is exact (the same value, cheaper on SSE2).
#[inline]
pub fn floor(v: f64) -> f64 {
    if (0.0..4_503_599_627_370_496.0).contains(&v) { floor_nonneg(v) } else { v.floor() }
}

/// <a, b> summed left to right, (a1 b1 + a2 b2) + a3 b3 + ...: nalgebra's order for its dot
/// product and squared norm up to three components. It unrolls longer vectors in another order,
/// so scalar code that must agree with lanes on those (SO(3)'s nine) calls this instead.
#[inline(always)]
pub fn dot<R: Real, const N: usize>(a: &[R; N], b: &[R; N]) -> R {
    let mut acc = a[0] * b[0];
    for n in 1..N {
        acc = acc + a[n] * b[n];
    }
    acc
}

/// W values, one per lane, each operated on as an `f64` is (the loops below compile to SIMD
/// instructions where the caller is built for a SIMD width, see [`isa`]).
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(64))]
pub struct Lanes<const W: usize>(pub [f64; W]);

macro_rules! lanewise {
    ($tr:ident, $f:ident, $op:tt) => {
        impl<const W: usize> $tr for Lanes<W> {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                let mut r = self.0;
                for l in 0..W {
                    r[l] = self.0[l] $op o.0[l];
                }
                Lanes(r)
            }
        }
    };
}
lanewise!(Add, add, +);
lanewise!(Sub, sub, -);
lanewise!(Mul, mul, *);
lanewise!(Div, div, /);

impl<const W: usize> Neg for Lanes<W> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        let mut r = self.0;
        for v in r.iter_mut() {
            *v = -*v;
        }
        Lanes(r)
    }
}

/// [f(0), ..., f(N - 1)], as a loop the compiler unrolls in the caller (`std::array::from_fn` is
/// not always inlined, and a call out of a kernel compiled for AVX lands in code compiled for
/// SSE2).
#[inline(always)]
pub fn build<T: Copy, const N: usize>(fill: T, mut f: impl FnMut(usize) -> T) -> [T; N] {
    let mut r = [fill; N];
    for (n, v) in r.iter_mut().enumerate() {
        *v = f(n);
    }
    r
}

/// A comparison of W lanes, one bool per lane, combined with `&`, `|` and `!` (lane by lane).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Mask<const W: usize>(pub [bool; W]);

impl<const W: usize> Mask<W> {
    /// The same in every lane.
    #[inline(always)]
    pub fn splat(b: bool) -> Self {
        Mask([b; W])
    }
}

macro_rules! maskwise {
    ($tr:ident, $f:ident, $op:tt) => {
        impl<const W: usize> $tr for Mask<W> {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                Mask(build(false, |l| self.0[l] $op o.0[l]))
            }
        }
    };
}
maskwise!(BitAnd, bitand, &);
maskwise!(BitOr, bitor, |);

impl<const W: usize> Not for Mask<W> {
    type Output = Self;
    #[inline(always)]
    fn not(self) -> Self {
        Mask(build(false, |l| !self.0[l]))
    }
}

impl<const W: usize> std::ops::Index<usize> for Mask<W> {
    type Output = bool;
    #[inline(always)]
    fn index(&self, l: usize) -> &bool {
        &self.0[l]
    }
}

impl<const W: usize> Real for Lanes<W> {
    type Mask = Mask<W>;
    #[inline(always)]
    fn splat(x: f64) -> Self {
        Lanes([x; W])
    }
    #[inline(always)]
    fn lt(self, o: Self) -> Mask<W> {
        Mask(build(false, |l| self.0[l] < o.0[l]))
    }
    #[inline(always)]
    fn le(self, o: Self) -> Mask<W> {
        Mask(build(false, |l| self.0[l] <= o.0[l]))
    }
    #[inline(always)]
    fn eq(self, o: Self) -> Mask<W> {
        Mask(build(false, |l| self.0[l] == o.0[l]))
    }
    #[inline(always)]
    fn all(m: Mask<W>) -> bool {
        m.0.iter().all(|&b| b)
    }
    #[inline(always)]
    fn select(m: Mask<W>, a: Self, b: Self) -> Self {
        Lanes(build(0.0, |l| if m.0[l] { a.0[l] } else { b.0[l] }))
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        Lanes(build(0.0, |l| self.0[l].sqrt()))
    }
    #[inline(always)]
    fn abs(self) -> Self {
        Lanes(build(0.0, |l| self.0[l].abs()))
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        Lanes(build(0.0, |l| f64::min(self.0[l], o.0[l])))
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        Lanes(build(0.0, |l| f64::max(self.0[l], o.0[l])))
    }
    #[inline(always)]
    fn pow2i(self) -> Self {
        Lanes(build(0.0, |l| pow2i(self.0[l])))
    }
    const WIDTH: usize = W;
    #[inline(always)]
    fn lane(self, l: usize) -> f64 {
        self.0[l]
    }
    #[inline(always)]
    fn set_lane(&mut self, l: usize, v: f64) {
        self.0[l] = v;
    }
    #[inline(always)]
    fn holds(m: Mask<W>, l: usize) -> bool {
        m.0[l]
    }
}
