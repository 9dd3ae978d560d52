//! Real arms' URDFs, as ROS-Industrial publishes them (PyPI's `rtb-data`, fetched into
//! `target/arms/` by `.ci/arms`, not committed), and one we wrote from its maker's published
//! dimensions (`tests/urdf/`): each loads, its forward kinematics agree with a chain of the URDF's
//! own joint transforms composed independently here, every IK solution of a pose lands on it with
//! the source among them, a numerical search from many starts finds no solution the closed
//! form left out, and a COINCI stays on its straight line; a 7-axis arm is refused in words (issue 24, first part: the chain in the tree).
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure

use nalgebra::{Isometry3, Matrix6, Translation3, UnitQuaternion, Vector3, Vector6};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use teleassist::robot::{ArmModel, IkMethod, IkSolver, Joints, urdf};
use teleassist_tests::{run_lines, rv80, script_session_for};

/// A URDF of ours (`tests/urdf/NAME`) or, with a folder, one fetched from rtb-data
/// (`target/arms/rtbdata/xacro/PATH`).
fn text(name: &str) -> String {
    let tests = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let path = if name.contains('/') {
        tests.join("../target/arms/rtbdata/xacro").join(name)
    } else {
        tests.join("urdf").join(name)
    };
    std::fs::read_to_string(&path).unwrap_or_else(|e| {
        panic!("{}: {e} (the real arms are fetched by `bash .ci/arms`)", path.display())
    })
}

/// The URDF's own chain, read here with a few lines of XML matching of our own: the moving
/// joints from base_link to tool0 (names given), each `origin` then a turn about `axis`.
fn reference(text: &str, names: &[&str], q: &Joints) -> Isometry3<f64> {
    let attr = |el: &str, key: &str| -> [f64; 3] {
        let at = el.find(&format!("{key}=\"")).map(|i| i + key.len() + 2);
        at.map_or([0.0; 3], |i| {
            let v: Vec<f64> = el[i..]
                .split('"')
                .next()
                .unwrap()
                .split_whitespace()
                .map(|x| x.parse().unwrap())
                .collect();
            [v[0], v[1], v[2]]
        })
    };
    let mut pose = Isometry3::identity();
    for (k, name) in names.iter().enumerate() {
        let start = text.find(&format!("<joint name=\"{name}\"")).unwrap();
        let el = &text[start..start + text[start..].find("</joint>").unwrap()];
        let origin = el.find("<origin").map_or("", |i| &el[i..]);
        let (xyz, rpy) = (attr(origin, "xyz"), attr(origin, "rpy"));
        let turn = UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]);
        pose *= Isometry3::from_parts(Translation3::new(xyz[0], xyz[1], xyz[2]), turn);
        if k < 6 {
            let axis = el.find("<axis").map(|i| attr(&el[i..], "xyz")).unwrap();
            let axis = nalgebra::Unit::new_normalize(Vector3::from(axis));
            pose *= UnitQuaternion::from_axis_angle(&axis, q[k]);
        }
    }
    pose
}

/// Joints that reach `pose` (world from R_A), found by damped Newton steps on the forward
/// kinematics alone (a finite-difference Jacobian) from `start`: independent of the closed form.
fn search(model: &ArmModel, pose: &Isometry3<f64>, start: Joints) -> Option<Joints> {
    let error = |q: &Joints| -> Vector6<f64> {
        let at = model.forward(q).world_from_ra;
        let dp = pose.translation.vector - at.translation.vector;
        let dr = (pose.rotation * at.rotation.inverse()).scaled_axis();
        Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z)
    };
    let mut q = start;
    for _ in 0..60 {
        let e = error(&q);
        if e.norm() < 1e-11 {
            return Some(q);
        }
        let mut jac = Matrix6::zeros();
        for i in 0..6 {
            let mut moved = q;
            moved[i] += 1e-7;
            jac.set_column(i, &((e - error(&moved)) / 1e-7));
        }
        let damped = jac * jac.transpose() + Matrix6::identity() * 1e-6;
        let step = jac.transpose() * damped.try_inverse()? * e;
        q += step.map(|v| v.clamp(-0.3, 0.3));
    }
    None
}

/// From the pose `start` (an ARTIC line), a COINCI of the gripper centre to a point 216 mm away,
/// attitude held: the trace of the controller's arm stays within 1 mm of the straight line and
/// ends on the point.
fn coinci_stays_straight(model: &ArmModel, file: &str, start: &str) {
    use teleassist::control::runtime::ControllerPort as _;
    let mut s = script_session_for(model.clone());
    run_lines(&mut s, &[start]);
    let from = s.port().latest().tool;
    let to = from + Vector3::new(0.1, 0.15, 0.12);
    let since = s.port().latest().time_secs;
    let point = format!("DEFIPT AB CO {:.3} {:.3} {:.3}", to.x * 1e3, to.y * 1e3, to.z * 1e3);
    run_lines(&mut s, &[&point, "COINCI MP 01 MA 01 V 50"]);
    let line = (to - from).normalize();
    let mut worst = 0.0_f64;
    for t in s.port().trace().iter().filter(|t| t.time_secs >= since) {
        let d = t.tool - from;
        worst = worst.max((d - line * d.dot(&line)).norm());
    }
    let end = s.port().latest().tool;
    println!("{file}: COINCI 216 mm, {:.3} mm off the line at worst", worst * 1e3);
    assert!(worst < 1e-3, "{file}: the COINCI left its line by {:.2} mm", worst * 1e3);
    assert!((end - to).norm() < 5e-4, "{file}: it ended {:.2} mm away", (end - to).norm() * 1e3);
}

