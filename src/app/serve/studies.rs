//! The server's studies (`POST /api/studies`): a Monte Carlo, eps, noise or grid study, checked
//! as its `synseek sweep` command checks it, bounded in cost before it is accepted, run by a
//! bounded number of workers with a stop flag of its own (so `DELETE /api/studies/{id}` cancels
//! that study and no other), with its progress (runs done of all) while it runs. Each study has a
//! folder `<out>/studies/<id>/` with its request, the files its `sweep` command writes and, written
//! last and atomically, `status.json`; a study cut short writes nothing but its status (its rates
//! would be wrong), as `sweep` does on Ctrl-C.

use std::collections::{BTreeMap, VecDeque};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::thread::JoinHandle;

use serde::{Deserialize, Serialize};

use super::runs::{Limits, Refusal, Status, now, run_steps};
use super::submit::{self, RunSpec};
use crate::app::noise_study::NoiseStudyRequest;
use crate::app::progress::Tally;
use crate::app::study::{self, EpsRequest, GridRequest, MonteCarloRequest, StudyOutput};
use crate::app::sweep::grid::{self, Axis, CellRuns};
use crate::app::sweep::monte_carlo::{self, Shard};
use crate::app::sweep::noise::{self, NoiseRequest};
use crate::error::InputError;
use crate::io::files::{create_dir, write_json};
use crate::simulation::checks::num;
use crate::simulation::interrupt::{Interrupted, Stop};
use crate::simulation::lanes::LaneChoice;
use crate::simulation::scenario::{self, Registry, Selection, Source, StartConfig};

/// Which study.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StudyKind {
    /// `sweep monte-carlo`.
    MonteCarlo,
    /// `sweep eps`.
    Eps,
    /// `sweep noise`.
    Noise,
    /// `sweep grid`.
    Grid,
}

impl StudyKind {
    fn name(self) -> &'static str {
        match self {
            StudyKind::MonteCarlo => "monte-carlo",
            StudyKind::Eps => "eps",
            StudyKind::Noise => "noise",
            StudyKind::Grid => "grid",
        }
    }
}

/// A study as the API takes it: the scenario as for a run, the study's kind, and what its `sweep`
/// command takes on its command line. A field of another kind of study is refused.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudySpec {
    /// `monte-carlo`, `eps`, `noise` or `grid`.
    pub kind: StudyKind,
    /// A registered scenario (`synseek list`).
    #[serde(default)]
    pub scenario: Option<String>,
    /// A whole scenario as TOML text, in place of `scenario`.
    #[serde(default)]
    pub toml: Option<String>,
    /// A whole scenario as a JSON object, in place of `scenario` (as `POST /api/runs` takes it).
    #[serde(default)]
    pub config: Option<serde_json::Map<String, serde_json::Value>>,
    /// Overrides as `--set` takes them.
    #[serde(default)]
    pub set: serde_json::Map<String, serde_json::Value>,
    /// The controllers (monte-carlo, grid).
    #[serde(default)]
    pub controllers: Option<Vec<String>>,
    /// The seed.
    #[serde(default)]
    pub seed: Option<u64>,
    /// The horizon in seconds.
    #[serde(default)]
    pub t_end: Option<f64>,
    /// Starts of a Monte Carlo (monte-carlo, a grid's cells), runs per cell (noise).
    #[serde(default)]
    pub runs: Option<usize>,
    /// A grid cell's seeds, in place of `runs`.
    #[serde(default)]
    pub seeds: Option<Vec<u64>>,
    /// A grid's axes, each as `--vary` takes it (`"perturbation.amplitude=2,3,4"`).
    #[serde(default)]
    pub vary: Option<Vec<String>>,
    /// The start distribution as `--start` takes it (monte-carlo, grid): `uniform` or
    /// `ball:CENTER:RADIUS`; a file of starts is not read by a server.
    #[serde(default)]
    pub start: Option<String>,
    /// The factors f of ε = f ε_paper (eps).
    #[serde(default)]
    pub factors: Option<Vec<f64>>,
    /// Noise levels (noise).
    #[serde(default)]
    pub levels: Option<Vec<f64>>,
    /// Hysteresis widths δ (noise).
    #[serde(default)]
    pub deltas: Option<Vec<f64>>,
    /// The noise's kind as `sweep noise --kind` takes it (noise).
    #[serde(default)]
    pub noise_kind: Option<String>,
    /// The noise's hold in seconds (noise).
    #[serde(default)]
    pub hold: Option<f64>,
}

