//! `synseek._synseek`: the library's calls for Python. Each takes a scenario as the command line
//! does (a built-in name, a file or TOML text, `key=value` overrides, seed, horizon, controllers),
//! runs with the GIL released (see `detached`), and hands its tables over as Arrow streams (see
//! `stream`) and its summaries as JSON text. The Python package `synseek` wraps these in keyword
//! arguments, dicts and pyarrow tables.
//!
//! The calls work on one [`Registry`]: the paper's examples in `synseek._synseek`, or a user's
//! own, for a crate that builds its own extension module with [`init_module`] (see
//! `python/examples/arm_extension`) and hands it to `synseek.use_extension`.

mod detached;
mod stream;

use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use synseek::app::sweep::monte_carlo::Shard;
use synseek::error::{InputError, one_line};
use synseek::simulation::interrupt::Interrupted;
use synseek::simulation::scenario::{Registry, Selection};

use stream::ArrowStream;

pyo3::create_exception!(
    _synseek,
    ScenarioError,
    PyValueError,
    "Bad input: a scenario, a field, a value out of its range. The message names the file, the field and what is allowed, as the command line's does."
);

/// A failure as Python sees it: bad input is a `ScenarioError` (a `ValueError`), an interrupted
/// study a `KeyboardInterrupt`, anything else a `RuntimeError`; the message is the command line's
/// one line.
fn py_err(e: anyhow::Error) -> PyErr {
    if e.downcast_ref::<InputError>().is_some() {
        ScenarioError::new_err(one_line(&e))
    } else if e.downcast_ref::<Interrupted>().is_some() {
        PyKeyboardInterrupt::new_err(one_line(&e))
    } else {
        PyRuntimeError::new_err(one_line(&e))
    }
}

/// The registry of this extension module (set once, by [`init_module`]).
static REGISTRY: std::sync::OnceLock<Registry> = std::sync::OnceLock::new();

fn registry() -> Registry {
    REGISTRY.get().cloned().unwrap_or_default()
}

fn json<T: serde::Serialize>(value: &T) -> String {
    serde_json::to_string(value).expect("plain JSON values")
}

/// The scenario of a call, as the command line's options give it.
#[allow(clippy::too_many_arguments)]
fn selection(scenario: Option<String>, config: Option<String>, config_text: Option<String>, set: Vec<String>, seed: Option<u64>, t_end: Option<f64>, controllers: Option<Vec<String>>) -> Selection {
    Selection { registry: registry(), names: scenario.into_iter().collect(), config: config.map(PathBuf::from), config_text, sets: set, seed, t_end, controllers, stop: None }
}

/// `selection` stopping on the call's own `stop` (see `detached`).
fn stopping(selection: &Selection, stop: synseek::simulation::interrupt::Stop) -> Selection {
    Selection { stop: Some(stop), ..selection.clone() }
}

/// Every registered scenario (name, description, example, controllers) as JSON, `synseek list --json`.
#[pyfunction]
fn scenarios_json() -> PyResult<String> {
    synseek::app::run::list_json(&registry()).map_err(|e| py_err(e.into()))
}

/// Runs one scenario; returns its summary (JSON) and each controller's hybrid arc.
#[pyfunction]
#[pyo3(signature = (scenario = None, *, config = None, config_text = None, set = Vec::new(), seed = None, t_end = None, controllers = None, record = None))]
#[allow(clippy::too_many_arguments)]
fn run(
    py: Python<'_>,
    scenario: Option<String>,
    config: Option<String>,
    config_text: Option<String>,
    set: Vec<String>,
    seed: Option<u64>,
    t_end: Option<f64>,
    controllers: Option<Vec<String>>,
    record: Option<PathBuf>,
) -> PyResult<(String, Vec<(String, ArrowStream)>)> {
    let selection = selection(scenario, config, config_text, set, seed, t_end, controllers);
    detached::run(py, None, move |stop| run_arcs(&stopping(&selection, stop), record.as_deref()))?.map_err(py_err)
}

/// The work of [`run`] without Python: what the speed comparison times on its Rust side.
fn run_arcs(selection: &Selection, record: Option<&std::path::Path>) -> anyhow::Result<(String, Vec<(String, ArrowStream)>)> {
    let done = synseek::app::run::run_in_memory(selection, record)?;
    let p = &done.prepared;
    let traces: Vec<_> = done.traces.iter().collect();
    let arcs = synseek::io::export::arcs_of_runs(p.name(), p.config.seed, &synseek::io::record::RecordOptions::stream_of(&p).recording_id(p.name()), &traces)
        .into_iter()
        .map(|a| (a.controller.clone(), ArrowStream::new(synseek::io::export::arrow::arc_batch(a))))
        .collect();
    Ok((json(&done.summary), arcs))
}

