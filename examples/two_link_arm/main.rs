//! The two-link arm of `arm.rs` with the whole command line, as a user's crate runs its own system
//! beside the paper's, so that every command works on it:
//!
//!     cargo run --release --example two_link_arm -- list
//!     cargo run --release --example two_link_arm -- run arm --out recordings
//!     cargo run --release --example two_link_arm -- sweep monte-carlo arm --runs 200
//!     cargo run --release --example two_link_arm -- serve arm --web

mod arm;

fn main() -> std::process::ExitCode {
    match arm::registry() {
        Ok(registry) => synseek::cli::main(registry),
        Err(e) => {
            eprintln!("two_link_arm: {e}");
            std::process::ExitCode::from(2)
        }
    }
}
