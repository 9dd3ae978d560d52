//! The coordinations driven by sticks or run automatically: TRADRO, ROTAXE, TRAPLA, ORIENT,
//! MANUEL.

use super::Cursor;
use crate::interpreter::ast::{Axial, Command, Mode};
use crate::interpreter::error::InterpretError;

fn mode(c: &mut Cursor<'_>) -> Result<Mode, InterpretError> {
    let (m, _) = c.choice(&["V", "P", "A"])?;
    Ok(match m.as_str() {
        "V" => Mode::V,
        "P" => Mode::P,
        _ => Mode::A,
    })
}

/// `{V|P|A} [±] [amount]`: the sign (default +) and, for A, the amount (required); V and P take
/// none.
fn mode_sign_amount(
    c: &mut Cursor<'_>,
    unit: &str,
) -> Result<(Mode, f64, Option<f64>), InterpretError> {
    let mode = mode(c)?;
    if mode == Mode::A {
        let (amount, _) = c.number(&format!("the amount in {unit}"))?;
        return Ok((mode, amount.signum(), Some(amount.abs())));
    }
    let sign = c.sign().unwrap_or(1.0);
    if c.peek_number() {
        return Err(c.error(format!(
            "mode {} takes no amount (mode A does)",
            if mode == Mode::V { "V" } else { "P" }
        )));
    }
    Ok((mode, sign, None))
}

/// `[XX ij] {X|Y|Z} {A|P} kl {V|P|A} [±] [amount] [V uu] [SUR s]`, XX being `point_table`.
fn axial(c: &mut Cursor<'_>, point_table: &str, unit: &str) -> Result<Axial, InterpretError> {
    let point =
        if c.peek_word() == Some(point_table) { Some(c.reference(&[point_table])?) } else { None };
    let direction = c.direction()?;
    let (mode, sign, amount) = mode_sign_amount(c, unit)?;
    let options = c.options(usize::from(mode != Mode::A))?;
    Ok(Axial { point, direction, mode, sign, amount, options })
}

/// `TRADRO [MA ij] {X|Y|Z} {A|P} kl {V|P|A} [±] [tuvw] [V uu] [SUR s]`.
pub fn tradro(c: &mut Cursor<'_>) -> Result<Command, InterpretError> {
    Ok(Command::Tradro(axial(c, "MA", "mm")?))
}

/// `ROTAXE [MP ij] {X|Y|Z} {A|P} kl {V|P|A} [±] [tuvw] [V uu] [SUR s]`.
pub fn rotaxe(c: &mut Cursor<'_>) -> Result<Command, InterpretError> {
    Ok(Command::Rotaxe(axial(c, "MP", "degrees")?))
}

fn two_amounts(
    c: &mut Cursor<'_>,
    mode: Mode,
    what: [&str; 2],
) -> Result<Option<[f64; 2]>, InterpretError> {
    if mode == Mode::A {
        let (u, _) = c.number(what[0])?;
        let (v, _) = c.number(what[1])?;
        Ok(Some([u, v]))
    } else if c.peek_number() {
        Err(c.error("modes V and P take no amounts (mode A does)"))
    } else {
        Ok(None)
    }
}

/// `TRAPLA [MA ij] d1 d2 {V|P|A} [u v] [V uu] [SUR s]`, each d written like `X A 02`.
pub fn trapla(c: &mut Cursor<'_>) -> Result<Command, InterpretError> {
    let through = if c.peek_word() == Some("MA") { Some(c.reference(&["MA"])?) } else { None };
    let first = c.direction()?;
    let second = c.direction()?;
    let mode = mode(c)?;
    let amounts = two_amounts(c, mode, ["u (mm)", "v (mm)"])?;
    let options = c.options(usize::from(mode != Mode::A))?;
    Ok(Command::Trapla { through, first, second, mode, amounts, options })
}

/// `ORIENT [MP ij] {V|P|A} [ψ θ] [V uu] [SUR s]`.
pub fn orient(c: &mut Cursor<'_>) -> Result<Command, InterpretError> {
    let centre = if c.peek_word() == Some("MP") { Some(c.reference(&["MP"])?) } else { None };
    let mode = mode(c)?;
    let amounts = two_amounts(c, mode, ["ψ (degrees)", "θ (degrees)"])?;
    let options = c.options(usize::from(mode != Mode::A))?;
    Ok(Command::Orient { centre, mode, amounts, options })
}

/// `MANUEL {A|P} [V uu] [SUR s t]`.
pub fn manuel(c: &mut Cursor<'_>) -> Result<Command, InterpretError> {
    let (frame, _) = c.choice(&["A", "P"])?;
    let options = c.options(2)?;
    Ok(Command::Manuel { absolute: frame == "A", options })
}
