//! The joint servo: tracks the coordination level's joint reference with velocity feed-forward,
//! a compensation of the drives' lag, and a proportional correction on the encoder error; watches
//! the following error.

use crate::robot::{ArmModel, Joints};

use super::{JointCommand, JointReading};

/// A following error above this (radians, 5°) on any joint is a fault: the arm is not where the
/// controller believes it is.
pub const FOLLOWING_ERROR_LIMIT_RAD: f64 = 0.087_266_462_599_716_48;

/// Proportional gain on the position error, 1/s.
const POSITION_GAIN_PER_S: f64 = 25.0;

/// The servo's state: the previous reference rate, for the lag compensation.
#[derive(Debug, Clone)]
pub struct JointServo {
    lag_secs: f64,
    speed_limits: Joints,
    previous_rate: Joints,
}

/// What one servo update gives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServoOutput {
    /// The setpoints for the drives.
    pub command: JointCommand,
    /// The joint with the largest following error, and that error (radians).
    pub worst_error: (usize, f64),
}

impl JointServo {
    /// A servo for this arm.
    #[must_use]
    pub fn new(model: &ArmModel) -> Self {
        Self {
            lag_secs: model.servo.lag_secs,
            speed_limits: model.speed_limits(),
            previous_rate: Joints::zeros(),
        }
    }

    /// Forgets the previous reference rate (after a stop or a fault).
    pub fn reset(&mut self) {
        self.previous_rate = Joints::zeros();
    }

    /// Poisons the servo's memory with a NaN (the controller's tests of its own checks).
    #[cfg(test)]
    pub(crate) fn poison_for_tests(&mut self) {
        self.previous_rate[2] = f64::NAN;
    }

    /// One update: v = q̇_ref + τ·q̈_ref + k·(q_ref − q), clamped to each joint's speed limit.
    #[must_use]
    pub fn update(
        &mut self,
        reference: &Joints,
        reference_rate: &Joints,
        reading: &JointReading,
        dt_secs: f64,
    ) -> ServoOutput {
        let accel = (reference_rate - self.previous_rate) / dt_secs;
        self.previous_rate = *reference_rate;
        let error = reference - reading.position;
        let mut velocity = reference_rate + accel * self.lag_secs + error * POSITION_GAIN_PER_S;
        for i in 0..6 {
            velocity[i] = velocity[i].clamp(-self.speed_limits[i], self.speed_limits[i]);
        }
        let worst = error.iamax();
        ServoOutput { command: JointCommand { velocity }, worst_error: (worst, error[worst].abs()) }
    }
}
