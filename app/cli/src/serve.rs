//! `teleassist serve [--listen ENDPOINT]… [--cell NAME] [--zenoh CONFIG.json5] [--memory FILE]
//! [--trace CSV] [--ros-domain N] [--for SECS]`: the controller and the simulated arm as a node
//! on the network, headless and in real time (crate `teleassist-node`). What happens to the
//! lease goes to stderr with the controller's clock; `--trace` writes every strategy tick as
//! `run --trace` does, as it goes, so that a test can read it while the node runs.

use std::io::Write;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::Context;
use clap::Args;
use teleassist_node::keys::CellKeys;
use teleassist_node::serve::{ServeOptions, serve};

use super::UsageError;
use super::run::{TRACE_HEADER, trace_row};
use crate::control::execution::SimulatedArm;
use crate::control::runtime::{Clock, Controller, ControllerConfig, ControllerThread};
use crate::memory::file;
use crate::robot::{ArmModel, urdf};

/// The endpoint a node listens on when given none: this machine alone.
pub const DEFAULT_LISTEN: &str = "tcp/127.0.0.1:7447";

#[derive(Debug, Args)]
pub(super) struct ServeArgs {
    /// A Zenoh endpoint to listen on (repeatable), e.g. tcp/0.0.0.0:7447 or tls/0.0.0.0:7447.
    /// Default: the --zenoh configuration's, else tcp/127.0.0.1:7447 (this machine alone).
    #[arg(long, value_name = "ENDPOINT")]
    listen: Vec<String>,
    /// The cell's name: every key of this node is under teleassist/NAME/.
    #[arg(long, value_name = "NAME", default_value = "rv80")]
    cell: String,
    /// Zenoh's own configuration (TLS, user and password, access control).
    #[arg(long, value_name = "CONFIG.json5")]
    zenoh: Option<PathBuf>,
    /// Start with this memory of space (consoles that connect receive it).
    #[arg(long, value_name = "FILE")]
    memory: Option<PathBuf>,
    /// Write every strategy tick to this CSV file as the node runs.
    #[arg(long, value_name = "CSV")]
    trace: Option<PathBuf>,
    /// The ROS 2 domain the arm is published in.
    #[arg(long, value_name = "N", default_value_t = 0)]
    ros_domain: u32,
    /// Stop after this many seconds (default: run until killed).
    #[arg(long = "for", value_name = "SECS", value_parser = super::finite)]
    for_secs: Option<f64>,
}

pub(super) fn run(args: &ServeArgs, model: &ArmModel, log: &mut dyn Write) -> anyhow::Result<u8> {
    let keys = CellKeys::new(&args.cell).map_err(|e| UsageError(format!("--cell: {e}")))?;
    let memory_json = match &args.memory {
        Some(path) => {
            let memory = file::load(path).map_err(|e| UsageError(format!("--memory: {e}")))?;
            Some(file::to_json(&memory))
        }
        None => None,
    };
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
        urdf: urdf::to_urdf(model),
        ros_domain: args.ros_domain,
    };
    let arm = SimulatedArm::new(model, model.home);
    let controller = Controller::new(model.clone(), ControllerConfig::default(), arm)?;
    let capacity = if trace_file.is_some() { 4096 } else { 0 };
    let thread = ControllerThread::spawn(controller, Clock::RealTime, capacity)
        .context("cannot start the controller thread")?;
    let running = AtomicBool::new(true);
    let deadline = args
        .for_secs
        .map(|s| std::time::Instant::now() + std::time::Duration::from_secs_f64(s.max(0.0)));
    let mut trace_error = None;
    let result = std::thread::scope(|scope| {
        if let Some(deadline) = deadline {
            let running = &running;
            scope.spawn(move || {
                std::thread::sleep(deadline.saturating_duration_since(std::time::Instant::now()));
                running.store(false, Ordering::Relaxed);
            });
        }
        serve(thread, &options, &running, log, &mut |samples| {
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
        })
    });
    result?;
    if let Some(e) = trace_error {
        return Err(anyhow::Error::new(e).context("the trace could not be written"));
    }
    Ok(0)
}
