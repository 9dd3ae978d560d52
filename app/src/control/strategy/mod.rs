//! The strategy level (niveau stratégie, commande opérationnelle): guidance of R_A in space,
//! independent of the arm. Each guidance law (one a file) turns the goal and the current pose into
//! a twist; [`ramp`] saturates it at the allowed speed and ramps it, scaling the whole twist so
//! the path keeps its shape. Runs every strategy period (20 ms by default).

mod coincidence;
mod guidance;
mod joint_move;
mod ramp;
mod stall;
mod sticks;

pub use coincidence::{CoincideGoal, coincidence_errors, coincidence_twist};
pub use guidance::{ArmState, Guidance, Motion, Tolerances, guide, guide_sticks};
pub use joint_move::{JointGoal, joint_rates};
pub use ramp::{Envelope, Ramp};
pub use stall::StallWatch;
pub use sticks::{Dof, DofMode, StickGuidance, StickInput, StickState};
