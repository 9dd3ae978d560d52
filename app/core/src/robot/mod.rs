//! The arm model: a serial chain of six revolute joints and its wrist point P ([`wrist`]), its
//! forward kinematics, geometric Jacobian, inverse kinematics (closed forms for the spherical
//! wrist and the UR's offset wrist, a numerical search for any other chain) and singularity
//! measures.
//!
//! The model is general over any such arm: the RV80 of `assets/rv80.toml` is read through its
//! Denavit–Hartenberg table ([`data`]), any other arm from a URDF ([`urdf`]). Inside, everything is
//! metres and radians.

pub mod collision;
pub mod data;
mod error;
pub mod forward;
pub mod home;
mod identity;
pub mod inverse;
pub mod jacobian;
mod model;
pub mod singularity;
mod subproblems;
#[cfg(test)]
pub(crate) mod test_arms;
mod turns;
pub mod urdf;
pub(crate) mod wrist;

pub use error::RobotError;
pub use forward::ArmPose;
pub use identity::{ArmIdentity, fnv1a};
pub use inverse::{IkError, IkMethod, IkSolution, IkSolutions, IkSolver};
pub use model::{ArmModel, ArmParts, Joint, Joints, MotionLimits, ServoModel, isometry_xyz_rpy};
pub use singularity::{Singularity, SingularityReport};
