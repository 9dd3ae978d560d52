//! The strategy level (niveau stratégie, commande opérationnelle): guidance of R_A in space,
//! independent of the arm. One file a coordination: the coincidence and the joint move (automatic
//! laws), and the line, axis, plane, pointing and manual mode, whose degrees of freedom the stick
//! law of [`sticks`] combines into a position group and an orientation group (the paper's IV.1);
//! `ramp` saturates every twist at the allowed speed and ramps it, scaling the whole twist so the
//! path keeps its shape. Runs every strategy period (20 ms by default).

mod axis;
mod coincidence;
mod guidance;
mod joint_move;
mod line;
mod manual;
mod plane;
mod pointing;
mod ramp;
mod stall;
mod sticks;

pub use axis::{axis_dof, turned};
pub use coincidence::{CoincideGoal, coincidence_errors, coincidence_twist};
pub use guidance::{ArmState, Guidance, Motion, STICK_CAP_MARGIN, Tolerances, guide, guide_sticks};
pub use joint_move::{JointGoal, joint_rates};
pub use line::{line_dof, line_target, project_on_line};
pub use manual::manual_dofs;
pub use plane::{plane_dofs, plane_target, project_on_plane, spans_a_plane};
pub use pointing::{pointing_axes, pointing_dofs, repointed};
pub use ramp::{Envelope, Ramp};
pub use stall::StallWatch;
pub use sticks::{Dof, DofMode, StickGuidance, StickInput, StickState};
