//! The execution level (niveau exécution): joint servo loops on the joint-rate setpoints and the
//! acquisition of the encoders, every 5 ms, over a [`JointHardware`] — the only code that changes
//! for a real robot. [`SimulatedArm`] is the hardware of the simulation and the tests.

mod hardware;
mod servo;
mod simulated;

pub use hardware::{HardwareError, JointCommand, JointHardware, JointReading};
pub use servo::{FOLLOWING_ERROR_LIMIT_RAD, JointServo, ServoOutput};
pub use simulated::SimulatedArm;
