//! The inversion of an arm whose wrist is not spherical (a UR, any other chain), where the
//! paper's split into an arm block and a wrist block does not hold: the 6×6 Jacobian at the guided
//! point A, inverted with the same priority the decoupled form keeps, position first. The linear
//! rows are solved first (damped as the arm block is, as their smallest singular value falls),
//! the angular rows then in what the first leaves free (damped as the wrist block is):
//!
//! θ̇₁ = J_v^# V*_A,   θ̇ = θ̇₁ + (J_ω N)^# (Ω* − J_ω θ̇₁),   N = I − J_v^# J_v,
//!
//! with M^# = Mᵀ(MMᵀ + λ²I)⁻¹. Near a wrist singularity the turn falls short, and the guided point
//! keeps its velocity. Near a stretched elbow the linear rows stay well conditioned (the wrist can
//! swing the tool's point along the arm), and position first would keep the point's velocity by
//! turning the tool, unasked: the part of the displacement's rates whose turn the second stage
//! cannot undo is slowed, in its own direction, so that the point falls short on its line.

use nalgebra::{Matrix3, Matrix6, Matrix6x3, Point3, SMatrix, Vector3};

use super::damping::{Damping, smallest_singular_value};
use super::inversion::Inversion;
use crate::robot::{ArmPose, Joints};

type Rows3 = SMatrix<f64, 3, 6>;

/// M^# = Mᵀ(MMᵀ + λ²I)⁻¹ for a 3×6 M, λ from its smallest singular value as `damping` says; and
/// whether it was damped.
fn damped_pseudo_inverse(m: &Rows3, damping: &Damping) -> (Matrix6x3<f64>, bool) {
    let square = m * m.transpose();
    // The smallest eigenvalue of the symmetric MMᵀ is its smallest singular value, σ(M)².
    let sigma = smallest_singular_value(&square).max(0.0).sqrt();
    let damped = sigma < damping.threshold;
    let lambda_sq = if damped {
        let ratio = (sigma / damping.threshold).min(1.0);
        (damping.max_lambda.powi(2) * (1.0 - ratio * ratio)).max(1e-12)
    } else {
        0.0
    };
    // Damped or not, MMᵀ + λ²I has no eigenvalue under min(λ²max, ε²): it inverts. Were it not
    // to, no rates (not numbers, a latched fault) rather than zero ones that would drop the task.
    let inverse = (square + Matrix3::identity() * lambda_sq)
        .try_inverse()
        .unwrap_or_else(|| Matrix3::repeat(f64::NAN));
    (m.transpose() * inverse, damped)
}

/// Joint rates for the twist (`v_a` of point `a`, `omega`) at the pose, and whether they were
/// damped; rates that are not numbers when the pose or the twist is not (the controller latches
/// that as a fault).
#[must_use]
pub fn whole_rates(
    pose: &ArmPose,
    a: &Point3<f64>,
    v_a: &Vector3<f64>,
    omega: &Vector3<f64>,
    inversion: &Inversion,
) -> (Joints, bool) {
    let j = pose.jacobian_at(a);
    if !j.iter().chain(v_a.iter()).chain(omega.iter()).all(|v| v.is_finite()) {
        return (Joints::repeat(f64::NAN), true);
    }
    let linear: Rows3 = j.fixed_view::<3, 6>(0, 0).into_owned();
    let angular: Rows3 = j.fixed_view::<3, 6>(3, 0).into_owned();
    let (linear_inverse, linear_damped) = damped_pseudo_inverse(&linear, &inversion.arm);
    let first = linear_inverse * v_a;
    let free = Matrix6::identity() - linear_inverse * linear;
    let (turn_inverse, turn_damped) = damped_pseudo_inverse(&(angular * free), &inversion.wrist);
    let cancel = free * turn_inverse;
    // The rates the displacement asks, with the turn stage undoing the turn they make: what of
    // that turn it cannot undo (a stretched elbow, where the point follows only by turning the
    // tool) slows the displacement, in its own direction, until that turn is within
    // [`UNASKED_TURN`]. The point then falls short, on its line, rather than the tool turning.
    let moving = first - cancel * (angular * first);
    let unasked = (angular * moving).norm();
    let slowed = if unasked > UNASKED_TURN { UNASKED_TURN / unasked } else { 1.0 };
    let rates = moving * slowed + cancel * omega;
    (rates, linear_damped || turn_damped || slowed < 1.0)
}

