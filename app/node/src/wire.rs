//! What crosses between a console and the node, as JSON text: [`ToNode`] carries either a
//! controller message (the same [`ToWorker`] the browser's worker reads: a stop, the sticks'
//! latest values, a queued request, the cell), a heartbeat, a question about the lease, the
//! operator's memory of space or console lines; [`FromNode`] carries the controller's state,
//! its recent events (numbered, so that a console that missed a state message misses no event)
//! and the lease as it stands, the memory of space, the work cell in force, the operator's
//! lines, or the answer to one console. Who sent a message is not in it: the transport says (the key it was put on, which
//! access control ties to an authenticated user). Numbers that are not finite are refused on
//! both sides, as the worker's messages are.

use teleassist_core::cell::CellModel;
use teleassist_core::control::runtime::web_messages::{self, MessageError, ToWorker};
use teleassist_core::control::runtime::{Event, Snapshot};
use teleassist_core::robot::ArmIdentity;

/// Who a console is: the user the transport authenticated (a user name, a certificate's
/// name) and the console's own session (two windows of one user are two consoles).
#[derive(
    Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
pub struct ConsoleId {
    /// The user.
    pub user: String,
    /// The session, a name of the console's own.
    pub session: String,
}

impl ConsoleId {
    /// The key chunks `user/session`, one name for the session.
    #[must_use]
    pub fn path(&self) -> String {
        format!("{}/{}", self.user, self.session)
    }
}

impl std::fmt::Display for ConsoleId {
    /// `alice (session 3f2a9c)`: the user, and enough of the session to tell two apart.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let short: String = self.session.chars().take(6).collect();
        write!(f, "{} (session {short})", self.user)
    }
}

/// What a console asks of the lease.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum LeaseAsk {
    /// Take control if nobody holds it.
    Take,
    /// Hand control back.
    HandBack,
    /// Take control from whoever holds it (they are told).
    TakeOver,
}

/// A message from a console to the node.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[allow(clippy::large_enum_variant)] // made, serialised and dropped at once
pub enum ToNode {
    /// For the controller, as the worker reads it.
    Controller(ToWorker),
    /// The console is alive (at least every 50 ms from the operator's).
    Heartbeat,
    /// About the lease.
    Lease(LeaseAsk),
    /// The operator's memory of space, whole (a memory file's JSON), after it changed: the node
    /// keeps it for the observers and for a console that reconnects.
    Memory(String),
    /// What the operator's console printed, for the observers.
    Lines(Vec<String>),
}

/// The lease as every console sees it.
#[derive(Debug, Clone, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub struct LeaseState {
    /// Who holds control, if anyone.
    pub holder: Option<ConsoleId>,
    /// How many times control changed hands (a console sees a take-over by the number moving).
    pub generation: u64,
}

/// A message from the node to the consoles.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[allow(clippy::large_enum_variant)] // made, serialised and dropped at once
pub enum FromNode {
    /// The controller's latest state and events since the last, and the lease.
    State {
        /// Which run of the node this is (its start time, ns since the epoch): a node that
        /// restarted numbers its events from 1 again.
        run: u64,
        /// The arm the node drives: a console on another arm shows a pose the arm is not in,
        /// and refuses to be its console (`None`: a node of an older release, which does not
        /// say; refused too).
        #[serde(default)]
        arm: Option<ArmIdentity>,
        /// The snapshot.
        snapshot: Snapshot,
        /// The latest events, in order, each with its number (from 1): the same event comes
        /// in several messages, so that one message lost loses none.
        events: Vec<(u64, Event)>,
        /// Who holds control.
        lease: LeaseState,
        /// The number of the memory of space the node keeps (0: none yet); a console that
        /// has not read this one asks for it.
        memory_version: u64,
        /// The number of the work cell in force (from 1, the cell the node started with): a
        /// console whose cell is not this one asks for it, says so and takes it.
        cell_version: u64,
        /// The node listens beyond this machine without authentication and access control
        /// (`serve --insecure`): every console shows it.
        insecure: bool,
    },
    /// The work cell the node guards and its number.
    Cell {
        /// Its number, as in [`FromNode::State`].
        version: u64,
        /// The cell.
        cell: CellModel,
    },
    /// The memory of space the node keeps (a memory file's JSON) and its number.
    Memory {
        /// Its number, as in [`FromNode::State`].
        version: u64,
        /// The memory file's text.
        json: String,
    },
    /// Lines the operator's console printed.
    Lines {
        /// Whose console.
        from: ConsoleId,
        /// The lines.
        lines: Vec<String>,
    },
    /// A console's message was refused, in words (to that console).
    Refused {
        /// To whom.
        console: ConsoleId,
        /// Why.
        reason: String,
        /// The motion refused, if the message was one (its console ends it).
        motion: Option<u64>,
    },
}

/// A console's message as the node reads it.
///
/// # Errors
/// [`MessageError`] for text that is not such a message, or numbers that are not finite.
pub fn decode_to_node(text: &str) -> Result<ToNode, MessageError> {
    let message: ToNode = serde_json::from_str(text)?;
    if let ToNode::Controller(inner) = &message {
        // The worker's own checks: finite sticks, a valid cell.
        web_messages::check_request(inner)?;
    }
    Ok(message)
}

/// A console's message as the console sends it.
#[must_use]
pub fn encode_to_node(message: &ToNode) -> String {
    serde_json::to_string(message).unwrap_or_default()
}

/// A node's message as a console reads it.
///
/// # Errors
/// [`MessageError`] for text that is not such a message, or a snapshot with a number that is not
/// finite.
pub fn decode_from_node(text: &str) -> Result<FromNode, MessageError> {
    let message: FromNode = serde_json::from_str(text)?;
    match &message {
        FromNode::State { snapshot, .. } if !web_messages::snapshot_is_finite(snapshot) => {
            Err(MessageError::NotFinite)
        }
        FromNode::State { arm: Some(arm), .. } if !ArmIdentity::fit_name(&arm.name) => {
            Err(MessageError::UnfitName)
        }
        FromNode::Cell { cell, .. } if !cell.is_valid() => Err(MessageError::InvalidCell),
        _ => Ok(message),
    }
}

/// A node's message as the node sends it.
#[must_use]
pub fn encode_from_node(message: &FromNode) -> String {
    serde_json::to_string(message).unwrap_or_default()
}
