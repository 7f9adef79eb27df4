//! The command line's clap definitions, and their conversion into the library's requests (with
//! the registry the program was given). Nothing here runs anything; `cli::dispatch` does.

use std::path::PathBuf;

use crate::app::noise_study::NoiseStudyRequest;
use crate::app::run::RunRequest;
use crate::app::serve::ServeRequest;
use crate::app::study::{EpsRequest, MonteCarloRequest, StudyOutput};
use crate::app::sweep::monte_carlo::Shard;
use crate::app::sweep::noise::NoiseRequest;
use crate::error::InputError;
use crate::simulation::scenario::{Registry, Selection};
use clap::{Args, Parser, Subcommand};

/// Where `run --connect` streams unless given a URL (the Rerun viewer's default).
const DEFAULT_URL: &str = crate::io::live::DEFAULT_URL;

/// The whole command line.
#[derive(Debug, Parser)]
#[command(name = "synseek", version, about = "Hybrid minimum-seeking control under unknown switching control directions, recorded to Rerun")]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// List the built-in scenarios.
    List {
        /// Print JSON (name, description, example, controllers) for scripts.
        #[arg(long)]
        json: bool,
    },
    /// Run scenarios and write their recordings and summaries (and stream them to a viewer).
    Run(RunCommand),
    /// Serve runs to Rerun viewers over gRPC until interrupted; with --web, take runs from a page and an HTTP API.
    Serve(ServeCommand),
    /// Studies over many runs: the eps-sweep, Monte Carlo success rates, the noise sweep, merging shards.
    #[command(subcommand)]
    Sweep(SweepCommand),
    /// Run every scenario for a range of seeds plus each eps-sweep; write REPORT.md and SVG figures.
    Report {
        /// Output folder (REPORT.md and figures/).
        #[arg(long, default_value = "recordings/report")]
        out: PathBuf,
        /// Seeds, A..B inclusive.
        #[arg(long, default_value = "1..10")]
        seeds: String,
        /// Also replace the results block of this README.
        #[arg(long)]
        readme: Option<PathBuf>,
    },
    /// Measure the solver and recording overheads, throughput and the speed goals (Markdown).
    Bench {
        /// Repetitions of each measurement (the fastest is reported).
        #[arg(long, default_value_t = 5)]
        repeats: usize,
        /// Also replace the performance block of this README (a whole run only).
        #[arg(long, conflicts_with = "only")]
        readme: Option<PathBuf>,
        /// Run only these sections, comma-separated (solver, throughput, typed, lanes, recording, goals, growth).
        #[arg(long, value_delimiter = ',')]
        only: Vec<String>,
    },
    /// Print what a recording holds (entities, timelines, samples, blueprint); exit 1 if it does not decode.
    Inspect {
        /// Recordings (.rrd) to inspect; `-` reads standard input.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Print JSON (one object per file, in a list) for scripts.
        #[arg(long)]
        json: bool,
    },
    /// Write each run of recordings as a hybrid arc (t, j, state, q, theta, V, mu, u, |d|, distance,
    /// clearance; both rows at every jump) with a JSON sidecar naming scenario, controller, seed, units.
    Export {
        /// Recordings (.rrd) to export; `-` reads standard input.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// csv or parquet.
        #[arg(long, default_value = "csv")]
        format: crate::io::export::Format,
        /// Output folder (default: the recording's own folder; `.` for standard input).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Export what a recording that is not complete (cut short, without its footer) holds,
        /// instead of refusing it.
        #[arg(long)]
        salvage: bool,
    },
}

/// The scenarios and their overrides: the options `run`, `serve` and the sweeps share.
#[derive(Debug, Args, Clone)]
pub struct ScenarioArgs {
    /// Built-in scenarios (see `synseek list`), or `all`; a sweep takes exactly one.
    pub scenarios: Vec<String>,
    /// A scenario file instead of built-in scenarios.
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Override one value of the scenario (TOML syntax, dotted keys for tables), e.g.
    /// --set epsilon=0.1 --set perturbation.amplitude=0.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// Controllers to run side by side, comma-separated (hybrid, nonhybrid, averaged,
    /// synergistic, fixed-mode); default: the scenario's.
    #[arg(long, value_delimiter = ',')]
    pub controllers: Option<Vec<String>>,
    /// Seed of the theta schedule generator (and of a study's draws), in 0..=2^63 - 1 (a TOML
    /// integer).
    #[arg(long, value_parser = clap::value_parser!(u64).range(0..=i64::MAX as u64))]
    pub seed: Option<u64>,
    /// Horizon in seconds.
    #[arg(long = "t-end")]
    pub t_end: Option<f64>,
}

