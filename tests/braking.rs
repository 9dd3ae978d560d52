//! Motion that stays clear at any speed (issue 23), judged from what the arm did: every pair's
//! distance computed again from each strategy tick's encoder joints (not the controller's own
//! number), the arm's rest one second after it stopped, and the worst following error at the
//! tool, read from the state. A box put in a fast joint motion's path (the case), a
//! checked COINCI at V 100 with a box put under the gripper 0.1 s after its start, a raw joint
//! motion at full speed toward the table that no session checked, the same under the node's
//! floor of margins, a stick at full deflection onto a table, and the held part of the
//! demonstration pick swung into the column: in each the arm stays at least ds − 1 mm from
//! everything and comes to rest where it stopped. On the stepped controller and on the real-time
//! thread; the node's own case is in `network_safety`.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure

use nalgebra::{UnitQuaternion, Vector3};
use teleassist::cell::{CellModel, CellObstacle};
use teleassist::control::runtime::{ControllerPort, Motion, Request, TraceSample};
use teleassist::control::strategy::JointGoal;
use teleassist::memory::{Margins, ObstacleShape, SpaceMemory};
use teleassist::robot::{ArmModel, Joints};
use teleassist_tests::trace_verdict::{Verdict, holds, judge};
use teleassist_tests::{run_lines, rv80, simulated};

/// The following error at the tool in this state, metres.
fn following_error(model: &ArmModel, p: &mut impl ControllerPort) -> f64 {
    let s = p.latest();
    let tool = |q: &Joints| model.forward(q).point_in_world(&model.gripper_centre_in_ra);
    (tool(&s.joints) - tool(&s.joints_reference)).norm()
}

fn obstacle(number: usize, name: &str, size: [f64; 3], centre: [f64; 3]) -> CellObstacle {
    CellObstacle {
        number,
        name: name.into(),
        shape: ObstacleShape::Box { size: Vector3::from(size) },
        centre: Vector3::from(centre),
        rotation: UnitQuaternion::identity(),
        held: false,
    }
}

/// The target: from home, a joint motion at full speed down to (0, 45°, 20°, 0, 25°, 0).
fn down_fast() -> Motion {
    let q = Joints::from([0.0f64, 45.0, 20.0, 0.0, 25.0, 0.0].map(f64::to_radians));
    Motion::Joints(JointGoal { q, speed_fraction: 1.0 })
}

/// The box: 400 × 400 × 100 mm, its top at z = 600 mm, under the gripper's way down.
fn the_box() -> CellModel {
    CellModel::with_floor(vec![obstacle(1, "BOX", [400.0, 400.0, 100.0], [1.337, 0.0, 0.55])])
}

/// Advances `p` by `ticks` strategy periods; the worst following error over them, metres.
fn advance(model: &ArmModel, p: &mut impl ControllerPort, ticks: u32) -> f64 {
    let mut worst: f64 = 0.0;
    for _ in 0..ticks {
        p.send(Request::Advance { secs: 0.02 }).unwrap();
        worst = worst.max(following_error(model, &mut *p));
    }
    worst
}

#[test]
fn a_box_put_in_a_fast_joint_motions_path_is_never_entered_and_the_arm_holds() {
    // The case, the motion sent past any session: 0.3 s after the start the box is put
    // in the way, 700 mm under the gripper coming down at some 1.5 m/s.
    let model = rv80();
    let mut c = simulated(&model, model.home);
    c.send(Request::Motion { id: 1, motion: down_fast() }).unwrap();
    let mut worst = advance(&model, &mut c, 15);
    c.set_cell(the_box()).unwrap();
    worst = worst.max(advance(&model, &mut c, 450));
    let s = c.latest();
    assert_eq!(s.fault, None);
    let trace = c.take_trace();
    let verdict = judge(&model, &the_box(), &trace, 0.3);
    holds("box in a fast joint motion", &verdict, 0.020, Some(worst));
    assert_eq!(verdict.pair, "body 6 to OB01", "it did come down to the box");
    assert!(verdict.nearest < 0.05, "held near the box: {:.1} mm", verdict.nearest * 1e3);
}

#[test]
fn on_the_real_time_thread_too_the_box_is_never_entered() {
    use teleassist::control::execution::SimulatedArm;
    use teleassist::control::runtime::{Clock, Controller, ControllerConfig, ControllerThread};
    let model = rv80();
    let arm = SimulatedArm::new(&model, model.home);
    let controller = Controller::new(model.clone(), ControllerConfig::default(), arm).unwrap();
    let mut port = ControllerThread::spawn(controller, Clock::Simulated, 100_000).unwrap();
    port.send(Request::Motion { id: 1, motion: down_fast() }).unwrap();
    let mut worst = advance(&model, &mut port, 15);
    // The cell is prepared off the thread and handed to it whole.
    port.set_cell(the_box()).unwrap();
    for _ in 0..450 {
        port.send(Request::Advance { secs: 0.02 }).unwrap();
        std::thread::sleep(std::time::Duration::from_millis(1));
        worst = worst.max(following_error(&model, &mut port));
    }
    let trace = port.drain_trace();
    let verdict = judge(&model, &the_box(), &trace, 0.3);
    holds("box in a fast joint motion, thread", &verdict, 0.020, Some(worst));
}

