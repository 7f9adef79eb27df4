//! The rotation group SO(3) as the embedded submanifold {vec(R)} ⊂ R^9 (Section 4.4), column-major
//! `vec`, with the Frobenius metric of the ambient space.

use nalgebra::{Matrix3, SVector};

use super::Manifold;

/// SO(3) in R^9; T_R SO(3) = {R Ω : Ω skew-symmetric}.
#[derive(Debug, Clone, Copy, Default)]
pub struct Rotations;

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

impl Manifold<9> for Rotations {
    /// P(V) = R skew(R^T V): the Frobenius-orthogonal projection onto R·so(3).
    fn project_tangent(&self, p: &SVector<f64, 9>, v: &SVector<f64, 9>) -> SVector<f64, 9> {
        let r = unvec(p);
        let a = r.transpose() * unvec(v);
        vec(&(r * (a - a.transpose()) * 0.5))
    }

    /// The nearest rotation (polar factor) U diag(1, 1, det(U V^T)) V^T from the SVD.
    fn retract(&self, p: &SVector<f64, 9>) -> SVector<f64, 9> {
        let svd = unvec(p).svd(true, true);
        let (u, v_t) = (svd.u.unwrap_or_default(), svd.v_t.unwrap_or_default());
        let det = (u * v_t).determinant().signum();
        let fix = Matrix3::from_diagonal(&nalgebra::Vector3::new(1.0, 1.0, det));
        vec(&(u * fix * v_t))
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::{Rotation3, Vector3};

    use super::*;

    #[test]
    fn retraction_returns_a_rotation_and_fixes_rotations() {
        let r = Rotation3::from_scaled_axis(Vector3::new(0.3, -1.2, 2.0)).into_inner();
        let p = vec(&r);
        assert!((Rotations.retract(&p) - p).norm() < 1e-13);
        let noisy = p + SVector::<f64, 9>::from_fn(|i, _| 1e-3 * ((i as f64) * 1.7).sin());
        let back = unvec(&Rotations.retract(&noisy));
        assert!((back.transpose() * back - Matrix3::identity()).norm() < 1e-13);
        assert!((back.determinant() - 1.0).abs() < 1e-13);
    }

    #[test]
    fn projection_lands_in_r_times_skew() {
        let r = Rotation3::from_scaled_axis(Vector3::new(-0.4, 0.9, 0.2)).into_inner();
        let v = SVector::<f64, 9>::from_fn(|i, _| (i as f64 + 1.0).cos());
        let pv = unvec(&Rotations.project_tangent(&vec(&r), &v));
        let omega = r.transpose() * pv;
        assert!((omega + omega.transpose()).norm() < 1e-14);
        // Orthogonality: <v - Pv, Pv>_F = 0.
        let res = unvec(&v) - pv;
        assert!((res.component_mul(&pv)).sum().abs() < 1e-14);
    }
}
