//! A recording saved whole or not at all: written under a temporary name in its folder (with its
//! write errors reported, which rerun's own file sink only logs) and renamed once complete.

use std::path::Path;

use anyhow::{Context, Result};
use rerun::{RecordingStream, RecordingStreamBuilder};

/// Saves a recording built by `log` to `path`, atomically: it is written under a temporary name
/// in the same folder and renamed only once complete (with its footer), so a reader never sees a
/// partial recording; on error, a panic or a second interrupt the temporary file is removed. (A
/// recording that belongs to a set of files is written with [`save_to`] into an
/// [`OutputSet`](crate::io::files::OutputSet).)
pub fn save_atomically(path: &Path, application_id: &str, recording_id: &str, blueprint: impl Into<super::Layout>, log: impl FnOnce(&RecordingStream) -> Result<()>) -> Result<()> {
    let name = path.file_name().map(|n| n.to_string_lossy().to_string()).context("a recording's path names a file")?;
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let mut set = crate::io::files::OutputSet::new(dir, |_| false);
    set.write_with(&name, |tmp| save_to(tmp, &RecordingIds::new(application_id, recording_id), blueprint, log))?;
    set.commit().map(|_| ())
}

/// How a recording is known to a viewer: its application id (recordings of one application share
/// a layout), its recording id, and the name the viewer lists it by.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RecordingIds {
    /// The application id.
    pub application: String,
    /// The recording id.
    pub recording: String,
    /// The recording's name (the viewer's list shows it; `<unknown>` without one).
    pub name: Option<String>,
}

impl RecordingIds {
    /// An application and a recording id, without a name.
    pub fn new(application: &str, recording: &str) -> Self {
        RecordingIds { application: application.to_string(), recording: recording.to_string(), name: None }
    }

    /// A builder of a stream with these ids (its name is sent once it has a sink).
    pub fn builder(&self) -> Result<RecordingStreamBuilder> {
        let app = rerun::ApplicationId::try_new(self.application.as_str()).map_err(|e| anyhow::anyhow!("application id {:?}: {e}", self.application))?;
        Ok(RecordingStreamBuilder::new(app).recording_id(self.recording.clone()))
    }
}

/// Writes the complete recording built by `log` (its blueprint first, its footer last) to `path`,
/// which it creates; write errors are reported, which rerun's own file sink only logs.
pub fn save_to(path: &Path, ids: &RecordingIds, layout: impl Into<super::Layout>, log: impl FnOnce(&RecordingStream) -> Result<()>) -> Result<()> {
    let what = || format!("cannot write {}", path.display());
    let file = CheckedFile::create(path).with_context(|| format!("cannot create {}", path.display()))?;
    let writer = file.0.clone();
    let rec = ids
        .builder()?
        .enabled(true) // a file was asked for: ignore the RERUN environment variable
        .buffered()?;
    rec.set_sink(Box::new(file));
    super::send_layout(&rec, layout.into())?; // the layout goes first
    if let Some(name) = &ids.name {
        rec.send_recording_name(name.as_str())?;
    }
    log(&rec)?;
    rec.flush_blocking().with_context(what)?;
    drop(rec);
    CheckedFile::finish(&writer).with_context(what)
}

/// The file's write buffer (bytes).
const WRITE_BUFFER: usize = 1 << 20;

type Encoder = rerun::external::re_log_encoding::Encoder<super::fail_once::FailOnce<std::io::BufWriter<std::fs::File>>>;

/// The file a recording is written to, reporting its write errors. rerun's own file sink writes
/// in a thread that can only log an error (a full disk, say), and a flush queued just before that
/// thread stopped waits for ever; this sink writes in the stream's own thread and keeps the first
/// error for the flush and for [`CheckedFile::finish`], which writes the footer.
struct CheckedFile(std::sync::Arc<std::sync::Mutex<Writer>>);

struct Writer {
    encoder: Option<Encoder>,
    error: Option<String>,
}

impl CheckedFile {
    fn create(path: &Path) -> Result<Self> {
        use rerun::external::re_log_encoding::{CrateVersion, EncodingOptions};
        // Megabyte writes: 26 MB (what `run all` writes) took the kernel here about 20 ms in 8 KB
        // writes and 10 ms in 1 MB ones (`dd`); the benchmark of `run all` shows no difference
        // beyond its noise.
        let file = super::fail_once::FailOnce::new(std::io::BufWriter::with_capacity(WRITE_BUFFER, std::fs::File::create(path)?));
        let encoder = Encoder::new_eager(CrateVersion::LOCAL, EncodingOptions::PROTOBUF_COMPRESSED, file)?;
        Ok(CheckedFile(std::sync::Arc::new(std::sync::Mutex::new(Writer { encoder: Some(encoder), error: None }))))
    }

    /// Writes the footer and everything buffered, once the stream is dropped.
    fn finish(writer: &std::sync::Mutex<Writer>) -> Result<()> {
        let mut w = writer.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(e) = &w.error {
            anyhow::bail!("{e}");
        }
        let mut encoder = w.encoder.take().context("the recording was already finished")?;
        encoder.finish()?;
        let file = encoder.into_inner()?.into_result()?.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        Ok(())
    }

    fn fail(w: &mut Writer, e: impl std::fmt::Display) {
        w.error.get_or_insert_with(|| e.to_string());
        w.encoder = None;
    }
}

impl rerun::sink::LogSink for CheckedFile {
    fn send(&self, msg: rerun::log::LogMsg) {
        let mut w = self.0.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(encoder) = w.encoder.as_mut()
            && let Err(e) = encoder.append(&msg)
        {
            CheckedFile::fail(&mut w, e);
        }
    }

    fn flush_blocking(&self, _timeout: std::time::Duration) -> Result<(), rerun::sink::SinkFlushError> {
        let mut w = self.0.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(encoder) = w.encoder.as_mut()
            && let Err(e) = encoder.flush_blocking()
        {
            CheckedFile::fail(&mut w, e);
        }
        match &w.error {
            Some(e) => Err(rerun::sink::SinkFlushError::failed(e.clone())),
            None => Ok(()),
        }
    }
}
