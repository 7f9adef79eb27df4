//! `synseek`: parse, dispatch, print, exit with a code that says what happened: 0 completed,
//! 1 I/O or other failure, 2 bad input, 3 a run ended abnormally, 130 interrupted by a signal.
//! No message is a Rust panic or a backtrace: a panic (a bug) becomes one line and exit code 1.

use std::io::Write as _;
use std::process::ExitCode;

mod cli;

use clap::Parser;
use cli::{Cli, Command, SweepCommand};
use synseek::run::Outcome;
use synseek::error::InputError;
use synseek::interrupt::{self, Interrupted};

fn main() -> ExitCode {
    // One line for a panic, wherever it happens (rayon passes worker panics on to `dispatch`).
    std::panic::set_hook(Box::new(|info| {
        let what = info
            .payload()
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| info.payload().downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown cause".into());
        let at = info.location().map(|l| format!(" at {}:{}", l.file(), l.line())).unwrap_or_default();
        say_err(&format!("synseek: internal error: {what}{at} (this is a bug; please report it with the command that caused it)"));
    }));
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    // The Rerun SDK's own warnings (a viewer that went away, dropped data) reach the user on
    // standard error; RUST_LOG chooses how much (default: warnings and errors).
    synseek::logging::install();
    if let Err(e) = interrupt::install() {
        say_err(&format!("synseek: warning: cannot handle interrupts ({e}); Ctrl-C will stop at once"));
    }
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| dispatch(cli.command))) {
        Ok(Ok(code)) => code,
        Ok(Err(e)) => {
            if let Some(input) = e.downcast_ref::<InputError>() {
                say_err(&format!("synseek: bad input: {input}"));
                ExitCode::from(2)
            } else if let Some(stop) = e.downcast_ref::<Interrupted>() {
                say_err(&format!("synseek: {stop}"));
                ExitCode::from(interrupt::EXIT_CODE)
            } else {
                say_err(&format!("synseek: error: {e:#}"));
                ExitCode::from(1)
            }
        }
        Err(_) => ExitCode::from(1), // the hook has said what happened
    }
}

/// Standard output, as an error rather than a panic if it is closed (`synseek list | head -0`).
fn say(text: &str) -> anyhow::Result<()> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes()).and_then(|_| out.flush()).map_err(|e| anyhow::anyhow!("cannot write to standard output: {e}"))
}

/// Standard error; nothing more can be done if it is closed.
fn say_err(text: &str) {
    let _ = writeln!(std::io::stderr(), "{text}");
}

/// The exit code of a `run` or `serve` whose runs ended with `outcome`.
fn outcome_code(outcome: Outcome) -> ExitCode {
    match outcome {
        Outcome::Completed => ExitCode::SUCCESS,
        Outcome::Abnormal => {
            say_err("synseek: at least one run ended abnormally (see the termination column)");
            ExitCode::from(3)
        }
    }
}

fn dispatch(command: Command) -> anyhow::Result<ExitCode> {
    match command {
        Command::List { json } => {
            say(&if json { synseek::run::list_json()? } else { synseek::run::list()? })?;
            Ok(ExitCode::SUCCESS)
        }
        Command::Run(cmd) => {
            let (printed, outcome) = synseek::run::run(&cmd.request())?;
            if cmd.stdout {
                say_err(printed.trim_end()); // standard output carries the recording
            } else {
                say(&printed)?;
            }
            if interrupt::requested() {
                // The runs stopped where the signal found them; their files are complete.
                return Err(Interrupted("the runs stopped early; the recordings and summaries of what they computed are written".into()).into());
            }
            Ok(outcome_code(outcome))
        }
        // Stopping a server with a signal is its normal end (exit 0, or 3 if a run was abnormal).
        Command::Serve(cmd) => Ok(outcome_code(synseek::serve::serve(&cmd.request())?)),
        Command::Sweep(command) => {
            let printed = match command {
                SweepCommand::Eps { scenario, output, factors, seeds: None } => synseek::study::sweep_eps(&cli::eps_request(&scenario, &output, &factors))?,
                SweepCommand::Eps { scenario, output, factors, seeds: Some(seeds) } => {
                    synseek::study::sweep_eps_seeds(&cli::eps_request(&scenario, &output, &factors), &synseek::report::parse_seeds(&seeds)?)?
                }
                SweepCommand::MonteCarlo { scenario, output, runs, threads, shard } => {
                    synseek::study::sweep_monte_carlo(&cli::monte_carlo_request(&scenario, &output, runs, threads, shard.as_deref())?)?
                }
                SweepCommand::Noise { scenario, output, levels, deltas, runs, kind, hold } => {
                    synseek::noise_study::sweep_noise(&cli::noise_request(&scenario, &output, &levels, &deltas, runs, &kind, hold)?)?
                }
                SweepCommand::Merge { files, out } => synseek::study::sweep_merge(&files, &out)?,
            };
            say(&printed)?;
            Ok(ExitCode::SUCCESS)
        }
        Command::Report { out, seeds, readme } => {
            let seeds = synseek::report::parse_seeds(&seeds)?;
            let bar = synseek::progress::bar(0);
            synseek::report::report_with(&out, &seeds, readme.as_deref(), &|total| match total {
                Some(n) => bar.set_length(n),
                None => bar.inc(1),
            })?;
            bar.finish_and_clear();
            say(&format!("wrote {}\n", out.join("REPORT.md").display()))?;
            Ok(ExitCode::SUCCESS)
        }
        Command::Bench { repeats, readme } => {
            let md = synseek::bench::bench(repeats)?;
            if let Some(readme) = readme {
                synseek::report::replace_block(&readme, "<!-- bench:begin (output of synseek bench) -->", "<!-- bench:end -->", &md)?;
            }
            say(&md)?;
            Ok(ExitCode::SUCCESS)
        }
        Command::Inspect { files, json } => {
            let mut code = ExitCode::SUCCESS;
            let mut infos = Vec::new();
            for f in files {
                match synseek::record::inspect(&f) {
                    Ok(info) if json => infos.push(serde_json::json!({"file": f.display().to_string(), "recording": info})),
                    Ok(info) => say(&format!("{}\n{info}\n", f.display()))?,
                    Err(e) => {
                        say_err(&format!("synseek: {} does not decode as a recording: {e:#}", f.display()));
                        code = ExitCode::from(1);
                    }
                }
            }
            if json {
                say(&(serde_json::to_string_pretty(&infos)? + "\n"))?;
            }
            Ok(code)
        }
        Command::Export { files, format, out } => {
            for f in files {
                let dir = out.clone().unwrap_or_else(|| match f.parent() {
                    Some(p) if !p.as_os_str().is_empty() && f != std::path::Path::new("-") => p.to_path_buf(),
                    _ => ".".into(),
                });
                for written in synseek::export::export_recording(&f, format, &dir)? {
                    say(&format!("wrote {}\n", written.display()))?;
                }
            }
            Ok(ExitCode::SUCCESS)
        }
    }
}
