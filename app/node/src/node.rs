//! The controller node's rules over any leased controller port, transport aside (SPEC §8.1: the
//! node decides, the consoles ask). Each console session's message is admitted against the
//! lease: the holder drives; only the node's operators may take control; anyone may STOP (on a
//! key of its own, taken by the transport before anything here); an observer's other requests
//! are refused in words, and a message too large for what its sender may send is refused before
//! it is read. Every change of hands is told to the controller out of band (the lease's
//! generation): a motion asked under an ended lease is refused, and one running is stopped, on
//! the controller's own thread, whatever is still queued. The holder's silence past
//! [`LINK_TIMEOUT_SECS`](crate::LINK_TIMEOUT_SECS) loses the lease and takes a latched protective
//! stop (and the controller thread's own watch takes it too, should this loop stall). The cell
//! is the node's ([`NodeCell`]): a console's cell is merged into it. The state every console is
//! sent carries who holds control, the stop epoch, the cell's number and whether the node is
//! insecure.

use std::collections::VecDeque;

use teleassist_core::control::runtime::web_messages::ToWorker;
use teleassist_core::control::runtime::{Event, HolderWatch, LeasedPort, PortError, holder_token};
use teleassist_core::control::sticks::STICKS;
use teleassist_core::memory::file;
use teleassist_core::robot::ArmIdentity;

use crate::lease::{Lease, LeaseChange};
use crate::owned_cell::NodeCell;
use crate::wire::{ConsoleId, FromNode};

/// How many of the latest events every state message carries again.
pub const EVENTS_KEPT: usize = 32;
/// Why an observer's memory or lines are not kept.
pub const OBSERVERS_KEEP_NOTHING: &str =
    "this console observes: only the operator's memory and lines are kept";
/// Why an observer's requests are refused.
pub const OBSERVES: &str =
    "this console observes: take control first (another console may hold it)";

/// Why a large message of a console that does not hold control is refused unread.
#[must_use]
pub fn observers_message_unread(bytes: usize) -> String {
    format!(
        "this console observes: its message of {bytes} bytes was not read (only the console \
         holding control sends its memory, its lines or its cell)"
    )
}
/// The largest memory of space the node keeps, bytes of JSON.
pub const MEMORY_MAX_BYTES: usize = 16 << 20;
/// The largest message the holder may send, bytes: a memory, its quotes escaped (at most twice
/// its size), and its envelope.
pub const HOLDER_MAX_BYTES: usize = 2 * MEMORY_MAX_BYTES + 4096;
/// The largest message a console that does not hold control may send, bytes: a heartbeat, a
/// question about the lease (anything larger is refused unread).
pub const OBSERVER_MAX_BYTES: usize = 512;
/// The most lines one message may carry.
pub const LINES_MAX: usize = 256;

/// Who may take control.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Operators {
    /// These users (the node's own list, beside its access control).
    Only(Vec<String>),
    /// Any user: a node on this machine alone, or one started `--insecure`.
    Anyone,
}

impl Operators {
    fn admits(&self, user: &str) -> bool {
        match self {
            Self::Only(users) => users.iter().any(|u| u == user),
            Self::Anyone => true,
        }
    }
}

/// The node: the controller's port, the lease, the cell, and what the consoles are sent.
pub struct Node<P: LeasedPort> {
    port: P,
    lease: Lease,
    operators: Operators,
    /// The controller thread's own watch of the holder's silence, if it has one.
    watch: Option<HolderWatch>,
    cell: NodeCell,
    /// The arm the node drives, as every state says (a console on another refuses it).
    arm: ArmIdentity,
    insecure: bool,
    /// The holder's stick counters already forwarded (reset when control changes hands).
    sticks_seen: [u64; STICKS],
    /// The latest events and their numbers.
    events: VecDeque<(u64, Event)>,
    events_numbered: u64,
    /// The memory of space the node keeps: its number and its JSON.
    memory: Option<(u64, String)>,
    /// Which run of the node this is.
    run: u64,
    /// A stop or a request went to the controller since the last state: the consoles should
    /// see its effect soon rather than at the next state period.
    hurry: bool,
    /// The leases lost and not yet told to the log, with the controller's clock then.
    lost: VecDeque<(LeaseChange, f64)>,
}

/// How many lost leases wait for the log at most.
const LOST_KEPT: usize = 16;

