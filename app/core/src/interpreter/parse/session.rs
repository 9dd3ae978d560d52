//! The session commands: MANCHE, ATTEND, HELP (ETAT, STOP, SAUVE and CHARGE need no parsing of
//! their own).

use super::{COMMANDS, Cursor};
use crate::interpreter::ast::Command;
use crate::interpreter::error::InterpretError;

/// `MANCHE s x [y [z]] [T secs]`.
pub fn manche(c: &mut Cursor<'_>) -> Result<Command, InterpretError> {
    let (stick, at) = c.index("a stick number, 1 to 4")?;
    if !(1..=4).contains(&stick) {
        return Err(at.error("MANCHE", "sticks are numbered 1 to 4"));
    }
    let mut axes = [0.0; 3];
    for (i, axis) in axes.iter_mut().enumerate() {
        if i > 0 && !c.peek_number() {
            break;
        }
        let (v, spot) = c.number("a deflection, −1 to 1")?;
        if !(-1.0..=1.0).contains(&v) {
            return Err(spot.error("MANCHE", "a deflection is −1 to 1"));
        }
        *axis = v;
    }
    let secs = if c.accept("T") {
        let (t, spot) = c.number("a duration in seconds")?;
        if !(t > 0.0 && t <= 3600.0) {
            return Err(spot.error("MANCHE", "a duration is more than 0 and at most 3600 s"));
        }
        Some(t)
    } else {
        None
    };
    Ok(Command::Manche { stick, axes, secs })
}

/// `ATTEND secs`.
pub fn attend(c: &mut Cursor<'_>) -> Result<Command, InterpretError> {
    let (t, spot) = c.number("a duration in seconds")?;
    if !(0.0..=3600.0).contains(&t) {
        return Err(spot.error("ATTEND", "a duration is 0 to 3600 s"));
    }
    Ok(Command::Attend(t))
}

/// `HELP [command]`.
pub fn help(c: &mut Cursor<'_>) -> Result<Command, InterpretError> {
    if c.at_end() {
        return Ok(Command::Help(None));
    }
    let (word, spot) = c.word("a command name")?;
    if !COMMANDS.contains(&word.as_str()) {
        return Err(spot.error("HELP", "no such command"));
    }
    Ok(Command::Help(Some(word)))
}
