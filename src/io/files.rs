//! Files that are whole or absent: every output (recordings, summaries, study results, reports)
//! is written under a temporary name beside its final path and renamed when complete, so that a
//! reader, an error, a full disk or an interrupt never leaves half a file. The temporary file is
//! registered with [`crate::simulation::interrupt`], so a second signal removes it too.

use std::path::{Path, PathBuf};

use anyhow::Context;

use crate::simulation::interrupt::TemporaryFile;

/// Writes `value` as pretty JSON to `path`, atomically (see [`write_atomically`]), streamed: a
/// large study is not held twice in memory, once as values and once as text.
pub fn write_json<T: serde::Serialize>(path: &Path, value: &T) -> anyhow::Result<()> {
    write_streamed(path, |w| serde_json::to_writer_pretty(w, value).map_err(std::io::Error::from))
}

/// Writes `bytes` to `path` through a temporary file in the same folder, then renames it.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    write_streamed(path, |w| w.write_all(bytes))
}

/// Writes what `write` writes to `path` through a temporary file in the same folder (buffered),
/// then renames it; on any error the temporary file is removed and `path` is untouched.
pub fn write_streamed(path: &Path, write: impl FnOnce(&mut dyn std::io::Write) -> std::io::Result<()>) -> anyhow::Result<()> {
    use std::io::Write as _;
    let tmp = TemporaryFile::new(temporary_name(path));
    let written = std::fs::File::create(tmp.path()).and_then(|file| {
        let mut w = std::io::BufWriter::new(file);
        write(&mut w)?;
        w.flush()?;
        w.into_inner().map_err(|e| e.into_error())?;
        std::fs::rename(tmp.path(), path)
    });
    written.with_context(|| format!("cannot write {}", path.display()))
}

/// `.<name>.tmp-<pid>-<k>` beside `path`: hidden, and distinct per process and per write (k counts
/// the process's writes), so that two writes of one path never share a temporary file.
pub fn temporary_name(path: &Path) -> PathBuf {
    static WRITES: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let k = WRITES.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let name = path.file_name().map(|n| n.to_string_lossy().to_string()).unwrap_or_default();
    path.with_file_name(format!(".{name}.tmp-{}-{k}", std::process::id()))
}

/// Creates `dir` (and its parents) with a message that names it, and removes the temporary files
/// that processes which no longer exist left there (a process killed with SIGKILL cannot remove
/// its own; see [`stale_temporary_files`]).
pub fn create_dir(dir: &Path) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create the output folder {}", dir.display()))?;
    for stale in stale_temporary_files(dir) {
        let _ = std::fs::remove_file(stale);
    }
    Ok(())
}

/// The temporary files in `dir` (`.<name>.tmp-<pid>-<k>`, see [`temporary_name`]) whose process
/// is gone: on Linux, `/proc/<pid>` does not exist. Elsewhere (no `/proc`) none are known stale.
pub fn stale_temporary_files(dir: &Path) -> Vec<PathBuf> {
    if !Path::new("/proc/self").exists() {
        return Vec::new();
    }
    let Ok(entries) = std::fs::read_dir(dir) else { return Vec::new() };
    entries
        .filter_map(|e| e.ok())
        .filter(|e| {
            let name = e.file_name().to_string_lossy().to_string();
            let Some(pid) = name.strip_prefix('.').and_then(|n| n.rsplit_once(".tmp-")).map(|(_, tail)| tail.split('-').next().unwrap_or("").to_string()) else {
                return false;
            };
            pid.parse::<u32>().is_ok_and(|pid| pid != std::process::id() && !Path::new(&format!("/proc/{pid}")).exists())
        })
        .map(|e| e.path())
        .collect()
}
