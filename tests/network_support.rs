//! What the network tests share: the node and consoles as separate processes on 127.0.0.1
//! (killed when the test ends, whatever happens), consoles in the test's own process through
//! the same `RemotePort` the command line uses, a free port, and waiting for a condition.

#![allow(clippy::unwrap_used)] // test helpers: a failure is a test failure

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use teleassist::control::execution::SimulatedArm;
use teleassist::control::runtime::{Controller, ControllerConfig};
use teleassist::robot::{ArmIdentity, ArmModel};
use teleassist_node::keys::{CellKeys, user_name};
use teleassist_node::remote::{RemoteLink, RemoteOptions, RemotePort};

/// The command line as a process: this package's `teleassist-process`, which cargo builds
/// beside the test executables (in the folder above theirs).
#[must_use]
pub fn teleassist() -> Command {
    let exe = std::env::current_exe().unwrap();
    let deps = exe.parent().unwrap();
    let bin =
        deps.parent().unwrap().join(format!("teleassist-process{}", std::env::consts::EXE_SUFFIX));
    assert!(bin.exists(), "{} is built with the tests", bin.display());
    Command::new(bin)
}

/// A process killed when dropped.
pub struct Process {
    /// The process.
    pub child: Child,
    /// Where its stderr goes.
    pub log: PathBuf,
}

impl Process {
    /// Its stderr so far.
    #[must_use]
    pub fn log_text(&self) -> String {
        std::fs::read_to_string(&self.log).unwrap_or_default()
    }

