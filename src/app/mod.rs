//! Layer 5, the applications: what each command does, as a library call taking a request with
//! the registry it runs on: `run`, `serve`, the studies (`sweep`: the eps-sweep, Monte Carlo,
//! measurement noise; `study` and `noise_study` write their files), `report` and `bench`. The
//! command line (`crate::cli`) sits on top.

pub mod bench;
#[cfg(feature = "cli")]
pub mod noise_study;
pub(crate) mod progress;
#[cfg(feature = "cli")]
pub mod report;
pub mod run;
#[cfg(feature = "cli")]
pub mod serve;
pub mod study;
mod study_recordings;
pub mod sweep;
