//! `cargo web build [DIR]` builds the browser version into DIR (default `target/web`), a folder
//! any static server can host; `cargo web serve [--port N]` builds it and serves it on
//! 127.0.0.1 (default port 8080).

use std::process::ExitCode;

use teleassist_tests::web_build::{self, Server};

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage = "usage: cargo web build [DIR] | cargo web serve [--port N] [DIR]";
    let Some((command, rest)) = args.split_first() else {
        eprintln!("{usage}");
        return ExitCode::from(2);
    };
    let command = command.as_str();
    let mut port = 8080;
    let mut dir = web_build::default_out();
    let mut it = rest.iter();
    while let Some(a) = it.next() {
        if a == "--port" {
            let Some(p) = it.next().and_then(|p| p.parse().ok()) else {
                eprintln!("--port needs a number\n{usage}");
                return ExitCode::from(2);
            };
            port = p;
        } else {
            dir = a.into();
        }
    }
    if command != "build" && command != "serve" {
        eprintln!("unknown command {command}\n{usage}");
        return ExitCode::from(2);
    }
    let built = match web_build::build(&dir) {
        Ok(b) => b,
        Err(e) => {
            eprintln!("web: {e}");
            return ExitCode::FAILURE;
        }
    };
    eprintln!(
        "web: built {} (the app's wasm {:.1} MB, {:.1} MB gzipped; the worker's {:.2} MB, {:.2} MB gzipped)",
        built.dir.display(),
        built.wasm_bytes as f64 / 1e6,
        built.wasm_gzip_bytes as f64 / 1e6,
        built.worker_bytes as f64 / 1e6,
        built.worker_gzip_bytes as f64 / 1e6
    );
    if command == "serve" {
        match Server::start(&built.dir, port) {
            Ok(server) => {
                eprintln!("web: serving on {} (Ctrl+C ends)", server.url());
                server.wait();
            }
            Err(e) => {
                eprintln!("web: {e}");
                return ExitCode::FAILURE;
            }
        }
    }
    ExitCode::SUCCESS
}
