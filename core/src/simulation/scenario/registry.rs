//! The registry: the examples a program knows and their built-in scenarios. It is a value, so the
//! command line, the studies, the report and `serve` all work on whatever a program registers:
//! [`Registry::builtin`] holds the paper's five examples, registered as a user's would be, and
//! [`Registry::with`] adds one (a user's own system) after checking its scenarios.

use std::path::Path;
use std::sync::{Arc, LazyLock};

pub use super::registration::{Built, Registration};
use super::{Prepared, Source, builders, migrate_moved_keys, overridden, parse_table};
use crate::error::InputError;

/// The registered examples and scenarios; cheap to clone (shared).
#[derive(Clone)]
pub struct Registry(Arc<Inner>);

struct Inner {
    examples: Vec<Registration>,
    /// Every built-in scenario: (name, TOML text, example), in registration order.
    scenarios: Vec<(&'static str, &'static str, &'static str)>,
    /// The program whose command line serves these systems (its binary's name; "synseek" by
    /// default): what its messages, `--version` and REPORT.md's commands call it.
    program: String,
}

static BUILTIN: LazyLock<Registry> =
    LazyLock::new(|| builders::builtin().into_iter().try_fold(Registry::empty(), Registry::with).unwrap_or_else(|e| panic!("the paper's registrations are refused by their own checks: {e}")));

impl Registry {
    /// No examples, no scenarios: a program that registers only its own systems starts here.
    pub fn empty() -> Registry {
        Registry(Arc::new(Inner { examples: Vec::new(), scenarios: Vec::new(), program: "synseek".into() }))
    }

    /// The paper's five examples and their ten scenarios (the figures' and the escapes'), and
    /// `custom` (a system typed in a scenario file).
    pub fn builtin() -> Registry {
        BUILTIN.clone()
    }

    /// This registry and `registration`. Refused (naming the registration) if its name or one of
    /// its scenarios' names is taken, or if one of its scenarios does not pass its checks.
    pub fn with(self, registration: Registration) -> Result<Registry, InputError> {
        let who = format!("registration `{}`", registration.name);
        if self.0.examples.iter().any(|r| r.name == registration.name) {
            return Err(InputError::new(who, "an example of this name is registered already"));
        }
        let mut inner = Inner { examples: self.0.examples.clone(), scenarios: self.0.scenarios.clone(), program: self.0.program.clone() };
        for (name, text) in &registration.scenarios {
            if inner.scenarios.iter().any(|(n, _, _)| n == name) || *name == "all" {
                return Err(InputError::new(who, format!("its scenario `{name}` has the name of another scenario (or `all`)")));
            }
            inner.scenarios.push((name, text, registration.name));
        }
        let names: Vec<&'static str> = registration.scenarios.iter().map(|(n, _)| *n).collect();
        inner.examples.push(registration.clone());
        let registry = Registry(Arc::new(inner));
        for name in names {
            let checked = registry.load(Some(name), None, &[]).and_then(|s| {
                if s.config.example != registration.name {
                    return Err(InputError::new(format!("built-in scenario {name}: example"), format!("is `{}`; a registration's scenarios are of its own example", s.config.example)));
                }
                super::prepare(s)
            });
            if let Err(e) = checked {
                return Err(InputError::new(format!("{who}: {}", e.context), e.message));
            }
        }
        Ok(registry)
    }

    /// The same systems, served by the program `program` (see [`Registry::program`]).
    pub fn named(self, program: &str) -> Registry {
        if self.0.program == program {
            return self;
        }
        Registry(Arc::new(Inner { examples: self.0.examples.clone(), scenarios: self.0.scenarios.clone(), program: program.to_string() }))
    }

    /// The program's name in messages, `--version` and the commands REPORT.md shows.
    pub fn program(&self) -> &str {
        &self.0.program
    }

    /// The registered examples, in registration order.
    pub fn examples(&self) -> &[Registration] {
        &self.0.examples
    }

