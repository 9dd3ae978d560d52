//! The three control levels end to end on the simulated arm (servo lag, acceleration limits,
//! encoder resolution on): straight coincidence moves, joint moves, singularities, joint limits,
//! refusals, faults, and the worker thread in real time against simulated time.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure

use nalgebra::{Point3, UnitQuaternion, Vector3};
use teleassist::control::runtime::Motion;
use teleassist::control::runtime::{
    ControllerPort, Event, MotionState, Refusal, Request, Snapshot,
};
use teleassist::control::strategy::JointGoal;
use teleassist::robot::IkError;
use teleassist_tests::{angle_between_deg, coincide, distance_to_segment, rv80, simulated};

fn done_within(port: &mut impl ControllerPort, secs: f64) -> Snapshot {
    let _ = port.send(Request::Advance { secs });
    port.latest()
}

/// A 500 mm coincidence with a 30° turn, from home, at V 50 and V 100: converges within 0.1 mm and
/// 0.05°, and the gripper centre (from the encoders) stays within 1 mm of the straight segment.
#[test]
fn coincidence_is_straight_and_converges() {
    let model = rv80();
    for speed in [0.5, 1.0] {
        let mut ctl = simulated(&model, model.home);
        let start = ctl.latest().tool;
        let start_rotation = ctl.latest().rotation;
        let target = start + Vector3::new(0.0, 0.3, -0.4);
        let rotation = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 30f64.to_radians())
            * start_rotation;
        let goal = coincide(&model, target, rotation, speed);
        ctl.send(Request::Motion { id: 1, motion: Motion::Coincide(goal) }).unwrap();
        let done = ctl.run_until(10.0, |s| s.motion_state == MotionState::Done);
        let end = ctl.latest();
        assert!(done, "not done after 10 s at V {}: {:?}", speed * 100.0, end.motion_state);
        let deviation = ctl
            .trace()
            .iter()
            .map(|s| distance_to_segment(&s.tool, &start, &target))
            .fold(0.0, f64::max);
        let peak_speed = ctl
            .trace()
            .windows(2)
            .map(|w| (w[1].tool - w[0].tool).norm() / (w[1].time_secs - w[0].time_secs))
            .fold(0.0, f64::max);
        println!(
            "V {}: done at {:.2} s, deviation {:.3} mm, peak {:.0} mm/s, final error {:.4} mm {:.4}°",
            speed * 100.0,
            end.time_secs,
            deviation * 1e3,
            peak_speed * 1e3,
            (end.tool - target).norm() * 1e3,
            angle_between_deg(&end.rotation, &rotation)
        );
        assert!((end.tool - target).norm() < 1e-4, "final position error");
        assert!(angle_between_deg(&end.rotation, &rotation) < 0.05, "final attitude error");
        assert!(deviation < 1e-3, "path left the straight line by {:.3} mm", deviation * 1e3);
        assert!(peak_speed <= 1.5 * speed * 1.02, "speed limit: {peak_speed}");
    }
}

#[test]
fn joint_move_arrives_on_every_joint_together() {
    let model = rv80();
    let mut ctl = simulated(&model, model.home);
    let mut target = model.home;
    target[0] = 40f64.to_radians();
    target[1] = 10f64.to_radians();
    target[3] = -60f64.to_radians();
    let goal = JointGoal { q: target, speed_fraction: 0.5 };
    ctl.send(Request::Motion { id: 7, motion: Motion::Joints(goal) }).unwrap();
    let mut halfway = [f64::NAN; 6];
    let start = model.home;
    let done = ctl.run_until(20.0, |s| {
        // Record, for each joint, the progress fraction when joint 1 is halfway.
        let progress = (s.joints[0] - start[0]) / (target[0] - start[0]);
        if halfway[0].is_nan() && progress >= 0.5 {
            for i in 0..6 {
                let span = target[i] - start[i];
                halfway[i] = if span.abs() > 1e-9 { (s.joints[i] - start[i]) / span } else { 0.5 };
            }
        }
        s.motion_state == MotionState::Done
    });
    assert!(done);
    assert!((ctl.latest().joints - target).amax() < 0.01f64.to_radians());
    for f in halfway {
        assert!((f - 0.5).abs() < 0.05, "joints not synchronised: {halfway:?}");
    }
    assert_eq!(ctl.poll_event(), Some(Event::Started(7)));
    assert_eq!(ctl.poll_event(), Some(Event::Done(7)));
}

#[test]
fn unreachable_target_is_refused_with_the_distance() {
    let model = rv80();
    let mut ctl = simulated(&model, model.home);
    let rotation = ctl.latest().rotation;
    let goal = coincide(&model, Point3::new(3.5, 0.0, 1.0), rotation, 0.5);
    ctl.send(Request::Motion { id: 3, motion: Motion::Coincide(goal) }).unwrap();
    match ctl.poll_event() {
        Some(Event::Refused(3, Refusal::Unreachable(IkError::OutOfReach { by_mm }))) => {
            assert!(by_mm > 1000.0 && by_mm < 2000.0, "{by_mm}");
        }
        other => panic!("{other:?}"),
    }
    let snapshot = done_within(&mut ctl, 0.5);
    assert!((snapshot.joints - model.home).amax() < 1e-4, "a refused motion moved the arm");
}

#[test]
fn joint_target_beyond_a_limit_is_refused_naming_the_joint() {
    let model = rv80();
    let mut ctl = simulated(&model, model.home);
    let mut q = model.home;
    q[2] = 80f64.to_radians();
    ctl.send(Request::Motion {
        id: 4,
        motion: Motion::Joints(JointGoal { q, speed_fraction: 0.2 }),
    })
    .unwrap();
    let Some(Event::Refused(4, refusal)) = ctl.poll_event() else { panic!("not refused") };
    assert_eq!(refusal.to_string(), "joint 3 target 80.0° is outside its limits -60…65°");
}
