//! The server's runs: a bounded queue, a bounded number running at once, and the table of every
//! run with its state (`queued`, `running`, `done`, `failed`, `cancelled`). Each run has a folder
//! `<out>/<id>/` with its request, the files `synseek run --export` writes and, written last and
//! atomically, `status.json`, its final state. So a finished run is on disk whole before it is
//! listed as finished, a restarted server lists what it finds there, and a run that a killed server
//! left unfinished is listed as failed (never resumed, never half-listed).

use std::collections::{BTreeMap, VecDeque};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::thread::JoinHandle;
use std::time::{Duration, SystemTime, UNIX_EPOCH};

use serde::{Deserialize, Serialize};

use crate::app::run::{Files, scenario_summary, write_files};
use crate::io::export::Format;
use crate::io::files::{create_dir, write_json};
use crate::io::live::{DELIVERY_TIMEOUT, Sink, open_as, run_scenario_reporting};
use crate::math::hybrid::Termination;
use crate::simulation::checks::num;
use crate::simulation::interrupt::Stop;
use crate::simulation::scenario::Prepared;

/// How much the server takes on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    /// Runs at once (each runs its controllers in parallel on the shared thread pool).
    pub jobs: usize,
    /// Runs waiting; one more is refused (`429`).
    pub queue: usize,
    /// Finished runs kept in memory; older ones are read from their folder when asked for.
    pub keep: usize,
    /// Bytes of a request body; a longer one is refused (`413`).
    pub body: usize,
    /// Samples a run may record, summed over its controllers (`t_end × samples_per_second` each):
    /// what its recording, arcs and stream cost grows with (about a kilobyte a sample).
    pub samples: usize,
    /// Solver steps a run may take, summed over its controllers: what its time grows with.
    pub steps: u64,
    /// Bytes of finished runs the stream keeps for viewers that connect later.
    pub stream: usize,
    /// Solver steps a study may take, summed over its runs (`POST /api/studies`).
    pub study_steps: u64,
}

impl Limits {
    /// The defaults: as many runs at once as cores, 64 waiting, 200 finished kept, 1 MiB bodies,
    /// 500,000 samples and 10^8 steps a run (the circle's run has 3750 and 64,000), 512 MiB of
    /// stream, 10^10 steps a study (a Monte Carlo of the circle and its ablation from 10,000 starts
    /// takes about 9 x 10^8).
    pub fn defaults() -> Self {
        Limits {
            jobs: std::thread::available_parallelism().map_or(1, |n| n.get()),
            queue: 64,
            keep: 200,
            body: 1 << 20,
            samples: 500_000,
            steps: 100_000_000,
            stream: 512 << 20,
            study_steps: 10_000_000_000,
        }
    }

    /// Refuses limits outside what a server can honour, naming the flag.
    pub fn check(&self) -> Result<(), crate::error::InputError> {
        use crate::error::InputError;
        for (flag, value, lo, hi) in [
            ("--jobs", self.jobs, 1, 1024),
            ("--queue", self.queue, 1, 1_000_000),
            ("--keep", self.keep, 1, 1_000_000),
            ("--body-limit", self.body, 1024, 1 << 30),
            ("--max-samples", self.samples, 1, crate::simulation::checks::MAX_SAMPLES as usize),
            ("--stream-memory", self.stream, 1 << 20, 1 << 40),
        ] {
            if !(lo..=hi).contains(&value) {
                return Err(InputError::new(flag, format!("must be in {lo}..={hi}, got {value}")));
            }
        }
        if !(1..=crate::simulation::checks::MAX_STEPS as u64).contains(&self.steps) {
            return Err(InputError::new("--max-steps", format!("must be in 1..={}, got {}", crate::simulation::checks::MAX_STEPS as u64, self.steps)));
        }
        if !(1..=MAX_STUDY_STEPS).contains(&self.study_steps) {
            return Err(InputError::new("--max-study-steps", format!("must be in 1..={MAX_STUDY_STEPS}, got {}", self.study_steps)));
        }
        Ok(())
    }

    /// Refuses a run that would cost more than these limits allow (its samples or its steps),
    /// before it is accepted: one request must not take the machine's memory, disk or time.
    pub fn check_cost(&self, p: &Prepared) -> Result<(), crate::error::InputError> {
        let c = &p.config;
        let laws = c.controllers.len();
        let samples = c.t_end * c.solver.samples_per_second * laws as f64;
        if !(samples <= self.samples as f64) {
            return Err(crate::error::InputError::new(
                "solver.samples_per_second",
                format!(
                    "t_end × samples_per_second × controllers = {} × {} × {laws} = {} samples; this server takes runs of at most {} samples (--max-samples): a shorter t_end, fewer samples per second or fewer controllers",
                    num(c.t_end),
                    num(c.solver.samples_per_second),
                    num(samples),
                    self.samples
                ),
            ));
        }
        let steps = run_steps(p);
        if !(steps <= self.steps as f64) {
            return Err(crate::error::InputError::new(
                "t_end",
                format!(
                    "{} s takes {} solver steps over the {laws} controller(s); this server takes runs of at most {} steps (--max-steps): a shorter t_end or fewer controllers",
                    num(c.t_end),
                    num(steps.round()),
                    self.steps
                ),
            ));
        }
        Ok(())
    }
}