/// Reads a request body (JSON) into a [`StudySpec`], naming what is wrong.
pub fn parse(body: &[u8]) -> Result<StudySpec, InputError> {
    serde_json::from_slice(body).map_err(|e| {
        InputError::new(
            "body",
            format!(
                "{e}; expected a JSON object with \"kind\" (monte-carlo, eps, noise or grid), \"scenario\" (a name) or \"toml\" (a whole scenario), and the study's own fields (see /api/openapi.json)"
            ),
        )
    })
}

/// A study ready to run: its `sweep` command's request.
#[derive(Debug, Clone)]
pub enum Job {
    /// `sweep monte-carlo`.
    MonteCarlo(MonteCarloRequest),
    /// `sweep eps`.
    Eps(EpsRequest),
    /// `sweep noise`.
    Noise(NoiseStudyRequest),
    /// `sweep grid`.
    Grid(GridRequest),
}

/// A checked study: what to run, its units of progress, its cost in solver steps, its scenario.
#[derive(Debug, Clone)]
pub struct Checked {
    /// The study.
    pub job: Job,
    /// Its runs (a grid: cells × runs per cell; eps: two runs per factor).
    pub units: u64,
    /// Solver steps it takes (an estimate from each run's horizon and step; eps: the ES run's
    /// steps grow as 1/f²).
    pub steps: f64,
    /// The scenario's name.
    pub scenario: String,
    /// A grid's cells.
    pub cells: Option<usize>,
}

