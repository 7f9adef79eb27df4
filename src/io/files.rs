//! Files that are whole or absent: every output (recordings, summaries, study results, reports)
//! is written under a temporary name beside its final path and renamed when complete, so that a
//! reader, an error, a full disk or an interrupt never leaves half a file. The temporary file is
//! registered with [`crate::interrupt`], so a second signal removes it too.

use std::path::{Path, PathBuf};

use anyhow::Context;

use crate::interrupt::TemporaryFile;

/// Writes `value` as pretty JSON to `path`, atomically (see [`write_atomically`]).
pub fn write_json<T: serde::Serialize>(path: &Path, value: &T) -> anyhow::Result<()> {
    let text = serde_json::to_string_pretty(value)?;
    write_atomically(path, text.as_bytes())
}

/// Writes `bytes` to `path` through a temporary file in the same folder, then renames it.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    let tmp = TemporaryFile::new(temporary_name(path));
    std::fs::write(tmp.path(), bytes).and_then(|_| std::fs::rename(tmp.path(), path)).with_context(|| format!("cannot write {}", path.display()))
}

/// `.<name>.tmp-<pid>` beside `path`: hidden, and distinct per process.
pub fn temporary_name(path: &Path) -> PathBuf {
    let name = path.file_name().map(|n| n.to_string_lossy().to_string()).unwrap_or_default();
    path.with_file_name(format!(".{name}.tmp-{}", std::process::id()))
}

/// Creates `dir` (and its parents) with a message that names it.
pub fn create_dir(dir: &Path) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create the output folder {}", dir.display()))
}
