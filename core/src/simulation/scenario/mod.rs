//! Scenarios: where their parameters come from (built-in defaults, a file, `--set` overrides), and
//! the checks that refuse bad values before anything runs.

mod build;
pub mod builders;
mod config;
pub mod overrides;
mod registration;
pub mod registry;
pub mod robustness;
mod selection;
mod validate;

pub use build::{Prepared, prepare};
pub use config::{PerturbationConfig, ScenarioConfig, SolverConfig, StartCenter, StartConfig};
pub use overrides::apply_overrides;
pub use registration::system_params;
pub use registry::{Built, Registration, Registry};
pub use selection::Selection;
pub use validate::{Checker, Dimensions, validate_common};

use std::path::Path;

use crate::error::InputError;

/// A scenario's parsed configuration and where it came from (for messages).
#[derive(Debug, Clone)]
pub struct Source {
    /// The parsed configuration.
    pub config: ScenarioConfig,
    /// "built-in scenario circle" or the file's path.
    pub origin: String,
    /// The registry it was loaded from, where its example is found.
    pub registry: Registry,
    /// What its runs (and a study of it) poll to stop early: the process's signal flag, or a
    /// call's own (a Python call, a server's study).
    pub stop: crate::simulation::interrupt::Stop,
}

/// Names of the paper's built-in scenarios, in the order `run all` runs them.
pub fn builtin_names() -> Vec<&'static str> {
    Registry::builtin().scenario_names()
}

/// The TOML table of a scenario file.
pub fn file_table(path: &Path) -> Result<toml::Table, InputError> {
    let text = std::fs::read_to_string(path).map_err(|e| InputError::new(path.display().to_string(), format!("cannot read the scenario file: {e}")))?;
    text_table(&text, &path.display().to_string())
}

/// The TOML table of a scenario given as text; `origin` names it in messages.
pub fn text_table(text: &str, origin: &str) -> Result<toml::Table, InputError> {
    let mut table = parse_table(text, origin)?;
    migrate_moved_keys(&mut table, origin)?;
    Ok(table)
}

fn parse_table(text: &str, origin: &str) -> Result<toml::Table, InputError> {
    overrides::check_text_depth(text).map_err(|why| InputError::new(origin, why))?;
    text.parse::<toml::Table>().map_err(|e| InputError::new(origin, format!("not a valid TOML document: {}", e.message())))
}

/// The example's own keys that scenario files once wrote at the top level and now write in the
/// `[system]` table (parsed by the example into its own type).
pub const MOVED_TO_SYSTEM: [&str; 7] = ["p0", "target", "target_perp", "weights", "obstacle", "vehicle_radius", "psi0"];

/// Moves the keys of [`MOVED_TO_SYSTEM`] written at the top level of a file into its `[system]`
/// table, so that old files keep working; a key given in both places is refused.
fn migrate_moved_keys(table: &mut toml::Table, origin: &str) -> Result<(), InputError> {
    for key in MOVED_TO_SYSTEM {
        let Some(value) = table.remove(key) else { continue };
        let system = table.entry("system").or_insert_with(|| toml::Value::Table(Default::default()));
        let Some(system) = system.as_table_mut() else {
            return Err(InputError::new(format!("{origin}: system"), "must be a table of the example's own parameters"));
        };
        if system.contains_key(key) {
            return Err(InputError::new(format!("{origin}: {key}"), format!("is given twice, at the top level and as system.{key}; it belongs in the [system] table")));
        }
        system.insert(key.to_string(), value);
    }
    Ok(())
}

/// A `--set` of a key that moved into `[system]` (`p0=...`, `obstacle.radius=...`), written as
/// its new dotted key (`system.p0=...`), so that old command lines keep working.
fn moved_set(set: &str) -> String {
    let first = set.split(['=', '.']).next().unwrap_or("").trim();
    if MOVED_TO_SYSTEM.contains(&first) { format!("system.{}", set.trim_start()) } else { set.to_string() }
}

/// `table` with the `--set`-style overrides `sets` (old keys written as their `[system]` keys),
/// parsed; `what` names it in messages.
fn overridden(mut table: toml::Table, sets: &[impl AsRef<str>], what: &str) -> Result<ScenarioConfig, InputError> {
    let sets: Vec<String> = sets.iter().map(|s| moved_set(s.as_ref())).collect();
    apply_overrides(&mut table, &sets)?;
    toml::Value::Table(table.clone()).try_into().map_err(|e: toml::de::Error| match refused_field::<ScenarioConfig>(&table, e.message()) {
        Some(field) => InputError::new(format!("{what}: {field}"), e.message().to_string()),
        None => InputError::new(what, e.message().to_string()),
    })
}

/// Loads a scenario of the paper's registry ([`Registry::builtin`]): a built-in by name, or
/// `--config FILE`, with `--set` overrides. A program with its own registry calls
/// [`Registry::load`].
pub fn load(name: Option<&str>, file: Option<&Path>, sets: &[String]) -> Result<Source, InputError> {
    Registry::builtin().load(name, file, sets)
}

