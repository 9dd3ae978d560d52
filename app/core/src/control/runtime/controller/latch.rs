//! What holds the arm, and what lets it go again: the latched protective stop (STOP, IEC 60204-1
//! category 2: the reference freezes and the drives hold position), REPRISE, which clears the
//! stop and a fault whose cause is gone, and the checks that every number crossing a level
//! inside the controller is finite (a NaN passes every limiter: `f64::max`, `min`, `clamp`), each
//! a fault that holds the arm.

use super::Controller;
use crate::control::coordination::Setpoint;
use crate::control::execution::{JointHardware, JointReading};
use crate::control::runtime::{Event, Fault, Level, MotionState};
use crate::robot::Joints;

/// Whether every joint value is finite.
pub(super) fn finite(q: &Joints) -> bool {
    q.iter().all(|v| v.is_finite())
}

/// Whether a reading is finite.
pub(super) fn finite_reading(r: &JointReading) -> bool {
    finite(&r.position) && finite(&r.velocity)
}

/// Whether a setpoint is finite.
pub(super) fn finite_setpoint(s: &Setpoint) -> bool {
    match s {
        Setpoint::Hold => true,
        Setpoint::Twist { twist, point_in_ra } => twist
            .linear
            .iter()
            .chain(twist.angular.iter())
            .chain(point_in_ra.iter())
            .all(|v| v.is_finite()),
        Setpoint::JointRates(q) => finite(q),
    }
}

impl<H: JointHardware> Controller<H> {
    /// Takes a protective stop, latched: the motion under way ends, the sticks are released, the
    /// reference freezes and the drives hold it until [`crate::control::runtime::Request::Resume`].
    /// `seq` is the out-of-band stop request's number (the port's count), reported in the
    /// snapshot once taken; the stop epoch advances whether or not a stop was latched already.
    pub fn protective_stop(&mut self, seq: u64) {
        self.snapshot.stop_seq = self.snapshot.stop_seq.max(seq);
        self.latch();
    }

    /// Latches a protective stop and advances the stop epoch (a STOP, the cell's stop, the
    /// lease's).
    pub(super) fn latch(&mut self) {
        self.sticks.release_all();
        if let Some(old) = self.active.take() {
            self.push(Event::Stopped(old.id));
            self.snapshot.motion_state = MotionState::Stopped;
        }
        self.end_motion();
        self.snapshot.stopped = true;
        self.snapshot.stop_epoch += 1;
        self.snapshot.stop_time_secs = self.snapshot.time_secs;
        self.push(Event::ProtectiveStop(self.snapshot.stop_epoch));
    }

    /// The operator's console fell silent while it held control (the thread's own watch, so
    /// that no host loop stands between the silence and the stop): a protective stop, latched.
    pub fn holder_silent(&mut self) {
        self.latch();
        self.push(Event::HolderSilent);
    }

    /// REPRISE from stop epoch `epoch`: clears the protective stop, and the fault if its cause is
    /// gone (the hardware's own fault cleared, a finite reading); the arm's measured position
    /// becomes the reference once the reference has braked to rest, so that an arm that came to
    /// rest elsewhere stays where it is. A REPRISE naming another epoch changes nothing.
    pub(super) fn resume(&mut self, epoch: u64) {
        let current = self.snapshot.stop_epoch;
        if epoch != current {
            // A latch came since the console last looked: the stop stands.
            return self.push(Event::ResumeOutdated { named: epoch, current });
        }
        if let Some(fault) = self.snapshot.fault
            && let Err(refused) = self.clear_fault(fault)
        {
            return self.push(Event::ResumeRefused(refused));
        }
        // Once the reference has braked to rest, the arm is where it came to rest, not where
        // the reference froze: that becomes the reference (a braked arm never snaps back). A
        // reference still braking is left to brake, the arm following it.
        if self.snapshot.stopped && self.coordination.rate().amax() < 1e-12 {
            let measured = self.snapshot.joints;
            self.coordination.reset(measured);
            self.servo.reset();
        }
        self.snapshot.stopped = false;
        self.snapshot.cell_stop = None;
        self.sticks.release_all();
        self.ramp.reset();
        self.push(Event::Resumed);
    }

    fn clear_fault(&mut self, fault: Fault) -> Result<(), Fault> {
        if matches!(
            fault,
            Fault::Panicked | Fault::WorkerGone | Fault::WorkerSilent | Fault::NodeSilent
        ) {
            return Err(fault);
        }
        self.hardware.clear_fault().map_err(Fault::Hardware)?;
        let reading = self.hardware.read().map_err(Fault::Hardware)?;
        if !finite_reading(&reading) {
            return Err(Fault::NonFinite(Level::Reading));
        }
        self.coordination.reset(reading.position);
        self.servo.reset();
        self.snapshot.fault = None;
        Ok(())
    }

