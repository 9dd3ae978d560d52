//! The node and its consoles over Zenoh, as separate processes on 127.0.0.1 (SPEC §8): a
//! script run from a remote console ends where the local run ends; another console watches it
//! live and its requests are refused by the node; a take-over moves the lease; the operator's
//! console killed during a joint move stops the arm within 200 ms and one strategy period
//! (from the node's own log and trace); a node killed is noticed within half a second, and
//! rejoined when it comes back.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure

use std::time::Duration;

use teleassist::control::runtime::{ControllerConfig, ControllerPort, Fault, Motion, Request};
use teleassist::control::strategy::JointGoal;
use teleassist_node::LeaseAsk;
use teleassist_tests::network_support::{
    KeepAlive, console, free_port, lease_lost_times, serve, start, teleassist, test_dir,
    trace_rows, wait_until,
};

fn endpoint() -> String {
    format!("tcp/127.0.0.1:{}", free_port())
}

/// The `tool_mm` of a `run --json` answer.
fn tool_mm(json: &str) -> [f64; 3] {
    let v: serde_json::Value = serde_json::from_str(json.trim()).unwrap();
    let t = &v["tool_mm"];
    [0, 1, 2].map(|i| t[i].as_f64().unwrap())
}

const COINCI: &str = "DEFIPT AB CO 1500 -300 900\nDEFITR AB CO 90 0 180\nCOINCI MP 01 MA 01 TP 00 TA 01 V 100\nDEFIPT AB AP MP 00\n";

#[test]
fn a_remote_coincidence_ends_where_the_local_one_ends_and_an_observer_watches_it() {
    let dir = test_dir("coinci");
    let ep = endpoint();
    let _node = serve(&dir, "node", &ep, "t1", &[]);
    let script = dir.join("coinci.txt");
    std::fs::write(&script, COINCI).unwrap();
    // A memory over 64 kB to start from (the node reads such a one apart from its loop), so
    // that what the run leaves with the node is seen to arrive before it hands control back.
    let model = teleassist::robot::ArmModel::rv80().unwrap();
    let mut big = teleassist::memory::SpaceMemory::new(model.gripper_centre_in_ra * 1e3);
    for i in 0..3000 {
        let p = nalgebra::Vector3::new(1000.0 + 0.1 * f64::from(i), -600.0, 600.0);
        big.points_mut(true).add(p).unwrap();
    }
    let memory_file = dir.join("big.json");
    teleassist::memory::file::save(&big, &memory_file).unwrap();

    let (mut watching, bob) = console(&ep, "t1", "bob", None).unwrap();
    assert!(wait_until(5.0, || bob.status().states > 0), "the observer hears the node");
    let start_joints = watching.latest().joints;
    let mut run = teleassist();
    run.arg("run").arg(&script).args(["--connect", &ep, "--cell", "t1", "--user", "alice"]);
    run.arg("--json").arg("--memory").arg(&memory_file);
    let mut alice = start(run, &dir, "alice");

    // Live, from the observer's side: alice takes control, the arm moves, her lines come.
    let (mut saw_alice, mut fastest, mut lines, mut refused) = (false, 0.0_f64, Vec::new(), None);
    let finished = wait_until(60.0, || {
        let s = watching.latest();
        let status = bob.status();
        let holds = status.lease.holder.as_ref().is_some_and(|h| h.user == "alice");
        saw_alice |= holds;
        fastest = fastest.max(s.tool_speed_m_s);
        lines.extend(bob.lines().into_iter().filter(|(from, _)| from.user == "alice"));
        if holds && s.tool_speed_m_s > 0.01 && refused.is_none() {
            // The observer asks for a motion of its own while alice's runs.
            let q = start_joints.map(|v| v + 0.3);
            let motion = Request::Motion {
                id: 77,
                motion: Motion::Joints(JointGoal { q, speed_fraction: 0.5 }),
            };
            watching.send(motion).unwrap();
            refused = Some(String::new());
        }
        if refused.as_deref() == Some("")
            && let Some(why) = bob.refusals().pop()
        {
            refused = Some(why);
        }
        alice.child.try_wait().unwrap().is_some()
    });
    assert!(finished, "the remote run ended: {}", alice.log_text());
    assert!(alice.child.wait().unwrap().success(), "the remote run: {}", alice.log_text());
    assert!(saw_alice, "the observer saw alice hold control");
    assert!(fastest > 0.05, "the observer saw the arm move ({fastest} m/s)");
    let said: Vec<String> = lines.into_iter().flat_map(|(_, l)| l).collect();
    assert!(said.iter().any(|l| l.contains("COINCI")), "the observer saw alice's lines: {said:?}");
    let why = refused.unwrap_or_default();
    assert!(why.contains("observes"), "the node refused the observer's motion: {why:?}");
    let ended: Vec<_> = std::iter::from_fn(|| watching.poll_event()).collect();
    assert!(
        ended.contains(&teleassist::control::runtime::Event::Stopped(77)),
        "the refused motion ends in the observer's port: {ended:?}"
    );

    let remote = std::fs::read_to_string(dir.join("alice.out")).unwrap();
    let mut out = Vec::new();
    let mut err = Vec::new();
    let args = [
        "teleassist",
        "run",
        script.to_str().unwrap(),
        "--json",
        "--memory",
        memory_file.to_str().unwrap(),
    ];
    assert_eq!(teleassist::cli::run(args.map(Into::into), &mut out, &mut err), 0);
    let local = String::from_utf8(out).unwrap();
    let (a, b) = (tool_mm(&remote), tool_mm(&local));
    let gap = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt();
    assert!(gap < 0.1, "remote {a:?} and local {b:?} end {gap} mm apart");

    // The memory alice left with the node reaches a console that joins later.
    let (mut late, carol) = console(&ep, "t1", "carol", None).unwrap();
    assert!(wait_until(5.0, || carol.memory().is_some()), "the node's memory of space");
    let replayed: Vec<_> = std::iter::from_fn(|| late.poll_event()).collect();
    assert!(replayed.is_empty(), "a console that joins late is not told old events: {replayed:?}");
    let (_, json) = carol.memory().unwrap();
    let memory = teleassist::memory::file::from_json(&json, None).unwrap();
    assert_eq!(memory.points(true).len(), 3003, "MA00, the 3 000, the DEFIPT and the taught point");
}

