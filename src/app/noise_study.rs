//! `sweep noise` as a library call: run the noise sweep, write its JSON, CSV, SVG figure and
//! recording (each written whole, through a temporary file), and return its table.

use crate::app::study::{StudyOutput, stopped_early, study_family};
use crate::app::sweep::noise::{self, NoiseRequest, noise_sweep_in};
use crate::io::files::{OutputSet, create_dir};
use crate::io::record::{RecordOptions, write_recording_to};
use crate::simulation::scenario::{self, Selection};

/// `sweep noise`: the q-logic's hysteresis under measurement noise.
#[derive(Debug, Clone)]
pub struct NoiseStudyRequest {
    /// The one scenario and its overrides.
    pub selection: Selection,
    /// Levels, deltas, runs per cell, kind and hold.
    pub sweep: NoiseRequest,
    /// The lanes a cell's runs are stepped in (the result does not depend on them).
    pub lanes: crate::simulation::lanes::LaneChoice,
    /// Where the results go.
    pub output: StudyOutput,
}

pub use crate::app::sweep::noise::parse_kind;

/// Runs a noise sweep, writes its outputs, and returns its table.
pub fn sweep_noise(request: &NoiseStudyRequest) -> anyhow::Result<String> {
    sweep_noise_with(request, &crate::app::progress::bar(0))
}

/// [`sweep_noise`], saying its progress to `tally` (its runs).
pub fn sweep_noise_with(request: &NoiseStudyRequest, tally: &dyn crate::app::progress::Tally) -> anyhow::Result<String> {
    let source = request.selection.load_one("sweep noise")?;
    let prepared = scenario::prepare(source.clone())?;
    noise::check_request(&request.sweep)?;
    let out = &request.output.out;
    // Before the work: a folder that cannot be written is refused at once.
    create_dir(out)?;
    let start = std::time::Instant::now();
    let r = &request.sweep;
    tally.begin((r.deltas.len() * r.levels.len() * r.runs) as u64);
    let (result, traces) = noise_sweep_in(&source, r, request.lanes, &|| tally.tick())?;
    tally.end();
    stopped_early(&source)?;
    let secs = start.elapsed().as_secs_f64();
    let stem = format!("{}.noise-sweep", result.scenario);
    let mut set = OutputSet::new(out, study_family(&stem, &["json", "csv", "svg", "rrd"]));
    set.write_json(&format!("{stem}.json"), &result)?;
    set.write_bytes(&format!("{stem}.csv"), noise::csv(&result).as_bytes())?;
    set.write_with(&format!("{stem}.svg"), |tmp| crate::app::report::noise_figure::render(tmp, &result))?;
    if request.output.record {
        let name = format!("{}-noise-sweep", result.scenario);
        let options = RecordOptions {
            application_id: format!("synseek {} noise-sweep", result.scenario),
            seed: result.seed,
            name: Some(format!("{} noise-sweep seed {}", result.scenario, result.seed)),
            ..RecordOptions::default()
        };
        set.write_with(&format!("{stem}.rrd"), |tmp| write_recording_to(tmp, &name, &prepared.scene(), &traces, &options))?;
    }
    set.commit()?;
    Ok(format!("{}\ntook {secs:.2} s\n", noise::table(&result)))
}
