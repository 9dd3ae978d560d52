//! The coordination level (commande configurationnelle): turns the strategy level's twist of R_A
//! into joint rates by the paper's decoupled inversion, damped near singularity, scaled to the
//! joints' speed limits and stopped at their position limits, its changes made along the twist
//! within the joints' acceleration (`twist_step`), and integrates the joint reference along the
//! kinematic model at a fine step for the execution level to track. It has no loop of
//! its own: the runtime advances it in step with the execution level, under the twist the
//! strategy level holds for its period.

mod damping;
pub mod envelope;
mod inversion;
mod limits;
mod reference;
mod setpoint;
mod twist_step;
mod whole_inversion;

pub use damping::{Damping, damped_solve, smallest_singular_value};
pub use inversion::{Inversion, block_conditioning, decoupled_rates};
pub use limits::{SOFT_LIMIT_MARGIN_RAD, accel_limited, position_limit_scale, speed_limit_scale};
pub use reference::{Coordination, PLANNING_ACCEL_FRACTION};
pub use setpoint::{CoordinationReport, Setpoint, Twist};