    /// The registration of example `name`, or an error that lists the registered ones.
    pub fn find(&self, name: &str) -> Result<&Registration, String> {
        self.0.examples.iter().find(|r| r.name == name).ok_or_else(|| {
            let names: Vec<&str> = self.0.examples.iter().map(|r| r.name).collect();
            format!("unknown example `{name}`; the registered ones are: {}", names.join(", "))
        })
    }

    /// Names of the built-in scenarios, in the order `list` and `run all` show them.
    pub fn scenario_names(&self) -> Vec<&'static str> {
        self.0.scenarios.iter().map(|(n, _, _)| *n).collect()
    }

    /// The TOML table of built-in scenario `name` (with old keys moved where they belong now).
    pub fn scenario_table(&self, name: &str) -> Result<toml::Table, InputError> {
        let Some((_, text, _)) = self.0.scenarios.iter().find(|(n, _, _)| *n == name) else {
            return Err(InputError::new("scenario", format!("unknown scenario `{name}`; the built-in ones are: {}", self.scenario_names().join(", "))));
        };
        let origin = format!("built-in scenario {name}");
        let mut table = parse_table(text, &origin)?;
        migrate_moved_keys(&mut table, &origin)?;
        Ok(table)
    }

    /// Loads a scenario (a built-in by name, or the file `file`), applies `--set` overrides, parses
    /// it. The source remembers this registry, so that [`super::prepare`] finds its example.
    pub fn load(&self, name: Option<&str>, file: Option<&Path>, sets: &[String]) -> Result<Source, InputError> {
        let (table, origin) = match (file, name) {
            (Some(path), _) => (super::file_table(path)?, path.display().to_string()),
            (None, Some(name)) => (self.scenario_table(name)?, format!("built-in scenario {name}")),
            (None, None) => return Err(InputError::new("scenario", "name a scenario or give --config FILE")),
        };
        self.source(table, origin, sets)
    }

    /// A scenario given as TOML text (the format of a scenario file), with `sets` applied; messages
    /// call it "the scenario text".
    pub fn load_text(&self, text: &str, sets: &[String]) -> Result<Source, InputError> {
        let origin = TEXT_ORIGIN.to_string();
        self.source(super::text_table(text, &origin)?, origin, sets)
    }

    fn source(&self, table: toml::Table, origin: String, sets: &[String]) -> Result<Source, InputError> {
        let what = if sets.is_empty() { origin.clone() } else { format!("{origin} (with the command line's overrides)") };
        let config = overridden(table, sets, &what)?;
        Ok(Source { config, origin, registry: self.clone(), stop: crate::simulation::interrupt::Stop::on_signal() })
    }

    /// Built-in scenario `name` with its defaults, to change with [`Source`]'s typed setters.
    pub fn scenario(&self, name: &str) -> Result<Source, InputError> {
        self.load(Some(name), None, &[])
    }

    /// Loads and checks built-in scenario `name` with its defaults.
    pub fn prepare(&self, name: &str) -> Result<Prepared, InputError> {
        super::prepare(self.load(Some(name), None, &[])?)
    }
}

/// How messages name a scenario given as text ([`Registry::load_text`]).
pub const TEXT_ORIGIN: &str = "the scenario text";

impl std::fmt::Debug for Registry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let examples: Vec<&str> = self.0.examples.iter().map(|r| r.name).collect();
        f.debug_struct("Registry").field("examples", &examples).field("scenarios", &self.scenario_names()).finish()
    }
}

/// Two registries are equal if they hold the same examples and the same scenario texts.
impl PartialEq for Registry {
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.0, &other.0)
            || (self.0.scenarios == other.0.scenarios
                && self.0.examples.len() == other.0.examples.len()
                && self.0.examples.iter().zip(&other.0.examples).all(|(a, b)| a.name == b.name && std::ptr::fn_addr_eq(a.build, b.build)))
    }
}

impl Default for Registry {
    /// The paper's examples ([`Registry::builtin`]).
    fn default() -> Self {
        Registry::builtin()
    }
}
