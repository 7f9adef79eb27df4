//! Layer 4, what goes in and out: Rerun recordings (written, streamed, piped, read back), hybrid
//! arcs as CSV and Parquet, files written whole or not at all, live streams to a viewer, and the
//! SDK's logger.

pub mod export;
pub mod files;
pub mod live;
#[cfg(feature = "cli")]
pub(crate) mod logging;
pub mod record;
