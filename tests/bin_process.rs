//! The `teleassist` command line as its own process, for the tests that run the node and its
//! consoles as separate processes (a test cannot name another package's binary): the same
//! `cli::run` the `teleassist` executable calls with arguments.

use std::process::ExitCode;

fn main() -> ExitCode {
    ExitCode::from(teleassist::cli::run(
        std::env::args_os(),
        &mut std::io::stdout().lock(),
        &mut std::io::stderr().lock(),
    ))
}