impl<P: LeasedPort> Node<P> {
    /// A node over `port`, whose controller guards `cell` already (set before its first tick);
    /// nobody holds control, anyone may take it until [`Node::with_operators`] says who.
    pub fn new(port: P, cell: NodeCell) -> Self {
        Self {
            port,
            lease: Lease::new(),
            operators: Operators::Anyone,
            watch: None,
            arm: ArmIdentity::of(cell.arm()),
            cell,
            insecure: false,
            sticks_seen: [0; STICKS],
            events: VecDeque::with_capacity(EVENTS_KEPT),
            events_numbered: 0,
            memory: None,
            run: 0,
            hurry: false,
            lost: VecDeque::new(),
        }
    }

    /// Only `operators` may take control.
    #[must_use]
    pub fn with_operators(mut self, operators: Operators) -> Self {
        self.operators = operators;
        self
    }

    /// The controller thread watches the holder's silence with `watch`: the node tells it who
    /// holds control.
    #[must_use]
    pub fn with_watch(mut self, watch: HolderWatch) -> Self {
        self.watch = Some(watch);
        self
    }

    /// The node listens beyond this machine without authentication: every state says so.
    #[must_use]
    pub fn insecure(mut self, insecure: bool) -> Self {
        self.insecure = insecure;
        self
    }

    /// Whether a stop or a request went to the controller since the last call.
    pub fn take_hurry(&mut self) -> bool {
        std::mem::take(&mut self.hurry)
    }

    /// A node that tells its consoles which run it is (its start time, ns since the epoch).
    #[must_use]
    pub fn with_run(mut self, run: u64) -> Self {
        self.run = run;
        self
    }

    /// A node that starts with this memory of space (a memory file's JSON, checked by the
    /// caller).
    #[must_use]
    pub fn with_memory(mut self, json: String) -> Self {
        self.memory = Some((1, json));
        self
    }

    /// The memory of space the node keeps, and its number.
    #[must_use]
    pub fn memory(&self) -> Option<(u64, &str)> {
        self.memory.as_ref().map(|(v, j)| (*v, j.as_str()))
    }

    /// The controller's port (for the node's own reading of the state).
    pub fn port(&mut self) -> &mut P {
        &mut self.port
    }

    /// The controller's port, the node done with.
    pub fn into_port(self) -> P {
        self.port
    }

    /// The lease.
    #[must_use]
    pub fn lease(&self) -> &Lease {
        &self.lease
    }

    /// The node's cell.
    #[must_use]
    pub fn cell(&self) -> &NodeCell {
        &self.cell
    }

    /// The largest message `console` may send now, bytes.
    #[must_use]
    pub fn max_bytes(&self, console: &ConsoleId) -> usize {
        if self.lease.holds(console) { HOLDER_MAX_BYTES } else { OBSERVER_MAX_BYTES }
    }

    /// Keeps the operator's memory of space if it reads as a memory file.
    fn keep_memory(&mut self, json: String) -> Result<(), String> {
        check_memory(&json)?;
        let version = self.memory.as_ref().map_or(1, |(v, _)| v + 1);
        self.memory = Some((version, json));
        Ok(())
    }

    /// `console` was heard at `now` (a message the transport handles itself).
    pub fn heard_from(&mut self, console: &ConsoleId, now: f64) {
        self.watch(now);
        self.lease.heard(console, now);
    }

    /// Keeps a memory of space that [`check_memory`] passed away from the node's loop, if
    /// `console` held control when it sent it (the lease's `generation` then) and holds it
    /// still; the refusal otherwise.
    pub fn keep_checked_memory(
        &mut self,
        console: &ConsoleId,
        generation: u64,
        json: String,
    ) -> Option<FromNode> {
        if !self.lease.holds(console) || self.lease.state().generation != generation {
            let reason = OBSERVERS_KEEP_NOTHING.to_owned();
            return Some(FromNode::Refused { console: console.clone(), reason, motion: None });
        }
        let version = self.memory.as_ref().map_or(1, |(v, _)| v + 1);
        self.memory = Some((version, json));
        None
    }

    /// `console`'s STOP at `now`, already taken by the transport as it came (so that it never
    /// waits behind this node's loop): the node only hears the console.
    pub fn stopped_by(&mut self, console: &ConsoleId, now: f64) {
        self.heard_from(console, now);
        self.hurry = true;
    }