/// Seconds per call of the library's own run of `scenario` (everything [`run`] does but the
/// Python boundary), `repeats` times: the reference of the speed comparison.
#[pyfunction]
fn library_run_seconds(py: Python<'_>, scenario: String, repeats: usize) -> PyResult<Vec<f64>> {
    let selection = Selection { registry: registry(), ..Selection::builtin(&scenario) };
    py.detach(move || {
        (0..repeats)
            .map(|_| {
                let start = std::time::Instant::now();
                let out = run_arcs(&selection, None);
                let secs = start.elapsed().as_secs_f64();
                out.map(|_| secs)
            })
            .collect::<anyhow::Result<Vec<f64>>>()
    })
    .map_err(py_err)
}

/// The Monte Carlo study of `sweep monte-carlo` (no files): its summary (JSON, without the runs),
/// its per-run table, and for a shard (`shard` is (K, N)) the whole result as JSON, what [`merge`]
/// takes.
#[pyfunction]
#[pyo3(signature = (scenario, runs, *, start = None, config = None, config_text = None, set = Vec::new(), seed = None, t_end = None, controllers = None, threads = None, shard = None, progress = None))]
#[allow(clippy::too_many_arguments)]
fn monte_carlo(
    py: Python<'_>,
    scenario: Option<String>,
    runs: usize,
    start: Option<String>,
    config: Option<String>,
    config_text: Option<String>,
    set: Vec<String>,
    seed: Option<u64>,
    t_end: Option<f64>,
    controllers: Option<Vec<String>>,
    threads: Option<usize>,
    shard: Option<(usize, usize)>,
    progress: Option<Bound<'_, PyAny>>,
) -> PyResult<(String, ArrowStream, Option<String>)> {
    let mut selection = selection(scenario, config, config_text, set, seed, t_end, controllers);
    if let Some(text) = &start {
        selection.sets.push(synseek::app::sweep::starts::start_override(text).map_err(|e| py_err(e.into()))?);
    }
    let shard = shard_of(shard).map_err(|e| py_err(e.into()))?;
    let done = AtomicUsize::new(0);
    let counter = &done;
    let watch = progress.as_ref().map(|callback| detached::Progress { callback, total: shard.len(runs), done: counter });
    let work = move |stop| {
        let (mut mc, _) = synseek::app::study::monte_carlo_study(&stopping(&selection, stop), runs, threads, synseek::simulation::lanes::LaneChoice::auto(), shard, &|| {
            counter.fetch_add(1, Ordering::Relaxed);
        })?;
        let table = ArrowStream::new(synseek::app::sweep::monte_carlo::batch(&mc));
        let whole = (shard != Shard::WHOLE).then(|| json(&mc));
        mc.runs.clear();
        anyhow::Ok((json(&mc), table, whole))
    };
    detached::run(py, watch, work)?.map_err(py_err)
}

/// `shard=(K, N)` as `--shard K/N` takes it.
fn shard_of(shard: Option<(usize, usize)>) -> Result<Shard, InputError> {
    match shard {
        None => Ok(Shard::WHOLE),
        Some((k, n)) => Shard::parse(&format!("{k}/{n}")).map_err(|e| InputError::new("shard", e.to_string())),
    }
}

/// Merges the shards of one Monte Carlo or grid study (each its whole JSON, as the sharded calls
/// return it): the single call's summary, table and whole JSON, byte for byte.
#[pyfunction]
fn merge(py: Python<'_>, parts: Vec<String>) -> PyResult<(String, ArrowStream, String)> {
    py.detach(move || {
        let named = parts
            .iter()
            .enumerate()
            .map(|(k, text)| {
                let field = format!("parts[{k}]");
                serde_json::from_str(text).map(|v| (field.clone(), v)).map_err(|e| InputError::new(field, format!("not a study's JSON: {e}")))
            })
            .collect::<Result<Vec<_>, _>>()?;
        if named.is_empty() {
            return Err(InputError::new("parts", "give the shards of one study, at least one").into());
        }
        anyhow::Ok(match synseek::app::study::merge_parts(named)? {
            synseek::app::study::Merged::Grid(g) => {
                // A grid's summary is its whole JSON (its rows are its cells, not its runs).
                let whole = json(&g);
                (whole.clone(), ArrowStream::new(synseek::app::sweep::grid::batch(&g)), whole)
            }
            synseek::app::study::Merged::MonteCarlo(mut mc) => {
                let table = ArrowStream::new(synseek::app::sweep::monte_carlo::batch(&mc));
                let whole = json(&mc);
                mc.runs.clear();
                (json(&mc), table, whole)
            }
        })
    })
    .map_err(py_err)
}

