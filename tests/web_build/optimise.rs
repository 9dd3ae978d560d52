//! Shrinking the wasm modules after wasm-bindgen with Binaryen's `wasm-opt`: the `binaryen`
//! package of the npm registry (the optimiser compiled to wasm, run by Node), installed at the
//! pinned version under the target folder when missing. The browser module comes out a quarter
//! smaller, gzipped; BENCHMARKS.md has the numbers and the choice of levels.

use std::path::{Path, PathBuf};
use std::process::Command;

use super::{WebError, output, run, workspace_root};

/// The binaryen release, pinned so that every build optimises alike.
pub const BINARYEN_VERSION: &str = "132.0.0";

/// The WebAssembly features rustc's wasm32-unknown-unknown emits (Rust 1.82 on): wasm-opt
/// refuses a module that uses a feature it was not told of.
const FEATURES: [&str; 6] = [
    "--enable-bulk-memory",
    "--enable-nontrapping-float-to-int",
    "--enable-sign-ext",
    "--enable-mutable-globals",
    "--enable-reference-types",
    "--enable-multivalue",
];

/// Where the npm package is installed: beside the build's other outputs.
fn prefix() -> PathBuf {
    let target_dir = std::env::var_os("CARGO_TARGET_DIR")
        .map_or_else(|| workspace_root().join("target"), PathBuf::from);
    target_dir.join("tools/binaryen")
}

fn wasm_opt() -> PathBuf {
    prefix().join("node_modules/.bin/wasm-opt")
}

/// Installs `wasm-opt` from the npm registry where it is missing or another version.
///
/// # Errors
/// [`WebError::Tool`] when Node or npm are missing or the install fails.
pub fn ensure_wasm_opt() -> Result<(), WebError> {
    let major = BINARYEN_VERSION.split('.').next().unwrap_or(BINARYEN_VERSION);
    let have = output(Command::new(wasm_opt()).arg("--version"));
    if have.is_some_and(|h| h.contains(&format!("version {major} "))) {
        return Ok(());
    }
    if output(Command::new("npm").arg("--version")).is_none() {
        return Err(WebError::Tool(
            "the web build runs wasm-opt from npm's binaryen package: install Node.js and npm \
             (bash .ci/setup does)"
                .into(),
        ));
    }
    run(
        &format!("installing wasm-opt (npm: binaryen {BINARYEN_VERSION}, once)"),
        Command::new("npm")
            .args(["install", "--no-audit", "--no-fund", "--prefix"])
            .arg(prefix())
            .arg(format!("binaryen@{BINARYEN_VERSION}")),
    )
}

/// Optimises `module` in place at `level` (`-Oz`, `-Os`, …).
///
/// # Errors
/// [`WebError::Tool`] when wasm-opt fails.
pub fn optimise(module: &Path, level: &str, what: &str) -> Result<(), WebError> {
    let optimised = module.with_extension("opt.wasm");
    let ran = run(
        &format!("optimising {what} (wasm-opt {level})"),
        Command::new(wasm_opt()).arg(level).args(FEATURES).arg(module).arg("-o").arg(&optimised),
    );
    if ran.is_err() {
        // Nothing half-written is left in the folder that is served.
        let _ = std::fs::remove_file(&optimised);
    }
    ran?;
    std::fs::rename(&optimised, module).map_err(super::io(module))
}
