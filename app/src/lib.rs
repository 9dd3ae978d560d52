//! teleassist: assisted teleoperation of a six-axis manipulator, after Llibre & Chrétien (CERT,
//! 1981). The GUI-free core (crate `teleassist-core`: the arm model and its kinematics
//! ([`robot`]), the paper's three control levels ([`control`]), the memory of space ([`memory`]),
//! the interpreter ([`interpreter`])), re-exported here with the command line (crate
//! `teleassist-cli`, [`cli`], not in the browser build) and the 3D view's content (crate
//! `teleassist-view`, re-exported in [`console`]); the workstation ([`console`]) and, built for
//! wasm32, the browser's entry points (`web`).

#[cfg(not(target_arch = "wasm32"))]
pub use teleassist_cli as cli;
#[cfg(feature = "workstation")]
pub mod console;
pub use teleassist_core::{cell, control, interpreter, memory, robot};
#[cfg(all(target_arch = "wasm32", feature = "workstation"))]
pub mod web;
