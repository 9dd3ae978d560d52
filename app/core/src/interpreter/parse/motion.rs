//! The automatic motions: COINCI and ARTIC.

use super::Cursor;
use crate::interpreter::ast::Command;
use crate::interpreter::error::InterpretError;

/// `COINCI [MP ij MA kl] [TP mm TA op] [V uu]`, the pairs in either order.
pub fn coinci(c: &mut Cursor<'_>) -> Result<Command, InterpretError> {
    let mut points = None;
    let mut trihedra = None;
    loop {
        let spot = c.spot();
        match c.peek_word() {
            Some("MP") if points.is_none() => {
                let mp = c.reference(&["MP"])?;
                let ma = c.reference(&["MA"])?;
                points = Some((mp, ma));
            }
            Some("TP") if trihedra.is_none() => {
                let tp = c.reference(&["TP"])?;
                let ta = c.reference(&["TA"])?;
                trihedra = Some((tp, ta));
            }
            Some("MP" | "TP") => return Err(spot.error("COINCI", "this pair is given twice")),
            _ => break,
        }
    }
    let options = c.options(0)?;
    if points.is_none() && trihedra.is_none() {
        return Err(c.error("MP ij MA kl or TP mm TA op expected"));
    }
    Ok(Command::Coinci { points, trihedra, options })
}

/// `ARTIC q1 q2 q3 q4 q5 q6 [V uu]`, degrees.
pub fn artic(c: &mut Cursor<'_>) -> Result<Command, InterpretError> {
    let mut q = [0.0; 6];
    let mut spots = Vec::with_capacity(6);
    for (i, v) in q.iter_mut().enumerate() {
        let (value, spot) = c.number(&format!("q{} (degrees)", i + 1))?;
        *v = value;
        spots.push(spot);
    }
    let options = c.options(0)?;
    Ok(Command::Artic { q, spots, options })
}
