//! Properties of the interpreter on random input: no line panics the parser or the session, and
//! a line that fails leaves the memory of space exactly as it was (and moves no arm: the session
//! runs in console mode, so nothing but a refused motion could start).
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure

use proptest::prelude::*;
use teleassist::interpreter::parse::parse_line;
use teleassist::interpreter::{Session, Waiting};
use teleassist::memory::SpaceMemory;
use teleassist_tests::{rv80, simulated};

/// Words of the language, and some that are not.
const WORDS: &[&str] = &[
    "EDITAB", "SUPTAB", "DEFIPT", "DEFITR", "MODIPT", "MODITR", "COINCI", "TRADRO", "ROTAXE",
    "TRAPLA", "ORIENT", "MANUEL", "ARTIC", "STOP", "ETAT", "SAUVE", "CHARGE", "MANCHE", "ATTEND",
    "HELP", "AB", "PI", "PT", "TR", "CO", "CO2", "AP", "MA", "TA", "MP", "TP", "M", "T", "A", "P",
    "V", "X", "Y", "Z", "SUR", "MA01", "TP00", "A02", "V50", "+", "-", "#", "é", "∞", "\t", "",
    "1e309", "NaN", "-0", "00", "9999", "10000", "0.5", "-1", "1.2.3", "--", "+-3", "180", "720",
    "DEFIOB", "MODIOB", "PRISE", "LACHE", "MARGES", "BOITE", "CYLIND", "SPHERE", "MAILLE", "NOM",
    "OB", "OB01", "OB00",
];

fn line() -> impl Strategy<Value = String> {
    let word = prop_oneof![
        6 => proptest::sample::select(WORDS).prop_map(str::to_owned),
        2 => (-2000.0f64..2000.0).prop_map(|v| format!("{v:.2}")),
        1 => "[ -~]{0,8}",
        1 => "\\PC{0,4}",
    ];
    proptest::collection::vec(word, 0..9).prop_map(|w| w.join(" "))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 3000, ..ProptestConfig::default() })]

    #[test]
    fn the_parser_never_panics(text in line()) {
        let _ = parse_line(&text);
    }

    #[test]
    fn a_failing_line_changes_nothing(lines in proptest::collection::vec(line(), 1..6)) {
        let model = rv80();
        let ctl = simulated(&model, model.home);
        let memory = SpaceMemory::new(model.gripper_centre_in_ra * 1e3);
        let mut session = Session::new(model, memory, ctl, Waiting::Console);
        for text in lines {
            // Files are not this test's business: keep SAUVE and CHARGE away from the disk.
            if text.to_uppercase().contains("SAUVE") || text.to_uppercase().contains("CHARGE") {
                continue;
            }
            let before = session.memory().clone();
            let prompt_before = session.prompt();
            if let Err(e) = session.execute(&text) {
                prop_assert_eq!(session.memory(), &before, "{:?} failed ({}) but changed the memory", text, e);
                prop_assert!(e.column >= 1, "{:?}: column {}", text, e.column);
                prop_assert!(prompt_before.is_some() || !e.command.is_empty(), "{:?}: no command named", text);
            }
        }
    }
}
