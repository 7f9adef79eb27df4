//! The obstacle O of Sections 4.2 and 4.5, modelled with parry: its true shape (from the scenario
//! file), the ball z_O + d0 B that bounds it (what the controller avoids, Assumption 6), the
//! clearance of the vehicle's disk to the true shape, and the diffeomorphism φ of eq. (24) that
//! maps the plane outside the ball onto R × S1.

mod clearance;
pub(crate) mod convert;
pub mod diffeomorphism;
mod shape;

pub use clearance::Obstacle;
pub use diffeomorphism::Diffeomorphism;
pub use shape::{ShapeConfig, ShapeError};