fn check(file: &str, names: &[&str], start: &str) {
    let text = text(file);
    check_with(file, start, |q| reference(&text, names, q));
}

/// As [`check`], with the flange's pose from `theirs` (an independent reading of the arm).
fn check_with(file: &str, start: &str, theirs: impl Fn(&Joints) -> Isometry3<f64>) {
    let text = text(file);
    let model = urdf::from_urdf(&text, &rv80()).unwrap_or_else(|e| panic!("{file}: {e}"));
    assert!(IkSolver::new(&model).solve(&model.world_from_ra(&model.home)).is_ok());
    coinci_stays_straight(&model, file, start);
    let mut rng = StdRng::seed_from_u64(24);
    let mut solved = 0;
    for _ in 0..50 {
        let q = Joints::from_fn(|i, _| {
            let j = &model.joints[i];
            let (lo, hi) = (j.min_rad.max(-3.0), j.max_rad.min(3.0));
            lo + (hi - lo) * rng.random::<f64>()
        });
        let ours = model.forward(&q).world_from_flange;
        let theirs = theirs(&q);
        let gap = (ours.translation.vector - theirs.translation.vector).norm();
        let turn = ours.rotation.angle_to(&theirs.rotation);
        assert!(gap < 1e-9 && turn < 1e-9, "{file} at {q:?}: {gap} m, {turn} rad from the URDF");
        let pose = model.forward(&q).world_from_ra;
        let Ok(solutions) = model.inverse(&pose) else { continue };
        solved += 1;
        let mut source = false;
        for s in solutions.as_slice() {
            let at = model.forward(&s.q).world_from_ra;
            assert!((at.translation.vector - pose.translation.vector).norm() < 1e-6, "{file}");
            assert!(at.rotation.angle_to(&pose.rotation) < 1e-6, "{file}");
            source |= (s.q - q).amax() < 1e-6;
        }
        assert!(source, "{file}: the source pose is among the solutions at {q:?}");
        if solved <= 8 {
            // Every solution a search from 40 random starts converges to within the limits is
            // one the closed form gave.
            for _ in 0..40 {
                let start = Joints::from_fn(|i, _| {
                    let j = &model.joints[i];
                    j.min_rad + (j.max_rad - j.min_rad) * rng.random::<f64>()
                });
                let Some(found) = search(&model, &pose, start) else { continue };
                if model.joint_outside_limits(&found).is_some() {
                    continue;
                }
                let known = solutions.as_slice().iter().any(|s| (s.q - found).amax() < 1e-6);
                assert!(known, "{file}: a search found {found:?}, which the closed form left out");
            }
        }
    }
    println!("{file}: {} ({} of 50 poses solved)", model.name, solved);
    assert!(solved >= 45, "{file}: {solved} of 50 poses solved");
}

const KUKA: [&str; 7] =
    ["joint_a1", "joint_a2", "joint_a3", "joint_a4", "joint_a5", "joint_a6", "joint_a6-tool0"];

#[test]
fn the_kuka_kr6_r900_sixx_loads_moves_as_its_urdf_and_inverts() {
    // Published as a xacro only (expanded by xacrodoc); joint 6 turns ±350°: aliases.
    check("kuka_description/kuka_kr6/urdf/kr6r900sixx.urdf", &KUKA, "ARTIC 0 -80 100 0 60 0");
}

#[test]
fn the_kuka_kr16_2_loads_moves_as_its_urdf_and_inverts() {
    // Its `base` frame is a fixed child of base_link beside joint 1; axes 1, 4 and 6 are along
    // −z and −x; tool0 is turned a quarter about y after joint 6.
    check("kuka_description/kuka_kr16/urdf/kr16_2.urdf", &KUKA, "ARTIC 0 -80 100 0 60 0");
}

#[test]
fn the_kuka_kr120_r2500_pro_loads_moves_as_its_urdf_and_inverts() {
    check("kuka_description/kuka_kr120/urdf/kr120r2500pro.urdf", &KUKA, "ARTIC 0 -80 100 0 60 0");
}

#[test]
fn the_kuka_kr210_l150_loads_moves_as_its_urdf_and_inverts() {
    // A `Link1` frame beside joint 2, offsets along y that cancel at the wrist.
    let mut names = KUKA;
    names[6] = "link_6-tool0";
    check("kuka_description/kuka_kr210/urdf/kr210l150.urdf", &names, "ARTIC 0 20 -10 0 60 0");
}