#[test]
fn a_take_over_moves_the_lease_and_the_holder_sees_it() {
    let dir = test_dir("takeover");
    let ep = endpoint();
    let _node = serve(&dir, "node", &ep, "t2", &[]);
    let (_a, alice) = console(&ep, "t2", "alice", None).unwrap();
    let (_b, bob) = console(&ep, "t2", "bob", None).unwrap();
    let (_alive_a, _alive_b) = (KeepAlive::new(&alice), KeepAlive::new(&bob));
    alice.ask(LeaseAsk::Take).unwrap();
    assert!(wait_until(5.0, || alice.status().holds()), "alice takes control");
    let generation = alice.status().lease.generation;
    bob.ask(LeaseAsk::Take).unwrap();
    assert!(wait_until(5.0, || !bob.refusals().is_empty()), "bob cannot simply take it");
    bob.ask(LeaseAsk::TakeOver).unwrap();
    assert!(wait_until(5.0, || bob.status().holds()), "bob takes it over");
    assert!(
        wait_until(5.0, || {
            let s = alice.status();
            !s.holds() && s.lease.generation > generation
        }),
        "alice sees that she lost it"
    );
}

#[test]
fn a_console_whose_loop_stops_reading_loses_control() {
    let dir = test_dir("hung");
    let ep = endpoint();
    let node = serve(&dir, "node", &ep, "t6", &[]);
    let (_port, alice) = console(&ep, "t6", "alice", None).unwrap();
    alice.ask(LeaseAsk::Take).unwrap();
    assert!(wait_until(5.0, || alice.status().holds()));
    // Its process and link thread live on, but nothing reads the state: a hung window.
    std::thread::sleep(Duration::from_millis(600));
    assert!(node.log_text().contains("lease lost: alice"), "{}", node.log_text());
}

