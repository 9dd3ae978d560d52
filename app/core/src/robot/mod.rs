//! The arm model: a serial chain of six revolute joints whose last three axes meet at the wrist
//! point P, its forward kinematics, geometric Jacobian, closed-form inverse kinematics and
//! singularity measures.
//!
//! The model is general over any such arm: the RV80 of `assets/rv80.toml` is read through its
//! Denavit–Hartenberg table ([`data`]), any other arm from a URDF ([`urdf`]). Inside, everything is
//! metres and radians.

pub mod collision;
pub mod data;
mod error;
pub mod forward;
mod identity;
pub mod inverse;
pub mod jacobian;
mod model;
pub mod singularity;
mod subproblems;
mod turns;
pub mod urdf;

pub use error::RobotError;
pub use forward::ArmPose;
pub use identity::{ArmIdentity, fnv1a};
pub use inverse::{IkError, IkSolution, IkSolutions, IkSolver};
pub use model::{ArmModel, ArmParts, Joint, Joints, MotionLimits, ServoModel, isometry_xyz_rpy};
pub use singularity::{Singularity, SingularityReport};