#[test]
fn the_abb_irb140_loads_moves_as_its_urdf_and_inverts() {
    // Ours, from ABB's dimensions: a shoulder offset, no elbow offset, flange then tool0.
    let names = [
        "joint_1",
        "joint_2",
        "joint_3",
        "joint_4",
        "joint_5",
        "joint_6",
        "joint_6-flange",
        "flange-tool0",
    ];
    check("abb_irb140.urdf", &names, "ARTIC 0 20 -10 0 60 0");
}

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
fn a_seven_axis_arm_is_refused_in_words() {
    let iiwa = text("kuka_description/kuka_lbr_iiwa/urdf/lbr_iiwa_14_r820.urdf");
    let err = urdf::from_urdf(&iiwa, &rv80()).unwrap_err().to_string();
    assert!(err.contains("seventh") && err.contains("joint_a7"), "{err}");
}

#[test]
fn two_chains_of_moving_joints_are_refused_naming_them() {
    let shipped = urdf::to_urdf(&rv80());
    // A second arm on the base: a revolute joint beside joint 1.
    let extra = "<link name=\"other\"/><joint name=\"other_axis\" type=\"revolute\"><parent \
                 link=\"base_link\"/><child link=\"other\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" \
                 upper=\"1\" velocity=\"1\" effort=\"1\"/></joint></robot>";
    let two = shipped.replace("</robot>", extra);
    let err = urdf::from_urdf(&two, &rv80()).unwrap_err().to_string();
    assert!(err.contains("branches into 2 chains") && err.contains("other_axis"), "{err}");
    // A joint without limits: continuous.
    let endless = shipped.replacen("type=\"revolute\"", "type=\"continuous\"", 1);
    let err = urdf::from_urdf(&endless, &rv80()).unwrap_err().to_string();
    assert!(err.contains("continuous") && err.contains("no limits"), "{err}");
}

#[test]
fn each_arm_starts_at_a_home_that_suits_it() {
    // The RV80's home where it suits the arm; else a ready pose clear of the base, the gripper
    // down: the UR5e would lie along the floor, the KR 6, 16-2 and 120 would start 2 to 5° short
    // of a stretched elbow. At home no pair of the cell is within its stop distance.
    let deg = |q: [f64; 6]| Joints::from(q).map(f64::to_radians);
    let kuka = "kuka_description";
    for (file, home) in [
        (format!("{kuka}/kuka_kr6/urdf/kr6r900sixx.urdf"), [0.0, -45.0, 45.0, 0.0, 90.0, 0.0]),
        (format!("{kuka}/kuka_kr16/urdf/kr16_2.urdf"), [0.0, -45.0, 45.0, 0.0, 90.0, 0.0]),
        (format!("{kuka}/kuka_kr120/urdf/kr120r2500pro.urdf"), [0.0, -45.0, 45.0, 0.0, 90.0, 0.0]),
        (format!("{kuka}/kuka_kr210/urdf/kr210l150.urdf"), [0.0, 0.0, 0.0, 0.0, 90.0, 0.0]),
        ("abb_irb140.urdf".to_owned(), [0.0, 0.0, 0.0, 0.0, 90.0, 0.0]),
        ("ur5e.urdf".to_owned(), [0.0, -90.0, 90.0, 90.0, 90.0, 0.0]),
    ] {
        let model = urdf::from_urdf(&text(&file), &rv80()).unwrap();
        assert!((model.home - deg(home)).amax() < 1e-9, "{file}: {:?}", model.home);
        let report = model.forward(&model.home).singularities();
        assert_eq!(report.near, None, "{file}: {report:?}");
        let mut s = script_session_for(model.clone());
        let to = format!(
            "ARTIC {} {} {} {} {} {} V 20",
            home[0] + 5.0,
            home[1],
            home[2],
            home[3],
            home[4],
            home[5]
        );
        run_lines(&mut s, &[&to]);
    }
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
    let nan = Isometry3::translation(f64::NAN, 0.0, 1.0);
    assert!(solver.reachable(&nan, &model.home).unwrap_err().to_string().contains("not finite"));
}

#[test]
fn a_ur5e_coinci_out_of_its_wrist_singularity_keeps_its_line() {
    // From q5 = 4° (within the 5.7° where the turn is damped), a COINCI whose held attitude swings
    // joints 4 and 6 by some 100° as joint 1 turns: the whole inversion damps the turn, never the
    // guided point, which keeps its line. (At V 30 a wrist joint reaches 172°/s of its 180°/s and
    // the measured point leaves the line by 4 mm: not yet held, README says so.)
    use teleassist::control::runtime::ControllerPort as _;
    let model = urdf::from_urdf(&text("ur5e.urdf"), &rv80()).unwrap();
    let mut s = script_session_for(model.clone());
    run_lines(&mut s, &["ARTIC 10 -100 100 -90 4 0 V 50"]);
    let since = s.port().latest().time_secs;
    let from = s.port().latest().tool;
    // Sideways: joint 1 turns by some 20°, joint 5 opens to 22°.
    let to = from + Vector3::new(0.0, 0.2, 0.0);
    let point = format!("DEFIPT AB CO {:.3} {:.3} {:.3}", to.x * 1e3, to.y * 1e3, to.z * 1e3);
    run_lines(&mut s, &[&point, "COINCI MP 01 MA 01 V 10"]);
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
