//! Rust work run with the GIL released, so that other Python threads and Jupyter's kernel go on,
//! while the calling thread still answers Ctrl-C: it waits in slices of [`POLL`], and between
//! slices it checks Python's signals (a pending KeyboardInterrupt sets synseek's interrupt flag,
//! which the solvers poll, and is raised once the work has stopped) and reports progress.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::Duration;

use pyo3::prelude::*;
use synseek::simulation::interrupt::INTERRUPTED;

/// How often the waiting thread looks at Python's signals and the progress counter: well within
/// the second that Ctrl-C may take.
pub const POLL: Duration = Duration::from_millis(100);

/// Progress of a study: `callback(done, total)` with `done` read from the counter that the work
/// increments (from any thread).
pub struct Progress<'a, 'py> {
    /// Called with `(done, total)` when `done` changed.
    pub callback: &'a Bound<'py, PyAny>,
    /// The number of steps.
    pub total: usize,
    /// Incremented by the work.
    pub done: &'a AtomicUsize,
}

/// Runs `work` on its own thread with the GIL released, until it returns; see the module doc.
pub fn run<T: Send>(py: Python<'_>, progress: Option<Progress<'_, '_>>, work: impl FnOnce() -> T + Send) -> PyResult<T> {
    std::thread::scope(|scope| {
        let (done_tx, mut done_rx) = mpsc::channel::<()>();
        let handle = scope.spawn(move || {
            let out = work();
            let _ = done_tx.send(());
            out
        });
        let mut reported = usize::MAX;
        let mut failure: Option<PyErr> = None;
        loop {
            let (rx, finished) = py.detach(move || {
                let finished = !matches!(done_rx.recv_timeout(POLL), Err(mpsc::RecvTimeoutError::Timeout));
                (done_rx, finished)
            });
            done_rx = rx;
            if let Some(p) = &progress
                && failure.is_none()
            {
                let k = p.done.load(Ordering::Relaxed);
                if k != reported {
                    reported = k;
                    if let Err(e) = p.callback.call1((k, p.total)) {
                        failure = Some(e);
                    }
                }
            }
            if finished {
                break;
            }
            if failure.is_none()
                && let Err(e) = py.check_signals()
            {
                failure = Some(e);
            }
            if failure.is_some() {
                // Stop the solvers, as a first SIGINT does in the command line, and wait for them.
                INTERRUPTED.store(true, Ordering::SeqCst);
            }
        }
        let out = py.detach(|| handle.join());
        if failure.is_some() {
            INTERRUPTED.store(false, Ordering::SeqCst);
        }
        match (failure, out) {
            (Some(e), _) => Err(e),
            (None, Ok(v)) => Ok(v),
            (None, Err(_)) => Err(pyo3::exceptions::PyRuntimeError::new_err("synseek: internal error (a worker thread panicked)")),
        }
    })
}
