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
    /// The node's arm, when a state said it drives another: nothing of that node is taken in.
    pub(super) other_arm: Option<ArmIdentity>,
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
            other_arm: None,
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
        // A node on another arm: its pose, lease, memory and cell mean other places to this
        // console's model; none is taken in, and the console is told.
        if let FromNode::State { arm, .. } = &message
            && !arm.same_arm(&self.arm)
        {
            self.other_arm = Some(arm.clone());
        }
        if self.other_arm.is_some() {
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

pub(super) fn push_bounded<T>(queue: &mut VecDeque<T>, item: T) {
    if queue.len() == KEPT {
        queue.pop_front();
    }
    queue.push_back(item);
}
