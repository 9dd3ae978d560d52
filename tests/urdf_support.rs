//! What the tests of real arms share (`urdf_arms.rs`, `urdf_wrists.rs`): the URDFs (ours in
//! `tests/urdf/`, rtb-data's fetched into `target/arms/`), an independent reading of a URDF's
//! chain, a numerical search on the forward kinematics alone, a COINCI judged on its line, and the
//! whole check of an arm (FK as its URDF, IK round trips, nothing a search finds left out).
#![allow(dead_code)] // each test binary uses part of it

use nalgebra::{Isometry3, Matrix6, Translation3, UnitQuaternion, Vector3, Vector6};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use teleassist::robot::{ArmModel, IkSolver, Joints, urdf};
use teleassist_tests::{run_lines, rv80, script_session_for};

/// A URDF of ours (`tests/urdf/NAME`) or, with a folder, one fetched from rtb-data
/// (`target/arms/rtbdata/xacro/PATH`).
pub fn text(name: &str) -> String {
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
pub fn reference(text: &str, names: &[&str], q: &Joints) -> Isometry3<f64> {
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
pub fn search(model: &ArmModel, pose: &Isometry3<f64>, start: Joints) -> Option<Joints> {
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
pub fn coinci_stays_straight(model: &ArmModel, file: &str, start: &str) {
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

pub fn check(file: &str, names: &[&str], start: &str) {
    let text = text(file);
    check_with(file, start, |q| reference(&text, names, q));
}

/// As [`check`], with the flange's pose from `theirs` (an independent reading of the arm).
pub fn check_with(file: &str, start: &str, theirs: impl Fn(&Joints) -> Isometry3<f64>) {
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
