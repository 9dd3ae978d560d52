//! The kinematics against an independent model: forward kinematics written here from ROBOT.md's
//! DH table with plain 4×4 arrays (not the crate's chain code), IK round trips on random targets,
//! every whole-turn alias of J4 and J6 among the IK solutions and followed by mode P past ±180°,
//! the Jacobian against finite differences, the decoupled inversion against a full 6×6 solve, and
//! the shipped URDF against the data file.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure

use approx::assert_relative_eq;
use nalgebra::{Matrix6, Point3, Vector3, Vector6};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use teleassist::control::coordination::{Inversion, decoupled_rates};
use teleassist::memory::angles::Angles1;
use teleassist::robot::{ArmModel, Joints, urdf};
use teleassist_tests::{run_lines, rv80, script_session};

type M4 = [[f64; 4]; 4];

/// ROBOT.md's table, copied by hand: d, a (mm), alpha, offset (deg).
const DH: [[f64; 4]; 6] = [
    [680.0, 200.0, -90.0, 0.0],
    [0.0, 890.0, 0.0, -90.0],
    [0.0, 150.0, -90.0, 0.0],
    [880.0, 0.0, 90.0, 0.0],
    [0.0, 0.0, -90.0, 0.0],
    [140.0, 0.0, 0.0, 0.0],
];

fn mul(a: &M4, b: &M4) -> M4 {
    let mut c = [[0.0; 4]; 4];
    for (i, row) in c.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = (0..4).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

/// Rz(θ)·Tz(d)·Tx(a)·Rx(α) in closed form (Craig's standard DH matrix), metres.
fn dh_row(theta: f64, d: f64, a: f64, alpha: f64) -> M4 {
    let (st, ct) = theta.sin_cos();
    let (sa, ca) = alpha.sin_cos();
    [
        [ct, -st * ca, st * sa, a * ct],
        [st, ct * ca, -ct * sa, a * st],
        [0.0, sa, ca, d],
        [0.0, 0.0, 0.0, 1.0],
    ]
}

/// Frames 0..6 of the DH chain; frame 4 is at P, frame 6 is the flange.
fn reference_frames(q_deg: &[f64; 6]) -> Vec<M4> {
    let mut t: M4 =
        [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]];
    let mut frames = vec![t];
    for (row, q) in DH.iter().zip(q_deg) {
        let [d, a, alpha, offset] = *row;
        t = mul(&t, &dh_row((q + offset).to_radians(), d / 1000.0, a / 1000.0, alpha.to_radians()));
        frames.push(t);
    }
    frames
}

fn random_q(model: &ArmModel, rng: &mut StdRng) -> Joints {
    Joints::from_fn(|i, _| {
        let j = &model.joints[i];
        rng.random_range(j.min_rad..j.max_rad)
    })
}

fn check_against_reference(model: &ArmModel, q: &Joints) {
    let q_deg: [f64; 6] = std::array::from_fn(|i| q[i].to_degrees());
    let frames = reference_frames(&q_deg);
    let pose = model.forward(q);
    let p = pose.wrist();
    let flange = pose.world_from_flange.to_homogeneous();
    for k in 0..3 {
        assert!((p[k] - frames[4][k][3]).abs() < 1e-9, "P at {q_deg:?}");
        for c in 0..4 {
            assert!((flange[(k, c)] - frames[6][k][c]).abs() < 1e-9, "flange at {q_deg:?}");
        }
    }
}

#[test]
fn forward_kinematics_matches_the_dh_table_of_robot_md() {
    let model = rv80();
    let home = model.forward(&model.home);
    assert_relative_eq!(home.wrist(), Point3::new(1.080, 0.0, 1.720), epsilon = 1e-12);
    let centre = home.point_in_world(&model.gripper_centre_in_ra);
    assert_relative_eq!(centre, Point3::new(1.080, 0.0, 1.460), epsilon = 1e-12);
    // Tool pointing down at home: R_A = TA01 (Z along −Z of R0, X along X of R0).
    let r = home.rotation().to_rotation_matrix();
    assert_relative_eq!(r * Vector3::z(), -Vector3::z(), epsilon = 1e-12);
    assert_relative_eq!(r * Vector3::x(), Vector3::x(), epsilon = 1e-12);
    assert_relative_eq!(
        model.forward(&Joints::zeros()).wrist(),
        Point3::new(1.080, 0.0, 1.720),
        epsilon = 1e-12
    );
    check_against_reference(&model, &model.home);
    let mut rng = StdRng::seed_from_u64(1981);
    for _ in 0..1000 {
        check_against_reference(&model, &random_q(&model, &mut rng));
    }
}

#[test]
fn every_ik_solution_lands_on_the_target_and_the_source_is_among_them() {
    let model = rv80();
    let mut rng = StdRng::seed_from_u64(80);
    let mut solutions = 0;
    for _ in 0..1000 {
        let q = random_q(&model, &mut rng);
        let target = model.world_from_ra(&q);
        let found = model.inverse(&target).unwrap_or_else(|e| panic!("{q:?}: {e}"));
        for s in found.as_slice() {
            let back = model.world_from_ra(&s.q);
            assert!((back.translation.vector - target.translation.vector).norm() < 1e-9);
            assert!(back.rotation.angle_to(&target.rotation) < 1e-9);
            assert!(model.joint_outside_limits(&s.q).is_none());
            solutions += 1;
        }
        // The configuration we started from is one of them, on its own turns of J4 and J6,
        // unless the wrist is singular (then q4 and q6 are not apart).
        if model.forward(&q).singularities().wrist_deg > 1.0 {
            let hit = found.as_slice().iter().any(|s| (s.q - q).amax() < 1e-6);
            assert!(hit, "{q:?} not among {found:?}");
        }
    }
    println!("{solutions} solutions for 1000 targets");
}

