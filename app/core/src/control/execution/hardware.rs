//! The hardware interface of the execution level, in the manner of ros2_control: `read` the
//! encoders, compute, `write` the velocity setpoints. A real arm's driver implements it; so does
//! the simulated arm.

use thiserror::Error;

use crate::robot::Joints;

/// What the encoders say.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointReading {
    /// Joint positions, radians, as resolved by the encoders.
    pub position: Joints,
    /// Joint velocities, radians per second.
    pub velocity: Joints,
}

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
}

/// A six-joint arm's drives and encoders.
pub trait JointHardware: Send {
    /// Reads the encoders.
    ///
    /// # Errors
    /// [`HardwareError`] when the reading cannot be had or a drive reports a fault.
    fn read(&mut self) -> Result<JointReading, HardwareError>;

    /// Sends velocity setpoints to the drives.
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
