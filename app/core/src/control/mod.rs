//! The paper's three control levels, in the order data flows: [`strategy`] guides R_A in space,
//! [`coordination`] inverts the kinematics, [`execution`] runs the joint servos over the arm's
//! hardware (here simulated); [`runtime`] runs them in a worker behind a message interface.

pub mod coordination;
pub mod execution;
pub mod periods;
pub mod runtime;
pub mod sticks;
pub mod strategy;
