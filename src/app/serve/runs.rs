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
}

impl Limits {
    /// The defaults: as many runs at once as cores, 64 waiting, 200 finished kept, 1 MiB bodies.
    pub fn defaults() -> Self {
        Limits { jobs: std::thread::available_parallelism().map_or(1, |n| n.get()), queue: 64, keep: 200, body: 1 << 20 }
    }

    /// Refuses limits outside what a server can honour, naming the flag.
    pub fn check(&self) -> Result<(), crate::error::InputError> {
        use crate::error::InputError;
        for (flag, value, lo, hi) in [("--jobs", self.jobs, 1, 1024), ("--queue", self.queue, 1, 1_000_000), ("--keep", self.keep, 1, 1_000_000), ("--body-limit", self.body, 1024, 1 << 30)] {
            if !(lo..=hi).contains(&value) {
                return Err(InputError::new(flag, format!("must be in {lo}..={hi}, got {value}")));
            }
        }
        Ok(())
    }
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
    /// Simulated seconds reached by the least advanced of its controllers that have started.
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
        let verdicts: Vec<String> = self.summary.as_ref().and_then(|s| s["runs"].as_array().cloned()).unwrap_or_default().iter().map(|r| {
            let mark = if r["success"].as_bool() == Some(true) { "reached" } else { "missed" };
            format!("{} {mark} (final distance {})", r["controller"].as_str().unwrap_or("?"), r["final_distance"].as_f64().map_or("-".into(), |d| format!("{d:.4}")))
        }).collect();
        let why = self.error.as_ref().map(|e| format!(": {e}")).unwrap_or_default();
        format!("run {} {}: {status}{}{why}", self.id, self.scenario, if verdicts.is_empty() { String::new() } else { format!(", {}", verdicts.join(", ")) })
    }
}

