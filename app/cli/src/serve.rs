//! `teleassist serve [--listen ENDPOINT]… [--cell NAME] [--zenoh CONFIG.json5] [--operators
//! NAMES] [--memory FILE] [--insecure] [--trace CSV] [--ros-domain N] [--for SECS]`: the
//! controller and the simulated arm as a node on the network, headless and in real time (crate
//! `teleassist-node`). The node owns its cell: the obstacles and margins of `--memory` (the floor
//! alone without it), guarded from the controller's first tick. The simulated arm runs on the
//! wall clock by itself, as a real one does. It listens beyond this machine only with
//! authentication and access control (`teleassist cell-keys` makes them), or `--insecure`, said
//! on stderr and in every state. SIGINT and SIGTERM stop the arm and wait for it to come to rest
//! before the node ends (a failure of the transport too, which then exits with an error). What happens to the lease goes to stderr with the controller's clock;
//! `--trace` writes every strategy tick as `run --trace` does, as it goes, so that a test can
//! read it while the node runs.

use std::io::Write;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use anyhow::Context;
use clap::Args;
use teleassist_node::keys::{CellKeys, user_name};
use teleassist_node::serve::{ServeOptions, serve};
use teleassist_node::{MarginFloor, NodeCell, Operators};

use super::UsageError;
use super::run::{TRACE_HEADER, trace_row};
use crate::control::execution::{FreeRunningArm, SimulatedArm};
use crate::control::runtime::{
    Clock, Controller, ControllerConfig, ControllerPort, ControllerThread, HolderWatch,
};
use crate::memory::file;
use crate::robot::ArmModel;

/// The endpoint a node listens on when given none: this machine alone.
pub const DEFAULT_LISTEN: &str = "tcp/127.0.0.1:7447";
/// How long a node that ends waits for the arm to come to rest.
const REST_WAIT: Duration = Duration::from_secs(3);
/// The arm is at rest below this joint speed, rad/s.
const REST_RAD_S: f64 = 1e-3;

#[derive(Debug, Args)]
pub(super) struct ServeArgs {
    /// A Zenoh endpoint to listen on (repeatable), e.g. tls/0.0.0.0:7447. Default: the --zenoh
    /// configuration's, else tcp/127.0.0.1:7447 (this machine alone).
    #[arg(long, value_name = "ENDPOINT")]
    listen: Vec<String>,
    /// The cell's name: every key of this node is under teleassist/NAME/.
    #[arg(long, value_name = "NAME", default_value = "rv80")]
    cell: String,
    /// Zenoh's own configuration (TLS, user and password, access control): the node.json5 that
    /// `teleassist cell-keys` writes.
    #[arg(long, value_name = "CONFIG.json5")]
    zenoh: Option<PathBuf>,
    /// The users who may take control, comma-separated (the others observe and may STOP).
    /// Needed with --zenoh; without it, on this machine alone or --insecure, anyone may.
    #[arg(long, value_name = "NAMES", value_delimiter = ',')]
    operators: Vec<String>,
    /// The node's cell and first memory of space: this memory file's obstacles and margins are
    /// the node's, guarded from the first tick (without it: the floor alone).
    #[arg(long, value_name = "FILE")]
    memory: Option<PathBuf>,
    /// The least stop distance and padding any console may set, mm.
    #[arg(long, value_names = ["STOP_MM", "PADDING_MM"], num_args = 2, value_parser = super::finite)]
    min_margins: Option<Vec<f64>>,
    /// Listen beyond this machine without authentication and access control: anyone who
    /// reaches it may take control. Said on stderr and shown by every console.
    #[arg(long)]
    insecure: bool,
    /// Write every strategy tick to this CSV file as the node runs.
    #[arg(long, value_name = "CSV")]
    trace: Option<PathBuf>,
    /// The ROS 2 domain the arm is published in.
    #[arg(long, value_name = "N", default_value_t = 0)]
    ros_domain: u32,
    /// Stop after this many seconds (default: run until killed or interrupted).
    #[arg(long = "for", value_name = "SECS", value_parser = super::finite)]
    for_secs: Option<f64>,
}

