//! Writing the runs of one scenario to a Rerun recording: the static scene under `/world/`, each run
//! under `/<controller>/` (see `run.rs`), and the layout; to a file, atomically, or to any stream.

use std::path::Path;

use anyhow::{Context, Result, bail};
use rerun::RecordingStream;

use super::run::log_trace;
use super::world::log_world;
use crate::example::scene::Scene;
use crate::simulation::scenario::Prepared;
use crate::simulation::trace::Trace;

/// How a recording is identified, so that viewers group, name and lay it out consistently.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordOptions {
    /// Rerun application id: recordings of one application share their layout (blueprint) in the
    /// viewer, so recordings whose layouts differ need their own (see
    /// `RecordOptions::of`).
    pub application_id: String,
    /// Seed of the runs, part of the recording id so that reruns of the same inputs get the same id.
    pub seed: u64,
    /// A digest of everything else the runs were made from (the whole scenario), also part of the
    /// recording id: two recordings of one scenario and seed that differ in ε are two recordings
    /// in a viewer, not one with every curve twice.
    pub fingerprint: Option<String>,
    /// The name a viewer lists the recording by (`<unknown>` without one).
    pub name: Option<String>,
    /// The "as in the paper" tab (`Prepared::paper_view`); without it the recording has the
    /// side-by-side layout only.
    pub paper: Option<crate::example::scene::PaperView>,
}

impl Default for RecordOptions {
    fn default() -> Self {
        RecordOptions { application_id: "synseek".to_string(), seed: 0, fingerprint: None, name: None, paper: None }
    }
}

impl RecordOptions {
    /// How the recordings of `p` are identified and laid out (with the "as in the paper" tab): an
    /// application id per scenario and set of controllers (a viewer lays out every recording of
    /// one application with the latest layout it received, and the layout is one view per
    /// controller), a recording id from the seed and the whole scenario's
    /// [`Prepared::fingerprint`], and a name.
    pub fn of(p: &Prepared) -> Self {
        RecordOptions { paper: Some(p.paper_view()), ..Self::stream_of(p) }
    }

    /// [`Self::of`] without the "as in the paper" tab (a live stream's).
    pub fn stream_of(p: &Prepared) -> Self {
        let laws: Vec<&str> = p.config.controllers.iter().map(|l| l.name()).collect();
        RecordOptions {
            application_id: format!("synseek {} [{}]", p.name(), laws.join(" ")),
            seed: p.config.seed,
            fingerprint: Some(p.fingerprint()),
            name: Some(format!("{} seed {}", p.name(), p.config.seed)),
            paper: None,
        }
    }

    /// The recording id of `scenario`: `<scenario>-seed-<seed>`, then `-<fingerprint>` if there is
    /// one; a function of the inputs only (never random), so the same inputs give the same id.
    pub fn recording_id(&self, scenario: &str) -> String {
        match &self.fingerprint {
            Some(f) => format!("{scenario}-seed-{}-{f}", self.seed),
            None => format!("{scenario}-seed-{}", self.seed),
        }
    }

    /// The ids and name of the recording of `scenario`.
    pub fn ids(&self, scenario: &str) -> super::save::RecordingIds {
        super::save::RecordingIds { application: self.application_id.clone(), recording: self.recording_id(scenario), name: self.name.clone() }
    }
}

/// The scenario and seed a recording id of [`RecordOptions::recording_id`] names
/// (`circle-seed-3` or `circle-seed-3-<fingerprint>`); `None` for any other id.
pub fn scenario_and_seed(recording_id: &str) -> Option<(&str, u64)> {
    let (scenario, rest) = recording_id.rsplit_once("-seed-")?;
    let seed = rest.split_once('-').map_or(rest, |(seed, _)| seed);
    Some((scenario, seed.parse().ok()?))
}

/// Writes the recording of `scenario` (scene, runs and layout) to `path`, atomically: the file is
/// written under a temporary name in the same folder and renamed only once complete, so a reader
/// never sees a partial recording.
pub fn write_recording(path: &Path, scenario: &str, scene: &Scene, traces: &[Trace], options: &RecordOptions) -> Result<()> {
    let name = path.file_name().map(|n| n.to_string_lossy().to_string()).context("a recording's path names a file")?;
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let mut set = crate::io::files::OutputSet::new(dir, |_| false);
    set.write_with(&name, |tmp| write_recording_to(tmp, scenario, scene, traces, options))?;
    set.commit().map(|_| ())
}

