//! The paper's decoupled kinematic inversion for an arm whose last three axes meet at P:
//!
//! Σᵢ₌₁..₃ θ̇ᵢ (eᵢ × IᵢP) = V*_A − Ω* × PA   (3×3: the arm's joints move P),
//! Σᵢ₌₄..₆ θ̇ᵢ eᵢ = Ω* − Σᵢ₌₁..₃ θ̇ᵢ eᵢ          (3×3: the wrist's joints turn R_A).
//!
//! Near a wrist singularity the damped wrist gives less than Ω*, and A, off P, would move by the
//! shortfall × PA: there the arm block is solved again with the angular velocity the wrist does
//! give (a few rounds of a contracting fixed point), so that the guided point keeps its velocity
//! and only the turn falls short (position first).
//!
//! An arm whose wrist is not spherical has no such split: it is inverted whole
//! ([`super::whole_inversion`]).

use nalgebra::{Matrix3, Point3, Vector3};

use super::damping::{Damping, damped_solve, smallest_singular_value};
use crate::robot::{ArmPose, Joints};

/// The damping of the two blocks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inversion {
    /// Damping of the arm block (singular values in metres per radian); on an arm without a
    /// spherical wrist, of the whole inversion's linear rows.
    pub arm: Damping,
    /// Damping of the wrist block (singular values dimensionless: sines of the axes' angles); on
    /// an arm without a spherical wrist, of the angular rows in what the linear ones leave free.
    pub wrist: Damping,
}

impl Default for Inversion {
    fn default() -> Self {
        Self {
            arm: Damping { threshold: 0.05, max_lambda: 0.05 },
            wrist: Damping { threshold: 0.10, max_lambda: 0.10 },
        }
    }
}

/// At most this many rounds of the arm block solved again with the angular velocity the damped
/// wrist gives (each round shrinks the guided point's velocity error by about half) …
const WRIST_ROUNDS: usize = 30;
/// … until that angular velocity changes by less than this, rad/s.
const WRIST_SETTLED: f64 = 1e-9;

/// Joint rates for the twist (`v_a` of point `a`, `omega`) at the pose; also whether either block
/// was damped (on an arm without a spherical wrist, the whole inversion's).
#[must_use]
pub fn decoupled_rates(
    pose: &ArmPose,
    a: &Point3<f64>,
    v_a: &Vector3<f64>,
    omega: &Vector3<f64>,
    inversion: &Inversion,
) -> (Joints, bool) {
    if !pose.spherical_wrist {
        return super::whole_inversion::whole_rates(pose, a, v_a, omega, inversion);
    }
    let p = pose.wrist();
    let arm = Matrix3::from_fn(|r, c| pose.joint_axis(c).cross(&(p - pose.joint_origin(c)))[r]);
    let wrist = Matrix3::from_fn(|r, c| pose.joint_axis(c + 3)[r]);
    let solve = |turn: &Vector3<f64>| {
        let v_p = v_a - turn.cross(&(a - p));
        let (arm_rates, arm_damped) = damped_solve(&arm, &v_p, &inversion.arm);
        let arm_omega: Vector3<f64> = (0..3).map(|i| pose.joint_axis(i) * arm_rates[i]).sum();
        let (wrist_rates, wrist_damped) =
            damped_solve(&wrist, &(omega - arm_omega), &inversion.wrist);
        let given = arm_omega + wrist * wrist_rates;
        (arm_rates, wrist_rates, arm_damped, wrist_damped, given)
    };
    let (mut arm_rates, mut wrist_rates, arm_damped, wrist_damped, mut given) = solve(omega);
    if wrist_damped {
        for _ in 0..WRIST_ROUNDS {
            let before = given;
            (arm_rates, wrist_rates, _, _, given) = solve(&before);
            if (given - before).norm() < WRIST_SETTLED {
                break;
            }
        }
    }
    let rates = Joints::from([
        arm_rates.x,
        arm_rates.y,
        arm_rates.z,
        wrist_rates.x,
        wrist_rates.y,
        wrist_rates.z,
    ]);
    (rates, arm_damped || wrist_damped)
}

/// The smallest singular values of the arm and wrist blocks at this pose.
#[must_use]
pub fn block_conditioning(pose: &ArmPose) -> (f64, f64) {
    let p = pose.wrist();
    let arm = Matrix3::from_fn(|r, c| pose.joint_axis(c).cross(&(p - pose.joint_origin(c)))[r]);
    let wrist = Matrix3::from_fn(|r, c| pose.joint_axis(c + 3)[r]);
    (smallest_singular_value(&arm), smallest_singular_value(&wrist))
}

#[cfg(test)]
mod tests {
    use nalgebra::{Point3, Vector3};

    use super::*;
    use crate::robot::ArmModel;

    #[test]
    fn near_the_wrist_singularity_the_guided_point_keeps_its_velocity() {
        let model = ArmModel::rv80().expect("the shipped robot data loads");
        let mut q = model.home;
        q[4] = 2f64.to_radians();
        let pose = model.forward(&q);
        let a: Point3<f64> = pose.point_in_world(&model.gripper_centre_in_ra);
        // A turn about an axis the wrist cannot give at once, the gripper centre held still.
        let omega = Vector3::new(0.3, 1.0, 0.2);
        let (rates, damped) =
            decoupled_rates(&pose, &a, &Vector3::zeros(), &omega, &Inversion::default());
        assert!(damped);
        let v = pose.jacobian_at(&a) * rates;
        let point_speed = Vector3::new(v[0], v[1], v[2]).norm();
        let turn = Vector3::new(v[3], v[4], v[5]);
        assert!(point_speed < 1e-6, "the centre moves at {point_speed} m/s");
        assert!(turn.dot(&omega) > 0.5 * omega.norm_squared(), "it hardly turns: {turn}");
    }
}