impl ScenarioArgs {
    fn selection(&self, registry: &Registry) -> Selection {
        Selection {
            registry: registry.clone(),
            names: self.scenarios.clone(),
            config: self.config.clone(),
            config_text: None,
            sets: self.sets.clone(),
            seed: self.seed,
            t_end: self.t_end,
            controllers: self.controllers.clone(),
            stop: None,
        }
    }
}

/// Where outputs go: the options `run` and the sweeps share.
#[derive(Debug, Args, Clone)]
pub struct OutputArgs {
    /// Output folder (created if missing).
    #[arg(long, default_value = "recordings")]
    pub out: PathBuf,
    /// Do not write recordings (summaries, JSON and CSV are still written).
    #[arg(long = "no-record")]
    pub no_record: bool,
}

impl OutputArgs {
    fn study(&self) -> StudyOutput {
        StudyOutput { out: self.out.clone(), record: !self.no_record }
    }
}

/// `run`: the runs, where they go, and a live viewer to stream them to.
#[derive(Debug, Args, Clone)]
pub struct RunCommand {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    #[command(flatten)]
    pub output: OutputArgs,
    /// Also stream the runs as they proceed to the Rerun viewer at URL (default
    /// rerun+http://127.0.0.1:9876/proxy); with --no-record, stream only.
    #[arg(long, value_name = "URL", num_args = 0..=1, default_missing_value = DEFAULT_URL)]
    pub connect: Option<String>,
    /// Also write every run as a hybrid arc (t, j, state, signals) in this format (csv or parquet).
    #[arg(long, value_name = "FORMAT")]
    pub export: Option<crate::io::export::Format>,
    /// Write the recordings to standard output (one stream, for `| rerun -`) instead of files, and
    /// the tables to standard error.
    #[arg(long)]
    pub stdout: bool,
}

impl RunCommand {
    /// The library's request.
    pub fn request(&self, registry: &Registry) -> RunRequest {
        RunRequest {
            selection: self.scenario.selection(registry),
            out: self.output.out.clone(),
            record: !self.output.no_record,
            connect: self.connect.clone(),
            export: self.export,
            stdout: self.stdout,
        }
    }
}

/// `serve`: the runs to start with (as for `run`), where to listen, and the server's limits.
#[derive(Debug, Args, Clone)]
pub struct ServeCommand {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Address to listen on: 127.0.0.1 (default) serves this machine only; any other address
    /// needs a token for the page and the API (--token, or one is generated and printed).
    #[arg(long, default_value = "127.0.0.1")]
    pub bind: String,
    /// Port of the gRPC stream that Rerun viewers watch (the viewer's default is 9876).
    #[arg(long, default_value_t = 9876)]
    pub port: u16,
    /// Also serve a control page that takes runs, its JSON API and the Rerun web viewer over HTTP
    /// (on --web-port).
    #[arg(long)]
    pub web: bool,
    /// Port of the page, the API and the web viewer (with --web).
    #[arg(long = "web-port", default_value_t = crate::io::record::DEFAULT_WEB_PORT)]
    pub web_port: u16,
    /// Token that the page and every API call must present (at least 16 letters, digits or - . _ ~);
    /// other users of the machine see it in `ps`: prefer --token-file or SYNSEEK_TOKEN.
    #[arg(long, conflicts_with = "token_file")]
    pub token: Option<String>,
    /// A file whose first line is the token (default: the environment variable SYNSEEK_TOKEN, if set).
    #[arg(long = "token-file", value_name = "FILE")]
    pub token_file: Option<PathBuf>,
    /// Folder of the runs' folders (each run's recording, summary and arcs), kept across restarts.
    #[arg(long, default_value = "recordings/served")]
    pub out: PathBuf,
    /// Runs at once (default: the cores).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Runs that may wait; one more is refused with 429.
    #[arg(long, default_value_t = 64)]
    pub queue: usize,
    /// Finished runs kept in memory (older ones are read from their folders).
    #[arg(long, default_value_t = 200)]
    pub keep: usize,
    /// Largest request body in bytes (a longer one is refused with 413).
    #[arg(long = "body-limit", default_value_t = 1 << 20)]
    pub body_limit: usize,
    /// Most samples one run may record, over its controllers (t_end × samples_per_second each); a
    /// run asking for more is refused with 400.
    #[arg(long = "max-samples", default_value_t = crate::app::serve::runs::Limits::defaults().samples)]
    pub max_samples: usize,
    /// Most solver steps one run may take, over its controllers; a run asking for more is refused.
    #[arg(long = "max-steps", default_value_t = crate::app::serve::runs::Limits::defaults().steps)]
    pub max_steps: u64,
    /// Most solver steps one study may take, over all its runs (`POST /api/studies`); a study
    /// asking for more is refused.
    #[arg(long = "max-study-steps", default_value_t = crate::app::serve::runs::Limits::defaults().study_steps)]
    pub max_study_steps: u64,
    /// Bytes of finished runs the gRPC stream keeps for viewers that connect later (the oldest
    /// runs leave it whole).
    #[arg(long = "stream-memory", default_value_t = crate::app::serve::runs::Limits::defaults().stream)]
    pub stream_memory: usize,
}

