//! A cursor over a line's words, whose every failure is an error at the word concerned.

use crate::interpreter::ast::{Axis, Direction, Options, Ref};
use crate::interpreter::error::{InterpretError, Spot};
use crate::interpreter::lexer::{Token, TokenKind};
use crate::memory::{MAX_ELEMENTS, TableKind};

/// The words of one line and how far the parser has read.
pub struct Cursor<'a> {
    line: &'a str,
    tokens: &'a [Token],
    at: usize,
    /// The command word, for the errors.
    pub command: String,
}

impl<'a> Cursor<'a> {
    /// A cursor at the first word.
    #[must_use]
    pub fn new(line: &'a str, tokens: &'a [Token]) -> Self {
        Self { line, tokens, at: 0, command: String::new() }
    }

    fn end_spot(&self) -> Spot {
        let column =
            crate::interpreter::lexer::strip_comment(self.line).trim_end().chars().count() + 1;
        Spot { word: String::new(), column }
    }

    /// Where the next word is (or the end of the line).
    #[must_use]
    pub fn spot(&self) -> Spot {
        self.tokens
            .get(self.at)
            .map_or_else(|| self.end_spot(), |t| Spot { word: t.text.clone(), column: t.column })
    }

    /// An error at the next word.
    #[must_use]
    pub fn error(&self, message: impl Into<String>) -> InterpretError {
        self.spot().error(&self.command, message)
    }

    /// An error at the next word: `what` was expected there (or at the end of the line).
    #[must_use]
    pub fn expected(&self, what: &str) -> InterpretError {
        if self.at >= self.tokens.len() {
            self.error(format!("{what} expected"))
        } else {
            self.error(format!("{what} expected here"))
        }
    }

    /// Whether every word has been read.
    #[must_use]
    pub fn at_end(&self) -> bool {
        self.at >= self.tokens.len()
    }

    /// Fails if words are left.
    ///
    /// # Errors
    /// At the first word left.
    pub fn finish(&self) -> Result<(), InterpretError> {
        if self.at_end() { Ok(()) } else { Err(self.error("unexpected word")) }
    }

    /// The next word if it is a keyword, without reading it.
    #[must_use]
    pub fn peek_word(&self) -> Option<&str> {
        match self.tokens.get(self.at).map(|t| &t.kind) {
            Some(TokenKind::Word(w)) => Some(w.as_str()),
            _ => None,
        }
    }

    /// Whether the next word is a number or a sign.
    #[must_use]
    pub fn peek_number(&self) -> bool {
        matches!(
            self.tokens.get(self.at).map(|t| &t.kind),
            Some(TokenKind::Number { .. } | TokenKind::Sign(_))
        )
    }

    /// Reads a keyword.
    ///
    /// # Errors
    /// When the next word is not a keyword.
    pub fn word(&mut self, what: &str) -> Result<(String, Spot), InterpretError> {
        let spot = self.spot();
        match self.tokens.get(self.at).map(|t| &t.kind) {
            Some(TokenKind::Word(w)) => {
                self.at += 1;
                Ok((w.clone(), spot))
            }
            _ => Err(self.expected(what)),
        }
    }

    /// Reads one of `choices`.
    ///
    /// # Errors
    /// When the next word is not among them.
    pub fn choice(&mut self, choices: &[&str]) -> Result<(String, Spot), InterpretError> {
        let what = choices.join(" or ");
        match self.peek_word() {
            Some(w) if choices.contains(&w) => self.word(&what),
            _ => Err(self.expected(&what)),
        }
    }

    /// Reads the next word if it is `word`.
    pub fn accept(&mut self, word: &str) -> bool {
        if self.peek_word() == Some(word) {
            self.at += 1;
            true
        } else {
            false
        }
    }

    /// Reads a sign alone, if there is one.
    pub fn sign(&mut self) -> Option<f64> {
        match self.tokens.get(self.at).map(|t| &t.kind) {
            Some(TokenKind::Sign(s)) => {
                self.at += 1;
                Some(*s)
            }
            _ => None,
        }
    }

    /// Reads a number, its sign written apart or together.
    ///
    /// # Errors
    /// When there is none, or a sign is followed by no number.
    pub fn number(&mut self, what: &str) -> Result<(f64, Spot), InterpretError> {
        let spot = self.spot();
        let sign = self.sign().unwrap_or(1.0);
        match self.tokens.get(self.at).map(|t| &t.kind) {
            Some(TokenKind::Number { value, .. }) => {
                self.at += 1;
                Ok((sign * value, spot))
            }
            _ => Err(self.expected(what)),
        }
    }

    /// Reads a number if one comes next.
    ///
    /// # Errors
    /// A sign followed by no number.
    pub fn optional_number(&mut self, what: &str) -> Result<Option<(f64, Spot)>, InterpretError> {
        if self.peek_number() { self.number(what).map(Some) } else { Ok(None) }
    }

    /// Reads an element number (an unsigned integer, at least one digit, below 10 000).
    ///
    /// # Errors
    /// When the next word is not one.
    pub fn index(&mut self, what: &str) -> Result<(usize, Spot), InterpretError> {
        let spot = self.spot();
        match self.tokens.get(self.at).map(|t| &t.kind) {
            Some(TokenKind::Number { digits: Some(d), .. }) => {
                let n: usize = d.parse().map_err(|_| self.error(format!("{what} expected")))?;
                if n >= MAX_ELEMENTS {
                    return Err(
                        self.error(format!("element numbers go up to {}", MAX_ELEMENTS - 1))
                    );
                }
                self.at += 1;
                Ok((n, spot))
            }
            _ => Err(self.expected(what)),
        }
    }

