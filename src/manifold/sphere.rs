//! The unit sphere S^{N-1} = {p ∈ R^N : |p| = 1}: the circle S1 (N = 2) of Section 4.1 and the
//! sphere S2 (N = 3) of Section 4.3.

use nalgebra::SVector;

use super::Manifold;

/// S^{N-1}, with T_pS = {v : <v, p> = 0}.
#[derive(Debug, Clone, Copy, Default)]
pub struct Sphere;

impl<const N: usize> Manifold<N> for Sphere {
    fn project_tangent(&self, p: &SVector<f64, N>, v: &SVector<f64, N>) -> SVector<f64, N> {
        v - p * p.dot(v)
    }

    fn retract(&self, p: &SVector<f64, N>) -> SVector<f64, N> {
        p / p.norm()
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::Vector3;

    use super::*;

    #[test]
    fn projection_is_tangent_and_idempotent() {
        let p = Vector3::new(1.0, 2.0, 2.0) / 3.0;
        let v = Vector3::new(0.3, -1.0, 0.7);
        let pv = Sphere.project_tangent(&p, &v);
        assert!(pv.dot(&p).abs() < 1e-15);
        assert!((Sphere.project_tangent(&p, &pv) - pv).norm() < 1e-15);
        assert!((Sphere.retract(&(p * 1.3)) - p).norm() < 1e-15);
    }
}
