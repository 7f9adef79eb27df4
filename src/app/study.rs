//! The studies as library calls (the `sweep` commands): load the scenario, run the study, write
//! its JSON, CSV and recording (each whole, through a temporary file), and return its table.

use std::path::{Path, PathBuf};

use super::study_recordings::{write_eps_recording, write_mc_recording};
use crate::app::progress::Tally;
use crate::app::sweep::monte_carlo::{self, MonteCarlo, Shard};
use crate::app::sweep::{eps, grid};
use crate::error::InputError;
use crate::io::files::{OutputSet, create_dir};
use crate::simulation::lanes::LaneChoice;
use crate::simulation::scenario::{self, Selection};

/// Where a study writes: its folder, and whether it writes a recording beside its JSON and CSV.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyOutput {
    /// The output folder (created if missing).
    pub out: PathBuf,
    /// Whether to write the study's `.rrd` recording.
    pub record: bool,
}

/// `sweep eps`: the ES runs track the averaged runs as ε = f ε_paper shrinks (Theorem 2).
#[derive(Debug, Clone, PartialEq)]
pub struct EpsRequest {
    /// The one scenario and its overrides.
    pub selection: Selection,
    /// The factors f.
    pub factors: Vec<f64>,
    /// SIMD lanes per ensemble (a factor's runs of several seeds); results do not depend on it.
    pub lanes: LaneChoice,
    /// Where the results go.
    pub output: StudyOutput,
}

/// `sweep monte-carlo`: success rates from uniformly drawn initial states.
#[derive(Debug, Clone, PartialEq)]
pub struct MonteCarloRequest {
    /// The one scenario and its overrides.
    pub selection: Selection,
    /// The number N of initial states of the whole study.
    pub runs: usize,
    /// Worker threads (`None`: every core); results do not depend on it.
    pub threads: Option<usize>,
    /// SIMD lanes per ensemble; results do not depend on it.
    pub lanes: LaneChoice,
    /// The part of the study to run.
    pub shard: Shard,
    /// Where the results go.
    pub output: StudyOutput,
}

/// `sweep grid`: every cell of the cartesian product of the varied keys, each cell's runs
/// summarised per controller.
#[derive(Debug, Clone, PartialEq)]
pub struct GridRequest {
    /// The one scenario and its overrides (the base of every cell).
    pub selection: Selection,
    /// The varied keys and their values.
    pub axes: Vec<grid::Axis>,
    /// What each cell runs: seeds or a Monte Carlo.
    pub runs: grid::CellRuns,
    /// Worker threads (`None`: every core); results do not depend on it.
    pub threads: Option<usize>,
    /// SIMD lanes per ensemble; results do not depend on it.
    pub lanes: LaneChoice,
    /// The part of the grid to run (its cells c with c mod N = K - 1).
    pub shard: Shard,
    /// Where the results go.
    pub output: StudyOutput,
}

/// Runs a grid study (or one shard of it), writes its JSON, CSV, Parquet and (for a whole grid of
/// one or two axes) one SVG figure per controller, and returns its table.
pub fn sweep_grid(request: &GridRequest) -> anyhow::Result<String> {
    sweep_grid_with(request, &crate::app::progress::bar(0))
}

/// [`sweep_grid`], saying its progress to `tally` (cells' runs).
pub fn sweep_grid_with(request: &GridRequest, tally: &dyn Tally) -> anyhow::Result<String> {
    let (g, secs) = grid_study_into(request, Some(&request.output.out), tally)?;
    let stem = match g.shard {
        None => format!("{}.grid", g.scenario),
        Some(s) => format!("{}.grid.shard-{}-of-{}", g.scenario, s.index, s.count),
    };
    write_grid(&request.output.out, &stem, &g)?;
    Ok(format!("{}took {secs:.2} s\n", grid::table(&g)))
}

/// The grid study of `sweep grid` without its files (what the Python front calls), with its
/// seconds; [`Interrupted`](crate::simulation::interrupt::Interrupted) if it was stopped.
pub fn grid_study(request: &GridRequest, progress: &(dyn Fn() + Sync)) -> anyhow::Result<grid::Grid> {
    let source = request.selection.load_one("sweep grid")?;
    check_threads(request.threads)?;
    let pool = rayon::ThreadPoolBuilder::new().num_threads(request.threads.unwrap_or(0)).build()?;
    let g = pool.install(|| grid::grid(&request.selection, &request.axes, &request.runs, request.lanes, request.shard, progress))?;
    stopped_early(&source)?;
    Ok(g)
}

