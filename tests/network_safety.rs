//! The node owns the arm's safety (issue 22), tried as processes on 127.0.0.1, each judged from
//! the node's own trace of the encoders and its log: a node started with the demonstration cell
//! keeps an operator's joint motion out of the floor and the table from its first tick (no
//! console ever sent it a cell); a motion followed by a hand-back within a millisecond never
//! runs with nobody holding control; of two sessions of one user, the one that hangs loses the
//! lease within 200 ms and a period, whatever the other says; payloads larger than their sender
//! may send are refused without the node's memory growing; `kill -INT` stops the arm first.
//! And motion that stays clear at any speed (issue 23): a box a console puts in a full-speed
//! joint motion's path 0.3 s after its start is never entered, and the arm holds where it stops.
//! And a console on another arm than the node's (issue 24) takes nothing of it in and sends it
//! nothing but a STOP, while one on the node's arm drives it.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure

use std::time::{Duration, Instant};

use teleassist::control::runtime::PortError;
use teleassist::control::runtime::{ControllerPort, Motion, Request};
use teleassist::control::strategy::JointGoal;
use teleassist::robot::{ArmIdentity, ArmModel, Joints};
use teleassist_node::LeaseAsk;
use teleassist_tests::network_support::{
    KeepAlive, console, console_on, demo_cell_file, free_port, lease_lost_times, nearest_over,
    raw_client, resident_kb, serve, teleassist, test_dir, trace_rows, wait_until,
};
use zenoh::Wait as _;

fn endpoint() -> String {
    format!("tcp/127.0.0.1:{}", free_port())
}

fn joints_deg(q: [f64; 6]) -> Joints {
    Joints::from_iterator(q.iter().map(|d| d.to_radians()))
}

fn joint_move(id: u64, q: Joints, speed_fraction: f64) -> Request {
    Request::Motion { id, motion: Motion::Joints(JointGoal { q, speed_fraction }) }
}

#[test]
fn a_node_with_the_demonstration_cell_keeps_motions_out_of_the_floor_and_the_table_from_its_first_tick()
 {
    let dir = test_dir("own-cell");
    let ep = endpoint();
    let trace = dir.join("node.csv");
    let memory = demo_cell_file();
    let args = ["--memory", memory.to_str().unwrap(), "--trace", trace.to_str().unwrap()];
    let _node = serve(&dir, "node", &ep, "own", &args);
    // A console that never sends a cell: straight to the port, as the outsider did.
    let (mut port, link) = console(&ep, "own", "alice", None).unwrap();
    let _alive = KeepAlive::new(&link);
    assert!(wait_until(5.0, || link.status().states > 0));
    assert_eq!(link.status().cell_version, 1, "the node's own cell, the one it started with");
    link.ask(LeaseAsk::Take).unwrap();
    assert!(wait_until(5.0, || link.status().holds()));
    // Into the floor: q2 90°, q3 40° (the gripper would end 290 mm under it), at full speed.
    port.send(joint_move(1, joints_deg([0.0, 90.0, 40.0, 0.0, 90.0, 0.0]), 1.0)).unwrap();
    std::thread::sleep(Duration::from_secs(8));
    let s = port.latest();
    let rows = trace_rows(&trace);
    let (nearest, pair) = nearest_over(&memory, &rows);
    println!("into the floor: nearest {:.1} mm ({pair:?}), {:?}", nearest * 1e3, s.motion_state);
    // No body nearer than the stop distance (20 mm beyond the padding) and a millimetre.
    assert!(nearest >= 0.019, "the arm came {:.1} mm near: {pair:?}", nearest * 1e3);
    assert!(
        (s.joints[1] - 90f64.to_radians()).abs() > 5f64.to_radians(),
        "it reached its goal in the floor"
    );
    // Back up, then down onto the table (its top at z = 650 mm, 1200 to 1800 mm out).
    let epoch = port.latest().stop_epoch;
    port.send(Request::Resume { epoch }).unwrap();
    port.send(joint_move(2, joints_deg([0.0, 0.0, 0.0, 0.0, 90.0, 0.0]), 0.5)).unwrap();
    let home = wait_until(10.0, || (port.latest().joints[1]).abs() < 1e-3);
    let s = port.latest();
    assert!(home, "back home: {:?} {:?} {:?} {:?}", s.motion_state, s.fault, s.cell_stop, s.joints);
    let from = trace_rows(&trace).len();
    port.send(joint_move(3, joints_deg([0.0, 45.0, 20.0, 0.0, 25.0, 0.0]), 1.0)).unwrap();
    std::thread::sleep(Duration::from_secs(6));
    let rows = trace_rows(&trace);
    let (nearest, pair) = nearest_over(&memory, &rows[from..]);
    println!("onto the table: nearest {:.1} mm ({pair:?})", nearest * 1e3);
    assert!(nearest >= 0.019, "the arm came {:.1} mm near: {pair:?}", nearest * 1e3);
}

