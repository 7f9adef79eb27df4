//! `--set key=value`: one value of the scenario replaced from the command line. Keys are the
//! scenario file's, dotted for tables (`perturbation.amplitude`); values are TOML (`0.2`, `[3, 2, 1]`,
//! `"flow"`), with a bare word taken as a string. A table value is merged into the table it
//! replaces (`perturbation={amplitude = 0}` changes the amplitude and keeps the radius), as
//! every front (the command line, Python's `set=`, the server's `"set"`) means it; one that
//! names another variant (`system.obstacle={shape = "box", ...}`) replaces it.
//!
//! Keys and values are bounded where they are read: a scenario is a few levels deep, and a key of
//! thousands of dotted parts (or a value of thousands of nested brackets) would otherwise be built
//! into a structure whose recursive handling overflows the stack.

use crate::error::InputError;

/// The most parts of a dotted key (`system.obstacle.radius` has 3).
pub const MAX_KEY_PARTS: usize = 8;

/// The most levels of nested arrays and tables in one value (`[[1, 2], [3, 4]]` has 2).
pub const MAX_VALUE_DEPTH: usize = 16;

/// Applies each `key=value` to `table`.
pub fn apply_overrides(table: &mut toml::Table, sets: &[String]) -> Result<(), InputError> {
    for set in sets {
        let (path, value) = parse_set(set)?;
        apply(table, &path, value).map_err(|why| InputError::new(format!("--set {}", shown(set)), why))?;
    }
    Ok(())
}

/// A `--set` in messages: long ones cut (a refused key may be kilobytes long).
fn shown(set: &str) -> String {
    if set.chars().count() <= 80 { set.to_string() } else { format!("{}...", set.chars().take(77).collect::<String>()) }
}

/// `key=value` as the key's parts and the value, checked (see the module's notes).
pub fn parse_set(set: &str) -> Result<(Vec<String>, toml::Value), InputError> {
    let field = || format!("--set {}", shown(set));
    let Some((key, value)) = set.split_once('=') else {
        return Err(InputError::new(field(), "expected key=value, e.g. --set epsilon=0.1"));
    };
    if set.contains(['\n', '\r']) {
        return Err(InputError::new(field(), "holds a line break; give one key=value per --set (a second line would otherwise be dropped or read as another key)"));
    }
    let path = key_path(key.trim()).map_err(|why| InputError::new(field(), why))?;
    let value = parse_value(value.trim()).map_err(|why| InputError::new(field(), why))?;
    Ok((path, value))
}

/// The parts of a dotted key, at most [`MAX_KEY_PARTS`], none empty.
pub fn key_path(key: &str) -> Result<Vec<String>, String> {
    if key.is_empty() {
        return Err("the key is empty".into());
    }
    let parts = key.split('.').count();
    if parts > MAX_KEY_PARTS {
        return Err(format!("the key has {parts} dotted parts; a scenario's keys have at most {MAX_KEY_PARTS} (e.g. system.obstacle.radius)"));
    }
    let path: Vec<String> = key.split('.').map(|p| p.trim().to_string()).collect();
    if path.iter().any(|p| p.is_empty()) {
        return Err("a part of the dotted key is empty".into());
    }
    Ok(path)
}

/// Sets `path` of `table` to `value`, creating the tables on the way; a table value is merged
/// into an existing table (recursively), anything else replaces what was there.
pub fn apply(table: &mut toml::Table, path: &[String], value: toml::Value) -> Result<(), String> {
    check_depth(&value, path.len())?;
    let (last, parents) = path.split_last().ok_or("the key is empty")?;
    let mut node = &mut *table;
    for part in parents {
        let entry = node.entry(part.clone()).or_insert_with(|| toml::Value::Table(Default::default()));
        node = match entry {
            toml::Value::Table(t) => t,
            _ => return Err(format!("`{part}` is not a table")),
        };
    }
    match (node.get_mut(last.as_str()), value) {
        // A start distribution is one variant table (`kind` decides its keys): a new one
        // replaces the scenario's whole.
        (Some(toml::Value::Table(old)), toml::Value::Table(new)) if path != ["start"] => merge(old, new),
        (_, value) => {
            node.insert(last.clone(), value);
        }
    }
    Ok(())
}

/// Merges `new` into `old`: tables into tables, recursively; other values replace. A table that
/// names another variant than the one it replaces (`shape = "box"` for a disk obstacle) replaces
/// it whole: the variant decides which keys the table has.
fn merge(old: &mut toml::Table, new: toml::Table) {
    if new.get("shape").is_some_and(|s| Some(s) != old.get("shape")) {
        *old = new;
        return;
    }
    for (k, v) in new {
        match (old.get_mut(&k), v) {
            (Some(toml::Value::Table(o)), toml::Value::Table(n)) => merge(o, n),
            (_, v) => {
                old.insert(k, v);
            }
        }
    }
}

