//! What the console has heard from the node: the latest state, the events not yet read (each
//! once, by its number, none from before this console heard the node), the lease, the
//! refusals, the operator's lines, the node's memory of space and its cell in force, the round
//! trip; and how a message from the node changes it.

use std::collections::VecDeque;
use std::time::{Duration, Instant};

use teleassist_core::cell::CellModel;
use teleassist_core::control::runtime::{Event, Snapshot};
use teleassist_core::robot::ArmIdentity;

use super::KEPT;
use crate::wire::{ConsoleId, FromNode, LeaseState};

pub(super) struct Inbox {
    /// The arm this console is on.
    pub(super) arm: ArmIdentity,
    /// What the node's last state said of its arm: until it says this console's, nothing of the
    /// node is taken in and nothing but a STOP is sent.
    pub(super) node_arm: NodeArm,
    /// A refused node's state said this console holds control: it is handed back.
    pub(super) hand_back_due: bool,
    pub(super) latest: Snapshot,
    pub(super) events: VecDeque<Event>,
    pub(super) run: Option<u64>,
    pub(super) seen_event: u64,
    pub(super) events_missed: u64,
    pub(super) lease: LeaseState,
    pub(super) heard: Option<Instant>,
    pub(super) states: u64,
    pub(super) silent_told: bool,
    pub(super) refusals: VecDeque<String>,
    pub(super) lines: VecDeque<(ConsoleId, Vec<String>)>,
    /// The node's memory as last received: a number of this console's (it only grows, across
    /// the node's runs too) and the JSON.
    pub(super) memory: Option<(u64, String)>,
    /// The node's own number of that memory (0: none yet from this run).
    pub(super) memory_have: u64,
    pub(super) node_memory_version: u64,
    /// The node's cell in force, as last received, and its number.
    pub(super) cell: Option<(u64, CellModel)>,
    pub(super) node_cell_version: u64,
    pub(super) insecure: bool,
    pub(super) round_trip: Option<Duration>,
    pub(super) bytes: u64,
}

impl Inbox {
    /// Nothing heard yet by a console on `arm`; `initial` stands for the state until the first
    /// comes.
    pub(super) fn new(arm: ArmIdentity, initial: &Snapshot) -> Self {
        Self {
            arm,
            node_arm: NodeArm::Unheard,
            hand_back_due: false,
            latest: *initial,
            events: VecDeque::new(),
            run: None,
            seen_event: 0,
            events_missed: 0,
            lease: LeaseState::default(),
            heard: None,
            states: 0,
            silent_told: false,
            refusals: VecDeque::new(),
            lines: VecDeque::new(),
            memory: None,
            memory_have: 0,
            node_memory_version: 0,
            cell: None,
            node_cell_version: 0,
            insecure: false,
            round_trip: None,
            bytes: 0,
        }
    }

    pub(super) fn on_message(&mut self, me: &ConsoleId, message: FromNode) {
        if let FromNode::State { arm, run, snapshot, lease, .. } = &message {
            if !arm.as_ref().is_some_and(|a| a.same_arm(&self.arm)) {
                // Another arm, or a node that does not say: its pose, memory and cell mean other
                // places to this console's model, and none is taken in. It is heard all the same
                // (a STOP's confirmation and its words stay right), and control is handed back
                // should this console hold it.
                self.node_arm = arm.clone().map_or(NodeArm::Unsaid, NodeArm::Other);
                self.heard = Some(Instant::now());
                self.run = Some(*run);
                self.latest.stop_seq = snapshot.stop_seq;
                self.hand_back_due = lease.holder.as_ref() == Some(me);
                self.lease = lease.clone();
                return;
            }
            self.node_arm = NodeArm::Ours;
        } else if !self.arm_is_ours() {
            // Nothing from a node not yet heard to drive this console's arm.
            return;
        }
        match message {
            FromNode::State {
                run,
                arm: _,
                snapshot,
                events,
                lease,
                memory_version,
                cell_version,
                insecure,
            } => {
                if self.run != Some(run) {
                    // A node (re)started, or the first state: its numbers start again, and what
                    // happened before this console heard it is not replayed.
                    self.run = Some(run);
                    self.seen_event = events.last().map_or(0, |(n, _)| *n);
                    self.memory_have = 0;
                    self.cell = None;
                }
                self.node_cell_version = cell_version;
                self.insecure = insecure;
                if let Some((first, _)) = events.first()
                    && self.seen_event > 0
                    && *first > self.seen_event + 1
                {
                    self.events_missed += first - self.seen_event - 1;
                }
                for (n, event) in events {
                    if n > self.seen_event {
                        self.seen_event = n;
                        self.events.push_back(event);
                    }
                }
                self.latest = snapshot;
                self.lease = lease;
                self.node_memory_version = memory_version;
                self.heard = Some(Instant::now());
                self.states += 1;
                self.silent_told = false;
            }
            FromNode::Refused { console, reason, motion } if &console == me => {
                push_bounded(&mut self.refusals, reason);
                // The motion refused ends here, as the session waits for its end.
                if let Some(id) = motion {
                    self.events.push_back(Event::Stopped(id));
                }
            }
            FromNode::Refused { .. } => {}
            FromNode::Memory { version, json } => {
                if version > self.memory_have {
                    self.memory_have = version;
                    let serial = self.memory.as_ref().map_or(1, |(n, _)| n + 1);
                    self.memory = Some((serial, json));
                }
            }
            FromNode::Lines { from, lines } => push_bounded(&mut self.lines, (from, lines)),
            FromNode::Cell { version, cell } => {
                if self.cell.as_ref().is_none_or(|(v, _)| version > *v) {
                    self.cell = Some((version, cell));
                }
            }
        }
    }
}