fn grid_study_into(request: &GridRequest, out: Option<&Path>, tally: &dyn Tally) -> anyhow::Result<(grid::Grid, f64)> {
    let cells = grid::cells(&request.axes)?.len();
    request.shard.check(cells)?;
    check_threads(request.threads)?;
    if let Some(out) = out {
        create_dir(out)?;
    }
    tally.begin((request.shard.len(cells) * request.runs.len()) as u64);
    let start = std::time::Instant::now();
    let g = grid_study(request, &|| tally.tick());
    tally.end();
    Ok((g?, start.elapsed().as_secs_f64()))
}

/// The grid's files as one set: JSON, CSV, Parquet, and a figure per controller where it has one
/// (one or two axes, a whole grid, with the feature `cli`).
fn write_grid(out: &Path, stem: &str, g: &grid::Grid) -> anyhow::Result<()> {
    let mut set = OutputSet::new(out, {
        let stem = stem.to_string();
        move |n: &str| n.strip_prefix(&stem).is_some_and(|rest| [".json", ".csv", ".parquet"].contains(&rest) || (rest.starts_with('.') && rest.ends_with(".svg")))
    });
    set.write_json(&format!("{stem}.json"), g)?;
    set.write(&format!("{stem}.csv"), |w| grid::write_csv(g, w))?;
    set.write_bytes(&format!("{stem}.parquet"), &crate::io::export::parquet::encode_batch(&grid::batch(g), Vec::new())?)?;
    // The figures need the command line's plotters; the library alone writes the tables.
    #[cfg(feature = "cli")]
    if g.shard.is_none() && crate::app::report::grid_figure::drawable(g) {
        for c in &g.controllers {
            set.write_with(&format!("{stem}.{c}.svg"), |tmp| crate::app::report::grid_figure::render(tmp, g, c))?;
        }
    }
    set.commit().map(|_| ())
}

/// Runs the eps-sweep for each of `seeds` (`sweep eps --seeds`), writes
/// `<scenario>.eps-sweep-seeds.json`, and returns its table.
pub fn sweep_eps_seeds(request: &EpsRequest, seeds: &[u64]) -> anyhow::Result<String> {
    sweep_eps_seeds_with(request, seeds, &crate::app::progress::bar(0))
}

/// [`sweep_eps_seeds`], saying its progress to `tally` (its ES and averaged runs).
pub fn sweep_eps_seeds_with(request: &EpsRequest, seeds: &[u64], tally: &dyn Tally) -> anyhow::Result<String> {
    let source = request.selection.load_one("sweep eps")?;
    scenario::prepare(source.clone())?;
    crate::app::sweep::eps::check_factors(&request.factors)?;
    create_dir(&request.output.out)?;
    let start = std::time::Instant::now();
    tally.begin(2 * (request.factors.len() * seeds.len()) as u64);
    let result = crate::app::sweep::eps_seeds::eps_sweep_seeds_in(&source, &request.factors, seeds, request.lanes, &|| tally.tick())?;
    tally.end();
    stopped_early(&source)?;
    let secs = start.elapsed().as_secs_f64();
    let name = format!("{}.eps-sweep-seeds.json", result.scenario);
    let mut set = OutputSet::new(&request.output.out, study_family(&format!("{}.eps-sweep-seeds", result.scenario), &["json"]));
    set.write_json(&name, &result)?;
    set.commit()?;
    Ok(format!("{}took {secs:.2} s\n", crate::app::sweep::eps_seeds::table(&result)))
}

/// Runs an eps-sweep, writes its JSON and recording, and returns its table.
pub fn sweep_eps(request: &EpsRequest) -> anyhow::Result<String> {
    sweep_eps_with(request, &crate::app::progress::bar(0))
}