/// The most `--max-study-steps` takes: 10^13 steps, days of a server's cores.
pub const MAX_STUDY_STEPS: u64 = 10_000_000_000_000;

/// The solver steps one run of `p` takes, summed over its controllers (each oscillatory law at
/// the solver's step, the smooth ones at their own): what its time grows with.
pub fn run_steps(p: &Prepared) -> f64 {
    let (c, s) = (&p.config, &p.settings);
    c.controllers.iter().map(|l| c.t_end / if l.is_oscillatory() { s.solver.step } else { s.smooth_step }).sum()
}

/// A run's state.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    /// Accepted, waiting for a place.
    Queued,
    /// Being simulated.
    Running,
    /// Every controller reached its horizon (whatever its verdict); the files are written.
    Done,
    /// It could not run or its files could not be written (`error` says why).
    Failed,
    /// Stopped by `DELETE` or a signal; what it computed is written, as an interrupted `run` does.
    Cancelled,
}

impl Status {
    /// Its name, as the API writes it.
    pub fn name(self) -> &'static str {
        match self {
            Status::Queued => "queued",
            Status::Running => "running",
            Status::Done => "done",
            Status::Failed => "failed",
            Status::Cancelled => "cancelled",
        }
    }

    /// Whether the run has ended (its state will not change again).
    pub fn is_final(self) -> bool {
        matches!(self, Status::Done | Status::Failed | Status::Cancelled)
    }
}

/// A run as the API shows it (and `status.json` holds it).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunInfo {
    /// `r` and six digits, in the order of submission.
    pub id: String,
    /// The scenario's name (its files' names).
    pub scenario: String,
    /// Its state.
    pub status: Status,
    /// The controllers, in the scenario's order.
    pub controllers: Vec<String>,
    /// The seed of its θ schedule.
    pub seed: u64,
    /// Its horizon (s).
    pub t_end: f64,
    /// Simulated seconds reached, the mean over its controllers (one not started yet counts 0),
    /// so that it only grows while the run proceeds.
    pub t: f64,
    /// When it was accepted, started and ended (Unix seconds).
    pub submitted: f64,
    /// When it started running.
    pub started: Option<f64>,
    /// When it ended.
    pub finished: Option<f64>,
    /// Its summary (as `<scenario>.summary.json`), once done or cancelled.
    pub summary: Option<serde_json::Value>,
    /// `completed` or `abnormal` (a run ended with a non-finite state, the Zeno guard, ...), once done.
    pub outcome: Option<String>,
    /// Why it failed.
    pub error: Option<String>,
    /// Where its status and files are.
    pub urls: Urls,
}

/// A run's URLs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Urls {
    /// The run itself.
    #[serde(rename = "self")]
    pub this: String,
    /// Its recording.
    pub recording: String,
    /// Its summary.
    pub summary: String,
    /// Each controller's hybrid arc, as CSV and Parquet.
    pub arcs: BTreeMap<String, BTreeMap<String, String>>,
}

impl RunInfo {
    /// One line for a terminal: the run, its state, and each controller's verdict and final
    /// distance once it has them.
    pub fn line(&self) -> String {
        let status = self.status.name();
        let verdicts: Vec<String> = self
            .summary
            .as_ref()
            .and_then(|s| s["runs"].as_array().cloned())
            .unwrap_or_default()
            .iter()
            .map(|r| {
                let mark = if r["success"].as_bool() == Some(true) { "reached" } else { "missed" };
                format!("{} {mark} (final distance {})", r["controller"].as_str().unwrap_or("?"), r["final_distance"].as_f64().map_or("-".into(), |d| format!("{d:.4}")))
            })
            .collect();
        let why = self.error.as_ref().map(|e| format!(": {e}")).unwrap_or_default();
        format!("run {} {}: {status}{}{why}", self.id, self.scenario, if verdicts.is_empty() { String::new() } else { format!(", {}", verdicts.join(", ")) })
    }
}

impl Urls {
    fn of(id: &str, controllers: &[String]) -> Self {
        let base = format!("/api/runs/{id}");
        let arcs = controllers.iter().map(|c| (c.clone(), FORMATS.iter().map(|f| (f.extension().to_string(), format!("{base}/arcs/{c}.{}", f.extension()))).collect())).collect();
        Urls { this: base.clone(), recording: format!("{base}/recording.rrd"), summary: format!("{base}/summary.json"), arcs }
    }
}

/// The arcs every run writes (the API serves both).
const FORMATS: [Format; 2] = [Format::Csv, Format::Parquet];

