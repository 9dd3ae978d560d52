//! Shared helpers of the integration tests: the shipped arm, a simulated controller, geometry;
//! and building and serving the browser version ([`web_build`]), for the tests and `cargo web`.
#![allow(clippy::missing_panics_doc, clippy::expect_used)] // test helpers: a failure is a test failure

pub mod network_proxy;
pub mod network_support;
pub mod trace_verdict;
pub mod web_build;

use nalgebra::{Point3, UnitQuaternion, Vector3};
use teleassist::control::execution::{
    HardwareError, JointCommand, JointHardware, JointReading, SimulatedArm,
};
use teleassist::control::runtime::{Controller, ControllerConfig, SteppedController};
use teleassist::control::strategy::CoincideGoal;
use teleassist::robot::{ArmModel, Joints};

/// The floor as the controller gets it, OB00.
#[must_use]
pub fn floor() -> teleassist::cell::CellObstacle {
    teleassist::cell::CellObstacle {
        number: 0,
        name: "FLOOR".into(),
        shape: teleassist::memory::ObstacleShape::Floor,
        centre: Vector3::zeros(),
        rotation: UnitQuaternion::identity(),
        held: false,
    }
}

/// The shipped RV80.
#[must_use]
pub fn rv80() -> ArmModel {
    ArmModel::rv80().expect("the shipped robot data loads")
}

/// The benchmarks' busy memory: 9 999 points in MA (10 000 with MA00) on a spiral around the arm.
#[must_use]
pub fn many_points() -> teleassist::memory::SpaceMemory {
    let model = rv80();
    let mut memory = teleassist::memory::SpaceMemory::new(model.gripper_centre_in_ra * 1e3);
    for i in 0..9_999 {
        let (a, r) = (f64::from(i) * 0.137, 600.0 + f64::from(i % 50) * 22.0);
        let p = nalgebra::Vector3::new(r * a.cos(), r * a.sin(), 100.0 + f64::from(i % 37) * 45.0);
        memory.ma.add(p).expect("a table holds 10 000 points");
    }
    memory
}

/// A controller over a simulated arm at rest at `q`, in simulated time, recording its trace.
#[must_use]
pub fn simulated(model: &ArmModel, q: Joints) -> SteppedController<SimulatedArm> {
    let arm = SimulatedArm::new(model, q);
    let controller = Controller::new(model.clone(), ControllerConfig::default(), arm)
        .expect("the default configuration runs");
    SteppedController::new(controller, true)
}

/// A coincidence of the gripper centre with `target` at attitude `rotation`.
#[must_use]
pub fn coincide(
    model: &ArmModel,
    target: Point3<f64>,
    rotation: UnitQuaternion<f64>,
    speed: f64,
) -> CoincideGoal {
    CoincideGoal {
        point_in_ra: model.gripper_centre_in_ra,
        target,
        rotation,
        speed_fraction: speed,
    }
}

