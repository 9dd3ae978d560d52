//! The node's rules on the stepped controller in simulated time, judged from the trace.

use teleassist_core::control::execution::SimulatedArm;
use teleassist_core::control::runtime::web_messages::ToWorker;
use teleassist_core::control::runtime::{
    Controller, ControllerConfig, ControllerPort, Motion, Request, SteppedController, StickSlots,
};
use teleassist_core::control::sticks::StickSample;
use teleassist_core::control::strategy::JointGoal;
use teleassist_core::robot::ArmModel;

use super::{Node, Operators};
use crate::owned_cell::{MarginFloor, NodeCell};
use crate::wire::{ConsoleId, FromNode, LeaseAsk, ToNode, encode_to_node};
use teleassist_core::cell::CellModel;

fn node() -> Node<SteppedController<SimulatedArm>> {
    let model = ArmModel::rv80().unwrap();
    let arm = SimulatedArm::new(&model, model.home);
    let controller = Controller::new(model.clone(), ControllerConfig::default(), arm).unwrap();
    let cell =
        NodeCell::new(&model, CellModel::floor_only(), MarginFloor::default(), vec![]).unwrap();
    Node::new(SteppedController::new(controller, true), cell)
}

fn id(name: &str) -> ConsoleId {
    ConsoleId { user: name.to_owned(), session: "s1".to_owned() }
}

fn say<P: teleassist_core::control::runtime::LeasedPort>(
    node: &mut Node<P>,
    who: &ConsoleId,
    m: &ToNode,
    now: f64,
) -> Option<String> {
    node.receive(who, &encode_to_node(m), now).map(|r| match r {
        FromNode::Refused { reason, .. } => reason,
        _ => String::new(),
    })
}

fn advance(node: &mut Node<SteppedController<SimulatedArm>>, secs: f64) {
    node.port().send(Request::Advance { secs }).unwrap();
}

/// Runs `secs` from `now` in 20 ms steps, `who` sending a heartbeat each, the node watching;
/// the time at the end.
fn run(n: &mut Node<SteppedController<SimulatedArm>>, who: &ConsoleId, now: f64, secs: f64) -> f64 {
    let mut t = now;
    while t < now + secs - 1e-9 {
        say(n, who, &ToNode::Heartbeat, t);
        advance(n, 0.02);
        t += 0.02;
        n.watch(t);
    }
    t
}

/// Stick 0 pushed to `x`, its `written`-th sample.
fn sticks(x: f64, written: u64) -> ToNode {
    let mut slots = StickSlots::default();
    slots.samples[0] = StickSample { axes: [x, 0.0, 0.0] };
    slots.written[0] = written;
    ToNode::Controller(ToWorker::Sticks(slots))
}

#[test]
fn an_observers_requests_are_refused_and_the_holders_carried_out() {
    let mut n = node();
    let (alice, bob) = (id("alice"), id("bob"));
    assert_eq!(say(&mut n, &alice, &ToNode::Lease(LeaseAsk::Take), 0.0), None);
    let mut q = n.port().latest().joints;
    q[0] += 0.2;
    let motion = ToNode::Controller(ToWorker::Request(Request::Motion {
        id: 1,
        motion: Motion::Joints(JointGoal { q, speed_fraction: 0.5 }),
    }));
    let refusal = say(&mut n, &bob, &motion, 0.01).expect("refused");
    assert!(refusal.contains("this console observes"), "{refusal}");
    let now = run(&mut n, &alice, 0.0, 1.0);
    assert!((n.port().latest().joints[0] - q[0]).abs() > 0.1, "the observer's motion did not run");
    assert_eq!(say(&mut n, &alice, &motion, now), None);
    let now = run(&mut n, &alice, now, 3.0);
    assert!((n.port().latest().joints[0] - q[0]).abs() < 1e-3, "the holder's motion ran");
    // Bob cannot take what Alice holds; he can take it over, and then Alice observes.
    let refusal = say(&mut n, &bob, &ToNode::Lease(LeaseAsk::Take), now).unwrap();
    assert!(refusal.contains("alice (session s1) holds control"), "{refusal}");
    assert_eq!(say(&mut n, &bob, &ToNode::Lease(LeaseAsk::TakeOver), now), None);
    let FromNode::State { lease, .. } = n.state() else { panic!() };
    assert_eq!(lease.holder, Some(bob));
    assert!(say(&mut n, &alice, &motion, now).unwrap().contains("observes"));
}

/// A long joint move from `who`, which holds control.
fn long_move(n: &mut Node<SteppedController<SimulatedArm>>, who: &ConsoleId, now: f64) {
    let mut q = n.port().latest().joints;
    q[0] += 2.0;
    let motion = ToNode::Controller(ToWorker::Request(Request::Motion {
        id: 1,
        motion: Motion::Joints(JointGoal { q, speed_fraction: 0.3 }),
    }));
    assert_eq!(say(n, who, &motion, now), None);
}

