//! Building and serving the browser version: the `web` tool (`cargo web build|serve`) and the
//! browser test share this. A build compiles the app's library for wasm32 as a cdylib (profile
//! `web`, for size) and the worker's (profile `web-worker`, for speed), generates their JavaScript
//! bindings with `wasm-bindgen` (installed, at the version the lock file pins, when missing),
//! optimises them with wasm-opt (`optimise`), and copies the page and the worker from
//! `assets/web/`. Serving is a small static server bound to 127.0.0.1 with the right MIME types.

mod optimise;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The workspace's root.
#[must_use]
pub fn workspace_root() -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    root.canonicalize().unwrap_or(root)
}

/// Where `./check` and the browser test put the web build.
#[must_use]
pub fn default_out() -> PathBuf {
    workspace_root().join("target/web")
}

/// Why the web version could not be built or served.
#[derive(Debug, thiserror::Error)]
pub enum WebError {
    /// A tool failed.
    #[error("{0}")]
    Tool(String),
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// What failed.
        source: std::io::Error,
    },
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> WebError + '_ {
    move |source| WebError::Io { path: path.to_owned(), source }
}

fn run(what: &str, command: &mut Command) -> Result<(), WebError> {
    eprintln!("web: {what}");
    let status = command.status().map_err(|e| WebError::Tool(format!("{what}: {e}")))?;
    if status.success() { Ok(()) } else { Err(WebError::Tool(format!("{what}: {status}"))) }
}

fn output(command: &mut Command) -> Option<String> {
    let out = command.output().ok()?;
    out.status.success().then(|| String::from_utf8_lossy(&out.stdout).into_owned())
}

/// The wasm-bindgen version the lock file pins (the CLI must match it exactly).
///
/// # Errors
/// [`WebError`] when the lock file cannot be read or has no wasm-bindgen.
pub fn pinned_wasm_bindgen() -> Result<String, WebError> {
    let lock = workspace_root().join("Cargo.lock");
    let text = std::fs::read_to_string(&lock).map_err(io(&lock))?;
    let mut lines = text.lines();
    while let Some(line) = lines.next() {
        if line == "name = \"wasm-bindgen\""
            && let Some(v) = lines.next().and_then(|l| l.strip_prefix("version = \""))
        {
            return Ok(v.trim_end_matches('"').to_owned());
        }
    }
    Err(WebError::Tool("Cargo.lock pins no wasm-bindgen".into()))
}

/// Installs what the build needs where it is missing: the wasm32 target, wasm-bindgen-cli.
///
/// # Errors
/// [`WebError`] when rustup or cargo fail.
pub fn ensure_tools() -> Result<(), WebError> {
    let targets = output(Command::new("rustup").args(["target", "list", "--installed"]));
    if !targets.is_some_and(|t| t.lines().any(|l| l.trim() == "wasm32-unknown-unknown")) {
        run(
            "adding the wasm32-unknown-unknown target",
            Command::new("rustup").args(["target", "add", "wasm32-unknown-unknown"]),
        )?;
    }
    let version = pinned_wasm_bindgen()?;
    let have = output(Command::new(wasm_bindgen()).arg("--version"));
    if have.is_none_or(|h| h.split_whitespace().nth(1) != Some(version.as_str())) {
        // Without --locked: one of the CLI's pinned dependencies is no longer on crates.io.
        // Without its default features: they are the test runner's TLS, a long C build.
        // --force: a copy cargo remembers installing may be gone.
        run(
            &format!("installing wasm-bindgen-cli {version} (a few minutes, once)"),
            Command::new(cargo()).args([
                "install",
                "wasm-bindgen-cli",
                "--version",
                &version,
                "--no-default-features",
                "--force",
            ]),
        )?;
    }
    Ok(())
}

/// The wasm-bindgen CLI: on PATH, else where `cargo install` puts it.
fn wasm_bindgen() -> PathBuf {
    let on_path = Command::new("wasm-bindgen").arg("--version").output().is_ok();
    let installed = std::env::var_os("CARGO_HOME")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cargo")))
        .map(|home| home.join("bin/wasm-bindgen"));
    match installed {
        Some(path) if !on_path && path.exists() => path,
        _ => PathBuf::from("wasm-bindgen"),
    }
}

fn cargo() -> String {
    std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_owned())
}

/// What a build made, and its sizes.
#[derive(Debug, Clone)]
pub struct Built {
    /// The folder: `index.html`, `worker.js`, `pkg/` (the app's module and the worker's).
    pub dir: PathBuf,
    /// The wasm module's size, bytes.
    pub wasm_bytes: u64,
    /// Its size gzipped (as a server would send it), bytes.
    pub wasm_gzip_bytes: u64,
    /// The worker's own module's size, bytes.
    pub worker_bytes: u64,
    /// Its size gzipped, bytes.
    pub worker_gzip_bytes: u64,
}

/// Builds the browser version into `out`.
///
/// # Errors
/// [`WebError`] when a tool or a file fails.
pub fn build(out: &Path) -> Result<Built, WebError> {
    ensure_tools()?;
    optimise::ensure_wasm_opt()?;
    let pkg = out.join("pkg");
    std::fs::create_dir_all(&pkg).map_err(io(&pkg))?;
    let (wasm_bytes, wasm_gzip_bytes) = module(&pkg, PAGE, "the app")?;
    let (worker_bytes, worker_gzip_bytes) = module(&pkg, WORKER, "the worker")?;
    let root = workspace_root();
    for name in ["index.html", "worker.js"] {
        let from = root.join("assets/web").join(name);
        std::fs::copy(&from, out.join(name)).map_err(io(&from))?;
    }
    Ok(Built { dir: out.to_owned(), wasm_bytes, wasm_gzip_bytes, worker_bytes, worker_gzip_bytes })
}

