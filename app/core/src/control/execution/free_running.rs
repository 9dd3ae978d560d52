//! The simulated arm as a real one is: its time passes by itself. A thread of its own
//! integrates [`SimulatedArm`] on the wall clock every millisecond; the controller reads its
//! encoders and writes its drives through lock-free latest-value slots, and its
//! [`JointHardware::elapse`] does nothing. Its drives keep the simulated arm's command timeout,
//! so a controller whose loop hangs or dies leaves it braking to rest by itself, as real drives
//! do. What the arm truly does can be read from any thread ([`ArmProbe`]): the network node runs
//! on it, and the tests read it to see what the arm did, not what the controller meant.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use super::{HardwareError, JointCommand, JointHardware, JointReading, SimulatedArm};
use crate::robot::Joints;

/// How often the arm's thread integrates it.
const STEP: Duration = Duration::from_millis(1);
/// The longest span one integration covers (a thread that was not scheduled for a while does
/// not jump the arm).
const MAX_STEP_SECS: f64 = 0.01;
/// How long a REPRISE waits for the arm's thread to clear the drives' fault (a few of its
/// steps, well under the drives' command timeout).
const CLEAR_WAIT: Duration = Duration::from_millis(5);

/// What the arm truly did, as its thread last integrated it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrueState {
    /// Joint positions, radians (not quantised).
    pub position: Joints,
    /// Joint velocities, rad/s.
    pub velocity: Joints,
    /// The velocity command the drives hold (zero once it timed out).
    pub command: Joints,
    /// The arm's clock, seconds.
    pub time_secs: f64,
}

/// Reads the free-running arm's true state from any thread.
#[derive(Debug, Clone)]
pub struct ArmProbe(Arc<Mutex<TrueState>>);

impl ArmProbe {
    /// The arm's true state now.
    #[must_use]
    pub fn read(&self) -> TrueState {
        *self.0.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
    }
}

/// A simulated arm that runs on the wall clock in a thread of its own.
pub struct FreeRunningArm {
    commands: triple_buffer::Input<(u64, JointCommand)>,
    readings: triple_buffer::Output<Result<JointReading, HardwareError>>,
    written: u64,
    /// Fault clearings asked for, and done.
    clears_asked: Arc<AtomicU64>,
    clears_done: Arc<AtomicU64>,
    running: Arc<AtomicBool>,
    probe: ArmProbe,
    thread: Option<JoinHandle<()>>,
}

impl FreeRunningArm {
    /// Starts `arm` running by itself.
    ///
    /// # Errors
    /// The operating system's error when its thread cannot be spawned.
    pub fn spawn(mut arm: SimulatedArm) -> std::io::Result<Self> {
        let initial = JointCommand { velocity: Joints::zeros() };
        let (commands, mut command_rx) = triple_buffer::triple_buffer(&(0, initial));
        let (mut reading_tx, readings) = triple_buffer::triple_buffer(&arm.read());
        let truth = |a: &SimulatedArm| TrueState {
            position: a.true_position(),
            velocity: a.true_velocity(),
            command: a.command(),
            time_secs: a.time_secs(),
        };
        let probe = ArmProbe(Arc::new(Mutex::new(truth(&arm))));
        let running = Arc::new(AtomicBool::new(true));
        let (clears_asked, clears_done) =
            (Arc::new(AtomicU64::new(0)), Arc::new(AtomicU64::new(0)));
        let thread = {
            let (probe, running) = (probe.clone(), Arc::clone(&running));
            let (asked, done) = (Arc::clone(&clears_asked), Arc::clone(&clears_done));
            std::thread::Builder::new().name("teleassist-arm".to_owned()).spawn(move || {
                // The arm's own time runs at the controller's priority where the user may have
                // one: a busy machine must not starve the arm the controller reads.
                let _ = crate::control::runtime::take_realtime_priority();
                let mut seen = 0;
                let mut last = Instant::now();
                while running.load(Ordering::Relaxed) {
                    std::thread::sleep(STEP);
                    let now = Instant::now();
                    let dt = now.duration_since(last).as_secs_f64().min(MAX_STEP_SECS);
                    last = now;
                    command_rx.update();
                    let (n, command) = *command_rx.output_buffer();
                    if n != seen {
                        seen = n;
                        let _ = arm.write(&command);
                    }
                    let wanted = asked.load(Ordering::SeqCst);
                    if wanted != done.load(Ordering::SeqCst) {
                        let _ = arm.clear_fault();
                        done.store(wanted, Ordering::SeqCst);
                    }
                    arm.elapse(dt);
                    reading_tx.write(arm.read());
                    if let Ok(mut state) = probe.0.lock() {
                        *state = truth(&arm);
                    }
                }
            })?
        };
        Ok(Self {
            commands,
            readings,
            written: 0,
            clears_asked,
            clears_done,
            running,
            probe,
            thread: Some(thread),
        })
    }

