//! The controller's safety properties on the simulated arm: driving through each singularity
//! never commands a joint beyond its speed, no joint ever leaves its limits, a motion blocked at a
//! limit is reported with the joint, and hardware failures become faults.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use teleassist::control::coordination::SOFT_LIMIT_MARGIN_RAD;
use teleassist::control::execution::SimulatedArm;
use teleassist::control::runtime::{
    BlockReason, ControllerPort, Event, Motion, MotionState, Refusal, Request, SteppedController,
};
use teleassist::robot::{ArmModel, Joints};
use teleassist_tests::{coincide, rv80, simulated};

/// Runs a motion to its end (done or blocked, at most `max_secs`), checking at every tick that
/// the joint reference and the encoders stay 0.2° inside the limits, and from the trace (the encoders at
/// every strategy tick) that no joint moved faster than its speed limit: what the arm did, not
/// what the servo's clamp guarantees. Returns the final state and whether the operator was told
/// of a singularity (damping on, or a singularity named).
fn drive(
    model: &ArmModel,
    ctl: &mut SteppedController<SimulatedArm>,
    motion: &Motion,
    max_secs: f64,
) -> (MotionState, bool) {
    ctl.send(Request::Motion { id: 1, motion: *motion }).unwrap();
    let (min, max) = (model.min_limits(), model.max_limits());
    let mut told = false;
    let mut state = MotionState::Running;
    // The controller keeps its reference 0.2° inside each limit; the encoders, what the arm
    // did, must stay there too (to two counts of their resolution): never the mechanical stop,
    // which the simulator's own clamp would hide.
    let inside = SOFT_LIMIT_MARGIN_RAD - 0.002f64.to_radians();
    for _ in 0..teleassist::control::periods::periods_in(max_secs, 0.005) {
        ctl.tick();
        let s = ctl.latest();
        for (what, q) in [("reference", s.joints_reference), ("encoders", s.joints)] {
            for i in 0..6 {
                assert!(
                    q[i] >= min[i] + inside && q[i] <= max[i] - inside,
                    "joint {}'s {what} within 0.2° of its limit: {:.4}°",
                    i + 1,
                    q[i].to_degrees()
                );
            }
        }
        told |= s.damped || s.singularity.near.is_some();
        assert_eq!(s.fault, None);
        state = s.motion_state;
        if !matches!(state, MotionState::Running) {
            break;
        }
    }
    joint_speeds_within_limits(model, ctl.trace());
    (state, told)
}

/// From the trace: every joint's speed between two strategy ticks within its limit (the
/// encoders resolve 0.001°, a few hundredths of a degree a second over 20 ms).
fn joint_speeds_within_limits(
    model: &ArmModel,
    trace: &[teleassist::control::runtime::TraceSample],
) {
    let speed = model.speed_limits();
    for pair in trace.windows(2) {
        let dt = pair[1].time_secs - pair[0].time_secs;
        let v = (pair[1].joints - pair[0].joints) / dt;
        for i in 0..6 {
            let allowed = speed[i] + 2.0 * 0.001f64.to_radians() / dt;
            assert!(
                v[i].abs() <= allowed,
                "joint {} at {:.2}°/s over its {:.2}°/s at t = {:.2} s",
                i + 1,
                v[i].abs().to_degrees(),
                speed[i].to_degrees(),
                pair[0].time_secs
            );
        }
    }
    assert!(trace.len() > 10, "no trace recorded");
}

fn start_at(model: &ArmModel, q: Joints) -> SteppedController<SimulatedArm> {
    simulated(model, q)
}

#[test]
fn through_the_wrist_singularity() {
    let model = rv80();
    let q_from = Joints::from([0.0, 0.2, 0.1, 0.0, 30f64.to_radians(), 0.0]);
    let mut q_to = q_from;
    q_to[4] = -30f64.to_radians();
    let target = model.world_from_ra(&q_to);
    let mut ctl = start_at(&model, q_from);
    let centre = target * Point3::from(model.gripper_centre_in_ra);
    let goal = coincide(&model, centre, target.rotation, 1.0);
    let (state, told) = drive(&model, &mut ctl, &Motion::Coincide(goal), 20.0);
    assert_eq!(state, MotionState::Done, "{state:?}");
    assert!(told, "the operator was not told of the wrist singularity");
    // And a turn demanding the lost direction right at the singularity.
    let q_at = Joints::from([0.0, 0.2, 0.1, 0.0, 0.5f64.to_radians(), 0.0]);
    let mut ctl = start_at(&model, q_at);
    let here = model.world_from_ra(&q_at);
    let turned = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.6) * here.rotation;
    let centre = here * Point3::from(model.gripper_centre_in_ra);
    let (state, _) =
        drive(&model, &mut ctl, &Motion::Coincide(coincide(&model, centre, turned, 1.0)), 20.0);
    assert_eq!(state, MotionState::Done, "{state:?}");
}

