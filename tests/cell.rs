//! The work cell on the simulated arm, judged from the trace of every strategy tick (the encoder
//! joints): the distances are measured again from each sample's joints. A stick driving the
//! gripper down onto a table or toward the floor is slowed and held short of the stop distance,
//! never closer; sliding along the table top is not slowed; an obstacle brought onto the arm
//! takes a protective stop that names the pair, after which backing away works and closing in
//! does not.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure

use nalgebra::{UnitQuaternion, Vector3};
use teleassist::cell::{CellModel, CellObstacle, Monitor, Other};
use teleassist::control::runtime::{ControllerPort, TraceSample};
use teleassist::memory::{Margins, ObstacleShape};
use teleassist_tests::{floor, run_lines, rv80, script_session};

const STOP_M: f64 = 0.020;

fn table(top_z: f64) -> CellObstacle {
    // 800 × 800 mm, 200 mm thick, under the gripper at home (1080, 0, 1460) mm.
    CellObstacle {
        number: 1,
        name: "TABLE".into(),
        shape: ObstacleShape::Box { size: Vector3::new(800.0, 800.0, 200.0) },
        centre: Vector3::new(1.08, 0.0, top_z - 0.1),
        rotation: UnitQuaternion::identity(),
        held: false,
    }
}

fn cell(obstacles: Vec<CellObstacle>) -> CellModel {
    CellModel { obstacles, margins: Margins::default() }
}

