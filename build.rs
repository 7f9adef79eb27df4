//! Link step of the command line's binary only: its debug sections (synseek's line tables, for
//! panics' backtraces and profiles, and the standard library's) compressed with zlib by the
//! linker, which the standard library's backtraces, gdb, perf and valgrind read as they are.
//! They were 46 of the binary's 122 MB; the code and data are untouched, and the dependencies'
//! artifacts are not affected (a link argument of `bin` targets, not a compiler flag).

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    // GNU ld, gold and lld take the flag; other platforms' linkers (ld64, link.exe) do not.
    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("linux") {
        println!("cargo:rustc-link-arg-bins=-Wl,--compress-debug-sections=zlib");
    }
}
