//! synseek's integration tests, one crate (one link of rerun) with a module per concern.

mod arm;
mod cli;
mod escape;
mod examples;
mod export;
mod faults;
mod golden;
mod live;
mod load;
mod noise;
mod pipes;
mod properties;
mod recording;
mod registry;
mod settings;
mod studies;
mod vehicles;
mod web;

use synseek::scenario::{self, Prepared};

/// A built-in scenario with `--set` overrides, checked and ready to run.
pub fn prepared(name: &str, sets: &[&str]) -> Prepared {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    scenario::prepare(scenario::load(Some(name), None, &sets).expect("loads")).expect("valid")
}
