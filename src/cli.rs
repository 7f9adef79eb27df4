//! The command line (clap definitions only; `app` does the work).

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

#[derive(Debug, Parser)]
#[command(name = "synseek", version, about = "Hybrid minimum-seeking control under unknown switching control directions, recorded to Rerun")]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// List the built-in scenarios.
    List,
    /// Run scenarios and write their recordings and summaries (and stream them to a viewer).
    Run(RunCommand),
    /// Run scenarios and serve them over gRPC to Rerun viewers, until interrupted.
    Serve(ServeArgs),
    /// Studies over many runs: the eps-sweep, Monte Carlo success rates, merging shards.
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
        /// Also replace the performance block of this README.
        #[arg(long)]
        readme: Option<PathBuf>,
    },
    /// Print what a recording holds (entities, timelines, samples, blueprint); exit 1 if it does not decode.
    Inspect {
        /// Recordings (.rrd) to inspect.
        #[arg(required = true)]
        files: Vec<PathBuf>,
    },
}

/// `run`: the runs, and a live viewer to stream them to.
#[derive(Debug, Args, Clone)]
pub struct RunCommand {
    #[command(flatten)]
    pub args: RunArgs,
    /// Also stream the runs as they proceed to the Rerun viewer at URL (default
    /// rerun+http://127.0.0.1:9876/proxy); with --no-record, stream only.
    #[arg(long, value_name = "URL", num_args = 0..=1, default_missing_value = crate::live::DEFAULT_URL)]
    pub connect: Option<String>,
}

/// `serve`: the runs (as for `run`) and where to listen.
#[derive(Debug, Args, Clone)]
pub struct ServeArgs {
    /// Built-in scenarios to run, or `all`.
    pub scenarios: Vec<String>,
    /// Address to listen on: 127.0.0.1 (default) serves this machine only; 0.0.0.0 every interface.
    #[arg(long, default_value = "127.0.0.1")]
    pub bind: String,
    /// Port to listen on (the viewer's default is 9876).
    #[arg(long, default_value_t = 9876)]
    pub port: u16,
    /// Controllers to run, comma-separated; default: the scenario's.
    #[arg(long, value_delimiter = ',')]
    pub controllers: Option<Vec<String>>,
    /// Seed of the theta schedule generator.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Horizon in seconds.
    #[arg(long = "t-end")]
    pub t_end: Option<f64>,
    /// A scenario file that replaces the built-in defaults.
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Override one value of the scenario.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
}

#[derive(Debug, Args, Clone)]
pub struct RunArgs {
    /// Built-in scenarios to run, or `all`.
    pub scenarios: Vec<String>,
    /// Controllers to run, comma-separated (hybrid, nonhybrid, averaged, synergistic); default: the scenario's.
    #[arg(long, value_delimiter = ',')]
    pub controllers: Option<Vec<String>>,
    /// Seed of the theta schedule generator.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Horizon in seconds.
    #[arg(long = "t-end")]
    pub t_end: Option<f64>,
    /// A scenario file that replaces the built-in defaults.
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Override one value of the scenario, e.g. --set epsilon=0.1 --set perturbation.amplitude=0.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// Output folder for recordings and summaries.
    #[arg(long, default_value = "recordings")]
    pub out: PathBuf,
    /// Do not write recordings (summaries are still written).
    #[arg(long = "no-record")]
    pub no_record: bool,
}

#[derive(Debug, Subcommand)]
pub enum SweepCommand {
    /// Track the averaged closed loop as eps shrinks (Theorem 2): hybrid vs averaged per eps factor.
    Eps {
        #[command(flatten)]
        scenario: ScenarioArgs,
        /// Factors f of eps = f * eps_paper.
        #[arg(long, value_delimiter = ',', default_value = "1,0.5,0.25,0.125")]
        factors: Vec<f64>,
    },
    /// Success rates from N uniformly drawn initial states, every controller from each.
    #[command(name = "monte-carlo")]
    MonteCarlo {
        #[command(flatten)]
        scenario: ScenarioArgs,
        /// Number of initial states N.
        #[arg(long)]
        runs: usize,
        /// Worker threads (default: every core); results do not depend on it.
        #[arg(long)]
        threads: Option<usize>,
        /// Run only the K-th of N disjoint parts (initial states i with i mod N = K - 1).
        #[arg(long, value_name = "K/N")]
        shard: Option<String>,
    },
    /// Merge Monte Carlo shards (their JSON files) into the study's result.
    Merge {
        /// The shards' `.monte-carlo*.json` files.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Output folder.
        #[arg(long, default_value = "recordings")]
        out: PathBuf,
    },
}

/// One scenario and its overrides, as for `run`.
#[derive(Debug, Args, Clone)]
pub struct ScenarioArgs {
    /// A built-in scenario (or use --config FILE).
    pub scenario: Option<String>,
    /// A scenario file that replaces the built-in defaults.
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Override one value of the scenario.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// Seed of the study.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Horizon in seconds.
    #[arg(long = "t-end")]
    pub t_end: Option<f64>,
    /// Output folder.
    #[arg(long, default_value = "recordings")]
    pub out: PathBuf,
    /// Do not write the study's recording.
    #[arg(long = "no-record")]
    pub no_record: bool,
}
