//! The space memory commands: EDITAB, SUPTAB, DEFIPT, DEFITR, MODIPT, MODITR (the work cell's own,
//! DEFIOB and the others, are in `cell`).

use super::Cursor;
use crate::interpreter::ast::{Command, PointDef, TrihedronDef};
use crate::interpreter::error::InterpretError;

type Parsed = Result<Command, InterpretError>;

/// `EDITAB {PT|TR} {AB|PI}`, `EDITAB OB`.
pub fn editab(c: &mut Cursor<'_>) -> Parsed {
    let (what, _) = c.choice(&["PT", "TR", "OB"])?;
    if what == "OB" {
        return Ok(Command::EditabOb);
    }
    let (frame, _) = c.choice(&["AB", "PI"])?;
    Ok(Command::Editab { points: what == "PT", absolute: frame == "AB" })
}

/// `SUPTAB {M|T} {A|P} ij`, `SUPTAB OB ij`.
pub fn suptab(c: &mut Cursor<'_>) -> Parsed {
    if c.peek_word() == Some("OB") {
        return Ok(Command::Suptab(c.obstacle(false)?));
    }
    let (kind, _) = c.choice(&["M", "T", "OB"])?;
    Ok(Command::Suptab(c.short_reference(kind == "M")?))
}

fn three(c: &mut Cursor<'_>, what: [&str; 3]) -> Result<[f64; 3], InterpretError> {
    let (a, _) = c.number(what[0])?;
    let (b, _) = c.number(what[1])?;
    let (d, _) = c.number(what[2])?;
    Ok([a, b, d])
}

/// `DEFIPT {AB|PI} CO [x y z]`, `DEFIPT AB AP MP kl`, `DEFIPT PI AP MA kl`,
/// `DEFIPT {AB|PI} {A|P} ij {X|Y|Z} ±uvw`.
pub fn defipt(c: &mut Cursor<'_>) -> Parsed {
    let (frame, _) = c.choice(&["AB", "PI"])?;
    let absolute = frame == "AB";
    let def = match c.peek_word() {
        Some("CO") => {
            c.accept("CO");
            if c.at_end() {
                PointDef::Coordinates(None)
            } else {
                PointDef::Coordinates(Some(three(c, ["x (mm)", "y (mm)", "z (mm)"])?))
            }
        }
        Some("AP") => {
            c.accept("AP");
            // Teaching goes from the other space: an OT point for AB, an absolute point for PI.
            PointDef::Teach(c.reference(if absolute { &["MP"] } else { &["MA"] })?)
        }
        Some("A" | "P") => {
            let source = c.short_reference(true)?;
            let axis = c.axis()?;
            let (amount, _) = c.number("the shift in mm")?;
            PointDef::Shift(source, axis, amount)
        }
        _ => return Err(c.error("CO, AP, A or P expected")),
    };
    Ok(Command::Defipt { absolute, def })
}

/// `DEFITR {AB|PI} CO ψ θ φ`, `… CO2 α β γ`, `DEFITR AB AP TP kl`, `DEFITR PI AP TA kl`,
/// `DEFITR {AB|PI} {A|P} ij {X|Y|Z} ±uvw`.
pub fn defitr(c: &mut Cursor<'_>) -> Parsed {
    let (frame, _) = c.choice(&["AB", "PI"])?;
    let absolute = frame == "AB";
    let def = match c.peek_word() {
        Some("CO") => {
            c.accept("CO");
            TrihedronDef::Angles1(three(c, ["ψ (degrees)", "θ (degrees)", "φ (degrees)"])?)
        }
        Some("CO2") => {
            c.accept("CO2");
            TrihedronDef::Angles2(three(c, ["α (degrees)", "β (degrees)", "γ (degrees)"])?)
        }
        Some("AP") => {
            c.accept("AP");
            TrihedronDef::Teach(c.reference(if absolute { &["TP"] } else { &["TA"] })?)
        }
        Some("A" | "P") => {
            let source = c.short_reference(false)?;
            let axis = c.axis()?;
            let (amount, _) = c.number("the turn in degrees")?;
            TrihedronDef::Turn(source, axis, amount)
        }
        _ => return Err(c.error("CO, CO2, AP, A or P expected")),
    };
    Ok(Command::Defitr { absolute, def })
}

/// `MODIPT {X|Y|Z} {A|P} ij ±uvw` (points) and `MODITR …` (trihedra).
pub fn modify(c: &mut Cursor<'_>, points: bool) -> Parsed {
    let axis = c.axis()?;
    let target = c.short_reference(points)?;
    let (amount, _) = c.number(if points { "the shift in mm" } else { "the turn in degrees" })?;
    Ok(if points {
        Command::Modipt { target, axis, amount }
    } else {
        Command::Moditr { target, axis, amount }
    })
}
