//! The body of `POST /api/runs`, read into the [`Selection`] that `synseek run` builds from its
//! command line, so that a run asked for over HTTP is checked by the same code and refused with
//! the same messages (the field and the allowed range).

use serde::Deserialize;

use crate::error::InputError;
use crate::simulation::scenario::{Registry, Selection};

/// A run as the API takes it: a built-in scenario by name or a whole scenario as TOML text, and
/// what `run` takes on its command line. Unknown keys are refused.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunSpec {
    /// A registered scenario (`synseek list`).
    #[serde(default)]
    pub scenario: Option<String>,
    /// A whole scenario as TOML text, in place of `scenario`.
    #[serde(default)]
    pub toml: Option<String>,
    /// A whole scenario as a JSON object (its tables as objects: `{"name": ..., "example":
    /// "custom", "system": {...}}`), in place of `scenario`.
    #[serde(default)]
    pub config: Option<serde_json::Map<String, serde_json::Value>>,
    /// Overrides as `--set` takes them: dotted keys and their values (`{"epsilon": 0.1}`).
    #[serde(default)]
    pub set: serde_json::Map<String, serde_json::Value>,
    /// The controllers to run side by side (default: the scenario's).
    #[serde(default)]
    pub controllers: Option<Vec<String>>,
    /// The seed of the θ generator.
    #[serde(default)]
    pub seed: Option<u64>,
    /// The horizon in seconds.
    #[serde(default)]
    pub t_end: Option<f64>,
}

/// Reads a request body (JSON) into a [`RunSpec`]; a body that is not one is refused naming what
/// is wrong and where.
pub fn parse(body: &[u8]) -> Result<RunSpec, InputError> {
    serde_json::from_slice(body).map_err(|e| {
        let what = e.to_string();
        // serde names the field of a type error but not of a missing or unknown one precisely
        // enough for a form: add what the body may hold.
        InputError::new("body", format!("{what}; expected a JSON object with \"scenario\" (a name), \"toml\" (a whole scenario as TOML text) or \"config\" (a whole scenario as an object), and optionally \"set\", \"controllers\", \"seed\", \"t_end\""))
    })
}

/// The selection `spec` asks for, on `registry`; nothing is loaded or checked yet (that is
/// `prepare`'s, as for `run`).
pub fn selection(registry: &Registry, spec: &RunSpec) -> Result<Selection, InputError> {
    let (names, config_text) = match (&spec.scenario, &spec.toml, &spec.config) {
        (Some(name), None, None) => (vec![name.clone()], None),
        (None, Some(text), None) => (Vec::new(), Some(text.clone())),
        (None, None, Some(object)) => (Vec::new(), Some(scenario_text(object)?)),
        (None, None, None) => {
            return Err(InputError::new("body", "give \"scenario\" (a name, see GET /api/scenarios), \"toml\" (a whole scenario as TOML text) or \"config\" (a whole scenario as an object)"));
        }
        _ => return Err(InputError::new("body", "give one of \"scenario\" (a name), \"toml\" (a whole scenario) and \"config\" (a whole scenario as an object), not two of them")),
    };
    if let Some(seed) = spec.seed
        && seed > i64::MAX as u64
    {
        return Err(InputError::new("seed", format!("must be an integer in 0..=2^63 - 1 (a TOML integer), got {seed}")));
    }
    let sets = spec.set.iter().map(|(k, v)| assignment(k, v)).collect::<Result<Vec<_>, _>>()?;
    Ok(Selection { registry: registry.clone(), names, config: None, config_text, sets, seed: spec.seed, t_end: spec.t_end, controllers: spec.controllers.clone(), stop: None })
}

/// A whole scenario sent as a JSON object, as the TOML text of its file (what the loader reads):
/// a value TOML cannot hold (`null`) is refused naming its key.
fn scenario_text(object: &serde_json::Map<String, serde_json::Value>) -> Result<String, InputError> {
    let lines = object
        .iter()
        .map(|(k, v)| Ok(format!("{} = {}", toml::Value::String(k.clone()), toml_literal(v).map_err(|why| InputError::new(format!("config.{k}"), why))?)))
        .collect::<Result<Vec<_>, InputError>>()?;
    Ok(lines.join("\n") + "\n")
}