/// The file of a finished run the API serves.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Artifact {
    /// `<scenario>.rrd`.
    Recording,
    /// `<scenario>.summary.json`.
    Summary,
    /// `<scenario>.<controller>.arc.<ext>`.
    Arc(String, Format),
}

/// Why a run or one of its files cannot be had.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Refusal {
    /// No run (or no such controller or file) of that id.
    #[error("{0}")]
    NotFound(String),
    /// The run is not in a state for this (a file of a run still running, a cancel of an ended run).
    #[error("{0}")]
    Conflict(String),
    /// The queue is full: try again after this many seconds.
    #[error("the queue is full ({0} runs wait); try again later")]
    Full(usize, u64),
}

/// A run in memory.
struct Entry {
    info: RunInfo,
    /// The scenario, until it starts.
    prepared: Option<Prepared>,
    /// Set to cancel it.
    cancel: Arc<AtomicBool>,
    /// Set while its files are written (it can no longer be cancelled).
    writing: Arc<AtomicBool>,
    /// Simulated time reached per controller (f64 bits), while it runs.
    reached: Arc<Vec<AtomicU64>>,
    /// The table's change count when this run last changed state (see [`Runs::changed_since`]).
    version: u64,
}

#[derive(Default)]
struct Table {
    /// Runs in memory, by number.
    entries: BTreeMap<u64, Entry>,
    /// Finished runs whose state is only on disk (beyond `keep`).
    evicted: Vec<u64>,
    queue: VecDeque<u64>,
    /// Places in the queue taken by submissions whose folders are being made.
    reserved: usize,
    next: u64,
    closing: bool,
    /// Counts every change of a run's state.
    version: u64,
    /// Seconds the last runs took, newest last (what `Retry-After` is estimated from).
    durations: VecDeque<f64>,
}

impl Table {
    /// A new version number, for a change.
    fn bump(&mut self) -> u64 {
        self.version += 1;
        self.version
    }
}

/// The server's runs (shared by the HTTP threads and the workers).
pub struct Runs {
    out: PathBuf,
    limits: Limits,
    sink: std::sync::OnceLock<Sink>,
    table: Mutex<Table>,
    /// The threads that simulate, at a lower priority than those that answer requests.
    pool: rayon::ThreadPool,
    /// Wakes the workers (a new run, or closing) and those waiting for runs to end.
    changed: Condvar,
    /// This server's hold on `out`: two servers on one folder would hand out the same ids.
    _lock: crate::io::files::FolderLock,
}

/// The lock a server holds on its folder.
pub const SERVE_LOCK: &str = ".synseek-serve.lock";

/// Unix seconds now.
pub(super) fn now() -> f64 {
    SystemTime::now().duration_since(UNIX_EPOCH).map_or(0.0, |d| d.as_secs_f64())
}

/// `r` and the run's number in at least six digits (`r000012`, `r1234567`).
fn id_of(n: u64) -> String {
    format!("r{n:06}")
}

/// The number of a run's id (`r000012` is 12): `r` and six digits, or more without a leading
/// zero (as `id_of` writes them, so that each number has one id).
pub fn number_of(id: &str) -> Option<u64> {
    let digits = id.strip_prefix('r')?;
    let shaped = digits.bytes().all(|b| b.is_ascii_digit()) && (digits.len() == 6 || (digits.len() > 6 && digits.len() <= 19 && !digits.starts_with('0')));
    shaped.then(|| digits.parse().ok()).flatten()
}

impl Runs {
    /// Opens the runs kept in `out` (created if missing), refusing a folder that another server
    /// holds or that cannot be written: every finished run found there is listed, and a run left
    /// unfinished by a server that was killed is marked failed (its temporary files are removed;
    /// it is not resumed). A folder a refused submission left without its request is removed.
    pub fn open(out: &Path, limits: Limits) -> anyhow::Result<Arc<Runs>> {
        create_dir(out)?;
        let lock = crate::io::files::FolderLock::try_take(out, SERVE_LOCK)?
            .ok_or_else(|| anyhow::anyhow!("another synseek serve uses {} (its runs' ids would collide with this one's); give this one another --out", out.display()))?;
        let mut found = Vec::new();
        for entry in std::fs::read_dir(out).map_err(|e| anyhow::anyhow!("cannot read the output folder {}: {e}", out.display()))? {
            let entry = entry?;
            if let Some(n) = entry.file_name().to_str().and_then(number_of)
                && entry.path().is_dir()
            {
                found.push(n);
            }
        }
        found.sort_unstable();
        let mut table = Table { next: found.last().map_or(1, |n| n + 1), ..Table::default() };
        for n in found {
            let dir = out.join(id_of(n));
            // Removes the temporary files of processes that are gone (a killed server's).
            for stale in crate::io::files::stale_temporary_files(&dir) {
                let _ = std::fs::remove_file(stale);
            }
            if !dir.join("request.json").exists() && !dir.join("status.json").exists() {
                // Never accepted (its request could not be written): not a run.
                let _ = std::fs::remove_dir_all(&dir);
                continue;
            }
            let status = dir.join("status.json");
            if !status.exists() {
                let info = unfinished(&dir, n);
                if let Err(e) = write_json(&status, &info) {
                    // Listed from memory until the disk takes it.
                    eprintln!("synseek: run {}: cannot write its status: {}", info.id, crate::error::one_line(&e));
                    let version = table.bump();
                    table.entries.insert(n, Entry { info, prepared: None, cancel: Arc::default(), writing: Arc::default(), reached: Arc::new(Vec::new()), version });
                    continue;
                }
            }
            table.evicted.push(n);
        }
        let pool = rayon::ThreadPoolBuilder::new().thread_name(|k| format!("synseek-sim-{k}")).start_handler(|_| lower_priority()).build()?;
        Ok(Arc::new(Runs { out: out.to_path_buf(), limits, sink: std::sync::OnceLock::new(), table: Mutex::new(table), pool, changed: Condvar::new(), _lock: lock }))
    }

