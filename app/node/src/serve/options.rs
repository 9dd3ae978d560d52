//! What `teleassist serve` is given (the cell's keys, where to listen, the memory to start with,
//! the operators, whether it may listen unsecured) and how serving ends: the controller thread
//! handed back, and the failure, if any.

use teleassist_core::control::runtime::ControllerThread;

use crate::keys::CellKeys;
use crate::link::LinkError;
use crate::node::Operators;

/// What the node serves.
#[derive(Debug, Clone)]
pub struct ServeOptions {
    /// The cell's keys.
    pub keys: CellKeys,
    /// Endpoints to listen on.
    pub listen: Vec<String>,
    /// Zenoh's own configuration file (security).
    pub zenoh_config: Option<std::path::PathBuf>,
    /// The memory of space to start with (a memory file's JSON, checked).
    pub memory_json: Option<String>,
    /// The URDF to publish on `robot_description`, as given.
    pub urdf: String,
    /// The arm's joint names, in its order (those of `joint_states`).
    pub joint_names: [String; 6],
    /// The ROS 2 domain.
    pub ros_domain: u32,
    /// Who may take control.
    pub operators: Operators,
    /// Listen beyond this machine without authentication and access control all the same.
    pub insecure: bool,
}

/// Why the node stopped serving.
#[derive(Debug, thiserror::Error)]
pub enum ServeError {
    /// The session could not be opened, or would be open to anyone.
    #[error(transparent)]
    Link(#[from] LinkError),
    /// Zenoh refused to declare something.
    #[error("the node's session: {0}")]
    Zenoh(String),
    /// The log could not be written.
    #[error("the log: {0}")]
    Log(#[from] std::io::Error),
}

pub(super) fn zenoh_error(e: impl std::fmt::Display) -> ServeError {
    ServeError::Zenoh(e.to_string())
}

/// How serving ended: the controller thread (its arm stopped, for the caller to watch come to
/// rest), and what failed if it was not `running` that ended it.
pub struct Ended {
    /// The controller.
    pub thread: ControllerThread,
    /// Why the node stopped serving, if not because it was told to.
    pub failure: Option<ServeError>,
}