#[test]
fn a_motion_followed_by_a_hand_back_within_a_millisecond_never_runs_without_a_holder() {
    let dir = test_dir("handback");
    let ep = endpoint();
    let trace = dir.join("node.csv");
    let _node = serve(&dir, "node", &ep, "hb", &["--trace", trace.to_str().unwrap()]);
    let (mut port, link) = console(&ep, "hb", "alice", None).unwrap();
    let _alive = KeepAlive::new(&link);
    assert!(wait_until(5.0, || link.status().states > 0));
    for round in 0..5 {
        link.ask(LeaseAsk::Take).unwrap();
        assert!(wait_until(5.0, || link.status().holds()));
        let start = port.latest().joints;
        let mut goal = start;
        goal[0] += if round % 2 == 0 { 1.0 } else { -1.0 };
        // The motion, then the hand-back at once: both on the same publisher, in order.
        port.send(joint_move(10 + round, goal, 0.5)).unwrap();
        link.ask(LeaseAsk::HandBack).unwrap();
        assert!(wait_until(5.0, || link.status().lease.holder.is_none()));
        std::thread::sleep(Duration::from_millis(800));
        let end = port.latest().joints;
        // Never to its end (a radian at 75°/s takes 0.8 s): refused, or stopped at once.
        let moved = (end - start).amax().to_degrees();
        assert!(
            moved < 3.0,
            "round {round}: the arm moved {moved:.2}° with nobody holding control"
        );
        let epoch = port.latest().stop_epoch;
        link.ask(LeaseAsk::Take).unwrap();
        assert!(wait_until(5.0, || link.status().holds()));
        port.send(Request::Resume { epoch }).unwrap();
        link.ask(LeaseAsk::HandBack).unwrap();
        assert!(wait_until(5.0, || link.status().lease.holder.is_none()));
    }
    // And at rest since: the trace's last second still.
    let rows = trace_rows(&trace);
    let last = rows.last().unwrap().1;
    let tail = rows.iter().rev().take(40);
    let drift =
        tail.flat_map(|r| r.1.iter().zip(last).map(|(a, b)| (a - b).abs())).fold(0.0, f64::max);
    assert!(drift < 0.01, "the arm still moves: {drift}°");
}

