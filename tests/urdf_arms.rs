//! Real arms' URDFs, as ROS-Industrial publishes them (PyPI's `rtb-data`, fetched into
//! `target/arms/` by `.ci/arms`, not committed), and one we wrote from its maker's published
//! dimensions (`tests/urdf/`): each loads, its forward kinematics agree with a chain of the URDF's
//! own joint transforms composed independently here, every IK solution of a pose lands on it with
//! the source among them, a numerical search from many starts finds no solution the closed form
//! left out, and a COINCI stays on its straight line; a 7-axis arm and two chains are refused in
//! words; each arm starts at a home that suits it. Arms without a spherical wrist: `urdf_wrists.rs`.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure

mod urdf_support;

use teleassist::robot::{Joints, urdf};
use teleassist_tests::{run_lines, rv80, script_session_for};
use urdf_support::{check, text};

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
        ("ur5e.urdf".to_owned(), [0.0, -90.0, -90.0, -90.0, 90.0, 0.0]),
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
