//! What the commands do: load and check every scenario first (so bad input writes nothing), run
//! every (scenario, controller) pair in parallel, then write recordings and summaries in a fixed
//! order and print one table per scenario.

use std::path::{Path, PathBuf};

use anyhow::Context;
use rayon::prelude::*;

use crate::cli::RunArgs;
use crate::controller::Law;
use crate::error::InputError;
use crate::record::{RecordOptions, write_recording};
use crate::scenario::{self, Prepared};
use crate::simulation::RunOutput;
use crate::summary::{ScenarioSummary, summarize, table};

/// How a `run` ended, for the exit code.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    /// Every run reached its horizon (whatever its verdict).
    Completed,
    /// At least one run ended abnormally (non-finite state, Zeno guard, left C ∪ D).
    Abnormal,
}

/// `synseek list`.
pub fn list() -> Result<String, InputError> {
    let mut out = String::new();
    for name in scenario::builtin_names() {
        let source = scenario::load(Some(name), None, &[])?;
        out += &format!("{:<14} {}\n", name, source.config.description);
    }
    Ok(out)
}

/// Loads and checks the scenarios a `run` names.
pub fn prepare_all(args: &RunArgs) -> Result<Vec<Prepared>, InputError> {
    let mut sets = args.sets.clone();
    if let Some(seed) = args.seed {
        sets.push(format!("seed={seed}"));
    }
    if let Some(t) = args.t_end {
        sets.push(format!("t_end={}", toml::Value::Float(t))); // TOML spells NaN `nan`
    }
    if let Some(list) = &args.controllers {
        for name in list {
            if Law::parse(name).is_none() {
                return Err(InputError::new("--controllers", format!("unknown controller `{name}`; choose from hybrid, nonhybrid, averaged, synergistic")));
            }
        }
        let quoted: Vec<String> = list.iter().map(|n| format!("\"{n}\"")).collect();
        sets.push(format!("controllers=[{}]", quoted.join(", ")));
    }
    let sources = match (&args.config, args.scenarios.as_slice()) {
        (Some(path), []) => vec![scenario::load(None, Some(path), &sets)?],
        (Some(_), _) => return Err(InputError::new("--config", "give either scenario names or --config FILE, not both")),
        (None, []) => return Err(InputError::new("run", "name scenarios to run (see `synseek list`) or `all`")),
        (None, names) => {
            let names: Vec<&str> = if names.iter().any(|n| n == "all") { scenario::builtin_names() } else { names.iter().map(String::as_str).collect() };
            names.iter().map(|n| scenario::load(Some(n), None, &sets)).collect::<Result<_, _>>()?
        }
    };
    sources.into_iter().map(scenario::prepare).collect()
}

/// Runs every controller of every scenario (in parallel) and returns the outputs in order.
pub fn simulate_all(prepared: &[Prepared]) -> Vec<Vec<RunOutput>> {
    let jobs: Vec<(usize, Law)> =
        prepared.iter().enumerate().flat_map(|(i, p)| p.config.controllers.iter().map(move |l| (i, *l))).collect();
    let mut outputs: Vec<(usize, RunOutput)> = jobs.par_iter().map(|&(i, law)| (i, prepared[i].run(law))).collect();
    let mut grouped: Vec<Vec<RunOutput>> = prepared.iter().map(|_| Vec::new()).collect();
    for (i, out) in outputs.drain(..) {
        grouped[i].push(out);
    }
    grouped
}

/// `synseek run`: returns the printed tables and the outcome. Scenarios run in parallel, each
/// writing its recording as soon as its own runs are done (so writing overlaps simulating); the
/// tables are printed in the scenarios' order.
pub fn run(args: &RunArgs) -> anyhow::Result<(String, Outcome)> {
    run_with(args, None)
}