#[test]
fn through_the_shoulder_singularity() {
    let model = rv80();
    let forward = UnitQuaternion::from_euler_angles(0.0, std::f64::consts::FRAC_PI_2, 0.0);
    let pose = |x: f64| Isometry3::from_parts(Translation3::new(x, 0.01, 1.9), forward);
    let start = model.inverse(&pose(0.4)).unwrap().nearest_to(&model.home).unwrap().q;
    let mut ctl = start_at(&model, start);
    // A straight line for P that passes 10 mm from axis 1.
    let end = pose(-0.3);
    let centre = end * Point3::from(model.gripper_centre_in_ra);
    let (state, told) =
        drive(&model, &mut ctl, &Motion::Coincide(coincide(&model, centre, forward, 1.0)), 30.0);
    assert_eq!(state, MotionState::Done, "{state:?}");
    assert!(told, "the operator was not told of the shoulder singularity");
}

#[test]
fn toward_the_stretched_elbow() {
    // This arm's elbow singularity (forearm in line with the upper arm) lies beyond joint 3's
    // limit: a straight reach outward reaches its target, with no runaway.
    let model = rv80();
    let mut ctl = start_at(&model, model.home);
    let down = ctl.latest().rotation;
    let goal = coincide(&model, Point3::new(1.8, 0.0, 1.1), down, 1.0);
    let (state, _) = drive(&model, &mut ctl, &Motion::Coincide(goal), 30.0);
    assert_eq!(state, MotionState::Done, "{state:?}");
    let s = ctl.latest();
    println!("elbow: {state:?}, margin {:.1}°", s.singularity.elbow_deg);
}

#[test]
fn a_straight_path_into_a_joint_limit_is_blocked_naming_the_joint() {
    let model = rv80();
    let mut q = model.home;
    q[5] = 350f64.to_radians();
    let mut ctl = start_at(&model, q);
    let here = model.world_from_ra(&q);
    // Turning the tool +30° about its own Z needs joint 6 at 380°: beyond its 360° limit, though
    // the target itself is reachable with joint 6 at 20°.
    let turned =
        here.rotation * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 30f64.to_radians());
    let centre = here * Point3::from(model.gripper_centre_in_ra);
    let (state, _) =
        drive(&model, &mut ctl, &Motion::Coincide(coincide(&model, centre, turned, 0.5)), 20.0);
    assert_eq!(state, MotionState::Blocked(BlockReason::JointLimit(6)));
    assert_eq!(state.to_string_reason(), "blocked at the limit of joint 6");
    let q6 = ctl.latest().joints[5];
    let edge = model.joints[5].max_rad - SOFT_LIMIT_MARGIN_RAD;
    assert!(q6 <= edge + 0.002f64.to_radians() && q6 > 359f64.to_radians(), "{}", q6.to_degrees());
}

trait Reason {
    fn to_string_reason(&self) -> String;
}

impl Reason for MotionState {
    fn to_string_reason(&self) -> String {
        match self {
            MotionState::Blocked(reason) => reason.to_string(),
            other => format!("{other:?}"),
        }
    }
}

#[test]
fn a_fault_refuses_motions_until_reset() {
    use teleassist::control::execution::HardwareError;
    use teleassist::control::runtime::{Controller, ControllerConfig, Fault};

    let model = rv80();
    let hardware = teleassist_tests::FlakyDrives::new(&model, 50..u32::MAX);
    let controller = Controller::new(model.clone(), ControllerConfig::default(), hardware).unwrap();
    let mut ctl = SteppedController::new(controller, false);
    let target = ctl.latest().tool + Vector3::new(0.0, 0.2, 0.0);
    let goal = coincide(&model, target, ctl.latest().rotation, 0.5);
    ctl.send(Request::Motion { id: 1, motion: Motion::Coincide(goal) }).unwrap();
    ctl.advance(1.0);
    let s = ctl.latest();
    assert_eq!(s.fault, Some(Fault::Hardware(HardwareError::Disconnected)));
    assert_eq!(s.motion_state, MotionState::Stopped);
    let events: Vec<Event> = std::iter::from_fn(|| ctl.poll_event()).collect();
    assert!(
        events.contains(&Event::Faulted(Fault::Hardware(HardwareError::Disconnected))),
        "{events:?}"
    );
    ctl.send(Request::Motion { id: 2, motion: Motion::Coincide(goal) }).unwrap();
    assert_eq!(ctl.poll_event(), Some(Event::Refused(2, Refusal::Faulted)));
}
