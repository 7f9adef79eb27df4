//! The whole command line as a library function, so that a program with systems of its own gets
//! every command for them: `list`, `run`, `serve`, `sweep eps | monte-carlo | noise | merge`,
//! `report`, `export`, `inspect` and `bench`, with the same messages and exit codes as `synseek`
//! itself (0 completed, 1 I/O or other failure, 2 bad input, 3 a run ended abnormally, 130
//! interrupted by a signal). No message is a Rust panic or a backtrace: a panic (a bug) becomes
//! one line and exit code 1.
//!
//! ```no_run
//! use std::process::ExitCode;
//! use synseek::simulation::scenario::Registry;
//!
//! fn main() -> ExitCode {
//!     // The paper's examples; add a user's own with `.with(registration)?`.
//!     synseek::cli::main(Registry::builtin())
//! }
//! ```

mod args;

use std::ffi::OsString;
use std::io::Write as _;
use std::process::ExitCode;

use crate::app::run::Outcome;
use crate::error::InputError;
use crate::simulation::interrupt::{self, Interrupted};
use crate::simulation::scenario::Registry;
use args::{Cli, Command, SweepCommand};

/// The program's `main`: the command line of the process, for the systems of `registry`. Installs
/// the one-line panic message, the Rerun SDK's logger and the signal handler (once per process).
pub fn main(registry: Registry) -> ExitCode {
    let program = program_name(std::env::args_os().next());
    let named = program.clone();
    // One line for a panic, wherever it happens (rayon passes worker panics on to `dispatch`).
    std::panic::set_hook(Box::new(move |info| {
        let what = info.payload().downcast_ref::<&str>().map(|s| s.to_string()).or_else(|| info.payload().downcast_ref::<String>().cloned()).unwrap_or_else(|| "unknown cause".into());
        let at = info.location().map(|l| format!(" at {}:{}", l.file(), l.line())).unwrap_or_default();
        say_err(&format!("{named}: internal error: {what}{at} (this is a bug; please report it with the command that caused it)"));
    }));
    // The Rerun SDK's own warnings (a viewer that went away, dropped data) reach the user on
    // standard error; RUST_LOG chooses how much (default: warnings and errors).
    crate::io::logging::install();
    if let Err(e) = interrupt::install() {
        say_err(&format!("{program}: warning: cannot handle interrupts ({e}); Ctrl-C will stop at once"));
    }
    let code = run(registry, std::env::args_os());
    report_peak_memory();
    ExitCode::from(code)
}

/// `synseek bench` measures its children's peak memory by asking them: a child started with
/// `SYNSEEK_PEAK_MEMORY_FILE=PATH` writes its own high-water resident size (VmHWM, kilobytes)
/// there as it ends. (The `wait4` figure of a child includes the parent's resident size, which
/// the child's address space shares until `exec`.)
fn report_peak_memory() {
    if let Some(path) = std::env::var_os(crate::app::bench::PEAK_MEMORY_FILE) {
        let kb = std::fs::read_to_string("/proc/self/status").ok().and_then(|s| s.lines().find_map(|l| l.strip_prefix("VmHWM:").map(|v| v.trim().trim_end_matches("kB").trim().to_string())));
        if let Some(kb) = kb {
            let _ = std::fs::write(path, kb);
        }
    }
}

/// The program's name: its binary's file name without the folder and extension ("synseek" if
/// there is none).
fn program_name(arg0: Option<OsString>) -> String {
    arg0.as_deref().map(std::path::Path::new).and_then(|p| p.file_stem()).map(|s| s.to_string_lossy().to_string()).filter(|s| !s.is_empty()).unwrap_or_else(|| "synseek".into())
}

/// One command, `args` as a process's (the program's name first), for the systems of
/// `registry`: what [`main`] does after its set-up, callable from a test or a program. Messages go
/// to standard output and standard error, starting with the program's name (the first of
/// `args`); the exit code is returned.
pub fn run<I, T>(registry: Registry, args: I) -> u8
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    use clap::{CommandFactory as _, FromArgMatches as _};
    let args: Vec<OsString> = args.into_iter().map(Into::into).collect();
    let program = program_name(args.first().cloned());
    let registry = registry.named(&program);
    // `--version` and the usage lines say the program's name; a program other than synseek says
    // which synseek it is built on.
    let version = if program == "synseek" { env!("CARGO_PKG_VERSION").to_string() } else { format!("(synseek {})", env!("CARGO_PKG_VERSION")) };
    // clap keeps `&'static str`s: a program's name and version, a few bytes once per call.
    let (name, version): (&'static str, &'static str) = (Box::leak(program.clone().into_boxed_str()), Box::leak(version.into_boxed_str()));
    let parsed = Cli::command().name(name).version(version).try_get_matches_from(args).and_then(|m| Cli::from_arg_matches(&m));
    let cli = match parsed {
        Ok(cli) => cli,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() { 2 } else { 0 };
        }
    };
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| dispatch(&registry, cli.command))) {
        Ok(Ok(code)) => code,
        Ok(Err(e)) => {
            if let Some(input) = e.downcast_ref::<InputError>() {
                say_err(&format!("{program}: bad input: {input}"));
                2
            } else if let Some(stop) = e.downcast_ref::<Interrupted>() {
                say_err(&format!("{program}: {stop}"));
                interrupt::EXIT_CODE
            } else if closed_pipe(&e) {
                // The reader went away (`| head`): end quietly, with the status of a process that
                // SIGPIPE would have ended (128 + 13).
                141
            } else {
                say_err(&format!("{program}: error: {}", crate::error::one_line(&e)));
                1
            }
        }
        Err(_) => 1, // the hook has said what happened
    }
}