/// `synseek run --connect URL`: as [`run`], and every run is also streamed to the viewer at `connect`
/// while it proceeds (see `live`). A failed stream is an error once the files are written.
pub fn run_with(args: &RunArgs, connect: Option<&str>) -> anyhow::Result<(String, Outcome)> {
    if let Some(url) = connect {
        // First: `--connect circle` takes the scenario for the URL, which the message explains.
        crate::live::proxy_address(url)?;
    }
    let prepared = prepare_all(args)?;
    if let Some(url) = connect {
        crate::live::check_viewer(url)?;
    }
    std::fs::create_dir_all(&args.out).with_context(|| format!("cannot create the output folder {}", args.out.display()))?;
    let sink = connect.map(|url| crate::live::Sink::Viewer(url.to_string()));
    let lives: Vec<Option<crate::record::LiveRecording>> =
        prepared.iter().map(|p| sink.as_ref().map(|s| crate::live::open(s, p)).transpose()).collect::<anyhow::Result<_>>()?;
    let streamed = std::sync::Mutex::new(Ok(()));
    let done: Vec<anyhow::Result<ScenarioSummary>> = prepared
        .par_iter()
        .zip(&lives)
        .map(|(p, live)| {
            let (outputs, stream) = crate::live::run_scenario(p, live.as_ref());
            let stream = stream.and_then(|()| live.as_ref().map_or(Ok(()), |l| l.finish(outputs.iter().flat_map(|o| &o.trace.position), crate::live::DELIVERY_TIMEOUT)));
            if let Err(e) = stream {
                let mut first = streamed.lock().unwrap_or_else(|e| e.into_inner());
                if first.is_ok() {
                    *first = Err(e.context(format!("the recordings and summaries are written, but streaming to {} failed", connect.unwrap_or_default())));
                }
            }
            let summary = scenario_summary(p, &outputs);
            if !args.no_record {
                let traces: Vec<_> = outputs.into_iter().map(|o| o.trace).collect();
                let path = args.out.join(format!("{}.rrd", p.name()));
                write_recording(&path, p.name(), &p.scene(), &traces, &RecordOptions { seed: p.config.seed, ..RecordOptions::default() })
                    .with_context(|| format!("cannot write the recording {}", path.display()))?;
            }
            write_json(&args.out.join(format!("{}.summary.json", p.name())), &summary)?;
            Ok(summary)
        })
        .collect();
    let mut printed = String::new();
    let mut outcome = Outcome::Completed;
    for summary in done {
        let summary = summary?;
        if summary.runs.iter().any(|r| !r.termination_detail.is_normal()) {
            outcome = Outcome::Abnormal;
        }
        printed += &table(&summary);
        printed += "\n";
    }
    streamed.into_inner().unwrap_or_else(|e| e.into_inner())?;
    Ok((printed, outcome))
}

/// The summary of one scenario's runs.
pub fn scenario_summary(p: &Prepared, outputs: &[RunOutput]) -> ScenarioSummary {
    ScenarioSummary {
        scenario: p.name().to_string(),
        seed: p.config.seed,
        t_end: p.config.t_end,
        tolerance: p.config.tolerance,
        runs: outputs.iter().map(|o| summarize(&o.trace, p.config.t_end, p.config.tolerance, o.wall_seconds)).collect(),
    }
}

/// Writes JSON to a temporary name and renames it, so a reader never sees half a file.
pub fn write_json<T: serde::Serialize>(path: &Path, value: &T) -> anyhow::Result<()> {
    let text = serde_json::to_string_pretty(value)?;
    write_atomically(path, text.as_bytes())
}

/// Writes `bytes` to `path` through a temporary file in the same folder.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    let tmp = crate::interrupt::TemporaryFile::new(temporary_name(path));
    std::fs::write(tmp.path(), bytes).and_then(|_| std::fs::rename(tmp.path(), path)).with_context(|| format!("cannot write {}", path.display()))
}

/// `.<name>.tmp-<pid>` beside `path`.
pub fn temporary_name(path: &Path) -> PathBuf {
    let name = path.file_name().map(|n| n.to_string_lossy().to_string()).unwrap_or_default();
    path.with_file_name(format!(".{name}.tmp-{}", std::process::id()))
}
