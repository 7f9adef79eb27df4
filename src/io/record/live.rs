//! A recording fed while its runs are computed, for a live viewer: the layout and the scene first
//! ([`LiveRecording::start`]), then each run's new rows every quarter of a second from the
//! solver's sampler ([`LiveRun::update`]), then the rest of each run and why it stopped
//! ([`LiveRun::finish`]). The same entities as in a file, so a viewer shows a live run as it would
//! show its recording. Which sink the stream goes to (a viewer's gRPC proxy, our own gRPC server)
//! is the caller's choice.

use std::time::Duration;

use anyhow::{Context, Result};
use rerun::{RecordingStream, RecordingStreamBuilder};

use super::RecordOptions;
use super::recording::check;
use super::run::{Logged, log_termination, log_trace_since};
use super::world::log_world;
use crate::example::scene::Scene;
use crate::simulation::trace::Trace;

/// Points of the whole path redrawn at each live update (the final update draws all of them).
const LIVE_PATH_POINTS: usize = 5_000;

/// The recording id of a live stream: its file's, then `-live-` and when this process started
/// (milliseconds since 1970) and its process id, the same for every scenario of the process. Two
/// streams of one scenario into one viewer (a second `run --connect`, or a stream beside the open
/// file) thus stay two recordings: with one id the viewer would merge both copies of every run into one store,
/// and every entity's timelines `t` and `j` would become unsorted ("overlapping chunks").
pub fn live_recording_id(scenario: &str, options: &RecordOptions) -> String {
    static SESSION: std::sync::OnceLock<u128> = std::sync::OnceLock::new();
    let session = SESSION.get_or_init(|| std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_millis()));
    format!("{}-live-{session}-{}", options.recording_id(scenario), std::process::id())
}

/// A builder for the live recording of `scenario` (the file's application id, a recording id of
/// its own, [`live_recording_id`]), and the layout for `controllers` (runs measure a clearance if
/// `obstacle`), to send first (`send_layout`) once the stream has its sink, so the viewer opens on it.
pub fn live_builder(scenario: &str, scene: &Scene, controllers: &[&str], obstacle: bool, options: &RecordOptions) -> Result<(RecordingStreamBuilder, super::Layout)> {
    // The layout only needs the runs' names and whether they have a clearance.
    let stubs: Vec<Trace> = controllers
        .iter()
        .map(|c| {
            let mut t = Trace::new(c, 0, 0);
            t.clearance = obstacle.then(Vec::new);
            t
        })
        .collect();
    let mut ids = options.ids(scenario);
    ids.recording = live_recording_id(scenario, options);
    let mut builder = ids.builder()?.enabled(true); // streaming was asked for: ignore the RERUN environment variable
    if let Some(name) = &options.name {
        // The builder's own properties chunk (sent first) carries the name.
        builder = builder.recording_name(format!("{name} (live)")).send_properties(true);
    }
    Ok((builder, super::run_layout(scene, &stubs, None)))
}

/// One scenario's live recording.
pub struct LiveRecording {
    rec: RecordingStream,
    scene: Scene,
    scenario: String,
    /// How its delivery stands (shared with its sink, see `live::Delivery`).
    state: std::sync::Arc<DeliveryState>,
    /// Set once [`Self::finish`] has delivered everything.
    delivered: std::sync::atomic::AtomicBool,
}

/// How a live stream's delivery stands, shared by the stream and its sink.
#[derive(Debug, Default)]
pub struct DeliveryState {
    /// Set when the stream could not be delivered in time (or a signal came, or it closed
    /// undelivered): its sink then lets what is left go instead of waiting for it.
    pub gave_up: std::sync::atomic::AtomicBool,
    /// Set by a sink that delivers in the background (`live::Delivery`), which
    /// [`LiveRecording::finish`] then waits for: whether a flush went through, and whether the
    /// viewer confirmed the stream when it was closed.
    pub background: std::sync::atomic::AtomicBool,
    /// A flush went through.
    pub flushed: std::sync::atomic::AtomicBool,
    /// The stream was closed and the viewer confirmed it.
    pub confirmed: std::sync::atomic::AtomicBool,
    /// Until when closing may wait for the viewer's confirmation.
    pub deadline: std::sync::Mutex<Option<std::time::Instant>>,
}

impl DeliveryState {
    /// Whether waiting for the viewer must stop: given up, a signal, or past the deadline.
    pub fn stop_waiting(&self) -> bool {
        self.gave_up.load(std::sync::atomic::Ordering::SeqCst)
            || crate::simulation::interrupt::requested()
            || self.deadline.lock().unwrap_or_else(|e| e.into_inner()).is_some_and(|d| std::time::Instant::now() >= d)
    }
}

impl Drop for LiveRecording {
    /// A stream closed without its end delivered (an error on the way, a signal) does not wait
    /// for a viewer that may not be there: its sink lets what is left go.
    fn drop(&mut self) {
        if !self.delivered.load(std::sync::atomic::Ordering::SeqCst) {
            self.state.gave_up.store(true, std::sync::atomic::Ordering::SeqCst);
        }
    }
}

impl LiveRecording {
    /// Starts on `rec` (made from [`live_builder`]): logs the scene.
    pub fn start(rec: RecordingStream, scenario: &str, scene: &Scene) -> Result<Self> {
        Self::start_giving_up(rec, scenario, scene, Default::default())
    }

    /// [`Self::start`] with the delivery `state` its sink shares.
    pub fn start_giving_up(rec: RecordingStream, scenario: &str, scene: &Scene, state: std::sync::Arc<DeliveryState>) -> Result<Self> {
        log_world(&rec, scene, std::iter::empty())?;
        Ok(LiveRecording { rec, scene: scene.clone(), scenario: scenario.to_string(), state, delivered: Default::default() })
    }

