//! The Rerun SDK's own messages (a viewer that went away, data it dropped, a stream it could not
//! deliver) on standard error, through the SDK's logger. `RUST_LOG` chooses how much, as for any
//! Rust program (e.g. `RUST_LOG=debug`); without it, warnings and errors only, so that a normal run
//! prints nothing but its tables.

use rerun::external::re_log;

/// The level without `RUST_LOG`.
pub const DEFAULT_LEVEL: &str = "warn";

/// Installs the logger once for the process (later calls do nothing). Colours only on a terminal,
/// and not when `NO_COLOR` is set to anything, the empty string too (the SDK's formatter takes an
/// empty `NO_COLOR` as unset, as no-color.org now reads; a user who writes `NO_COLOR=` means no
/// colour): `NO_COLOR=1` is set here for the formatter in both cases.
pub fn install() {
    let asked = std::env::var_os("NO_COLOR").is_some_and(|v| v.is_empty());
    if asked || (!std::io::IsTerminal::is_terminal(&std::io::stderr()) && std::env::var_os("NO_COLOR").is_none()) {
        // SAFETY: called from `cli::main` before any thread is started.
        unsafe { std::env::set_var("NO_COLOR", "1") };
    }
    re_log::setup_logging_with_filter(&re_log::log_filter_from_env_or_default(DEFAULT_LEVEL));
}
