//! `synseek`: the command line over the paper's five examples (see `synseek::cli`).

use std::process::ExitCode;

fn main() -> ExitCode {
    synseek::cli::main(synseek::simulation::scenario::Registry::builtin())
}
