//! Recordings written to a pipe (`run --stdout`, so that `ssh host synseek run circle --stdout |
//! rerun -` works): one RRD stream that holds one recording per scenario, each with its layout
//! first, as its file would hold it.

use std::io::Write;

use anyhow::{Context, Result};
use rerun::external::re_log_encoding::{CrateVersion, Encoder, EncodingOptions};

use super::RecordOptions;
use super::fail_once::FailOnce;
use crate::example::scene::Scene;
use crate::simulation::trace::Trace;

/// An RRD stream being written to `W`.
pub struct Pipe<W: Write> {
    encoder: Encoder<FailOnce<W>>,
}

impl<W: Write> Pipe<W> {
    /// Starts the stream (its header) on `writer`.
    pub fn new(writer: W) -> Result<Self> {
        let writer = FailOnce::new(writer);
        Ok(Pipe { encoder: Encoder::new_eager(CrateVersion::LOCAL, EncodingOptions::PROTOBUF_COMPRESSED, writer)? })
    }

    /// Appends the recording of `scenario` (its layout, scene and runs).
    pub fn append(&mut self, scenario: &str, scene: &Scene, traces: &[Trace], options: &RecordOptions) -> Result<()> {
        let ids = options.ids(scenario);
        let (rec, storage) = ids
            .builder()?
            .enabled(true) // a stream was asked for: ignore the RERUN environment variable
            .memory()?;
        super::send_layout(&rec, super::run_layout(scene, traces, options.paper.as_ref()))?;
        if let Some(name) = &ids.name {
            rec.send_recording_name(name.as_str())?;
        }
        super::log_to_stream(&rec, scenario, scene, traces, options.paper.as_ref())?;
        rec.flush_blocking()?;
        // The memory sink holds its own stream: swapped out, the stream and its threads end.
        let msgs = storage.take();
        rec.disconnect();
        drop((rec, storage));
        for msg in msgs {
            self.encoder.append(&msg).context("cannot write the recording to the pipe")?;
        }
        Ok(())
    }

    /// Ends the stream (its footer) and flushes it.
    pub fn finish(mut self) -> Result<()> {
        self.encoder.finish().context("cannot write the recording to the pipe")?;
        let mut w = self.encoder.into_inner().context("cannot write the recording to the pipe")?;
        w.flush().context("cannot write the recording to the pipe")?;
        w.into_result()?;
        Ok(())
    }
}
