//! The pairs of the arm's bodies checked against each other (issue 23, item 7), from the arm's
//! sampled reach: the shipped matrix is what its own sampling makes; the wrist sampled finely at
//! several arm poses never brings a pair the matrix leaves out within the stop distance; the
//! gripper and the wrist's fork can meet, are checked, and J5 folding one onto the other at full
//! speed stops short (judged from the encoder trace); and a left-out pair that comes within ds
//! all the same is seen.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure

use teleassist::cell::proximity::{SAMPLES, SEED, SelfCollisionMatrix, fingerprint};
use teleassist::cell::{CellModel, Monitor, Other};
use teleassist::control::runtime::{ControllerPort, Motion, Request};
use teleassist::control::strategy::JointGoal;
use teleassist::robot::Joints;
use teleassist_tests::trace_verdict::{holds, judge};
use teleassist_tests::{rv80, simulated};

fn shipped() -> SelfCollisionMatrix {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/rv80_self_collision.json");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn the_shipped_matrix_is_what_its_sampling_makes() {
    let model = rv80();
    let matrix = shipped();
    assert_eq!(matrix.fingerprint, fingerprint(&model), "made for this arm's geometry");
    assert_eq!((matrix.samples, matrix.seed), (SAMPLES, SEED));
    let monitor = Monitor::new(&model, &CellModel::floor_only());
    let again = monitor.sample_self_collision(&model, matrix.samples, matrix.seed);
    assert_eq!(
        again, matrix,
        "assets/rv80_self_collision.json is stale: `teleassist robot self-collision` makes it"
    );
    println!("checked {:?}\nnever {:?}\nalways {:?}", matrix.checked, matrix.never, matrix.always);
}

#[test]
fn the_gripper_and_the_wrists_fork_can_meet_and_are_checked() {
    // Link 6 (the gripper) against link 4 (the wrist roll body and its fork): the sampling finds
    // that J5 can bring them together, they are clear of each other at home (so the monitor
    // checks them), and J5 near its end folds the gripper onto the fork's cheeks.
    let matrix = shipped();
    assert!(matrix.checked.contains(&[4, 6]), "{:?}", matrix.checked);
    let model = rv80();
    let monitor = Monitor::new(&model, &CellModel::floor_only());
    let at_home = monitor.self_distance(&model, &model.home, 4, 6).unwrap();
    let pads = 2.0 * teleassist::memory::Margins::default().padding_mm / 1e3;
    assert!(at_home - pads > monitor.stop_distance() + 0.02, "{at_home} m at home");
    let folded = Joints::from([0.0, 0.0, 0.0, 0.0, 120.0, -75.0].map(f64::to_radians));
    let near = monitor.proximities(&model, &folded);
    let seen = near.iter().find(|p| p.body == 6 && p.other == Other::Body(4));
    assert!(seen.is_some_and(|p| p.distance < monitor.stop_distance()), "{near:?}");
}

#[test]
fn joint_5_folding_the_gripper_onto_the_fork_at_full_speed_stops_short_of_it() {
    // A raw joint motion, no session's check: J5 to its end with the gripper turned across, the
    // pose above. Judged from the encoder trace: the gripper stays ds from the fork, at rest. (It
    // came 13.6 mm near, through a protective stop, while the damper followed the pair's nearest
    // points alone: the gripper's corner turned by J6 closed from farther, unseen.)
    let model = rv80();
    let mut c = simulated(&model, model.home);
    c.set_cell(CellModel::floor_only()).unwrap();
    let q = Joints::from([0.0, 0.0, 0.0, 0.0, 120.0, -75.0].map(f64::to_radians));
    c.send(Request::Motion { id: 1, motion: Motion::Joints(JointGoal { q, speed_fraction: 1.0 }) })
        .unwrap();
    for _ in 0..150 {
        c.send(Request::Advance { secs: 0.02 }).unwrap();
    }
    let trace = c.take_trace();
    let verdict = judge(&model, &CellModel::floor_only(), &trace, 1.5);
    holds("J5 folding the gripper onto the fork", &verdict, 0.020, None);
    assert!(verdict.pair == "body 6 to body 4", "it came to the fork: {}", verdict.pair);
    assert!(verdict.nearest < 0.03, "it came to the fork: {:.1} mm", verdict.nearest * 1e3);
}

