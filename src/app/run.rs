//! Running scenarios, the library form of `synseek run`: load and check every scenario first (so
//! bad input writes nothing), run every (scenario, controller) pair in parallel, write each
//! scenario's recording and summary (or, with `stdout`, one stream of every recording on standard
//! output; with `export`, every run's hybrid arc too), and return one table per scenario.

use std::path::PathBuf;

use anyhow::Context;
use rayon::prelude::*;

use crate::error::InputError;
use crate::io::files::{OutputSet, create_dir};
use crate::io::record::{write_recording, write_recording_to};
use crate::math::controller::Law;
use crate::simulation::RunOutput;
use crate::simulation::scenario::{self, Prepared, Selection};
use crate::simulation::summary::{ScenarioSummary, summarize, table};

/// What `run` is asked to do.
#[derive(Debug, Clone, PartialEq)]
pub struct RunRequest {
    /// The scenarios and their overrides.
    pub selection: Selection,
    /// The folder for recordings and summaries (created if missing).
    pub out: PathBuf,
    /// Whether to write `.rrd` recordings (summaries are always written).
    pub record: bool,
    /// Also stream every run, while it proceeds, to the Rerun viewer at this URL.
    pub connect: Option<String>,
    /// Also write every run as a hybrid arc in this format (see `export`).
    pub export: Option<crate::io::export::Format>,
    /// Write the recordings to standard output (one stream) instead of files.
    pub stdout: bool,
}

impl RunRequest {
    /// The given scenarios with their defaults, recorded into `out`, not streamed.
    pub fn new(selection: Selection, out: impl Into<PathBuf>) -> Self {
        RunRequest { selection, out: out.into(), record: true, connect: None, export: None, stdout: false }
    }
}

/// How a `run` ended, for the exit code.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    /// Every run reached its horizon (whatever its verdict).
    Completed,
    /// At least one run ended abnormally (non-finite state, Zeno guard, left C ∪ D).
    Abnormal,
}

/// `synseek list --json`: every built-in scenario's name, description, example and controllers.
pub fn list_json(registry: &scenario::Registry) -> Result<String, InputError> {
    let mut items = Vec::new();
    for name in registry.scenario_names() {
        let c = registry.load(Some(name), None, &[])?.config;
        items.push(serde_json::json!({"name": name, "description": c.description, "example": c.example, "controllers": c.controllers}));
    }
    Ok(serde_json::to_string_pretty(&items).expect("plain JSON values") + "\n")
}

/// `synseek list`.
pub fn list(registry: &scenario::Registry) -> Result<String, InputError> {
    let mut out = String::new();
    let names = registry.scenario_names();
    let width = names.iter().map(|n| n.len()).max().unwrap_or(0);
    for name in names {
        let source = registry.load(Some(name), None, &[])?;
        out += &format!("{name:<width$}  {}\n", source.config.description);
    }
    Ok(out)
}

/// Loads and checks every scenario of `selection`.
pub fn prepare_all(selection: &Selection) -> Result<Vec<Prepared>, InputError> {
    let prepared: Vec<Prepared> = selection.load_all()?.into_iter().map(scenario::prepare).collect::<Result<_, _>>()?;
    distinct_names(&prepared)?;
    Ok(prepared)
}

/// Two scenarios of one command with one name would write the same files (`<name>.rrd`,
/// `<name>.summary.json`, their arcs) and one would overwrite or corrupt the other: refused before
/// anything runs, naming both.
fn distinct_names(prepared: &[Prepared]) -> Result<(), InputError> {
    for (k, p) in prepared.iter().enumerate() {
        if let Some((i, first)) = prepared[..k].iter().enumerate().find(|(_, q)| q.name() == p.name()) {
            return Err(InputError::new(
                "scenarios",
                format!(
                    "scenario {} ({}) and scenario {} ({}) are both named `{}`, so both would write {}.rrd and {}.summary.json; run them separately or give one another name (--set name=...)",
                    i + 1,
                    first.origin,
                    k + 1,
                    p.origin,
                    p.name(),
                    p.name(),
                    p.name()
                ),
            ));
        }
    }
    Ok(())
}

/// Runs every controller of every scenario (in parallel) and returns the outputs in order.
pub fn simulate_all(prepared: &[Prepared]) -> Vec<Vec<RunOutput>> {
    let jobs: Vec<(usize, Law)> = prepared.iter().enumerate().flat_map(|(i, p)| p.config.controllers.iter().map(move |l| (i, *l))).collect();
    let mut outputs: Vec<(usize, RunOutput)> = jobs.par_iter().map(|&(i, law)| (i, prepared[i].run(law))).collect();
    let mut grouped: Vec<Vec<RunOutput>> = prepared.iter().map(|_| Vec::new()).collect();
    for (i, out) in outputs.drain(..) {
        grouped[i].push(out);
    }
    grouped
}

