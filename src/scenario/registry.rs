//! The built-in examples, registered in one list: the name a scenario file's `example = "..."`
//! gives, the paper's claim the report checks, and the builder that turns a parsed scenario into a
//! runnable example. Adding an example is its own files (`example/<name>.rs` for the mathematics,
//! `scenario/builders/<name>.rs` for its checks and registration) and one line in [`EXAMPLES`].

use std::sync::Arc;

use super::builders;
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

/// Every built-in example, in the order `synseek list` shows them.
pub const EXAMPLES: &[Registration] = &[
    builders::circle::REGISTRATION,
    builders::sphere::REGISTRATION,
    builders::so3::REGISTRATION,
    builders::holonomic::REGISTRATION,
    builders::nonholonomic::REGISTRATION,
];

/// The registration of example `name`, or an error that lists the registered ones.
pub fn find(name: &str) -> Result<&'static Registration, String> {
    EXAMPLES.iter().find(|r| r.name == name).ok_or_else(|| {
        let names: Vec<&str> = EXAMPLES.iter().map(|r| r.name).collect();
        format!("unknown example `{name}`; the registered ones are: {}", names.join(", "))
    })
}
