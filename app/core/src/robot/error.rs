//! Errors of loading an arm model, from the data file or from a URDF.

use thiserror::Error;

/// Why an arm model could not be built.
#[derive(Debug, Error)]
pub enum RobotError {
    /// The robot data file is not valid TOML or misses a field.
    #[error("robot data file: {0}")]
    Data(#[from] toml::de::Error),
    /// The URDF could not be parsed.
    #[error("URDF: {0}")]
    UrdfParse(String),
    /// The URDF has no serial chain of six revolute joints from its root.
    #[error("URDF: {reason}")]
    UrdfChain {
        /// What is wrong with the chain.
        reason: String,
    },
    /// A number of the model is out of its domain (a limit, a speed, a lag).
    #[error("{what} must be {expected}, got {value}")]
    BadValue {
        /// Which value.
        what: String,
        /// What it must be.
        expected: &'static str,
        /// What it was.
        value: f64,
    },
    /// The model does not have six joints.
    #[error("the arm must have 6 revolute joints, found {found}")]
    JointCount {
        /// How many were found.
        found: usize,
    },
}
