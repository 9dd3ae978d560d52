//! Arms without a spherical wrist (issue 24): the UR5e, written from Universal Robots' published
//! DH table, moves as that table says and its offset wrist's closed form lists every solution (none
//! that a search finds left out); rtb-data's IRB 140, whose joint 6 is 20 mm off axis 5, is
//! searched numerically and says it may miss solutions; the controller's bounded check of such an
//! arm; COINCIs on both stay on their lines, one out of the UR's wrist singularity.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure

mod urdf_support;

use nalgebra::{Isometry3, Vector3};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use teleassist::robot::{IkMethod, IkSolver, Joints, urdf};
use teleassist_tests::{run_lines, rv80, script_session_for};
use urdf_support::{check_with, coinci_stays_straight, reference, text};

/// The UR5e's flange (`tool0`) from Universal Robots' published Denavit–Hartenberg table, in
/// ur_description's `base_link` (half a turn about z from the DH base).
fn ur5e_dh(q: &Joints) -> Isometry3<f64> {
    use std::f64::consts::{FRAC_PI_2, PI};
    let a = [0.0, -0.425, -0.3922, 0.0, 0.0, 0.0];
    let d = [0.1625, 0.0, 0.0, 0.1333, 0.0997, 0.0996];
    let alpha = [FRAC_PI_2, 0.0, 0.0, FRAC_PI_2, -FRAC_PI_2, 0.0];
    let mut pose = Isometry3::rotation(Vector3::z() * PI);
    for i in 0..6 {
        pose = pose
            * Isometry3::rotation(Vector3::z() * q[i])
            * Isometry3::translation(a[i], 0.0, d[i])
            * Isometry3::rotation(Vector3::x() * alpha[i]);
    }
    pose
}

#[test]
fn the_ur5e_moves_as_its_published_dh_and_inverts_in_closed_form() {
    // Axes 2, 3 and 4 parallel, the wrist offset: eight branches, and every joint but the elbow
    // on two turns.
    let model = urdf::from_urdf(&text("ur5e.urdf"), &rv80()).unwrap();
    assert!(!model.spherical_wrist);
    let solver = IkSolver::new(&model);
    assert_eq!(solver.method(), IkMethod::OffsetWrist);
    let q = Joints::from([0.4, -1.2, 1.5, -0.8, 1.1, 0.3]);
    let solutions = solver.solve(&model.world_from_ra(&q)).unwrap();
    assert!(solutions.is_every_solution());
    let mut branches: Vec<Joints> = Vec::new();
    for s in solutions.as_slice() {
        let wrapped = s.q.map(|v| (v + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU));
        if !branches.iter().any(|b| (b - wrapped).amax() < 1e-6) {
            branches.push(wrapped);
        }
    }
    println!("ur5e: {} solutions, {} branches", solutions.as_slice().len(), branches.len());
    assert_eq!(branches.len(), 8, "{branches:?}");
    assert_eq!(solutions.as_slice().len(), 8 * 32, "two turns of five joints in each branch");
    check_with("ur5e.urdf", "ARTIC 0 -100 100 -90 -90 0", ur5e_dh);
}

#[test]
fn an_arm_without_a_closed_form_is_searched_and_says_so() {
    // rtb-data's `irb140.urdf` is not the IRB 140's dimensions: its joint 6 sits 20 mm off joint
    // 5's axis, so its wrist is not spherical and no closed form applies. A numerical search from
    // several starts finds solutions, each landing on the pose, and says it may have missed some;
    // from a nearby start it finds the pose's own joints; a COINCI, inverted whole, stays straight.
    let file = "abb_irb140_description/urdf/irb140.urdf";
    let text = text(file);
    let model = urdf::from_urdf(&text, &rv80()).unwrap();
    assert!(!model.spherical_wrist);
    let solver = IkSolver::new(&model);
    assert_eq!(solver.method(), IkMethod::Search);
    coinci_stays_straight(&model, file, "ARTIC 0 20 -10 0 60 0");
    let names = ["joint_1", "joint_2", "joint_3", "joint_4", "joint_5", "joint_6", "joint_6-tool0"];
    let mut rng = StdRng::seed_from_u64(24);
    let (mut solved, mut most) = (0, 0);
    for _ in 0..20 {
        let q = Joints::from_fn(|i, _| {
            let j = &model.joints[i];
            let (lo, hi) = (j.min_rad.max(-3.0), j.max_rad.min(3.0));
            lo + (hi - lo) * rng.random::<f64>()
        });
        let ours = model.forward(&q).world_from_flange;
        let theirs = reference(&text, &names, &q);
        assert!((ours.translation.vector - theirs.translation.vector).norm() < 1e-9);
        assert!(ours.rotation.angle_to(&theirs.rotation) < 1e-9);
        let pose = model.forward(&q).world_from_ra;
        let near = q.map(|v| v + 0.05);
        let found = solver.nearest(&pose, &near).unwrap();
        assert!((found.q - q).amax() < 1e-6, "from nearby: {found:?} for {q:?}");
        let Ok(solutions) = solver.solve(&pose) else { continue };
        assert!(!solutions.is_every_solution());
        solved += 1;
        most = most.max(solutions.as_slice().len());
        for s in solutions.as_slice() {
            let at = model.forward(&s.q).world_from_ra;
            assert!((at.translation.vector - pose.translation.vector).norm() < 1e-9);
            assert!(at.rotation.angle_to(&pose.rotation) < 1e-9);
            assert_eq!(model.joint_outside_limits(&s.q), None);
        }
    }
    println!("{file}: {solved} of 20 poses solved by the search, at most {most} solutions");
    assert!(solved >= 18, "{solved} of 20");
}

