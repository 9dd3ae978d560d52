//! The simulated arm: per joint a velocity loop with a first-order lag and an acceleration limit,
//! integrated at a fine step, mechanical stops at the joint limits, and encoders that resolve to
//! the servo model's resolution; like real drives it brakes to zero velocity when no command
//! renews the last within [`COMMAND_TIMEOUT_SECS`], and its readings carry its own clock. It
//! mirrors commands into state, which makes the controller testable without a robot.

use crate::robot::{ArmModel, Joints, ServoModel};

use super::{COMMAND_TIMEOUT_SECS, HardwareError, JointCommand, JointHardware, JointReading};

/// Integration step of the simulated dynamics, seconds.
const SIM_STEP_SECS: f64 = 0.000_5;

/// A simulated six-joint arm.
#[derive(Debug, Clone)]
pub struct SimulatedArm {
    servo: ServoModel,
    min: Joints,
    max: Joints,
    position: Joints,
    velocity: Joints,
    command: Joints,
    hard_stop: Option<usize>,
    /// The arm's own clock, seconds.
    time_secs: f64,
    /// When the last command came, on that clock.
    commanded_secs: f64,
}

impl SimulatedArm {
    /// An arm at rest at `q`.
    #[must_use]
    pub fn new(model: &ArmModel, q: Joints) -> Self {
        Self {
            servo: model.servo,
            min: model.min_limits(),
            max: model.max_limits(),
            position: q,
            velocity: Joints::zeros(),
            command: Joints::zeros(),
            hard_stop: None,
            time_secs: 0.0,
            commanded_secs: 0.0,
        }
    }

    /// The arm's own clock, seconds.
    #[must_use]
    pub fn time_secs(&self) -> f64 {
        self.time_secs
    }

    /// The velocity command the drives hold now (zero once it timed out).
    #[must_use]
    pub fn command(&self) -> Joints {
        self.command
    }

    /// The true joint positions (not quantised): what the tests check limits on.
    #[must_use]
    pub fn true_position(&self) -> Joints {
        self.position
    }

    /// The true joint velocities.
    #[must_use]
    pub fn true_velocity(&self) -> Joints {
        self.velocity
    }

    fn quantise(&self, q: &Joints) -> Joints {
        let r = self.servo.encoder_resolution_rad;
        q.map(|v| (v / r).round() * r)
    }
}

impl JointHardware for SimulatedArm {
    fn read(&mut self) -> Result<JointReading, HardwareError> {
        if let Some(joint) = self.hard_stop {
            return Err(HardwareError::HardStop { joint });
        }
        Ok(JointReading {
            position: self.quantise(&self.position),
            velocity: self.velocity,
            time_secs: self.time_secs,
        })
    }

    fn write(&mut self, command: &JointCommand) -> Result<(), HardwareError> {
        self.command = command.velocity;
        self.commanded_secs = self.time_secs;
        Ok(())
    }

    /// The mechanical stop's fault clears once the joint is back within its limits (the stop
    /// left it at the limit, at rest).
    fn clear_fault(&mut self) -> Result<(), HardwareError> {
        if let Some(joint) = self.hard_stop {
            let i = joint - 1;
            if self.position[i] < self.min[i] || self.position[i] > self.max[i] {
                return Err(HardwareError::HardStop { joint });
            }
        }
        self.hard_stop = None;
        self.command = Joints::zeros();
        Ok(())
    }