/// What a node's state said of its arm.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) enum NodeArm {
    /// No state yet.
    Unheard,
    /// This console's arm.
    Ours,
    /// Another arm.
    Other(ArmIdentity),
    /// Nothing: a node of an older release.
    Unsaid,
}

impl Inbox {
    /// Why this node is not this console's, in words, when it is not.
    pub(super) fn refusal(&self) -> Option<String> {
        match &self.node_arm {
            NodeArm::Unsaid => Some(
                "the node is of an older release: it does not say which arm it drives".to_owned(),
            ),
            NodeArm::Other(theirs) => {
                Some(format!("the node drives {}", theirs.against(&self.arm)))
            }
            NodeArm::Unheard | NodeArm::Ours => None,
        }
    }

    /// A state said the node drives this console's arm.
    pub(super) fn arm_is_ours(&self) -> bool {
        self.node_arm == NodeArm::Ours
    }

    /// The node's arm, when it drives another.
    pub(super) fn other_arm(&self) -> Option<ArmIdentity> {
        match &self.node_arm {
            NodeArm::Other(theirs) => Some(theirs.clone()),
            _ => None,
        }
    }
}

pub(super) fn push_bounded<T>(queue: &mut VecDeque<T>, item: T) {
    if queue.len() == KEPT {
        queue.pop_front();
    }
    queue.push_back(item);
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use teleassist_core::control::execution::SimulatedArm;
    use teleassist_core::control::runtime::{Controller, ControllerConfig};
    use teleassist_core::robot::ArmModel;

    use super::*;

    fn state(arm: Option<ArmIdentity>, holder: Option<ConsoleId>, initial: &Snapshot) -> FromNode {
        FromNode::State {
            run: 7,
            arm,
            snapshot: *initial,
            events: Vec::new(),
            lease: LeaseState { holder, generation: 1 },
            memory_version: 0,
            cell_version: 1,
            insecure: false,
        }
    }

    #[test]
    fn nothing_of_a_node_is_taken_in_until_it_says_it_drives_this_arm() {
        let model = ArmModel::rv80().unwrap();
        let arm = SimulatedArm::new(&model, model.home);
        let initial =
            Controller::new(model.clone(), ControllerConfig::default(), arm).unwrap().snapshot();
        let me = ConsoleId { user: "alice".into(), session: "1".into() };
        let ours = ArmIdentity::of(&model);
        let mut inbox = Inbox::new(ours.clone(), &initial);
        // A cell before any state: not taken.
        let cell = FromNode::Cell { version: 1, cell: CellModel::floor_only() };
        inbox.on_message(&me, cell.clone());
        assert!(inbox.cell.is_none() && !inbox.arm_is_ours());
        // A node of an older release, then one on another arm that says this console holds
        // control: refused, heard, and control to be handed back.
        inbox.on_message(&me, state(None, None, &initial));
        assert!(inbox.refusal().unwrap().contains("older release"));
        let theirs = ArmIdentity { name: "kuka_kr16_2".into(), geometry: 1 };
        inbox.on_message(&me, state(Some(theirs), Some(me.clone()), &initial));
        assert!(inbox.hand_back_due && inbox.heard.is_some() && inbox.states == 0);
        assert!(inbox.refusal().unwrap().starts_with("the node drives kuka_kr16_2"));
        inbox.on_message(&me, cell.clone());
        assert!(inbox.cell.is_none());
        // Its own arm: taken in from then on.
        inbox.on_message(&me, state(Some(ours), None, &initial));
        assert!(inbox.arm_is_ours() && inbox.refusal().is_none() && inbox.states == 1);
        inbox.on_message(&me, cell);
        assert!(inbox.cell.is_some());
    }
}
