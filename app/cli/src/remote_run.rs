//! `teleassist run SCRIPT --connect ENDPOINT [--cell NAME] [--user NAME] [--zenoh CONFIG]`:
//! the script against a controller node, in real time, through the same port as locally (the
//! script engine and the session do not know the controller is remote). The console takes
//! control first (a node held by another console refuses it, and says who holds it), starts
//! from `--memory`, else from the memory the node keeps, else from the characteristic
//! elements, takes the node's work cell (the node's to decide), relays its lines to the
//! observers, leaves its memory with the node, and hands control back at the end.

use std::io::Write;
use std::time::Duration;

use clap::Args;
use teleassist_node::LeaseAsk;
use teleassist_node::keys::{CellKeys, user_name};
use teleassist_node::remote::{RemoteLink, RemoteOptions, RemotePort};

use super::run::RunArgs;
use super::{PoseJson, UsageError};
use crate::control::execution::SimulatedArm;
use crate::control::runtime::{Controller, ControllerConfig, ControllerPort};
use crate::interpreter::script::{self, RealTime, ScriptOutput, ScriptRun};
use crate::interpreter::{Session, Waiting};
use crate::memory::{SpaceMemory, file};
use crate::robot::{ArmIdentity, ArmModel};

/// How long the console waits for the node's first state.
const FIRST_STATE: Duration = Duration::from_secs(5);
/// How long it waits for control.
const TAKE: Duration = Duration::from_secs(3);

#[derive(Debug, Args)]
pub(super) struct RemoteArgs {
    /// The controller node's endpoint (repeatable), e.g. tcp/127.0.0.1:7447.
    #[arg(long, value_name = "ENDPOINT")]
    pub(super) connect: Vec<String>,
    /// With --connect: the cell's name, as the node serves it.
    #[arg(long, value_name = "NAME", default_value = "rv80")]
    pub(super) cell: String,
    /// With --connect: who this console is (the user it authenticates as); default
    /// console-PID, a name of its own.
    #[arg(long, value_name = "NAME")]
    pub(super) user: Option<String>,
    /// With --connect: Zenoh's own configuration (TLS, user and password).
    #[arg(long, value_name = "CONFIG.json5")]
    pub(super) zenoh: Option<std::path::PathBuf>,
}

/// Connects as `args` says and waits for the node's first state.
pub(super) fn connect(
    remote: &RemoteArgs,
    model: &ArmModel,
) -> anyhow::Result<(RemotePort, RemoteLink)> {
    let keys = CellKeys::new(&remote.cell).map_err(|e| UsageError(format!("--cell: {e}")))?;
    let name = remote.user.clone().unwrap_or_else(|| format!("console-{}", std::process::id()));
    let user = user_name(&name).map_err(|e| UsageError(format!("--user: {e}")))?;
    let options = RemoteOptions {
        endpoints: remote.connect.clone(),
        zenoh_config: remote.zenoh.clone(),
        keys,
        user,
        arm: ArmIdentity::of(model),
    };
    let arm = SimulatedArm::new(model, model.home);
    let initial = Controller::new(model.clone(), ControllerConfig::default(), arm)?.snapshot();
    let (port, link) = RemotePort::connect(&options, initial)?;
    if !link.wait_for(FIRST_STATE, |s| s.states > 0 || s.refused.is_some()) {
        anyhow::bail!(
            "no state from a node of cell {} at {} within {} s (is it serving that cell? are the credentials accepted?)",
            remote.cell,
            remote.connect.join(", "),
            FIRST_STATE.as_secs()
        );
    }
    if let Some(why) = link.status().refused {
        anyhow::bail!(
            "{}: {why}: a console aims its motions with its own model of the arm (give --robot \
             the node's URDF)",
            remote.connect.join(", ")
        );
    }
    Ok((port, link))
}