    /// Streams every run from now on to `sink` (set once).
    pub fn with_sink(self: Arc<Self>, sink: Sink) -> Arc<Self> {
        let _ = self.sink.set(sink);
        self
    }

    fn lock(&self) -> MutexGuard<'_, Table> {
        self.table.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// The limits it was opened with.
    pub fn limits(&self) -> Limits {
        self.limits
    }

    /// Starts `limits.jobs` workers, which take queued runs until [`Runs::close`].
    pub fn start_workers(self: &Arc<Self>) -> Vec<JoinHandle<()>> {
        (0..self.limits.jobs)
            .map(|k| {
                let runs = Arc::clone(self);
                std::thread::Builder::new()
                    .name(format!("synseek-run-{k}"))
                    .spawn(move || {
                        lower_priority();
                        runs.work()
                    })
                    .expect("a thread for a worker")
            })
            .collect()
    }

    /// Queues `prepared` (checked); `asked` (the request as it came) is kept beside its files in
    /// `request.json`, with the scenario, seed, horizon and controllers it resolved to (what a
    /// restart says of a run that never ended). A full queue refuses it unless `force` (the runs
    /// named on the command line), and so does a run over the limits of its cost. A run whose
    /// folder or request cannot be written is not accepted, and takes no id.
    pub fn submit(&self, prepared: Prepared, asked: serde_json::Value, force: bool) -> Result<RunInfo, anyhow::Error> {
        self.limits.check_cost(&prepared)?;
        let mut table = self.lock();
        if table.closing {
            return Err(Refusal::Conflict("the server is stopping; it takes no more runs".into()).into());
        }
        let waiting = table.queue.len() + table.reserved;
        if !force && waiting >= self.limits.queue {
            return Err(Refusal::Full(waiting, retry_after(&table, self.limits.jobs)).into());
        }
        table.reserved += 1;
        drop(table);
        let c = &prepared.config;
        let request = serde_json::json!({"scenario": prepared.name(), "seed": c.seed, "t_end": c.t_end, "controllers": c.controllers, "request": asked});
        let made = self.make_folder(&request);
        let mut table = self.lock();
        table.reserved -= 1;
        drop(table);
        let n = made?;
        let id = id_of(n);
        let controllers: Vec<String> = prepared.config.controllers.iter().map(|l| l.name().to_string()).collect();
        let info = RunInfo {
            id: id.clone(),
            scenario: prepared.name().to_string(),
            status: Status::Queued,
            urls: Urls::of(&id, &controllers),
            seed: prepared.config.seed,
            t_end: prepared.config.t_end,
            t: 0.0,
            submitted: now(),
            started: None,
            finished: None,
            summary: None,
            outcome: None,
            error: None,
            controllers,
        };
        // NaN: not started (the controllers of a run share the cores, so some wait).
        let reached = Arc::new(info.controllers.iter().map(|_| AtomicU64::new(f64::NAN.to_bits())).collect());
        let mut table = self.lock();
        let version = table.bump();
        table.entries.insert(n, Entry { info: info.clone(), prepared: Some(prepared), cancel: Arc::new(AtomicBool::new(false)), writing: Arc::default(), reached, version });
        table.queue.push_back(n);
        drop(table);
        self.changed.notify_all();
        Ok(info)
    }

    /// Makes the folder of the next run with its `request.json`, and returns its number: the next
    /// number whose folder does not exist yet (so no run's files are ever mixed with another's).
    /// The number is only taken if both are written; otherwise the folder is removed.
    fn make_folder(&self, request: &serde_json::Value) -> anyhow::Result<u64> {
        loop {
            let n = {
                let mut table = self.lock();
                let n = table.next;
                table.next += 1;
                n
            };
            let dir = self.out.join(id_of(n));
            match std::fs::create_dir(&dir) {
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
                Err(e) => {
                    self.give_back(n);
                    return Err(anyhow::Error::from(e).context(format!("cannot create {}", dir.display())));
                }
                Ok(()) => {}
            }
            if let Err(e) = write_json(&dir.join("request.json"), request) {
                let _ = std::fs::remove_dir_all(&dir);
                self.give_back(n);
                return Err(e);
            }
            return Ok(n);
        }
    }