#[test]
fn of_two_sessions_of_one_user_the_hung_one_loses_control_whatever_the_other_says() {
    let dir = test_dir("two-windows");
    let ep = endpoint();
    let node = serve(&dir, "node", &ep, "tw", &[]);
    let (mut hung, first) = console(&ep, "tw", "alice", None).unwrap();
    let (_other, second) = console(&ep, "tw", "alice", None).unwrap();
    let alive_first = KeepAlive::new(&first);
    let alive_second = KeepAlive::new(&second);
    assert!(wait_until(5.0, || first.status().states > 0 && second.status().states > 0));
    first.ask(LeaseAsk::Take).unwrap();
    assert!(wait_until(5.0, || first.status().holds()));
    assert!(!second.status().holds(), "the second window does not hold it");
    let mut goal = hung.latest().joints;
    goal[0] += 2.0;
    hung.send(joint_move(1, goal, 0.2)).unwrap();
    assert!(wait_until(5.0, || hung.latest().tool_speed_m_s > 0.02), "moving");
    // The first window hangs (its loop stops reading); the second beats on.
    drop(alive_first);
    let hung_at = Instant::now();
    assert!(
        wait_until(3.0, || lease_lost_times(&node.log_text()).is_some()),
        "{}",
        node.log_text()
    );
    let (heard, asked, line) = lease_lost_times(&node.log_text()).unwrap();
    println!("{line} ({:.0} ms after the hang)", hung_at.elapsed().as_secs_f64() * 1e3);
    // Its heartbeat thread beats while its loop read within 150 ms; then 200 ms of silence.
    assert!(asked - heard <= 0.2 + 0.02 + 0.005, "the stop asked {:.3} s after", asked - heard);
    assert!(hung_at.elapsed() < Duration::from_secs(1));
    assert!(wait_until(1.0, || second.status().lease.holder.is_none()));
    drop(alive_second);
}

#[test]
fn payloads_larger_than_their_sender_may_send_are_refused_without_the_node_growing() {
    let dir = test_dir("oversized");
    let ep = endpoint();
    let node = serve(&dir, "node", &ep, "big", &[]);
    let pid = node.child.id();
    let outsider = raw_client(&ep);
    let key = "teleassist/big/console/eve/s1/request";
    std::thread::sleep(Duration::from_millis(500));
    let before = resident_kb(pid);
    // 200 messages of a megabyte each from a session that holds nothing: refused unread.
    let megabyte = vec![b'x'; 1 << 20];
    for _ in 0..200 {
        outsider.put(key, megabyte.clone()).wait().unwrap();
    }
    // One over the node's largest message: the transport refuses it.
    let _ = outsider.put(key, vec![b'x'; 40 << 20]).wait();
    std::thread::sleep(Duration::from_secs(1));
    let after = resident_kb(pid);
    println!("node resident {before} kB before, {after} kB after 200 MB of oversized payloads");
    assert!(after < before + 64 * 1024, "the node grew from {before} to {after} kB");
    // And it still serves: a console sees it, takes control and is answered.
    let (_port, link) = console(&ep, "big", "alice", None).unwrap();
    let _alive = KeepAlive::new(&link);
    link.ask(LeaseAsk::Take).unwrap();
    assert!(wait_until(5.0, || link.status().holds()), "the node serves on: {}", node.log_text());
}

#[cfg(unix)]
#[test]
fn kill_int_stops_the_arm_before_the_node_ends() {
    let dir = test_dir("sigint");
    let ep = endpoint();
    let trace = dir.join("node.csv");
    let mut node = serve(&dir, "node", &ep, "sig", &["--trace", trace.to_str().unwrap()]);
    let (mut port, link) = console(&ep, "sig", "alice", None).unwrap();
    let _alive = KeepAlive::new(&link);
    link.ask(LeaseAsk::Take).unwrap();
    assert!(wait_until(5.0, || link.status().holds()));
    let mut goal = port.latest().joints;
    goal[0] += 2.0;
    port.send(joint_move(1, goal, 0.5)).unwrap();
    assert!(wait_until(5.0, || port.latest().tool_speed_m_s > 0.1), "moving");
    std::thread::sleep(Duration::from_millis(300));
    let pid = node.child.id().to_string();
    assert!(std::process::Command::new("kill").args(["-INT", &pid]).status().unwrap().success());
    let ended = wait_until(5.0, || node.child.try_wait().unwrap().is_some());
    assert!(ended, "the node did not end: {}", node.log_text());
    assert!(node.child.wait().unwrap().success(), "{}", node.log_text());
    let log = node.log_text();
    assert!(log.contains("node stopped: the arm at rest"), "{log}");
    // From the trace: at rest over its last three strategy ticks (40 ms), short of its goal.
    let rows = trace_rows(&trace);
    let last = rows.last().unwrap().1;
    let tail: Vec<_> = rows.iter().rev().take(3).collect();
    let drift = tail
        .iter()
        .flat_map(|r| r.1.iter().zip(last).map(|(a, b)| (a - b).abs()))
        .fold(0.0, f64::max);
    assert!(drift < 0.005, "the arm still moved as the node ended: {drift}°");
    assert!((last[0] - goal[0].to_degrees()).abs() > 5.0, "it ran to its goal instead");
}

