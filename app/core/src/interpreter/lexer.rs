//! Words of a command line, with their columns. Case does not matter; `#` starts a comment;
//! references may be written `MA03` or `MA 03` (the lexer splits the first form), signs and
//! amounts together or apart (`+150`, `+ 150`).

/// What a word is.
#[derive(Debug, Clone, PartialEq)]
pub enum TokenKind {
    /// A keyword or name, upper-cased.
    Word(String),
    /// A number; `digits` keeps its digits when it was written as an unsigned integer (for
    /// element numbers like `03`).
    Number {
        /// Its value.
        value: f64,
        /// Its digits, when written as a plain unsigned integer.
        digits: Option<String>,
    },
    /// A sign standing alone.
    Sign(f64),
}

/// A word and where it stands.
#[derive(Debug, Clone, PartialEq)]
pub struct Token {
    /// What it is.
    pub kind: TokenKind,
    /// The text as written.
    pub text: String,
    /// Its column, 1-based (in characters).
    pub column: usize,
}

/// Prefixes that a number may be glued to: `MA03`, `OB02`, `X`-less axis references `A02`, speeds
/// `V50`, seconds `T2`.
const GLUED: [&str; 10] = ["MA", "TA", "MP", "TP", "OB", "M", "T", "A", "P", "V"];

/// The line without its comment.
#[must_use]
pub fn strip_comment(line: &str) -> &str {
    line.split_once('#').map_or(line, |(code, _)| code)
}

/// Splits a line into words.
#[must_use]
pub fn tokenize(line: &str) -> Vec<Token> {
    let code = strip_comment(line);
    let mut tokens = Vec::new();
    let mut column = 0;
    let mut start = None;
    let chars: Vec<char> = code.chars().collect();
    for (i, c) in chars.iter().enumerate() {
        column = i + 1;
        if c.is_whitespace() {
            if let Some(s) = start.take() {
                push_chunk(&mut tokens, &chars[s..i], s + 1);
            }
        } else if start.is_none() {
            start = Some(i);
        }
    }
    if let Some(s) = start {
        push_chunk(&mut tokens, &chars[s..], s + 1);
    }
    let _ = column;
    tokens
}

fn push_chunk(tokens: &mut Vec<Token>, chunk: &[char], column: usize) {
    let text: String = chunk.iter().collect();
    let upper = text.to_uppercase();
    if upper == "+" || upper == "-" {
        let sign = if upper == "+" { 1.0 } else { -1.0 };
        tokens.push(Token { kind: TokenKind::Sign(sign), text, column });
        return;
    }
    if let Some(kind) = number(&text) {
        tokens.push(Token { kind, text, column });
        return;
    }
    for prefix in GLUED {
        if let Some(rest) = upper.strip_prefix(prefix)
            && !rest.is_empty()
            && rest.chars().all(|c| c.is_ascii_digit())
        {
            let split = prefix.chars().count();
            tokens.push(Token {
                kind: TokenKind::Word(prefix.to_owned()),
                text: chunk[..split].iter().collect(),
                column,
            });
            let digits: String = chunk[split..].iter().collect();
            let kind = number(&digits).unwrap_or(TokenKind::Word(digits.clone()));
            tokens.push(Token { kind, text: digits, column: column + split });
            return;
        }
    }
    tokens.push(Token { kind: TokenKind::Word(upper), text, column });
}

/// A number: optional sign, digits, optional fraction (`12`, `-3.5`, `+.5`, `03`).
fn number(text: &str) -> Option<TokenKind> {
    let unsigned = text.strip_prefix(['+', '-']).unwrap_or(text);
    let valid = !unsigned.is_empty()
        && unsigned.chars().all(|c| c.is_ascii_digit() || c == '.')
        && unsigned.chars().filter(|c| *c == '.').count() <= 1
        && unsigned.chars().any(|c| c.is_ascii_digit());
    if !valid {
        return None;
    }
    let value: f64 = text.parse().ok()?;
    let digits = (text.chars().all(|c| c.is_ascii_digit())).then(|| text.to_owned());
    Some(TokenKind::Number { value, digits })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kinds(line: &str) -> Vec<(String, usize)> {
        tokenize(line).into_iter().map(|t| (t.text, t.column)).collect()
    }

    #[test]
    fn references_split_and_keep_their_columns() {
        assert_eq!(
            kinds("coinci MP01 ma 03"),
            [("coinci", 1), ("MP", 8), ("01", 10), ("ma", 13), ("03", 16)]
                .map(|(a, b)| (a.to_owned(), b))
        );
    }

    #[test]
    fn signs_apart_or_together_and_comments() {
        let t = tokenize("TRADRO X A 00 A + 150 # down");
        assert_eq!(t.len(), 7);
        assert_eq!(t[5].kind, TokenKind::Sign(1.0));
        assert!(
            matches!(t[6].kind, TokenKind::Number { value, .. } if (value - 150.0).abs() < 1e-12)
        );
        let t = tokenize("A -150.5");
        assert!(
            matches!(t[1].kind, TokenKind::Number { value, digits: None } if (value + 150.5).abs() < 1e-12)
        );
    }

    #[test]
    fn words_are_upper_cased_and_odd_text_survives() {
        let t = tokenize("defitr ab co2 1 2 3");
        assert_eq!(t[2].kind, TokenKind::Word("CO2".to_owned()));
        let t = tokenize("é€ 1.2.3 --");
        assert_eq!(t.len(), 3);
        assert_eq!(t[1].kind, TokenKind::Word("1.2.3".to_owned()));
        assert_eq!(t[1].column, 4);
    }
}