    fn elapse(&mut self, dt_secs: f64) {
        let steps = crate::control::periods::periods_in(dt_secs, SIM_STEP_SECS).max(1);
        let h = dt_secs / steps as f64;
        let blend = 1.0 - (-h / self.servo.lag_secs).exp();
        for _ in 0..steps {
            if self.time_secs - self.commanded_secs > COMMAND_TIMEOUT_SECS {
                // Nothing renewed the command: the drives brake by themselves.
                self.command = Joints::zeros();
            }
            self.time_secs += h;
            for i in 0..6 {
                let max_dv = self.servo.accel_rad_s2[i] * h;
                let dv = ((self.command[i] - self.velocity[i]) * blend).clamp(-max_dv, max_dv);
                self.velocity[i] += dv;
                self.position[i] += self.velocity[i] * h;
                if self.position[i] < self.min[i] || self.position[i] > self.max[i] {
                    self.position[i] = self.position[i].clamp(self.min[i], self.max[i]);
                    self.velocity[i] = 0.0;
                    self.hard_stop.get_or_insert(i + 1);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Commands `velocity` for `secs`, renewed every millisecond as a controller would.
    fn drive(arm: &mut SimulatedArm, velocity: Joints, secs: f64) {
        let steps = crate::control::periods::periods_in(secs, 0.001);
        for _ in 0..steps {
            arm.write(&JointCommand { velocity }).unwrap();
            arm.elapse(secs / steps as f64);
        }
    }

    #[test]
    fn velocity_follows_a_step_with_the_lag() {
        let model = ArmModel::rv80().unwrap();
        let mut arm = SimulatedArm::new(&model, model.home);
        // Joint 6 (600 deg/s² limit): a 0.1 rad/s step asks at most 5 rad/s², under the limit;
        // after one lag the velocity is 1 − 1/e ≈ 63 % of the step.
        let mut velocity = Joints::zeros();
        velocity[5] = 0.1;
        drive(&mut arm, velocity, model.servo.lag_secs);
        let v = arm.true_velocity()[5];
        assert!((v - 0.1 * (1.0 - (-1.0f64).exp())).abs() < 1e-3, "{v}");
        drive(&mut arm, velocity, 0.2);
        assert!((arm.true_velocity()[5] - 0.1).abs() < 1e-4);
    }

    #[test]
    fn a_large_step_is_acceleration_limited() {
        let model = ArmModel::rv80().unwrap();
        let mut arm = SimulatedArm::new(&model, model.home);
        let mut velocity = Joints::zeros();
        velocity[5] = 2.0;
        arm.write(&JointCommand { velocity }).unwrap();
        arm.elapse(0.02);
        let limit = 600f64.to_radians() * 0.02;
        assert!((arm.true_velocity()[5] - limit).abs() < 1e-9, "{}", arm.true_velocity()[5]);
    }

    #[test]
    fn drives_left_without_a_command_brake_to_rest_by_themselves() {
        let model = ArmModel::rv80().unwrap();
        let mut arm = SimulatedArm::new(&model, model.home);
        let mut velocity = Joints::zeros();
        velocity[0] = 0.5;
        arm.write(&JointCommand { velocity }).unwrap();
        // Renewed every 5 ms: it keeps its speed.
        for _ in 0..100 {
            arm.elapse(0.005);
            arm.write(&JointCommand { velocity }).unwrap();
        }
        assert!((arm.true_velocity()[0] - 0.5).abs() < 1e-6);
        let t0 = arm.read().unwrap().time_secs;
        // Then nothing: past the timeout the drives brake, within their deceleration.
        arm.elapse(COMMAND_TIMEOUT_SECS);
        assert!(arm.true_velocity()[0] > 0.49, "held until the timeout");
        arm.elapse(0.5);
        assert_eq!(arm.command(), Joints::zeros());
        assert!(arm.true_velocity()[0].abs() < 1e-6, "{}", arm.true_velocity()[0]);
        let t1 = arm.read().unwrap().time_secs;
        assert!(
            (t1 - t0 - COMMAND_TIMEOUT_SECS - 0.5).abs() < 1e-9,
            "readings carry the arm's time"
        );
    }

    #[test]
    fn encoders_resolve_to_a_thousandth_of_a_degree() {
        let model = ArmModel::rv80().unwrap();
        let mut q = model.home;
        q[0] = 0.123_456_789;
        let mut arm = SimulatedArm::new(&model, q);
        let read = arm.read().unwrap().position[0].to_degrees();
        assert!((read * 1000.0 - (read * 1000.0).round()).abs() < 1e-6);
        assert!((read - 0.123_456_789f64.to_degrees()).abs() <= 0.0005 + 1e-12);
    }

    #[test]
    fn a_joint_driven_into_its_stop_is_reported() {
        let model = ArmModel::rv80().unwrap();
        let mut arm = SimulatedArm::new(&model, model.home);
        let mut velocity = Joints::zeros();
        velocity[2] = 2.0;
        drive(&mut arm, velocity, 3.0);
        assert!(arm.true_position()[2] <= model.joints[2].max_rad);
        assert_eq!(arm.read(), Err(HardwareError::HardStop { joint: 3 }));
        assert_eq!(arm.clear_fault(), Ok(()));
        assert!(arm.read().is_ok(), "cleared");
    }
}
