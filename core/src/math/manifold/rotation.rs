//! The rotation group SO(3) as the embedded submanifold {vec(R)} ⊂ R^9 (Section 4.4), column-major
//! `vec`, with the Frobenius metric of the ambient space.

use nalgebra::{Matrix3, SVector};

use super::Manifold;
use crate::math::lanes::{Real, dot};

/// SO(3) in R^9; T_R SO(3) = {R Ω : Ω skew-symmetric}.
#[derive(Debug, Clone, Copy, Default)]
pub struct SO3;

/// R from vec(R) (column-major: the first three entries are the first column).
pub fn unvec(p: &SVector<f64, 9>) -> Matrix3<f64> {
    Matrix3::from_column_slice(p.as_slice())
}

/// vec(R), column-major.
pub fn vec(r: &Matrix3<f64>) -> SVector<f64, 9> {
    SVector::<f64, 9>::from_column_slice(r.as_slice())
}

/// The skew matrix `[w]x` with `[w]x y = w × y`.
pub fn hat(w: &nalgebra::Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -w[2], w[1], w[2], 0.0, -w[0], -w[1], w[0], 0.0)
}

/// How near SO(3) a point must be for the retraction's Newton iteration (the largest entry of
/// |X^T X - I|, with det X > 0): there every singular value σ is within 1 ± 0.015, and each
/// iteration takes σ = 1 + e to 1 + e²/2 (1.5e-2, 1.1e-4, 6e-9, 2e-17), so
/// [`NEWTON_ITERATIONS`] reach the polar factor to rounding. An RK4 step of the tangent flow
/// leaves SO(3) by far less; farther points go to the SVD.
pub const NEWTON_REACH: f64 = 1e-2;

/// The Newton iterations of the retraction (see [`NEWTON_REACH`]).
pub const NEWTON_ITERATIONS: usize = 3;

/// Column k of X = unvec(p).
#[inline(always)]
pub(crate) fn column<R: Real>(p: &[R; 9], k: usize) -> [R; 3] {
    [p[3 * k], p[3 * k + 1], p[3 * k + 2]]
}

/// a × b.
#[inline(always)]
fn cross<R: Real>(a: &[R; 3], b: &[R; 3]) -> [R; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

impl SO3 {
    /// `retract` in lanes, and for one point (the scalar path calls it too, so that both agree
    /// bit for bit): the polar factor of X by Newton's iteration X ← (X + X^{-T}) / 2 where X is
    /// near SO(3) ([`NEWTON_REACH`]), with X^{-T} = cof(X) / det X, whose columns are
    /// x1 × x2, x2 × x0 and x0 × x1; lane by lane by the SVD elsewhere (`retract_svd`).
    #[inline(always)]
    pub fn retract_lanes<R: Real>(p: &[R; 9]) -> [R; 9] {
        let (zero, one) = (R::splat(0.0), R::splat(1.0));
        let mut worst = zero;
        for j in 0..3 {
            for k in j..3 {
                let g = dot(&column(p, j), &column(p, k)) - R::splat(if j == k { 1.0 } else { 0.0 });
                worst = worst.max(g.abs());
            }
        }
        let det = dot(&column(p, 0), &cross(&column(p, 1), &column(p, 2)));
        // A NaN point stays on Newton's side (and NaN): the SVD need not end on one.
        let far = R::select(R::splat(NEWTON_REACH).lt(worst), one, zero) + R::select(det.lt(zero), one, zero) + R::select(det.eq(zero), one, zero);
        let far = zero.lt(far);
        let mut x = *p;
        for _ in 0..NEWTON_ITERATIONS {
            let c = [column(&x, 0), column(&x, 1), column(&x, 2)];
            let cof = [cross(&c[1], &c[2]), cross(&c[2], &c[0]), cross(&c[0], &c[1])];
            let det = dot(&c[0], &cof[0]);
            for k in 0..3 {
                for i in 0..3 {
                    x[3 * k + i] = (c[k][i] + cof[k][i] / det) * R::splat(0.5);
                }
            }
        }
        for l in 0..R::WIDTH {
            if R::holds(far, l) {
                let r = retract_svd(&SVector::<f64, 9>::from_fn(|n, _| p[n].lane(l)));
                for (v, r) in x.iter_mut().zip(r.iter()) {
                    v.set_lane(l, *r);
                }
            }
        }
        x
    }

    /// `project_tangent` in lanes and for one point: R skew(R^T V) with A = R^T V,
    /// A_jk = <r_j, v_k>, and R S summed over the columns of R in order.
    #[inline(always)]
    pub fn project_tangent_lanes<R: Real>(p: &[R; 9], v: &[R; 9]) -> [R; 9] {
        let (r, w) = ([column(p, 0), column(p, 1), column(p, 2)], [column(v, 0), column(v, 1), column(v, 2)]);
        let a = |j: usize, k: usize| dot(&r[j], &w[k]);
        let mut out = *p;
        for k in 0..3 {
            let s = [(a(0, k) - a(k, 0)) * R::splat(0.5), (a(1, k) - a(k, 1)) * R::splat(0.5), (a(2, k) - a(k, 2)) * R::splat(0.5)];
            for i in 0..3 {
                out[3 * k + i] = r[0][i] * s[0] + r[1][i] * s[1] + r[2][i] * s[2];
            }
        }
        out
    }
}

/// The nearest rotation (polar factor) U diag(1, 1, det(U V^T)) V^T from the SVD, for points
/// far from SO(3).
pub fn retract_svd(p: &SVector<f64, 9>) -> SVector<f64, 9> {
    let svd = unvec(p).svd(true, true);
    let (u, v_t) = (svd.u.unwrap_or_default(), svd.v_t.unwrap_or_default());
    let det = (u * v_t).determinant().signum();
    let fix = Matrix3::from_diagonal(&nalgebra::Vector3::new(1.0, 1.0, det));
    vec(&(u * fix * v_t))
}

impl Manifold<9> for SO3 {
    /// P(V) = R skew(R^T V): the Frobenius-orthogonal projection onto R·so(3)
    /// ([`SO3::project_tangent_lanes`]).
    fn project_tangent(&self, p: &SVector<f64, 9>, v: &SVector<f64, 9>) -> SVector<f64, 9> {
        SVector::from(Self::project_tangent_lanes(&p.data.0[0], &v.data.0[0]))
    }

    /// The nearest rotation, the polar factor of X ([`SO3::retract_lanes`]).
    fn retract(&self, p: &SVector<f64, 9>) -> SVector<f64, 9> {
        SVector::from(Self::retract_lanes(&p.data.0[0]))
    }
}
