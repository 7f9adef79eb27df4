//! The synergistic family on SO(3) (Section 4.4, Mayhew's thesis): W(R) = tr(A (I - R)),
//! Φ_q(R) = exp(((3 - 2q)/4) W(R) [w]x) R, V_q = W ∘ Φ_q, with A = diag(w~) · 3 / Σ w~_i
//! (NOTES erratum 3) and w = w~ / |w~|. δ-gap for δ ∈ (0, 1/2). Points are p = vec(R) ∈ R^9.

use nalgebra::{Matrix3, RealField, SVector, Vector3};

use super::{PotentialFamily, c};
use crate::math::lanes::{Real, dot, trig::sin_cos};

/// {V_1, V_2} on SO(3) with target R* = I.
#[derive(Debug, Clone, Copy)]
pub struct RotationFamily {
    /// The diagonal of A.
    pub a: Vector3<f64>,
    /// The unit rotation axis w of Φ_q.
    pub axis: Vector3<f64>,
}

impl RotationFamily {
    /// The paper's family from w~: A = 3 diag(w~) / Σ w~_i, w = w~ / |w~|.
    pub fn from_weights(w: Vector3<f64>) -> Self {
        RotationFamily { a: w * (3.0 / w.sum()), axis: w / w.norm() }
    }

    /// Φ_q(R) as a matrix, from vec(R).
    #[inline]
    pub fn phi_q<T: RealField + Copy>(&self, p: &SVector<T, 9>, q: usize) -> Matrix3<T> {
        let r = Matrix3::from_column_slice(p.as_slice());
        let angle = c::<T>((3.0 - 2.0 * q as f64) / 4.0) * self.w(p);
        exp_hat(&self.axis, angle) * r
    }

    fn w_of<T: RealField + Copy>(&self, r: &Matrix3<T>) -> T {
        (0..3).fold(T::zero(), |acc, i| acc + c::<T>(self.a[i]) * (T::one() - r[(i, i)]))
    }

    /// W(R) = tr(A (I - R)) in lanes, as `w` sums it.
    #[inline(always)]
    pub fn w_lanes<R: Real>(a: &[R; 3], p: &[R; 9]) -> R {
        let one = R::splat(1.0);
        let mut acc = R::splat(0.0);
        for i in 0..3 {
            acc = acc + a[i] * (one - p[4 * i]);
        }
        acc
    }

    /// (V_q(R), min(V_1, V_2)(R)) in lanes, q per lane (1.0 or 2.0). Φ_q(R) = E R with
    /// E = exp(b \[w\]x) = I + sin b \[w\]x + (1 - cos b) \[w\]x^2 and b = ±W/4, and V_q reads only the
    /// diagonal of E R: R_ii + sin b (\[w\]x R)_ii + (1 - cos b) (w_i <w, r_i> - R_ii), r_i the
    /// i-th column, \[w\]x^2 = w w^T - I for the unit w. `sin_cos` is odd and even bit for bit, so
    /// one sine and cosine give both modes.
    #[inline(always)]
    pub fn value_and_min_lanes<R: Real>(a: &[R; 3], axis: &[R; 3], p: &[R; 9], q: R) -> (R, R) {
        let w = axis;
        let (s, co) = sin_cos(R::splat(0.25) * Self::w_lanes(a, p));
        // ([w]x R)_ii with [w]x = [[0, -w2, w1], [w2, 0, -w0], [-w1, w0, 0]] and R_ij = p[i + 3j].
        let kr = [w[1] * p[2] - w[2] * p[1], w[2] * p[3] - w[0] * p[5], w[0] * p[7] - w[1] * p[6]];
        let one = R::splat(1.0);
        let (mut v1, mut v2) = (R::splat(0.0), R::splat(0.0));
        for i in 0..3 {
            let rii = p[4 * i];
            let k2r = w[i] * dot(w, &[p[3 * i], p[3 * i + 1], p[3 * i + 2]]) - rii;
            let rest = rii + (one - co) * k2r;
            v1 = v1 + a[i] * (one - (rest + s * kr[i]));
            v2 = v2 + a[i] * (one - (rest - s * kr[i]));
        }
        let vq = R::select(q.eq(one), v1, R::select(q.eq(R::splat(2.0)), v2, R::splat(f64::NAN)));
        (vq, R::splat(f64::INFINITY).min(v1).min(v2))
    }

