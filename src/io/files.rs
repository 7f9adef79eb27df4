//! Files that are whole or absent, and sets of files that are replaced together.
//!
//! Every output (recordings, summaries, arcs, study results, reports) is written under a
//! temporary name beside its final path and renamed when complete, so that a reader, an error, a
//! full disk or an interrupt never leaves half a file. The files one command writes for one run or
//! study form an [`OutputSet`]: all of them are written first, then renamed together while the
//! folder is locked, and the files an earlier set of the same family left that this one does not
//! write are removed. So a folder never holds the recording of one run beside the summary of
//! another, whether the disk filled up half-way or two commands wrote into it at once.
//!
//! Temporary names say whose they are: `.<name>.synseek-tmp.<host>.<pid>.<k>`, where `<host>` is
//! this machine's name and its PID namespace. A process killed with SIGKILL cannot remove its
//! own; the next command that writes into the folder removes those of *this* host's processes
//! that no longer exist, and never a file of another host (a Slurm task on another node writing
//! into a shared folder), nor a file that is not shaped exactly so.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use anyhow::Context;

use crate::simulation::interrupt::TemporaryFile;

/// The marker of synseek's temporary names (see the module's notes).
const TMP_MARK: &str = ".synseek-tmp.";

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
    let tmp = TemporaryFile::new(temporary_name(path));
    write_buffered(tmp.path(), write).and_then(|()| std::fs::rename(tmp.path(), path)).with_context(|| format!("cannot write {}", path.display()))
}

/// Creates `path` and writes what `write` writes into it, buffered.
fn write_buffered(path: &Path, write: impl FnOnce(&mut dyn std::io::Write) -> std::io::Result<()>) -> std::io::Result<()> {
    use std::io::Write as _;
    let file = std::fs::File::create(path)?;
    let mut w = std::io::BufWriter::new(file);
    write(&mut w)?;
    w.flush()?;
    w.into_inner().map_err(|e| e.into_error()).map(drop)
}

/// This host, as temporary names carry it: its name (letters, digits and `-`, at most 24) and the
/// inode of this process's PID namespace (processes in another namespace on one machine, a
/// container's, see other PIDs), e.g. `node07-4026531836`.
pub fn host_tag() -> &'static str {
    static TAG: OnceLock<String> = OnceLock::new();
    TAG.get_or_init(|| {
        let mut buf = [0u8; 256];
        // SAFETY: gethostname writes at most `buf.len()` bytes into `buf`.
        let ok = unsafe { libc::gethostname(buf.as_mut_ptr().cast(), buf.len()) } == 0;
        let raw = if ok { String::from_utf8_lossy(&buf[..buf.iter().position(|&b| b == 0).unwrap_or(buf.len())]).to_string() } else { String::new() };
        let mut name: String = raw.chars().filter(|c| c.is_ascii_alphanumeric() || *c == '-').take(24).collect();
        if name.is_empty() {
            name = "host".into();
        }
        // `pid:[4026531836]`; without /proc, 0.
        let namespace = std::fs::read_link("/proc/self/ns/pid").ok().and_then(|l| l.to_string_lossy().trim_start_matches("pid:[").trim_end_matches(']').parse::<u64>().ok()).unwrap_or(0);
        format!("{name}-{namespace}")
    })
}

/// `.<name>.synseek-tmp.<host>.<pid>.<k>` beside `path`: hidden, this host's and this process's,
/// and distinct per write (k counts the process's writes), so that two writes of one path never
/// share a temporary file.
pub fn temporary_name(path: &Path) -> PathBuf {
    static WRITES: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let k = WRITES.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let name = path.file_name().map(|n| n.to_string_lossy().to_string()).unwrap_or_default();
    path.with_file_name(format!(".{name}{TMP_MARK}{}.{}.{k}", host_tag(), std::process::id()))
}

