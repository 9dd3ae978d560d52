//! The coincidence law (paper, part 1, II): bring a point A of the end effector onto a target
//! point and R_A onto a target attitude, by V* = k·AA* and Ω* = k·α·u, where α·u is the rotation
//! vector of [AA*] = [OA*][OA]ᵀ taken from its quaternion.

use nalgebra::{Point3, UnitQuaternion, Vector3};

use crate::control::coordination::Twist;
use crate::robot::ArmPose;

/// Where the coincidence should bring the end effector.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CoincideGoal {
    /// The guided point of the end effector (an OT point), in R_A, metres.
    pub point_in_ra: Vector3<f64>,
    /// Where that point must go, in R0, metres.
    pub target: Point3<f64>,
    /// The attitude R_A must take, in R0.
    pub rotation: UnitQuaternion<f64>,
    /// Fraction of the allowed speed, (0, 1].
    pub speed_fraction: f64,
}

/// The position error AA* (m, in R0) and the orientation error α·u (rad, in R0) at a pose.
#[must_use]
pub fn coincidence_errors(goal: &CoincideGoal, pose: &ArmPose) -> (Vector3<f64>, Vector3<f64>) {
    let a = pose.point_in_world(&goal.point_in_ra);
    let error = goal.rotation * pose.rotation().inverse();
    (goal.target - a, error.scaled_axis())
}

/// The unsaturated twist V* = k·AA*, Ω* = k·α·u.
#[must_use]
pub fn coincidence_twist(goal: &CoincideGoal, pose: &ArmPose, gain_per_s: f64) -> Twist {
    let (position, orientation) = coincidence_errors(goal, pose);
    Twist { linear: position * gain_per_s, angular: orientation * gain_per_s }
}
