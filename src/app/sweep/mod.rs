//! Studies over many runs: the ε-sweep against the averaged system (Theorem 2), Monte Carlo
//! success rates from uniformly drawn initial states (global practical stability), and the
//! splitting of a study into shards for a cluster.

pub mod eps;
pub mod eps_seeds;
pub mod monte_carlo;
pub mod noise;
pub mod shards;
pub mod stats;

use crate::error::InputError;
use crate::simulation::scenario::{Prepared, Source, prepare};

/// A variant of `source`: the same scenario with some fields changed, checked again.
pub fn variant(source: &Source, change: impl FnOnce(&mut crate::simulation::scenario::ScenarioConfig)) -> Result<Prepared, InputError> {
    let mut config = source.config.clone();
    change(&mut config);
    prepare(Source { config, origin: source.origin.clone(), registry: source.registry.clone() })
}