    /// A run to feed.
    pub fn run(&self) -> LiveRun<'_> {
        LiveRun { live: self, logged: Logged::default(), error: None }
    }

    /// Frames the scene around every finished run (their `positions`, for 2D views), and waits up
    /// to `timeout` for everything to leave: a viewer that went away (or one that never answers)
    /// is an error here. The wait is in slices, between which a signal ends it.
    pub fn finish<'a>(&self, positions: impl Iterator<Item = &'a [f32; 3]>, timeout: Duration) -> Result<()> {
        use std::sync::atomic::Ordering;
        log_world(&self.rec, &self.scene, positions)?;
        let deadline = std::time::Instant::now().checked_add(timeout);
        *self.state.deadline.lock().unwrap_or_else(|e| e.into_inner()) = deadline;
        let failed = |state: &DeliveryState, what: &str| {
            state.gave_up.store(true, Ordering::SeqCst);
            let why = if crate::simulation::interrupt::requested() { format!("stopped by a signal before it was {what}") } else { format!("not {what} within {} s", timeout.as_secs()) };
            anyhow::anyhow!("scenario {}: the live stream was {why}", self.scenario)
        };
        if !self.state.background.load(Ordering::SeqCst) {
            // A sink of this process (a file, the server's stream): one flush, as long as asked.
            self.rec.flush_with_timeout(timeout).with_context(|| format!("scenario {}: the live stream was not delivered", self.scenario))?;
            self.delivered.store(true, Ordering::SeqCst);
            return Ok(());
        }
        // One flush: a sink that delivers in the background says when it went through.
        let flushed = self.rec.flush_with_timeout(Duration::from_millis(250)).is_ok();
        while !flushed && !self.state.flushed.load(Ordering::SeqCst) {
            if self.state.stop_waiting() {
                return Err(failed(&self.state, "delivered"));
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        // Sent is not received: the viewer confirms the stream when it is closed (until the
        // deadline; the sink is swapped for a buffer).
        self.rec.disconnect();
        if !self.state.confirmed.load(Ordering::SeqCst) {
            return Err(failed(&self.state, "confirmed by the viewer"));
        }
        self.delivered.store(true, Ordering::SeqCst);
        Ok(())
    }
}

/// One run being streamed. An error while streaming is kept (the run goes on) and returned by
/// [`LiveRun::finish`].
pub struct LiveRun<'a> {
    live: &'a LiveRecording,
    logged: Logged,
    error: Option<anyhow::Error>,
}

impl LiveRun<'_> {
    /// Sends what `trace` gained since the last update.
    pub fn update(&mut self, trace: &Trace) {
        if self.error.is_some() {
            return;
        }
        match log_trace_since(&self.live.rec, &self.live.scene, trace, self.logged, Some(LIVE_PATH_POINTS)) {
            Ok(logged) => self.logged = logged,
            Err(e) => self.error = Some(e),
        }
    }

    /// Sends the rest of the finished run, its whole path and its termination.
    pub fn finish(self, trace: &Trace) -> Result<()> {
        let what = || format!("scenario {}: streaming {}", self.live.scenario, trace.controller);
        if let Some(e) = self.error {
            return Err(e).with_context(what);
        }
        check(trace).with_context(what)?;
        log_trace_since(&self.live.rec, &self.live.scene, trace, self.logged, None).with_context(what)?;
        log_termination(&self.live.rec, trace).with_context(what)
    }
}

#[cfg(test)]
mod tests {
    use super::super::fixtures::{arc_trace, circle_scene};
    use super::*;

    /// A run streamed in pieces ends up with the rows of the same run logged at once.
    #[test]
    fn a_run_streamed_in_pieces_has_every_row_once() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("live.rrd");
        let full = arc_trace("hybrid", 100, 0.0, 1.0);
        let (builder, layout) = live_builder("circle", &circle_scene(), &["hybrid"], false, &RecordOptions::default()).unwrap();
        let rec = builder.save(&path).unwrap();
        super::super::send_layout(&rec, layout).unwrap();
        let live = LiveRecording::start(rec, "circle", &circle_scene()).unwrap();
        let mut run = live.run();
        for n in [1, 7, 7, 40, 99] {
            let mut part = full.clone();
            // The trace so far: its first n samples and the events before them.
            part.t.truncate(n);
            part.j.truncate(n);
            part.position.truncate(n);
            part.v.truncate(n);
            part.q.truncate(n);
            part.mu.truncate(n);
            part.distance.truncate(n);
            part.perturbation.truncate(n);
            part.state.truncate(n);
            part.theta.iter_mut().for_each(|c| c.truncate(n));
            part.u.iter_mut().for_each(|c| c.truncate(n));
            let t_last = part.t[n - 1];
            part.events.retain(|e| e.t <= t_last);
            run.update(&part);
        }
        run.finish(&full).unwrap();
        live.finish(full.position.iter(), Duration::from_secs(10)).unwrap();
        drop(live); // the footer is written when the stream closes
        let info = super::super::inspect(&path).unwrap();
        for leaf in ["V", "q", "point", "theta", "u"] {
            assert_eq!(info.entity(&format!("/hybrid/{leaf}")).unwrap().rows_on_t, 100, "{leaf}");
        }
        assert_eq!(info.entity("/hybrid/events").unwrap().rows_on_t, full.events.len() as u64);
        assert_eq!(info.entity("/hybrid/termination").unwrap().rows_on_t, 1);
        assert!(info.blueprint.is_some());
    }
}