    /// Gives number `n` back if it is still the last one taken.
    fn give_back(&self, n: u64) {
        let mut table = self.lock();
        if table.next == n + 1 {
            table.next = n;
        }
    }

    /// A run's state now, from memory or, for one beyond `keep`, from its folder.
    pub fn get(&self, id: &str) -> Result<RunInfo, Refusal> {
        let missing = || Refusal::NotFound(format!("no run {id}"));
        let n = number_of(id).ok_or_else(missing)?;
        let table = self.lock();
        if let Some(e) = table.entries.get(&n) {
            return Ok(view(e));
        }
        if !table.evicted.contains(&n) {
            return Err(missing());
        }
        drop(table);
        self.read_status(n)
    }

    fn read_status(&self, n: u64) -> Result<RunInfo, Refusal> {
        let path = self.out.join(id_of(n)).join("status.json");
        let text = std::fs::read(&path).map_err(|e| Refusal::NotFound(format!("run {}: cannot read {}: {e}", id_of(n), path.display())))?;
        serde_json::from_slice(&text).map_err(|e| Refusal::NotFound(format!("run {}: {} is not a run's status ({e})", id_of(n), path.display())))
    }

    /// The runs in memory whose state changed after version `since` (every run in memory for 0),
    /// newest first, and the version now: a page that polls gets what changed, not every run
    /// each time. Runs beyond `keep` have ended and never change: they are in [`Runs::page`].
    pub fn changed_since(&self, since: u64) -> (Vec<RunInfo>, u64) {
        let table = self.lock();
        let runs = table.entries.values().rev().filter(|e| e.version > since || (e.info.status == Status::Running)).map(view).collect();
        (runs, table.version)
    }

    /// The version of the table now (see [`Runs::changed_since`]).
    pub fn version(&self) -> u64 {
        self.lock().version
    }

    /// At most `limit` runs, newest first, of those numbered below `before` (all for `None`),
    /// and how many runs there are in all.
    pub fn page(&self, before: Option<u64>, limit: usize) -> (Vec<RunInfo>, usize) {
        let table = self.lock();
        let mut numbers: Vec<u64> = table.entries.keys().copied().chain(table.evicted.iter().copied()).collect();
        let total = numbers.len();
        numbers.sort_unstable_by(|a, b| b.cmp(a));
        let chosen: Vec<(u64, Option<RunInfo>)> = numbers.into_iter().filter(|n| before.is_none_or(|b| *n < b)).take(limit).map(|n| (n, table.entries.get(&n).map(view))).collect();
        drop(table);
        (chosen.into_iter().filter_map(|(n, info)| info.or_else(|| self.read_status(n).ok())).collect(), total)
    }

    /// Every run, newest first.
    pub fn list(&self) -> Vec<RunInfo> {
        let table = self.lock();
        let mut all: Vec<(u64, Option<RunInfo>)> = table.entries.iter().map(|(n, e)| (*n, Some(view(e)))).collect();
        all.extend(table.evicted.iter().map(|n| (*n, None)));
        drop(table);
        all.sort_by_key(|(n, _)| std::cmp::Reverse(*n));
        // A folder that cannot be read any more is left out of the list (and reported by `get`).
        all.into_iter().filter_map(|(n, info)| info.or_else(|| self.read_status(n).ok())).collect()
    }

    /// The ids of the runs running now.
    pub fn running_ids(&self) -> Vec<String> {
        self.lock().entries.values().filter(|e| e.info.status == Status::Running).map(|e| e.info.id.clone()).collect()
    }

    /// How many runs wait and how many run.
    pub fn load(&self) -> (usize, usize) {
        let table = self.lock();
        (table.queue.len(), table.entries.values().filter(|e| e.info.status == Status::Running).count())
    }

    /// Cancels a run: a queued one ends `cancelled` at once, a running one stops at its next step
    /// and ends `cancelled` with its files written. An ended run cannot be cancelled.
    pub fn cancel(&self, id: &str) -> Result<RunInfo, Refusal> {
        let n = number_of(id).ok_or_else(|| Refusal::NotFound(format!("no run {id}")))?;
        let mut table = self.lock();
        let Some(e) = table.entries.get(&n) else {
            return match table.evicted.contains(&n) {
                true => Err(Refusal::Conflict(format!("run {id} has already ended"))),
                false => Err(Refusal::NotFound(format!("no run {id}"))),
            };
        };
        match e.info.status {
            Status::Queued => {
                table.queue.retain(|k| *k != n);
                let version = table.bump();
                let e = table.entries.get_mut(&n).expect("present");
                e.version = version;
                let info = cancel_queued(e, "cancelled before it started");
                drop(table);
                self.persist(&info);
                self.changed.notify_all();
                Ok(info)
            }
            Status::Running if e.writing.load(Ordering::SeqCst) => Err(Refusal::Conflict(format!("run {id} has finished running and is writing its files; it ends done in a moment"))),
            Status::Running => {
                e.cancel.store(true, Ordering::SeqCst);
                Ok(view(e))
            }
            status => Err(Refusal::Conflict(format!("run {id} has already ended ({})", status.name()))),
        }
    }