#[test]
fn a_box_put_in_a_full_speed_motions_path_through_the_node_is_never_entered() {
    use teleassist::cell::{CellModel, CellObstacle, Monitor};
    let dir = test_dir("box-in-path");
    let ep = endpoint();
    let trace = dir.join("node.csv");
    let _node = serve(&dir, "node", &ep, "box", &["--trace", trace.to_str().unwrap()]);
    let (mut port, link) = console(&ep, "box", "alice", None).unwrap();
    let _alive = KeepAlive::new(&link);
    assert!(wait_until(5.0, || link.status().states > 0));
    link.ask(LeaseAsk::Take).unwrap();
    assert!(wait_until(5.0, || link.status().holds()));
    // The case: from home at full speed toward (0, 45°, 20°, 0, 25°, 0); 0.3 s after the
    // start a 400 × 400 × 100 mm box, its top at z = 600 mm, under the gripper's way down.
    port.send(joint_move(1, joints_deg([0.0, 45.0, 20.0, 0.0, 25.0, 0.0]), 1.0)).unwrap();
    std::thread::sleep(Duration::from_millis(300));
    let the_box = CellObstacle {
        number: 1,
        name: "BOX".into(),
        shape: teleassist::memory::ObstacleShape::Box {
            size: nalgebra::Vector3::new(400.0, 400.0, 100.0),
        },
        centre: nalgebra::Vector3::new(1.337, 0.0, 0.55),
        rotation: nalgebra::UnitQuaternion::identity(),
        held: false,
    };
    let cell = CellModel::with_floor(vec![the_box]);
    port.set_cell(cell.clone()).unwrap();
    assert!(wait_until(3.0, || link.status().cell_version >= 2), "the node took the box");
    std::thread::sleep(Duration::from_secs(5));
    let rows = trace_rows(&trace);
    let model = teleassist::robot::ArmModel::rv80().unwrap();
    let monitor = Monitor::new(&model, &cell);
    let q_of = |q: &[f64; 6]| Joints::from_iterator(q.iter().map(|d| d.to_radians()));
    let nearest = rows
        .iter()
        .flat_map(|(_, q)| monitor.proximities(&model, &q_of(q)))
        .filter(|p| !p.resting)
        .map(|p| p.distance)
        .fold(f64::INFINITY, f64::min);
    let tool = |q: &[f64; 6]| model.forward(&q_of(q)).point_in_world(&model.gripper_centre_in_ra);
    let end = rows.last().unwrap();
    let drift = rows
        .iter()
        .filter(|(t, _)| *t >= end.0 - 1.0)
        .map(|(_, q)| (tool(q) - tool(&end.1)).norm())
        .fold(0.0, f64::max);
    println!(
        "box in the path through the node: nearest {:.1} mm, {:.3} mm of motion in the last second",
        nearest * 1e3,
        drift * 1e3
    );
    assert!(nearest >= 0.019, "the arm came {:.1} mm near", nearest * 1e3);
    assert!(nearest < 0.06, "it did come down to the box: {:.1} mm", nearest * 1e3);
    assert!(drift <= 1e-4, "it crept {:.3} mm in the last second", drift * 1e3);
}

