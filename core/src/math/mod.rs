//! Layer 1, the mathematics: nothing here knows an example, a scenario file or a recording.
//!
//! [`hybrid`] is a generic hybrid system (C, F, D, G) on a hybrid time domain (t, j) and its
//! solver; [`manifold`] the spaces; [`synergy`] the synergistic potentials V_q and the q-logic μ;
//! [`obstacle`] parry's shapes and the chart φ of eq. (24); [`uncertainty`] the unknown directions
//! θ (the automaton (14)) and measurement noise; [`plant`] the plants of eq. (16); [`perturbation`]
//! the adversarial pull; [`controller`] the laws; [`rng`] the seeded random source of every draw;
//! [`level_sets`] the level sets of a function of the plane (the figures' contours of V_q);
//! [`lanes`] arithmetic on one value or on a SIMD register of them, and the one sine both use;
//! [`expression`] the formulas a user types for a system of their own; [`scratch`] the buffers
//! a stage works in.

pub mod controller;
pub mod expression;
pub mod hybrid;
pub mod lanes;
pub mod level_sets;
pub mod manifold;
pub mod obstacle;
pub mod perturbation;
pub mod plant;
pub mod rng;
pub mod scratch;
pub mod synergy;
pub mod uncertainty;
