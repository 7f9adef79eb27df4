//! synseek: hybrid minimum-seeking control under unknown, switching control directions
//! (Abdelgalil and Poveda, "Hybrid Minimum-Seeking in Synergistic Lyapunov Functions"), simulated
//! on hybrid time domains and written to Rerun recordings.
//!
//! The crate is in layers, each using only those below it; the first three are the crate
//! `synseek-core` (in `core/`, which builds without Rerun), re-exported here at the same paths:
//!
//! 1. [`math`]: a generic hybrid system (C, F, D, G) and its solver ([`math::hybrid`]), the
//!    manifolds, the synergistic potentials and the q-logic ([`math::synergy`]), the unknown
//!    directions θ and measurement noise ([`math::uncertainty`]), obstacles, plants and the control
//!    laws ([`math::controller`]), and the SIMD lanes' numbers and models ([`math::lanes`]).
//! 2. [`example`]: the paper's five examples (and the [`example::scene`]s they are drawn on).
//! 3. [`simulation`]: one run: scenario files and the registry of examples
//!    ([`simulation::scenario`]), the closed loop, the solver's sampler into a
//!    [`simulation::trace`], a run's [`simulation::summary`], ensembles in lanes.
//! 4. [`io`]: recordings ([`io::record`]), hybrid arcs ([`io::export`]), files written whole, live
//!    streams.
//! 5. [`app`]: what the commands do, as library calls: [`app::run`], `serve`, the studies
//!    ([`app::sweep`], [`app::study`]), `report`, [`app::bench`]; and on top the command line
//!    itself (`cli`, feature `cli`).
//!
//! Every item has one path, its layer's (`synseek::math::manifold::UnitSphere`); [`prelude`] holds
//! the dozen names a system of one's own starts from.
//!
//! # A hybrid system of your own
//!
//! As in the HyEQ toolbox, a system is its four data: the flow map F, the jump map G, and the
//! flow and jump sets C and D as guards (`x ∈ C ⇔ flow_guard >= 0`). The solver does the rest.
//! A ball falling from 1 m bounces when it reaches the floor (h <= 0 and v <= 0):
//!
//! ```
//! use synseek::prelude::*;
//!
//! struct Ball;
//!
//! impl HybridSystem<2> for Ball {
//!     type Discrete = ();
//!     fn flow_map(&self, _t: f64, x: &SVector<f64, 2>, _d: &()) -> SVector<f64, 2> {
//!         SVector::<f64, 2>::new(x[1], -9.81) // h' = v, v' = -g
//!     }
//!     fn jump_map(&self, _t: f64, s: &State<2, ()>) -> State<2, ()> {
//!         State { x: SVector::<f64, 2>::new(0.0, -0.8 * s.x[1]), d: () } // restitution 0.8
//!     }
//!     fn flow_guard(&self, _t: f64, s: &State<2, ()>) -> f64 {
//!         s.x[0] // C = {h >= 0}
//!     }
//!     fn jump_guard(&self, _t: f64, s: &State<2, ()>) -> f64 {
//!         (-s.x[0]).min(-s.x[1]) // D = {h <= 0, v <= 0}
//!     }
//! }
//!
//! let opts = SolverOptions { step: 1e-3, t_end: 0.5, ..SolverOptions::default() };
//! let end = simulate(&Ball, State { x: SVector::<f64, 2>::new(1.0, 0.0), d: () }, &opts, &mut NoObserver);
//! assert_eq!(end.time.j, 1); // one bounce, at t = sqrt(2 / g) = 0.4515 s
//! assert!(end.state.x[1] > 0.0);
//! ```
//!
//! # A built-in scenario from code
//!
//! ```
//! use synseek::prelude::*;
//!
//! let source = synseek::simulation::scenario::load(Some("circle"), None, &["t_end=2.0".to_string()]).unwrap();
//! let scenario = synseek::simulation::scenario::prepare(source).unwrap();
//! let traces: Vec<Trace> = scenario.config.controllers.iter().map(|&law| scenario.run(law).trace).collect();
//! assert!(traces.iter().all(|t| t.termination == Termination::TimeReached));
//! // Written whole (through a temporary file), readable by the Rerun viewer and `synseek inspect`.
//! let path = std::env::temp_dir().join(format!("synseek-doc-{}.rrd", std::process::id()));
//! synseek::io::record::write_recording(&path, scenario.name(), &scenario.scene(), &traces, &synseek::io::record::RecordOptions::default()).unwrap();
//! let info = synseek::io::record::inspect(&path).unwrap();
//! assert!(info.entities.iter().any(|e| e.path == "/hybrid/V"));
//! # std::fs::remove_file(&path).unwrap();
//! ```
//!
//! A system on a manifold with unknown control directions implements [`math::plant::Plant`],
//! [`math::synergy::PotentialFamily`] and [`example::Example`], and runs with [`simulation::run`]; the
//! crate's `examples/` folder holds complete programs.
#![warn(missing_docs)]

/// synseek's version (the crate's), as `--version` and the Python front say it.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

pub mod app;
#[cfg(feature = "cli")]
pub mod cli;
pub mod io;
/// The layers that need no recording, from their own crate (`synseek-core`, which builds without
/// Rerun), at the same paths as the rest.
pub use synseek_core::{error, example, math, simulation};

/// The linear algebra crate synseek's types are written in, re-exported so that a user's
/// `SVector` is synseek's (no second, mismatched version of nalgebra).
pub use synseek_core::nalgebra;

/// The Rerun SDK synseek records with (pinned to 0.36.3), re-exported so that a user's own
/// logging into synseek's recordings (as `examples/two_link_arm/arm.rs` draws the arm) uses the same
/// version.
pub use rerun;

/// What a user's program needs to write and run a system of its own, in one import:
/// `use synseek::prelude::*;`. Everything else is at its layer's path.
pub mod prelude {
    pub use crate::example::{Example, StudyExample};
    pub use crate::math::controller::Law;
    pub use crate::math::hybrid::{HybridSystem, NoObserver, SolverOptions, State, Termination, simulate};
    pub use crate::math::manifold::Manifold;
    pub use crate::math::plant::Plant;
    pub use crate::math::synergy::PotentialFamily;
    pub use crate::simulation::trace::Trace;
    pub use crate::simulation::{RunSettings, run};
    pub use nalgebra::SVector;
}
