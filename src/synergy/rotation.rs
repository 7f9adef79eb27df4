//! The synergistic family on SO(3) (Section 4.4, Mayhew's thesis): W(R) = tr(A (I - R)),
//! Φ_q(R) = exp(((3 - 2q)/4) W(R) [w]x) R, V_q = W ∘ Φ_q, with A = diag(w~) · 3 / Σ w~_i
//! (NOTES erratum 3) and w = w~ / |w~|. δ-gap for δ ∈ (0, 1/2). Points are p = vec(R) ∈ R^9.

use nalgebra::{Matrix3, RealField, SVector, Vector3};

use super::{PotentialFamily, c};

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
    pub fn phi_q<T: RealField + Copy>(&self, p: &SVector<T, 9>, q: usize) -> Matrix3<T> {
        let r = Matrix3::from_column_slice(p.as_slice());
        let angle = c::<T>((3.0 - 2.0 * q as f64) / 4.0) * self.w(p);
        exp_hat(&self.axis, angle) * r
    }

    fn w_of<T: RealField + Copy>(&self, r: &Matrix3<T>) -> T {
        (0..3).fold(T::zero(), |acc, i| acc + c::<T>(self.a[i]) * (T::one() - r[(i, i)]))
    }
}

/// exp(a [k]x) = I + sin a [k]x + (1 - cos a) [k]x² for a unit axis k (Rodrigues).
pub fn exp_hat<T: RealField + Copy>(k: &Vector3<f64>, a: T) -> Matrix3<T> {
    let k: Vector3<T> = k.map(c::<T>);
    let z = T::zero();
    let kx = Matrix3::new(z, -k[2], k[1], k[2], z, -k[0], -k[1], k[0], z);
    Matrix3::identity() + kx * a.sin() + kx * kx * (T::one() - a.cos())
}

impl PotentialFamily<9> for RotationFamily {
    fn v_q<T: RealField + Copy>(&self, p: &SVector<T, 9>, q: usize) -> T {
        self.w_of(&self.phi_q(p, q))
    }

    fn w<T: RealField + Copy>(&self, p: &SVector<T, 9>) -> T {
        self.w_of(&Matrix3::from_column_slice(p.as_slice()))
    }

    fn delta_range(&self) -> (f64, f64) {
        (0.0, 0.5)
    }
}