/// [`sweep_eps`], saying its progress to `tally` (its ES and averaged runs).
pub fn sweep_eps_with(request: &EpsRequest, tally: &dyn Tally) -> anyhow::Result<String> {
    let source = request.selection.load_one("sweep eps")?;
    scenario::prepare(source.clone())?;
    crate::app::sweep::eps::check_factors(&request.factors)?;
    let out = &request.output.out;
    create_dir(out)?;
    let start = std::time::Instant::now();
    tally.begin(2 * request.factors.len() as u64);
    // One seed: its factors' runs differ in length too much to share lanes (see `eps_sweeps`).
    let (result, curves) = eps::eps_sweep_with(&source, &request.factors, &|| tally.tick())?;
    tally.end();
    stopped_early(&source)?;
    let secs = start.elapsed().as_secs_f64();
    let stem = format!("{}.eps-sweep", result.scenario);
    let mut set = OutputSet::new(out, study_family(&stem, &["json", "rrd"]));
    set.write_json(&format!("{stem}.json"), &result)?;
    if request.output.record {
        set.write_with(&format!("{stem}.rrd"), |tmp| write_eps_recording(tmp, &result, &curves))?;
    }
    set.commit()?;
    Ok(format!("{}took {secs:.2} s\n", eps::table(&result)))
}

/// Runs a Monte Carlo study (or one shard of it), writes its JSON, CSV and recording, and returns
/// its table.
pub fn sweep_monte_carlo(request: &MonteCarloRequest) -> anyhow::Result<String> {
    sweep_monte_carlo_with(request, &crate::app::progress::bar(0))
}

/// [`sweep_monte_carlo`], saying its progress to `tally` (its initial states).
pub fn sweep_monte_carlo_with(request: &MonteCarloRequest, tally: &dyn Tally) -> anyhow::Result<String> {
    let shard = request.shard;
    let out = &request.output.out;
    tally.begin(shard.len(request.runs) as u64);
    let start = std::time::Instant::now();
    let (mc, prepared) = monte_carlo_study_into(&request.selection, request.runs, request.threads, request.lanes, shard, Some(out), &|| tally.tick())?;
    tally.end();
    let secs = start.elapsed().as_secs_f64();
    let stem = if shard == Shard::WHOLE { format!("{}.monte-carlo", mc.scenario) } else { format!("{}.monte-carlo.shard-{}-of-{}", mc.scenario, shard.index, shard.count) };
    let record = request.output.record.then(|| prepared.scene());
    write_outputs(out, &stem, &mc, record)?;
    Ok(format!("{}took {secs:.2} s\n", monte_carlo::table(&mc)))
}

/// The Monte Carlo study of `sweep monte-carlo` without its files (what the Python front calls):
/// the scenario's controllers and the ablation (an explicit controller list is taken as is), on
/// `threads` workers (`None`: every core) in `lanes`; `progress` is called after each initial state. Returns
/// the study and the prepared scenario (for its scene), or [`Interrupted`](crate::simulation::interrupt::Interrupted)
/// if a signal cut it short.
pub fn monte_carlo_study(
    selection: &Selection,
    runs: usize,
    threads: Option<usize>,
    lanes: LaneChoice,
    shard: Shard,
    progress: &(dyn Fn() + Sync),
) -> anyhow::Result<(MonteCarlo, scenario::Prepared)> {
    monte_carlo_study_into(selection, runs, threads, lanes, shard, None, progress)
}

/// [`monte_carlo_study`], with the folder `out` its files will go to checked (created, writable)
/// after the input and before any run.
fn monte_carlo_study_into(
    selection: &Selection,
    runs: usize,
    threads: Option<usize>,
    lanes: LaneChoice,
    shard: Shard,
    out: Option<&Path>,
    progress: &(dyn Fn() + Sync),
) -> anyhow::Result<(MonteCarlo, scenario::Prepared)> {
    let loaded = selection.load_one("sweep monte-carlo")?;
    let source = if selection.controllers.is_some() { loaded } else { monte_carlo::with_ablation(&loaded) };
    let prepared = scenario::prepare(source.clone())?;
    check_threads(threads)?;
    monte_carlo::check_runs(runs)?;
    shard.check(runs)?;
    if let Some(out) = out {
        create_dir(out)?;
    }
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads.unwrap_or(0)).build()?;
    let mc = pool.install(|| monte_carlo::monte_carlo_in(&source, runs, shard, lanes, progress))?;
    stopped_early(&source)?;
    Ok((mc, prepared))
}

/// A merged study: a grid or a Monte Carlo.
#[derive(Debug, Clone, PartialEq)]
pub enum Merged {
    /// Shards of a grid.
    Grid(grid::Grid),
    /// Shards of a Monte Carlo.
    MonteCarlo(MonteCarlo),
}