/// The node's cell from `--memory` (the floor alone without it) and the margins' floor; a
/// memory made with another arm is said in the log.
fn node_cell(
    args: &ServeArgs,
    model: &ArmModel,
    log: &mut dyn Write,
) -> anyhow::Result<(NodeCell, Option<String>)> {
    let floor = match args.min_margins.as_deref() {
        Some(&[stop_mm, padding_mm]) if stop_mm > 0.0 && padding_mm >= 0.0 => {
            MarginFloor { stop_mm, padding_mm }
        }
        Some(_) => {
            return Err(UsageError(
                "--min-margins: a stop distance over 0 mm and a padding of 0 mm or more".to_owned(),
            )
            .into());
        }
        None => MarginFloor::default(),
    };
    let (cell, movable, memory_json) = match &args.memory {
        Some(path) => {
            let memory = file::load(path).map_err(|e| UsageError(format!("--memory: {e}")))?;
            if let Some(warning) = memory.other_arm_warning(model) {
                writeln!(log, "--memory: {warning}")?;
            }
            let movable = memory.ob.iter().filter(|(_, o)| o.movable).map(|(n, _)| n).collect();
            (crate::cell::CellModel::from_memory(&memory), movable, Some(file::to_json(&memory)))
        }
        None => (crate::cell::CellModel::floor_only(), Vec::new(), None),
    };
    let cell = NodeCell::new(model, cell, floor, movable)
        .map_err(|e| UsageError(format!("the node's cell: {e}")))?;
    Ok((cell, memory_json))
}

fn operators(args: &ServeArgs) -> anyhow::Result<Operators> {
    if args.operators.is_empty() {
        if args.zenoh.is_some() {
            return Err(UsageError(
                "--operators NAMES: with --zenoh the node needs its own list of who may take control"
                    .to_owned(),
            )
            .into());
        }
        return Ok(Operators::Anyone);
    }
    let names = args
        .operators
        .iter()
        .map(|n| user_name(n.trim()))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| UsageError(format!("--operators: {e}")))?;
    Ok(Operators::Only(names))
}