/// Whether the arm holds still over the trace's samples after `from`, seconds.
fn holds_after(n: &mut Node<SteppedController<SimulatedArm>>, from: f64) -> bool {
    let trace = n.port().take_trace();
    let after: Vec<_> = trace.iter().filter(|t| t.time_secs > from).collect();
    let Some(end) = after.last().map(|t| t.joints) else { return false };
    after.iter().all(|t| (t.joints - end).norm() < 1e-4)
}

#[test]
fn anyone_may_stop_the_arm() {
    let mut n = node();
    let (alice, bob) = (id("alice"), id("bob"));
    say(&mut n, &alice, &ToNode::Lease(LeaseAsk::Take), 0.0);
    long_move(&mut n, &alice, 0.0);
    let now = run(&mut n, &alice, 0.0, 0.5);
    assert!(n.port().latest().joint_rates.norm() > 0.05, "moving");
    assert_eq!(say(&mut n, &bob, &ToNode::Controller(ToWorker::Stop { seq: 1 }), now), None);
    run(&mut n, &alice, now, 1.0);
    let s = n.port().latest();
    assert!(s.stopped && n.lease().holds(&alice), "stopped by the observer, the lease kept");
    assert!(holds_after(&mut n, now + 0.4), "the observer's STOP stopped the arm");
}

#[test]
fn handing_back_while_the_arm_moves_stops_it_and_no_console_runs_the_clock() {
    let mut n = node();
    let alice = id("alice");
    say(&mut n, &alice, &ToNode::Lease(LeaseAsk::Take), 0.0);
    long_move(&mut n, &alice, 0.0);
    let now = run(&mut n, &alice, 0.0, 0.3);
    assert_eq!(say(&mut n, &alice, &ToNode::Lease(LeaseAsk::HandBack), now), None);
    advance(&mut n, 1.0);
    assert!(n.port().latest().stopped);
    assert!(holds_after(&mut n, 0.8));
    say(&mut n, &alice, &ToNode::Lease(LeaseAsk::Take), 1.3);
    for request in [Request::Advance { secs: 10.0 }, Request::Shutdown] {
        let refusal = say(&mut n, &alice, &ToNode::Controller(ToWorker::Request(request)), 1.3);
        assert!(refusal.unwrap().contains("real time"));
    }
    assert!(n.port().latest().time_secs < 2.0, "no console advanced the clock");
}

#[test]
fn a_silent_holders_late_message_finds_its_control_lost() {
    let mut n = node();
    let alice = id("alice");
    say(&mut n, &alice, &ToNode::Lease(LeaseAsk::Take), 0.0);
    long_move(&mut n, &alice, 0.0);
    advance(&mut n, 0.1);
    // Five seconds of silence, nothing watching in between; then its queued sticks arrive.
    let refusal = say(&mut n, &alice, &sticks(0.5, 1), 5.2).expect("refused");
    assert!(refusal.contains("observes"), "{refusal}");
    assert!(n.lease().state().holder.is_none());
    advance(&mut n, 1.0);
    assert!(n.port().latest().stopped, "the lost lease took the stop");
}

#[test]
fn the_operators_silence_stops_the_arm_within_200_ms_and_one_period() {
    let mut n = node();
    let alice = id("alice");
    say(&mut n, &alice, &ToNode::Lease(LeaseAsk::Take), 0.0);
    // A long joint move stands for the arm moving when the link dies; the operator's sticks and
    // heartbeats come every 20 ms until then.
    let mut q = n.port().latest().joints;
    q[0] += 2.0;
    let motion = ToNode::Controller(ToWorker::Request(Request::Motion {
        id: 1,
        motion: Motion::Joints(JointGoal { q, speed_fraction: 0.3 }),
    }));
    say(&mut n, &alice, &motion, 0.0);
    let period = 0.005;
    let mut now = 0.0;
    let mut written = 0;
    // Heartbeats and sticks every 20 ms for a second: moving, never stopped.
    while now < 1.0 {
        written += 1;
        say(&mut n, &alice, &sticks(0.5, written), now);
        say(&mut n, &alice, &ToNode::Heartbeat, now);
        advance(&mut n, 0.02);
        now += 0.02;
        assert_eq!(n.watch(now), None);
    }
    assert!(!n.port().latest().stopped);
    let moving = n.port().latest().joint_rates.norm();
    assert!(moving > 0.05, "the arm moves: {moving} rad/s");
    // Then silence (the console killed): the node's own clock goes on in execution periods.
    let last_heard = now - 0.02;
    let mut lost_at = None;
    while now < last_heard + 1.0 {
        advance(&mut n, period);
        now += period;
        if let Some(change) = n.watch(now) {
            assert!(matches!(change, crate::LeaseChange::Lost(ref c) if c == &alice));
            lost_at = Some(now);
        }
    }
    let lost_at = lost_at.expect("the lease was lost");
    assert!(
        lost_at - last_heard <= 0.2 + period + 1e-9,
        "lost after {:.3} s",
        lost_at - last_heard
    );
    // From the trace: the arm came to rest, latched, and did not move after.
    let s = n.port().latest();
    assert!(s.stopped, "a latched protective stop");
    let trace = n.port().take_trace();
    // A category 2 stop: braked on the joints' acceleration limits, then held.
    let after: Vec<_> = trace.iter().filter(|t| t.time_secs > lost_at + 0.3).collect();
    let end = after.last().unwrap().joints;
    let drift = after.iter().map(|t| (t.joints - end).norm()).fold(0.0, f64::max);
    assert!(!after.is_empty() && drift < 1e-4, "the arm holds: {drift} rad");
    // The lost console's messages do not drive it: it observes until it takes control again.
    let refusal = say(&mut n, &alice, &sticks(0.5, written + 1), now).unwrap();
    assert!(refusal.contains("observes"), "{refusal}");
}