/// Checks `spec` as its `sweep` command would (every refusal before any run, naming the field),
/// and its cost against `limits`; `threads` is what each study may use.
pub fn check(registry: &Registry, spec: &StudySpec, limits: &Limits, threads: usize) -> Result<Checked, InputError> {
    let run = RunSpec {
        scenario: spec.scenario.clone(),
        toml: spec.toml.clone(),
        config: spec.config.clone(),
        set: spec.set.clone(),
        controllers: spec.controllers.clone(),
        seed: spec.seed,
        t_end: spec.t_end,
    };
    let mut selection = submit::selection(registry, &run)?;
    let kind = spec.kind;
    let foreign = |field: &str, given: bool| if given { Err(InputError::new(field, format!("is not a field of a {} study", kind.name()))) } else { Ok(()) };
    let output = StudyOutput { out: PathBuf::new(), record: true };
    let lanes = LaneChoice::auto();
    if let Some(text) = &spec.start {
        foreign("start", !matches!(kind, StudyKind::MonteCarlo | StudyKind::Grid))?;
        selection.sets.push(crate::app::sweep::starts::start_override(text)?);
    }
    let base = selection.load_one("study")?;
    let scenario = base.config.name.clone();
    let checked = match kind {
        StudyKind::MonteCarlo => {
            for (f, given) in [("seeds", spec.seeds.is_some()), ("vary", spec.vary.is_some())] {
                foreign(f, given)?;
            }
            noise_fields_absent(spec, kind)?;
            let runs = spec.runs.ok_or_else(|| InputError::new("runs", "a Monte Carlo needs the number of its starts, in 1..=1000000"))?;
            monte_carlo::check_runs(runs)?;
            let source = if selection.controllers.is_some() { base } else { monte_carlo::with_ablation(&base) };
            let prepared = check_starts(&source)?;
            let steps = runs as f64 * run_steps(&prepared);
            Checked { job: Job::MonteCarlo(MonteCarloRequest { selection, runs, threads: Some(threads), lanes, shard: Shard::WHOLE, output }), units: runs as u64, steps, scenario, cells: None }
        }
        StudyKind::Grid => {
            noise_fields_absent(spec, kind)?;
            let vary = spec.vary.as_deref().ok_or_else(|| InputError::new("vary", "a grid needs its axes, each as \"KEY=V1,V2\" or \"KEY=START:STOP:STEP\""))?;
            let axes = vary.iter().map(|v| Axis::parse(v)).collect::<Result<Vec<_>, _>>()?;
            let runs = match (&spec.seeds, spec.runs) {
                (Some(s), None) => CellRuns::Seeds(s.clone()),
                (None, Some(n)) => CellRuns::MonteCarlo(n),
                _ => return Err(InputError::new("seeds", "a grid cell runs either \"seeds\" (a list) or \"runs\" (a Monte Carlo), one of them")),
            };
            let sources = grid::prepare_cells(&selection, &axes, &runs)?;
            let mut steps = 0.0;
            for s in &sources {
                steps += runs.len() as f64 * run_steps(&check_starts(s)?);
            }
            let cells = sources.len();
            Checked {
                units: (cells * runs.len()) as u64,
                job: Job::Grid(GridRequest { selection, axes, runs, threads: Some(threads), lanes, shard: Shard::WHOLE, output }),
                steps,
                scenario,
                cells: Some(cells),
            }
        }
        StudyKind::Eps => {
            for (f, given) in [("seeds", spec.seeds.is_some()), ("vary", spec.vary.is_some()), ("runs", spec.runs.is_some()), ("controllers", spec.controllers.is_some())] {
                foreign(f, given)?;
            }
            noise_fields_absent(spec, kind)?;
            let factors = spec.factors.clone().unwrap_or_else(|| vec![1.0, 0.5, 0.25, 0.125]);
            crate::app::sweep::eps::check_factors(&factors)?;
            let prepared = scenario::prepare(base)?;
            // The ES run at f ε takes 1/f² the steps of f = 1, the averaged run no more.
            let steps = 2.0 * run_steps(&prepared) * factors.iter().map(|f| 1.0 / (f * f)).sum::<f64>();
            Checked { units: 2 * factors.len() as u64, job: Job::Eps(EpsRequest { selection, factors, lanes, output }), steps, scenario, cells: None }
        }
        StudyKind::Noise => {
            for (f, given) in [("seeds", spec.seeds.is_some()), ("vary", spec.vary.is_some()), ("factors", spec.factors.is_some()), ("controllers", spec.controllers.is_some())] {
                foreign(f, given)?;
            }
            let sweep = NoiseRequest {
                levels: spec.levels.clone().unwrap_or_else(|| vec![0.0, 0.02, 0.05, 0.1]),
                deltas: spec.deltas.clone().unwrap_or_else(|| vec![0.25, 0.05, 0.001]),
                runs: spec.runs.unwrap_or(20),
                kind: noise::parse_kind(spec.noise_kind.as_deref().unwrap_or("uniform"))?,
                hold: spec.hold,
            };
            noise::check_request(&sweep)?;
            let prepared = scenario::prepare(base)?;
            let units = (sweep.levels.len() * sweep.deltas.len() * sweep.runs) as u64;
            let steps = units as f64 * run_steps(&prepared);
            Checked { units, job: Job::Noise(NoiseStudyRequest { selection, sweep, lanes, output }), steps, scenario, cells: None }
        }
    };
    if !(checked.steps <= limits.study_steps as f64) {
        return Err(InputError::new(
            "runs",
            format!(
                "the study takes about {} solver steps over its {} runs; this server takes studies of at most {} steps (--max-study-steps): fewer runs, cells, factors or a shorter t_end",
                num(checked.steps.round()),
                checked.units,
                limits.study_steps
            ),
        ));
    }
    Ok(checked)
}

