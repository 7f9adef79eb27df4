//! The manifolds M the plants evolve on, embedded in an ambient R^N with its Euclidean metric
//! (paper, Section 4): each gives the projection onto T_pM, a retraction back onto M after every
//! solver step, and the ambient distance used for targets and perturbations. The vehicles' R × S1
//! (and R × S1 × S1 with the heading) are the images of the plane under φ of eq. (24).

pub mod catalogue;
mod cylinder;
pub mod product;
pub mod rotation;
pub mod sampler;
mod sphere;

pub use catalogue::Catalogued;
pub use cylinder::Cylinder;
pub use product::Product;
pub use rotation::SO3;
pub use sphere::{UnitSphere, exp_as, exp_as_lanes};

use nalgebra::SVector;

/// An embedded submanifold M ⊂ R^N.
///
/// # Example
///
/// The circle of radius 2 in the plane, written as a user would:
///
/// ```
/// use nalgebra::{SVector, Vector2};
/// use synseek_core::math::manifold::Manifold;
///
/// struct BigCircle;
/// impl Manifold<2> for BigCircle {
///     fn project_tangent(&self, p: &SVector<f64, 2>, v: &SVector<f64, 2>) -> SVector<f64, 2> {
///         v - p * (p.dot(v) / p.norm_squared())
///     }
///     fn retract(&self, p: &SVector<f64, 2>) -> SVector<f64, 2> {
///         p * (2.0 / p.norm())
///     }
/// }
///
/// let p = Vector2::new(0.0, 2.0);
/// assert_eq!(BigCircle.project_tangent(&p, &Vector2::new(1.0, 1.0)), Vector2::new(1.0, 0.0));
/// assert_eq!(BigCircle.retract(&Vector2::new(0.0, 0.5)), p);
/// assert_eq!(BigCircle.distance_to(&Vector2::new(3.0, 0.0)), 1.0);
/// ```
pub trait Manifold<const N: usize> {
    /// Orthogonal projection of `v` onto the tangent space T_pM.
    fn project_tangent(&self, p: &SVector<f64, N>, v: &SVector<f64, N>) -> SVector<f64, N>;

    /// The nearest point of M to `p` (used after each step: integration leaves M by O(h^5)).
    fn retract(&self, p: &SVector<f64, N>) -> SVector<f64, N>;

    /// How far `p` is from M, for validating initial states.
    fn distance_to(&self, p: &SVector<f64, N>) -> f64 {
        (self.retract(p) - p).norm()
    }
}
