//! Golden transcripts of the interpreter: every command and every class of error, as the console
//! answers them. Each file in `transcripts/` holds input lines (`> …`) and the answers expected
//! after each (`! …` for an error); the test replays each input as a one-line script through the
//! script engine in simulated time, in a fresh session (the simulated arm at home, the memory at
//! start), and compares. `UPDATE_SNAPSHOTS=1` rewrites the
//! files; a mismatch writes `<file>.new` beside the old one and names the first differing line.
//! `$TMP` in a line stands for a fresh temporary folder.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use teleassist::interpreter::script::{ScriptOutput, ScriptRun, SimulatedTime, run_to_end};
use teleassist::interpreter::{Session, Waiting};
use teleassist::memory::SpaceMemory;
use teleassist_tests::{rv80, simulated};

fn replay(source: &str, tmp: &Path) -> String {
    let model = rv80();
    let ctl = simulated(&model, model.home);
    let memory = SpaceMemory::new(model.gripper_centre_in_ra * 1e3);
    let mut session = Session::new(model, memory, ctl, Waiting::Script);
    let tmp = tmp.display().to_string();
    let mut out = String::new();
    for line in source.lines() {
        if line.starts_with('#') {
            out.push_str(line);
            out.push('\n');
        }
        let Some(input) = line.strip_prefix("> ") else { continue };
        let _ = writeln!(out, "> {input}");
        let mut run = ScriptRun::new("transcript", &input.replace("$TMP", &tmp));
        let result = run_to_end(&mut run, &mut session, &mut SimulatedTime, &mut |o| {
            if let ScriptOutput::Answer(a) = o {
                let _ = writeln!(out, "{}", a.replace(&tmp, "$TMP"));
            }
        });
        if let Err(failure) = result {
            let _ = writeln!(out, "! {}", failure.message.replace(&tmp, "$TMP"));
        }
    }
    out
}

fn transcripts() -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("transcripts");
    let mut files = Vec::new();
    for group in ["commands", "errors"] {
        for entry in std::fs::read_dir(root.join(group)).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "txt") {
                files.push(path);
            }
        }
    }
    files.sort();
    files
}

#[test]
fn every_transcript_replays_as_recorded() {
    let update = std::env::var_os("UPDATE_SNAPSHOTS").is_some();
    let mut failures = Vec::new();
    let files = transcripts();
    assert!(files.len() >= 30, "only {} transcripts", files.len());
    for path in files {
        let expected = std::fs::read_to_string(&path).unwrap();
        let tmp = std::env::temp_dir().join(format!(
            "teleassist-transcript-{}-{}",
            std::process::id(),
            path.file_stem().unwrap().to_string_lossy()
        ));
        std::fs::create_dir_all(&tmp).unwrap();
        let actual = replay(&expected, &tmp);
        let _ = std::fs::remove_dir_all(&tmp);
        if actual == expected {
            continue;
        }
        if update {
            std::fs::write(&path, &actual).unwrap();
            continue;
        }
        let new = path.with_extension("txt.new");
        std::fs::write(&new, &actual).unwrap();
        let line = expected
            .lines()
            .zip(actual.lines())
            .position(|(a, b)| a != b)
            .unwrap_or_else(|| expected.lines().count().min(actual.lines().count()));
        failures.push(format!(
            "{}: differs at line {}\n  expected: {:?}\n  actual:   {:?}\n  (actual written to {}; UPDATE_SNAPSHOTS=1 accepts it)",
            path.display(),
            line + 1,
            expected.lines().nth(line).unwrap_or("<end>"),
            actual.lines().nth(line).unwrap_or("<end>"),
            new.display()
        ));
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
