//! The `teleassist` executable: the command line (see `cli`).

use std::process::ExitCode;

fn main() -> ExitCode {
    let code = teleassist::cli::run(
        std::env::args_os(),
        &mut std::io::stdout().lock(),
        &mut std::io::stderr().lock(),
    );
    ExitCode::from(code)
}
