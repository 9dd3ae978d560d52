//! The cell's protective stop for what the velocity damper cannot slow, on the simulated arm
//! through the session: an obstacle dragged onto the arm in the tables panel (found within the
//! stop distance at once), a stop distance raised past a pair, and an obstacle number reused for
//! another obstacle within the stop distance. Each takes the stop naming the pair; after REPRISE,
//! motion that opens the distance is free and closing in again is held short of it. And a part
//! held in the gripper (PRISE) is checked against the cell like the arm's own bodies.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure

use nalgebra::{UnitQuaternion, Vector3};
use teleassist::cell::{CellModel, CellObstacle, Monitor, Other};
use teleassist::control::runtime::{ControllerPort, Request};
use teleassist::interpreter::Notice;
use teleassist::memory::{Margins, ObstacleShape};
use teleassist_tests::{floor, run_lines, rv80, script_session};

type Session = teleassist::interpreter::Session<
    teleassist::control::runtime::SteppedController<teleassist::control::execution::SimulatedArm>,
>;

/// Advances `ticks` strategy periods; the console's notices.
fn advance(s: &mut Session, ticks: u32) -> Vec<String> {
    let mut notices = Vec::new();
    for _ in 0..ticks {
        s.port().send(Request::Advance { secs: 0.02 }).unwrap();
        notices.extend(s.poll().iter().map(Notice::text));
    }
    notices
}

/// The distance of the gripper (link 6) to obstacle `n` of `cell` where the arm is, metres.
fn gripper_distance(s: &mut Session, cell: &CellModel, n: usize) -> f64 {
    let model = rv80();
    let q = s.port().latest().joints;
    Monitor::new(&model, cell)
        .proximities(&model, &q)
        .iter()
        .find(|p| p.body == 6 && p.other == Other::Obstacle(n))
        .map_or(f64::INFINITY, |p| p.distance)
}

#[test]
fn an_obstacle_dragged_onto_the_arm_in_the_tables_takes_the_stop() {
    let mut s = script_session();
    // A crate well under the gripper (its fingertips at z 1460 mm at home).
    run_lines(&mut s, &["DEFIOB BOITE CO 1080 0 900 300 300 100 NOM CRATE"]);
    assert!(advance(&mut s, 5).iter().all(|n| !n.contains("STOP")));
    assert!(!s.port().latest().stopped);
    // Dragged up in the OB tab, in one edit, until its top is 10 mm under the fingertips.
    s.set_obstacle_centre(1, Vector3::new(1080.0, 0.0, 1400.0)).unwrap();
    let notices = advance(&mut s, 3);
    let snapshot = s.port().latest();
    assert!(snapshot.stopped, "{notices:?}");
    let p = snapshot.cell_stop.expect("the cell's stop");
    assert_eq!((p.body, p.other), (6, Other::Obstacle(1)));
    assert!(notices.iter().any(|n| n.contains("from CRATE (OB01) by link 6")), "{notices:?}");
    // Taken away again, REPRISE resumes.
    run_lines(&mut s, &["SUPTAB OB 01", "REPRISE"]);
    advance(&mut s, 3);
    assert!(!s.port().latest().stopped);
}

#[test]
fn a_shift_of_an_obstacle_toward_the_arm_that_stays_clear_is_no_stop() {
    let mut s = script_session();
    // The crate's top 110 mm under the fingertips (100 mm padded), then 30 mm nearer in one step.
    run_lines(&mut s, &["DEFIOB BOITE CO 1080 0 1300 300 300 100 NOM CRATE"]);
    advance(&mut s, 3);
    run_lines(&mut s, &["MODIOB Z 01 +30"]);
    let notices = advance(&mut s, 5);
    assert!(!s.port().latest().stopped, "{notices:?}");
    let d = s.port().latest().nearest.map(|p| p.distance).unwrap();
    assert!((0.065..0.075).contains(&d), "{d}");
}