#[test]
fn the_controllers_check_of_a_searched_arm_is_bounded_and_finds_what_the_search_finds() {
    let model = urdf::from_urdf(&text("abb_irb140_description/urdf/irb140.urdf"), &rv80()).unwrap();
    let solver = IkSolver::new(&model);
    let q = Joints::from([0.4, 0.3, -0.2, 0.5, 0.8, -0.3]);
    let pose = model.world_from_ra(&q);
    assert!(solver.reachable(&pose, &model.home).is_ok());
    let far = Isometry3::translation(10.0, 0.0, 1.0);
    let err = solver.reachable(&far, &model.home).unwrap_err().to_string();
    assert!(err.contains("found no solution"), "{err}");
    // Reachable poses from random joints: how many the bounded check admits.
    let mut rng = StdRng::seed_from_u64(7);
    let mut random = || {
        Joints::from_fn(|i, _| {
            let j = &model.joints[i];
            let (lo, hi) = (j.min_rad.max(-3.0), j.max_rad.min(3.0));
            lo + (hi - lo) * rng.random::<f64>()
        })
    };
    let tries = 100;
    let admitted = (0..tries)
        .filter(|_| {
            let target = model.world_from_ra(&random());
            solver.reachable(&target, &random()).is_ok()
        })
        .count();
    println!("the bounded check admits {admitted} of {tries} reachable poses from random joints");
    assert!(admitted >= 95, "{admitted} of {tries}");
    let nan = Isometry3::translation(f64::NAN, 0.0, 1.0);
    assert!(solver.reachable(&nan, &model.home).unwrap_err().to_string().contains("not finite"));
}

#[test]
fn a_ur5e_coinci_out_of_its_wrist_singularity_keeps_its_line() {
    // From q5 = 4° (within the 5.7° where the turn is damped), a COINCI at V 30 whose held
    // attitude swings joints 4 and 6 by some 100° as joint 1 turns: the whole inversion damps the
    // turn, never the guided point, and slows the displacement whose turn it cannot undo, so the
    // point keeps its line (before that slowing, 4.0 mm off it, the wrist at 172°/s).
    use teleassist::control::runtime::ControllerPort as _;
    let model = urdf::from_urdf(&text("ur5e.urdf"), &rv80()).unwrap();
    let mut s = script_session_for(model.clone());
    run_lines(&mut s, &["ARTIC 10 -100 100 -90 4 0 V 50"]);
    let since = s.port().latest().time_secs;
    let from = s.port().latest().tool;
    // Sideways: joint 1 turns by some 20°, joint 5 opens to 22°.
    let to = from + Vector3::new(0.0, 0.2, 0.0);
    let point = format!("DEFIPT AB CO {:.3} {:.3} {:.3}", to.x * 1e3, to.y * 1e3, to.z * 1e3);
    run_lines(&mut s, &[&point, "COINCI MP 01 MA 01 V 30"]);
    let line = (to - from).normalize();
    let (mut worst, mut least_q5) = (0.0_f64, f64::INFINITY);
    for t in s.port().trace().iter().filter(|t| t.time_secs >= since) {
        let d = t.tool - from;
        worst = worst.max((d - line * d.dot(&line)).norm());
        least_q5 = least_q5.min(t.joints[4].abs());
    }
    println!(
        "ur5e: COINCI 200 mm out of the wrist singularity: |q5| from {:.3}°, {:.3} mm off the line \
         at worst",
        least_q5.to_degrees(),
        worst * 1e3
    );
    assert!(least_q5 < 5f64.to_radians(), "the wrist did not start within its damped band");
    assert!(worst < 1e-3, "the COINCI left its line by {:.2} mm", worst * 1e3);
    assert!((s.port().latest().tool - to).norm() < 5e-4);
}