#[test]
fn ik_lists_the_turns_of_j4_and_j6_beyond_half_a_turn() {
    // As `kin fk 10 20 -10 190 40 250` then `kin ik` on its gripper centre and angles ψ θ φ.
    let model = rv80();
    let q = Joints::from([10.0, 20.0, -10.0, 190.0, 40.0, 250.0]).map(f64::to_radians);
    let pose = model.forward(&q);
    let centre = pose.point_in_world(&model.gripper_centre_in_ra);
    let angles = Angles1::from_rotation(&pose.rotation());
    let target =
        ArmModel::ra_for_point(&centre, &angles.to_rotation(), &model.gripper_centre_in_ra);
    let found = model.inverse(&target).unwrap();
    assert!(found.as_slice().iter().any(|s| (s.q - q).amax() < 1e-6), "{found:?}");
    for s in found.as_slice() {
        let back = model.world_from_ra(&s.q);
        assert!((back.translation.vector - target.translation.vector).norm() < 1e-9);
        assert!(back.rotation.angle_to(&target.rotation) < 1e-9);
        assert!(model.joint_outside_limits(&s.q).is_none(), "{s:?}");
    }
    assert!((found.nearest_to(&q).unwrap().q - q).amax() < 1e-6);
}

#[test]
fn rotaxe_in_mode_p_about_the_tool_axis_spans_q6_past_180_degrees() {
    // From q6 = 170°, a half turn either way about Z of R_A takes q6 over −10…350°, within ±360°:
    // the stick's travel spans the whole ±180° (it was cut at +10° when q6 passed 180°).
    let mut s = script_session();
    let out = run_lines(&mut s, &["ARTIC 10 20 -10 30 40 170 V 100", "ROTAXE Z P 00 P"]);
    let answer = out.iter().find(|l| l.contains("P over")).unwrap_or_else(|| panic!("{out:?}"));
    let numbers: Vec<f64> = answer
        .split("P over")
        .nth(1)
        .unwrap()
        .split_whitespace()
        .filter_map(|w| w.parse().ok())
        .take(2)
        .collect();
    assert!(numbers.len() == 2 && numbers[0] <= -179.0 && numbers[1] >= 179.0, "{answer}");
}

#[test]
fn jacobian_matches_finite_differences_of_fk() {
    let model = rv80();
    let mut rng = StdRng::seed_from_u64(7);
    for _ in 0..50 {
        let q = random_q(&model, &mut rng);
        let pose = model.forward(&q);
        let a = pose.point_in_world(&model.gripper_centre_in_ra);
        let j = pose.jacobian_at(&a);
        let h = 1e-7;
        for i in 0..6 {
            let mut qh = q;
            qh[i] += h;
            let ph = model.forward(&qh);
            let v = (ph.point_in_world(&model.gripper_centre_in_ra) - a) / h;
            let dr = ph.rotation() * pose.rotation().inverse();
            let w = dr.scaled_axis() / h;
            for k in 0..3 {
                assert!((j[(k, i)] - v[k]).abs() < 1e-5, "linear column {i}");
                assert!((j[(k + 3, i)] - w[k]).abs() < 1e-5, "angular column {i}");
            }
        }
    }
}

#[test]
fn decoupled_inversion_equals_a_full_six_by_six_solve_away_from_singularity() {
    let model = rv80();
    let mut rng = StdRng::seed_from_u64(42);
    let mut checked = 0;
    let inversion = Inversion::default();
    while checked < 200 {
        let q = random_q(&model, &mut rng);
        let pose = model.forward(&q);
        let report = pose.singularities();
        if report.near.is_some() || report.wrist_deg < 15.0 || report.shoulder_mm < 200.0 {
            continue;
        }
        let a = pose.point_in_world(&model.gripper_centre_in_ra);
        let v = Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        let w = Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        let (rates, damped) = decoupled_rates(&pose, &a, &v, &w, &inversion);
        let j: Matrix6<f64> = pose.jacobian_at(&a);
        let Some(full) = j.lu().solve(&Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z)) else {
            continue;
        };
        if damped {
            continue;
        }
        assert!((rates - full).amax() < 1e-9 * (1.0 + full.amax()), "{rates} vs {full}");
        checked += 1;
    }
}

#[test]
fn shipped_urdf_is_the_one_generated_from_the_data_file() {
    let model = rv80();
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/rv80.urdf");
    let shipped = std::fs::read_to_string(path).unwrap();
    assert!(
        shipped == urdf::to_urdf(&model),
        "assets/rv80.urdf is stale: run `cargo run -- robot urdf > assets/rv80.urdf`"
    );
    let loaded = urdf::from_urdf(&shipped, &model).unwrap();
    let mut rng = StdRng::seed_from_u64(3);
    for _ in 0..100 {
        let q = random_q(&model, &mut rng);
        check_against_reference(&loaded, &q);
    }
}

#[test]
fn shipped_link_meshes_are_the_ones_generated_from_the_data_file() {
    let model = rv80();
    for (name, text) in teleassist::console::arm_meshes::generate_obj(&model) {
        let path = format!("{}/../assets/meshes/{name}", env!("CARGO_MANIFEST_DIR"));
        let shipped = std::fs::read_to_string(&path).unwrap();
        assert!(shipped == text, "{path} is stale: run `cargo run -- robot meshes`");
    }
    let meshes = teleassist::console::arm_meshes::rv80_meshes().unwrap();
    assert!(meshes.iter().all(|m| m.indices.len() >= 36), "every link has a shape");
}
