//! The interpreter (paper, part 2, II–IV): one command a line over the memory of space and the
//! controller. [`parse`] checks a line's form; [`Session`] carries it out against the memory and
//! the arm, and says what it did.

pub mod ast;
mod error;
pub mod help;
pub mod lexer;
pub mod parse;
pub mod script;
mod session;

pub use error::{InterpretError, Spot};
pub use session::report;
pub use session::{
    CoordinationSet, Group, MotionOutcome, Notice, SCRIPT_MOTION_LIMIT_SECS, Session, StickCommand,
    Waiting,
};
