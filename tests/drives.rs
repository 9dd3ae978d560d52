//! The drives' own contract with the controller (issue 22): a controller whose loop hangs leaves
//! no arm moving. The simulated arm runs on the wall clock in its own thread, as a real arm; the
//! controller's loop is hung by its driver's reading; the arm's own probe (what it truly did,
//! not what the controller meant) shows it braked to rest within the command timeout and its
//! braking. And a loop that falls behind skips the ticks whose time has passed: never two ticks
//! closer than half a period.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use teleassist::control::execution::{
    COMMAND_TIMEOUT_SECS, FreeRunningArm, HardwareError, JointCommand, JointHardware, JointReading,
    SimulatedArm,
};
use teleassist::control::runtime::{
    Clock, Controller, ControllerConfig, ControllerPort, ControllerThread, Motion, Request,
};
use teleassist::control::strategy::JointGoal;
use teleassist_tests::rv80;

/// The free-running arm, whose reading hangs the controller's loop while `hang` is set, and
/// which notes when each reading was taken.
struct Hangs {
    arm: FreeRunningArm,
    hang: Arc<AtomicBool>,
    reads: Arc<std::sync::Mutex<Vec<Instant>>>,
}

impl JointHardware for Hangs {
    fn read(&mut self) -> Result<JointReading, HardwareError> {
        while self.hang.load(Ordering::SeqCst) {
            std::thread::sleep(Duration::from_millis(1));
        }
        if let Ok(mut reads) = self.reads.lock() {
            reads.push(Instant::now());
        }
        self.arm.read()
    }
    fn write(&mut self, command: &JointCommand) -> Result<(), HardwareError> {
        self.arm.write(command)
    }
    fn elapse(&mut self, dt: f64) {
        self.arm.elapse(dt);
    }
}

#[test]
fn drives_left_by_a_hung_controller_brake_to_rest_by_themselves() {
    let model = rv80();
    let arm = FreeRunningArm::spawn(SimulatedArm::new(&model, model.home)).unwrap();
    let probe = arm.probe();
    let hang = Arc::new(AtomicBool::new(false));
    let reads = Arc::new(std::sync::Mutex::new(Vec::new()));
    let hardware = Hangs { arm, hang: Arc::clone(&hang), reads: Arc::clone(&reads) };
    let controller = Controller::new(model.clone(), ControllerConfig::default(), hardware).unwrap();
    let mut thread = ControllerThread::spawn(controller, Clock::RealTime, 0).unwrap();
    let mut q = model.home;
    q[0] += 2.0;
    let motion = Motion::Joints(JointGoal { q, speed_fraction: 0.5 });
    thread.send(Request::Motion { id: 1, motion }).unwrap();
    let start = Instant::now();
    while probe.read().velocity[0] < 0.5 {
        assert!(start.elapsed() < Duration::from_secs(5), "not moving: {:?}", probe.read());
        std::thread::sleep(Duration::from_millis(2));
    }
    // The controller's loop hangs: no command renews the last.
    hang.store(true, Ordering::SeqCst);
    let hung = Instant::now();
    let v = probe.read().velocity[0];
    let rest = loop {
        let s = probe.read();
        if s.velocity.amax() < 1e-4 {
            break hung.elapsed().as_secs_f64();
        }
        assert!(hung.elapsed() < Duration::from_secs(3), "still turning: {s:?}");
        std::thread::sleep(Duration::from_millis(1));
    };
    // The timeout, then braking at joint 1's deceleration and the lag down to 1e-4 rad/s.
    let braking = v / model.servo.accel_rad_s2[0] + (v / 1e-4).ln() * model.servo.lag_secs;
    println!("at rest {:.0} ms after the loop hung from {v:.2} rad/s", rest * 1e3);
    assert!(rest < COMMAND_TIMEOUT_SECS + braking + 0.05, "at rest {rest:.3} s after");
    assert!(probe.read().command.amax() == 0.0, "the drives dropped the stale command");
    hang.store(false, Ordering::SeqCst);
    // The loop comes back 0.3 s late: the ticks it missed are skipped, not run in a burst.
    std::thread::sleep(Duration::from_millis(200));
    let late = thread.latest().timing.skipped;
    assert!(late >= 20, "the ticks of the hang are skipped and counted: {late}");
    let reads = reads.lock().unwrap().clone();
    let since: Vec<_> = reads.iter().filter(|t| **t > hung).collect();
    let closest = since.windows(2).map(|w| w[1].duration_since(*w[0])).min().unwrap();
    assert!(closest > Duration::from_micros(2500), "two ticks {closest:?} apart: a burst");
    thread.shutdown();
}