/// `synseek run`: returns the printed tables and the outcome. Scenarios run in parallel, each
/// writing its recording as soon as its own runs are done (so writing overlaps simulating); the
/// tables are in the scenarios' order. With `connect`, every run is also streamed to the viewer
/// while it proceeds (see `live`); a failed stream is an error once the files are written.
pub fn run(request: &RunRequest) -> anyhow::Result<(String, Outcome)> {
    let connect = request.connect.as_deref();
    let args = request;
    if let Some(url) = connect {
        // First: `--connect circle` takes the scenario for the URL, which the message explains.
        crate::io::live::proxy_address(url)?;
    }
    if args.stdout && !args.record {
        return Err(InputError::new("--stdout", "writes the recordings to standard output, and --no-record writes none: give one of them").into());
    }
    if args.stdout && args.record && stdout_closed() {
        return Err(anyhow::anyhow!("standard output is closed (`>&-`), so --stdout has nowhere to write the recordings; redirect it to a file or a pipe"));
    }
    if args.stdout && args.record && std::io::IsTerminal::is_terminal(&std::io::stdout()) {
        return Err(InputError::new("--stdout", "standard output is a terminal; pipe it (`| rerun -`, `| synseek inspect -`) or redirect it to a file").into());
    }
    let prepared = prepare_all(&args.selection)?;
    if let Some(url) = connect {
        crate::io::live::check_viewer(url)?;
    }
    create_dir(&args.out)?;
    let sink = connect.map(|url| crate::io::live::Sink::Viewer(url.to_string()));
    let lives: Vec<Option<crate::io::record::LiveRecording>> = prepared.iter().map(|p| sink.as_ref().map(|s| crate::io::live::open(s, p)).transpose()).collect::<anyhow::Result<_>>()?;
    let streamed = std::sync::Mutex::new(Ok(()));
    let done: Vec<anyhow::Result<(ScenarioSummary, Option<Vec<crate::simulation::trace::Trace>>)>> = prepared
        .par_iter()
        .zip(&lives)
        .map(|(p, live)| {
            let (outputs, stream) = crate::io::live::run_scenario(p, live.as_ref());
            let stream = stream.and_then(|()| live.as_ref().map_or(Ok(()), |l| l.finish(outputs.iter().flat_map(|o| &o.trace.position), crate::io::live::DELIVERY_TIMEOUT)));
            if let Err(e) = stream {
                let mut first = streamed.lock().unwrap_or_else(|e| e.into_inner());
                if first.is_ok() {
                    *first = Err(e.context(format!("the recordings and summaries are written, but streaming to {} failed", connect.unwrap_or_default())));
                }
            }
            let summary = scenario_summary(p, &outputs);
            let traces: Vec<_> = outputs.into_iter().map(|o| o.trace).collect();
            // With --stdout the recordings are written below, in the scenarios' order, as one stream.
            let files = Files { recording: args.record && !args.stdout, export: args.export.into_iter().collect() };
            write_files(&args.out, p, &summary, &traces, &files)?;
            let piped = (args.stdout && args.record).then_some(traces);
            Ok((summary, piped))
        })
        .collect();
    let done: Vec<(ScenarioSummary, Option<Vec<crate::simulation::trace::Trace>>)> = done.into_iter().collect::<anyhow::Result<_>>()?;
    if args.stdout && args.record {
        let mut pipe = crate::io::record::Pipe::new(std::io::BufWriter::new(std::io::stdout().lock()))?;
        for (p, (_, traces)) in prepared.iter().zip(&done) {
            pipe.append(p.name(), &p.scene(), traces.as_deref().unwrap_or_default(), &crate::io::record::RecordOptions::of(&p))?;
        }
        pipe.finish()?;
    }
    let mut printed = String::new();
    let mut outcome = Outcome::Completed;
    for (summary, _) in done {
        if summary.runs.iter().any(|r| !r.termination_detail.is_normal()) {
            outcome = Outcome::Abnormal;
        }
        printed += &table(&summary);
        printed += "\n";
    }
    streamed.into_inner().unwrap_or_else(|e| e.into_inner())?;
    Ok((printed, outcome))
}

