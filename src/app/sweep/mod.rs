//! Studies over many runs: the ε-sweep against the averaged system (Theorem 2), Monte Carlo
//! success rates from uniformly drawn initial states (global practical stability), and the
//! splitting of a study into shards for a cluster.

pub mod eps;
pub mod eps_seeds;
pub mod grid;
pub mod monte_carlo;
pub mod noise;
pub mod shards;
pub mod starts;
pub mod stats;

use crate::error::InputError;
use crate::simulation::scenario::{Prepared, Source, prepare};

/// A variant of `source`: the same scenario with some fields changed, checked again.
pub fn variant(source: &Source, change: impl FnOnce(&mut crate::simulation::scenario::ScenarioConfig)) -> Result<Prepared, InputError> {
    let mut config = source.config.clone();
    change(&mut config);
    prepare(Source { config, origin: source.origin.clone(), registry: source.registry.clone(), stop: source.stop.clone() })
}

/// The most values a study's list (`--factors`, `--levels`, `--deltas`) may hold.
pub const MAX_LIST: usize = 1000;

/// Checks a study's list of values before anything runs: at least one, at most [`MAX_LIST`], each
/// finite and `ok` (`allowed` says which), and none twice (a value given twice would run its
/// cell twice and count it double in the tables and figures).
pub fn check_list(flag: &str, values: &[f64], what: &str, ok: impl Fn(f64) -> bool, allowed: &str) -> Result<(), InputError> {
    use crate::simulation::checks::num;
    if values.is_empty() || values.len() > MAX_LIST {
        return Err(InputError::new(flag, format!("give 1 to {MAX_LIST} {what}, got {}", values.len())));
    }
    for (k, &v) in values.iter().enumerate() {
        if !(v.is_finite() && ok(v)) {
            return Err(InputError::new(flag, format!("{what} must be {allowed}, got {}", num(v))));
        }
        if let Some(first) = values[..k].iter().position(|&w| w == v) {
            return Err(InputError::new(flag, format!("{} is given twice (values {} and {}); each of the {what} is run once", num(v), first + 1, k + 1)));
        }
    }
    Ok(())
}