/// The smallest distance between the arm and obstacle `number` over the trace, metres.
fn nearest_over(trace: &[TraceSample], cell: &CellModel, number: usize) -> f64 {
    let model = rv80();
    let monitor = Monitor::new(&model, cell);
    trace
        .iter()
        .flat_map(|t| monitor.proximities(&model, &t.joints))
        .filter(|p| p.other == Other::Obstacle(number))
        .map(|p| p.distance)
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn a_stick_driving_the_gripper_onto_a_table_is_held_short_of_it() {
    let mut s = script_session();
    let c = cell(vec![floor(), table(1.2)]);
    s.port().set_cell(c.clone()).unwrap();
    run_lines(&mut s, &["TRADRO Z A 00 V V 100", "MANCHE 1 -1 T 4"]);
    let trace = s.port().take_trace();
    let nearest = nearest_over(&trace, &c, 1);
    assert!(nearest >= STOP_M - 1e-3, "the gripper came {:.1} mm from the table", nearest * 1e3);
    assert!(nearest < 0.04, "it did come down to the table: {:.1} mm", nearest * 1e3);
    let end = s.port().latest();
    assert!(
        !end.stopped,
        "the damper held it without a stop: {:?} at {}",
        end.cell_stop, end.stop_time_secs
    );
    assert!(end.nearest.is_some_and(|p| p.other == Other::Obstacle(1)), "{:?}", end.nearest);
}

#[test]
fn the_floor_stops_a_descent_too() {
    let mut s = script_session();
    let c = cell(vec![floor()]);
    s.port().set_cell(c.clone()).unwrap();
    // Down along Z with the stick for long enough to reach the floor at 250 mm/s.
    run_lines(&mut s, &["TRADRO Z A 00 V V 100", "MANCHE 1 -1 T 9"]);
    let trace = s.port().take_trace();
    let nearest = nearest_over(&trace, &c, 0);
    assert!(nearest >= STOP_M - 1e-3, "{:.1} mm from the floor", nearest * 1e3);
    let low = trace.iter().map(|t| t.tool.z).fold(f64::INFINITY, f64::min);
    assert!(low < 0.5, "the descent went on to the floor's neighbourhood: {low} m");
}

#[test]
fn sliding_along_the_table_top_is_not_slowed() {
    // The gripper's fingertips 50 mm (padded) over the table, then a slide along X.
    let free = slide(None);
    let over_table = slide(Some(table(1.46 - 0.06)));
    assert!(
        over_table > 0.97 * free,
        "over the table the slide went {:.1} mm against {:.1} mm free",
        over_table * 1e3,
        free * 1e3
    );
}

fn slide(table: Option<CellObstacle>) -> f64 {
    let mut s = script_session();
    let obstacles = [Some(floor()), table].into_iter().flatten().collect();
    s.port().set_cell(cell(obstacles)).unwrap();
    let start = s.port().latest().tool;
    run_lines(&mut s, &["TRADRO Y A 00 V V 50", "MANCHE 1 1 T 1"]);
    (s.port().latest().tool - start).norm()
}

#[test]
fn an_obstacle_brought_onto_the_arm_stops_it_and_backing_away_works() {
    let mut s = script_session();
    run_lines(&mut s, &["TRADRO Z A 00 V V 100"]);
    // The table rises toward the gripper, 10 mm a tick, until the pair closes within 20 mm.
    let mut top = 1.30;
    let mut notices = Vec::new();
    while top < 1.46 && !s.port().latest().stopped {
        s.port().set_cell(cell(vec![floor(), table(top)])).unwrap();
        s.port().send(teleassist::control::runtime::Request::Advance { secs: 0.02 }).unwrap();
        notices.extend(s.poll().iter().map(teleassist::interpreter::Notice::text));
        top += 0.01;
    }
    let snapshot = s.port().latest();
    let p = snapshot.cell_stop.expect("a protective stop taken by the cell");
    assert!(snapshot.stopped);
    assert_eq!((p.body, p.other), (6, Other::Obstacle(1)), "{p:?}");
    // Each tick's new cell is an edit, not a speed: the stop comes as the pair closes within
    // the stop distance.
    assert!(p.distance <= STOP_M && p.distance > STOP_M - 0.011, "{p:?}");
    assert!(
        notices.iter().any(|n| n.contains("mm from OB01 by link 6")),
        "the console names the pair: {notices:?}"
    );
    // REPRISE, then up: the distance opens; down again: it is held short of the stop distance.
    let before = s.port().latest().tool.z;
    run_lines(&mut s, &["REPRISE", "TRADRO Z A 00 V V 100", "MANCHE 1 0.5 T 1"]);
    let up = s.port().latest().tool.z;
    assert!(up > before + 0.05, "backing away moved {:.1} mm", (up - before) * 1e3);
    run_lines(&mut s, &["MANCHE 1 -1 T 3"]);
    let trace = s.port().take_trace();
    let fixed = cell(vec![floor(), table(top - 0.01)]);
    let tail: Vec<_> = trace.iter().rev().take(100).copied().collect();
    let nearest = nearest_over(&tail, &fixed, 1);
    assert!(nearest >= STOP_M - 1e-3, "closing in again came to {:.1} mm", nearest * 1e3);
}

/// The clash a path check found.
fn clash_of(checked: Result<(), teleassist::cell::PathRefusal>) -> teleassist::cell::PathClash {
    match checked {
        Err(teleassist::cell::PathRefusal::Clash(c)) => c,
        other => panic!("no clash: {other:?}"),
    }
}

fn column(x: f64, y: f64) -> CellObstacle {
    CellObstacle {
        number: 3,
        name: "COLUMN".into(),
        shape: ObstacleShape::Cylinder { radius: 80.0, height: 1800.0 },
        centre: Vector3::new(x, y, 0.9),
        rotation: UnitQuaternion::identity(),
        held: false,
    }
}

#[test]
fn paths_through_the_column_are_refused_and_clear_ones_admitted() {
    use teleassist::cell::check_path;
    use teleassist::control::runtime::Motion;
    use teleassist::control::strategy::{CoincideGoal, JointGoal};
    let model = rv80();
    let ik = teleassist::robot::IkSolver::new(&model);
    let c = cell(vec![floor(), column(1.08, 0.3)]);
    let monitor = Monitor::new(&model, &c);
    let home = model.home;
    let start = model.forward(&home);
    let goal = |y: f64| {
        Motion::Coincide(CoincideGoal {
            point_in_ra: model.gripper_centre_in_ra,
            target: nalgebra::Point3::new(1.08, y, 1.46),
            rotation: start.rotation(),
            speed_fraction: 0.5,
        })
    };
    // Sideways through the column (its top is at 1.8 m, the gripper at 1.46 m).
    let clash = clash_of(check_path(&monitor, &model, &ik, &home, &goal(0.6)));
    assert_eq!(clash.near.other, Other::Obstacle(3), "{clash:?}");
    assert!(clash.near.distance < STOP_M, "{clash:?}");
    assert!(clash.along > 0.1 && clash.along < 0.6, "where: {clash:?}");
    // The other way is clear.
    check_path(&monitor, &model, &ik, &home, &goal(-0.6)).unwrap();
    // A joint move swinging the arm round through it too.
    let mut q = home;
    q[0] = 40f64.to_radians();
    let swing = Motion::Joints(JointGoal { q, speed_fraction: 0.5 });
    let clash = clash_of(check_path(&monitor, &model, &ik, &home, &swing));
    assert_eq!(clash.near.other, Other::Obstacle(3), "{clash:?}");
}

#[test]
fn a_joint_move_folding_the_arm_onto_its_base_is_refused() {
    use teleassist::cell::check_path;
    use teleassist::control::runtime::Motion;
    use teleassist::control::strategy::JointGoal;
    let model = rv80();
    let ik = teleassist::robot::IkSolver::new(&model);
    // No floor: the arm against itself alone (with the floor, the wrist meets it first).
    let monitor = Monitor::new(&model, &cell(vec![]));
    let deg = f64::to_radians;
    let q = teleassist::robot::Joints::new(0.0, deg(96.0), deg(65.0), 0.0, deg(90.0), 0.0);
    let fold = Motion::Joints(JointGoal { q, speed_fraction: 0.5 });
    let clash = clash_of(check_path(&monitor, &model, &ik, &model.home, &fold));
    assert_eq!(clash.near.other, Other::Body(0), "the wrist meets the base: {clash:?}");
    assert!(clash.along < 1.0, "before the end: {clash:?}");
}

#[test]
fn a_fast_coincidence_past_the_column_keeps_its_distance_and_ends() {
    // At V 100 the gripper passes the column some 60 mm off: the damper slows the approach, the
    // arm stays within its joint speeds (no fault), never comes within the stop distance, and
    // the motion reaches its goal.
    let mut s = script_session();
    let c = cell(vec![floor(), column(1.30, 0.3)]);
    s.port().set_cell(c.clone()).unwrap();
    run_lines(&mut s, &["DEFIPT AB CO 1080 600 1460", "COINCI MP 01 MA 01 V 100"]);
    let trace = s.port().take_trace();
    let end = s.port().latest();
    assert_eq!(end.fault, None);
    assert!(!end.stopped, "no protective stop");
    let nearest = nearest_over(&trace, &c, 3);
    assert!(nearest >= STOP_M - 1e-3, "{:.1} mm from the column", nearest * 1e3);
    assert!(nearest < 0.15, "it did pass near the column: {:.1} mm", nearest * 1e3);
    let model = rv80();
    let limits = model.speed_limits();
    for w in trace.windows(2) {
        let dt = w[1].time_secs - w[0].time_secs;
        let rates = (w[1].joints - w[0].joints) / dt;
        for j in 0..6 {
            assert!(rates[j].abs() <= limits[j] * 1.02, "joint {} at {} rad/s", j + 1, rates[j]);
        }
    }
}

#[test]
fn on_the_thread_too_the_table_holds_the_gripper_and_an_obstacle_brought_on_stops_it() {
    use teleassist::control::execution::SimulatedArm;
    use teleassist::control::runtime::{
        Clock, Controller, ControllerConfig, ControllerThread, Request,
    };
    use teleassist::control::sticks::StickSample;
    let model = rv80();
    let arm = SimulatedArm::new(&model, model.home);
    let controller = Controller::new(model.clone(), ControllerConfig::default(), arm).unwrap();
    let mut port = ControllerThread::spawn(controller, Clock::Simulated, 100_000).unwrap();
    let c = cell(vec![floor(), table(1.2)]);
    port.set_cell(c.clone()).unwrap();
    let memory = teleassist::memory::SpaceMemory::new(model.gripper_centre_in_ra * 1e3);
    let mut s = teleassist::interpreter::Session::new(
        model.clone(),
        memory,
        port,
        teleassist::interpreter::Waiting::Console,
    );
    // The session sends its own cell (the floor alone) at start: the table again, after it.
    s.port().set_cell(c.clone()).unwrap();
    s.execute("TRADRO Z A 00 V V 100").unwrap();
    for _ in 0..200 {
        s.port().stick(0, StickSample { axes: [-1.0, 0.0, 0.0] }).unwrap();
        s.port().send(Request::Advance { secs: 0.02 }).unwrap();
        let _ = s.poll();
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    let trace = s.port().drain_trace();
    assert!(trace.len() > 100, "{} samples", trace.len());
    let nearest = nearest_over(&trace, &c, 1);
    assert!(nearest >= STOP_M - 1e-3, "{:.1} mm from the table", nearest * 1e3);
    assert!(nearest < 0.05, "it came down to the table: {:.1} mm", nearest * 1e3);
    // The table rises onto the gripper: the thread's controller takes the stop.
    let mut top = 1.2;
    while !s.port().latest().stopped && top < 1.5 {
        top += 0.01;
        s.port().set_cell(cell(vec![floor(), table(top)])).unwrap();
        s.port().send(Request::Advance { secs: 0.02 }).unwrap();
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    let snapshot = s.port().latest();
    assert!(snapshot.stopped, "no stop with the table at {top} m");
    assert!(snapshot.cell_stop.is_some_and(|p| p.other == Other::Obstacle(1)), "{snapshot:?}");
}

#[test]
fn a_path_through_what_the_arm_cannot_reach_is_refused_not_passed() {
    // From x = 0.7 m to x = -0.65 m at y = 0.2, z = 0.8, the gripper pointing as at home: both
    // ends are reachable, the straight line between them passes by the base, where no solution
    // lies within the joint limits. Nothing could check those samples against the cell.
    use teleassist::cell::{PathRefusal, check_path};
    use teleassist::control::runtime::Motion;
    use teleassist::robot::{ArmModel, IkSolver};
    let model = rv80();
    let ik = IkSolver::new(&model);
    let rotation = model.forward(&model.home).rotation();
    let at = |x: f64| nalgebra::Point3::new(x, 0.2, 0.8);
    let ra = ArmModel::ra_for_point(&at(0.7), &rotation, &model.gripper_centre_in_ra);
    let start = ik.solve(&ra).unwrap().nearest_to(&model.home).unwrap().q;
    let monitor = Monitor::new(&model, &cell(vec![floor()]));
    let goal = teleassist_tests::coincide(&model, at(-0.65), rotation, 0.5);
    match check_path(&monitor, &model, &ik, &start, &Motion::Coincide(goal)) {
        Err(PathRefusal::Unreachable { along }) => assert!(along > 0.0 && along < 1.0, "{along}"),
        other => panic!("{other:?}"),
    }
}