    /// The numbers the lane formulas read: A's diagonal and w.
    pub fn lane_constants(&self) -> ([f64; 3], [f64; 3]) {
        ([self.a[0], self.a[1], self.a[2]], [self.axis[0], self.axis[1], self.axis[2]])
    }
}

/// exp(a \[k\]x) = I + sin a \[k\]x + (1 - cos a) \[k\]x² for a unit axis k (Rodrigues).
#[inline]
pub fn exp_hat<T: RealField + Copy>(k: &Vector3<f64>, a: T) -> Matrix3<T> {
    let k: Vector3<T> = k.map(c::<T>);
    let z = T::zero();
    let kx = Matrix3::new(z, -k[2], k[1], k[2], z, -k[0], -k[1], k[0], z);
    Matrix3::identity() + kx * a.sin() + kx * kx * (T::one() - a.cos())
}

impl PotentialFamily<9> for RotationFamily {
    #[inline]
    fn v_q<T: RealField + Copy>(&self, p: &SVector<T, 9>, q: usize) -> T {
        self.w_of(&self.phi_q(p, q))
    }

    #[inline]

    fn w<T: RealField + Copy>(&self, p: &SVector<T, 9>) -> T {
        self.w_of(&Matrix3::from_column_slice(p.as_slice()))
    }

    /// The lane formula for one value ([`RotationFamily::value_and_min_lanes`]).
    fn value(&self, p: &SVector<f64, 9>, q: usize) -> f64 {
        self.value_and_min(p, q).0
    }

    /// The lane formula for one value: one sine and cosine for both modes.
    fn value_and_min(&self, p: &SVector<f64, 9>, q: usize) -> (f64, f64) {
        let (a, axis) = self.lane_constants();
        Self::value_and_min_lanes(&a, &axis, &p.data.0[0], q as f64)
    }

    /// ∇V_q in closed form. With b = c_q W(R), c_q = (3 - 2q)/4, E = exp(b \[w\]x) and
    /// E' = dE/db = cos b \[w\]x + sin b \[w\]x^2, V_q(R) = tr(A (I - E R)) has
    /// dV_q = -tr(A E dR) + c_q tr(A E' R) tr(A dR), so ∇V_q = -E^T A + c_q tr(A E' R) A
    /// (A diagonal; entry (i, j) is vec index i + 3j). Checked against central differences and
    /// against the dual numbers of `v_q`.
    fn gradient(&self, p: &SVector<f64, 9>, q: usize) -> SVector<f64, 9> {
        let r = Matrix3::from_column_slice(p.as_slice());
        let cq = (3.0 - 2.0 * q as f64) / 4.0;
        let b = cq * self.w(p);
        let k = self.axis;
        let kx = crate::math::manifold::rotation::hat(&k);
        let kx2 = kx * kx;
        let (s, co) = b.sin_cos();
        let e = Matrix3::identity() + kx * s + kx2 * (1.0 - co);
        let de_r = (kx * co + kx2 * s) * r;
        let g = cq * (0..3).map(|i| self.a[i] * de_r[(i, i)]).sum::<f64>();
        let grad = Matrix3::from_fn(|i, j| -e[(j, i)] * self.a[j] + if i == j { g * self.a[i] } else { 0.0 });
        SVector::<f64, 9>::from_column_slice(grad.as_slice())
    }

    fn delta_range(&self) -> (f64, f64) {
        (0.0, 0.5)
    }
}