/// The noise sweep's own fields are refused in another study.
fn noise_fields_absent(spec: &StudySpec, kind: StudyKind) -> Result<(), InputError> {
    let given = [("levels", spec.levels.is_some()), ("deltas", spec.deltas.is_some()), ("noise_kind", spec.noise_kind.is_some()), ("hold", spec.hold.is_some())];
    match given.iter().find(|(_, g)| *g) {
        Some((f, _)) => Err(InputError::new(*f, format!("is not a field of a {} study", kind.name()))),
        None => Ok(()),
    }
}

/// The start distribution of `source`, checked as the study checks it before its runs (a ball's
/// radius and centre), here before the study is accepted; a server reads no file a request names,
/// so a `[start]` of kind `file` is refused.
fn check_starts(source: &Source) -> Result<scenario::Prepared, InputError> {
    if let Some(StartConfig::File { .. }) = &source.config.start {
        return Err(InputError::new("start", "a file of starts is not read by the server; give uniform or ball:CENTER:RADIUS"));
    }
    let prepared = scenario::prepare(source.clone())?;
    crate::app::sweep::starts::Starts::resolve(&prepared, source.config.start.as_ref())?;
    Ok(prepared)
}

impl Job {
    fn output_mut(&mut self) -> &mut StudyOutput {
        match self {
            Job::MonteCarlo(r) => &mut r.output,
            Job::Eps(r) => &mut r.output,
            Job::Noise(r) => &mut r.output,
            Job::Grid(r) => &mut r.output,
        }
    }

    fn selection_mut(&mut self) -> &mut Selection {
        match self {
            Job::MonteCarlo(r) => &mut r.selection,
            Job::Eps(r) => &mut r.selection,
            Job::Noise(r) => &mut r.selection,
            Job::Grid(r) => &mut r.selection,
        }
    }

    /// Runs the study into its folder, as its `sweep` command does; returns its table.
    fn run(&self, tally: &dyn Tally) -> anyhow::Result<String> {
        match self {
            Job::MonteCarlo(r) => study::sweep_monte_carlo_with(r, tally),
            Job::Eps(r) => study::sweep_eps_with(r, tally),
            Job::Noise(r) => crate::app::noise_study::sweep_noise_with(r, tally),
            Job::Grid(r) => study::sweep_grid_with(r, tally),
        }
    }
}

/// A study as the API shows it (and `status.json` holds it).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyInfo {
    /// `s` and six digits, in the order of submission.
    pub id: String,
    /// `monte-carlo`, `eps`, `noise` or `grid`.
    pub kind: StudyKind,
    /// The scenario's name.
    pub scenario: String,
    /// Its state.
    pub status: Status,
    /// Runs done (a grid's cells' runs), of `total`.
    pub done: u64,
    /// Runs in all.
    pub total: u64,
    /// A grid's cells.
    pub cells: Option<usize>,
    /// Its estimated solver steps (what `--max-study-steps` bounds).
    pub steps: f64,
    /// When it was accepted (Unix seconds).
    pub submitted: f64,
    /// When it started running.
    pub started: Option<f64>,
    /// When it ended.
    pub finished: Option<f64>,
    /// Its table as `sweep` prints it, once done.
    pub table: Option<String>,
    /// Why it failed or was cancelled.
    pub error: Option<String>,
    /// Its files (name: URL), once done.
    pub files: BTreeMap<String, String>,
    /// The study itself.
    #[serde(rename = "self")]
    pub this: String,
}

/// A study's progress, as its `Tally`.
#[derive(Debug, Default)]
struct Counter {
    done: AtomicU64,
    total: AtomicU64,
}

impl Tally for Counter {
    fn begin(&self, total: u64) {
        self.total.store(total, Ordering::Relaxed);
    }

    fn tick(&self) {
        self.done.fetch_add(1, Ordering::Relaxed);
    }
}

struct Entry {
    info: StudyInfo,
    job: Option<Job>,
    cancel: Arc<AtomicBool>,
    counter: Arc<Counter>,
}

impl Entry {
    /// Ends a queued study `cancelled` with `why`; returns its state.
    fn cancel_queued(&mut self, why: &str) -> StudyInfo {
        self.job = None;
        self.info.status = Status::Cancelled;
        self.info.finished = Some(now());
        self.info.error = Some(why.to_string());
        self.info.clone()
    }
}

