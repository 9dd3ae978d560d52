//! The `teleassist` executable: with no arguments the workstation (a desktop window), else the
//! command line (see `cli`).

use std::process::ExitCode;

use teleassist::console::remote::ConnectForm;
use teleassist::console::workstation::Workstation;

fn main() -> ExitCode {
    if std::env::args_os().len() <= 1 {
        return workstation(None);
    }
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.first().is_some_and(|a| a == "--connect") {
        return match ConnectForm::from_args(&args) {
            Ok(form) => workstation(Some(form)),
            Err(e) => {
                eprintln!("teleassist: {e}");
                ExitCode::from(teleassist::cli::USAGE_ERROR)
            }
        };
    }
    let code = teleassist::cli::run(
        std::env::args_os(),
        &mut std::io::stdout().lock(),
        &mut std::io::stderr().lock(),
    );
    ExitCode::from(code)
}

/// Opens the workstation window, on the node `connect` names if any; returns when it is
/// closed.
fn workstation(connect: Option<ConnectForm>) -> ExitCode {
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
