//! synseek's integration tests, one crate (one link of rerun) with a module per concern.

mod arm;
mod cli;
mod custom;
mod escape;
mod examples;
mod export;
mod faults;
mod golden;
mod grid;
mod hostile;
mod lanes;
mod live;
mod load;
mod noise;
mod outputs;
mod pipes;
mod properties;
mod recording;
mod refusals;
mod registry;
mod s3;
mod server;
mod server_guard;
mod server_studies;
mod settings;
mod studies;
mod vehicles;
mod web;

use synseek::simulation::scenario::{self, Prepared};

/// The binary the command-line tests run: this build's, or the one named by
/// `SYNSEEK_TEST_BIN` (an older build, to show that a test fails on it).
pub fn bin() -> String {
    std::env::var("SYNSEEK_TEST_BIN").unwrap_or_else(|_| env!("CARGO_BIN_EXE_synseek").to_string())
}

/// `synseek ARGS` run in `cwd` to its end.
pub fn synseek_in(args: &[&str], cwd: &std::path::Path) -> std::process::Output {
    std::process::Command::new(bin()).args(args).current_dir(cwd).output().expect("synseek runs")
}

/// A shell command run in `cwd` with `$SYNSEEK` naming the binary under test.
pub fn shell_in(script: &str, cwd: &std::path::Path) -> std::process::Output {
    std::process::Command::new("bash").args(["-c", script]).env("SYNSEEK", bin()).current_dir(cwd).output().expect("bash runs")
}

/// Standard error as text.
pub fn stderr_of(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).to_string()
}

/// The names in `dir`, sorted (empty if it does not exist).
pub fn names_in(dir: &std::path::Path) -> Vec<String> {
    let Ok(entries) = std::fs::read_dir(dir) else { return Vec::new() };
    let mut v: Vec<String> = entries.map(|e| e.unwrap().file_name().to_string_lossy().to_string()).collect();
    v.sort();
    v
}

/// A process id that no process has.
pub fn dead_pid() -> u32 {
    (4_000_000u32..).find(|pid| !std::path::Path::new(&format!("/proc/{pid}")).exists()).unwrap()
}

/// Starts `synseek serve ARGS --out DIR` (a new temporary folder) and reads its standard output
/// until its runs are done; returns the running server, what it said, and the folder.
pub fn serve_until_done(args: &[&str]) -> (std::process::Child, String, tempfile::TempDir) {
    use std::io::BufRead as _;
    let out = tempfile::tempdir().unwrap();
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_synseek"))
        .arg("serve")
        .args(args)
        .arg("--out")
        .arg(out.path())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut lines = std::io::BufReader::new(child.stdout.take().unwrap()).lines();
    let mut said = String::new();
    while !said.contains("all runs done") {
        match lines.next() {
            Some(line) => said += &(line.unwrap() + "\n"),
            None => panic!("serve stopped: {said}"),
        }
    }
    // Keeps reading, so that a server that says more never blocks on a full pipe.
    std::thread::spawn(move || for _ in lines {});
    (child, said, out)
}

/// A free loopback port (free when asked; a test binds it soon after).
pub fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0").unwrap().local_addr().unwrap().port()
}

/// Stops a child with SIGINT and waits for it (at most a minute): its exit code and standard error.
pub fn interrupt_and_wait(mut child: std::process::Child) -> (Option<i32>, String) {
    use std::io::Read as _;
    assert!(std::process::Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap().success());
    let start = std::time::Instant::now();
    loop {
        if let Some(s) = child.try_wait().unwrap() {
            let mut err = String::new();
            if let Some(mut e) = child.stderr.take() {
                e.read_to_string(&mut err).unwrap();
            }
            return (s.code(), err);
        }
        assert!(start.elapsed() < std::time::Duration::from_secs(60), "the child did not stop");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
}

/// A built-in scenario with `--set` overrides, checked and ready to run.
pub fn prepared(name: &str, sets: &[&str]) -> Prepared {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    scenario::prepare(scenario::load(Some(name), None, &sets).expect("loads")).expect("valid")
}