#[derive(Default)]
struct Table {
    entries: BTreeMap<u64, Entry>,
    queue: VecDeque<u64>,
    next: u64,
    closing: bool,
}

/// The server's studies.
pub struct Studies {
    out: PathBuf,
    limits: Limits,
    registry: Registry,
    table: Mutex<Table>,
    changed: Condvar,
}

/// Studies waiting at most; one more is refused (`429`).
pub const QUEUE: usize = 16;

fn id_of(n: u64) -> String {
    format!("s{n:06}")
}

/// The number of a study's id (`s000012` is 12), as [`super::runs::number_of`] reads a run's.
pub fn number_of(id: &str) -> Option<u64> {
    let rest = id.strip_prefix('s')?;
    super::runs::number_of(&format!("r{rest}"))
}

/// The folder of a study's files under a server's `out`.
pub const FOLDER: &str = "studies";

/// The files of a study's folder it serves: what its `sweep` wrote (not its request, its status,
/// or a temporary file).
fn served_files(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> =
        std::fs::read_dir(dir).map(|d| d.filter_map(|e| e.ok()).filter(|e| e.path().is_file()).filter_map(|e| e.file_name().to_str().map(String::from)).collect()).unwrap_or_default();
    names.retain(|n| !n.starts_with('.') && n != "request.json" && n != "status.json");
    names.sort();
    names
}

impl Studies {
    /// Opens the studies kept in `<out>/studies` (the server's folder, which [`super::runs::Runs`]
    /// holds): each finished one is listed; one a killed server left unfinished is listed as
    /// failed, and its partial files are removed. The folder is made with the first study.
    pub fn open(out: &Path, limits: Limits, registry: Registry) -> anyhow::Result<Arc<Studies>> {
        let out = out.join(FOLDER);
        let mut table = Table { next: 1, ..Table::default() };
        let listed: Vec<std::io::Result<std::fs::DirEntry>> =
            if out.exists() { std::fs::read_dir(&out).map_err(|e| anyhow::anyhow!("cannot read {}: {e}", out.display()))?.collect() } else { Vec::new() };
        let mut found: Vec<u64> = listed.into_iter().filter_map(|e| e.ok()).filter(|e| e.path().is_dir()).filter_map(|e| e.file_name().to_str().and_then(number_of)).collect();
        found.sort_unstable();
        for n in found {
            table.next = n + 1;
            let dir = out.join(id_of(n));
            let read = std::fs::read(dir.join("status.json")).ok().and_then(|b| serde_json::from_slice::<StudyInfo>(&b).ok());
            let info = match read {
                Some(info) if info.status.is_final() => info,
                _ => {
                    let request: serde_json::Value = std::fs::read(dir.join("request.json")).ok().and_then(|b| serde_json::from_slice(&b).ok()).unwrap_or_default();
                    for f in served_files(&dir) {
                        let _ = std::fs::remove_file(dir.join(f));
                    }
                    for stale in crate::io::files::stale_temporary_files(&dir) {
                        let _ = std::fs::remove_file(stale);
                    }
                    let info = StudyInfo {
                        id: id_of(n),
                        kind: serde_json::from_value(request["kind"].clone()).unwrap_or(StudyKind::MonteCarlo),
                        scenario: request["scenario"].as_str().unwrap_or("?").into(),
                        status: Status::Failed,
                        done: 0,
                        total: request["total"].as_u64().unwrap_or(0),
                        cells: None,
                        steps: request["steps"].as_f64().unwrap_or(0.0),
                        submitted: 0.0,
                        started: None,
                        finished: Some(now()),
                        table: None,
                        error: Some("the server stopped (it was killed) before this study ended; it was not resumed and its files were removed".into()),
                        files: BTreeMap::new(),
                        this: format!("/api/studies/{}", id_of(n)),
                    };
                    let _ = write_json(&dir.join("status.json"), &info);
                    info
                }
            };
            table.entries.insert(n, Entry { info, job: None, cancel: Arc::default(), counter: Arc::default() });
        }
        Ok(Arc::new(Studies { out, limits, registry, table: Mutex::new(table), changed: Condvar::new() }))
    }