impl ServeCommand {
    /// The library's request (the token from --token, --token-file or SYNSEEK_TOKEN).
    pub fn request(&self, registry: &Registry) -> Result<ServeRequest, InputError> {
        let defaults = crate::app::serve::runs::Limits::defaults();
        let token = match (&self.token, &self.token_file) {
            (Some(t), _) => Some(t.clone()),
            (None, Some(file)) => {
                let text = std::fs::read_to_string(file).map_err(|e| InputError::new("--token-file", format!("cannot read {}: {e}", file.display())))?;
                Some(text.lines().next().unwrap_or("").trim().to_string())
            }
            (None, None) => std::env::var(crate::app::serve::auth::TOKEN_VARIABLE).ok().filter(|t| !t.is_empty()),
        };
        Ok(ServeRequest {
            selection: self.scenario.selection(registry),
            bind: self.bind.clone(),
            port: self.port,
            web: self.web.then_some(self.web_port),
            token,
            out: self.out.clone(),
            limits: crate::app::serve::runs::Limits {
                jobs: self.jobs.unwrap_or(defaults.jobs),
                queue: self.queue,
                keep: self.keep,
                body: self.body_limit,
                samples: self.max_samples,
                steps: self.max_steps,
                stream: self.stream_memory,
                study_steps: self.max_study_steps,
            },
        })
    }
}