    /// A non-finite number at `level`: hold the arm.
    pub(super) fn non_finite(&mut self, level: Level) {
        self.fault(Fault::NonFinite(level));
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::Vector3;

    use super::*;
    use crate::control::execution::{HardwareError, JointCommand, SimulatedArm};
    use crate::control::runtime::{ControllerConfig, Motion, Request};
    use crate::control::strategy::CoincideGoal;
    use crate::robot::ArmModel;

    /// The simulated arm, whose readings turn to NaN when asked.
    struct Poisoned {
        arm: SimulatedArm,
        nan: bool,
    }

    impl JointHardware for Poisoned {
        fn read(&mut self) -> Result<JointReading, HardwareError> {
            let mut r = self.arm.read()?;
            if self.nan {
                r.velocity[3] = f64::NAN;
            }
            Ok(r)
        }
        fn write(&mut self, command: &JointCommand) -> Result<(), HardwareError> {
            self.arm.write(command)
        }
        fn elapse(&mut self, dt: f64) {
            self.arm.elapse(dt);
        }
    }

    fn moving() -> Controller<Poisoned> {
        let model = ArmModel::rv80().unwrap();
        let arm = Poisoned { arm: SimulatedArm::new(&model, model.home), nan: false };
        let mut c = Controller::new(model.clone(), ControllerConfig::default(), arm).unwrap();
        let s = c.snapshot();
        let goal = CoincideGoal {
            point_in_ra: model.gripper_centre_in_ra,
            target: s.tool + Vector3::new(0.0, 0.3, -0.2),
            rotation: s.rotation,
            speed_fraction: 0.5,
        };
        c.handle(&Request::Motion { id: 1, motion: Motion::Coincide(goal) });
        // 101 ticks: the next one is not a strategy tick, so the execution level sees first.
        for _ in 0..101 {
            c.tick();
        }
        assert!(c.snapshot().tool_speed_m_s > 0.05, "not moving");
        c
    }

    /// Runs a second and checks the fault, that the arm came to rest and that no NaN got out.
    fn held_by(mut c: Controller<Poisoned>, level: Level) {
        for _ in 0..200 {
            c.tick();
        }
        let s = c.snapshot();
        assert_eq!(s.fault, Some(Fault::NonFinite(level)));
        assert!(s.joints.iter().all(|v| v.is_finite()), "a NaN in the snapshot");
        let v = c.hardware().arm.true_velocity();
        assert!(v.iter().all(|w| w.is_finite() && w.abs() < 1e-3), "the arm still turns: {v}");
    }

    #[test]
    fn readings_that_stop_moving_on_are_held_then_a_fault_after_15_ms() {
        // The drives answer with the same reading, its time frozen, from the start.
        struct Frozen(JointReading);
        impl JointHardware for Frozen {
            fn read(&mut self) -> Result<JointReading, HardwareError> {
                Ok(self.0)
            }
            fn write(&mut self, _: &JointCommand) -> Result<(), HardwareError> {
                Ok(())
            }
            fn elapse(&mut self, _: f64) {}
        }
        let model = ArmModel::rv80().unwrap();
        let reading = SimulatedArm::new(&model, model.home).read().unwrap();
        let mut c = Controller::new(model, ControllerConfig::default(), Frozen(reading)).unwrap();
        // The first reading is new; the three after it are held.
        for _ in 0..4 {
            c.tick();
        }
        assert_eq!(c.snapshot().fault, None, "a late driver is not a dead one");
        c.tick();
        assert_eq!(c.snapshot().fault, Some(Fault::Hardware(HardwareError::Stale)));
    }

    #[test]
    fn reprise_after_a_stop_takes_the_measured_joints_as_the_reference() {
        let mut c = moving();
        c.protective_stop(1);
        // Braked to rest: the reference still, the arm where it came to rest.
        for _ in 0..200 {
            c.tick();
        }
        assert!(c.coordination.rate().amax() < 1e-12, "the reference at rest");
        let measured = c.snapshot().joints;
        assert_ne!(c.coordination.reference(), measured, "the encoders resolve 0.001°");
        let epoch = c.snapshot().stop_epoch;
        c.handle(&Request::Resume { epoch });
        assert!(!c.snapshot().stopped);
        assert_eq!(c.coordination.reference(), measured);
    }

    #[test]
    fn a_nan_reading_is_a_fault_that_holds_the_arm() {
        let mut c = moving();
        c.hardware.nan = true;
        held_by(c, Level::Reading);
    }

    #[test]
    fn a_nan_setpoint_of_the_strategy_level_is_a_fault() {
        let mut c = moving();
        // Past admission (which refuses it): a goal turned NaN inside.
        if let Some(super::super::Active { motion: Motion::Coincide(goal), .. }) = c.active.as_mut()
        {
            goal.target.x = f64::NAN;
        }
        held_by(c, Level::Strategy);
    }

    #[test]
    fn a_nan_joint_reference_of_the_coordination_level_is_a_fault() {
        let mut c = moving();
        let mut q = c.coordination.reference();
        q[4] = f64::NAN;
        c.coordination.reset(q);
        held_by(c, Level::Coordination);
    }

    #[test]
    fn a_nan_drive_command_of_the_execution_level_is_a_fault() {
        let mut c = moving();
        // The servo's own state poisoned: its command turns NaN.
        c.servo.poison_for_tests();
        held_by(c, Level::Execution);
    }
}