    fn lock(&self) -> MutexGuard<'_, Table> {
        self.table.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// The threads each study runs on: the server's `--jobs`.
    fn threads(&self) -> usize {
        self.limits.jobs.min(study::max_threads())
    }

    /// Checks and queues a study; `asked` (the body as it came) is kept in its `request.json`.
    pub fn submit(&self, spec: &StudySpec, asked: serde_json::Value) -> anyhow::Result<StudyInfo> {
        let checked = check(&self.registry, spec, &self.limits, self.threads())?;
        let mut table = self.lock();
        if table.closing {
            return Err(Refusal::Conflict("the server is stopping; it takes no more studies".into()).into());
        }
        if table.queue.len() >= QUEUE {
            return Err(Refusal::Full(table.queue.len(), 60).into());
        }
        let n = table.next;
        table.next += 1;
        let id = id_of(n);
        let dir = self.out.join(&id);
        let request = serde_json::json!({"kind": spec.kind, "scenario": checked.scenario, "total": checked.units, "steps": checked.steps, "request": asked});
        create_dir(&self.out)?;
        std::fs::create_dir(&dir).map_err(|e| anyhow::anyhow!("cannot create {}: {e}", dir.display()))?;
        if let Err(e) = write_json(&dir.join("request.json"), &request) {
            let _ = std::fs::remove_dir_all(&dir);
            return Err(e);
        }
        let mut job = checked.job;
        *job.output_mut() = StudyOutput { out: dir, record: true };
        let cancel = Arc::new(AtomicBool::new(false));
        job.selection_mut().stop = Some(Stop::on_signal().or(cancel.clone()));
        let info = StudyInfo {
            id: id.clone(),
            kind: spec.kind,
            scenario: checked.scenario,
            status: Status::Queued,
            done: 0,
            total: checked.units,
            cells: checked.cells,
            steps: checked.steps,
            submitted: now(),
            started: None,
            finished: None,
            table: None,
            error: None,
            files: BTreeMap::new(),
            this: format!("/api/studies/{id}"),
        };
        table.entries.insert(n, Entry { info: info.clone(), job: Some(job), cancel, counter: Arc::default() });
        table.queue.push_back(n);
        drop(table);
        self.changed.notify_all();
        Ok(info)
    }

    /// A study's state now.
    pub fn get(&self, id: &str) -> Result<StudyInfo, Refusal> {
        let n = number_of(id).ok_or_else(|| Refusal::NotFound(format!("no study {id}")))?;
        self.lock().entries.get(&n).map(view).ok_or_else(|| Refusal::NotFound(format!("no study {id}")))
    }

    /// The ids of the studies running now.
    pub fn running_ids(&self) -> Vec<String> {
        self.lock().entries.values().filter(|e| e.info.status == Status::Running).map(|e| e.info.id.clone()).collect()
    }

    /// Every study, newest first.
    pub fn list(&self) -> Vec<StudyInfo> {
        self.lock().entries.values().rev().map(view).collect()
    }

    /// Cancels a study: a queued one ends `cancelled` at once, a running one at its runs' next
    /// step (and writes nothing: its rates would be wrong). An ended one is a conflict.
    pub fn cancel(&self, id: &str) -> Result<StudyInfo, Refusal> {
        let n = number_of(id).ok_or_else(|| Refusal::NotFound(format!("no study {id}")))?;
        let mut table = self.lock();
        let e = table.entries.get_mut(&n).ok_or_else(|| Refusal::NotFound(format!("no study {id}")))?;
        match e.info.status {
            Status::Queued => {
                let info = e.cancel_queued("cancelled before it started");
                table.queue.retain(|q| *q != n);
                drop(table);
                self.persist(&info);
                Ok(info)
            }
            Status::Running => {
                e.cancel.store(true, Ordering::SeqCst);
                Ok(view(e))
            }
            s => Err(Refusal::Conflict(format!("study {id} has ended ({})", s.name()))),
        }
    }

