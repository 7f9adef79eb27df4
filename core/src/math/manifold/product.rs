//! The product M1 × M2 of two embedded manifolds, embedded in R^(N1 + N2) by stacking the
//! coordinates p = (p1, p2): T_p(M1 × M2) = T_p1 M1 × T_p2 M2, so projection and retraction act on each
//! block alone. The torus T² = S1 × S1 ⊂ R^4 of the two-link arm is `Product<UnitSphere, UnitSphere, 2, 2>`.
//!
//! Rust has no arithmetic on const generics yet, so the ambient dimension N is the trait's
//! parameter, `Manifold<N>`, and N = N1 + N2 is checked when the code is compiled (a mismatched N
//! fails to build, naming the dimensions).

use nalgebra::SVector;

use super::Manifold;

/// M1 × M2 with M1 ⊂ R^N1 and M2 ⊂ R^N2.
///
/// ```
/// use nalgebra::Vector4;
/// use synseek_core::math::manifold::{Manifold, Product, UnitSphere};
///
/// let torus = Product::<UnitSphere, UnitSphere, 2, 2>::new(UnitSphere, UnitSphere);
/// let p = torus.retract(&Vector4::new(3.0, 4.0, 0.0, -2.0));
/// assert_eq!(p, Vector4::new(0.6, 0.8, 0.0, -1.0));
/// // A tangent vector of T² has no radial part in either circle.
/// let v = torus.project_tangent(&p, &Vector4::new(1.0, 1.0, 1.0, 1.0));
/// assert!((v[0] * p[0] + v[1] * p[1]).abs() < 1e-15 && (v[2] * p[2] + v[3] * p[3]).abs() < 1e-15);
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Product<M1, M2, const N1: usize, const N2: usize> {
    /// M1, on the coordinates 0..N1.
    pub first: M1,
    /// M2, on the coordinates N1..N1 + N2.
    pub second: M2,
}

impl<M1, M2, const N1: usize, const N2: usize> Product<M1, M2, N1, N2> {
    /// M1 × M2.
    pub fn new(first: M1, second: M2) -> Self {
        Product { first, second }
    }
}

/// Fails to compile unless N = N1 + N2.
pub(crate) const fn check_dims<const N1: usize, const N2: usize, const N: usize>() {
    assert!(N == N1 + N2, "a product of R^N1 and R^N2 lives in R^(N1 + N2): N must equal N1 + N2");
}

/// The blocks (p1, p2) of p ∈ R^N.
pub fn split<T: nalgebra::Scalar + Copy, const N1: usize, const N2: usize, const N: usize>(p: &SVector<T, N>) -> (SVector<T, N1>, SVector<T, N2>) {
    const { check_dims::<N1, N2, N>() };
    (p.fixed_rows::<N1>(0).into_owned(), p.fixed_rows::<N2>(N1).into_owned())
}

/// p = (p1, p2) ∈ R^N.
pub fn join<const N1: usize, const N2: usize, const N: usize>(p1: &SVector<f64, N1>, p2: &SVector<f64, N2>) -> SVector<f64, N> {
    const { check_dims::<N1, N2, N>() };
    let mut p = SVector::<f64, N>::zeros();
    p.fixed_rows_mut::<N1>(0).copy_from(p1);
    p.fixed_rows_mut::<N2>(N1).copy_from(p2);
    p
}

impl<M1, M2, const N1: usize, const N2: usize, const N: usize> Manifold<N> for Product<M1, M2, N1, N2>
where
    M1: Manifold<N1>,
    M2: Manifold<N2>,
{
    fn project_tangent(&self, p: &SVector<f64, N>, v: &SVector<f64, N>) -> SVector<f64, N> {
        let ((p1, p2), (v1, v2)) = (split::<f64, N1, N2, N>(p), split::<f64, N1, N2, N>(v));
        join(&self.first.project_tangent(&p1, &v1), &self.second.project_tangent(&p2, &v2))
    }

    fn retract(&self, p: &SVector<f64, N>) -> SVector<f64, N> {
        let (p1, p2) = split::<f64, N1, N2, N>(p);
        join(&self.first.retract(&p1), &self.second.retract(&p2))
    }
}