#[test]
fn a_ur5e_guarded_with_generated_shapes_checks_its_forearm_and_upper_arm_against_its_gripper() {
    // The pieces laid along a UR's chain: the upper arm's slab (the shoulder's offset, 138 mm on
    // a UR5e, is not in the chain) must not reach the wrist, nor the home fold the wrist back
    // beside the forearm: either would take the pair out of the check, as touching at home.
    use teleassist::cell::CellModel;
    use teleassist::cell::proximity::Monitor;
    let model = urdf::from_urdf(&text("ur5e.urdf"), &rv80()).unwrap();
    let monitor = Monitor::new(&model, &CellModel::with_floor(vec![]));
    let pairs: Vec<(usize, usize)> = monitor.checked_self_pairs().collect();
    println!("ur5e: its own pairs checked: {pairs:?}");
    for pair in [(2, 6), (3, 6), (2, 5), (1, 6)] {
        assert!(pairs.contains(&pair), "{pair:?} is not checked: {pairs:?}");
    }
}

#[test]
fn a_flood_of_unreachable_coincis_on_a_searched_arm_leaves_the_arm_still_and_the_loop_ticking() {
    // The lease holder's worst: 200 COINCIs out of reach, sent at once to the controller in its
    // real-time thread, on an arm whose check before a motion is a numerical search. Each is
    // refused, the arm stays where it is (the encoder trace), no fault; a reachable one after
    // them still starts and moves the arm.
    use std::time::{Duration, Instant};
    use teleassist::control::execution::SimulatedArm;
    use teleassist::control::runtime::{
        Clock, Controller, ControllerConfig, ControllerPort as _, ControllerThread, Event, Motion,
        Refusal, Request,
    };
    use teleassist_tests::coincide;
    let model = urdf::from_urdf(&text("abb_irb140_description/urdf/irb140.urdf"), &rv80()).unwrap();
    let arm = SimulatedArm::new(&model, model.home);
    let controller = Controller::new(model.clone(), ControllerConfig::default(), arm).unwrap();
    let mut thread = ControllerThread::spawn(controller, Clock::RealTime, 1 << 16).unwrap();
    let home = model.forward(&model.home);
    let rotation = home.rotation();
    let far = coincide(&model, nalgebra::Point3::new(10.0, 0.0, 1.0), rotation, 1.0);
    for id in 1..=200 {
        thread.send(Request::Motion { id, motion: Motion::Coincide(far) }).unwrap();
    }
    let near_point = home.point_in_world(&model.gripper_centre_in_ra) + Vector3::new(0.0, 0.1, 0.0);
    let near = coincide(&model, near_point, rotation, 0.5);
    thread.send(Request::Motion { id: 201, motion: Motion::Coincide(near) }).unwrap();
    let (mut refused, mut started) = (0, false);
    let deadline = Instant::now() + Duration::from_secs(20);
    while !started && Instant::now() < deadline {
        match thread.poll_event() {
            Some(Event::Refused(_, Refusal::Unreachable(_))) => refused += 1,
            Some(Event::Started(201)) => started = true,
            Some(_) => {}
            None => std::thread::sleep(Duration::from_millis(2)),
        }
    }
    std::thread::sleep(Duration::from_millis(500));
    let latest = thread.latest();
    let trace = thread.drain_trace();
    thread.shutdown();
    println!(
        "flood: {refused} of 200 refused as out of reach, the reachable one started: {started}; \
         {} overruns, step at most {:.0} µs",
        latest.timing.overruns, latest.timing.max_step_us
    );
    assert_eq!(refused, 200);
    assert!(started, "the reachable COINCI after the flood never started");
    assert_eq!(latest.fault, None);
    // The arm started at home, went only toward the reachable point, never toward the others.
    let start = home.point_in_world(&model.gripper_centre_in_ra);
    assert!(trace.first().is_some_and(|t| (t.joints - model.home).amax() < 1e-3));
    let farthest = trace.iter().map(|t| (t.tool - start).norm()).fold(0.0, f64::max);
    let off_way = trace
        .iter()
        .map(|t| {
            let d = t.tool - start;
            (d - Vector3::y() * d.y).norm()
        })
        .fold(0.0, f64::max);
    println!(
        "the tool went {:.1} mm from home, {:.2} mm off its way",
        farthest * 1e3,
        off_way * 1e3
    );
    assert!(farthest > 0.01, "the arm never moved toward the reachable point");
    assert!(farthest < 0.105 && off_way < 0.005, "the arm went elsewhere");
}
