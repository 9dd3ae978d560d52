//! The closed form against its own forward kinematics: home among its solutions, the turns of
//! J4 and J6, an unreachable target named by its distance; the solver's shortcut (arms out of
//! the limits solved only when needed) against solving every arm.
use super::*;

fn rv80() -> ArmModel {
    ArmModel::rv80().unwrap()
}

#[test]
fn home_pose_is_among_its_solutions() {
    let model = rv80();
    let target = model.world_from_ra(&model.home);
    let sols = model.inverse(&target).unwrap();
    assert!(sols.as_slice().len() >= 2, "{sols:?}");
    let nearest = sols.nearest_to(&model.home).unwrap();
    assert!((nearest.q - model.home).amax() < 1e-9, "{nearest:?}");
}

#[test]
fn the_turns_of_j4_and_j6_beyond_half_a_turn_are_listed() {
    let model = rv80();
    let q = Joints::from([10.0, 20.0, -10.0, 190.0, 40.0, 250.0]).map(f64::to_radians);
    let target = model.world_from_ra(&q);
    let sols = model.inverse(&target).unwrap();
    // This wrist with J4 and J6 each on both of its turns, and the flipped wrist (q4 = 10°,
    // q5 = −40°) with J6 on both of its.
    for (q4, q6) in [(190.0, 250.0), (-170.0, 250.0), (190.0, -110.0), (-170.0, -110.0)] {
        let alias = Joints::from([10.0, 20.0, -10.0, q4, 40.0, q6]).map(f64::to_radians);
        assert!(sols.as_slice().iter().any(|s| (s.q - alias).amax() < 1e-6), "{sols:?}");
    }
    assert_eq!(sols.as_slice().len(), 6, "{sols:?}");
    for s in sols.as_slice() {
        let back = model.world_from_ra(&s.q);
        assert!((back.translation.vector - target.translation.vector).norm() < 1e-9);
        assert!(back.rotation.angle_to(&target.rotation) < 1e-9);
        assert_eq!(model.joint_outside_limits(&s.q), None, "{s:?}");
    }
    let nearest = sols.nearest_to(&q).unwrap();
    assert!((nearest.q - q).amax() < 1e-6, "{nearest:?}");
}

#[test]
fn far_target_is_out_of_reach_by_its_distance() {
    let model = rv80();
    let target = ArmModel::ra_for_point(
        &Point3::new(4.0, 0.0, 1.0),
        &UnitQuaternion::identity(),
        &Vector3::zeros(),
    );
    match model.inverse(&target) {
        Err(IkError::OutOfReach { by_mm }) => assert!(by_mm > 1500.0 && by_mm < 2500.0),
        other => panic!("{other:?}"),
    }
}

#[test]
fn the_shortcut_gives_what_solving_every_arm_gives() {
    // Poses from joints up to 1.3 times the limits (so that many branches, and some whole poses,
    // miss), every tenth with the wrist singular (q5 = 0): the same solutions in the same order,
    // or the same error, bit for bit.
    let model = rv80();
    let solver = SphericalWrist::new(&model).unwrap();
    let mut seed = 0x2545_f491_4f6c_dd1d_u64;
    let mut unit = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let (mut solved, mut missed) = (0, 0);
    for k in 0..3000 {
        let mut q = Joints::from_fn(|i, _| {
            let (lo, hi) = (model.joints[i].min_rad, model.joints[i].max_rad);
            let mid = f64::midpoint(lo, hi);
            mid + (unit() - 0.5) * (hi - lo) * 1.3
        });
        if k % 10 == 0 {
            q[4] = 0.0;
        }
        let target = model.world_from_ra(&q);
        let (fast, every) = (solver.solve(&target), solver.solve_every_arm(&target));
        assert_eq!(fast, every, "pose {k}: {q}");
        if fast.is_ok() { solved += 1 } else { missed += 1 }
    }
    assert!(solved > 1000 && missed > 100, "{solved} solved, {missed} missed");
}
