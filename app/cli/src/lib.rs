//! The command line, over the GUI-free core (crate `teleassist-core`): `teleassist run` (a
//! command script in simulated time), `teleassist kin fk|ik` (kinematics as JSON),
//! `teleassist robot urdf|meshes`, `teleassist serve` (the controller node) and `teleassist
//! cell-keys` (a cell's security). The renderer (`run --snapshot`, `robot meshes`) comes with
//! the `render` feature. [`run`] takes the arguments and the output streams, so that the tests
//! drive it in-process.

mod arm;
mod cell_keys;
mod kin;
mod pose_json;
mod remote_run;
mod run;
mod serve;
mod snapshot;

use std::ffi::OsString;
use std::io::Write;
use std::path::PathBuf;

#[cfg(feature = "render")]
use anyhow::Context as _;
use clap::{Parser, Subcommand};

use teleassist_core::{cell, control, interpreter, memory, robot};

use crate::robot::urdf;

pub use arm::{NamedArm, load_model};
pub use pose_json::PoseJson;

/// teleassist: assisted teleoperation of a six-axis manipulator (the shipped RV80, or an arm of
/// your own from its URDF).
#[derive(Debug, Parser)]
#[command(name = "teleassist", version, about, long_about = None)]
struct Cli {
    /// The arm: a robot data file (.toml, like assets/rv80.toml) or a URDF (.urdf). Default: the
    /// shipped RV80.
    #[arg(long, global = true, value_name = "FILE")]
    robot: Option<PathBuf>,
    /// A folder that holds the packages a URDF's `package://` paths name, or is one
    /// (repeatable; searched before ROS_PACKAGE_PATH and the URDF's own folder and those above).
    #[arg(long, global = true, value_name = "DIR")]
    package_path: Vec<PathBuf>,
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Kinematics of the arm, as JSON on stdout (millimetres and degrees).
    Kin {
        #[command(subcommand)]
        which: kin::Kin,
    },
    /// Run a command script against the simulated arm, in simulated time (or against a
    /// controller node with --connect, in real time).
    Run(run::RunArgs),
    /// Run the controller and the arm (simulated for now) as a node on the network, headless,
    /// in real time: consoles connect to it (`--connect`).
    Serve(serve::ServeArgs),
    /// Make a cell's security: its authority, the node's and each user's certificate and
    /// password, and the node's and each console's Zenoh configuration.
    CellKeys(cell_keys::CellKeysArgs),
    /// The arm model itself.
    Robot {
        #[command(subcommand)]
        which: RobotCommand,
    },
}

#[derive(Debug, Subcommand)]
enum RobotCommand {
    /// Print the URDF generated from the robot data (this is how assets/rv80.urdf is made).
    Urdf,
    /// Write the link meshes generated from the robot data as OBJ files (this is how
    /// assets/meshes/ is made).
    Meshes {
        /// The folder to write them to.
        #[arg(default_value = "assets/meshes")]
        folder: PathBuf,
    },
    /// Print, as JSON, which pairs of the arm's bodies the controller checks against each
    /// other, from the joint ranges sampled (this is how assets/rv80_self_collision.json is
    /// made).
    SelfCollision {
        /// Poses sampled over the joint ranges.
        #[arg(long, default_value_t = teleassist_core::cell::proximity::SAMPLES)]
        samples: u32,
        /// The sampling's seed.
        #[arg(long, default_value_t = teleassist_core::cell::proximity::SEED)]
        seed: u64,
    },
}

/// Exit code of a usage error (bad arguments).
pub const USAGE_ERROR: u8 = 2;
/// Exit code of a failure (unreachable target, unreadable file, a failing script).
pub const FAILURE: u8 = 1;

/// Runs the command line with `args` (the program name first); returns the exit code.
pub fn run(
    args: impl IntoIterator<Item = OsString>,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> u8 {
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() { USAGE_ERROR } else { 0 };
            let text = e.render().to_string();
            let _ = if e.use_stderr() { write!(err, "{text}") } else { write!(out, "{text}") };
            return code;
        }
    };
    match execute(&cli, out, err) {
        Ok(code) => code,
        Err(failure) => {
            let _ = writeln!(err, "teleassist: {failure:#}");
            failure.downcast_ref::<UsageError>().map_or(FAILURE, |_| USAGE_ERROR)
        }
    }
}

/// A mistake in the arguments found after parsing (e.g. an unreadable robot file).
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
struct UsageError(String);

fn execute(cli: &Cli, out: &mut dyn Write, err: &mut dyn Write) -> anyhow::Result<u8> {
    let arm = NamedArm::load(cli.robot.as_deref(), &cli.package_path)?;
    // The commands that guard the arm take the shapes its URDF gives.
    let guards = matches!(
        cli.command,
        Command::Run(_)
            | Command::Serve(_)
            | Command::Robot { which: RobotCommand::SelfCollision { .. } }
    );
    let arm = if guards { arm.guarded()? } else { arm };
    let model = &arm.model;
    match &cli.command {
        Command::Run(args) => run::run(args, &arm, out, err),
        Command::Serve(args) => serve::run(args, model, arm.urdf.clone(), err),
        Command::CellKeys(args) => cell_keys::run(args, out),
        Command::Kin { which } => kin::run(which, model, out),
        Command::Robot { which: RobotCommand::Urdf } => {
            write!(out, "{}", urdf::to_urdf(model))?;
            Ok(0)
        }
        Command::Robot { which: RobotCommand::SelfCollision { samples, seed } } => {
            let floor = teleassist_core::cell::CellModel::floor_only();
            let monitor = teleassist_core::cell::Monitor::new(model, &floor);
            let matrix = monitor.sample_self_collision(model, *samples, *seed);
            writeln!(out, "{}", serde_json::to_string_pretty(&matrix)?)?;
            Ok(0)
        }
        #[cfg(not(feature = "render"))]
        Command::Robot { which: RobotCommand::Meshes { .. } } => {
            Err(UsageError(snapshot::NO_RENDERER.to_owned()).into())
        }
        #[cfg(feature = "render")]
        Command::Robot { which: RobotCommand::Meshes { folder } } => {
            std::fs::create_dir_all(folder)
                .with_context(|| format!("cannot create {}", folder.display()))?;
            for (name, text) in teleassist_view::arm_meshes::generate_obj(model) {
                let path = folder.join(name);
                std::fs::write(&path, text)
                    .with_context(|| format!("cannot write {}", path.display()))?;
                writeln!(out, "{}", path.display())?;
            }
            Ok(0)
        }
    }
}

/// Parses a finite number (clap's own f64 parser takes "nan" and "inf").
fn finite(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(format!("{text} is not a finite number")),
        Err(_) => Err(format!("{text} is not a number")),
    }
}