    /// The path of file `name` of study `id`, if it has ended with that file.
    pub fn file(&self, id: &str, name: &str) -> Result<PathBuf, Refusal> {
        let info = self.get(id)?;
        if !info.status.is_final() {
            return Err(Refusal::Conflict(format!("study {id} has not ended yet; its files are written when it ends")));
        }
        if !info.files.contains_key(name) {
            let has = if info.files.is_empty() { "none".to_string() } else { info.files.keys().cloned().collect::<Vec<_>>().join(", ") };
            return Err(Refusal::NotFound(format!("study {id} has no file {name}; it has {has}")));
        }
        Ok(self.out.join(id).join(name))
    }

    /// Starts `limits.jobs` workers, which take queued studies until [`Studies::close`].
    pub fn start_workers(self: &Arc<Self>) -> Vec<JoinHandle<()>> {
        (0..self.limits.jobs)
            .map(|k| {
                let studies = Arc::clone(self);
                std::thread::Builder::new()
                    .name(format!("synseek-study-{k}"))
                    .spawn(move || {
                        super::runs::lower_priority();
                        studies.work()
                    })
                    .expect("a thread for a worker")
            })
            .collect()
    }

    /// Stops taking studies: the queued ones end cancelled; the workers end when the running ones
    /// have (a signal stops those).
    pub fn close(&self) -> usize {
        let mut table = self.lock();
        table.closing = true;
        let queued: Vec<u64> = table.queue.drain(..).collect();
        let mut ended = Vec::new();
        for n in &queued {
            if let Some(e) = table.entries.get_mut(n) {
                ended.push(e.cancel_queued("cancelled before it started: the server stopped"));
            }
        }
        drop(table);
        for info in &ended {
            self.persist(info);
        }
        self.changed.notify_all();
        ended.len()
    }

    fn work(&self) {
        loop {
            let mut table = self.lock();
            let n = loop {
                if table.closing {
                    return;
                }
                if let Some(n) = table.queue.pop_front() {
                    break n;
                }
                table = self.changed.wait(table).unwrap_or_else(|e| e.into_inner());
            };
            let e = table.entries.get_mut(&n).expect("a queued study is in the table");
            let job = e.job.take().expect("a queued study keeps its job");
            e.info.status = Status::Running;
            e.info.started = Some(now());
            let counter = e.counter.clone();
            drop(table);
            let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| job.run(counter.as_ref())))
                .unwrap_or_else(|_| Err(anyhow::anyhow!("internal error while running (this is a bug; the message is on the server's standard error)")));
            let dir = self.out.join(id_of(n));
            let mut table = self.lock();
            let e = table.entries.get_mut(&n).expect("a running study is in the table");
            e.info.finished = Some(now());
            e.info.done = counter.done.load(Ordering::Relaxed);
            match result {
                Ok(text) => {
                    e.info.status = Status::Done;
                    e.info.table = Some(text);
                    e.info.files = served_files(&dir).into_iter().map(|f| (f.clone(), format!("/api/studies/{}/files/{f}", id_of(n)))).collect();
                }
                Err(err) if err.downcast_ref::<Interrupted>().is_some() => {
                    e.info.status = Status::Cancelled;
                    e.info.error = Some("cancelled while running; a study cut short writes nothing (its rates would be wrong)".into());
                }
                Err(err) => {
                    e.info.status = Status::Failed;
                    e.info.error = Some(crate::error::one_line(&err));
                }
            }
            let info = e.info.clone();
            drop(table);
            self.persist(&info);
            self.changed.notify_all();
        }
    }

    fn persist(&self, info: &StudyInfo) {
        if let Err(e) = write_json(&self.out.join(&info.id).join("status.json"), info) {
            eprintln!("synseek: study {}: cannot write its status: {}", info.id, crate::error::one_line(&e));
        }
    }
}