/// The grid study of `sweep grid` (no files): its summary (JSON, with its rows) and its table (a
/// row per cell and controller, as its CSV). `vary` is `KEY=VALUES` as `--vary` takes it; one of
/// `seeds` and `runs`; `shard` is (K, N).
#[pyfunction]
#[pyo3(signature = (scenario, vary, *, seeds = None, runs = None, start = None, config = None, config_text = None, set = Vec::new(), seed = None, t_end = None, controllers = None, threads = None, shard = None, progress = None))]
#[allow(clippy::too_many_arguments)]
fn sweep_grid(
    py: Python<'_>,
    scenario: Option<String>,
    vary: Vec<String>,
    seeds: Option<Vec<u64>>,
    runs: Option<usize>,
    start: Option<String>,
    config: Option<String>,
    config_text: Option<String>,
    set: Vec<String>,
    seed: Option<u64>,
    t_end: Option<f64>,
    controllers: Option<Vec<String>>,
    threads: Option<usize>,
    shard: Option<(usize, usize)>,
    progress: Option<Bound<'_, PyAny>>,
) -> PyResult<(String, ArrowStream)> {
    use synseek::app::sweep::grid::{Axis, CellRuns};
    let prepare = || -> Result<synseek::app::study::GridRequest, InputError> {
        let mut selection = selection(scenario, config, config_text, set, seed, t_end, controllers);
        if let Some(text) = &start {
            selection.sets.push(synseek::app::sweep::starts::start_override(text)?);
        }
        let runs = match (seeds, runs) {
            (Some(s), None) => CellRuns::Seeds(s),
            (None, Some(n)) => CellRuns::MonteCarlo(n),
            _ => return Err(InputError::new("seeds", "give either seeds or runs")),
        };
        let shard = shard_of(shard)?;
        let axes = vary.iter().map(|v| Axis::parse(v)).collect::<Result<Vec<_>, _>>()?;
        let output = synseek::app::study::StudyOutput { out: PathBuf::new(), record: false };
        Ok(synseek::app::study::GridRequest { selection, axes, runs, threads, lanes: synseek::simulation::lanes::LaneChoice::auto(), shard, output })
    };
    let request = prepare().map_err(|e| py_err(e.into()))?;
    let cells = synseek::app::sweep::grid::cells(&request.axes).map_err(|e| py_err(e.into()))?.len();
    let done = AtomicUsize::new(0);
    let counter = &done;
    let watch = progress.as_ref().map(|callback| detached::Progress { callback, total: request.shard.len(cells) * request.runs.len(), done: counter });
    let work = move |stop| {
        let request = synseek::app::study::GridRequest { selection: stopping(&request.selection, stop), ..request };
        let g = synseek::app::study::grid_study(&request, &|| {
            counter.fetch_add(1, Ordering::Relaxed);
        })?;
        anyhow::Ok((json(&g), ArrowStream::new(synseek::app::sweep::grid::batch(&g))))
    };
    detached::run(py, watch, work)?.map_err(py_err)
}

/// The eps-sweep of `sweep eps` (no files): its summary (JSON) and one row per factor.
#[pyfunction]
#[pyo3(signature = (scenario, factors, *, config = None, config_text = None, set = Vec::new(), seed = None, t_end = None, progress = None))]
#[allow(clippy::too_many_arguments)]
fn sweep_eps(
    py: Python<'_>,
    scenario: Option<String>,
    factors: Vec<f64>,
    config: Option<String>,
    config_text: Option<String>,
    set: Vec<String>,
    seed: Option<u64>,
    t_end: Option<f64>,
    progress: Option<Bound<'_, PyAny>>,
) -> PyResult<(String, ArrowStream)> {
    let selection = selection(scenario, config, config_text, set, seed, t_end, None);
    let done = AtomicUsize::new(0);
    let counter = &done;
    let watch = progress.as_ref().map(|callback| detached::Progress { callback, total: 2 * factors.len(), done: counter });
    let work = move |stop| {
        let source = stopping(&selection, stop).load_one("sweep eps")?;
        synseek::simulation::scenario::prepare(source.clone())?;
        synseek::app::sweep::eps::check_factors(&factors)?;
        let (result, _) = synseek::app::sweep::eps::eps_sweep_with(&source, &factors, &|| {
            counter.fetch_add(1, Ordering::Relaxed);
        })?;
        synseek::app::study::stopped_early(&source)?;
        anyhow::Ok((json(&result), ArrowStream::new(synseek::app::sweep::eps::batch(&result))))
    };
    detached::run(py, watch, work)?.map_err(py_err)
}