/// Who wrote a temporary name of [`temporary_name`]'s shape: its host tag and process id; `None`
/// for any other name.
pub fn temporary_owner(file_name: &str) -> Option<(&str, u32)> {
    let rest = file_name.strip_prefix('.')?;
    let (target, tail) = rest.rsplit_once(TMP_MARK)?;
    let mut parts = tail.rsplitn(3, '.');
    let (k, pid, host) = (parts.next()?, parts.next()?, parts.next()?);
    let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    (!target.is_empty() && digits(k) && digits(pid) && !host.is_empty() && !host.contains('.')).then_some(())?;
    Some((host, pid.parse().ok()?))
}

/// Whether process `pid` of this host has ended: `/proc/<pid>` is gone, or it is a zombie (a
/// killed process its parent has not reaped yet, which will never write again). Without `/proc`
/// nothing is known to have ended.
pub fn process_ended(pid: u32) -> bool {
    if !Path::new("/proc/self").exists() {
        return false;
    }
    match std::fs::read_to_string(format!("/proc/{pid}/stat")) {
        // The state follows the command name, which is in parentheses and may hold spaces.
        Ok(stat) => stat.rsplit_once(')').and_then(|(_, rest)| rest.split_whitespace().next()).is_some_and(|state| state == "Z" || state == "X"),
        Err(_) => !Path::new(&format!("/proc/{pid}")).exists(),
    }
}

/// Creates `dir` (and its parents) with a message that names it, removes the temporary files that
/// this host's processes which no longer exist left there (see [`stale_temporary_files`]), and
/// checks that a file can be created in it: a folder that cannot be written is refused before any
/// work, not after it.
pub fn create_dir(dir: &Path) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create the output folder {}", dir.display()))?;
    for stale in stale_temporary_files(dir) {
        let _ = std::fs::remove_file(stale);
    }
    let probe = TemporaryFile::new(temporary_name(&dir.join("probe")));
    std::fs::File::create(probe.path()).with_context(|| format!("cannot write into the output folder {}", dir.display()))?;
    Ok(())
}

/// The temporary files in `dir` (of [`temporary_name`]'s shape) whose writer was a process of this
/// host that has ended ([`process_ended`]).
pub fn stale_temporary_files(dir: &Path) -> Vec<PathBuf> {
    let Ok(entries) = std::fs::read_dir(dir) else { return Vec::new() };
    entries
        .filter_map(|e| e.ok())
        .filter(|e| {
            let name = e.file_name().to_string_lossy().to_string();
            temporary_owner(&name).is_some_and(|(host, pid)| host == host_tag() && pid != std::process::id() && process_ended(pid))
        })
        .map(|e| e.path())
        .collect()
}

/// An exclusive lock on a folder, held while it is alive: `flock` on the file `.<name>` in it.
/// The lock file is removed when the lock is released; a process that then finds its locked file
/// no longer at that path (another removed it meanwhile) locks the new one, so that two processes
/// never both hold it.
pub struct FolderLock {
    file: std::fs::File,
    path: PathBuf,
}

impl FolderLock {
    /// Waits for and takes the lock `name` of `dir` (the commit of an [`OutputSet`]).
    pub fn wait(dir: &Path, name: &str) -> anyhow::Result<FolderLock> {
        Self::take(dir, name, true)?.context("the lock was not taken")
    }

    /// Takes the lock `name` of `dir` if it is free; `None` if another process holds it.
    pub fn try_take(dir: &Path, name: &str) -> anyhow::Result<Option<FolderLock>> {
        Self::take(dir, name, false)
    }

