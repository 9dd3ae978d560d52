//! The paper's decoupled kinematic inversion for an arm whose last three axes meet at P:
//!
//! Σᵢ₌₁..₃ θ̇ᵢ (eᵢ × IᵢP) = V*_A − Ω* × PA   (3×3: the arm's joints move P),
//! Σᵢ₌₄..₆ θ̇ᵢ eᵢ = Ω* − Σᵢ₌₁..₃ θ̇ᵢ eᵢ          (3×3: the wrist's joints turn R_A).

use nalgebra::{Matrix3, Point3, Vector3};

use super::damping::{Damping, damped_solve, smallest_singular_value};
use crate::robot::{ArmPose, Joints};

/// The damping of the two blocks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inversion {
    /// Damping of the arm block (singular values in metres per radian).
    pub arm: Damping,
    /// Damping of the wrist block (singular values dimensionless: sines of the axes' angles).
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

/// Joint rates for the twist (`v_a` of point `a`, `omega`) at the pose; also whether either block
/// was damped.
#[must_use]
pub fn decoupled_rates(
    pose: &ArmPose,
    a: &Point3<f64>,
    v_a: &Vector3<f64>,
    omega: &Vector3<f64>,
    inversion: &Inversion,
) -> (Joints, bool) {
    let p = pose.wrist();
    let arm = Matrix3::from_fn(|r, c| pose.joint_axis(c).cross(&(p - pose.joint_origin(c)))[r]);
    let v_p = v_a - omega.cross(&(a - p));
    let (arm_rates, arm_damped) = damped_solve(&arm, &v_p, &inversion.arm);
    let arm_omega: Vector3<f64> = (0..3).map(|i| pose.joint_axis(i) * arm_rates[i]).sum();
    let wrist = Matrix3::from_fn(|r, c| pose.joint_axis(c + 3)[r]);
    let (wrist_rates, wrist_damped) = damped_solve(&wrist, &(omega - arm_omega), &inversion.wrist);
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