#[test]
fn the_operator_killed_during_a_joint_move_stops_the_arm_within_200_ms_and_one_heartbeat() {
    let dir = test_dir("kill");
    let ep = endpoint();
    let trace = dir.join("node.csv");
    let node = serve(&dir, "node", &ep, "t3", &["--trace", trace.to_str().unwrap()]);
    let script = dir.join("artic.txt");
    // A joint move of four seconds: no stick in force, so the sticks' own timeout cannot stop
    // it; only the lease lost can.
    std::fs::write(&script, "ARTIC 120 0 0 0 90 0 V 20\n").unwrap();
    let (mut watching, _bob) = console(&ep, "t3", "bob", None).unwrap();
    let mut run = teleassist();
    run.arg("run").arg(&script).args(["--connect", &ep, "--cell", "t3", "--user", "alice"]);
    let mut alice = start(run, &dir, "alice");
    assert!(
        wait_until(30.0, || watching.latest().tool_speed_m_s > 0.02),
        "the joint move moves the arm: {}",
        alice.log_text()
    );
    std::thread::sleep(Duration::from_millis(500));
    alice.kill();
    assert!(
        wait_until(3.0, || lease_lost_times(&node.log_text()).is_some()),
        "{}",
        node.log_text()
    );
    std::thread::sleep(Duration::from_millis(700));
    let (heard, asked, _) = lease_lost_times(&node.log_text()).unwrap();
    // The lease is lost 200 ms after the last word, to within the node's watch (and the
    // execution period its log reads the controller's clock to).
    assert!(asked - heard >= 0.2 - 0.005, "not before 200 ms: {heard} s, {asked} s");
    let period = ControllerConfig::default().strategy_period_secs;
    assert!(asked - heard <= 0.2 + period, "the stop asked {:.3} s after", asked - heard);
    // From the trace: the arm at rest (no strategy tick moves a joint by 0.01°, 0.5°/s) by
    // 200 ms, one heartbeat period (50 ms) and joint 1's braking from 30°/s after the last word:
    // at its deceleration, then the drives' lag down to 0.5°/s (ln 60 ≈ 4.1 lags).
    let model = teleassist::robot::ArmModel::rv80().unwrap();
    let braking = 30f64.to_radians() / model.servo.accel_rad_s2[0] + 4.1 * model.servo.lag_secs;
    let rows = trace_rows(&trace);
    let moved =
        |w: &[(f64, [f64; 6])]| w[0].1.iter().zip(w[1].1).any(|(a, b)| (a - b).abs() > 0.01);
    let last_motion = rows.windows(2).filter(|w| moved(w)).map(|w| w[1].0).fold(f64::NAN, f64::max);
    assert!(
        last_motion > heard - 0.1,
        "the arm was moving when alice fell silent ({last_motion} s, {heard} s)"
    );
    assert!(
        last_motion <= heard + 0.200 + 0.050 + braking + 1e-9,
        "the arm moved until {last_motion} s, alice last heard at {heard} s"
    );
    let rest = rows.iter().filter(|r| r.0 >= last_motion).map(|r| r.1).collect::<Vec<_>>();
    let drift = rest
        .iter()
        .flat_map(|q| q.iter().zip(rest[0]).map(|(a, b)| (a - b).abs()))
        .fold(0.0, f64::max);
    assert!(drift < 0.05, "and stays there ({drift}°)");
    let s = watching.latest();
    assert!(s.stopped, "the protective stop is latched and shown to the observer");
}

#[test]
fn a_node_killed_is_noticed_within_half_a_second_and_rejoined_when_it_comes_back() {
    let dir = test_dir("restart");
    let ep = endpoint();
    let mut node = serve(&dir, "node", &ep, "t4", &[]);
    let (mut port, alice) = console(&ep, "t4", "alice", None).unwrap();
    let _alive = KeepAlive::new(&alice);
    alice.ask(LeaseAsk::Take).unwrap();
    assert!(wait_until(5.0, || alice.status().holds()));
    node.kill();
    let killed = std::time::Instant::now();
    assert!(wait_until(2.0, || !alice.status().connected), "the console notices");
    assert!(killed.elapsed().as_secs_f64() < 0.6, "within half a second: {:?}", killed.elapsed());
    assert_eq!(port.latest().fault, Some(Fault::NodeSilent), "the port says so");
    let _node = serve(&dir, "node2", &ep, "t4", &[]);
    assert!(wait_until(15.0, || alice.status().connected), "the console rejoins by itself");
    assert_eq!(port.latest().fault, None, "the new node's state replaces the silence");
    assert!(alice.status().lease.holder.is_none(), "a new node gives control to nobody");
    alice.ask(LeaseAsk::Take).unwrap();
    assert!(wait_until(5.0, || alice.status().holds()), "and control can be taken again");
}