/// The noise sweep of `sweep noise` (no files): its summary (JSON, with the cells, without the
/// runs), its per-cell table and its per-run table.
#[pyfunction]
#[pyo3(signature = (scenario, *, levels, deltas, runs, kind = "uniform".to_string(), hold = None, config = None, config_text = None, set = Vec::new(), seed = None, t_end = None, progress = None))]
#[allow(clippy::too_many_arguments)]
fn sweep_noise(
    py: Python<'_>,
    scenario: Option<String>,
    levels: Vec<f64>,
    deltas: Vec<f64>,
    runs: usize,
    kind: String,
    hold: Option<f64>,
    config: Option<String>,
    config_text: Option<String>,
    set: Vec<String>,
    seed: Option<u64>,
    t_end: Option<f64>,
    progress: Option<Bound<'_, PyAny>>,
) -> PyResult<(String, ArrowStream, ArrowStream)> {
    let selection = selection(scenario, config, config_text, set, seed, t_end, None);
    let done = AtomicUsize::new(0);
    let counter = &done;
    let watch = progress.as_ref().map(|callback| detached::Progress { callback, total: levels.len() * deltas.len() * runs, done: counter });
    let work = move |stop| {
        let kind = synseek::app::sweep::noise::parse_kind(&kind)?;
        let source = stopping(&selection, stop).load_one("sweep noise")?;
        synseek::simulation::scenario::prepare(source.clone())?;
        let request = synseek::app::sweep::noise::NoiseRequest { levels, deltas, runs, kind, hold };
        let (mut result, _) = synseek::app::sweep::noise::noise_sweep_with(&source, &request, &|| {
            counter.fetch_add(1, Ordering::Relaxed);
        })?;
        synseek::app::study::stopped_early(&source)?;
        let cells = ArrowStream::new(synseek::app::sweep::noise::cells_batch(&result));
        let per_run = ArrowStream::new(synseek::app::sweep::noise::runs_batch(&result));
        result.runs.clear();
        anyhow::Ok((json(&result), cells, per_run))
    };
    detached::run(py, watch, work)?.map_err(py_err)
}

/// Counts a Ctrl-C for the calls running in other threads than the main one (the package's
/// SIGINT handler calls it; see `detached`).
#[pyfunction]
fn _sigint() {
    detached::sigint();
}

/// Fills `m` with synseek's calls, working on `registry`: what a user's crate calls from its own
/// `#[pymodule]` so that its registered systems are reachable from Python:
///
/// ```ignore
/// #[pymodule]
/// fn my_systems(m: &Bound<'_, PyModule>) -> PyResult<()> {
///     let registry = Registry::builtin().with(my_registration()).map_err(|e| PyValueError::new_err(e.to_string()))?;
///     _synseek::init_module(m, registry)
/// }
/// ```
///
/// and then, in Python, `synseek.use_extension(my_systems)`. One registry per extension module.
pub fn init_module(m: &Bound<'_, PyModule>, registry: Registry) -> PyResult<()> {
    if REGISTRY.get_or_init(|| registry.clone()) != &registry {
        return Err(PyRuntimeError::new_err("synseek: this extension's registry is already set to another one"));
    }
    m.add("ScenarioError", m.py().get_type::<ScenarioError>())?;
    // synseek's own version: the package is a front of the library, and says which.
    m.add("__version__", synseek::VERSION)?;
    m.add_class::<ArrowStream>()?;
    m.add_function(wrap_pyfunction!(scenarios_json, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(library_run_seconds, m)?)?;
    m.add_function(wrap_pyfunction!(monte_carlo, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_eps, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_grid, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_noise, m)?)?;
    m.add_function(wrap_pyfunction!(merge, m)?)?;
    m.add_function(wrap_pyfunction!(_sigint, m)?)?;
    Ok(())
}

/// The paper's examples.
#[pymodule]
fn _synseek(m: &Bound<'_, PyModule>) -> PyResult<()> {
    init_module(m, Registry::builtin())
}
