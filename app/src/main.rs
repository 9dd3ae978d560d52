//! The `teleassist` executable: with no arguments the workstation (a desktop window), else the
//! command line (see `cli`).

use std::process::ExitCode;

use teleassist::console::workstation::Workstation;

fn main() -> ExitCode {
    if std::env::args_os().len() <= 1 {
        return workstation();
    }
    let code = teleassist::cli::run(
        std::env::args_os(),
        &mut std::io::stdout().lock(),
        &mut std::io::stderr().lock(),
    );
    ExitCode::from(code)
}

/// Opens the workstation window; returns when it is closed.
fn workstation() -> ExitCode {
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
        Box::new(|cc| match Workstation::from_creation(cc) {
            Ok(w) => Ok(Box::new(w) as Box<dyn eframe::App>),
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
