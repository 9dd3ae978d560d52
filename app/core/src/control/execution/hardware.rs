//! The hardware interface of the execution level, in the manner of ros2_control: `read` the
//! encoders, compute, `write` the velocity setpoints. A real arm's driver implements it; so does
//! the simulated arm. The contract has two parts the controller relies on for safety: a reading
//! carries the time it was taken (a reading that does not move on is a drive that stopped
//! answering), and the drives stop by themselves when no command renews the last within
//! [`COMMAND_TIMEOUT_SECS`] (a controller that hangs or dies leaves no arm moving).

use thiserror::Error;

use crate::robot::Joints;

/// What the encoders say.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointReading {
    /// Joint positions, radians, as resolved by the encoders.
    pub position: Joints,
    /// Joint velocities, radians per second.
    pub velocity: Joints,
    /// When the encoders were read, seconds on the hardware's own clock (only its differences
    /// mean anything): it moves on with every reading.
    pub time_secs: f64,
}

/// How long the drives hold a velocity command that nothing renews, seconds: past it they
/// brake to zero velocity by themselves, within their deceleration limits. The controller
/// writes every execution period (5 ms); four periods leave room for a late tick.
pub const COMMAND_TIMEOUT_SECS: f64 = 0.020;

/// The velocity setpoints sent to the drives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointCommand {
    /// Joint velocity setpoints, radians per second.
    pub velocity: Joints,
}

/// A failure of the hardware link or of a drive.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Error, serde::Serialize, serde::Deserialize)]
pub enum HardwareError {
    /// A joint ran into its mechanical stop.
    #[error("joint {joint} hit its mechanical stop")]
    HardStop {
        /// Joint number, 1 to 6.
        joint: usize,
    },
    /// The drives stopped answering.
    #[error("the drives stopped answering")]
    Disconnected,
    /// The encoders' readings stopped moving on: the same time several periods in a row.
    #[error("the encoders' readings stopped moving on (the same reading several periods in a row)")]
    Stale,
}

/// A six-joint arm's drives and encoders.
///
/// A driver must stop the drives (brake to zero velocity within their limits) when no
/// [`JointHardware::write`] renews the last command within [`COMMAND_TIMEOUT_SECS`], by itself:
/// the controller's own loop may be the thing that stopped.
pub trait JointHardware: Send {
    /// Reads the encoders.
    ///
    /// # Errors
    /// [`HardwareError`] when the reading cannot be had or a drive reports a fault.
    fn read(&mut self) -> Result<JointReading, HardwareError>;

    /// Sends velocity setpoints to the drives; they hold them until the next write, and
    /// [`COMMAND_TIMEOUT_SECS`] at most.
    ///
    /// # Errors
    /// [`HardwareError`] when the setpoints cannot be delivered.
    fn write(&mut self, command: &JointCommand) -> Result<(), HardwareError>;

    /// Clears the drives' own fault (REPRISE), where its cause is gone.
    ///
    /// # Errors
    /// [`HardwareError`] when the fault cannot be cleared.
    fn clear_fault(&mut self) -> Result<(), HardwareError> {
        Ok(())
    }

    /// Lets `dt_secs` of the arm's time pass. A simulation integrates its dynamics here; a real
    /// arm's driver does nothing, its time passes by itself.
    fn elapse(&mut self, dt_secs: f64);
}
