//! The change of coordinates of eq. (24), with NOTES erratum 2 (d0, not d*):
//! φ(z) = (log(|z - z_O| - d0), (z - z_O) / |z - z_O|) from the plane outside the bounding ball onto
//! R × S1 (as p = (ρ, ϑ_1, ϑ_2) ∈ R^3), its inverse z = z_O + (d0 + e^ρ) ϑ, and its Jacobian
//! Dφ = [e^-ρ ϑ^T ; (I - ϑ ϑ^T) / R] with R = |z - z_O| = d0 + e^ρ, the 3 x 2 matrix that pushes
//! the vehicle's velocities forward (b_i = Dφ ∘ φ^-1 e_i, Section 4.2).

use nalgebra::{Matrix2, Matrix3x2, Vector2, Vector3};

/// φ for the ball z_O + d0 B.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Diffeomorphism {
    /// z_O.
    pub center: Vector2<f64>,
    /// d0.
    pub d0: f64,
}

impl Diffeomorphism {
    /// φ(z) = (log(|z - z_O| - d0), (z - z_O) / |z - z_O|), eq. (24); defined for |z - z_O| > d0.
    pub fn phi(&self, z: &Vector2<f64>) -> Vector3<f64> {
        let w = z - self.center;
        let r = w.norm();
        let theta = w / r;
        Vector3::new((r - self.d0).ln(), theta[0], theta[1])
    }

    /// φ^-1(ρ, ϑ) = z_O + (d0 + e^ρ) ϑ (ϑ normalised, so points slightly off R × S1 map sensibly).
    pub fn phi_inv(&self, p: &Vector3<f64>) -> Vector2<f64> {
        let theta = Vector2::new(p[1], p[2]).normalize();
        self.center + theta * (self.d0 + p[0].exp())
    }

    /// Dφ at p = φ(z): [e^-ρ ϑ^T ; (I - ϑ ϑ^T) / R], R = d0 + e^ρ (NOTES erratum 2).
    pub fn jacobian_at(&self, p: &Vector3<f64>) -> Matrix3x2<f64> {
        let theta = Vector2::new(p[1], p[2]).normalize();
        let e = p[0].exp();
        let tangential = (Matrix2::identity() - theta * theta.transpose()) / (self.d0 + e);
        let radial = theta / e;
        Matrix3x2::new(radial[0], radial[1], tangential[(0, 0)], tangential[(0, 1)], tangential[(1, 0)], tangential[(1, 1)])
    }

    /// Dφ(z).
    pub fn jacobian(&self, z: &Vector2<f64>) -> Matrix3x2<f64> {
        self.jacobian_at(&self.phi(z))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn chart() -> Diffeomorphism {
        Diffeomorphism { center: Vector2::new(0.3, -0.7), d0: 1.2 }
    }

    /// Points on rings from just outside the ball to far away, all around it.
    fn points() -> Vec<Vector2<f64>> {
        let c = chart();
        (0..200)
            .map(|k| {
                let a = 0.731 * k as f64;
                let r = c.d0 + 1e-3 * (1.07f64).powi(k as i32 % 120) + 0.01 * (k / 120) as f64;
                c.center + Vector2::new(a.cos(), a.sin()) * r
            })
            .collect()
    }

    #[test]
    fn phi_inv_undoes_phi_and_lands_on_r_times_s1() {
        let c = chart();
        for z in points() {
            let p = c.phi(&z);
            assert!((p[1].hypot(p[2]) - 1.0).abs() < 1e-14);
            assert!((c.phi_inv(&p) - z).norm() < 1e-12 * (1.0 + z.norm()), "{z:?}");
        }
        // The target of the paper: z* = (0, 2) around the unit disk at 0 is p* = (0, 0, 1).
        let paper = Diffeomorphism { center: Vector2::zeros(), d0: 1.0 };
        assert!((paper.phi(&Vector2::new(0.0, 2.0)) - Vector3::new(0.0, 0.0, 1.0)).norm() < 1e-15);
    }

    #[test]
    fn the_jacobian_agrees_with_central_differences() {
        let c = chart();
        for z in points() {
            let j = c.jacobian(&z);
            // A step small against the distance to the ball, where φ has its scale e^ρ.
            let h = 1e-4 * ((z - c.center).norm() - c.d0);
            for i in 0..2 {
                let mut e = Vector2::zeros();
                e[i] = h;
                let fd = (c.phi(&(z + e)) - c.phi(&(z - e))) / (2.0 * h);
                let scale = 1.0 + fd.norm();
                assert!((fd - j.column(i)).norm() < 1e-6 * scale, "z = {z:?}, column {i}: {fd:?} vs {:?}", j.column(i));
            }
        }
    }
}