/// A study's state with its progress now.
fn view(e: &Entry) -> StudyInfo {
    let mut info = e.info.clone();
    if info.status == Status::Running {
        info.done = e.counter.done.load(Ordering::Relaxed);
        info.total = e.counter.total.load(Ordering::Relaxed).max(info.total);
    }
    info
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(json: &str) -> StudySpec {
        parse(json.as_bytes()).unwrap()
    }

    fn refusal(json: &str) -> InputError {
        check(&Registry::builtin(), &spec(json), &Limits::defaults(), 1).unwrap_err()
    }

    #[test]
    fn a_study_is_checked_as_its_sweep_command_checks_it_naming_the_field() {
        assert_eq!(refusal(r#"{"kind": "monte-carlo", "scenario": "circle"}"#).context, "runs");
        assert_eq!(refusal(r#"{"kind": "monte-carlo", "scenario": "circle", "runs": 0}"#).context, "--runs");
        assert_eq!(refusal(r#"{"kind": "eps", "scenario": "circle", "runs": 3}"#).context, "runs");
        assert_eq!(refusal(r#"{"kind": "monte-carlo", "scenario": "circle", "runs": 3, "levels": [0.1]}"#).context, "levels");
        assert!(refusal(r#"{"kind": "grid", "scenario": "circle", "seeds": [1]}"#).context == "vary");
        assert_eq!(refusal(r#"{"kind": "grid", "scenario": "circle", "vary": ["epsilon=0.1"], "seeds": [1], "runs": 3}"#).context, "seeds");
        let e = refusal(r#"{"kind": "grid", "scenario": "circle", "vary": ["perturbation.radius=-1,0.3"], "seeds": [1]}"#);
        assert!(e.context.contains("perturbation.radius=-1"), "{e}");
        assert!(parse(br#"{"kind": "anneal", "scenario": "circle"}"#).is_err());
        assert!(parse(br#"{"kind": "eps", "scenario": "circle", "bogus": 1}"#).unwrap_err().to_string().contains("bogus"));
    }

    #[test]
    fn a_server_reads_no_file_of_starts() {
        let e = refusal(r#"{"kind": "monte-carlo", "scenario": "circle", "runs": 3, "start": "file:/etc/passwd"}"#);
        assert_eq!(e.context, "start", "{e}");
        let e = refusal(r#"{"kind": "monte-carlo", "scenario": "circle", "runs": 3, "set": {"start": {"kind": "file", "path": "/etc/passwd"}}}"#);
        assert_eq!(e.context, "start", "{e}");
    }

    #[test]
    fn a_study_over_its_cost_is_refused_with_its_steps() {
        let ok = check(&Registry::builtin(), &spec(r#"{"kind": "monte-carlo", "scenario": "circle", "runs": 10}"#), &Limits::defaults(), 1).unwrap();
        let p = scenario::prepare(monte_carlo::with_ablation(&scenario::load(Some("circle"), None, &[]).unwrap())).unwrap();
        assert_eq!(ok.steps, 10.0 * run_steps(&p), "ten runs of the scenario and its ablation");
        let limits = Limits { study_steps: ok.steps as u64 - 1, ..Limits::defaults() };
        let e = check(&Registry::builtin(), &spec(r#"{"kind": "monte-carlo", "scenario": "circle", "runs": 10}"#), &limits, 1).unwrap_err();
        assert!(e.message.contains("--max-study-steps"), "{e}");
        let grid = check(&Registry::builtin(), &spec(r#"{"kind": "grid", "scenario": "circle", "vary": ["t_end=5,10"], "seeds": [1, 2]}"#), &Limits::defaults(), 1).unwrap();
        assert_eq!(grid.units, 4);
        let one = run_steps(&scenario::prepare(scenario::load(Some("circle"), None, &["t_end=5".into()]).unwrap()).unwrap());
        assert!((grid.steps - 2.0 * (one + 2.0 * one)).abs() < 1e-6 * grid.steps, "each cell's own horizon: {} vs {}", grid.steps, 6.0 * one);
    }
}