/// Whether `e` is a write to standard output whose reader has gone (EPIPE).
fn closed_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| c.downcast_ref::<std::io::Error>().is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe) || c.to_string().contains("os error 32"))
}

/// The markers of the README's block that `bench --readme` replaces.
const BENCH_BEGIN: &str = "<!-- bench:begin (output of synseek bench) -->";
const BENCH_END: &str = "<!-- bench:end -->";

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
fn outcome_code(outcome: Outcome) -> u8 {
    match outcome {
        Outcome::Completed => 0,
        Outcome::Abnormal => {
            say_err("synseek: at least one run ended abnormally (see the termination column)");
            3
        }
    }
}

fn dispatch(registry: &Registry, command: Command) -> anyhow::Result<u8> {
    match command {
        Command::List { json } => {
            say(&if json { crate::app::run::list_json(registry)? } else { crate::app::run::list(registry)? })?;
            Ok(0)
        }
        Command::Run(cmd) => {
            let (printed, outcome) = crate::app::run::run(&cmd.request(registry))?;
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
        Command::Serve(cmd) => Ok(outcome_code(crate::app::serve::serve(&cmd.request(registry)?)?)),
        Command::Sweep(command) => {
            let printed = match command {
                SweepCommand::Eps { scenario, output, factors, seeds: None, lanes } => crate::app::study::sweep_eps(&args::eps_request(registry, &scenario, &output, &factors, lanes)?)?,
                SweepCommand::Eps { scenario, output, factors, seeds: Some(seeds), lanes } => {
                    crate::app::study::sweep_eps_seeds(&args::eps_request(registry, &scenario, &output, &factors, lanes)?, &crate::app::report::parse_seeds(&seeds)?)?
                }
                SweepCommand::MonteCarlo { scenario, output, runs, threads, lanes, shard, start } => {
                    crate::app::study::sweep_monte_carlo(&args::monte_carlo_request(registry, &scenario, &output, runs, threads, lanes, shard.as_deref(), start.as_deref())?)?
                }
                SweepCommand::Grid { scenario, output, vary, seeds, runs, start, threads, lanes, shard } => {
                    crate::app::study::sweep_grid(&args::grid_request(registry, &scenario, &output, &vary, seeds.as_deref(), runs, start.as_deref(), threads, lanes, shard.as_deref())?)?
                }
                SweepCommand::Noise { scenario, output, levels, deltas, runs, kind, hold, lanes } => {
                    crate::app::noise_study::sweep_noise(&args::noise_request(registry, &scenario, &output, &levels, &deltas, runs, &kind, hold, lanes)?)?
                }
                SweepCommand::Merge { files, out } => crate::app::study::sweep_merge(&files, &out)?,
            };
            say(&printed)?;
            Ok(0)
        }
        Command::Report { out, seeds, readme } => {
            let seeds = crate::app::report::parse_seeds(&seeds)?;
            let bar = crate::app::progress::bar(0);
            crate::app::report::report_with(registry, &out, &seeds, readme.as_deref(), &|total| match total {
                Some(n) => bar.set_length(n),
                None => bar.inc(1),
            })?;
            bar.finish_and_clear();
            say(&format!("wrote {}\n", out.join("REPORT.md").display()))?;
            Ok(0)
        }
        Command::Bench { repeats, readme, only } => {
            if repeats == 0 {
                return Err(InputError::new("--repeats", "must be at least 1 (each figure is the fastest of that many runs)").into());
            }
            if let Some(readme) = &readme {
                crate::app::report::check_block(readme, BENCH_BEGIN, BENCH_END)?;
            }
            let md = crate::app::bench::bench(repeats, &only)?;
            if let Some(readme) = readme {
                crate::app::report::replace_block(&readme, BENCH_BEGIN, BENCH_END, &md)?;
            }
            say(&md)?;
            Ok(0)
        }
        Command::Inspect { files, json } => {
            let mut code = 0;
            let mut infos = Vec::new();
            for f in files {
                match crate::io::record::inspect(&f) {
                    Ok(info) if json => infos.push(serde_json::json!({"file": f.display().to_string(), "recording": info})),
                    Ok(info) => say(&format!("{}\n{info}\n", f.display()))?,
                    Err(e) => {
                        say_err(&format!("synseek: {} does not decode as a whole recording: {e:#}", f.display()));
                        code = 1;
                    }
                }
            }
            if json {
                say(&(serde_json::to_string_pretty(&infos)? + "\n"))?;
            }
            Ok(code)
        }
        Command::Export { files, format, out, salvage } => {
            for written in crate::io::export::export_recordings(&files, format, out.as_deref(), salvage)? {
                say(&format!("wrote {}\n", written.display()))?;
            }
            Ok(0)
        }
    }
}
