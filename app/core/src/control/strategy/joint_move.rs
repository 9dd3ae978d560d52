//! The joint move (ARTIC): every joint to its target, all arriving together. A proportional law
//! in joint space, q̇ = k·(q* − q), scaled as one vector so that the joints keep their
//! proportions (a straight line in joint space).

use crate::robot::Joints;

/// Where the joint move goes.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct JointGoal {
    /// Target joint angles, radians.
    pub q: Joints,
    /// Fraction of each joint's speed limit, (0, 1].
    pub speed_fraction: f64,
}

/// The unsaturated joint rates k·(q* − q).
#[must_use]
pub fn joint_rates(goal: &JointGoal, q: &Joints, gain_per_s: f64) -> Joints {
    (goal.q - q) * gain_per_s
}