/// Writes the whole recording of `scenario` to `path`, which it creates (a temporary file of an
/// [`OutputSet`](crate::io::files::OutputSet)).
pub fn write_recording_to(path: &Path, scenario: &str, scene: &Scene, traces: &[Trace], options: &RecordOptions) -> Result<()> {
    super::save::save_to(path, &options.ids(scenario), super::run_layout(scene, traces, options.paper.as_ref()), |rec| log_to_stream(rec, scenario, scene, traces, options.paper.as_ref()))
}

/// Logs the scene and every run to `rec`, whatever its sink (file, pipe, memory), so that saving
/// and streaming share one description of the recording; with `paper`, also what the tab "as in
/// the paper" draws. The blueprint is not sent here.
pub fn log_to_stream(rec: &RecordingStream, scenario: &str, scene: &Scene, traces: &[Trace], paper: Option<&crate::example::scene::PaperView>) -> Result<()> {
    for (k, trace) in traces.iter().enumerate() {
        check(trace).with_context(|| format!("scenario {scenario}: trace {k} is inconsistent"))?;
        if traces[..k].iter().any(|o| o.controller == trace.controller) {
            bail!("scenario {scenario}: two traces of controller {:?}", trace.controller);
        }
    }
    log_world(rec, scene, traces.iter().flat_map(|tr| &tr.position))?;
    for trace in traces {
        log_trace(rec, scene, trace).with_context(|| format!("scenario {scenario}: logging {}", trace.controller))?;
    }
    paper.map_or(Ok(()), |paper| super::paper::log_paper(rec, paper, traces))
}