#[test]
fn a_take_over_while_the_arm_moves_stops_it_and_a_refused_motion_is_named() {
    let mut n = node();
    let (alice, bob) = (id("alice"), id("bob"));
    say(&mut n, &alice, &ToNode::Lease(LeaseAsk::Take), 0.0);
    long_move(&mut n, &alice, 0.0);
    let now = run(&mut n, &alice, 0.0, 0.3);
    assert!(n.port().latest().joint_rates.norm() > 0.05, "moving");
    assert_eq!(say(&mut n, &bob, &ToNode::Lease(LeaseAsk::TakeOver), now), None);
    let now = run(&mut n, &bob, now, 1.0);
    assert!(n.port().latest().stopped, "bob did not start what ran: it is stopped");
    assert!(holds_after(&mut n, now - 0.5));
    // Alice's motion, refused now that she observes, is named, so that her console ends it.
    let motion = ToNode::Controller(ToWorker::Request(Request::Motion {
        id: 9,
        motion: Motion::Joints(JointGoal { q: n.port().latest().joints, speed_fraction: 0.3 }),
    }));
    let refused = n.receive(&alice, &encode_to_node(&motion), now);
    assert!(matches!(refused, Some(FromNode::Refused { motion: Some(9), .. })), "{refused:?}");
}

#[test]
fn a_second_session_of_the_holders_user_is_another_console() {
    let mut n = node();
    let alice = id("alice");
    let forgotten = ConsoleId { user: "alice".to_owned(), session: "s2".to_owned() };
    say(&mut n, &alice, &ToNode::Lease(LeaseAsk::Take), 0.0);
    long_move(&mut n, &alice, 0.0);
    // Alice's first window hangs; her second, forgotten, beats every 20 ms.
    let refusal = say(&mut n, &forgotten, &sticks(0.5, 1), 0.01).expect("refused");
    assert!(refusal.contains("observes"), "its sticks do not drive: {refusal}");
    let mut now = 0.0;
    let mut lost = None;
    while now < 0.5 {
        say(&mut n, &forgotten, &ToNode::Heartbeat, now);
        advance(&mut n, 0.005);
        now += 0.005;
        if n.watch(now).is_some() {
            lost.get_or_insert(now);
        }
    }
    let lost = lost.expect("the hung session lost control");
    assert!(lost <= 0.2 + 0.005 + 1e-9, "lost at {lost} s");
    assert!(n.port().latest().stopped);
}

#[test]
fn only_the_nodes_operators_take_control_and_an_observers_large_message_is_refused_unread() {
    let mut n = node().with_operators(Operators::Only(vec!["alice".to_owned()]));
    let (alice, bob) = (id("alice"), id("bob"));
    let refusal = say(&mut n, &bob, &ToNode::Lease(LeaseAsk::Take), 0.0).unwrap();
    assert!(refusal.contains("bob may observe only"), "{refusal}");
    let refusal = say(&mut n, &bob, &ToNode::Lease(LeaseAsk::TakeOver), 0.0).unwrap();
    assert!(refusal.contains("observe only"), "{refusal}");
    assert_eq!(say(&mut n, &alice, &ToNode::Lease(LeaseAsk::Take), 0.0), None);
    // Bob's STOP counts all the same.
    assert_eq!(say(&mut n, &bob, &ToNode::Controller(ToWorker::Stop { seq: 1 }), 0.01), None);
    assert!(n.port().latest().stopped);
    // Anything large from a console that does not hold control is refused before it is read.
    let big = format!("{{\"Lines\":[\"{}\"]}}", "x".repeat(super::OBSERVER_MAX_BYTES));
    let refusal = n.receive(&bob, &big, 0.02);
    assert!(
        matches!(&refusal, Some(FromNode::Refused { reason, .. }) if reason.contains("was not read")),
        "{refusal:?}"
    );
    assert_eq!(n.max_bytes(&alice), super::HOLDER_MAX_BYTES);
}