    /// The path of one of a run's files, once the run has ended with its files.
    pub fn artifact(&self, id: &str, which: &Artifact) -> Result<PathBuf, Refusal> {
        let info = self.get(id)?;
        if !matches!(info.status, Status::Done | Status::Cancelled) {
            let why = match info.status {
                Status::Failed => "failed, so it has no files".to_string(),
                _ => "has not ended yet; its files are written when it ends".to_string(),
            };
            return Err(Refusal::Conflict(format!("run {id} {why}")));
        }
        let name = match which {
            Artifact::Recording => format!("{}.rrd", info.scenario),
            Artifact::Summary => format!("{}.summary.json", info.scenario),
            Artifact::Arc(controller, format) => {
                if !info.controllers.contains(controller) {
                    return Err(Refusal::NotFound(format!("run {id} has no controller {controller}; it ran {}", info.controllers.join(", "))));
                }
                format!("{}.{controller}.arc.{}", info.scenario, format.extension())
            }
        };
        let path = self.out.join(id).join(name);
        if path.is_file() { Ok(path) } else { Err(Refusal::NotFound(format!("run {id}: {} is missing", path.display()))) }
    }

    /// Stops taking runs: the queued ones end `cancelled`, and the workers end once the running
    /// ones have (a signal stops those; see `interrupt`). Returns how many were queued.
    pub fn close(&self) -> usize {
        let mut table = self.lock();
        table.closing = true;
        let queued: Vec<u64> = table.queue.drain(..).collect();
        let mut ended = Vec::new();
        for n in queued {
            let version = table.bump();
            if let Some(e) = table.entries.get_mut(&n) {
                e.version = version;
                ended.push(cancel_queued(e, "cancelled before it started: the server stopped"));
            }
        }
        drop(table);
        for info in &ended {
            self.persist(info);
        }
        self.changed.notify_all();
        ended.len()
    }

    /// Waits until every run of `ids` has ended, or `give_up()` says to stop waiting; returns
    /// their states.
    pub fn wait_for(&self, ids: &[String], give_up: impl Fn() -> bool) -> Vec<RunInfo> {
        let mut table = self.lock();
        loop {
            let open = ids.iter().filter_map(|id| number_of(id)).any(|n| table.entries.get(&n).is_some_and(|e| !e.info.status.is_final()));
            if !open || give_up() {
                break;
            }
            table = self.changed.wait_timeout(table, Duration::from_millis(100)).unwrap_or_else(|e| e.into_inner()).0;
        }
        drop(table);
        ids.iter().filter_map(|id| self.get(id).ok()).collect()
    }

