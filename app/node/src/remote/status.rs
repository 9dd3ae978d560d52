//! The link as the console shows it ([`LinkStatus`]): connected or not, the round trip, the
//! lease, what was heard and missed, and why a node is refused (another arm, an older release).

use teleassist_core::robot::ArmIdentity;

use crate::wire::{ConsoleId, LeaseState};

/// The link as the console shows it.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkStatus {
    /// Who this console is.
    pub me: ConsoleId,
    /// A state came within the node's silence (`NODE_SILENT_SECS`, half a second).
    pub connected: bool,
    /// The last round trip measured, seconds.
    pub round_trip_secs: Option<f64>,
    /// Since the last state, seconds (none yet: `None`).
    pub state_age_secs: Option<f64>,
    /// The lease as the node last said.
    pub lease: LeaseState,
    /// State messages received.
    pub states: u64,
    /// Events the console knows it missed (more were lost than a state message repeats).
    pub events_missed: u64,
    /// The number of the memory of space the node keeps (0: none).
    pub memory_version: u64,
    /// The number of the node's cell in force (0: none heard yet).
    pub cell_version: u64,
    /// The node listens beyond its machine without authentication (`serve --insecure`).
    pub insecure: bool,
    /// Bytes received from the node (payloads).
    pub bytes_received: u64,
    /// The node drives another arm than this console's (this is the node's): nothing of it is
    /// taken in, nothing sent to it but a STOP.
    pub other_arm: Option<ArmIdentity>,
    /// Why the node is not this console's (another arm, or an older release that does not say
    /// which), in words: nothing of it is taken in, nothing sent to it but a STOP.
    pub refused: Option<String>,
}

impl LinkStatus {
    /// This console holds control.
    #[must_use]
    pub fn holds(&self) -> bool {
        self.lease.holder.as_ref() == Some(&self.me)
    }
}
