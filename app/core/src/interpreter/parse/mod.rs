//! The parser: a command line's words into a [`Command`], one module per command family. It
//! checks the form (keywords, numbers, references) and nothing of the memory or the arm.

mod cell;
mod cursor;
mod memory;
mod motion;
mod session;
mod sticks;

pub use cursor::Cursor;

use super::ast::Command;
use super::error::InterpretError;
use super::lexer::tokenize;

/// Every command word, for HELP, completion and the error for an unknown one.
pub const COMMANDS: [&str; 27] = [
    "EDITAB", "SUPTAB", "DEFIPT", "DEFITR", "MODIPT", "MODITR", "DEFIOB", "MODIOB", "PRISE",
    "LACHE", "MARGES", "COINCI", "TRADRO", "ROTAXE", "TRAPLA", "ORIENT", "MANUEL", "ARTIC", "STOP",
    "REPRISE", "ETAT", "SAUVE", "CHARGE", "MANCHE", "ATTEND", "HELP", "AIDE",
];

/// Parses one line; `Ok(None)` for a blank or comment line.
///
/// # Errors
/// [`InterpretError`] naming the command, the word and its column.
pub fn parse_line(line: &str) -> Result<Option<Command>, InterpretError> {
    let tokens = tokenize(line);
    if tokens.is_empty() {
        return Ok(None);
    }
    let mut cursor = Cursor::new(line, &tokens);
    cursor.command = tokens[0].text.to_uppercase();
    let (word, spot) = cursor.word("a command")?;
    cursor.command.clone_from(&word);
    let command = match word.as_str() {
        "EDITAB" => memory::editab(&mut cursor)?,
        "SUPTAB" => memory::suptab(&mut cursor)?,
        "DEFIPT" => memory::defipt(&mut cursor)?,
        "DEFITR" => memory::defitr(&mut cursor)?,
        "MODIPT" => memory::modify(&mut cursor, true)?,
        "MODITR" => memory::modify(&mut cursor, false)?,
        "DEFIOB" => cell::defiob(&mut cursor)?,
        "MODIOB" => cell::modiob(&mut cursor)?,
        "PRISE" => cell::prise(&mut cursor)?,
        "LACHE" => Command::Lache(spot),
        "MARGES" => cell::marges(&mut cursor)?,
        "COINCI" => motion::coinci(&mut cursor)?,
        "ARTIC" => motion::artic(&mut cursor)?,
        "STOP" => Command::Stop,
        "REPRISE" => Command::Reprise,
        "TRADRO" => sticks::tradro(&mut cursor)?,
        "ROTAXE" => sticks::rotaxe(&mut cursor)?,
        "TRAPLA" => sticks::trapla(&mut cursor)?,
        "ORIENT" => sticks::orient(&mut cursor)?,
        "MANUEL" => sticks::manuel(&mut cursor)?,
        "ETAT" => Command::Etat,
        "SAUVE" => {
            let spot = cursor.spot();
            Command::Sauve(cursor.rest("a file name")?, spot)
        }
        "CHARGE" => {
            let spot = cursor.spot();
            Command::Charge(cursor.rest("a file name")?, spot)
        }
        "MANCHE" => session::manche(&mut cursor)?,
        "ATTEND" => session::attend(&mut cursor)?,
        "HELP" | "AIDE" => session::help(&mut cursor)?,
        _ => {
            let mut e = spot.error(&word, "unknown command (HELP lists them)");
            e.command.clone_from(&word);
            return Err(e);
        }
    };
    cursor.finish()?;
    Ok(Some(command))
}