#[test]
fn a_console_on_another_arm_is_never_the_nodes_console_and_one_on_its_arm_drives_it() {
    // The KUKA KR 16-2 as ROS-Industrial publishes it (fetched by `.ci/arms`).
    let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../target/arms/rtbdata/xacro/kuka_description/kuka_kr16/urdf/kr16_2.urdf");
    let text = std::fs::read_to_string(&file)
        .unwrap_or_else(|e| panic!("{}: {e} (fetched by `bash .ci/arms`)", file.display()));
    let kr16 = teleassist::robot::urdf::from_urdf(&text, &ArmModel::rv80().unwrap()).unwrap();
    let dir = test_dir("other-arm");
    let ep = endpoint();
    let trace = dir.join("node.csv");
    let robot = file.to_str().unwrap();
    let node =
        serve(&dir, "node", &ep, "kr16", &["--robot", robot, "--trace", trace.to_str().unwrap()]);

    assert!(
        node.log_text().contains("the cell guards it with the 7 collision elements of its URDF"),
        "{}",
        node.log_text()
    );
    // A console on the RV80: it hears the node drives another arm, takes nothing of it in,
    // and sends it nothing but a STOP.
    let (mut rv80_port, rv80_link) = console(&ep, "kr16", "rv80", None).unwrap();
    let _rv80_alive = KeepAlive::new(&rv80_link);
    assert!(wait_until(5.0, || rv80_link.status().other_arm.is_some()));
    let theirs = rv80_link.status().other_arm.unwrap();
    assert_eq!(theirs, ArmIdentity::of(&kr16), "the node says which arm it drives");
    assert_eq!(rv80_link.status().states, 0, "none of its states taken in");
    let why = rv80_link.status().refused.unwrap();
    assert_eq!(why, "the node drives kuka_kr16_2, and this console is on RV80 (proxy geometry)");

    assert_eq!(rv80_link.ask(LeaseAsk::Take), Err(PortError::OtherArm));
    let goal = joints_deg([30.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    assert_eq!(rv80_port.send(joint_move(1, goal, 0.5)), Err(PortError::OtherArm));

    // The command line's console on the RV80 says so and ends, having sent nothing.
    let script = dir.join("move.txt");
    std::fs::write(&script, "ARTIC 30 0 0 0 0 0 V 50\n").unwrap();
    let out = teleassist()
        .arg("run")
        .arg(&script)
        .args(["--connect", &ep, "--cell", "kr16", "--user", "cli"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    let told = format!("{ep}: the node drives kuka_kr16_2, and this console is on RV80");
    assert!(err.contains(&told), "{err}");

    // A console on the KR 16-2: nobody took control, it takes it and drives the arm.
    let (mut port, link) = console_on(&kr16, &ep, "kr16", "kuka", None).unwrap();
    let _alive = KeepAlive::new(&link);
    assert!(wait_until(5.0, || link.status().states > 0));
    assert_eq!(link.status().other_arm, None);
    assert_eq!(link.status().lease.holder, None, "the RV80's console never held it");
    link.ask(LeaseAsk::Take).unwrap();
    assert!(wait_until(5.0, || link.status().holds()));
    let mut goal = port.latest().joints;
    goal[0] += 20f64.to_radians();
    port.send(joint_move(2, goal, 0.5)).unwrap();
    assert!(wait_until(10.0, || (port.latest().joints - goal).amax() < 1e-3));
    // Read from the node's encoder trace: the arm went there (degrees).
    let rows = trace_rows(&trace);
    let last = rows.last().unwrap().1;
    assert!((last[0] - goal[0].to_degrees()).abs() < 0.1, "J1 at {:.2}°", last[0]);
    // The RV80's console still has nothing of it, but its STOP is never refused: it goes, and
    // the node takes it.
    assert_eq!(rv80_link.status().states, 0);
    let stops = port.latest().stop_seq;
    assert!(rv80_port.stop().is_ok(), "the node is heard: the STOP is said sent");
    assert!(wait_until(2.0, || port.latest().stop_seq > stops), "the node took the STOP");
}