#[test]
fn a_consoles_cell_cannot_take_the_nodes_floor_away_and_the_state_carries_its_number() {
    let mut n = node();
    let alice = id("alice");
    say(&mut n, &alice, &ToNode::Lease(LeaseAsk::Take), 0.0);
    let FromNode::State { cell_version, insecure, .. } = n.state() else { panic!() };
    assert_eq!((cell_version, insecure), (1, false));
    // A cell without the floor is refused at the boundary.
    let mut no_floor = CellModel::floor_only();
    no_floor.obstacles.clear();
    let refusal = say(&mut n, &alice, &ToNode::Controller(ToWorker::Cell(no_floor)), 0.01);
    assert!(refusal.unwrap().contains("the floor must be OB00"), "not a valid cell");
    // A joint move that takes the gripper through the floor: the controller guards it from its
    // first tick; from the encoder trace, no body of the arm comes within the stop distance.
    let mut q = n.port().latest().joints;
    q[1] = 90f64.to_radians();
    q[2] = 40f64.to_radians();
    let motion = ToNode::Controller(ToWorker::Request(Request::Motion {
        id: 4,
        motion: Motion::Joints(JointGoal { q, speed_fraction: 0.5 }),
    }));
    assert_eq!(say(&mut n, &alice, &motion, 0.02), None);
    run(&mut n, &alice, 0.02, 4.0);
    let model = ArmModel::rv80().unwrap();
    let floor = teleassist_core::cell::Monitor::new(&model, &CellModel::floor_only());
    let nearest = n
        .port()
        .take_trace()
        .iter()
        .flat_map(|t| floor.proximities(&model, &t.joints))
        .map(|p| p.distance)
        .fold(f64::INFINITY, f64::min);
    // Held off it (slowed by the damper, or stopped): no body nearer than the stop distance
    // (20 mm beyond the padding) and a millimetre, the goal never reached.
    let s = n.port().latest();
    assert!(nearest >= 0.019, "the arm came {:.1} mm from the floor", nearest * 1e3);
    assert!((s.joints - q).amax() > 1f64.to_radians(), "the arm reached its goal in the floor");
}

#[test]
fn a_motion_then_a_hand_back_at_once_never_runs_on_the_real_time_thread() {
    use teleassist_core::control::runtime::{Clock, ControllerThread};
    let model = ArmModel::rv80().unwrap();
    let arm = SimulatedArm::new(&model, model.home);
    let controller = Controller::new(model.clone(), ControllerConfig::default(), arm).unwrap();
    let thread = ControllerThread::spawn(controller, Clock::RealTime, 0).unwrap();
    let cell =
        NodeCell::new(&model, CellModel::floor_only(), MarginFloor::default(), vec![]).unwrap();
    let mut n = Node::new(thread, cell);
    let alice = id("alice");
    let start = std::time::Instant::now();
    let now = || start.elapsed().as_secs_f64();
    for round in 0..20 {
        assert_eq!(say(&mut n, &alice, &ToNode::Lease(LeaseAsk::Take), now()), None);
        let epoch = n.port().latest().stop_epoch;
        let resume = ToNode::Controller(ToWorker::Request(Request::Resume { epoch }));
        say(&mut n, &alice, &resume, now());
        std::thread::sleep(std::time::Duration::from_millis(12));
        let before = n.port().latest().joints;
        let mut q = before;
        q[0] += if round % 2 == 0 { 0.5 } else { -0.5 };
        let motion = ToNode::Controller(ToWorker::Request(Request::Motion {
            id: 100 + round,
            motion: Motion::Joints(JointGoal { q, speed_fraction: 1.0 }),
        }));
        // The motion, and the hand-back a few microseconds after: the motion is still queued
        // for the controller's next tick when control is given up.
        assert_eq!(say(&mut n, &alice, &motion, now()), None);
        assert_eq!(say(&mut n, &alice, &ToNode::Lease(LeaseAsk::HandBack), now()), None);
        // Run, it would have turned joint 1 by degrees in 150 ms (its acceleration's ramp).
        std::thread::sleep(std::time::Duration::from_millis(150));
        let s = n.port().latest();
        let moved = (s.joints - before).amax().to_degrees();
        assert!(moved < 0.2, "round {round}: moved {moved:.2}° with nobody holding control");
        assert_eq!(s.motion, teleassist_core::control::runtime::MotionKind::Idle, "round {round}");
    }
}
