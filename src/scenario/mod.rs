//! Scenarios: where their parameters come from (built-in defaults, a file, `--set` overrides), and
//! the checks that refuse bad values before anything runs.

mod build;
mod builders;
mod config;
mod overrides;
mod registration;
pub mod registry;
mod selection;
pub mod robustness;
mod validate;

pub use build::{Prepared, prepare};
pub use config::{BUILTIN, PerturbationConfig, ScenarioConfig, SolverConfig};
pub use registry::{Built, EXAMPLES, Registration};
pub use selection::Selection;
pub use overrides::apply_overrides;
pub use validate::{Checker, Shape, validate_common};

use std::path::Path;

use crate::error::InputError;

/// A scenario's parsed configuration and where it came from (for messages).
#[derive(Debug, Clone)]
pub struct Source {
    /// The parsed configuration.
    pub config: ScenarioConfig,
    /// "built-in scenario circle" or the file's path.
    pub origin: String,
}

/// Names of the built-in scenarios, in the order `run all` runs them.
pub fn builtin_names() -> Vec<&'static str> {
    BUILTIN.iter().map(|(n, _)| *n).collect()
}

/// The TOML table of a built-in scenario.
pub fn builtin_table(name: &str) -> Result<toml::Table, InputError> {
    let Some((_, text)) = BUILTIN.iter().find(|(n, _)| *n == name) else {
        return Err(InputError::new(
            "scenario",
            format!("unknown scenario `{name}`; the built-in ones are: {}", builtin_names().join(", ")),
        ));
    };
    parse_table(text, &format!("built-in scenario {name}"))
}

/// The TOML table of a scenario file.
pub fn file_table(path: &Path) -> Result<toml::Table, InputError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| InputError::new(path.display().to_string(), format!("cannot read the scenario file: {e}")))?;
    parse_table(&text, &path.display().to_string())
}

fn parse_table(text: &str, origin: &str) -> Result<toml::Table, InputError> {
    text.parse::<toml::Table>()
        .map_err(|e| InputError::new(origin, format!("not a valid TOML document: {}", e.message())))
}

/// Loads a scenario (a built-in by name, or `--config FILE`), applies `--set` overrides, parses it.
pub fn load(name: Option<&str>, file: Option<&Path>, sets: &[String]) -> Result<Source, InputError> {
    let (mut table, origin) = match (file, name) {
        (Some(path), _) => (file_table(path)?, path.display().to_string()),
        (None, Some(name)) => (builtin_table(name)?, format!("built-in scenario {name}")),
        (None, None) => return Err(InputError::new("scenario", "name a scenario or give --config FILE")),
    };
    apply_overrides(&mut table, sets)?;
    let config: ScenarioConfig = toml::Value::Table(table.clone()).try_into().map_err(|e: toml::de::Error| {
        let what = if sets.is_empty() { origin.clone() } else { format!("{origin} (with --set)") };
        match refused_field(&table, e.message()) {
            Some(field) => InputError::new(format!("{what}: {field}"), e.message().to_string()),
            None => InputError::new(what, e.message().to_string()),
        }
    })?;
    Ok(Source { config, origin })
}

/// The dotted key of the field a scenario table is refused for (with `message`). Deserialising a
/// table in memory says what is wrong but not where; deserialising its text again gives the
/// error's position, and the key written at that position (under its `[table]` header) is the
/// field. If the text is not refused the same way, the field is the top-level key without which
/// the table is accepted or only misses that key.
fn refused_field(table: &toml::Table, message: &str) -> Option<String> {
    let doc = toml::to_string(table).ok()?;
    if let Err(e) = toml::from_str::<ScenarioConfig>(&doc)
        && e.message() == message
        && let Some(field) = e.span().and_then(|span| field_at(&doc, span.start))
    {
        return Some(field);
    }
    table.keys().find(|k| {
        let mut without = table.clone();
        without.remove(*k);
        match toml::Value::Table(without).try_into::<ScenarioConfig>() {
            Ok(_) => true,
            Err(e) => e.message() == format!("missing field `{k}`"),
        }
    }).cloned()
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

