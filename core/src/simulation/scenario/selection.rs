//! Which scenarios a command runs and how they are changed: the library form of the options that
//! `run`, `serve` and the sweeps share (built-in names or a file, `--set` overrides, and the
//! shorthands `--seed`, `--t-end`, `--controllers`, which are overrides too).

use std::path::PathBuf;

use super::{Registry, Source};
use crate::error::InputError;
use crate::math::controller::Law;

/// The scenarios of a request and their overrides.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Selection {
    /// Where the scenarios and their examples are registered (default: the paper's).
    pub registry: Registry,
    /// Built-in scenario names, or `all` (empty when `config` is given).
    pub names: Vec<String>,
    /// A scenario file that replaces the built-in defaults.
    pub config: Option<PathBuf>,
    /// A scenario as TOML text, in place of a file (the library's and Python's `config=`).
    pub config_text: Option<String>,
    /// `key=value` overrides in TOML syntax (dotted keys for tables).
    pub sets: Vec<String>,
    /// The seed of the θ generator (and of a study).
    pub seed: Option<u64>,
    /// The horizon in seconds.
    pub t_end: Option<f64>,
    /// The controllers to run side by side, by name; `None` keeps the scenario's.
    pub controllers: Option<Vec<String>>,
    /// What the runs stop on instead of the process's signal flag (a Python call's own flag).
    pub stop: Option<crate::simulation::interrupt::Stop>,
}

impl Selection {
    /// One built-in scenario with its defaults.
    pub fn builtin(name: &str) -> Self {
        Selection { names: vec![name.to_string()], ..Selection::default() }
    }

    /// Every override as `key=value`: the `sets`, then the shorthands.
    pub fn overrides(&self) -> Result<Vec<String>, InputError> {
        let mut sets = self.sets.clone();
        if let Some(seed) = self.seed {
            sets.push(format!("seed={seed}"));
        }
        if let Some(t) = self.t_end {
            sets.push(format!("t_end={}", toml::Value::Float(t))); // TOML spells NaN `nan`
        }
        if let Some(list) = &self.controllers {
            for name in list {
                if Law::parse(name).is_none() {
                    let known: Vec<&str> = Law::ALL.iter().map(|l| l.name()).collect();
                    return Err(InputError::new("--controllers", format!("unknown controller `{name}`; choose from {}", known.join(", "))));
                }
            }
            let quoted: Vec<String> = list.iter().map(|n| format!("\"{n}\"")).collect();
            sets.push(format!("controllers=[{}]", quoted.join(", ")));
        }
        Ok(sets)
    }

    /// Loads every scenario named (`all` is every built-in one of the registry, in `run all`'s
    /// order), or the file.
    pub fn load_all(&self) -> Result<Vec<Source>, InputError> {
        let mut sources = self.load_sources()?;
        if let Some(stop) = &self.stop {
            for s in &mut sources {
                s.stop = stop.clone();
            }
        }
        Ok(sources)
    }

    fn load_sources(&self) -> Result<Vec<Source>, InputError> {
        let sets = self.overrides()?;
        if let Some(text) = &self.config_text {
            if self.config.is_some() || !self.names.is_empty() {
                return Err(InputError::new("config", "give one of: scenario names, a scenario file, a scenario text"));
            }
            return Ok(vec![self.registry.load_text(text, &sets)?]);
        }
        match (&self.config, self.names.as_slice()) {
            (Some(path), []) => Ok(vec![self.registry.load(None, Some(path), &sets)?]),
            (Some(_), _) => Err(InputError::new("--config", "give either scenario names or --config FILE, not both")),
            (None, []) => Err(InputError::new("scenario", "name scenarios (see `synseek list`), `all`, or give --config FILE")),
            (None, names) => {
                if names.len() > 1 && names.iter().any(|n| n == "all") {
                    let others: Vec<&str> = names.iter().filter(|n| *n != "all").map(String::as_str).collect();
                    return Err(InputError::new("scenario", format!("`all` is every scenario; give it alone, or name the scenarios without it (got also {})", others.join(", "))));
                }
                let names: Vec<&str> = if names.iter().any(|n| n == "all") { self.registry.scenario_names() } else { names.iter().map(String::as_str).collect() };
                names.iter().map(|n| self.registry.load(Some(n), None, &sets)).collect()
            }
        }
    }

    /// Loads the one scenario a study names (`command` is named in the message otherwise).
    pub fn load_one(&self, command: &str) -> Result<Source, InputError> {
        let one = match (&self.config, self.names.as_slice()) {
            _ if self.config_text.is_some() => true,
            (Some(_), []) => true,
            (Some(_), _) => return Err(InputError::new("--config", "give either a scenario name or --config FILE, not both")),
            (None, [name]) => name != "all",
            (None, _) => false,
        };
        if !one {
            return Err(InputError::new(command, "takes exactly one scenario: name one (see `synseek list`) or give --config FILE"));
        }
        Ok(self.load_all()?.remove(0))
    }
}
