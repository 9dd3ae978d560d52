//! The pairs of the arm's bodies checked against each other (issue 23, item 7), from the arm's
//! sampled reach: the shipped matrix is what its own sampling makes; the wrist sampled finely at
//! several arm poses never brings a pair the matrix leaves out within the stop distance; the
//! gripper and the forearm can meet; and a left-out pair that comes within ds all the same is
//! seen.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure

use teleassist::cell::proximity::{SAMPLES, SEED, SelfCollisionMatrix, fingerprint};
use teleassist::cell::{CellModel, Monitor, Other};
use teleassist::robot::Joints;
use teleassist_tests::rv80;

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
fn the_gripper_and_the_forearm_can_meet_but_their_proxies_touch_at_home() {
    // Link 6 (the gripper) against link 4 (the forearm): the sampling finds that J5 can bring
    // them together (the wrist's three bodies are not left out as such any more); the RV80's
    // proxies of the two are within the stop distance at home already, so the monitor leaves the
    // pair out as MoveIt's "default" would, until the arm's real meshes (issue 24) replace them.
    let matrix = shipped();
    assert!(matrix.checked.contains(&[4, 6]), "{:?}", matrix.checked);
    let model = rv80();
    let monitor = Monitor::new(&model, &CellModel::floor_only());
    let at_home = monitor.self_distance(&model, &model.home, 4, 6).unwrap();
    let pads = 2.0 * teleassist::memory::Margins::default().padding_mm / 1e3;
    assert!(at_home - pads < monitor.stop_distance(), "{at_home} m at home");
    let near = monitor.proximities(&model, &model.home);
    assert!(!near.iter().any(|p| p.body == 6 && p.other == Other::Body(4)), "{near:?}");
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