    /// A worker: takes the oldest queued run, runs it, until closed.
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
            let version = table.bump();
            let e = table.entries.get_mut(&n).expect("a queued run is in the table");
            let prepared = e.prepared.take().expect("a queued run keeps its scenario");
            e.info.status = Status::Running;
            e.info.started = Some(now());
            e.version = version;
            let (cancel, writing, reached) = (e.cancel.clone(), e.writing.clone(), e.reached.clone());
            drop(table);
            let started = std::time::Instant::now();
            let info = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| self.pool.install(|| self.execute(n, prepared, cancel, &writing, &reached))))
                .unwrap_or_else(|_| Err(anyhow::anyhow!("internal error while running (this is a bug; the message is on the server's standard error)")));
            let mut table = self.lock();
            table.durations.push_back(started.elapsed().as_secs_f64());
            if table.durations.len() > 32 {
                table.durations.pop_front();
            }
            let version = table.bump();
            let e = table.entries.get_mut(&n).expect("a running run is in the table");
            e.version = version;
            e.info.t = progress(&reached, e.info.t_end);
            e.info.finished = Some(now());
            match info {
                Ok((status, summary, outcome)) => {
                    e.info.status = status;
                    e.info.summary = Some(summary);
                    e.info.outcome = outcome;
                    if status == Status::Cancelled {
                        e.info.error = Some("cancelled while running; what it computed is written".into());
                    }
                }
                Err(err) => {
                    e.info.status = Status::Failed;
                    e.info.error = Some(crate::error::one_line(&err));
                }
            }
            let info = e.info.clone();
            drop(table);
            // On disk first: a run listed as ended has its files and its status there.
            self.persist(&info);
            self.retire();
            self.changed.notify_all();
        }
    }

    /// Runs one queued run: streams it (if there is a sink), writes its files, and returns its
    /// final state, summary and outcome.
    fn execute(&self, n: u64, mut p: Prepared, cancel: Arc<AtomicBool>, writing: &AtomicBool, reached: &[AtomicU64]) -> anyhow::Result<(Status, serde_json::Value, Option<String>)> {
        let id = id_of(n);
        let dir = self.out.join(&id);
        p.settings.interrupt = Stop::on_signal().or(cancel.clone());
        // The viewer is a convenience: a stream that cannot be opened or delivered is said on
        // standard error, and the run and its files go on.
        // Tagged with the run's id: two runs of one scenario and seed are two recordings in the viewer.
        let live = self.sink.get().and_then(|sink| match open_as(sink, &p, Some(&id)) {
            Ok(live) => Some(live),
            Err(e) => {
                eprintln!("synseek: run {id}: not streamed: {}", crate::error::one_line(&e));
                None
            }
        });
        let (outputs, streamed) = run_scenario_reporting(&p, live.as_ref(), &|k, t| reached[k].store(t.to_bits(), Ordering::Relaxed));
        let streamed = streamed.and_then(|()| live.as_ref().map_or(Ok(()), |l| l.finish(outputs.iter().flat_map(|o| &o.trace.position), DELIVERY_TIMEOUT)));
        if let Err(e) = streamed {
            eprintln!("synseek: run {id}: the live stream was not delivered: {}", crate::error::one_line(&e));
        }
        // The stream's recording is closed: the stream may let the run go as a whole.
        drop(live);
        let summary = scenario_summary(&p, &outputs);
        let traces: Vec<_> = outputs.into_iter().map(|o| o.trace).collect();
        writing.store(true, Ordering::SeqCst);
        write_files(&dir, &p, &summary, &traces, &Files { recording: true, export: FORMATS.to_vec() })?;
        let cut = summary.runs.iter().any(|r| matches!(r.termination_detail, Termination::Interrupted { .. }));
        let abnormal = summary.runs.iter().any(|r| !r.termination_detail.is_normal() && !matches!(r.termination_detail, Termination::Interrupted { .. }));
        let summary = serde_json::to_value(&summary)?;
        Ok(if cut { (Status::Cancelled, summary, None) } else { (Status::Done, summary, Some(if abnormal { "abnormal" } else { "completed" }.into())) })
    }

    /// Writes a run's state to its folder (whole or not at all); a failure is said on standard
    /// error (the run's files are there; only its listing after a restart would be lost).
    fn persist(&self, info: &RunInfo) {
        if let Err(e) = write_json(&self.out.join(&info.id).join("status.json"), info) {
            eprintln!("synseek: run {}: cannot write its status: {}", info.id, crate::error::one_line(&e));
        }
    }

    /// Keeps at most `keep` ended runs in memory: the oldest leave it (their state stays on disk).
    fn retire(&self) {
        let mut table = self.lock();
        let ended: Vec<u64> = table.entries.iter().filter(|(_, e)| e.info.status.is_final()).map(|(n, _)| *n).collect();
        let excess = ended.len().saturating_sub(self.limits.keep);
        for n in ended.into_iter().take(excess) {
            table.entries.remove(&n);
            table.evicted.push(n);
        }
    }
}

/// Ends a queued run `cancelled` with `why`; returns its state.
fn cancel_queued(e: &mut Entry, why: &str) -> RunInfo {
    e.prepared = None;
    e.info.status = Status::Cancelled;
    e.info.finished = Some(now());
    e.info.error = Some(why.to_string());
    e.info.clone()
}

/// Simulating yields to answering: the workers and their pool run at nice 10, so that a poll of a
/// run's state is answered at once even when every core simulates (measured by the load test).
pub(super) fn lower_priority() {
    #[cfg(target_os = "linux")]
    // SAFETY: setpriority only reads its arguments; on Linux, PRIO_PROCESS with 0 is the calling
    // thread (threads have nice values of their own). A failure leaves the priority as it was.
    unsafe {
        libc::setpriority(libc::PRIO_PROCESS, 0, 10);
    }
}

/// The state of a run in memory, with its progress now.
fn view(e: &Entry) -> RunInfo {
    let mut info = e.info.clone();
    if info.status == Status::Running {
        info.t = progress(&e.reached, info.t_end);
    }
    info
}

/// The mean simulated time its controllers have reached, one not started counting 0: each
/// controller's time only grows, so this does too (the least of the started ones fell back
/// whenever another controller started).
fn progress(reached: &[AtomicU64], t_end: f64) -> f64 {
    if reached.is_empty() {
        return 0.0;
    }
    let sum: f64 = reached.iter().map(|r| f64::from_bits(r.load(Ordering::Relaxed))).map(|t| if t.is_nan() { 0.0 } else { t.clamp(0.0, t_end) }).sum();
    sum / reached.len() as f64
}