#[derive(Debug, Subcommand)]
pub enum SweepCommand {
    /// Track the averaged closed loop as eps shrinks (Theorem 2): hybrid vs averaged per eps factor.
    Eps {
        #[command(flatten)]
        scenario: ScenarioArgs,
        #[command(flatten)]
        output: OutputArgs,
        /// Factors f of eps = f * eps_paper.
        #[arg(long, value_delimiter = ',', default_value = "1,0.5,0.25,0.125")]
        factors: Vec<f64>,
        /// Repeat for the theta schedules of seeds A..B: per factor the median and range of the
        /// error, and the slope fitted to the medians.
        #[arg(long, value_name = "A..B")]
        seeds: Option<String>,
        /// A factor's runs of several seeds stepped together in SIMD lanes: 1 (each alone), 2, 4,
        /// 8 or 16 (default: two registers of the CPU's widest); results do not depend on it.
        #[arg(long)]
        lanes: Option<usize>,
    },
    /// Success rates from N uniformly drawn initial states, every controller from each.
    #[command(name = "monte-carlo")]
    MonteCarlo {
        #[command(flatten)]
        scenario: ScenarioArgs,
        #[command(flatten)]
        output: OutputArgs,
        /// Number of initial states N.
        #[arg(long)]
        runs: usize,
        /// Worker threads (default: every core); results do not depend on it.
        #[arg(long)]
        threads: Option<usize>,
        /// Runs stepped together in SIMD lanes: 1 (each alone), 2, 4, 8 or 16 (default: two
        /// registers of the CPU's widest, 16 with AVX-512); results do not depend on it.
        #[arg(long)]
        lanes: Option<usize>,
        /// Run only the K-th of N disjoint parts (initial states i with i mod N = K - 1); default
        /// inside a Slurm job array: the task's own part (SLURM_ARRAY_TASK_ID, _COUNT, _MIN).
        #[arg(long, value_name = "K/N")]
        shard: Option<String>,
        /// Where the starts come from: uniform (default), ball:CENTER:RADIUS (CENTER target, bad,
        /// or x,y,...; the ambient radius) or file:PATH (a CSV or Parquet of starts); the
        /// scenario's `[start]` otherwise.
        #[arg(long, value_name = "DISTRIBUTION")]
        start: Option<String>,
    },
    /// Where a method breaks as its parameters vary: every cell of the cartesian product of the
    /// --vary keys, in each the runs of --seeds or a Monte Carlo of --runs starts, summarised per
    /// controller (success with its Wilson interval, final distances, q-jumps).
    Grid {
        #[command(flatten)]
        scenario: ScenarioArgs,
        #[command(flatten)]
        output: OutputArgs,
        /// A varied key and its values: KEY=V1,V2,... or KEY=START:STOP:STEP (the keys of --set);
        /// repeat for more keys.
        #[arg(long = "vary", value_name = "KEY=VALUES", required = true)]
        vary: Vec<String>,
        /// In each cell, the scenario's start under the θ schedules of seeds A..B.
        #[arg(long, value_name = "A..B", required_unless_present = "runs", conflicts_with = "runs")]
        seeds: Option<String>,
        /// In each cell, a Monte Carlo study of N starts (see --start).
        #[arg(long)]
        runs: Option<usize>,
        /// The Monte Carlo cells' starts: uniform, ball:CENTER:RADIUS or file:PATH (see
        /// `sweep monte-carlo --start`).
        #[arg(long, value_name = "DISTRIBUTION", requires = "runs")]
        start: Option<String>,
        /// Worker threads (default: every core); results do not depend on it.
        #[arg(long)]
        threads: Option<usize>,
        /// Runs stepped together in SIMD lanes: 1 (each alone), 2, 4, 8 or 16; results do not
        /// depend on it.
        #[arg(long)]
        lanes: Option<usize>,
        /// Run only the K-th of N disjoint parts (cells c with c mod N = K - 1); default inside a
        /// Slurm job array: the task's own part.
        #[arg(long, value_name = "K/N")]
        shard: Option<String>,
    },
    /// The q-logic's hysteresis under measurement noise: success and q-jumps per (delta, noise level).
    Noise {
        #[command(flatten)]
        scenario: ScenarioArgs,
        #[command(flatten)]
        output: OutputArgs,
        /// Noise levels: the budget of the logic point and of the measured point.
        #[arg(long, value_delimiter = ',', default_value = "0,0.02,0.05,0.1")]
        levels: Vec<f64>,
        /// Hysteresis widths delta of the q-logic (19).
        #[arg(long, value_delimiter = ',', default_value = "0.25,0.05,0.001")]
        deltas: Vec<f64>,
        /// Runs per (delta, level), each with its own seed.
        #[arg(long, default_value_t = 20)]
        runs: usize,
        /// `uniform` (random in the ball) or `adversarial` (the maximiser of mu over the ball).
        #[arg(long, default_value = "uniform")]
        kind: String,
        /// Seconds each noise value is held (default: the scenario's, or one sample period).
        #[arg(long)]
        hold: Option<f64>,
        /// A cell's runs stepped together in SIMD lanes: 1 (each alone), 2, 4, 8 or 16 (default:
        /// two registers of the CPU's widest); results do not depend on it.
        #[arg(long)]
        lanes: Option<usize>,
    },
    /// Merge Monte Carlo or grid shards (their JSON files) into the study's result.
    Merge {
        /// The shards' `.monte-carlo*.json` or `.grid*.json` files.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Output folder.
        #[arg(long, default_value = "recordings")]
        out: PathBuf,
    },
}

