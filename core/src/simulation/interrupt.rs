//! Stopping cleanly on SIGINT, SIGTERM or SIGHUP, and the temporary files that must not outlive
//! the process.
//!
//! The first signal sets [`INTERRUPTED`], which every prepared run's solver polls between steps:
//! the runs end with `Termination::Interrupted`, what they computed is kept, and the command
//! finishes the files it writes and exits with [`EXIT_CODE`] (130, the shell's code for SIGINT). A
//! second signal does not wait: it removes the temporary files being written and exits at once.
//! Only the binary installs the handler ([`install`]), so the library never stops on its own.

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

/// Set by the first signal; polled by the solvers (through `RunSettings::interrupt`) and by the
/// commands between their stages.
pub static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// The exit code of an interrupted command.
pub const EXIT_CODE: u8 = 130;

/// Temporary files (and folders) being written, so that a second signal can remove them before
/// exiting.
#[doc(hidden)]
pub static TEMPORARY: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Child processes running for this one (`bench`'s), so that a second signal ends them too.
static CHILDREN: Mutex<Vec<u32>> = Mutex::new(Vec::new());

/// Removes a temporary file or folder, whichever `path` is.
fn remove(path: &Path) {
    if path.is_dir() {
        let _ = std::fs::remove_dir_all(path);
    } else {
        let _ = std::fs::remove_file(path);
    }
}

/// Installs the signal handler (once per process; the binary does, a library user may).
pub fn install() -> Result<(), ctrlc::Error> {
    ctrlc::set_handler(|| {
        if INTERRUPTED.swap(true, Ordering::SeqCst) {
            // Hold the lock until exit, so that no new temporary file is registered meanwhile.
            let files = TEMPORARY.lock().unwrap_or_else(|e| e.into_inner());
            for &pid in CHILDREN.lock().unwrap_or_else(|e| e.into_inner()).iter() {
                // SAFETY: kill only sends a signal to a process this one started.
                unsafe { libc::kill(pid as libc::pid_t, libc::SIGKILL) };
            }
            for f in files.iter() {
                remove(f);
            }
            let _ = writeln!(std::io::stderr(), "synseek: interrupted again; stopped at once");
            std::process::exit(EXIT_CODE.into());
        }
        let _ = writeln!(std::io::stderr(), "synseek: interrupted; stopping the runs and finishing what is being written (interrupt again to stop at once)");
    })
}

/// Whether a signal asked the process to stop.
pub fn requested() -> bool {
    INTERRUPTED.load(Ordering::SeqCst)
}

/// What a run polls between steps to stop early: the process's signal flag, and a flag of its own
/// (a server cancels one run of many with it, `DELETE /api/runs/{id}`). Either one stops it.
#[derive(Debug, Clone, Default)]
pub struct Stop {
    process: Option<&'static AtomicBool>,
    own: Option<Arc<AtomicBool>>,
}

impl Stop {
    /// Stops on the process's signal flag [`INTERRUPTED`] (what every prepared scenario does).
    pub fn on_signal() -> Self {
        Stop { process: Some(&INTERRUPTED), own: None }
    }

    /// Stops on `flag` only (a call of the Python front: its own Ctrl-C, not another call's).
    pub fn own(flag: Arc<AtomicBool>) -> Self {
        Stop { process: None, own: Some(flag) }
    }

    /// The same, and also on `flag`.
    pub fn or(mut self, flag: Arc<AtomicBool>) -> Self {
        self.own = Some(flag);
        self
    }

    /// Whether the run should stop now.
    pub fn requested(&self) -> bool {
        self.process.is_some_and(|f| f.load(Ordering::Relaxed)) || self.own.as_ref().is_some_and(|f| f.load(Ordering::Relaxed))
    }
}

impl PartialEq for Stop {
    /// The same flags (the same process flag, the same own flag).
    fn eq(&self, other: &Self) -> bool {
        self.process.is_some() == other.process.is_some()
            && match (&self.own, &other.own) {
                (Some(a), Some(b)) => Arc::ptr_eq(a, b),
                (None, None) => true,
                _ => false,
            }
    }
}

/// What a command returns when a signal stopped it before it had results to write: the
/// binary exits with [`EXIT_CODE`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("interrupted: {0}")]
pub struct Interrupted(pub String);

/// A temporary file (or folder) being written (the caller renames a file when complete). It is
/// registered for the second signal, and removed when dropped if it still exists: after a failed write, an error
/// or a panic, nothing is left behind (after a successful rename there is nothing to remove).
#[derive(Debug)]
pub struct TemporaryFile {
    path: PathBuf,
}

impl TemporaryFile {
    /// Registers `path` as a temporary file being written.
    pub fn new(path: PathBuf) -> Self {
        TEMPORARY.lock().unwrap_or_else(|e| e.into_inner()).push(path.clone());
        TemporaryFile { path }
    }

    /// Its path.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl Drop for TemporaryFile {
    fn drop(&mut self) {
        remove(&self.path);
        let mut files = TEMPORARY.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(k) = files.iter().position(|f| *f == self.path) {
            files.swap_remove(k);
        }
    }
}

/// A child process of this one, registered so that a second signal ends it with this process;
/// waited for with [`Child::wait_or_stop`].
#[derive(Debug)]
pub struct Child {
    child: std::process::Child,
}

impl Child {
    /// Starts `command` as a registered child.
    pub fn spawn(command: &mut std::process::Command) -> std::io::Result<Child> {
        let child = command.spawn()?;
        CHILDREN.lock().unwrap_or_else(|e| e.into_inner()).push(child.id());
        Ok(Child { child })
    }

    /// Waits for the child to end; if a signal asks this process to stop first, ends the child
    /// (SIGKILL) and returns [`Interrupted`].
    pub fn wait_or_stop(&mut self) -> anyhow::Result<std::process::ExitStatus> {
        loop {
            if let Some(status) = self.child.try_wait()? {
                return Ok(status);
            }
            if requested() {
                let _ = self.child.kill();
                let _ = self.child.wait();
                return Err(Interrupted("stopped, and so was the process it had started".into()).into());
            }
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
    }
}

impl Drop for Child {
    fn drop(&mut self) {
        if matches!(self.child.try_wait(), Ok(None)) {
            let _ = self.child.kill();
            let _ = self.child.wait();
        }
        let id = self.child.id();
        CHILDREN.lock().unwrap_or_else(|e| e.into_inner()).retain(|&p| p != id);
    }
}