/// The most the displacement may turn the tool unasked, rad/s.
const UNASKED_TURN: f64 = 0.02;

#[cfg(test)]
mod tests {
    use nalgebra::Vector6;

    use super::*;
    use crate::robot::{ArmModel, test_arms};

    #[test]
    fn away_from_singularity_the_twist_is_given_exactly() {
        for model in [ArmModel::rv80().unwrap(), test_arms::ur5e()] {
            let pose = model.forward(&model.home);
            let a = pose.point_in_world(&model.gripper_centre_in_ra);
            let (v, w) = (Vector3::new(0.1, -0.05, 0.2), Vector3::new(0.0, 0.3, -0.1));
            let (rates, damped) = whole_rates(&pose, &a, &v, &w, &Inversion::default());
            assert!(!damped, "{}", model.name);
            let twist = pose.jacobian_at(&a) * rates;
            let asked = Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z);
            assert!((twist - asked).norm() < 1e-9, "{}: {twist}", model.name);
        }
    }

    #[test]
    fn near_the_wrist_singularity_the_guided_point_keeps_its_velocity() {
        // A UR5e with q5 at 2°: axes 4 and 6 nearly aligned. A turn the wrist cannot give at
        // once, the gripper centre held still: it stays still, and the arm turns toward it.
        let model = test_arms::ur5e();
        let mut q = model.home;
        q[4] = 2f64.to_radians();
        let pose = model.forward(&q);
        let a = pose.point_in_world(&model.gripper_centre_in_ra);
        let omega = Vector3::new(0.3, 1.0, 0.2);
        let (rates, damped) =
            whole_rates(&pose, &a, &Vector3::zeros(), &omega, &Inversion::default());
        assert!(damped);
        assert!(rates.iter().all(|r| r.is_finite()) && rates.amax() < 50.0, "{rates}");
        let v = pose.jacobian_at(&a) * rates;
        let point_speed = Vector3::new(v[0], v[1], v[2]).norm();
        let turn = Vector3::new(v[3], v[4], v[5]);
        assert!(point_speed < 1e-6, "the centre moves at {point_speed} m/s");
        assert!(turn.dot(&omega) > 0.5 * omega.norm_squared(), "it hardly turns: {turn}");
    }

    #[test]
    fn at_a_stretched_elbow_the_point_falls_short_rather_than_the_tool_turning() {
        // A UR5e with its elbow stretched, the gripper centre asked along the arm at 0.25 m/s,
        // the attitude held: the point can only follow by turning the tool about axis 2.
        let model = test_arms::ur5e();
        let q = Joints::from([0.0, -0.5, 0.0, -1.0, 1.2, 0.3]);
        let pose = model.forward(&q);
        let a = pose.point_in_world(&model.gripper_centre_in_ra);
        let along = (pose.joint_origin(3) - pose.joint_origin(1)).normalize() * 0.25;
        let (rates, damped) =
            whole_rates(&pose, &a, &along, &Vector3::zeros(), &Inversion::default());
        assert!(damped);
        let twist = pose.jacobian_at(&a) * rates;
        let turn = Vector3::new(twist[3], twist[4], twist[5]).norm();
        let speed = Vector3::new(twist[0], twist[1], twist[2]).norm();
        println!("stretched elbow: the tool turns at {turn:.4} rad/s, the point at {speed:.4} m/s");
        assert!(turn < 0.05, "the tool turns at {turn} rad/s, unasked (the point at {speed} m/s)");
    }

    #[test]
    fn a_twist_that_is_not_numbers_gives_rates_that_are_not_either() {
        let model = ArmModel::rv80().unwrap();
        let pose = model.forward(&model.home);
        let a = pose.point_in_world(&model.gripper_centre_in_ra);
        let v = Vector3::new(f64::NAN, 0.0, 0.0);
        let (rates, _) = whole_rates(&pose, &a, &v, &Vector3::zeros(), &Inversion::default());
        assert!(rates.iter().all(|r| r.is_nan()), "{rates}");
    }
}
