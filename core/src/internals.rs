//! Items private to their modules that the crate's own tests (`tests/unit`) check directly. The
//! tests live outside the crate so that `cargo test` does not compile all of it a second time
//! for a test harness (see Cargo.toml). Not part of the API: hidden from the docs, free to change.

pub use crate::example::nonholonomic::mu as nonholonomic_mu;
pub use crate::math::expression::program::Step;
pub use crate::math::hybrid::solver::grid_after;
pub use crate::math::lanes::exp::{MAX_ARG, MIN_ARG};
pub use crate::math::obstacle::convert::{from_parry, pose, to_parry};
pub use crate::math::uncertainty::bounds::{ROUNDING, check_dwell};
pub use crate::simulation::interrupt::TEMPORARY;
