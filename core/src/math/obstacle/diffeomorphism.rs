//! The change of coordinates of eq. (24), with NOTES erratum 2 (d0, not d*):
//! φ(z) = (log(|z - z_O| - d0), (z - z_O) / |z - z_O|) from the plane outside the bounding ball onto
//! R × S1 (as p = (ρ, ϑ_1, ϑ_2) ∈ R^3), its inverse z = z_O + (d0 + e^ρ) ϑ, and its Jacobian
//! Dφ = [e^-ρ ϑ^T ; (I - ϑ ϑ^T) / R] with R = |z - z_O| = d0 + e^ρ, the 3 x 2 matrix that pushes
//! the vehicle's velocities forward (b_i = Dφ ∘ φ^-1 e_i, Section 4.2).

use nalgebra::{Matrix3x2, Vector2, Vector3};

use crate::math::lanes::exp::exp;
use crate::math::lanes::{Real, dot};

/// ϑ / |ϑ| for the circle part ϑ = (p_2, p_3) of p = (ρ, ϑ).
#[inline(always)]
fn unit<R: Real>(p: &[R; 3]) -> [R; 2] {
    let t = [p[1], p[2]];
    let n = dot(&t, &t).sqrt();
    [t[0] / n, t[1] / n]
}

/// φ^-1(p) = z_O + (d0 + e^ρ) ϑ/|ϑ| in lanes (or for one value): what [`Diffeomorphism::phi_inv`]
/// computes, written once for both (e^ρ is `lanes::exp`, so that an ensemble's lanes and a run
/// alone agree bit for bit).
#[inline(always)]
pub fn phi_inv_lanes<R: Real>(center: [R; 2], d0: R, p: &[R; 3]) -> [R; 2] {
    let t = unit(p);
    let r = d0 + exp(p[0]);
    [center[0] + t[0] * r, center[1] + t[1] * r]
}

/// Dφ at p as its three rows, [e^-ρ ϑ^T ; (I - ϑ ϑ^T) / R] with R = d0 + e^ρ and ϑ normalised:
/// what [`Diffeomorphism::jacobian_at`] computes, written once for lanes and scalars.
#[inline(always)]
pub fn jacobian_lanes<R: Real>(d0: R, p: &[R; 3]) -> [[R; 2]; 3] {
    let t = unit(p);
    let e = exp(p[0]);
    let r = d0 + e;
    let (one, zero) = (R::splat(1.0), R::splat(0.0));
    let off = (zero - t[0] * t[1]) / r;
    [[t[0] / e, t[1] / e], [(one - t[0] * t[0]) / r, off], [off, (one - t[1] * t[1]) / r]]
}

/// Dφ(p) v for a velocity v of the plane, row by row (the push-forward of eq. (24)).
#[inline(always)]
pub fn push_forward_lanes<R: Real>(jacobian: &[[R; 2]; 3], v: &[R; 2]) -> [R; 3] {
    let row = |r: &[R; 2]| r[0] * v[0] + r[1] * v[1];
    [row(&jacobian[0]), row(&jacobian[1]), row(&jacobian[2])]
}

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
        let z = phi_inv_lanes([self.center[0], self.center[1]], self.d0, &[p[0], p[1], p[2]]);
        Vector2::new(z[0], z[1])
    }

    /// Dφ at p = φ(z): [e^-ρ ϑ^T ; (I - ϑ ϑ^T) / R], R = d0 + e^ρ (NOTES erratum 2).
    pub fn jacobian_at(&self, p: &Vector3<f64>) -> Matrix3x2<f64> {
        let [a, b, c] = jacobian_lanes(self.d0, &[p[0], p[1], p[2]]);
        Matrix3x2::new(a[0], a[1], b[0], b[1], c[0], c[1])
    }

    /// Dφ(p) v, as [`push_forward_lanes`] sums it.
    pub fn push_forward(&self, p: &Vector3<f64>, v: &Vector2<f64>) -> Vector3<f64> {
        let d = push_forward_lanes(&jacobian_lanes(self.d0, &[p[0], p[1], p[2]]), &[v[0], v[1]]);
        Vector3::new(d[0], d[1], d[2])
    }

    /// Dφ(z).
    pub fn jacobian(&self, z: &Vector2<f64>) -> Matrix3x2<f64> {
        self.jacobian_at(&self.phi(z))
    }
}
