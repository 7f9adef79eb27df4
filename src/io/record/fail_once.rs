//! The writer under every RRD encoder of ours (a file, a pipe): after its first error (the reader
//! has gone, the disk is full) that error is returned once and later writes are dropped. The
//! encoder retries its footer and flush when it is dropped after a failure and logs a warning for
//! each; with this writer those retries succeed quietly, so the command reports the failure itself,
//! in one line.

use std::io::Write;

/// `W`, failing once.
pub(super) struct FailOnce<W: Write> {
    inner: W,
    failed: Option<std::io::ErrorKind>,
}

impl<W: Write> FailOnce<W> {
    pub(super) fn new(inner: W) -> Self {
        FailOnce { inner, failed: None }
    }

    /// The writer back, or the kind of the first error if there was one.
    pub(super) fn into_result(self) -> std::io::Result<W> {
        match self.failed {
            Some(kind) => Err(std::io::Error::from(kind)),
            None => Ok(self.inner),
        }
    }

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

#[cfg(test)]
mod tests {
    use super::*;

    /// A writer that fails at its first write.
    struct Full;
    impl Write for Full {
        fn write(&mut self, _: &[u8]) -> std::io::Result<usize> {
            Err(std::io::Error::from(std::io::ErrorKind::StorageFull))
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    #[test]
    fn the_first_error_is_returned_once_and_kept() {
        let mut w = FailOnce::new(Full);
        assert_eq!(w.write(b"x").unwrap_err().kind(), std::io::ErrorKind::StorageFull);
        assert_eq!(w.write(b"yz").unwrap(), 2, "later writes are dropped quietly");
        assert!(w.flush().is_ok());
        assert_eq!(w.into_result().err().map(|e| e.kind()), Some(std::io::ErrorKind::StorageFull));
    }
}
