//! The `teleassist` executable: with no arguments the workstation (a desktop window), with
//! `--robot FILE` alone the workstation on that arm, with `--connect ENDPOINT …` the workstation
//! on a remote node, else the command line (see `cli`).
//! Built without the `workstation` feature it is the command line alone (headless: a node
//! next to the arm).

use std::path::PathBuf;
use std::process::ExitCode;

#[cfg(feature = "workstation")]
use teleassist::cli::NamedArm;
#[cfg(feature = "workstation")]
use teleassist::console::remote::ConnectForm;
#[cfg(feature = "workstation")]
use teleassist::console::workstation::Workstation;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.is_empty() || args.first().is_some_and(|a| a == "--connect") {
        return workstation(None, &args);
    }
    if let Some(arm) = ArmArgs::parse(&args) {
        return workstation(Some(&arm), &[]);
    }
    let code = teleassist::cli::run(
        std::env::args_os(),
        &mut std::io::stdout().lock(),
        &mut std::io::stderr().lock(),
    );
    ExitCode::from(code)
}

/// `--robot FILE` and `--package-path DIR`s alone: the workstation on that arm (a headless build
/// says it has none).
#[cfg_attr(not(feature = "workstation"), allow(dead_code))]
struct ArmArgs {
    robot: PathBuf,
    package_paths: Vec<PathBuf>,
}

impl ArmArgs {
    /// The arguments, when they are `--robot FILE` and `--package-path DIR`s only (in any
    /// order; `--flag=value` too).
    fn parse(args: &[String]) -> Option<Self> {
        let mut robot = None;
        let mut package_paths = Vec::new();
        let mut words = args.iter().flat_map(|a| match a.split_once('=') {
            Some((flag, value)) if flag.starts_with("--") => vec![flag, value],
            _ => vec![a.as_str()],
        });
        while let Some(flag) = words.next() {
            let value = PathBuf::from(words.next()?);
            match flag {
                "--robot" if robot.is_none() => robot = Some(value),
                "--package-path" => package_paths.push(value),
                _ => return None,
            }
        }
        Some(Self { robot: robot?, package_paths })
    }
}

/// A build without the workstation says so.
#[cfg(not(feature = "workstation"))]
fn workstation(_arm: Option<&ArmArgs>, _args: &[String]) -> ExitCode {
    eprintln!(
        "teleassist: this build is headless (without the workstation feature): teleassist serve, run, kin or robot; --help lists them"
    );
    ExitCode::from(teleassist::cli::USAGE_ERROR)
}

/// Opens the workstation window, on the arm `arm` names (else the shipped one), on the node the
/// arguments name if any; returns when it is closed.
#[cfg(feature = "workstation")]
fn workstation(arm: Option<&ArmArgs>, args: &[String]) -> ExitCode {
    let loaded = match arm {
        Some(a) => NamedArm::load(Some(&a.robot), &a.package_paths).and_then(NamedArm::guarded),
        None => NamedArm::load(None, &[]),
    };
    let told = arm.is_some();
    let (model, meshes, looks) = match loaded.and_then(|arm| {
        let (meshes, looks) = arm.meshes()?;
        Ok((arm.model, meshes, looks))
    }) {
        Ok(loaded) => loaded,
        Err(e) => {
            eprintln!("teleassist: {e}");
            return ExitCode::from(teleassist::cli::USAGE_ERROR);
        }
    };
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
    let guards = teleassist::cell::body::guarded_with(&model);
    let solved = teleassist::robot::IkSolver::new(&model).method().words();
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_inner_size([1280.0, 800.0])
            .with_title(format!("teleassist — {}", model.name)),
        renderer: eframe::Renderer::Wgpu,
        ..Default::default()
    };
    let started = eframe::run_native(
        "teleassist",
        options,
        Box::new(move |cc| match Workstation::from_creation_for(cc, model, meshes) {
            Ok(mut w) => {
                if told {
                    w.say(&format!("the arm is drawn with {looks}"));
                    w.say(&format!("the cell guards it with {guards}"));
                    w.say(&format!("its inverse kinematics: {solved}"));
                }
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
