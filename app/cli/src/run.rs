//! `teleassist run SCRIPT [--memory FILE] [--json] [--trace CSV] [--snapshot PNG [--view V]
//! [--size WxH]]`: a command script against the simulated arm, run by the script engine on the
//! stepped controller's simulated time. The console's answers go to stdout (to stderr with `--json`,
//! whose final state is then alone on stdout); a failing line stops the script with its number on
//! stderr and exit code 1; `--trace` writes every strategy tick as CSV; `--snapshot` renders the
//! 3D view at the end (also after a failing line, to show where the arm stopped).

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::Args;

use super::PoseJson;
use crate::control::execution::SimulatedArm;
use crate::control::runtime::{
    Controller, ControllerConfig, ControllerPort, SteppedController, TraceSample,
};
use crate::interpreter::script::{self, ScriptOutput, ScriptRun, SimulatedTime};
use crate::interpreter::{Session, Waiting};
use crate::memory::angles::Angles1;
use crate::memory::{SpaceMemory, file};

/// The header of `--trace`.
pub const TRACE_HEADER: &str = "time_s,q1_deg,q2_deg,q3_deg,q4_deg,q5_deg,q6_deg,tool_x_mm,tool_y_mm,tool_z_mm,psi_deg,theta_deg,phi_deg,qw,qx,qy,qz";

#[derive(Debug, Args)]
pub(super) struct RunArgs {
    /// The command script: one command a line.
    pub(super) script: PathBuf,
    /// Start from this memory of space instead of the characteristic elements alone.
    #[arg(long, value_name = "FILE")]
    pub(super) memory: Option<PathBuf>,
    /// Print the final state as JSON, alone on stdout (the answers go to stderr).
    #[arg(long)]
    pub(super) json: bool,
    /// Write time, joints, OT point and attitude at every strategy tick to this CSV file.
    #[arg(long, value_name = "CSV")]
    pub(super) trace: Option<PathBuf>,
    /// Render the 3D view at the end of the script to this PNG file.
    #[arg(long, value_name = "PNG")]
    pub(super) snapshot: Option<PathBuf>,
    /// The snapshot's view: iso, front, side or top.
    #[arg(long, default_value = "iso", value_parser = parse_view)]
    pub(super) view: String,
    /// The snapshot's size, WIDTHxHEIGHT in pixels.
    #[arg(long, default_value = "1280x720", value_parser = parse_size)]
    pub(super) size: (u32, u32),
    /// Run the script against a controller node at this endpoint (real time), instead of the
    /// simulated arm in simulated time.
    #[command(flatten)]
    pub(super) remote: super::remote_run::RemoteArgs,
}

/// The snapshot's views (the renderer's `View::parse` reads them).
const VIEWS: [&str; 4] = ["iso", "front", "side", "top"];

fn parse_view(text: &str) -> Result<String, String> {
    if VIEWS.iter().any(|v| v.eq_ignore_ascii_case(text)) {
        Ok(text.to_ascii_lowercase())
    } else {
        Err(format!("{text} is not a view (iso, front, side or top)"))
    }
}

fn parse_size(text: &str) -> Result<(u32, u32), String> {
    let bad = || format!("{text} is not a size like 1280x720");
    let (w, h) = text.split_once(['x', 'X']).ok_or_else(bad)?;
    let (w, h): (u32, u32) = (w.parse().map_err(|_| bad())?, h.parse().map_err(|_| bad())?);
    if (16..=8192).contains(&w) && (16..=8192).contains(&h) {
        Ok((w, h))
    } else {
        Err(format!("{text}: each side must be 16 to 8192 pixels"))
    }
}

/// A failure of the script itself: its line, for the message.
#[derive(Debug, thiserror::Error)]
#[error("{script}:{line}: {message}")]
struct ScriptError {
    script: String,
    line: usize,
    message: String,
}

pub(super) fn run(
    args: &RunArgs,
    arm: &super::NamedArm,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> anyhow::Result<u8> {
    let model = &arm.model;
    let text = std::fs::read_to_string(&args.script)
        .map_err(|e| super::UsageError(format!("cannot read {}: {e}", args.script.display())))?;
    if !args.remote.connect.is_empty() {
        return super::remote_run::run(args, &text, model, out, err);
    }
    let memory = match &args.memory {
        Some(path) => file::load(path).map_err(|e| super::UsageError(format!("--memory: {e}")))?,
        None => SpaceMemory::new(model.gripper_centre_in_ra * 1e3),
    };
    if let Some(warning) = memory.other_arm_warning(model) {
        writeln!(err, "teleassist: --memory: {warning}")?;
    }
    let simulated = SimulatedArm::new(model, model.home);
    let controller = Controller::new(model.clone(), ControllerConfig::default(), simulated)?;
    let stepped =
        SteppedController::new(controller, args.trace.is_some() || args.snapshot.is_some());
    let mut session = Session::new(model.clone(), memory, stepped, Waiting::Script);
    let answers: &mut dyn Write = if args.json { err } else { out };
    let mut run = ScriptRun::new(&args.script.display().to_string(), &text);
    let mut written = Ok(());
    let result = script::run_script(&mut run, &mut session, &mut SimulatedTime, &mut |o| {
        if written.is_ok() {
            written = match o {
                ScriptOutput::Line(_, line) => writeln!(answers, "> {}", line.trim_end()),
                ScriptOutput::Answer(a) => writeln!(answers, "{a}"),
            };
        }
    });
    written?;
    let failure = result.err().map(|f| ScriptError {
        script: args.script.display().to_string(),
        line: f.line,
        message: f.message,
    });
    if let Some(path) = &args.trace {
        write_trace(path, session.port().trace())?;
    }
    if let Some(path) = &args.snapshot {
        super::snapshot::snapshot(&mut session, arm, args, path, answers)?;
    }
    if let Some(f) = failure {
        return Err(f.into());
    }
    if args.json {
        let s = session.port().latest();
        let tool =
            session.memory().active_tool_mm().unwrap_or(model.gripper_centre_in_ra * 1e3) / 1e3;
        let json = PoseJson::new(model, &s.joints, &tool, Some(s.time_secs));
        writeln!(out, "{}", serde_json::to_string(&json)?)?;
    }
    Ok(0)
}

/// One row of the trace (without its line end).
pub(super) fn trace_row(s: &TraceSample) -> String {
    let a = Angles1::from_rotation(&s.rotation);
    let q = s.rotation.coords;
    let mut row: Vec<String> = vec![format!("{:.3}", s.time_secs)];
    row.extend(s.joints.iter().map(|v| format!("{:.6}", v.to_degrees())));
    row.extend(s.tool.coords.iter().map(|v| format!("{:.4}", v * 1e3)));
    row.extend([a.psi, a.theta, a.phi].iter().map(|v| format!("{:.6}", v.to_degrees())));
    row.extend([q.w, q.x, q.y, q.z].iter().map(|v| format!("{v:.9}")));
    row.join(",")
}

fn write_trace(path: &Path, samples: &[TraceSample]) -> anyhow::Result<()> {
    let mut text = String::with_capacity(samples.len() * 160);
    text.push_str(TRACE_HEADER);
    text.push('\n');
    for s in samples {
        text.push_str(&trace_row(s));
        text.push('\n');
    }
    std::fs::write(path, text)
        .with_context(|| format!("cannot write the trace to {}", path.display()))
}