    fn forward(&mut self, message: &ToWorker) -> Result<(), PortError> {
        self.hurry |= matches!(message, ToWorker::Request(_));
        let generation = self.lease.state().generation;
        match *message {
            ToWorker::Stop { .. } => self.port.stop().map(|_| ()),
            ToWorker::Sticks(slots) => {
                for (stick, sample) in slots.fresh(&mut self.sticks_seen) {
                    self.port.stick(stick, sample)?;
                }
                Ok(())
            }
            ToWorker::Request(request) => self.port.send_as(generation, request),
            ToWorker::Cell(_) => Ok(()),
        }
    }

    /// Control changed hands: the controller hears the new generation before anything sent
    /// after it (a motion of the old one is refused or stopped there), the thread's watch hears
    /// who to watch, and the new holder's sticks start afresh.
    fn lease_changed(&mut self) {
        let lease = self.lease.state();
        // The thread's watch first: its silence must never revoke the new generation's lease.
        if let Some(watch) = &self.watch {
            match &lease.holder {
                Some(holder) => watch.hold(holder_token(&holder.path())),
                None => watch.release(),
            }
        }
        self.port.set_authority(lease.generation);
        self.sticks_seen = [0; STICKS];
        self.hurry = true;
    }

    /// At `now`: a holder silent too long loses control, and the arm takes a protective stop
    /// (latched: nothing moves until a console holding control resumes). What changed, if
    /// anything.
    pub fn watch(&mut self, now: f64) -> Option<LeaseChange> {
        // The controller thread's own watch found the holder silent first (its clock and this
        // loop's differ by a few milliseconds): lost here too, at once.
        let watched_out = self.lease.state().holder.is_some()
            && self.watch.as_ref().is_some_and(|w| w.holder().is_none());
        let change = if watched_out { self.lease.lose() } else { self.lease.expire(now) }?;
        // A controller gone has stopped its drives already.
        let _ = self.port.stop();
        self.lease_changed();
        if self.lost.len() < LOST_KEPT {
            let asked_secs = self.port.latest().time_secs;
            self.lost.push_back((change.clone(), asked_secs));
        }
        Some(change)
    }

    /// The leases lost since the last call (in a message's own reading too), each with the
    /// controller's clock when the stop was asked, for the log.
    pub fn take_lost(&mut self) -> Vec<(LeaseChange, f64)> {
        self.lost.drain(..).collect()
    }

    /// The state every console is sent: the latest snapshot, the latest [`EVENTS_KEPT`] events
    /// with their numbers, the lease, the memory's and the cell's numbers.
    pub fn state(&mut self) -> FromNode {
        let snapshot = self.port.latest();
        while let Some(event) = self.port.poll_event() {
            if self.events.len() == EVENTS_KEPT {
                self.events.pop_front();
            }
            self.events_numbered += 1;
            self.events.push_back((self.events_numbered, event));
        }
        FromNode::State {
            run: self.run,
            arm: Some(self.arm.clone()),
            snapshot,
            events: self.events.iter().copied().collect(),
            lease: self.lease.state(),
            memory_version: self.memory.as_ref().map_or(0, |(v, _)| *v),
            cell_version: self.cell.version(),
            insecure: self.insecure,
        }
    }

    /// The memory of space as sent to every console, if the node keeps one.
    #[must_use]
    pub fn memory_message(&self) -> Option<FromNode> {
        self.memory
            .as_ref()
            .map(|(version, json)| FromNode::Memory { version: *version, json: json.clone() })
    }

    /// The cell in force as sent to every console.
    #[must_use]
    pub fn cell_message(&self) -> FromNode {
        FromNode::Cell { version: self.cell.version(), cell: self.cell.in_force().clone() }
    }
}

/// Whether `json` is a memory of space the node keeps: within [`MEMORY_MAX_BYTES`], and
/// read back as a memory file.
///
/// # Errors
/// Why not, in words.
pub fn check_memory(json: &str) -> Result<(), String> {
    if json.len() > MEMORY_MAX_BYTES {
        return Err(format!("a memory of space over {} MB is not kept", MEMORY_MAX_BYTES >> 20));
    }
    file::from_json(json, None).map_err(|e| format!("the memory of space was not kept: {e}"))?;
    Ok(())
}

/// A port's refusal in words.
fn port_words(e: PortError) -> String {
    format!("the controller refused it: {e}")
}

mod receive;

#[cfg(test)]
mod tests;
