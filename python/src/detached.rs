//! Rust work run with the GIL released, so that other Python threads and Jupyter's kernel go on,
//! while the calling thread still answers Ctrl-C: it waits in slices of [`POLL`], and between
//! slices it checks Python's signals and reports progress.
//!
//! Each call has a stop flag of its own, which its runs poll (none of them polls the process's):
//! a call that is stopped (its Ctrl-C, its progress callback raising) stops itself only, and
//! raises; a call beside it in another thread goes on and returns whole. Python delivers Ctrl-C to
//! the main thread only; the package's SIGINT handler counts it ([`sigint`]), and a call in any
//! other thread that sees the count move stops too, with a `KeyboardInterrupt` of its own.
//!
//! Each call's work runs on a thread pool of its own, ended with the call: a process that forks
//! after a call (`multiprocessing` with `fork`) has no pool in the child whose threads the fork
//! did not copy, which would wait for them for ever.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::Duration;

use pyo3::prelude::*;
use synseek::simulation::interrupt::Stop;

/// How often the waiting thread looks at Python's signals and the progress counter: well within
/// the second that Ctrl-C may take.
pub const POLL: Duration = Duration::from_millis(100);

/// SIGINTs the package's handler has seen (see the module's notes).
static SIGINTS: AtomicU64 = AtomicU64::new(0);

/// Counts one SIGINT (called by the package's SIGINT handler, in the main thread).
pub fn sigint() {
    SIGINTS.fetch_add(1, Ordering::SeqCst);
}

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

/// Runs `work` (given this call's stop) on its own thread and thread pool with the GIL released,
/// until it returns; see the module's notes.
pub fn run<T: Send>(py: Python<'_>, progress: Option<Progress<'_, '_>>, work: impl FnOnce(Stop) -> T + Send) -> PyResult<T> {
    let flag = Arc::new(AtomicBool::new(false));
    let stop = Stop::own(flag.clone());
    let sigints = SIGINTS.load(Ordering::SeqCst);
    let main = py.import("threading").and_then(|t| Ok(t.call_method0("current_thread")?.is(&t.call_method0("main_thread")?))).unwrap_or(true);
    std::thread::scope(|scope| {
        let (done_tx, mut done_rx) = mpsc::channel::<()>();
        let handle = scope.spawn(move || {
            let out = match rayon::ThreadPoolBuilder::new().thread_name(|k| format!("synseek-py-{k}")).build() {
                Ok(pool) => Ok(pool.install(|| work(stop))),
                Err(e) => Err(e),
            };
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
            if failure.is_none() {
                if main {
                    if let Err(e) = py.check_signals() {
                        failure = Some(e);
                    }
                } else if SIGINTS.load(Ordering::SeqCst) != sigints {
                    failure = Some(pyo3::exceptions::PyKeyboardInterrupt::new_err("interrupted (Ctrl-C): the synseek call in this thread stopped"));
                }
            }
            if failure.is_some() {
                // Stop this call's runs only, and wait for them.
                flag.store(true, Ordering::SeqCst);
            }
        }
        let out = py.detach(|| handle.join());
        match (failure, out) {
            (Some(e), _) => Err(e),
            (None, Ok(Ok(v))) => Ok(v),
            (None, Ok(Err(e))) => Err(pyo3::exceptions::PyRuntimeError::new_err(format!("synseek: cannot start the call's threads: {e}"))),
            (None, Err(_)) => Err(pyo3::exceptions::PyRuntimeError::new_err("synseek: internal error (a worker thread panicked)")),
        }
    })
}
