//! What registering an example takes: its name, the paper's claim for it (or the user's), a builder
//! from a parsed scenario to a runnable example, and the scenario files it brings. The paper's five
//! examples are registered with exactly this type (see `scenario::builders`), as a user's are.

use std::sync::Arc;

use serde::de::DeserializeOwned;

use super::{Checker, Dimensions, ScenarioConfig};
use crate::error::InputError;
use crate::example::StudyExample;
use crate::math::lanes::model::LaneModel;
use crate::math::plant::Plant;
use crate::math::synergy::PotentialFamily;
use crate::simulation::{Runnable, Typed};

/// The builder of a registration: checks the example's own table (`[system]`) of a scenario and
/// builds the example.
pub type Builder = fn(&ScenarioConfig, &Checker) -> Result<Built, InputError>;

/// An example as the registry knows it.
#[derive(Debug, Clone)]
pub struct Registration {
    /// The value of `example = "..."` in scenario files.
    pub name: &'static str,
    /// The claim its runs test (for the paper's examples, the section and figure), as the report
    /// states it.
    pub claim: &'static str,
    /// Checks the example's parameters of a scenario and builds the example.
    pub build: Builder,
    /// Its built-in scenario files, `(name, TOML text)`, in the order `list` and `run all` show
    /// them; each must say `example = "<name>"` and pass the checks when the registry is built.
    pub scenarios: Vec<(&'static str, &'static str)>,
}

impl Registration {
    /// A registration without scenario files.
    pub fn new(name: &'static str, claim: &'static str, build: Builder) -> Self {
        Registration { name, claim, build, scenarios: Vec::new() }
    }

    /// Adds a built-in scenario (`include_str!` of its file, so that it ships in the binary).
    pub fn scenario(mut self, name: &'static str, toml: &'static str) -> Self {
        self.scenarios.push((name, toml));
        self
    }
}

/// A built example and the shape its generic fields are checked against.
#[derive(Debug, Clone)]
pub struct Built {
    /// The example, of whatever dimension.
    pub example: Arc<dyn Runnable>,
    /// Its numbers of directions, oscillators and modes, and the family's δ range.
    pub shape: Dimensions,
}

impl Built {
    /// Erases a typed example on `manifold` (its name, for messages). The numbers of directions,
    /// oscillators and modes, and the δ range, come from the plant, the law's inputs and the
    /// family; every direction may switch (see [`Built::holding`]). Only examples with what the
    /// studies need ([`StudyExample`]) can be registered. A plant may have any number of inputs.
    pub fn new<const N: usize, E>(example: E, manifold: &'static str) -> Result<Built, InputError>
    where
        E: StudyExample<N> + std::fmt::Debug + Send + Sync + 'static,
    {
        Self::erase(Typed::new(example), manifold)
    }

    /// [`Built::new`] for an example with a lane model: its studies step their runs in SIMD lanes
    /// (`simulation::lanes`), with the same results.
    pub fn with_lanes<const N: usize, E>(example: E, manifold: &'static str) -> Result<Built, InputError>
    where
        E: StudyExample<N> + LaneModel<N> + std::fmt::Debug + Send + Sync + 'static,
    {
        Self::erase(Typed::with_lanes(example), manifold)
    }

    fn erase<const N: usize, E>(typed: Typed<N, E>, manifold: &'static str) -> Result<Built, InputError>
    where
        E: StudyExample<N> + std::fmt::Debug + Send + Sync + 'static,
    {
        let example = &typed.example;
        // A start the example's chart cannot hold (a vehicle's p0 of 1e306 maps to infinity) is
        // refused here, naming p0, before any map is evaluated on it.
        for (what, state) in [("initial state (from p0)", example.initial()), ("target state", example.target())] {
            if state.iter().any(|x| !x.is_finite()) {
                return Err(InputError::new("example", format!("its {what} on {manifold} is {:?}, not finite: give a start p0 of finite coordinates within the example's range", state.as_slice())));
            }
        }
        let displacement = example.displacement();
        if let Some(d) = &displacement {
            // The contract of `Displacement`, on the example's own start and target: a user's
            // displacement that does not fit its space is refused here, not in a run.
            let manifold_of = example.plant().manifold();
            let off = |q: &nalgebra::SVector<f64, N>| crate::math::manifold::Manifold::distance_to(manifold_of, q);
            crate::math::uncertainty::displacement::check(&**d, &[example.initial(), example.target()], &off)
                .map_err(|why| InputError::new("example", format!("on {manifold}, {why} (Example::displacement)")))?;
        }
        let oscillators = crate::math::controller::oscillators_used(&example.es_inputs());
        let directions = example.plant().directions();
        let family = example.family();
        let shape = Dimensions { directions, switching: vec![true; directions], oscillators, delta_range: family.delta_range(), modes: family.modes(), manifold, displaces: displacement.is_some() };
        Ok(Built { example: Arc::new(typed), shape })
    }

    /// The same, with direction `i` (0-based) held at its θ(0): the automaton never switches it
    /// (the holonomic vehicle's θ_2 = 1).
    pub fn holding(mut self, i: usize) -> Self {
        self.shape.switching[i] = false;
        self
    }
}

/// The example's own table `[system]` of scenario `c`, parsed into its typed parameters `T`
/// (declare `T` with `#[serde(deny_unknown_fields)]`): a key `T` does not have is refused naming
/// `system.<key>` and the example.
pub fn system_params<T: DeserializeOwned>(c: &ScenarioConfig, ck: &Checker) -> Result<T, InputError> {
    toml::Value::Table(c.system.clone()).try_into::<T>().map_err(|e: toml::de::Error| {
        let field = super::refused_field::<T>(&c.system, e.message()).map_or("system".to_string(), |f| format!("system.{f}"));
        InputError::new(format!("{}: {field}", ck.origin), format!("{} (the parameters of example = \"{}\")", e.message(), c.example))
    })
}