/// The dotted key of the field a scenario table is refused for (with `message`). Deserialising a
/// table in memory says what is wrong but not where; deserialising its text again gives the
/// error's position, and the key written at that position (under its `[table]` header) is the
/// field. If the text is not refused the same way, the field is the top-level key without which
/// the table is accepted or only misses that key.
fn refused_field<T: serde::de::DeserializeOwned>(table: &toml::Table, message: &str) -> Option<String> {
    let found = refused_field_at::<T>(table, message);
    // A missing field is not at any line: its name is in the message, in the table the span
    // points at (a `[table]` header), or at the top level.
    if let Some(missing) = message.strip_prefix("missing field `").and_then(|m| m.split('`').next()) {
        let is_table = |path: &str| {
            let mut node = Some(table);
            for part in path.split('.') {
                node = node.and_then(|t| t.get(part)).and_then(toml::Value::as_table);
            }
            node.is_some()
        };
        // A top-level key written as something else than a table (`obstacle = []`) whose table
        // would miss the same field: the field is inside it.
        let inside = |key: &str| {
            let mut t = table.clone();
            t.insert(key.to_string(), toml::Value::Table(toml::Table::new()));
            matches!(toml::Value::Table(t).try_into::<T>(), Err(e) if e.message() == message)
        };
        let f = found.unwrap_or_default();
        return Some(if !f.is_empty() && (is_table(&f) || (!f.contains('.') && inside(&f))) {
            format!("{f}.{missing}")
        } else {
            match f.rsplit_once('.') {
                Some((parent, _)) if is_table(parent) => format!("{parent}.{missing}"),
                _ => missing.to_string(),
            }
        });
    }
    found
}

/// The field of [`refused_field`] from the error's position in the table's text.
fn refused_field_at<T: serde::de::DeserializeOwned>(table: &toml::Table, message: &str) -> Option<String> {
    let doc = toml::to_string(table).ok()?;
    if let Err(e) = toml::from_str::<T>(&doc)
        && e.message() == message
        && let Some(field) = e.span().and_then(|span| field_at(&doc, span.start))
    {
        return Some(field);
    }
    table
        .keys()
        .find(|k| {
            let mut without = table.clone();
            without.remove(*k);
            match toml::Value::Table(without).try_into::<T>() {
                Ok(_) => true,
                Err(e) => e.message() == format!("missing field `{k}`"),
            }
        })
        .cloned()
}

/// The dotted key of the line of `doc` (a TOML document as `toml` writes it) holding `offset`.
fn field_at(doc: &str, offset: usize) -> Option<String> {
    let start = doc.get(..offset)?.rfind('\n').map_or(0, |k| k + 1);
    let line = doc[start..].lines().next()?.trim();
    let header = |l: &str| l.trim_start_matches('[').trim_end_matches(']').trim().to_string();
    if line.starts_with('[') {
        return Some(header(line));
    }
    let key = line.split_once('=')?.0.trim().trim_matches('"').to_string();
    let table = doc[..start].lines().rev().map(str::trim).find(|l| l.starts_with('[')).map(header);
    Some(match table {
        Some(t) => format!("{t}.{key}"),
        None => key,
    })
}

/// A scenario changed from code with typed setters, then checked and built with
/// [`Source::prepare`]:
///
/// ```
/// use synseek_core::math::controller::Law;
/// use synseek_core::simulation::scenario::Registry;
///
/// let scenario = Registry::builtin().scenario("circle").unwrap()
///     .t_end(2.0).seed(3).epsilon(0.2).controllers(&[Law::Hybrid]).perturbation(0.0, 0.3)
///     .prepare().unwrap();
/// assert!(scenario.run(Law::Hybrid).trace.termination.is_normal());
/// ```
impl Source {
    /// The seed of the θ schedule (and of a study's draws).
    pub fn seed(mut self, v: u64) -> Self {
        self.config.seed = v;
        self
    }
    /// The horizon in seconds.
    pub fn t_end(mut self, v: f64) -> Self {
        self.config.t_end = v;
        self
    }
    /// γ of (11).
    pub fn gamma(mut self, v: f64) -> Self {
        self.config.gamma = v;
        self
    }
    /// κ of (11).
    pub fn kappa(mut self, v: f64) -> Self {
        self.config.kappa = v;
        self
    }
    /// ε of (11).
    pub fn epsilon(mut self, v: f64) -> Self {
        self.config.epsilon = v;
        self
    }
    /// δ of the q-logic (19).
    pub fn delta(mut self, v: f64) -> Self {
        self.config.delta = v;
        self
    }
    /// The success threshold on `final_distance`.
    pub fn tolerance(mut self, v: f64) -> Self {
        self.config.tolerance = v;
        self
    }
    /// q(0).
    pub fn q0(mut self, v: usize) -> Self {
        self.config.q0 = v;
        self
    }
    /// The controllers run side by side.
    pub fn controllers(mut self, laws: &[crate::math::controller::Law]) -> Self {
        self.config.controllers = laws.to_vec();
        self
    }
    /// The adversarial pull: amplitude a (0 turns it off) and radius r.
    pub fn perturbation(mut self, amplitude: f64, radius: f64) -> Self {
        self.config.perturbation.amplitude = amplitude;
        self.config.perturbation.radius = radius;
        self
    }
    /// Key `key` of the example's own table `[system]` (e.g. `("p0", vec![1.0, 0.0])`).
    pub fn system(mut self, key: &str, value: impl Into<toml::Value>) -> Self {
        self.config.system.insert(key.to_string(), value.into());
        self
    }
    /// `--set`-style overrides (`key=value`, TOML values, dotted keys), for scripts.
    pub fn set(self, sets: &[&str]) -> Result<Self, InputError> {
        let Ok(toml::Value::Table(table)) = toml::Value::try_from(&self.config) else {
            return Err(InputError::new(&self.origin, "the scenario cannot be written as TOML"));
        };
        let config = overridden(table, sets, &format!("{} (with overrides)", self.origin))?;
        Ok(Source { config, ..self })
    }
    /// Checks the scenario and builds it (see [`prepare`]).
    pub fn prepare(self) -> Result<Prepared, InputError> {
        prepare(self)
    }
}
