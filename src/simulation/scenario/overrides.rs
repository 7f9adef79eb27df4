//! `--set key=value`: one value of the scenario replaced from the command line. Keys are the
//! scenario file's, dotted for tables (`perturbation.amplitude`); values are TOML (`0.2`, `[3, 2, 1]`,
//! `"flow"`), with a bare word taken as a string.

use crate::error::InputError;

/// Applies each `key=value` to `table`.
pub fn apply_overrides(table: &mut toml::Table, sets: &[String]) -> Result<(), InputError> {
    for set in sets {
        let Some((key, value)) = set.split_once('=') else {
            return Err(InputError::new(format!("--set {set}"), "expected key=value, e.g. --set epsilon=0.1"));
        };
        let (key, value) = (key.trim(), value.trim());
        let path: Vec<&str> = key.split('.').collect();
        if key.is_empty() || path.iter().any(|p| p.is_empty()) {
            return Err(InputError::new(format!("--set {set}"), "the key is empty"));
        }
        let parsed = parse_value(value);
        let mut node = &mut *table;
        for part in &path[..path.len() - 1] {
            let entry = node.entry(part.to_string()).or_insert_with(|| toml::Value::Table(Default::default()));
            node = match entry {
                toml::Value::Table(t) => t,
                _ => {
                    return Err(InputError::new(format!("--set {set}"), format!("`{part}` is not a table")));
                }
            };
        }
        node.insert(path[path.len() - 1].to_string(), parsed);
    }
    Ok(())
}

/// A TOML value, or the text itself as a string.
fn parse_value(text: &str) -> toml::Value {
    format!("v = {text}")
        .parse::<toml::Table>()
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(text.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sets_nested_values_with_toml_types() {
        let mut t: toml::Table = "a = 1\n[b]\nc = 2.0".parse().unwrap();
        apply_overrides(&mut t, &["a=3".into(), "b.c=[1, 2]".into(), "d=flow".into()]).unwrap();
        assert_eq!(t["a"].as_integer(), Some(3));
        assert_eq!(t["b"]["c"].as_array().map(|a| a.len()), Some(2));
        assert_eq!(t["d"].as_str(), Some("flow"));
        assert!(apply_overrides(&mut t, &["novalue".into()]).is_err());
        assert!(apply_overrides(&mut t, &["a.x=1".into()]).is_err());
    }
}