/// Whether standard output was closed when the process started (`>&-`): Rust's runtime then
/// opens /dev/null in its place, read and write, and the recording would go there without a
/// word. (A shell's `> /dev/null` opens it for writing only, and is taken as asked.)
fn stdout_closed() -> bool {
    // SAFETY: fcntl and fstat only read the state of descriptor 1 and of /dev/null into
    // zero-initialised structs of their own.
    unsafe {
        let flags = libc::fcntl(1, libc::F_GETFL);
        if flags == -1 {
            return true;
        }
        let (mut out, mut null): (libc::stat, libc::stat) = (std::mem::zeroed(), std::mem::zeroed());
        if libc::fstat(1, &mut out) != 0 || libc::stat(c"/dev/null".as_ptr(), &mut null) != 0 {
            return false;
        }
        (flags & libc::O_ACCMODE) == libc::O_RDWR && (out.st_mode & libc::S_IFMT) == libc::S_IFCHR && out.st_rdev == null.st_rdev
    }
}

/// Which files [`write_files`] writes besides the summary.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Files {
    /// The recording `<name>.rrd`.
    pub recording: bool,
    /// Every run's hybrid arc in these formats (`<name>.<controller>.arc.<ext>` and its sidecar).
    pub export: Vec<crate::io::export::Format>,
}

/// Writes the files of one scenario's finished runs into `out` as one set (see
/// [`OutputSet`]): the arcs, the recording, and the summary last (so a summary means that the
/// rest is there); a file of an earlier run of the scenario that this one does not write (its
/// recording, after `--no-record`; an arc of another controller) is removed with the commit.
pub fn write_files(out: &std::path::Path, p: &Prepared, summary: &ScenarioSummary, traces: &[crate::simulation::trace::Trace], files: &Files) -> anyhow::Result<()> {
    let mut set = OutputSet::new(out, run_family(p.name()));
    // The "as in the paper" tab (level sets on a grid, for a planar system) only where a
    // recording is written: the export needs the ids alone.
    let options = if files.recording { crate::io::record::RecordOptions::of(p) } else { crate::io::record::RecordOptions::stream_of(p) };
    if !files.export.is_empty() {
        // Built once, written in each format.
        let arcs = crate::io::export::arcs_of_runs(p.name(), p.config.seed, &options.recording_id(p.name()), &traces.iter().collect::<Vec<_>>());
        for &format in &files.export {
            crate::io::export::stage_arcs(&mut set, &arcs, format)?;
        }
    }
    if files.recording {
        let name = format!("{}.rrd", p.name());
        set.write_with(&name, |tmp| write_recording_to(tmp, p.name(), &p.scene(), traces, &options)).with_context(|| format!("cannot write the recording {}", out.join(&name).display()))?;
    }
    set.write_json(&format!("{}.summary.json", p.name()), summary)?;
    set.commit().map(|_| ())
}

/// The files a run of scenario `name` writes: `<name>.rrd`, `<name>.summary.json` and each
/// controller's arc `<name>.<controller>.arc.<csv|parquet|json>`.
pub fn run_family(name: &str) -> impl Fn(&str) -> bool + 'static {
    let name = name.to_string();
    move |file: &str| {
        let Some(rest) = file.strip_prefix(name.as_str()).and_then(|r| r.strip_prefix('.')) else { return false };
        rest == "rrd" || rest == "summary.json" || crate::io::export::is_arc_of(rest).is_some()
    }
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

/// One scenario run in memory, without files (the Python front's `run`): the scenario as
/// prepared, its summary and every controller's trace, in the scenario's order.
#[derive(Debug, Clone)]
pub struct InMemory {
    /// The scenario as checked and prepared.
    pub prepared: Prepared,
    /// Its summary, as `<name>.summary.json` holds it.
    pub summary: ScenarioSummary,
    /// Every controller's run.
    pub traces: Vec<crate::simulation::trace::Trace>,
}

/// Runs the one scenario of `selection` (its controllers in parallel) and keeps everything in
/// memory; `record` also writes its recording there, whole or not at all, as `run` does.
pub fn run_in_memory(selection: &Selection, record: Option<&std::path::Path>) -> anyhow::Result<InMemory> {
    let prepared = scenario::prepare(selection.load_one("run")?)?;
    if let Some(path) = record {
        // Checked before the work, as `run` checks its folder.
        let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(std::path::Path::new("."));
        create_dir(dir)?;
    }
    let outputs = simulate_all(std::slice::from_ref(&prepared)).remove(0);
    let summary = scenario_summary(&prepared, &outputs);
    let traces: Vec<_> = outputs.into_iter().map(|o| o.trace).collect();
    if let Some(path) = record {
        write_recording(path, prepared.name(), &prepared.scene(), &traces, &crate::io::record::RecordOptions::of(&prepared))
            .with_context(|| format!("cannot write the recording {}", path.display()))?;
    }
    Ok(InMemory { prepared, summary, traces })
}