/// The demonstration cell's memory (floor, table, part, column).
fn demo_memory() -> SpaceMemory {
    teleassist::memory::file::load(&teleassist_tests::network_support::demo_cell_file()).unwrap()
}

/// A script session over the demonstration memory.
fn demo_session() -> teleassist::interpreter::Session<
    teleassist::control::runtime::SteppedController<teleassist::control::execution::SimulatedArm>,
> {
    let model = rv80();
    let ctl = simulated(&model, model.home);
    teleassist::interpreter::Session::new(
        model,
        demo_memory(),
        ctl,
        teleassist::interpreter::Waiting::Script,
    )
}

#[test]
fn a_checked_coincidence_at_v100_meets_a_box_put_under_the_gripper_after_its_start() {
    let model = rv80();
    let mut s = teleassist_tests::script_session();
    // Straight down 700 mm, checked clear; 0.1 s after the start a box is put 120 mm under the
    // gripper (as an operator's DEFIOB).
    run_lines(&mut s, &["DEFIPT AB CO 1080 0 760"]);
    s.execute("COINCI MP 01 MA 01 V 100").unwrap();
    let mut worst = advance(&model, s.port(), 5);
    let z = s.port().latest().tool.z * 1e3;
    s.execute(&format!("DEFIOB BOITE CO 1080 0 {} 400 400 100 NOM BOX", z - 120.0 - 50.0)).unwrap();
    worst = worst.max(advance(&model, s.port(), 400));
    let cell = CellModel::from_memory(s.memory());
    let trace = s.port().take_trace();
    let verdict = judge(&model, &cell, &trace, 0.1);
    holds("box under a V 100 coincidence", &verdict, 0.020, Some(worst));
    assert_eq!(s.port().latest().fault, None);
}

/// A raw joint motion at full speed from home forward and down into the demonstration table,
/// sent past the session (as a node's client may); `margins` in force. With the verdict, the
/// worst following error and the fastest any joint turned (a share of its speed limit), from the
/// trace.
fn into_the_table(margins: Margins) -> (Verdict, f64, f64) {
    let model = rv80();
    let mut c = simulated(&model, model.home);
    let cell = CellModel { margins, ..CellModel::from_memory(&demo_memory()) };
    c.set_cell(cell.clone()).unwrap();
    let q = Joints::from([-10.0f64, 80.0, 30.0, 0.0, 60.0, 0.0].map(f64::to_radians));
    c.send(Request::Motion { id: 1, motion: Motion::Joints(JointGoal { q, speed_fraction: 1.0 }) })
        .unwrap();
    let worst = advance(&model, &mut c, 500);
    assert_eq!(c.latest().fault, None);
    let trace = c.take_trace();
    let limits = model.speed_limits();
    let fastest = trace
        .windows(2)
        .map(|w| {
            let rates = (w[1].joints - w[0].joints) / (w[1].time_secs - w[0].time_secs);
            (0..6).map(|j| rates[j].abs() / limits[j]).fold(0.0, f64::max)
        })
        .fold(0.0, f64::max);
    (judge(&model, &cell, &trace, 0.0), worst, fastest)
}

#[test]
fn a_raw_joint_motion_at_full_speed_toward_the_table_stops_short_of_it() {
    let (verdict, worst, fastest) = into_the_table(Margins::default());
    holds("raw joint motion into the table", &verdict, 0.020, Some(worst));
    assert!(fastest > 0.5, "at full speed: {fastest}");
    assert!(verdict.pair.ends_with("OB01"), "it came down to the table: {}", verdict.pair);
    assert!(verdict.nearest < 0.05, "{:.1} mm", verdict.nearest * 1e3);
}

#[test]
fn the_same_under_the_nodes_floor_of_margins_goes_at_v10_and_stops_short_too() {
    let fine = Margins { stop_mm: 5.0, padding_mm: 2.0, ..Margins::default() };
    let (verdict, worst, fastest) = into_the_table(fine);
    holds("raw joint motion into the table, margins 5/2 mm", &verdict, 0.005, Some(worst));
    assert!(fastest <= 0.1 * 1.05, "V 10 at most under fine margins: {fastest} of a joint's speed");
    assert!(verdict.pair.ends_with("OB01"), "it came down to the table: {}", verdict.pair);
}

