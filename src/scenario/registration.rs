//! What registering a built-in example takes: its name, the paper's claim for it, and a builder
//! from a parsed scenario to a runnable example (see `registry` for the list).

use std::sync::Arc;

use super::{Checker, ScenarioConfig, Shape};
use crate::error::InputError;
use crate::example::StudyExample;
use crate::simulation::{Runnable, Typed};

/// A built-in example: every field is required, so a registration cannot forget one.
#[derive(Debug, Clone, Copy)]
pub struct Registration {
    /// The value of `example = "..."` in scenario files.
    pub name: &'static str,
    /// The paper's claim for this example (its section and figure), as the report states it.
    pub claim: &'static str,
    /// Checks the example-specific fields of a scenario and builds the example.
    pub build: fn(&ScenarioConfig, &Checker) -> Result<Built, InputError>,
}

/// A built example and the shape its generic fields are checked against.
#[derive(Debug, Clone)]
pub struct Built {
    /// The example, of whatever dimension.
    pub example: Arc<dyn Runnable>,
    /// Its numbers of directions, oscillators and modes, and the family's δ range.
    pub shape: Shape,
}

impl Built {
    /// Erases a typed example; only examples with what the studies need ([`StudyExample`]) can be
    /// built-ins.
    pub fn new<const N: usize, E>(example: E, shape: Shape) -> Built
    where
        E: StudyExample<N> + std::fmt::Debug + Send + Sync + 'static,
    {
        Built { example: Arc::new(Typed::<N, E>(example)), shape }
    }
}