/// Refuses a value nested more than [`MAX_VALUE_DEPTH`] levels (with the key's own `above`), checked
/// without recursion.
pub fn check_depth(value: &toml::Value, above: usize) -> Result<(), String> {
    let mut stack = vec![(value, above)];
    while let Some((v, depth)) = stack.pop() {
        if depth > MAX_VALUE_DEPTH + MAX_KEY_PARTS {
            return Err(format!("the value is nested more than {MAX_VALUE_DEPTH} levels deep; a scenario's values are a few levels at most"));
        }
        match v {
            toml::Value::Array(items) => stack.extend(items.iter().map(|i| (i, depth + 1))),
            toml::Value::Table(t) => stack.extend(t.values().map(|i| (i, depth + 1))),
            _ => {}
        }
    }
    Ok(())
}

/// The deepest nesting of `[` and `{` in TOML text outside its strings: checked before the text
/// is parsed, so that a value of thousands of brackets is refused, not recursed into.
pub fn bracket_depth(text: &str) -> usize {
    let (mut depth, mut deepest, mut quote, mut escaped) = (0usize, 0usize, None::<char>, false);
    for c in text.chars() {
        match quote {
            Some(q) => {
                if escaped {
                    escaped = false;
                } else if c == '\\' && q == '"' {
                    escaped = true;
                } else if c == q {
                    quote = None;
                }
            }
            None => match c {
                '"' | '\'' => quote = Some(c),
                '[' | '{' => {
                    depth += 1;
                    deepest = deepest.max(depth);
                }
                ']' | '}' => depth = depth.saturating_sub(1),
                _ => {}
            },
        }
    }
    deepest
}

/// The most parts of a dotted key in TOML text (a `[table.header]` or a `key.sub = ...` line),
/// read line by line outside quotes; checked, with [`bracket_depth`], before a scenario's text is
/// parsed.
pub fn key_parts_in(text: &str) -> usize {
    let mut most = 0;
    for line in text.lines() {
        let line = line.trim_start();
        let key = match line.strip_prefix('[') {
            Some(header) => header.trim_start_matches('[').split(']').next().unwrap_or(""),
            None => line.split('=').next().unwrap_or(""),
        };
        if key.starts_with('#') {
            continue;
        }
        let (mut parts, mut quote) = (1, None::<char>);
        for c in key.chars() {
            match (quote, c) {
                (None, '"' | '\'') => quote = Some(c),
                (Some(q), c) if c == q => quote = None,
                (None, '.') => parts += 1,
                _ => {}
            }
        }
        most = most.max(parts);
    }
    most
}

/// Refuses TOML text whose keys or values are deeper than a scenario's can be, before it is
/// parsed (see the module's notes).
pub fn check_text_depth(text: &str) -> Result<(), String> {
    if key_parts_in(text) > MAX_KEY_PARTS {
        return Err(format!("a key has more than {MAX_KEY_PARTS} dotted parts; a scenario's keys have at most {MAX_KEY_PARTS} (e.g. system.obstacle.radius)"));
    }
    if bracket_depth(text) > MAX_VALUE_DEPTH {
        return Err(format!("a value is nested more than {MAX_VALUE_DEPTH} levels deep; a scenario's values are a few levels at most"));
    }
    Ok(())
}

/// A TOML value, or the text itself as a string (a bare word: `--set solver.priority=flow`); a
/// number TOML cannot hold is refused, not taken for a string.
fn parse_value(text: &str) -> Result<toml::Value, String> {
    if bracket_depth(text) > MAX_VALUE_DEPTH {
        return Err(format!("the value is nested more than {MAX_VALUE_DEPTH} levels deep; a scenario's values are a few levels at most"));
    }
    if let Some(v) = format!("v = {text}").parse::<toml::Table>().ok().and_then(|mut t| if t.len() == 1 { t.remove("v") } else { None }) {
        return Ok(v);
    }
    let digits = text.trim_start_matches(['+', '-']).replace('_', "");
    if !digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit()) {
        return Err(format!("{text} is an integer beyond what a scenario holds (TOML integers are -2^63..=2^63 - 1 = 9223372036854775807)"));
    }
    if text.parse::<f64>().is_ok() {
        return Err(format!("{text} is not a number TOML can hold (write it as 1e300 or 0.5, say)"));
    }
    Ok(toml::Value::String(text.to_string()))
}
