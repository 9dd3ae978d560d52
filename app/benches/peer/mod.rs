//! What the kinematics benchmarks share: random joint values within an arm's limits, and the peer
//! solver's side (`k`): poses in its types, and how many targets it solves from home.
#![allow(dead_code)] // each benchmark uses its own share

use nalgebra::Isometry3;
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use teleassist::robot::{ArmModel, Joints};

/// `n` random joint values within the limits, each joint also within ±`within` radians.
pub fn random_configurations(model: &ArmModel, n: usize, within: f64) -> Vec<Joints> {
    let mut rng = StdRng::seed_from_u64(1981);
    (0..n)
        .map(|_| {
            Joints::from_fn(|i, _| {
                let j = &model.joints[i];
                rng.random_range(j.min_rad.max(-within)..j.max_rad.min(within))
            })
        })
        .collect()
}

/// A pose in `k`'s types.
pub fn to_k(iso: &Isometry3<f64>) -> k::Isometry3<f64> {
    let t = iso.translation.vector;
    let q = iso.rotation.quaternion();
    k::Isometry3::from_parts(
        k::Translation3::new(t.x, t.y, t.z),
        k::UnitQuaternion::from_quaternion(k::nalgebra::Quaternion::new(q.w, q.i, q.j, q.k)),
    )
}

/// How many of `targets` `k`'s solver reaches on `arm`, each started from `home`.
pub fn k_successes(
    arm: &k::SerialChain<f64>,
    solver: &k::JacobianIkSolver<f64>,
    home: &[f64],
    targets: &[k::Isometry3<f64>],
) -> usize {
    use k::InverseKinematicsSolver as _;
    targets
        .iter()
        .filter(|t| {
            arm.set_joint_positions_clamped(home);
            solver.solve(arm, t).is_ok()
        })
        .count()
}
