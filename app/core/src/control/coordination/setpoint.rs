//! What the strategy level asks of the coordination level for a period (a hold, a twist of a
//! point of R_A, joint rates) and what the coordination level tells of its advance.

use nalgebra::Vector3;

use crate::robot::Joints;

/// A twist of R_A, both parts in R0: the linear velocity of one point of the end effector
/// (m/s) and the angular velocity (rad/s).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Twist {
    /// Linear velocity of the guided point, m/s.
    pub linear: Vector3<f64>,
    /// Angular velocity, rad/s.
    pub angular: Vector3<f64>,
}

/// What the strategy level asks of the coordination level for its period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Setpoint {
    /// Hold the reference still.
    Hold,
    /// Move R_A by this twist, the linear part being that of the point `point_in_ra` (in R_A).
    Twist {
        /// The twist.
        twist: Twist,
        /// The guided point, in R_A, metres.
        point_in_ra: Vector3<f64>,
    },
    /// Move the joints at these rates (joint-space motion), rad/s.
    JointRates(Joints),
}

/// What the coordination level tells about its last advance.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CoordinationReport {
    /// The damping of a 3×3 block was on (near a singularity).
    pub damped: bool,
    /// A joint (0-based) at its position limit held the motion back.
    pub limited_by: Option<usize>,
    /// The smallest speed scale applied to respect the joints' speed limits (1: none).
    pub speed_scale: f64,
    /// The smallest share of the rates' size the work cell's damper left (1: none cut).
    pub cell_scale: f64,
}