    fn take(dir: &Path, name: &str, wait: bool) -> anyhow::Result<Option<FolderLock>> {
        use std::os::unix::fs::MetadataExt as _;
        use std::os::unix::io::AsRawFd as _;
        let path = dir.join(name);
        loop {
            let file = std::fs::OpenOptions::new().create(true).truncate(false).write(true).open(&path).with_context(|| format!("cannot lock the folder {}", dir.display()))?;
            let op = if wait { libc::LOCK_EX } else { libc::LOCK_EX | libc::LOCK_NB };
            // SAFETY: flock on a file descriptor this function owns.
            if unsafe { libc::flock(file.as_raw_fd(), op) } != 0 {
                let e = std::io::Error::last_os_error();
                match e.raw_os_error() {
                    Some(libc::EWOULDBLOCK) if !wait => return Ok(None),
                    Some(libc::EINTR) => continue,
                    // A file system without locks (some network mounts): each file is still
                    // renamed whole, but two commits into the folder are not kept apart.
                    Some(libc::ENOLCK | libc::EOPNOTSUPP) => {
                        static SAID: std::sync::Once = std::sync::Once::new();
                        SAID.call_once(|| eprintln!("synseek: warning: {} cannot be locked ({e}); two commands writing into it at once are not kept apart", dir.display()));
                        return Ok(Some(FolderLock { file, path }));
                    }
                    _ => return Err(e).with_context(|| format!("cannot lock the folder {}", dir.display())),
                }
            }
            // The file locked must still be the one at the path (see the type's notes).
            let same = std::fs::metadata(&path).is_ok_and(|m| file.metadata().is_ok_and(|f| f.ino() == m.ino() && f.dev() == m.dev()));
            if same {
                return Ok(Some(FolderLock { file, path }));
            }
        }
    }
}

impl Drop for FolderLock {
    fn drop(&mut self) {
        // Removed while still held, then released as the file closes.
        let _ = std::fs::remove_file(&self.path);
        let _ = &self.file;
    }
}

/// The lock that commits of [`OutputSet`]s into one folder take in turn.
const COMMIT_LOCK: &str = ".synseek.lock";

/// The files of one run or study, written into one folder and replaced together (see the
/// module's notes). Each is written under a temporary name ([`OutputSet::write`]); nothing
/// appears under a final name before [`OutputSet::commit`], which renames them in the order they
/// were written (so a summary written last means that the rest is there) and removes the files of
/// the set's family that an earlier set left and this one does not replace. Dropped without a
/// commit (an error, a full disk, a panic), it removes its temporary files and the folder is as
/// it was.
pub struct OutputSet {
    dir: PathBuf,
    family: Box<dyn Fn(&str) -> bool>,
    staged: Vec<(TemporaryFile, PathBuf)>,
}