#[test]
fn the_wrist_sampled_finely_never_brings_a_left_out_pair_within_the_stop_distance() {
    let model = rv80();
    let matrix = shipped();
    let monitor = Monitor::new(&model, &CellModel::floor_only());
    // Every 15° of J4, 5° of J5 and 20° of J6, at four poses of the arm.
    let arms = [[0.0, 0.0, 0.0], [30.0, 40.0, -20.0], [-60.0, -30.0, 30.0], [90.0, 60.0, 50.0]];
    let limits =
        |j: usize| (model.joints[j].min_rad.to_degrees(), model.joints[j].max_rad.to_degrees());
    let steps = |j: usize, step: f64| {
        let (lo, hi) = limits(j);
        (0..).map(move |k| lo + f64::from(k) * step).take_while(move |a| *a <= hi)
    };
    let mut poses = 0;
    for arm in arms {
        for q4 in steps(3, 15.0) {
            for q5 in steps(4, 5.0) {
                for q6 in steps(5, 20.0) {
                    let q = Joints::from([arm[0], arm[1], arm[2], q4, q5, q6].map(f64::to_radians));
                    poses += 1;
                    for [i, j] in matrix.never.iter().chain(&matrix.always) {
                        let d = monitor.self_distance(&model, &q, *i, *j);
                        let left_out_near = matrix.never.contains(&[*i, *j])
                            && d.is_some_and(|d| d < matrix.within_m);
                        assert!(!left_out_near, "bodies {i} and {j} at {d:?} m at {q:?}");
                    }
                }
            }
        }
    }
    println!("{poses} poses of the wrist");
}

#[test]
fn a_left_out_pair_that_comes_within_the_stop_distance_all_the_same_is_seen() {
    // The base against link 3 is left out: within the joint ranges the forearm never comes near
    // it. Past them (as a pose the sampling missed would be), folded onto the base, it is seen.
    let model = rv80();
    let matrix = shipped();
    assert!(matrix.never.contains(&[0, 3]), "{:?}", matrix.never);
    let monitor = Monitor::new(&model, &CellModel::floor_only());
    let fold = (-36..=36)
        .flat_map(|a| (-36..=36).map(move |b| (a, b)))
        .map(|(a, b)| {
            let (q2, q3) = (f64::from(a) * 5.0, f64::from(b) * 5.0);
            Joints::from([0.0, q2, q3, 0.0, 90.0, 0.0].map(f64::to_radians))
        })
        .find(|q| monitor.self_distance(&model, q, 0, 3).is_some_and(|d| d < 0.03))
        .expect("a fold beyond the ranges brings the forearm onto the base");
    let near = monitor.proximities(&model, &fold);
    let seen = near.iter().find(|p| p.body == 3 && p.other == Other::Body(0));
    assert!(seen.is_some_and(|p| p.distance < monitor.stop_distance()), "{near:?}");
}

#[test]
fn margins_raised_for_the_cell_leave_the_wrist_its_own_folds() {
    // MARGES 200 80 30 keeps the arm 80 mm from the cell (the held part too), but the arm's own
    // pairs keep the default's 20 mm and 10 mm padding: the gripper 72 mm from the fork at home
    // would be within 80 mm, and every wrist motion that closed it a stop.
    let model = rv80();
    let margins =
        teleassist::memory::Margins { influence_mm: 200.0, stop_mm: 80.0, padding_mm: 30.0 };
    let cell = CellModel { margins, ..CellModel::floor_only() };
    let monitor = Monitor::new(&model, &cell);
    assert!((monitor.stop_for(6, Other::Body(4)) - 0.020).abs() < 1e-12);
    assert!((monitor.stop_for(teleassist::cell::HELD, Other::Body(4)) - 0.080).abs() < 1e-12);
    assert!((monitor.stop_for(6, Other::Obstacle(0)) - 0.080).abs() < 1e-12);
    let at_home = monitor.proximities(&model, &model.home);
    let wrist = at_home.iter().find(|p| p.body == 6 && p.other == Other::Body(4)).unwrap();
    assert!((wrist.distance - 0.052).abs() < 0.002, "padded by the default's 10 mm: {wrist:?}");
    // A wrist motion that closes the pair (J5 from 90° to 105°) ends, unstopped.
    let mut c = simulated(&model, model.home);
    c.set_cell(cell).unwrap();
    let q = Joints::from([0.0, 0.0, 0.0, 0.0, 105.0, 0.0].map(f64::to_radians));
    c.send(Request::Motion { id: 1, motion: Motion::Joints(JointGoal { q, speed_fraction: 1.0 }) })
        .unwrap();
    for _ in 0..100 {
        c.send(Request::Advance { secs: 0.02 }).unwrap();
    }
    let s = c.latest();
    assert!(!s.stopped && s.fault.is_none(), "{:?} {:?}", s.cell_stop, s.fault);
    assert!((s.joints[4] - q[4]).abs() < 1e-3, "J5 at {:.2}°", s.joints[4].to_degrees());
}
