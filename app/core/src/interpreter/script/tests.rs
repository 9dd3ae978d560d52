//! The engine over the stepped controller: lines one by one, motions waited for, pauses and held
//! sticks on the clock, failures with their line.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure

use super::clock::ScriptOutput;
use super::*;
use crate::control::execution::SimulatedArm;
use crate::control::runtime::{Controller, ControllerConfig, SteppedController};
use crate::interpreter::Waiting;
use crate::memory::SpaceMemory;
use crate::robot::ArmModel;

type Stepped = SteppedController<SimulatedArm>;

fn session() -> Session<Stepped> {
    let model = ArmModel::rv80().unwrap();
    let arm = SimulatedArm::new(&model, model.home);
    let ctl = Controller::new(model.clone(), ControllerConfig::default(), arm).unwrap();
    let memory = SpaceMemory::new(model.gripper_centre_in_ra * 1e3);
    Session::new(model, memory, SteppedController::new(ctl, false), Waiting::Script)
}

fn run(session: &mut Session<Stepped>, text: &str) -> (Result<(), ScriptFailure>, Vec<String>) {
    let mut out = Vec::new();
    let mut script = ScriptRun::new("t", text);
    let result = run_to_end(&mut script, session, &mut SimulatedTime, &mut |o| {
        out.push(match o {
            ScriptOutput::Line(n, l) => format!("{n}> {l}"),
            ScriptOutput::Answer(a) => a,
        });
    });
    (result, out)
}

#[test]
fn a_motion_ends_before_the_next_line_and_is_answered_once() {
    let mut s = session();
    let (result, out) =
        run(&mut s, "# a comment\nDEFIPT AB CO 1300 200 1000\nCOINCI MP 01 MA 01 V 50\nETAT\n");
    result.unwrap();
    assert_eq!(out[0], "2> DEFIPT AB CO 1300 200 1000");
    assert_eq!(out[2], "3> COINCI MP 01 MA 01 V 50");
    assert!(out[3].starts_with("COINCI MP01 → MA01") && out[3].contains(": done in "), "{out:?}");
    assert_eq!(out[4], "4> ETAT");
    let s = s.port().latest();
    assert!(s.time_secs > 0.5, "the motion took time: {}", s.time_secs);
}

#[test]
fn attend_runs_the_clock_for_its_duration() {
    let mut s = session();
    let (result, _) = run(&mut s, "ATTEND 1.5\nATTEND 0.0003\n");
    result.unwrap();
    // The short pause takes one execution period at least: time always moves on.
    let t = s.port().latest().time_secs;
    let period = ControllerConfig::default().execution_period_secs;
    assert!(t >= 1.5 && t <= 1.5 + period + 1e-9, "t = {t}");
}

#[test]
fn manche_moves_the_arm_then_releases_the_stick_with_a_zero() {
    // In mode P the operator's release (a zero) brings the axis back to its start; silence
    // would hold it where it is.
    let mut s = session();
    let start = s.port().latest().tool;
    let (result, out) = run(&mut s, "TRADRO Z A 00 P\nMANCHE 1 0.3 T 2.0\n");
    result.unwrap();
    let moved = (s.port().latest().tool - start).norm() * 1e3;
    assert!(moved > 50.0, "the held stick moved the point {moved:.1} mm: {out:?}");
    let (result, _) = run(&mut s, "MANCHE 1 0.3 T 0.1\nATTEND 4\n");
    result.unwrap();
    let back = (s.port().latest().tool - start).norm() * 1e3;
    assert!(back < 0.5, "released, the point is {back:.2} mm from its start");
}

#[test]
fn the_answer_to_a_prompt_is_handed_on_not_parsed() {
    let mut s = session();
    let (result, out) = run(&mut s, "DEFIPT AB CO\n1300 200 1000\n");
    result.unwrap();
    assert!(out.iter().any(|l| l.starts_with("MA01 = (1300.00, 200.00, 1000.00)")), "{out:?}");
}

#[test]
fn a_blocked_motion_fails_at_its_line_and_the_script_ends() {
    let mut s = session();
    let (result, out) = run(&mut s, "ETAT\nARTIC 0 0 0 0 90 350\nROTAXE Z P 00 A 40\nETAT\n");
    let failure = result.unwrap_err();
    assert_eq!(failure.line, 3, "{failure}: {out:?}");
    assert!(failure.message.contains("limit of joint 6"), "{failure}");
    assert!(!out.iter().any(|l| l == "4> ETAT"), "the script went on: {out:?}");
}

#[test]
fn a_parse_error_names_its_line() {
    let mut s = session();
    let (result, _) = run(&mut s, "ETAT\nCOINCI MP 01 XX 02\n");
    let failure = result.unwrap_err();
    assert_eq!(failure.line, 2);
    assert!(failure.message.starts_with("COINCI: "), "{failure}");
}

#[test]
fn the_console_steps_it_on_the_wall_clock_without_blocking() {
    let mut s = session();
    let mut script = ScriptRun::new("t", "ATTEND 10\nETAT\n");
    let attend = ScriptStep::Timed { line: 1, text: "ATTEND 10".into(), answer: None };
    assert_eq!(script.step(&mut s, 0.0), attend);
    assert!((script.wake_in(0.0, 0.02) - 0.02).abs() < 1e-12);
    assert_eq!(script.step(&mut s, 9.9), ScriptStep::Waiting);
    assert_eq!(script.step(&mut s, 10.0), ScriptStep::Line(2, "ETAT".into()));
    assert_eq!(script.step(&mut s, 10.0), ScriptStep::Finished);
}
