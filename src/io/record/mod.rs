//! Rerun recordings of a scenario: every run's trajectory, signals and events, drawn on the
//! scenario's static scene, with a layout that puts the runs side by side; and the way back, reading
//! a recording with the rerun crate to say what it holds.

mod arc;
mod blueprint;
mod complete;
mod fail_once;
#[cfg(test)]
mod fixtures;
mod live;
mod markers;
mod motion;
mod paper;
mod pipe;
mod readback;
mod recording;
mod run;
mod save;
mod series;
#[cfg(feature = "cli")]
mod web;
pub(crate) mod world;

pub use crate::simulation::signals::STATE;
pub use arc::{arc_layout, log_arc, write_arc};
pub use blueprint::{Layout, PAPER_TAB, layout, run_layout, send_layout};
pub use complete::{check_complete, decode};
pub use live::{DeliveryState, LiveRecording, LiveRun, live_builder, live_recording_id};
pub use pipe::Pipe;
pub use readback::{BlueprintInfo, EntityInfo, RecordingInfo, inspect, inspect_reader};
pub use recording::{RecordOptions, log_to_stream, scenario_and_seed, write_recording, write_recording_to};
pub use save::{RecordingIds, save_atomically, save_to};
#[cfg(feature = "cli")]
pub use web::{DEFAULT_WEB_PORT, exposure_warning, shown, viewer_path};