/// The eps-sweep's request.
pub fn eps_request(registry: &Registry, scenario: &ScenarioArgs, output: &OutputArgs, factors: &[f64], lanes: Option<usize>) -> Result<EpsRequest, InputError> {
    let lanes = crate::simulation::lanes::LaneChoice::from_option(lanes)?;
    Ok(EpsRequest { selection: scenario.selection(registry), factors: factors.to_vec(), lanes, output: output.study() })
}

/// `--shard K/N` parsed; without it, inside a Slurm job array, the task's own shard.
fn shard_of(shard: Option<&str>) -> Result<Shard, InputError> {
    match shard {
        Some(text) => Shard::parse(text),
        None => Ok(crate::app::sweep::shards::shard_from_slurm(|k| std::env::var(k).ok())?.unwrap_or(Shard::WHOLE)),
    }
}

/// The scenario's selection with `--start` as its `start` override.
fn with_start(registry: &Registry, scenario: &ScenarioArgs, start: Option<&str>) -> Result<crate::simulation::scenario::Selection, InputError> {
    let mut selection = scenario.selection(registry);
    if let Some(text) = start {
        selection.sets.push(crate::app::sweep::starts::start_override(text)?);
    }
    Ok(selection)
}

/// The Monte Carlo study's request (see [`shard_of`], [`with_start`]).
#[allow(clippy::too_many_arguments)]
pub fn monte_carlo_request(
    registry: &Registry,
    scenario: &ScenarioArgs,
    output: &OutputArgs,
    runs: usize,
    threads: Option<usize>,
    lanes: Option<usize>,
    shard: Option<&str>,
    start: Option<&str>,
) -> Result<MonteCarloRequest, InputError> {
    let shard = shard_of(shard)?;
    let lanes = crate::simulation::lanes::LaneChoice::from_option(lanes)?;
    Ok(MonteCarloRequest { selection: with_start(registry, scenario, start)?, runs, threads, lanes, shard, output: output.study() })
}

/// The grid study's request: each `--vary` parsed, `--seeds` or `--runs`.
#[allow(clippy::too_many_arguments)]
pub fn grid_request(
    registry: &Registry,
    scenario: &ScenarioArgs,
    output: &OutputArgs,
    vary: &[String],
    seeds: Option<&str>,
    runs: Option<usize>,
    start: Option<&str>,
    threads: Option<usize>,
    lanes: Option<usize>,
    shard: Option<&str>,
) -> Result<crate::app::study::GridRequest, InputError> {
    use crate::app::sweep::grid::{Axis, CellRuns};
    let axes = vary.iter().map(|v| Axis::parse(v)).collect::<Result<Vec<_>, _>>()?;
    let runs = match (seeds, runs) {
        (Some(s), None) => CellRuns::Seeds(crate::app::report::parse_seeds(s)?),
        (None, Some(n)) => CellRuns::MonteCarlo(n),
        _ => return Err(InputError::new("--seeds", "give either --seeds A..B or --runs N")),
    };
    Ok(crate::app::study::GridRequest {
        selection: with_start(registry, scenario, start)?,
        axes,
        runs,
        threads,
        lanes: crate::simulation::lanes::LaneChoice::from_option(lanes)?,
        shard: shard_of(shard)?,
        output: output.study(),
    })
}

/// The noise sweep's request (`--kind` parsed).
#[allow(clippy::too_many_arguments)]
pub fn noise_request(
    registry: &Registry,
    scenario: &ScenarioArgs,
    output: &OutputArgs,
    levels: &[f64],
    deltas: &[f64],
    runs: usize,
    kind: &str,
    hold: Option<f64>,
    lanes: Option<usize>,
) -> Result<NoiseStudyRequest, InputError> {
    let kind = crate::app::noise_study::parse_kind(kind)?;
    let lanes = crate::simulation::lanes::LaneChoice::from_option(lanes)?;
    let sweep = NoiseRequest { levels: levels.to_vec(), deltas: deltas.to_vec(), runs, kind, hold };
    Ok(NoiseStudyRequest { selection: scenario.selection(registry), sweep, lanes, output: output.study() })
}