/// `key=value` in `--set`'s syntax, the value written as TOML.
fn assignment(key: &str, value: &serde_json::Value) -> Result<String, InputError> {
    let field = format!("set.{key}");
    if key.is_empty() || key.contains(['=', '\n', '\r']) {
        return Err(InputError::new(field, "a key is a dotted name such as epsilon or perturbation.amplitude"));
    }
    let literal = toml_literal(value).map_err(|why| InputError::new(field, why))?;
    Ok(format!("{key}={literal}"))
}

/// A JSON value as a TOML value's text; `null` has none.
fn toml_literal(value: &serde_json::Value) -> Result<String, String> {
    use serde_json::Value as J;
    Ok(match value {
        J::Null => return Err("null is not a value; leave the key out to keep the scenario's".into()),
        J::Bool(b) => b.to_string(),
        J::Number(n) => {
            if n.is_f64() {
                // TOML needs a decimal point or an exponent for a float; Rust's shortest round trip
                // gives one except for whole numbers.
                let x = n.as_f64().unwrap_or(f64::NAN);
                if x.fract() == 0.0 && x.is_finite() && !format!("{x}").contains(['e', '.']) { format!("{x}.0") } else { format!("{x}") }
            } else {
                n.to_string()
            }
        }
        J::String(s) => toml::Value::String(s.clone()).to_string(),
        J::Array(items) => format!("[{}]", items.iter().map(toml_literal).collect::<Result<Vec<_>, _>>()?.join(", ")),
        J::Object(map) => {
            let fields = map.iter().map(|(k, v)| Ok(format!("{} = {}", toml::Value::String(k.clone()), toml_literal(v)?))).collect::<Result<Vec<_>, String>>()?;
            format!("{{ {} }}", fields.join(", "))
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn json_values_become_the_toml_that_set_takes() {
        let spec =
            parse(br#"{"scenario": "circle", "set": {"epsilon": 0.1, "delta": 1, "perturbation.amplitude": 0.0, "name": "a \"b\"", "theta0": [1, -1], "noise": {"kind": "uniform", "logic": 0.01}}}"#)
                .unwrap();
        let s = selection(&Registry::builtin(), &spec).unwrap();
        let mut sets = s.sets.clone();
        sets.sort();
        assert_eq!(sets, ["delta=1", "epsilon=0.1", "name='a \"b\"'", "noise={ \"kind\" = \"uniform\", \"logic\" = 0.01 }", "perturbation.amplitude=0.0", "theta0=[1, -1]"]);
        // Every one of them is read back by the scenario loader as the value that was sent.
        let loaded = Registry::builtin().load(Some("circle"), None, &s.sets).unwrap().config;
        assert_eq!((loaded.epsilon, loaded.delta, loaded.name.as_str(), loaded.perturbation.amplitude), (0.1, 1.0, "a \"b\"", 0.0));
        assert_eq!(loaded.noise.unwrap().logic, 0.01);
    }

    #[test]
    fn bodies_that_are_not_runs_are_refused_naming_what_is_wrong() {
        for (body, says) in [
            (&br#"{"scenario": "circle", "epsilon": 0.1}"#[..], "unknown field `epsilon`"),
            (br#"{"scenario": "circle", "seed": -1}"#, "seed"),
            (br#"{"scenario": "circle""#, "EOF"),
            (br#"[1]"#, "expected"),
        ] {
            let e = parse(body).unwrap_err();
            assert!(e.to_string().contains(says), "{body:?}: {e}");
        }
        let spec = |json: &str| selection(&Registry::builtin(), &parse(json.as_bytes()).unwrap());
        assert!(spec(r#"{}"#).unwrap_err().message.contains("give \"scenario\""));
        assert!(spec(r#"{"scenario": "circle", "toml": "x = 1"}"#).unwrap_err().message.contains("not two of them"));
        assert_eq!(spec(r#"{"scenario": "circle", "set": {"epsilon": null}}"#).unwrap_err().context, "set.epsilon");
        assert_eq!(spec(r#"{"scenario": "circle", "set": {"a=b": 1}}"#).unwrap_err().context, "set.a=b");
        assert!(spec(r#"{"scenario": "circle", "seed": 9223372036854775808}"#).unwrap_err().message.contains("2^63"));
    }
}
