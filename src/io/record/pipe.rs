//! Recordings written to a pipe (`run --stdout`, so that `ssh host synseek run circle --stdout |
//! rerun -` works): one RRD stream that holds one recording per scenario, each with its layout
//! first, as its file would hold it.

use std::io::Write;

use anyhow::{Context, Result};
use rerun::RecordingStreamBuilder;
use rerun::external::re_log_encoding::{CrateVersion, Encoder, EncodingOptions};

use super::RecordOptions;
use crate::example::scene::Scene;
use crate::simulation::trace::Trace;

/// An RRD stream being written to `W`.
pub struct Pipe<W: Write> {
    encoder: Encoder<FailOnce<W>>,
}

/// The pipe's writer: after its first error (the reader has gone, the disk is full) that error is
/// returned once and later writes are dropped, so that the encoder closing the stream on drop
/// says nothing more: the command reports the failure itself, in one line.
struct FailOnce<W: Write> {
    inner: W,
    failed: Option<std::io::ErrorKind>,
}

impl<W: Write> FailOnce<W> {
    fn guard<T>(&mut self, done: T, op: impl FnOnce(&mut W) -> std::io::Result<T>) -> std::io::Result<T> {
        if self.failed.is_some() {
            return Ok(done);
        }
        op(&mut self.inner).inspect_err(|e| self.failed = Some(e.kind()))
    }
}

impl<W: Write> Write for FailOnce<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.guard(buf.len(), |w| w.write(buf))
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.guard((), |w| w.flush())
    }
}

impl<W: Write> Pipe<W> {
    /// Starts the stream (its header) on `writer`.
    pub fn new(writer: W) -> Result<Self> {
        let writer = FailOnce { inner: writer, failed: None };
        Ok(Pipe { encoder: Encoder::new_eager(CrateVersion::LOCAL, EncodingOptions::PROTOBUF_COMPRESSED, writer)? })
    }

    /// Appends the recording of `scenario` (its layout, scene and runs).
    pub fn append(&mut self, scenario: &str, scene: &Scene, traces: &[Trace], options: &RecordOptions) -> Result<()> {
        let app = rerun::ApplicationId::try_new(options.application_id.as_str()).map_err(|e| anyhow::anyhow!("application id {:?}: {e}", options.application_id))?;
        let (rec, storage) = RecordingStreamBuilder::new(app)
            .recording_id(options.recording_id(scenario))
            .enabled(true) // a stream was asked for: ignore the RERUN environment variable
            .with_blueprint(super::layout(scene, traces))
            .memory()?;
        super::log_to_stream(&rec, scenario, scene, traces)?;
        rec.flush_blocking()?;
        drop(rec);
        for msg in storage.take() {
            self.encoder.append(&msg).context("cannot write the recording to the pipe")?;
        }
        Ok(())
    }

    /// Ends the stream (its footer) and flushes it.
    pub fn finish(mut self) -> Result<()> {
        self.encoder.finish().context("cannot write the recording to the pipe")?;
        let mut w = self.encoder.into_inner().context("cannot write the recording to the pipe")?;
        w.flush().context("cannot write the recording to the pipe")?;
        if let Some(kind) = w.failed {
            anyhow::bail!(std::io::Error::from(kind));
        }
        Ok(())
    }
}
