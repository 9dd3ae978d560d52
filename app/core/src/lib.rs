//! teleassist's core, free of any GUI: the arm model and its kinematics ([`robot`]), the paper's
//! three control levels behind their message interface ([`control`]), the memory of space
//! ([`memory`]), the interpreter ([`interpreter`]) and the work cell's geometry ([`cell`]). The workstation, the command line and the
//! browser's page build on it; so does the controller's Web Worker, which needs nothing else.

pub mod cell;
pub mod control;
pub mod interpreter;
pub mod memory;
pub mod robot;