    /// Reads a reference `XX ij` whose table word is one of `tables` (e.g. `["MA"]`).
    ///
    /// # Errors
    /// When the table word or the number is missing.
    pub fn reference(&mut self, tables: &[&str]) -> Result<Ref, InterpretError> {
        let (word, spot) = self.choice(tables)?;
        let (number, _) = self.index(&format!("the number of the {word} element"))?;
        let table = match word.as_str() {
            "MA" => TableKind::Ma,
            "TA" => TableKind::Ta,
            "MP" => TableKind::Mp,
            _ => TableKind::Tp,
        };
        let written = format!("{word}{number:02}");
        Ok(Ref { table, number, spot: Spot { word: written, column: spot.column } })
    }

    /// Reads an obstacle's number, `OB ij` (or `ij` alone where `word_optional`).
    ///
    /// # Errors
    /// When the OB word or the number is missing.
    pub fn obstacle(&mut self, word_optional: bool) -> Result<Ref, InterpretError> {
        let spot = self.spot();
        if !self.accept("OB") && !word_optional {
            return Err(self.expected("OB"));
        }
        let (number, _) = self.index("the number of the OB element")?;
        Ok(Ref {
            table: TableKind::Ob,
            number,
            spot: Spot { word: format!("OB{number:02}"), column: spot.column },
        })
    }

    /// Reads a name: the next word as written, upper-cased, with what the lexer split off it
    /// (`V2`, `OB1` are one name).
    ///
    /// # Errors
    /// When nothing is left.
    pub fn name(&mut self, what: &str) -> Result<(String, Spot), InterpretError> {
        let Some(first) = self.tokens.get(self.at) else { return Err(self.expected(what)) };
        let spot = Spot { word: first.text.clone(), column: first.column };
        let mut text = first.text.clone();
        let mut end = first.column + first.text.chars().count();
        self.at += 1;
        while let Some(next) = self.tokens.get(self.at).filter(|t| t.column == end) {
            text.push_str(&next.text);
            end += next.text.chars().count();
            self.at += 1;
        }
        let spot = Spot { word: text.clone(), ..spot };
        Ok((text.to_uppercase(), spot))
    }

    /// Reads `A` or `P` and a number: an element of the absolute (A) or the OT's (P) table of
    /// points (`points`) or trihedra.
    ///
    /// # Errors
    /// When either is missing.
    pub fn short_reference(&mut self, points: bool) -> Result<Ref, InterpretError> {
        let (letter, spot) = self.choice(&["A", "P"])?;
        let (number, _) = self.index("an element number")?;
        let table = match (points, letter.as_str()) {
            (true, "A") => TableKind::Ma,
            (true, _) => TableKind::Mp,
            (false, "A") => TableKind::Ta,
            (false, _) => TableKind::Tp,
        };
        Ok(Ref {
            table,
            number,
            spot: Spot { word: format!("{table}{number:02}"), column: spot.column },
        })
    }

    /// Reads X, Y or Z.
    ///
    /// # Errors
    /// When the next word is none of them.
    pub fn axis(&mut self) -> Result<Axis, InterpretError> {
        let (w, _) = self.choice(&["X", "Y", "Z"])?;
        Ok(match w.as_str() {
            "X" => Axis::X,
            "Y" => Axis::Y,
            _ => Axis::Z,
        })
    }

    /// Reads a direction `X A 02`: an axis of a trihedron of TA (A) or TP (P).
    ///
    /// # Errors
    /// When a part is missing.
    pub fn direction(&mut self) -> Result<Direction, InterpretError> {
        let axis = self.axis()?;
        let trihedron = self.short_reference(false)?;
        Ok(Direction { axis, trihedron })
    }

    /// Reads the rest of the line as written (a file name).
    ///
    /// # Errors
    /// When nothing is left.
    pub fn rest(&mut self, what: &str) -> Result<String, InterpretError> {
        let Some(first) = self.tokens.get(self.at) else { return Err(self.expected(what)) };
        let code = crate::interpreter::lexer::strip_comment(self.line);
        let start: usize = code.chars().take(first.column - 1).map(char::len_utf8).sum();
        self.at = self.tokens.len();
        Ok(code[start..].trim().to_owned())
    }

    /// Reads the trailing options: `V uu` (1–100 %) and, where allowed, `SUR s` (1–4) — `max_sticks`
    /// of them for MANUEL.
    ///
    /// # Errors
    /// For a speed or stick out of range, or a repeated option.
    pub fn options(&mut self, max_sticks: usize) -> Result<Options, InterpretError> {
        let mut options = Options::default();
        loop {
            let spot = self.spot();
            if self.accept("V") {
                if options.speed.is_some() {
                    return Err(spot.error(&self.command, "speed given twice"));
                }
                let (v, at) = self.number("a speed in percent")?;
                if !(v > 0.0 && v <= 100.0) {
                    return Err(at.error(&self.command, "speed must be 1 to 100 %"));
                }
                options.speed = Some((v, at));
            } else if max_sticks > 0 && self.accept("SUR") {
                if !options.sticks.is_empty() {
                    return Err(spot.error(&self.command, "SUR given twice"));
                }
                for i in 0..max_sticks {
                    if i > 0 && !self.peek_number() {
                        break;
                    }
                    let (s, at) = self.index("a stick number, 1 to 4")?;
                    if !(1..=4).contains(&s) {
                        return Err(at.error(&self.command, "sticks are numbered 1 to 4"));
                    }
                    options.sticks.push((s, at));
                }
            } else {
                return Ok(options);
            }
        }
    }
}
