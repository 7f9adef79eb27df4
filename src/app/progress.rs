//! Progress bars for the long commands (`report`, `sweep eps`, `sweep monte-carlo`): drawn on
//! standard error when it is a terminal, and nothing at all otherwise (logs and CI stay clean).

use std::io::IsTerminal;

use indicatif::ProgressBar;

/// A bar of `len` steps, hidden unless standard error is a terminal.
pub fn bar(len: u64) -> ProgressBar {
    if std::io::stderr().is_terminal() { ProgressBar::new(len) } else { ProgressBar::hidden() }
}
