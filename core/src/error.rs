//! Errors that are the user's input, not the program: they name the field (or file, or flag) and
//! what is allowed, and make the process exit with code 2.

/// A refused input: a command line, a scenario file, a value or a schedule.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{context}: {message}")]
pub struct InputError {
    /// Where: a file and field (`circle.toml: epsilon`), or a flag (`--set`).
    pub context: String,
    /// What is wrong, and what is allowed.
    pub message: String,
}

impl InputError {
    /// A refusal of `context` (a file and field, or a flag) with `message`.
    pub fn new(context: impl Into<String>, message: impl Into<String>) -> Self {
        InputError { context: context.into(), message: message.into() }
    }
}

/// `Err(InputError)` naming `field` in `context`.
pub fn refuse<T>(context: &str, field: &str, message: impl Into<String>) -> Result<T, InputError> {
    Err(InputError::new(format!("{context}: {field}"), message))
}

/// The error and its causes in one line, each said once: a context that repeats its cause's
/// words ("Broken pipe (os error 32): Broken pipe (os error 32)") is left out.
pub fn one_line(e: &anyhow::Error) -> String {
    let mut parts: Vec<String> = Vec::new();
    for cause in e.chain() {
        let text = cause.to_string();
        match parts.last_mut() {
            Some(last) if last.ends_with(&text) => {}
            Some(last) if text.ends_with(last.as_str()) || text.contains(last.as_str()) => *last = text,
            _ => parts.push(text),
        }
    }
    parts.join(": ")
}