/// Seconds after which a full queue has likely room again: a place frees when a running run
/// ends, which with `jobs` runs at once comes about every (a run's duration / jobs) seconds; the
/// duration is the median of the recent runs' (one second before any ended), the answer between
/// 1 and 600 seconds.
fn retry_after(table: &Table, jobs: usize) -> u64 {
    let mut recent: Vec<f64> = table.durations.iter().copied().collect();
    recent.sort_by(f64::total_cmp);
    let typical = recent.get(recent.len() / 2).copied().unwrap_or(1.0);
    ((typical / jobs.max(1) as f64).ceil() as u64).clamp(1, 600)
}

/// The state of a run whose folder has no `status.json`: a server stopped before the run ended
/// (killed: a signal would have let it end). What it says comes from its request, if readable.
fn unfinished(dir: &Path, n: u64) -> RunInfo {
    let id = id_of(n);
    let request: serde_json::Value = std::fs::read(dir.join("request.json")).ok().and_then(|b| serde_json::from_slice(&b).ok()).unwrap_or_default();
    let modified = std::fs::metadata(dir).and_then(|m| m.modified()).ok().and_then(|t| t.duration_since(UNIX_EPOCH).ok()).map_or(0.0, |d| d.as_secs_f64());
    RunInfo {
        id: id.clone(),
        scenario: request["scenario"].as_str().unwrap_or("?").to_string(),
        status: Status::Failed,
        controllers: request["controllers"].as_array().map(|a| a.iter().filter_map(|c| c.as_str().map(String::from)).collect()).unwrap_or_default(),
        seed: request["seed"].as_u64().unwrap_or(0),
        t_end: request["t_end"].as_f64().unwrap_or(0.0),
        t: 0.0,
        submitted: modified,
        started: None,
        finished: Some(now()),
        summary: None,
        outcome: None,
        error: Some(
            "the server stopped (it was killed) before this run ended; it was not resumed, its temporary files were removed, and the files it had finished are left in its folder but not served"
                .into(),
        ),
        urls: Urls::of(&id, &[]),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_are_r_and_six_digits_or_more_without_a_leading_zero() {
        assert_eq!(id_of(12), "r000012");
        assert_eq!(number_of("r000012"), Some(12));
        assert_eq!(id_of(1_000_000), "r1000000");
        for n in [0, 999_999, 1_000_000, 123_456_789] {
            assert_eq!(number_of(&id_of(n)), Some(n), "every id is read back");
        }
        for bad in ["r12", "000012", "r00001x", "r0000123", "../r000001", "r01000000"] {
            assert_eq!(number_of(bad), None, "{bad}");
        }
    }

    #[test]
    fn retry_after_follows_how_long_the_recent_runs_took() {
        let mut table = Table::default();
        assert_eq!(retry_after(&table, 2), 1, "one second before any run ended");
        table.durations.extend([0.2, 0.3, 0.25]);
        assert_eq!(retry_after(&table, 2), 1, "short runs: a place frees within a second");
        table.durations = [40.0, 60.0, 50.0].into();
        assert_eq!(retry_after(&table, 2), 25, "a place frees about every 50 / 2 s");
    }

    #[test]
    fn progress_only_grows_as_controllers_start_and_proceed() {
        let reached: Vec<AtomicU64> = (0..3).map(|_| AtomicU64::new(f64::NAN.to_bits())).collect();
        let mut last = progress(&reached, 10.0);
        for (k, t) in [(0, 4.0), (1, 0.0), (1, 2.0), (2, 0.5), (0, 10.0), (2, 9.0)] {
            reached[k].store(f64::to_bits(t), Ordering::Relaxed);
            let now = progress(&reached, 10.0);
            assert!(now >= last, "{now} after {last}");
            last = now;
        }
    }

    #[test]
    fn a_run_writing_its_files_cannot_be_cancelled() {
        let dir = tempfile::tempdir().unwrap();
        let runs = Runs::open(dir.path(), Limits::defaults()).unwrap();
        let p = crate::simulation::scenario::prepare(crate::simulation::scenario::load(Some("circle"), None, &["t_end=1".into()]).unwrap()).unwrap();
        let id = runs.submit(p, serde_json::json!("test"), false).unwrap().id;
        {
            let mut table = runs.lock();
            let n = table.queue.pop_front().unwrap();
            let e = table.entries.get_mut(&n).unwrap();
            e.info.status = Status::Running;
            e.writing.store(true, Ordering::SeqCst);
        }
        assert!(matches!(runs.cancel(&id), Err(Refusal::Conflict(why)) if why.contains("writing its files")));
        let second = Runs::open(dir.path(), Limits::defaults());
        assert!(second.is_err_and(|e| e.to_string().contains("another synseek serve")), "the folder is held");
    }

    #[test]
    fn limits_outside_their_ranges_are_refused_naming_the_flag() {
        let ok = Limits::defaults();
        assert!(ok.check().is_ok());
        assert_eq!(Limits { jobs: 0, ..ok }.check().unwrap_err().context, "--jobs");
        assert_eq!(Limits { queue: 0, ..ok }.check().unwrap_err().context, "--queue");
        assert_eq!(Limits { body: 10, ..ok }.check().unwrap_err().context, "--body-limit");
    }
}
