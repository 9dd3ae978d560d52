//! teleassist: assisted teleoperation of a six-axis manipulator, after Llibre & Chrétien (CERT,
//! 1981). The arm model and its kinematics ([`robot`]), the paper's three control levels
//! ([`control`]) and the command line ([`cli`]).

pub mod cli;
pub mod console;
pub mod control;
pub mod interpreter;
pub mod memory;
pub mod robot;