/// Takes control, or says why not.
fn take_control(link: &RemoteLink) -> anyhow::Result<()> {
    link.ask(LeaseAsk::Take)?;
    if link.wait_for(TAKE, teleassist_node::remote::LinkStatus::holds) {
        return Ok(());
    }
    let refusals = link.refusals();
    match refusals.last() {
        Some(why) => anyhow::bail!("the node refused control: {why}"),
        None => anyhow::bail!("the node did not give control within {} s", TAKE.as_secs()),
    }
}

pub(super) fn run(
    args: &RunArgs,
    text: &str,
    model: &ArmModel,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> anyhow::Result<u8> {
    if args.trace.is_some() || args.snapshot.is_some() {
        return Err(UsageError(
            "--trace and --snapshot are for the simulated arm; a node writes its own trace (serve --trace)"
                .to_owned(),
        )
        .into());
    }
    let (port, link) = connect(&args.remote, model)?;
    take_control(&link)?;
    let memory = match &args.memory {
        Some(path) => file::load(path).map_err(|e| UsageError(format!("--memory: {e}")))?,
        None => node_memory(&link)?
            .unwrap_or_else(|| SpaceMemory::new(model.gripper_centre_in_ra * 1e3)),
    };
    if let Some(warning) = memory.other_arm_warning(model) {
        writeln!(err, "teleassist: --memory: {warning}")?;
    }
    let mut session = Session::new(model.clone(), memory, port, Waiting::Script);
    // The cell is the node's: the script runs with it, whatever the memory said.
    if link.status().insecure {
        writeln!(
            err,
            "the node is INSECURE: no authentication, anyone on its network can take control"
        )?;
    }
    if link.wait_for(Duration::from_secs(2), |_| link.node_cell().is_some())
        && let Some((version, cell)) = link.node_cell()
        && session.adopt_cell(&cell)
    {
        writeln!(
            err,
            "the node's work cell (number {version}) differs from this memory's: taken from the node"
        )?;
    }
    let answers: &mut dyn Write = if args.json { err } else { out };
    let mut run = ScriptRun::new(&args.script.display().to_string(), text);
    let mut written = Ok(());
    let result = script::run_script(&mut run, &mut session, &mut RealTime::default(), &mut |o| {
        let line = match o {
            ScriptOutput::Line(_, line) => format!("> {}", line.trim_end()),
            ScriptOutput::Answer(a) => a,
        };
        if written.is_ok() {
            written = writeln!(answers, "{line}");
        }
        link.send_lines(vec![line]);
    });
    written?;
    // What the script made of the memory stays with the node, for the observers and the next
    // console.
    let kept_before = link.status().memory_version;
    link.send_memory(file::to_json(session.memory()));
    // Kept by the node before control is handed back (it keeps only the holder's).
    let kept = link.flush(Duration::from_secs(5))
        && link.wait_for(Duration::from_secs(5), |s| s.memory_version > kept_before);
    if !kept {
        writeln!(err, "the memory of space did not reach the node within 5 s")?;
    }
    for why in link.refusals() {
        writeln!(err, "the node refused: {why}")?;
    }
    let s = session.port().latest();
    let _ = link.ask(LeaseAsk::HandBack);
    if let Err(f) = result {
        anyhow::bail!("{}:{}: {}", args.script.display(), f.line, f.message);
    }
    if args.json {
        let tool =
            session.memory().active_tool_mm().unwrap_or(model.gripper_centre_in_ra * 1e3) / 1e3;
        let json = PoseJson::new(model, &s.joints, &tool, Some(s.time_secs));
        writeln!(out, "{}", serde_json::to_string(&json)?)?;
    }
    Ok(0)
}

/// The memory the node keeps, if it keeps one (waited for a moment once the node says so).
fn node_memory(link: &RemoteLink) -> anyhow::Result<Option<SpaceMemory>> {
    if link.status().memory_version == 0
        || !link.wait_for(Duration::from_secs(2), |_| link.memory().is_some())
    {
        return Ok(None);
    }
    let Some((_, json)) = link.memory() else { return Ok(None) };
    Ok(Some(
        file::from_json(&json, None)
            .map_err(|e| anyhow::anyhow!("the node's memory of space: {e}"))?,
    ))
}