#[test]
fn a_stick_at_full_deflection_onto_a_table_is_held_short_of_it() {
    use teleassist::control::sticks::StickSample;
    let model = rv80();
    let mut s = teleassist_tests::script_session();
    // A table 260 mm under the gripper at home; the stick pushed down all the way for 4 s.
    run_lines(&mut s, &["DEFIOB BOITE CO 1080 0 1100 800 800 200 NOM TABLE"]);
    run_lines(&mut s, &["TRADRO Z A 00 V V 100"]);
    s.port().take_trace();
    let mut worst: f64 = 0.0;
    for _ in 0..200 {
        s.port().stick(0, StickSample { axes: [-1.0, 0.0, 0.0] }).unwrap();
        worst = worst.max(advance(&model, s.port(), 1));
    }
    // STOP, the stick still pushed: the rest is judged from there (held at the table, the arm
    // slides along its top as the damper lets it, and the line it was on is its own again once
    // the stick is let go).
    let released = s.port().latest().time_secs;
    s.port().stop().unwrap();
    s.port().stick(0, StickSample { axes: [-1.0, 0.0, 0.0] }).unwrap();
    worst = worst.max(advance(&model, s.port(), 100));
    let cell = CellModel::from_memory(s.memory());
    let trace = s.port().take_trace();
    let verdict = judge(&model, &cell, &trace, released);
    holds("stick onto the table", &verdict, 0.020, Some(worst));
    assert!(verdict.nearest < 0.04, "it came down to the table: {:.1} mm", verdict.nearest * 1e3);
}

#[test]
fn the_held_part_of_the_demonstration_pick_swung_into_the_column_stops_short_of_it() {
    let model = rv80();
    let mut s = demo_session();
    // The pick's first lines: the part taken and lifted.
    run_lines(
        &mut s,
        &[
            "COINCI MP 01 MA 02 TP 00 TA 02 V 60",
            "MARGES 150 5 2",
            "TRADRO Z P 00 A +200 V 10",
            "PRISE OB 02",
            "TRADRO Z P 00 A -200 V 10",
            "MARGES 150 20 10",
        ],
    );
    s.port().take_trace();
    // Then joint 1 swung at full speed toward the column (at -72°, 1.58 m out), past the session.
    let mut q = s.port().latest().joints;
    q[0] = -95f64.to_radians();
    let motion = Motion::Joints(JointGoal { q, speed_fraction: 1.0 });
    s.port().send(Request::Motion { id: 900, motion }).unwrap();
    let worst = advance(&model, s.port(), 300);
    let cell = CellModel::from_memory(s.memory());
    let trace = s.port().take_trace();
    let verdict = judge(&model, &cell, &trace, 0.0);
    holds("held part swung into the column", &verdict, 0.020, Some(worst));
    assert!(verdict.pair.ends_with("OB03"), "it came to the column: {}", verdict.pair);
}

#[test]
fn a_stop_at_any_speed_holds_the_arm_within_its_braking_distance() {
    // STOP in the middle of the joint motion at V 25, 50 and 100, nothing near: the arm
    // brakes within what its joints allow from the speed it had, and stays where it came to rest.
    let model = rv80();
    let accel =
        model.servo.accel_rad_s2 * teleassist::control::coordination::PLANNING_ACCEL_FRACTION;
    println!(
        "| V | speed at the STOP, m/s | tool travel to rest, mm | bound, mm | drift in 1 s, mm |"
    );
    for (percent, at) in [(25.0, 40), (50.0, 25), (100.0, 25)] {
        let mut c = simulated(&model, model.home);
        let Motion::Joints(mut goal) = down_fast() else { unreachable!() };
        goal.speed_fraction = percent / 100.0;
        c.send(Request::Motion { id: 1, motion: Motion::Joints(goal) }).unwrap();
        advance(&model, &mut c, at);
        let s = c.latest();
        let speed = s.tool_speed_m_s;
        let beta =
            teleassist::control::coordination::envelope::braking_rate(&s.joint_rates, &accel);
        let stop_secs = s.time_secs;
        c.stop().unwrap();
        advance(&model, &mut c, 200);
        assert!(c.latest().stopped);
        let trace = c.take_trace();
        let tool =
            |t: &TraceSample| model.forward(&t.joints).point_in_world(&model.gripper_centre_in_ra);
        let from = trace.iter().find(|t| t.time_secs >= stop_secs).map(tool).unwrap();
        let verdict = judge(&model, &CellModel::floor_only(), &trace, stop_secs);
        let rest = trace.iter().find(|t| t.time_secs >= verdict.rest_secs).map(tool).unwrap();
        let travel = (rest - from).norm();
        // Braking the whole motion at β from v, after a strategy period and the servo's lag.
        let bound = speed * (1.0 / (2.0 * beta) + 0.02 + model.servo.lag_secs);
        println!(
            "| {percent:.0} | {speed:.2} | {:.0} | {:.0} | {:.3} |",
            travel * 1e3,
            bound * 1e3,
            verdict.drift * 1e3
        );
        assert!(speed > 0.2 * percent / 100.0, "moving at the STOP: {speed} m/s");
        assert!(
            travel <= bound,
            "V {percent}: {:.0} mm past the STOP, {:.0} allowed",
            travel * 1e3,
            bound * 1e3
        );
        assert!(verdict.drift <= 1e-4, "V {percent}: crept {:.3} mm", verdict.drift * 1e3);
    }
}
