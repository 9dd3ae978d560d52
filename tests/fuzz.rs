//! A fuzz run in the test profile: 10⁶ random and mutated command lines through a console
//! session over the stepped controller, with no panic and the memory unchanged after every line
//! refused; 10⁵ mutated memory files, each refused with a message or loaded, none panicking. The
//! core is optimised in the test profile (the workspace's `Cargo.toml`), which runs it all in
//! under a minute. Seeded, so a failure replays.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure

use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use teleassist::interpreter::{Session, Waiting};
use teleassist::memory::{SpaceMemory, file};
use teleassist_tests::{rv80, simulated};

const WORDS: &[&str] = &[
    "EDITAB", "SUPTAB", "DEFIPT", "DEFITR", "MODIPT", "MODITR", "COINCI", "TRADRO", "ROTAXE",
    "TRAPLA", "ORIENT", "MANUEL", "ARTIC", "STOP", "REPRISE", "ETAT", "HELP", "MANCHE", "ATTEND",
    "PT", "TR", "AB", "PI", "CO", "CO2", "AP", "M", "T", "A", "P", "V", "X", "Y", "Z", "SUR", "MA",
    "MP", "TA", "TP", "MA01", "MP 01", "TA 01", "TP00", "00", "01", "02", "7", "+", "-", "#", "é",
    "DEFIOB", "MODIOB", "PRISE", "LACHE", "MARGES", "BOITE", "CYLIND", "SPHERE", "MAILLE", "NOM",
    "OB", "OB01", "OB 02", "OB00",
];

const NUMBERS: &[&str] = &[
    "0",
    "-0",
    "1",
    "-1",
    "90",
    "-150",
    "1300",
    "200",
    "1100",
    "360",
    "1e3",
    "1e309",
    "-1e309",
    "nan",
    "NaN",
    "inf",
    "-inf",
    "0.000001",
    "99999999999",
    "+150",
    "1.5.2",
    "",
    "--2",
    "100",
];

fn random_line(rng: &mut StdRng) -> String {
    let n = rng.random_range(0..9);
    let mut words: Vec<String> = Vec::with_capacity(n);
    for _ in 0..n {
        let w = if rng.random_bool(0.4) {
            NUMBERS[rng.random_range(0..NUMBERS.len())].to_owned()
        } else {
            WORDS[rng.random_range(0..WORDS.len())].to_owned()
        };
        words.push(w);
    }
    words.join(" ")
}

/// A valid line with one word changed, dropped or doubled, or one character flipped.
fn mutated(rng: &mut StdRng) -> String {
    const VALID: &[&str] = &[
        "DEFIPT AB CO 1300 200 1100",
        "COINCI MP 01 MA 01 V 50",
        "TRADRO Y A 00 V",
        "ROTAXE MP 01 X A 00 V",
        "TRAPLA X A 00 Y A 00 P SUR 2",
        "ORIENT MP 01 A 30 -10",
        "MANUEL P SUR 1 2",
        "ARTIC 10 20 -10 190 40 250 V 30",
        "DEFITR PI CO2 10 20 30",
        "MODIPT X A 01 +150",
        "SUPTAB M A 01",
        "DEFIPT AB A 01 Z -50",
        "DEFIOB BOITE CO 1500 0 325 600 1300 650 NOM TABLE",
        "DEFIOB CYLIND MA 01 150 2500 TA 01",
        "DEFIOB SPHERE CO 0 800 1000 120",
        "MODIOB Z 01 +20",
        "SUPTAB OB 01",
        "EDITAB OB",
        "PRISE OB 01",
        "LACHE",
        "MARGES 150 20 10",
    ];
    let mut words: Vec<String> =
        VALID[rng.random_range(0..VALID.len())].split(' ').map(str::to_owned).collect();
    let i = rng.random_range(0..words.len());
    match rng.random_range(0..4) {
        0 => NUMBERS[rng.random_range(0..NUMBERS.len())].clone_into(&mut words[i]),
        1 => {
            words.remove(i);
        }
        2 => words.insert(i, WORDS[rng.random_range(0..WORDS.len())].to_owned()),
        _ => {
            let mut chars: Vec<char> = words[i].chars().collect();
            let j = rng.random_range(0..chars.len().max(1));
            if let Some(c) = chars.get_mut(j) {
                *c = char::from(rng.random_range(b' '..=b'~'));
            }
            words[i] = chars.into_iter().collect();
        }
    }
    words.join(" ")
}

#[test]
fn random_lines_never_panic_and_refusals_change_nothing() {
    let model = rv80();
    let memory = SpaceMemory::new(model.gripper_centre_in_ra * 1e3);
    let mut session =
        Session::new(model.clone(), memory, simulated(&model, model.home), Waiting::Console);
    let mut rng = StdRng::seed_from_u64(0x7e1e_a551);
    let (mut refused, mut accepted) = (0u32, 0u32);
    for n in 0..1_000_000u32 {
        let line = if n % 2 == 0 { random_line(&mut rng) } else { mutated(&mut rng) };
        let before = session.memory().clone();
        match session.execute(&line) {
            Ok(_) => accepted += 1,
            Err(e) => {
                refused += 1;
                assert!(
                    session.memory() == &before,
                    "`{line}` was refused ({e}) but changed the memory"
                );
            }
        }
        let _ = session.poll();
        // Keep the tables small: a fresh memory now and then.
        let m = session.memory();
        if m.ma.len() > 200 || m.mp.len() > 200 || m.ob.len() > 20 {
            session.replace_memory(SpaceMemory::new(model.gripper_centre_in_ra * 1e3));
        }
    }
    assert!(refused > 100_000 && accepted > 10_000, "{refused} refused, {accepted} accepted");
}

#[test]
fn mutated_memory_files_are_loaded_or_refused() {
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/demo_cell.json"))
            .expect("the demonstration memory");
    assert!(file::from_json(&text, None).is_ok());
    let mut rng = StdRng::seed_from_u64(0xf11e);
    let swaps: &[&str] = &["null", "1e999", "-1e999", "NaN", "\"x\"", "[]", "{}", "0", "-1", "2.5"];
    let (mut loaded, mut refused) = (0u32, 0u32);
    for _ in 0..100_000 {
        let mut bytes = text.clone().into_bytes();
        for _ in 0..rng.random_range(1..4) {
            let i = rng.random_range(0..bytes.len());
            match rng.random_range(0..4) {
                0 => bytes[i] = rng.random_range(b' '..=b'~'),
                1 => {
                    bytes.remove(i);
                }
                2 => bytes.insert(i, rng.random_range(b'0'..=b'9')),
                _ => {
                    // A number replaced by something that is not one.
                    let end = (i..bytes.len()).find(|&k| !bytes[k].is_ascii_digit()).unwrap_or(i);
                    let swap = swaps[rng.random_range(0..swaps.len())].as_bytes();
                    bytes.splice(i..end, swap.iter().copied());
                }
            }
        }
        let mutated = String::from_utf8_lossy(&bytes);
        match file::from_json(&mutated, None) {
            Ok(m) => {
                loaded += 1;
                // What loads is finite and writes back to a file that loads again.
                assert!(file::from_json(&file::to_json(&m), None).is_ok());
            }
            Err(e) => {
                refused += 1;
                assert!(!e.to_string().is_empty());
            }
        }
    }
    assert!(refused > 10_000 && loaded > 100, "{refused} refused, {loaded} loaded");
}