    /// A probe of what the arm truly does, for any thread.
    #[must_use]
    pub fn probe(&self) -> ArmProbe {
        self.probe.clone()
    }
}

impl JointHardware for FreeRunningArm {
    fn read(&mut self) -> Result<JointReading, HardwareError> {
        *self.readings.read()
    }

    fn write(&mut self, command: &JointCommand) -> Result<(), HardwareError> {
        self.written += 1;
        self.commands.write((self.written, *command));
        Ok(())
    }

    /// Asks the arm's thread to clear the drives' fault and waits a moment for it (REPRISE).
    fn clear_fault(&mut self) -> Result<(), HardwareError> {
        let asked = self.clears_asked.fetch_add(1, Ordering::SeqCst) + 1;
        let start = Instant::now();
        let late = || start.elapsed() > CLEAR_WAIT;
        while self.clears_done.load(Ordering::SeqCst) < asked {
            if late() {
                return Err(HardwareError::Disconnected);
            }
            std::thread::sleep(Duration::from_micros(100));
        }
        // The reading to be had now may be the one written before the clear: the next one is
        // after it.
        let seen = self.readings.read().map_or(f64::NEG_INFINITY, |r| r.time_secs);
        loop {
            let reading = *self.readings.read();
            if reading.as_ref().map_or(true, |r| r.time_secs > seen) {
                return reading.map(|_| ());
            }
            if late() {
                return Err(HardwareError::Disconnected);
            }
            std::thread::sleep(Duration::from_micros(100));
        }
    }

    /// Its time passes by itself.
    fn elapse(&mut self, _dt_secs: f64) {}
}

impl Drop for FreeRunningArm {
    fn drop(&mut self) {
        self.running.store(false, Ordering::Relaxed);
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::execution::COMMAND_TIMEOUT_SECS;
    use crate::robot::ArmModel;

    #[test]
    fn its_time_passes_by_itself_and_left_alone_it_brakes_to_rest() {
        let model = ArmModel::rv80().unwrap();
        let mut arm = FreeRunningArm::spawn(SimulatedArm::new(&model, model.home)).unwrap();
        let probe = arm.probe();
        let t0 = arm.read().unwrap().time_secs;
        let mut velocity = Joints::zeros();
        velocity[0] = 0.4;
        // A controller writing every 5 ms for 0.3 s.
        for _ in 0..60 {
            arm.write(&JointCommand { velocity }).unwrap();
            std::thread::sleep(Duration::from_millis(5));
        }
        let moving = probe.read();
        assert!(moving.velocity[0] > 0.3, "it follows its command: {}", moving.velocity[0]);
        assert!(arm.read().unwrap().time_secs - t0 > 0.25, "its clock runs on the wall's");
        // Then the controller's loop stops: nothing renews the command.
        let stopped_writing = Instant::now();
        let rest = loop {
            let s = probe.read();
            if s.velocity[0].abs() < 1e-4 {
                break stopped_writing.elapsed().as_secs_f64();
            }
            assert!(stopped_writing.elapsed() < Duration::from_secs(2), "still turning: {s:?}");
            std::thread::sleep(Duration::from_millis(1));
        };
        // The timeout, then braking at joint 1's deceleration, and the lag's own pace below it
        // (from 0.4 rad/s to 1e-4 takes ln 4000 ≈ 8.3 lags).
        let braking = 0.4 / model.servo.accel_rad_s2[0] + 10.0 * model.servo.lag_secs;
        assert!(rest < COMMAND_TIMEOUT_SECS + braking + 0.05, "at rest {rest} s after");
        assert_eq!(probe.read().command, Joints::zeros());
    }
}
