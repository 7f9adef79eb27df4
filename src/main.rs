//! `synseek`: parse, dispatch, print, exit with a code that says what happened
//! (0 completed, 1 I/O or other failure, 2 bad input, 3 a run ended abnormally).

use std::process::ExitCode;

use clap::Parser;
use synseek::app::{self, Outcome};
use synseek::cli::{Cli, Command};
use synseek::error::InputError;

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    match dispatch(cli.command) {
        Ok(code) => code,
        Err(e) => {
            if let Some(input) = e.downcast_ref::<InputError>() {
                eprintln!("synseek: bad input: {input}");
                ExitCode::from(2)
            } else {
                eprintln!("synseek: error: {e:#}");
                ExitCode::from(1)
            }
        }
    }
}

fn dispatch(command: Command) -> anyhow::Result<ExitCode> {
    match command {
        Command::List => {
            print!("{}", app::list()?);
            Ok(ExitCode::SUCCESS)
        }
        Command::Run(args) => {
            let (printed, outcome) = app::run(&args)?;
            print!("{printed}");
            Ok(match outcome {
                Outcome::Completed => ExitCode::SUCCESS,
                Outcome::Abnormal => {
                    eprintln!("synseek: at least one run ended abnormally (see the termination column)");
                    ExitCode::from(3)
                }
            })
        }
        Command::Sweep(command) => {
            print!("{}", synseek::study::sweep(&command)?);
            Ok(ExitCode::SUCCESS)
        }
        Command::Report { out, seeds, readme } => {
            let seeds = synseek::report::parse_seeds(&seeds)?;
            synseek::report::report(&out, &seeds, readme.as_deref())?;
            println!("wrote {}", out.join("REPORT.md").display());
            Ok(ExitCode::SUCCESS)
        }
        Command::Bench { repeats, readme } => {
            let md = synseek::bench::bench(repeats)?;
            if let Some(readme) = readme {
                synseek::report::replace_block(&readme, "<!-- bench:begin (output of synseek bench) -->", "<!-- bench:end -->", &md)?;
            }
            print!("{md}");
            Ok(ExitCode::SUCCESS)
        }
        Command::Inspect { files } => {
            let mut code = ExitCode::SUCCESS;
            for f in files {
                match synseek::record::inspect(&f) {
                    Ok(info) => println!("{}\n{info}", f.display()),
                    Err(e) => {
                        eprintln!("synseek: {} does not decode as a recording: {e:#}", f.display());
                        code = ExitCode::from(1);
                    }
                }
            }
            Ok(code)
        }
    }
}
