//! The `teleassist` executable: with no arguments the workstation (a desktop window), with
//! `--connect ENDPOINT …` the workstation on a remote node, else the command line (see `cli`).
//! Built without the `workstation` feature it is the command line alone (headless: a node
//! next to the arm).

use std::process::ExitCode;

#[cfg(feature = "workstation")]
use teleassist::console::remote::ConnectForm;
#[cfg(feature = "workstation")]
use teleassist::console::workstation::Workstation;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.is_empty() || args.first().is_some_and(|a| a == "--connect") {
        return workstation(&args);
    }
    let code = teleassist::cli::run(
        std::env::args_os(),
        &mut std::io::stdout().lock(),
        &mut std::io::stderr().lock(),
    );
    ExitCode::from(code)
}

/// A build without the workstation says so.
#[cfg(not(feature = "workstation"))]
fn workstation(_args: &[String]) -> ExitCode {
    eprintln!(
        "teleassist: this build is headless (without the workstation feature): teleassist serve, run, kin or robot; --help lists them"
    );
    ExitCode::from(teleassist::cli::USAGE_ERROR)
}

/// Opens the workstation window, on the node the arguments name if any; returns when it is
/// closed.
#[cfg(feature = "workstation")]
fn workstation(args: &[String]) -> ExitCode {
    let connect = if args.is_empty() {
        None
    } else {
        match ConnectForm::from_args(args) {
            Ok(form) => Some(form),
            Err(e) => {
                eprintln!("teleassist: {e}");
                return ExitCode::from(teleassist::cli::USAGE_ERROR);
            }
        }
    };
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_inner_size([1280.0, 800.0])
            .with_title("teleassist — RV80 (proxy geometry)"),
        renderer: eframe::Renderer::Wgpu,
        ..Default::default()
    };
    let started = eframe::run_native(
        "teleassist",
        options,
        Box::new(move |cc| match Workstation::from_creation(cc) {
            Ok(mut w) => {
                if let Some(form) = &connect
                    && let Err(e) = w.connect(form)
                {
                    w.say_error(&format!("could not connect to {}: {e}", form.endpoint));
                }
                Ok(Box::new(w) as Box<dyn eframe::App>)
            }
            Err(e) => Err(Box::new(e)),
        }),
    );
    match started {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("teleassist: the workstation could not start: {e}");
            ExitCode::FAILURE
        }
    }
}