/// Distance of `p` from the segment `a`–`b`.
#[must_use]
pub fn distance_to_segment(p: &Point3<f64>, a: &Point3<f64>, b: &Point3<f64>) -> f64 {
    let ab: Vector3<f64> = b - a;
    let t = ((p - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0);
    (p - (a + ab * t)).norm()
}

/// Distance of `p` from the infinite line through `a` along `dir`.
#[must_use]
pub fn distance_to_line(p: &Point3<f64>, a: &Point3<f64>, dir: &Vector3<f64>) -> f64 {
    let d = dir.normalize();
    let v = p - a;
    (v - d * d.dot(&v)).norm()
}

/// The angle between two attitudes, degrees.
#[must_use]
pub fn angle_between_deg(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>) -> f64 {
    a.angle_to(b).to_degrees()
}

/// A script session over the simulated arm at home, with the memory at start.
#[must_use]
pub fn script_session()
-> teleassist::interpreter::Session<SteppedController<teleassist::control::execution::SimulatedArm>>
{
    script_session_for(rv80())
}

/// As [`script_session`], on the arm `model`.
#[must_use]
pub fn script_session_for(
    model: ArmModel,
) -> teleassist::interpreter::Session<SteppedController<teleassist::control::execution::SimulatedArm>>
{
    let ctl = simulated(&model, model.home);
    let memory = teleassist::memory::SpaceMemory::new(model.gripper_centre_in_ra * 1e3);
    teleassist::interpreter::Session::new(
        model,
        memory,
        ctl,
        teleassist::interpreter::Waiting::Script,
    )
}

/// Runs script lines through the script engine in simulated time, failing the test on the first
/// error; returns the answers.
pub fn run_lines(
    session: &mut teleassist::interpreter::Session<
        SteppedController<teleassist::control::execution::SimulatedArm>,
    >,
    lines: &[&str],
) -> Vec<String> {
    let mut out = Vec::new();
    for line in lines {
        match script_line(session, line) {
            Ok(answers) => out.extend(answers),
            Err(e) => panic!("{line}: {e}"),
        }
    }
    out
}

/// Carries out one line as a script does (its motion waited for, in simulated time); returns
/// the answers, or the failure.
///
/// # Errors
/// The failure of the line.
pub fn script_line<P: teleassist::control::runtime::ControllerPort>(
    session: &mut teleassist::interpreter::Session<P>,
    line: &str,
) -> Result<Vec<String>, teleassist::interpreter::script::ScriptFailure> {
    use teleassist::interpreter::script::{ScriptOutput, ScriptRun, SimulatedTime, run_to_end};
    let mut out = Vec::new();
    let mut run = ScriptRun::new("test", line);
    run_to_end(&mut run, session, &mut SimulatedTime, &mut |o| {
        if let ScriptOutput::Answer(a) = o {
            out.push(a);
        }
    })?;
    Ok(out)
}

/// The 3D view's scene of a session's arm and memory, seen from `view` in a `width` × `height`
/// image, with these elements highlighted.
#[must_use]
pub fn view_scene(
    session: &mut teleassist::interpreter::Session<
        SteppedController<teleassist::control::execution::SimulatedArm>,
    >,
    view: teleassist_render::View,
    highlighted: (
        Option<teleassist::console::scene::ViewElement>,
        Option<teleassist::console::scene::ViewElement>,
    ),
    size: (u32, u32),
) -> teleassist_render::Scene {
    let meshes = teleassist::console::arm_meshes::rv80_meshes().expect("the shipped meshes load");
    view_scene_with(session, &meshes, view, highlighted, size)
}

/// As [`view_scene`], the arm drawn with `meshes`.
#[must_use]
pub fn view_scene_with(
    session: &mut teleassist::interpreter::Session<
        SteppedController<teleassist::control::execution::SimulatedArm>,
    >,
    meshes: &[std::sync::Arc<teleassist_render::Mesh>; 7],
    view: teleassist_render::View,
    (hovered, selected): (
        Option<teleassist::console::scene::ViewElement>,
        Option<teleassist::console::scene::ViewElement>,
    ),
    (width, height): (u32, u32),
) -> teleassist_render::Scene {
    use teleassist::control::runtime::ControllerPort as _;
    let latest = session.port().latest();
    let joints = latest.joints;
    let trace: Vec<_> = session.port().trace().iter().map(|t| t.tool).collect();
    let model = session.model().clone();
    let inputs = teleassist::console::scene::ViewInputs {
        model: &model,
        meshes,
        joints,
        memory: session.memory(),
        coordinations: session.coordinations(),
        target: None,
        trace: &trace,
        hovered,
        selected,
        nearest: latest.nearest,
        cell_stop: latest.cell_stop,
    };
    inputs.scene(view, width as f32 / height as f32)
}

/// A driver with a bug: the simulated arm, but its `panic_at`-th reading panics.
pub struct BuggyDriver {
    arm: SimulatedArm,
    reads: u32,
    panic_at: u32,
}

impl BuggyDriver {
    /// The arm at home, panicking on reading `panic_at`.
    #[must_use]
    pub fn new(model: &ArmModel, panic_at: u32) -> Self {
        Self { arm: SimulatedArm::new(model, model.home), reads: 0, panic_at }
    }
}

impl JointHardware for BuggyDriver {
    fn read(&mut self) -> Result<JointReading, HardwareError> {
        self.reads += 1;
        assert!(self.reads != self.panic_at, "driver bug");
        self.arm.read()
    }
    fn write(&mut self, command: &JointCommand) -> Result<(), HardwareError> {
        self.arm.write(command)
    }
    fn elapse(&mut self, dt: f64) {
        self.arm.elapse(dt);
    }
}

/// Drives that stop answering (`HardwareError::Disconnected`) from one reading to another: the
/// simulated arm otherwise.
pub struct FlakyDrives {
    arm: SimulatedArm,
    reads: u32,
    down: std::ops::Range<u32>,
}

impl FlakyDrives {
    /// The arm at home; readings numbered `down` (from 1) fail.
    #[must_use]
    pub fn new(model: &ArmModel, down: std::ops::Range<u32>) -> Self {
        Self { arm: SimulatedArm::new(model, model.home), reads: 0, down }
    }
}

impl JointHardware for FlakyDrives {
    fn read(&mut self) -> Result<JointReading, HardwareError> {
        self.reads += 1;
        if self.down.contains(&self.reads) {
            Err(HardwareError::Disconnected)
        } else {
            self.arm.read()
        }
    }
    fn write(&mut self, command: &JointCommand) -> Result<(), HardwareError> {
        self.arm.write(command)
    }
    fn elapse(&mut self, dt: f64) {
        self.arm.elapse(dt);
    }
}
