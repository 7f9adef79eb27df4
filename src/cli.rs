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
    /// Run scenarios and write their recordings and summaries.
    Run(RunArgs),
    /// Print what a recording holds (entities, timelines, samples, blueprint); exit 1 if it does not decode.
    Inspect {
        /// Recordings (.rrd) to inspect.
        #[arg(required = true)]
        files: Vec<PathBuf>,
    },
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