/// Every column of a trace must have one value per sample, or the recorded rows would be shifted.
pub(super) fn check(trace: &Trace) -> Result<()> {
    let c = &trace.controller;
    if c.is_empty() || c.contains(['/', ' ']) {
        bail!("controller name {c:?} cannot be an entity path part");
    }
    let n = trace.len();
    let mut columns = vec![
        ("j", trace.j.len()),
        ("position", trace.position.len()),
        ("v", trace.v.len()),
        ("q", trace.q.len()),
        ("mu", trace.mu.len()),
        ("distance", trace.distance.len()),
        ("perturbation", trace.perturbation.len()),
    ];
    columns.extend(trace.theta.iter().map(|c| ("theta", c.len())));
    columns.extend(trace.u.iter().map(|c| ("u", c.len())));
    columns.extend(trace.clearance.as_ref().map(|c| ("clearance", c.len())));
    columns.extend(trace.attitude.as_ref().map(|c| ("attitude", c.len())));
    columns.extend(trace.heading.as_ref().map(|c| ("heading", c.len())));
    for (name, len) in columns {
        if len != n {
            bail!("{c}: column {name} has {len} values for {n} samples");
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::fixtures::{arc_trace, circle_scene, written_circle};
    use super::super::run::entity;
    use super::*;
    use crate::example::scene::{SceneDim, SceneItem};

    #[test]
    fn recording_holds_every_run_and_no_temporary_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = written_circle(dir.path());
        let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(names, ["circle.rrd"], "only the recording is left");

        let info = super::super::inspect(&path).unwrap();
        assert_eq!(info.recording_id, "circle-seed-0");
        assert_eq!(info.application_id, "synseek");
        for t in ["t", "j"] {
            assert!(info.timelines.iter().any(|n| n == t), "timeline {t}: {:?}", info.timelines);
        }
        for c in ["hybrid", "nonhybrid"] {
            for leaf in ["path", "point", "jumps", "events", "V", "q", "mu", "distance", "perturbation", "theta", "u", "theta_switch"] {
                let e = info.entity(&entity(c, leaf)).unwrap_or_else(|| panic!("{c}/{leaf} missing"));
                let rows = match leaf {
                    "path" | "jumps" => 0,
                    "events" => 2,
                    "theta_switch" => 1,
                    _ => 100,
                };
                assert_eq!(e.rows_on_t, rows, "{c}/{leaf}");
                // θ and u one component per direction (two here).
                let width = match leaf {
                    "theta" | "u" => Some(2),
                    "path" | "jumps" | "events" | "point" => None,
                    _ => Some(1),
                };
                assert_eq!(e.components, width, "{c}/{leaf}");
            }
            assert!(info.entity(&entity(c, "clearance")).is_none());
            assert!(info.entity(&entity(c, "body")).is_none());
        }
        for w in ["/world/circle", "/world/target", "/world/bad"] {
            assert!(info.entity(w).unwrap().static_rows > 0, "{w}");
        }
        let bp = info.blueprint.as_ref().expect("a blueprint");
        assert!(bp.entity_count > 0);
    }

    #[test]
    fn rigid_body_and_sphere_are_recorded_in_3d() {
        let scene = Scene { dim: SceneDim::Three, items: vec![SceneItem::Sphere { name: "sphere".into(), radius: 1.0, color: [120, 120, 200, 40] }], rigid_body: true };
        let mut tr = arc_trace("hybrid", 50, 0.0, 1.0);
        tr.attitude = Some(
            (0..50)
                .map(|k| {
                    let (s, c) = (k as f32 * 0.05).sin_cos();
                    [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
                })
                .collect(),
        );
        tr.clearance = Some(vec![1.0; 50]);
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("sphere.rrd");
        let options = RecordOptions { seed: 7, ..RecordOptions::default() };
        write_recording(&path, "sphere", &scene, &[tr], &options).unwrap();
        let info = super::super::inspect(&path).unwrap();
        assert_eq!(info.recording_id, "sphere-seed-7");
        for (e, rows) in [("/hybrid/body", 50), ("/hybrid/clearance", 50), ("/hybrid/point", 50)] {
            assert_eq!(info.entity(e).unwrap().rows_on_t, rows, "{e}");
        }
        for e in ["/hybrid/body/box", "/hybrid/body/axes", "/world/sphere", "/hybrid/path"] {
            assert!(info.entity(e).unwrap().static_rows > 0, "{e}");
        }
    }

    #[test]
    fn inconsistent_traces_are_refused() {
        let mut tr = arc_trace("hybrid", 10, 0.0, 1.0);
        tr.q.pop();
        let (rec, _storage) = rerun::RecordingStreamBuilder::new("synseek").memory().unwrap();
        let err = log_to_stream(&rec, "circle", &circle_scene(), &[tr], None).unwrap_err();
        assert!(format!("{err:#}").contains("column q has 9 values for 10 samples"), "{err:#}");
        let twice = [arc_trace("hybrid", 10, 0.0, 1.0), arc_trace("hybrid", 10, 0.0, 1.0)];
        assert!(log_to_stream(&rec, "circle", &circle_scene(), &twice, None).is_err());
    }

    #[test]
    fn non_finite_samples_and_empty_runs_are_recorded() {
        let mut broken = arc_trace("hybrid", 20, 0.0, 1.0);
        broken.position[19] = [f32::NAN, 0.0, 0.0];
        broken.v[19] = f64::INFINITY;
        let empty = Trace::new("nonhybrid", 1, 1);
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("broken.rrd");
        write_recording(&path, "broken", &circle_scene(), &[broken, empty], &RecordOptions::default()).unwrap();
        let info = super::super::inspect(&path).unwrap();
        assert_eq!(info.entity("/hybrid/point").unwrap().rows_on_t, 19);
        assert_eq!(info.entity("/hybrid/V").unwrap().rows_on_t, 20);
        assert!(info.entity("/nonhybrid/path").is_some());
        assert!(info.entity("/nonhybrid/V").is_none());
    }

    #[test]
    fn failed_write_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let mut tr = arc_trace("hybrid", 10, 0.0, 1.0);
        tr.v.clear();
        let path = dir.path().join("bad.rrd");
        assert!(write_recording(&path, "circle", &circle_scene(), &[tr], &RecordOptions::default()).is_err());
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }
}
