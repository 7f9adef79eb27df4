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

#[cfg(test)]
mod tests {
    use nalgebra::Rotation3;

    use super::*;
    use crate::math::manifold::rotation::{hat, unvec, vec};
    use crate::math::manifold::{Manifold, Rotations};
    use crate::math::synergy::verify::{gradient_error, synergy_gap};
    use crate::math::uncertainty::Rng;

    fn family() -> RotationFamily {
        RotationFamily::from_weights(Vector3::new(11.0, 12.0, 13.0))
    }

    /// Haar-random rotations (uniform unit quaternions from four normals).
    fn haar(n: usize, seed: u64) -> Vec<SVector<f64, 9>> {
        let mut rng = Rng::new(seed);
        (0..n)
            .map(|_| {
                let q = nalgebra::Quaternion::new(rng.normal(), rng.normal(), rng.normal(), rng.normal());
                vec(nalgebra::UnitQuaternion::from_quaternion(q).to_rotation_matrix().matrix())
            })
            .collect()
    }

    /// vec(R ê_i) / sqrt(2): orthonormal in the Frobenius metric.
    fn basis(p: &SVector<f64, 9>) -> Vec<SVector<f64, 9>> {
        let r = unvec(p);
        [Vector3::x(), Vector3::y(), Vector3::z()].iter().map(|e| vec(&(r * hat(e))) / 2f64.sqrt()).collect()
    }

    #[test]
    fn the_papers_matrix_a_is_diag_11_12_13_over_12() {
        let f = family();
        assert!((f.a - Vector3::new(11.0, 12.0, 13.0) / 12.0).norm() < 1e-15);
    }

    #[test]
    fn phi_q_maps_so3_to_itself_and_gradients_match_central_differences() {
        let f = family();
        for p in haar(100, 3) {
            for q in 1..=2 {
                let r = f.phi_q(&p, q);
                assert!((r.transpose() * r - Matrix3::identity()).norm() < 1e-13);
                assert!((r.determinant() - 1.0).abs() < 1e-13);
                let mut dirs = basis(&p);
                dirs.push(SVector::<f64, 9>::from_fn(|i, _| (i as f64 * 0.7).sin()));
                let err = gradient_error(&f, &p, q, &dirs);
                assert!(err < 1e-8, "q = {q}: {err}");
            }
        }
    }

    #[test]
    fn synergy_gap_exceeds_delta() {
        let f = family();
        let retract = |p: &SVector<f64, 9>| Rotations.retract(p);
        let mut starts = haar(300, 11);
        // Include the critical points of W itself (rotations by π about each axis).
        for axis in [Vector3::x(), Vector3::y(), Vector3::z()] {
            starts.push(vec(Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), std::f64::consts::PI).matrix()));
        }
        let target = vec(&Matrix3::identity());
        let found = synergy_gap(&f, &target, &starts, &basis, &retract);
        let (gap, found) = (found.delta_star, found.points.len());
        assert!(found >= 6, "each V_q has at least three critical points besides I: found {found}");
        assert!(gap > 0.2, "Δ* = {gap} must exceed δ = 1/5");
    }
}
