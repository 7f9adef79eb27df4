//! Progress bars for the long commands (`report`, `sweep eps`, `sweep monte-carlo`): drawn on
//! standard error when it is a terminal, and nothing at all otherwise (logs and CI stay clean).

use std::io::IsTerminal;

use indicatif::ProgressBar;

/// A bar of `len` steps, hidden unless standard error is a terminal.
pub fn bar(len: u64) -> ProgressBar {
    if std::io::stderr().is_terminal() { ProgressBar::new(len) } else { ProgressBar::hidden() }
}

/// Where a study says how far it is: a bar on the command line's terminal, counters a server's
/// `GET /api/studies/{id}` reads. The study calls [`Tally::begin`] once with its number of units
/// (runs, or cells' runs), then [`Tally::tick`] after each.
pub trait Tally: Sync {
    /// The study has `total` units.
    fn begin(&self, total: u64);
    /// One more unit is done.
    fn tick(&self);
    /// The study has ended (its files are being written).
    fn end(&self) {}
}

impl Tally for ProgressBar {
    fn begin(&self, total: u64) {
        self.set_length(total);
    }

    fn tick(&self) {
        self.inc(1);
    }

    fn end(&self) {
        self.finish_and_clear();
    }
}
