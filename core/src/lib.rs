//! synseek's layers that need no recording: the mathematics, the paper's examples and one run
//! (Abdelgalil and Poveda, "Hybrid Minimum-Seeking in Synergistic Lyapunov Functions"). The
//! `synseek` crate re-exports each module at the same path (`synseek::math` is
//! `synseek_core::math`) and adds the recordings, the studies and the command line on top.
//!
//! 1. [`math`]: a generic hybrid system (C, F, D, G) and its solver ([`math::hybrid`]), the
//!    manifolds, the synergistic potentials and the q-logic ([`math::synergy`]), the unknown
//!    directions θ and measurement noise ([`math::uncertainty`]), obstacles, plants and the control
//!    laws ([`math::controller`]), and the SIMD lanes' numbers and models ([`math::lanes`]).
//! 2. [`example`]: the paper's five examples (and the [`example::scene`]s they are drawn on).
//! 3. [`simulation`]: one run: scenario files and the registry of examples
//!    ([`simulation::scenario`]), the closed loop, the solver's sampler into a
//!    [`simulation::trace`], a run's [`simulation::summary`], ensembles in lanes.
//!
//! A crate that runs systems and reads their traces, without writing recordings, depends on this
//! crate alone and builds without Rerun's tree:
//!
//! ```
//! let source = synseek_core::simulation::scenario::load(Some("circle"), None, &["t_end=2.0".to_string()]).unwrap();
//! let scenario = synseek_core::simulation::scenario::prepare(source).unwrap();
//! let out = scenario.run(synseek_core::math::controller::Law::Hybrid);
//! assert_eq!(out.trace.termination, synseek_core::math::hybrid::Termination::TimeReached);
//! ```
#![warn(missing_docs)]

pub mod error;
pub mod example;
#[doc(hidden)]
pub mod internals;
pub mod math;
pub mod simulation;

/// The linear algebra crate synseek's types are written in, re-exported so that a user's
/// `SVector` is synseek's (no second, mismatched version of nalgebra).
pub use nalgebra;