impl Urls {
    fn of(id: &str, controllers: &[String]) -> Self {
        let base = format!("/api/runs/{id}");
        let arcs = controllers
            .iter()
            .map(|c| (c.clone(), FORMATS.iter().map(|f| (f.extension().to_string(), format!("{base}/arcs/{c}.{}", f.extension()))).collect()))
            .collect();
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
    /// Simulated time reached per controller (f64 bits), while it runs.
    reached: Arc<Vec<AtomicU64>>,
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
}

/// The server's runs (shared by the HTTP threads and the workers).
pub struct Runs {
    out: PathBuf,
    limits: Limits,
    sink: Option<Sink>,
    table: Mutex<Table>,
    /// The threads that simulate, at a lower priority than those that answer requests.
    pool: rayon::ThreadPool,
    /// Wakes the workers (a new run, or closing) and those waiting for runs to end.
    changed: Condvar,
}

/// Unix seconds now.
fn now() -> f64 {
    SystemTime::now().duration_since(UNIX_EPOCH).map_or(0.0, |d| d.as_secs_f64())
}

fn id_of(n: u64) -> String {
    format!("r{n:06}")
}

/// The number of a run's id (`r000012` is 12).
pub fn number_of(id: &str) -> Option<u64> {
    let digits = id.strip_prefix('r')?;
    (digits.len() == 6 && digits.bytes().all(|b| b.is_ascii_digit())).then(|| digits.parse().ok()).flatten()
}

impl Runs {
    /// Opens the runs kept in `out` (created if missing): every finished run found there is
    /// listed, and a run left unfinished by a server that was killed is marked failed (its
    /// temporary files are removed; it is not resumed). `sink` is where runs are streamed live.
    pub fn open(out: &Path, limits: Limits, sink: Option<Sink>) -> anyhow::Result<Arc<Runs>> {
        create_dir(out)?;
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
            create_dir(&dir)?;
            let status = dir.join("status.json");
            if !status.exists() {
                let info = unfinished(&dir, n);
                write_json(&status, &info)?;
            }
            table.evicted.push(n);
        }
        let pool = rayon::ThreadPoolBuilder::new().thread_name(|k| format!("synseek-sim-{k}")).start_handler(|_| lower_priority()).build()?;
        Ok(Arc::new(Runs { out: out.to_path_buf(), limits, sink, table: Mutex::new(table), pool, changed: Condvar::new() }))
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
    /// named on the command line).
    pub fn submit(&self, prepared: Prepared, asked: serde_json::Value, force: bool) -> Result<RunInfo, anyhow::Error> {
        let mut table = self.lock();
        if table.closing {
            return Err(Refusal::Conflict("the server is stopping; it takes no more runs".into()).into());
        }
        let waiting = table.queue.len() + table.reserved;
        if !force && waiting >= self.limits.queue {
            // A guess at when a place frees, not a promise: a second per run ahead per job.
            return Err(Refusal::Full(waiting, 1 + (waiting / self.limits.jobs.max(1)) as u64).into());
        }
        // The number is taken now; the folder is made without holding the table, so that the
        // answers to others do not wait for the disk.
        let n = table.next;
        table.next += 1;
        table.reserved += 1;
        drop(table);
        let id = id_of(n);
        let dir = self.out.join(&id);
        let c = &prepared.config;
        let request = serde_json::json!({"scenario": prepared.name(), "seed": c.seed, "t_end": c.t_end, "controllers": c.controllers, "request": asked});
        let made = create_dir(&dir).and_then(|()| write_json(&dir.join("request.json"), &request));
        let mut table = self.lock();
        table.reserved -= 1;
        drop(table);
        made?;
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
        table.entries.insert(n, Entry { info: info.clone(), prepared: Some(prepared), cancel: Arc::new(AtomicBool::new(false)), reached });
        table.queue.push_back(n);
        drop(table);
        self.changed.notify_all();
        Ok(info)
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
                let info = cancel_queued(table.entries.get_mut(&n).expect("present"), "cancelled before it started");
                drop(table);
                self.persist(&info);
                self.changed.notify_all();
                Ok(info)
            }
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
            if let Some(e) = table.entries.get_mut(&n) {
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
            let e = table.entries.get_mut(&n).expect("a queued run is in the table");
            let prepared = e.prepared.take().expect("a queued run keeps its scenario");
            e.info.status = Status::Running;
            e.info.started = Some(now());
            let (cancel, reached) = (e.cancel.clone(), e.reached.clone());
            drop(table);
            let info = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| self.pool.install(|| self.execute(n, prepared, cancel, &reached))))
                .unwrap_or_else(|_| Err(anyhow::anyhow!("internal error while running (this is a bug; the message is on the server's standard error)")));
            let mut table = self.lock();
            let e = table.entries.get_mut(&n).expect("a running run is in the table");
            e.info.t = slowest(&reached);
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
    fn execute(&self, n: u64, mut p: Prepared, cancel: Arc<AtomicBool>, reached: &[AtomicU64]) -> anyhow::Result<(Status, serde_json::Value, Option<String>)> {
        let id = id_of(n);
        let dir = self.out.join(&id);
        p.settings.interrupt = Stop::on_signal().or(cancel.clone());
        // The viewer is a convenience: a stream that cannot be opened or delivered is said on
        // standard error, and the run and its files go on.
        // Tagged with the run's id: two runs of one scenario and seed are two recordings in the viewer.
        let live = self.sink.as_ref().and_then(|sink| match open_as(sink, &p, Some(&id)) {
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
        let summary = scenario_summary(&p, &outputs);
        let traces: Vec<_> = outputs.into_iter().map(|o| o.trace).collect();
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
fn lower_priority() {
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
        info.t = slowest(&e.reached);
    }
    info
}

/// The least simulated time reached among the controllers that have started (0 before any has).
fn slowest(reached: &[AtomicU64]) -> f64 {
    let started = reached.iter().map(|r| f64::from_bits(r.load(Ordering::Relaxed))).filter(|t| !t.is_nan());
    let least = started.fold(f64::INFINITY, f64::min);
    if least.is_finite() { least.max(0.0) } else { 0.0 }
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
        error: Some("the server stopped (it was killed) before this run ended; it was not resumed, its temporary files were removed, and the files it had finished are left in its folder but not served".into()),
        urls: Urls::of(&id, &[]),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_are_r_and_six_digits() {
        assert_eq!(id_of(12), "r000012");
        assert_eq!(number_of("r000012"), Some(12));
        for bad in ["r12", "000012", "r00001x", "r0000123", "../r000001"] {
            assert_eq!(number_of(bad), None, "{bad}");
        }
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