    /// Kills it at once (SIGKILL), as a crash would.
    pub fn kill(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

impl Drop for Process {
    fn drop(&mut self) {
        self.kill();
    }
}

/// Starts `command` with stdout to `dir/<name>.out` and stderr to `dir/<name>.log`.
#[must_use]
pub fn start(mut command: Command, dir: &Path, name: &str) -> Process {
    let log = dir.join(format!("{name}.log"));
    let out = std::fs::File::create(dir.join(format!("{name}.out"))).unwrap();
    let err = std::fs::File::create(&log).unwrap();
    let child = command.stdin(Stdio::null()).stdout(out).stderr(err).spawn().unwrap();
    Process { child, log }
}

/// A folder of its own for one test.
#[must_use]
pub fn test_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("teleassist-net-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A TCP port nobody listens on now, on 127.0.0.1.
#[must_use]
pub fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0").unwrap().local_addr().unwrap().port()
}

/// Waits up to `secs` for `ready`; whether it came.
pub fn wait_until(secs: f64, mut ready: impl FnMut() -> bool) -> bool {
    let start = Instant::now();
    while start.elapsed().as_secs_f64() < secs {
        if ready() {
            return true;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    ready()
}

/// Starts a node of cell `cell` listening on `endpoint`, with `extra` arguments, and waits
/// until it serves.
#[must_use]
pub fn serve(dir: &Path, name: &str, endpoint: &str, cell: &str, extra: &[&str]) -> Process {
    let mut command = teleassist();
    command.args(["serve", "--listen", endpoint, "--cell", cell]).args(extra);
    let node = start(command, dir, name);
    assert!(
        wait_until(30.0, || node.log_text().contains("serving cell")),
        "the node did not start: {}",
        node.log_text()
    );
    node
}

/// A console in this process, as `user`, on the node at `endpoint`, with Zenoh's
/// configuration `config` if given.
///
/// # Errors
/// The link's error when the session does not open.
pub fn console(
    endpoint: &str,
    cell: &str,
    user: &str,
    config: Option<&Path>,
) -> Result<(RemotePort, RemoteLink), teleassist_node::link::LinkError> {
    console_on(&ArmModel::rv80().unwrap(), endpoint, cell, user, config)
}

/// A console on the arm `model`, as [`console`], once it heard the node (a console sends nothing
/// but a STOP before a state says the node drives its arm), or after 5 s without.
///
/// # Errors
/// The link's error when the session does not open.
pub fn console_on(
    model: &ArmModel,
    endpoint: &str,
    cell: &str,
    user: &str,
    config: Option<&Path>,
) -> Result<(RemotePort, RemoteLink), teleassist_node::link::LinkError> {
    let (port, link) = console_now(model, endpoint, cell, user, config)?;
    wait_until(5.0, || {
        let s = link.status();
        s.states > 0 || s.refused.is_some()
    });
    Ok((port, link))
}

/// A console on the arm `model`, returned as soon as its session opens.
///
/// # Errors
/// The link's error when the session does not open.
pub fn console_now(
    model: &ArmModel,
    endpoint: &str,
    cell: &str,
    user: &str,
    config: Option<&Path>,
) -> Result<(RemotePort, RemoteLink), teleassist_node::link::LinkError> {
    let arm = SimulatedArm::new(model, model.home);
    let initial =
        Controller::new(model.clone(), ControllerConfig::default(), arm).unwrap().snapshot();
    let options = RemoteOptions {
        endpoints: vec![endpoint.to_owned()],
        zenoh_config: config.map(Path::to_path_buf),
        keys: CellKeys::new(cell).unwrap(),
        user: user_name(user).unwrap(),
        arm: ArmIdentity::of(model),
    };
    RemotePort::connect(&options, initial)
}

/// Reads `link` every 10 ms until dropped, as a console's own loop does (a console whose loop
/// stops reading stops proving it is alive, and loses control after 200 ms).
pub struct KeepAlive(std::sync::Arc<std::sync::atomic::AtomicBool>);

impl KeepAlive {
    /// Starts reading `link`.
    #[must_use]
    pub fn new(link: &RemoteLink) -> Self {
        let running = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(true));
        let (r, link) = (std::sync::Arc::clone(&running), link.clone());
        std::thread::spawn(move || {
            while r.load(std::sync::atomic::Ordering::Relaxed) {
                let _ = link.status();
                std::thread::sleep(Duration::from_millis(10));
            }
        });
        Self(running)
    }
}

impl Drop for KeepAlive {
    fn drop(&mut self) {
        self.0.store(false, std::sync::atomic::Ordering::Relaxed);
    }
}

/// The rows of a trace CSV: time (s) and the six joints (degrees).
#[must_use]
pub fn trace_rows(path: &Path) -> Vec<(f64, [f64; 6])> {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    text.lines()
        .skip(1)
        .filter_map(|line| {
            let v: Vec<f64> = line.split(',').take(7).filter_map(|x| x.parse().ok()).collect();
            (v.len() == 7).then(|| (v[0], [v[1], v[2], v[3], v[4], v[5], v[6]]))
        })
        .collect()
}

/// A Zenoh client of the node at `endpoint` with no credentials and no console around it: the
/// outsider's twenty lines, putting whatever it likes wherever it likes.
#[must_use]
pub fn raw_client(endpoint: &str) -> zenoh::Session {
    use zenoh::Wait as _;
    let mut config = zenoh::Config::default();
    config.insert_json5("mode", "\"client\"").unwrap();
    config.insert_json5("connect/endpoints", &format!("[\"{endpoint}\"]")).unwrap();
    config.insert_json5("scouting/multicast/enabled", "false").unwrap();
    zenoh::open(config).wait().unwrap()
}

/// A process's resident memory, kB (Linux's /proc).
#[must_use]
pub fn resident_kb(pid: u32) -> u64 {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).unwrap_or_default();
    status
        .lines()
        .find(|l| l.starts_with("VmRSS:"))
        .and_then(|l| l.split_whitespace().nth(1))
        .and_then(|v| v.parse().ok())
        .unwrap_or(0)
}

/// The demonstration memory of space (floor, table, part, column).
#[must_use]
pub fn demo_cell_file() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/demo_cell.json")
}

/// The nearest any body of the arm came to any obstacle of `memory`'s cell over the trace's
/// joints (degrees), metres, padded as the controller pads: computed here from the encoders,
/// not the controller's own number. With the pair.
#[must_use]
pub fn nearest_over(
    memory: &Path,
    rows: &[(f64, [f64; 6])],
) -> (f64, Option<teleassist::cell::Proximity>) {
    let model = ArmModel::rv80().unwrap();
    let memory = teleassist::memory::file::load(memory).unwrap();
    let cell = teleassist::cell::CellModel::from_memory(&memory);
    let monitor = teleassist::cell::Monitor::new(&model, &cell);
    let mut nearest = (f64::INFINITY, None);
    for (_, q) in rows {
        let q = teleassist::robot::Joints::from_iterator(q.iter().map(|d| d.to_radians()));
        for p in monitor.proximities(&model, &q) {
            if p.distance < nearest.0 && !p.resting {
                nearest = (p.distance, Some(p));
            }
        }
    }
    nearest
}

/// From a node's log: when the console that lost the lease was last heard and when the node
/// asked the stop, seconds of the controller's clock, and the line that says so.
#[must_use]
pub fn lease_lost_times(log: &str) -> Option<(f64, f64, String)> {
    // A whole line (the node may be writing it still).
    let line =
        log.lines().find(|l| l.contains("lease lost") && l.ends_with("(controller clock)"))?;
    let number = |after: &str| -> Option<f64> {
        let rest = &line[line.find(after)? + after.len()..];
        rest.split_whitespace().next()?.parse().ok()
    };
    Some((number("silent since ")?, number("stop asked at ")?, line.to_owned()))
}