impl OutputSet {
    /// A set of files in `dir` (which must exist), whose earlier versions are the file names for
    /// which `family` is true.
    pub fn new(dir: &Path, family: impl Fn(&str) -> bool + 'static) -> OutputSet {
        OutputSet { dir: dir.to_path_buf(), family: Box::new(family), staged: Vec::new() }
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The final path of `name` (a file name, or `sub/name` in a subfolder).
    pub fn path(&self, name: &str) -> PathBuf {
        self.dir.join(name)
    }

    /// Whether the file `name` is already written into the set.
    pub fn staged(&self, name: &str) -> bool {
        let path = self.path(name);
        self.staged.iter().any(|(_, p)| *p == path)
    }

    /// Writes the file `name` of the set through `write` (buffered), under its temporary name.
    pub fn write(&mut self, name: &str, write: impl FnOnce(&mut dyn std::io::Write) -> std::io::Result<()>) -> anyhow::Result<()> {
        self.write_with(name, |tmp| write_buffered(tmp, write).map_err(anyhow::Error::from))
    }

    /// Writes `bytes` as the file `name`.
    pub fn write_bytes(&mut self, name: &str, bytes: &[u8]) -> anyhow::Result<()> {
        self.write(name, |w| w.write_all(bytes))
    }

    /// Writes `value` as pretty JSON, streamed, as the file `name`.
    pub fn write_json<T: serde::Serialize>(&mut self, name: &str, value: &T) -> anyhow::Result<()> {
        self.write(name, |w| serde_json::to_writer_pretty(w, value).map_err(std::io::Error::from))
    }

    /// Writes the file `name` by `create`, which makes the whole file at the temporary path it is
    /// given (a recording's writer, say).
    pub fn write_with(&mut self, name: &str, create: impl FnOnce(&Path) -> anyhow::Result<()>) -> anyhow::Result<()> {
        let path = self.path(name);
        if self.staged.iter().any(|(_, p)| *p == path) {
            anyhow::bail!("{} is written twice by one command", path.display());
        }
        let tmp = TemporaryFile::new(temporary_name(&path));
        create(tmp.path()).with_context(|| format!("cannot write {}", path.display()))?;
        self.staged.push((tmp, path));
        Ok(())
    }

    /// Renames every file written into place, with the folder locked against other commits, and
    /// removes the family's files that this set does not replace; returns the final paths.
    pub fn commit(self) -> anyhow::Result<Vec<PathBuf>> {
        let _lock = FolderLock::wait(&self.dir, COMMIT_LOCK)?;
        for (_, path) in &self.staged {
            if path.is_dir() {
                anyhow::bail!("cannot write {}: it is a folder", path.display());
            }
        }
        let written: Vec<PathBuf> = self.staged.iter().map(|(_, p)| p.clone()).collect();
        for (tmp, path) in &self.staged {
            std::fs::rename(tmp.path(), path).with_context(|| format!("cannot write {}", path.display()))?;
        }
        for dir in written.iter().filter_map(|p| p.parent()).chain([self.dir.as_path()]).collect::<std::collections::BTreeSet<_>>() {
            let Ok(entries) = std::fs::read_dir(dir) else { continue };
            for entry in entries.filter_map(|e| e.ok()) {
                let path = entry.path();
                let name = path.strip_prefix(&self.dir).map(|p| p.to_string_lossy().to_string()).unwrap_or_default();
                if (self.family)(&name) && !written.contains(&path) && path.is_file() {
                    std::fs::remove_file(&path).with_context(|| format!("cannot remove {}, left by an earlier run of this set", path.display()))?;
                }
            }
        }
        Ok(written)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_temporary_name_says_its_host_and_process_and_only_such_names_do() {
        let name = temporary_name(Path::new("/x/circle.rrd"));
        let file = name.file_name().unwrap().to_string_lossy().to_string();
        assert_eq!(temporary_owner(&file), Some((host_tag(), std::process::id())), "{file}");
        for other in [".results.tmp-2023-backup.csv", ".circle.rrd.tmp-12-0", "circle.rrd", ".circle.rrd.synseek-tmp.h.x.0", ".synseek-tmp.h.1.0", ".a.synseek-tmp..1.0"] {
            assert_eq!(temporary_owner(other), None, "{other}");
        }
    }

    #[test]
    fn a_set_replaces_its_family_and_a_failed_set_leaves_the_folder_as_it_was() {
        let dir = tempfile::tempdir().unwrap();
        let family = |n: &str| n.starts_with("s.");
        std::fs::write(dir.path().join("s.old"), b"old").unwrap();
        std::fs::write(dir.path().join("keep"), b"keep").unwrap();
        let mut set = OutputSet::new(dir.path(), family);
        set.write_bytes("s.a", b"a").unwrap();
        assert!(!dir.path().join("s.a").exists(), "nothing under its final name before the commit");
        assert!(set.write_with("s.b", |_| anyhow::bail!("full")).is_err());
        drop(set);
        let mut names: Vec<String> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().to_string()).collect();
        names.sort();
        assert_eq!(names, ["keep", "s.old"], "a set dropped without its commit leaves nothing");
        let mut set = OutputSet::new(dir.path(), family);
        set.write_bytes("s.a", b"a").unwrap();
        set.commit().unwrap();
        let mut names: Vec<String> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().to_string()).collect();
        names.sort();
        assert_eq!(names, ["keep", "s.a"], "the earlier member of the family is gone, the lock file too");
    }

    #[test]
    fn a_folder_lock_is_held_by_one_at_a_time() {
        let dir = tempfile::tempdir().unwrap();
        let first = FolderLock::try_take(dir.path(), ".l").unwrap().expect("free");
        assert!(FolderLock::try_take(dir.path(), ".l").unwrap().is_none(), "held");
        drop(first);
        assert!(FolderLock::try_take(dir.path(), ".l").unwrap().is_some(), "free again");
    }

    #[test]
    fn this_process_has_not_ended_and_a_free_pid_has() {
        assert!(!process_ended(std::process::id()));
        let free = (4_000_000u32..).find(|pid| !Path::new(&format!("/proc/{pid}")).exists()).unwrap();
        assert!(process_ended(free));
    }
}
