//! Completion of the command line (Tab): the command word from the interpreter's commands, and
//! after a table's name (MA, TA, MP, TP, OB) the numbers of the elements that table holds. One
//! candidate completes the word; several complete their common prefix and are listed.

use crate::interpreter::parse::COMMANDS;
use crate::memory::SpaceMemory;

/// What Tab does to a line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Completion {
    /// The line completed as far as the candidates agree.
    pub line: String,
    /// The candidates when there are several.
    pub candidates: Vec<String>,
}

/// Completes the last word of `line`.
#[must_use]
pub fn complete(line: &str, memory: &SpaceMemory) -> Completion {
    let start = line.rfind(char::is_whitespace).map_or(0, |i| i + 1);
    let (head, word) = line.split_at(start);
    let words: Vec<&str> = head.split_whitespace().collect();
    let upper = word.to_uppercase();
    let candidates: Vec<String> = if words.is_empty() {
        COMMANDS.iter().filter(|c| c.starts_with(&upper)).map(|c| (*c).to_owned()).collect()
    } else if let Some(numbers) = words.last().and_then(|t| numbers_of(t, memory)) {
        numbers.into_iter().map(|n| format!("{n:02}")).filter(|n| n.starts_with(&upper)).collect()
    } else {
        Vec::new()
    };
    let suffix = match candidates.as_slice() {
        [] => return Completion { line: line.to_owned(), candidates },
        [one] => format!("{one} "),
        many => common_prefix(many),
    };
    let line = if suffix.len() >= word.len() { format!("{head}{suffix}") } else { line.to_owned() };
    let candidates = if candidates.len() > 1 { candidates } else { Vec::new() };
    Completion { line, candidates }
}

/// The numbers a table's name announces, when `word` names a table.
fn numbers_of(word: &str, memory: &SpaceMemory) -> Option<Vec<usize>> {
    let numbers = |it: &mut dyn Iterator<Item = usize>| it.collect::<Vec<_>>();
    Some(match word.to_uppercase().as_str() {
        "MA" => numbers(&mut memory.ma.iter().map(|(n, _)| n)),
        "TA" => numbers(&mut memory.ta.iter().map(|(n, _)| n)),
        "MP" => numbers(&mut memory.mp.iter().map(|(n, _)| n)),
        "TP" => numbers(&mut memory.tp.iter().map(|(n, _)| n)),
        "OB" => numbers(&mut memory.ob.iter().map(|(n, _)| n)),
        _ => return None,
    })
}

fn common_prefix(words: &[String]) -> String {
    let first = &words[0];
    let mut len = first.len();
    for w in &words[1..] {
        len = len.min(first.bytes().zip(w.bytes()).take_while(|(a, b)| a == b).count());
    }
    first[..len].to_owned()
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    fn memory() -> SpaceMemory {
        let mut m = SpaceMemory::new(Vector3::new(0.0, 0.0, 260.0));
        for i in 0..12 {
            m.ma.add(Vector3::new(f64::from(i), 0.0, 0.0)).unwrap();
        }
        m
    }

    #[test]
    fn a_unique_command_completes_with_a_space() {
        let c = complete("coi", &memory());
        assert_eq!(c.line, "COINCI ");
        assert!(c.candidates.is_empty());
    }

    #[test]
    fn several_commands_complete_their_common_prefix_and_are_listed() {
        let c = complete("DEF", &memory());
        assert_eq!(c.line, "DEFI");
        assert_eq!(c.candidates, vec!["DEFIPT", "DEFITR", "DEFIOB"]);
    }

    #[test]
    fn a_reference_completes_from_the_table() {
        let m = memory();
        assert_eq!(complete("COINCI MP 01 MA 1", &m).line, "COINCI MP 01 MA 1");
        assert_eq!(complete("COINCI MP 01 MA 1", &m).candidates, vec!["10", "11", "12"]);
        assert_eq!(complete("COINCI MP 0", &m).line, "COINCI MP 0");
        assert_eq!(complete("COINCI MP 0", &m).candidates, vec!["00", "01"]);
        assert_eq!(complete("COINCI TP ", &m).line, "COINCI TP 00 ");
        assert_eq!(complete("COINCI XX 1", &m).line, "COINCI XX 1");
        assert_eq!(complete("PRISE OB ", &m).line, "PRISE OB 00 ");
    }

    #[test]
    fn the_work_cell_commands_complete() {
        let m = memory();
        assert_eq!(complete("DEFIO", &m).line, "DEFIOB ");
        assert_eq!(complete("LA", &m).line, "LACHE ");
        assert_eq!(complete("MAR", &m).line, "MARGES ");
        assert_eq!(complete("PR", &m).line, "PRISE ");
    }
}