/// Serves `model`, publishing `description` (its URDF, as given) on `robot_description`.
pub(super) fn run(
    args: &ServeArgs,
    model: &ArmModel,
    description: String,
    log: &mut dyn Write,
) -> anyhow::Result<u8> {
    let keys = CellKeys::new(&args.cell).map_err(|e| UsageError(format!("--cell: {e}")))?;
    let (cell, memory_json) = node_cell(args, model, log)?;
    let guards = crate::cell::body::guarded_with(model);
    writeln!(log, "the arm, {}: the cell guards it with {guards}", model.name)?;
    let solved = crate::robot::IkSolver::new(model).method().words();
    writeln!(log, "its inverse kinematics: {solved}")?;
    let operators = operators(args)?;
    let mut trace_file = match &args.trace {
        Some(path) => {
            let mut f = std::fs::File::create(path)
                .with_context(|| format!("cannot write the trace to {}", path.display()))?;
            writeln!(f, "{TRACE_HEADER}")?;
            Some(f)
        }
        None => None,
    };
    let options = ServeOptions {
        keys,
        listen: if args.listen.is_empty() && args.zenoh.is_none() {
            vec![DEFAULT_LISTEN.to_owned()]
        } else {
            args.listen.clone()
        },
        zenoh_config: args.zenoh.clone(),
        memory_json,
        urdf: description,
        joint_names: model.joints.each_ref().map(|j| j.name.clone()),
        ros_domain: args.ros_domain,
        operators,
        insecure: args.insecure,
    };
    // The arm runs by itself; the controller starts from its encoders and guards the node's
    // cell from its first tick.
    let arm = FreeRunningArm::spawn(SimulatedArm::new(model, model.home))
        .context("cannot start the simulated arm")?;
    let mut controller = Controller::new(model.clone(), ControllerConfig::default(), arm)?;
    if !controller.set_cell(cell.in_force().clone()) {
        anyhow::bail!("the node's cell was refused by the controller");
    }
    let capacity = if trace_file.is_some() { 4096 } else { 0 };
    let watch = HolderWatch::new(Duration::from_secs_f64(teleassist_node::LINK_TIMEOUT_SECS));
    let thread = ControllerThread::spawn_watched(controller, Clock::RealTime, capacity, watch)
        .context("cannot start the controller thread")?;
    let running = AtomicBool::new(true);
    let interrupted = interrupts()?;
    let deadline = args.for_secs.map(|s| Instant::now() + Duration::from_secs_f64(s.max(0.0)));
    let mut trace_error = None;
    let mut write_trace = |samples: &[crate::control::runtime::TraceSample]| {
        let Some(f) = trace_file.as_mut() else { return };
        if samples.is_empty() || trace_error.is_some() {
            return;
        }
        let mut text = String::with_capacity(samples.len() * 160);
        for s in samples {
            text.push_str(&trace_row(s));
            text.push('\n');
        }
        if let Err(e) = f.write_all(text.as_bytes()).and_then(|()| f.flush()) {
            trace_error = Some(e);
        }
    };
    let result = std::thread::scope(|scope| {
        let running = &running;
        let interrupted = &interrupted;
        scope.spawn(move || {
            // Ends the node at its deadline or at a signal.
            while running.load(Ordering::Relaxed) {
                let due = deadline.is_some_and(|d| Instant::now() >= d);
                if due || interrupted.load(Ordering::Relaxed) {
                    running.store(false, Ordering::Relaxed);
                }
                std::thread::sleep(Duration::from_millis(5));
            }
        });
        let served = serve(thread, cell, &options, running, log, &mut write_trace);
        running.store(false, Ordering::Relaxed);
        served
    });
    let mut ended = result?;
    bring_to_rest(&mut ended.thread, log, &mut write_trace)?;
    if let Some(failure) = ended.failure {
        return Err(anyhow::Error::new(failure).context("the node stopped serving"));
    }
    if let Some(e) = trace_error {
        return Err(anyhow::Error::new(e).context("the trace could not be written"));
    }
    Ok(0)
}

/// SIGINT and SIGTERM, as a flag (the node ends cleanly, the arm stopped first). SIGHUP is
/// left as it is (`nohup` ignores it; otherwise the process ends at once, and the drives stop by
/// themselves 20 ms after the last command).
fn interrupts() -> anyhow::Result<Arc<AtomicBool>> {
    let flag = Arc::new(AtomicBool::new(false));
    #[cfg(unix)]
    for signal in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        signal_hook::flag::register(signal, Arc::clone(&flag))
            .context("cannot take SIGINT and SIGTERM")?;
    }
    Ok(flag)
}

/// The node ends: a protective stop, the arm watched until it is at rest (or [`REST_WAIT`]),
/// then the controller ends, its drives at zero.
fn bring_to_rest(
    thread: &mut ControllerThread,
    log: &mut dyn Write,
    trace: &mut dyn FnMut(&[crate::control::runtime::TraceSample]),
) -> anyhow::Result<()> {
    let _ = thread.stop();
    let start = Instant::now();
    let mut still = 0;
    let at_rest = loop {
        std::thread::sleep(Duration::from_millis(20));
        trace(&thread.drain_trace());
        let s = thread.latest();
        // Still for three looks in a row (60 ms): not a turn of its braking.
        let at_rest = s.stopped && s.joint_rates.amax() < REST_RAD_S && s.tool_speed_m_s < 1e-3;
        still = if at_rest { still + 1 } else { 0 };
        if still >= 3 {
            break Some(s);
        }
        if start.elapsed() > REST_WAIT {
            break None;
        }
    };
    match at_rest {
        Some(s) => writeln!(
            log,
            "node stopped: the arm at rest at {:.3} s (controller clock), {:.0} ms after the stop",
            s.time_secs,
            start.elapsed().as_secs_f64() * 1e3
        )?,
        None => writeln!(
            log,
            "node stopped: the arm not at rest after {} s; its drives stop by themselves as the controller ends",
            REST_WAIT.as_secs()
        )?,
    }
    Ok(())
}