/// How a module is built: its crate, its cargo profile, its wasm-opt level.
#[derive(Clone, Copy)]
struct ModuleBuild {
    package: &'static str,
    profile: &'static str,
    level: &'static str,
}

/// The page: as small as it goes (its time is the browser's WebGL's, not its code's).
const PAGE: ModuleBuild = ModuleBuild { package: "teleassist", profile: "web", level: "-Oz" };
/// The controller's worker: as fast as it goes (its tick is the real-time loop).
const WORKER: ModuleBuild =
    ModuleBuild { package: "teleassist-worker", profile: "web-worker", level: "-O3" };

/// Compiles a module's crate for wasm32, generates its bindings into `pkg`, optimises it with
/// wasm-opt, and returns the module's size and its size gzipped, bytes.
fn module(pkg: &Path, build: ModuleBuild, what: &str) -> Result<(u64, u64), WebError> {
    let ModuleBuild { package, profile, level } = build;
    let root = workspace_root();
    run(
        &format!("compiling {what} for wasm32 (profile {profile})"),
        Command::new(cargo()).current_dir(&root).args([
            "rustc",
            "--locked",
            "-p",
            package,
            "--lib",
            "--crate-type",
            "cdylib",
            "--target",
            "wasm32-unknown-unknown",
            "--profile",
            profile,
        ]),
    )?;
    let target_dir =
        std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| root.join("target"), PathBuf::from);
    let stem = package.replace('-', "_");
    let wasm = target_dir.join(format!("wasm32-unknown-unknown/{profile}/{stem}.wasm"));
    run(
        &format!("generating the JavaScript bindings of {what} (wasm-bindgen)"),
        Command::new(wasm_bindgen())
            .args(["--target", "web", "--no-typescript", "--out-dir"])
            .arg(pkg)
            .arg(&wasm),
    )?;
    let module = pkg.join(format!("{stem}_bg.wasm"));
    optimise::optimise(&module, level, what)?;
    let bytes = std::fs::read(&module).map_err(io(&module))?;
    let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
    gz.write_all(&bytes).map_err(io(&module))?;
    let gzipped = gz.finish().map_err(io(&module))?;
    Ok((bytes.len() as u64, gzipped.len() as u64))
}

/// The MIME type of a served file.
#[must_use]
pub fn mime(path: &Path) -> &'static str {
    match path.extension().and_then(|e| e.to_str()) {
        Some("html") => "text/html; charset=utf-8",
        Some("js") => "text/javascript; charset=utf-8",
        Some("wasm") => "application/wasm",
        Some("json") => "application/json",
        Some("png") => "image/png",
        Some("css") => "text/css; charset=utf-8",
        _ => "application/octet-stream",
    }
}

/// A static server of `dir` on 127.0.0.1.
pub struct Server {
    server: std::sync::Arc<tiny_http::Server>,
    /// Its port.
    pub port: u16,
}

impl Server {
    /// Binds 127.0.0.1:`port` (0: any free port) and serves `dir` from a thread.
    ///
    /// # Errors
    /// [`WebError`] when the port cannot be bound.
    pub fn start(dir: &Path, port: u16) -> Result<Self, WebError> {
        let server = tiny_http::Server::http(("127.0.0.1", port))
            .map_err(|e| WebError::Tool(format!("127.0.0.1:{port}: {e}")))?;
        let port = server.server_addr().to_ip().map_or(port, |a| a.port());
        let server = std::sync::Arc::new(server);
        let serving = std::sync::Arc::clone(&server);
        let dir = dir.to_owned();
        std::thread::spawn(move || {
            for request in serving.incoming_requests() {
                let _ = answer(&dir, request);
            }
        });
        Ok(Self { server, port })
    }

    /// The page's address.
    #[must_use]
    pub fn url(&self) -> String {
        format!("http://127.0.0.1:{}/", self.port)
    }

    /// Serves until the process ends.
    pub fn wait(self) {
        loop {
            std::thread::park();
        }
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        self.server.unblock();
    }
}

fn answer(dir: &Path, request: tiny_http::Request) -> std::io::Result<()> {
    let url = request.url().split(['?', '#']).next().unwrap_or("/").to_owned();
    let relative = url.trim_start_matches('/');
    let relative = if relative.is_empty() { "index.html" } else { relative };
    // Only plain names under the folder: no `..`, no absolute paths.
    let safe =
        Path::new(relative).components().all(|c| matches!(c, std::path::Component::Normal(_)));
    let path = dir.join(relative);
    match std::fs::read(&path).ok().filter(|_| safe) {
        Some(bytes) => {
            let header = tiny_http::Header::from_bytes("Content-Type", mime(&path))
                .map_err(|()| std::io::Error::other("header"))?;
            let no_cache = tiny_http::Header::from_bytes("Cache-Control", "no-cache")
                .map_err(|()| std::io::Error::other("header"))?;
            request.respond(
                tiny_http::Response::from_data(bytes).with_header(header).with_header(no_cache),
            )
        }
        None => {
            request.respond(tiny_http::Response::from_string("not found").with_status_code(404))
        }
    }
}