/// Merges the shards of one grid or one Monte Carlo (each its JSON, named for errors by where it
/// came from): every part must be of the same study, and together complete; the result is the
/// single machine's, byte for byte.
pub fn merge_parts(named: Vec<(String, serde_json::Value)>) -> Result<Merged, InputError> {
    if named.first().is_some_and(|(_, v)| v.get("axes").is_some()) {
        let parts: Vec<grid::Grid> =
            named.into_iter().map(|(f, v)| serde_json::from_value(v).map_err(|e| InputError::new(f, format!("not a grid study (as the first part is): {e}")))).collect::<Result<_, InputError>>()?;
        return Ok(Merged::Grid(grid::merge(&parts)?));
    }
    let named: Vec<(String, MonteCarlo)> = named
        .into_iter()
        .map(|(f, v)| {
            let mc = serde_json::from_value(v).map_err(|e| InputError::new(f.clone(), format!("not a Monte Carlo result: {e}")))?;
            Ok((f, mc))
        })
        .collect::<Result<_, InputError>>()?;
    crate::app::sweep::shards::check_complete(&named)?;
    let parts: Vec<MonteCarlo> = named.into_iter().map(|(_, mc)| mc).collect();
    Ok(Merged::MonteCarlo(monte_carlo::merge(&parts)?))
}

/// Merges Monte Carlo or grid shards (their JSON files) into the study's result in `out`; returns
/// its table.
pub fn sweep_merge(files: &[PathBuf], out: &Path) -> anyhow::Result<String> {
    let read = |f: &PathBuf| -> Result<(String, serde_json::Value), InputError> {
        let name = f.display().to_string();
        let text = std::fs::read_to_string(f).map_err(|e| InputError::new(&name, format!("cannot read: {e}")))?;
        let value = serde_json::from_str(&text).map_err(|e| InputError::new(&name, format!("not a Monte Carlo or grid result (not JSON): {e}")))?;
        Ok((name, value))
    };
    let named: Vec<(String, serde_json::Value)> = files.iter().map(read).collect::<Result<_, _>>()?;
    match merge_parts(named)? {
        Merged::Grid(g) => {
            create_dir(out)?;
            write_grid(out, &format!("{}.grid", g.scenario), &g)?;
            Ok(grid::table(&g))
        }
        Merged::MonteCarlo(mc) => {
            create_dir(out)?;
            write_outputs(out, &format!("{}.monte-carlo", mc.scenario), &mc, None)?;
            Ok(monte_carlo::table(&mc))
        }
    }
}

/// The most worker threads a study takes: more than a few per core only costs memory (each
/// thread has its own stack) and time to start them.
pub fn max_threads() -> usize {
    8 * std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// `--threads`: at least 1, at most [`max_threads`].
fn check_threads(threads: Option<usize>) -> Result<(), InputError> {
    match threads {
        Some(k) if k == 0 || k > max_threads() => Err(InputError::new("--threads", format!("must be in 1..={} (8 per core of this machine), got {k}", max_threads()))),
        _ => Ok(()),
    }
}

/// [`Interrupted`](crate::simulation::interrupt::Interrupted) if the study of `source` was
/// stopped (its stop: a signal, or a call's own flag) and its runs cut short: its rates and
/// errors would be wrong, so nothing is written or returned.
pub fn stopped_early(source: &scenario::Source) -> anyhow::Result<()> {
    if source.stop.requested() {
        return Err(crate::simulation::interrupt::Interrupted("the study's runs were stopped early, so nothing was written".into()).into());
    }
    Ok(())
}

/// The study's JSON and CSV, and its recording if `record` gives the scene, as one set.
fn write_outputs(out: &Path, stem: &str, mc: &MonteCarlo, record: Option<crate::example::scene::Scene>) -> anyhow::Result<()> {
    let mut set = OutputSet::new(out, study_family(stem, &["json", "csv", "rrd"]));
    set.write_json(&format!("{stem}.json"), mc)?;
    set.write(&format!("{stem}.csv"), |w| monte_carlo::write_csv(mc, w))?;
    if let Some(scene) = record {
        set.write_with(&format!("{stem}.rrd"), |tmp| write_mc_recording(tmp, mc, &scene))?;
    }
    set.commit().map(|_| ())
}

/// The files of a study's set `<stem>.<ext>` for each of `extensions`: what an earlier run of the
/// same study wrote, which the new set replaces as a whole.
pub fn study_family(stem: &str, extensions: &[&str]) -> impl Fn(&str) -> bool + 'static {
    let names: Vec<String> = extensions.iter().map(|e| format!("{stem}.{e}")).collect();
    move |n: &str| names.iter().any(|m| m == n)
}
