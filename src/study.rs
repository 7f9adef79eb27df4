//! The `sweep` commands: load the scenario, run the study, print its table, and write its JSON,
//! CSV and recording (each written whole, through a temporary file).

use std::io::IsTerminal;

use anyhow::Context;

use crate::app::{write_atomically, write_json};
use crate::cli::{ScenarioArgs, SweepCommand};
use crate::error::InputError;
use crate::record::{write_eps_recording, write_mc_recording};
use crate::scenario::{self, ExampleKind, Source};
use crate::sweep::eps::{self, eps_sweep};
use crate::sweep::monte_carlo::{self, MonteCarlo, Shard};

/// Loads the scenario a study names, with its overrides.
pub fn load_source(a: &ScenarioArgs) -> Result<Source, InputError> {
    let mut sets = a.sets.clone();
    if let Some(seed) = a.seed {
        sets.push(format!("seed={seed}"));
    }
    if let Some(t) = a.t_end {
        sets.push(format!("t_end={}", toml::Value::Float(t))); // TOML spells NaN `nan`
    }
    match (&a.config, &a.scenario) {
        (Some(_), Some(_)) => Err(InputError::new("--config", "give either a scenario name or --config FILE, not both")),
        (None, None) => Err(InputError::new("sweep", "name a scenario (see `synseek list`) or give --config FILE")),
        (file, name) => scenario::load(name.as_deref(), file.as_deref(), &sets),
    }
}

/// Runs a sweep command and returns what it prints.
pub fn sweep(command: &SweepCommand) -> anyhow::Result<String> {
    match command {
        SweepCommand::Eps { scenario, factors } => {
            let source = load_source(scenario)?;
            scenario::prepare(source.clone())?;
            let start = std::time::Instant::now();
            let (result, curves) = eps_sweep(&source, factors)?;
            stopped_early()?;
            let secs = start.elapsed().as_secs_f64();
            let out = &scenario.out;
            std::fs::create_dir_all(out).with_context(|| format!("cannot create the output folder {}", out.display()))?;
            write_json(&out.join(format!("{}.eps-sweep.json", result.scenario)), &result)?;
            if !scenario.no_record {
                write_eps_recording(&out.join(format!("{}.eps-sweep.rrd", result.scenario)), &result, &curves)?;
            }
            Ok(format!("{}took {secs:.2} s\n", eps::table(&result)))
        }
        SweepCommand::MonteCarlo { scenario, runs, threads, shard } => {
            let source = load_source(scenario)?;
            let prepared = scenario::prepare(source.clone())?;
            let shard = shard.as_deref().map(Shard::parse).transpose()?.unwrap_or(Shard::WHOLE);
            if threads == &Some(0) {
                return Err(InputError::new("--threads", "must be at least 1").into());
            }
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads.unwrap_or(0)).build()?;
            let todo = (0..*runs).filter(|i| i % shard.count == shard.index - 1).count() as u64;
            let bar = if std::io::stderr().is_terminal() { indicatif::ProgressBar::new(todo) } else { indicatif::ProgressBar::hidden() };
            let start = std::time::Instant::now();
            let mc = pool.install(|| monte_carlo::monte_carlo(&source, *runs, shard, &|| bar.inc(1)))?;
            bar.finish_and_clear();
            stopped_early()?;
            let secs = start.elapsed().as_secs_f64();
            let out = &scenario.out;
            std::fs::create_dir_all(out).with_context(|| format!("cannot create the output folder {}", out.display()))?;
            let stem = if shard == Shard::WHOLE { format!("{}.monte-carlo", mc.scenario) } else { format!("{}.monte-carlo.shard-{}-of-{}", mc.scenario, shard.index, shard.count) };
            write_outputs(out, &stem, &mc, (!scenario.no_record).then(|| (prepared.scene(), source.config.example)))?;
            Ok(format!("{}took {secs:.2} s\n", monte_carlo::table(&mc)))
        }
        SweepCommand::Merge { files, out } => {
            let parts: Vec<MonteCarlo> = files
                .iter()
                .map(|f| {
                    let text = std::fs::read_to_string(f).map_err(|e| InputError::new(f.display().to_string(), format!("cannot read: {e}")))?;
                    serde_json::from_str(&text).map_err(|e| InputError::new(f.display().to_string(), format!("not a Monte Carlo result: {e}")))
                })
                .collect::<Result<_, InputError>>()?;
            let mc = monte_carlo::merge(&parts)?;
            std::fs::create_dir_all(out).with_context(|| format!("cannot create the output folder {}", out.display()))?;
            write_outputs(out, &format!("{}.monte-carlo", mc.scenario), &mc, None)?;
            Ok(monte_carlo::table(&mc))
        }
    }
}

/// A study whose runs a signal cut short would report wrong rates and errors: write nothing.
fn stopped_early() -> anyhow::Result<()> {
    if crate::interrupt::requested() {
        return Err(crate::interrupt::Interrupted("the study's runs were stopped early, so nothing was written".into()).into());
    }
    Ok(())
}

fn write_outputs(out: &std::path::Path, stem: &str, mc: &MonteCarlo, record: Option<(crate::scene::Scene, ExampleKind)>) -> anyhow::Result<()> {
    write_json(&out.join(format!("{stem}.json")), mc)?;
    write_atomically(&out.join(format!("{stem}.csv")), monte_carlo::csv(mc).as_bytes())?;
    if let Some((scene, kind)) = record {
        write_mc_recording(&out.join(format!("{stem}.rrd")), mc, &scene, kind == ExampleKind::So3)?;
    }
    Ok(())
}
