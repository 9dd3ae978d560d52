//! The execution level (niveau exécution): joint servo loops on the joint-rate setpoints and the
//! acquisition of the encoders, every 5 ms, over a [`JointHardware`] — the only code that changes
//! for a real robot. [`SimulatedArm`] is the hardware of the simulation and the tests;
//! [`FreeRunningArm`] runs it on the wall clock in a thread of its own, as a real arm runs.

mod free_running;
mod hardware;
mod servo;
mod simulated;

pub use free_running::{ArmProbe, FreeRunningArm, TrueState};
pub use hardware::{
    COMMAND_TIMEOUT_SECS, HardwareError, JointCommand, JointHardware, JointReading,
};
pub use servo::{FOLLOWING_ERROR_LIMIT_RAD, JointServo, ServoOutput};
pub use simulated::SimulatedArm;
