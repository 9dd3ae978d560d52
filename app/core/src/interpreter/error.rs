//! The interpreter's errors: each names the command, the word at fault and its column, and the
//! line it came from in a script. A failing command leaves the memory and the arm as they were.

use std::fmt;

/// A command that could not be carried out.
#[derive(Debug, Clone, PartialEq)]
pub struct InterpretError {
    /// The command word (upper-cased), or the first word when it is unknown.
    pub command: String,
    /// The word at fault, as written (empty at the end of the line).
    pub word: String,
    /// Its column, 1-based.
    pub column: usize,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for InterpretError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.word.is_empty() {
            write!(
                f,
                "{}: {} (at the end of the line, column {})",
                self.command, self.message, self.column
            )
        } else {
            write!(
                f,
                "{}: {} ('{}' at column {})",
                self.command, self.message, self.word, self.column
            )
        }
    }
}

impl std::error::Error for InterpretError {}

/// Where an error points: a word and its column.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Spot {
    /// The word as written.
    pub word: String,
    /// Its column.
    pub column: usize,
}

impl Spot {
    /// An error at this spot.
    #[must_use]
    pub fn error(&self, command: &str, message: impl Into<String>) -> InterpretError {
        InterpretError {
            command: command.to_owned(),
            word: self.word.clone(),
            column: self.column,
            message: message.into(),
        }
    }
}