#[test]
fn raising_the_stop_distance_past_a_pair_takes_the_stop_and_backing_away_works() {
    let mut s = script_session();
    // The crate's top 60 mm under the fingertips: 50 mm padded, between ds and di.
    run_lines(&mut s, &["DEFIOB BOITE CO 1080 0 1350 300 300 100 NOM CRATE"]);
    advance(&mut s, 3);
    assert!(!s.port().latest().stopped);
    run_lines(&mut s, &["MARGES 200 80"]);
    let notices = advance(&mut s, 3);
    let snapshot = s.port().latest();
    assert!(snapshot.stopped, "{notices:?}");
    let p = snapshot.cell_stop.expect("the cell's stop");
    assert_eq!(p.other, Other::Obstacle(1));
    assert!(p.distance < 0.08 && p.distance > 0.04, "{p:?}");
    // REPRISE, then up: free; down again: held short of the new 80 mm.
    let before = s.port().latest().tool.z;
    run_lines(&mut s, &["REPRISE", "TRADRO Z A 00 V V 100", "MANCHE 1 0.5 T 1"]);
    let up = s.port().latest().tool.z;
    assert!(up > before + 0.05, "backing away moved {:.1} mm", (up - before) * 1e3);
    assert!(!s.port().latest().stopped);
    s.port().take_trace();
    run_lines(&mut s, &["MANCHE 1 -1 T 3"]);
    let cell = CellModel::from_memory(s.memory());
    let model = rv80();
    let monitor = Monitor::new(&model, &cell);
    let nearest = s
        .port()
        .take_trace()
        .iter()
        .flat_map(|t| monitor.proximities(&model, &t.joints))
        .filter(|p| p.other == Other::Obstacle(1))
        .map(|p| p.distance)
        .fold(f64::INFINITY, f64::min);
    assert!((0.08 - 1e-3..0.1).contains(&nearest), "{:.1} mm", nearest * 1e3);
}

fn obstacle(name: &str, shape: ObstacleShape, centre: [f64; 3]) -> CellModel {
    let o = CellObstacle {
        number: 1,
        name: name.into(),
        shape,
        centre: Vector3::from(centre),
        rotation: UnitQuaternion::identity(),
        held: false,
    };
    CellModel { obstacles: vec![floor(), o], margins: Margins::default() }
}

#[test]
fn a_number_reused_for_another_obstacle_within_the_stop_distance_takes_the_stop() {
    let mut s = script_session();
    // A box 15 mm (padded) under the fingertips: found there at once, a stop; REPRISE.
    let first = obstacle(
        "CRATE",
        ObstacleShape::Box { size: Vector3::new(300.0, 300.0, 100.0) },
        [1.08, 0.0, 1.46 - 0.025 - 0.05],
    );
    let crate_at = gripper_distance(&mut s, &first, 1);
    assert!(crate_at < 0.02);
    s.port().set_cell(first).unwrap();
    advance(&mut s, 2);
    assert!(s.port().latest().stopped);
    run_lines(&mut s, &["REPRISE"]);
    advance(&mut s, 3);
    assert!(!s.port().latest().stopped, "resting within ds, it does not stop again");
    // OB01 now names a ball, a little farther but within ds: not the crate's pair opening, a
    // new pair found within the stop distance.
    let second =
        obstacle("BALL", ObstacleShape::Sphere { radius: 300.0 }, [1.08, 0.0, 1.46 - 0.024 - 0.3]);
    let ball_at = gripper_distance(&mut s, &second, 1);
    assert!(ball_at < 0.02 && ball_at > crate_at + 1e-3, "{ball_at} against {crate_at}");
    s.port().set_cell(second).unwrap();
    advance(&mut s, 2);
    let snapshot = s.port().latest();
    assert!(snapshot.stopped);
    assert_eq!(snapshot.cell_stop.map(|p| p.other), Some(Other::Obstacle(1)));
}

#[test]
fn a_held_part_is_checked_against_the_cell() {
    let mut s = script_session();
    // A rod 280 mm long hanging 25 mm under the fingertips (z 1460 mm at home, within the
    // grasp's 30 mm once padded), taken in the gripper; a table some 475 mm under its end.
    run_lines(
        &mut s,
        &[
            "DEFIOB BOITE CO 1080 0 1295 40 40 280 NOM ROD MOBILE",
            "PRISE OB 01",
            "DEFIOB BOITE CO 1080 0 620 800 800 100 NOM TABLE",
            "TRADRO Z A 00 V V 100",
        ],
    );
    s.port().take_trace();
    run_lines(&mut s, &["MANCHE 1 -1 T 4"]);
    let trace = s.port().take_trace();
    let cell = CellModel::from_memory(s.memory());
    let model = rv80();
    let monitor = Monitor::new(&model, &cell);
    let near = |body: usize| {
        trace
            .iter()
            .flat_map(|t| monitor.proximities(&model, &t.joints))
            .filter(|p| p.body == body && p.other == Other::Obstacle(2))
            .map(|p| p.distance)
            .fold(f64::INFINITY, f64::min)
    };
    let (part, gripper) = (near(teleassist::cell::HELD), near(6));
    // The part came down to the table and was held short of it; the gripper, above the part,
    // never came near enough for its own pair to matter.
    assert!((0.02 - 1e-3..0.04).contains(&part), "the part came {:.1} mm from it", part * 1e3);
    assert!(gripper > 0.3, "the gripper came {:.1} mm from it", gripper * 1e3);
    assert!(!s.port().latest().stopped, "the damper held it without a stop");
}
