//! The controller node's rules over any controller port, transport aside: each console's
//! message is admitted against the lease (the holder drives; anyone may STOP, as any pendant's
//! emergency stop works; an observer's other requests are refused in words), the holder's
//! silence past [`LINK_TIMEOUT_SECS`](crate::LINK_TIMEOUT_SECS) loses the lease and takes a
//! latched protective stop, and the state every console is sent carries who holds control.
//! A console that loses control, hands it back or is taken over stops driving the sticks:
//! they fall silent, and the controller's stick timeout holds the arm where it is; handed back
//! while a motion runs, the arm takes the protective stop, as nobody would watch it. Stop
//! numbers are the node's: a console's REPRISE names the last stop it saw in the node's state,
//! so that a stop from any console that it had not seen is never undone by it.

use std::collections::VecDeque;

use teleassist_core::control::runtime::web_messages::ToWorker;
use teleassist_core::control::runtime::{ControllerPort, Event, MotionKind, PortError, Request};
use teleassist_core::control::sticks::STICKS;
use teleassist_core::memory::file;

use crate::lease::{Lease, LeaseChange};
use crate::wire::{ConsoleId, FromNode, ToNode, decode_to_node};

/// How many of the latest events every state message carries again.
pub const EVENTS_KEPT: usize = 32;
/// Why an observer's memory or lines are not kept.
pub const OBSERVERS_KEEP_NOTHING: &str =
    "this console observes: only the operator's memory and lines are kept";
/// The largest memory of space the node keeps, bytes of JSON.
pub const MEMORY_MAX_BYTES: usize = 16 << 20;
/// The most lines one message may carry.
pub const LINES_MAX: usize = 256;

/// The node: the controller's port, the lease, and what the consoles are sent.
pub struct Node<P: ControllerPort> {
    port: P,
    lease: Lease,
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
}

impl<P: ControllerPort> Node<P> {
    /// A node over `port`, nobody holding control.
    pub fn new(port: P) -> Self {
        Self {
            port,
            lease: Lease::new(),
            sticks_seen: [0; STICKS],
            events: VecDeque::with_capacity(EVENTS_KEPT),
            events_numbered: 0,
            memory: None,
            run: 0,
            hurry: false,
        }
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

    /// The lease.
    #[must_use]
    pub fn lease(&self) -> &Lease {
        &self.lease
    }

    /// A message `text` from `console` (as the transport authenticated it) at `now`, seconds of
    /// the node's clock; what to send: a refusal (to that console), or the memory of space or
    /// the operator's lines (to every console).
    pub fn receive(&mut self, console: &ConsoleId, text: &str, now: f64) -> Option<FromNode> {
        let message = match decode_to_node(text) {
            Ok(m) => m,
            Err(e) => {
                let reason = format!("the node could not read the message: {e}");
                return Some(FromNode::Refused { console: console.clone(), reason, motion: None });
            }
        };
        let motion = match &message {
            ToNode::Controller(ToWorker::Request(Request::Motion { id, .. })) => Some(*id),
            _ => None,
        };
        let refuse =
            |reason: String| Some(FromNode::Refused { console: console.clone(), reason, motion });
        // A holder silent too long has lost control before its late message counts.
        self.watch(now);
        self.lease.heard(console, now);
        match message {
            ToNode::Heartbeat => None,
            ToNode::Lease(ask) => match self.lease.ask(console, ask, now) {
                Ok(change) => {
                    if change.is_some() {
                        self.sticks_seen = [0; STICKS];
                    }
                    // Handed back while the arm moves: nobody would watch it. Taken over: the
                    // new holder did not start what runs, and its console does not show it.
                    if matches!(
                        change,
                        Some(LeaseChange::HandedBack(_) | LeaseChange::TakenOver { .. })
                    ) && self.port.latest().motion != MotionKind::Idle
                    {
                        let _ = self.port.stop();
                    }
                    None
                }
                Err(e) => refuse(e.to_string()),
            },
            // What runs the controller's clock and life is the node's, not a console's.
            ToNode::Controller(ToWorker::Request(Request::Advance { .. } | Request::Shutdown)) => {
                refuse(
                    "the node runs its controller in real time: no console can advance or end it"
                        .to_owned(),
                )
            }
            ToNode::Memory(_) | ToNode::Lines(_) if !self.lease.holds(console) => {
                refuse(OBSERVERS_KEEP_NOTHING.to_owned())
            }
            ToNode::Memory(json) => self.keep_memory(json).err().and_then(refuse),
            ToNode::Lines(lines) if lines.len() > LINES_MAX => {
                refuse(format!("at most {LINES_MAX} lines a message"))
            }
            ToNode::Lines(lines) => Some(FromNode::Lines { from: console.clone(), lines }),
            // Anyone may stop the arm; the rest is the holder's.
            ToNode::Controller(m)
                if !matches!(m, ToWorker::Stop { .. }) && !self.lease.holds(console) =>
            {
                refuse(
                    "this console observes: take control first (another console may hold it)"
                        .to_owned(),
                )
            }
            ToNode::Controller(m) => self.forward(m).err().and_then(|e| refuse(port_words(e))),
        }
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

    fn forward(&mut self, message: ToWorker) -> Result<(), PortError> {
        self.hurry |= matches!(message, ToWorker::Stop { .. } | ToWorker::Request(_));
        match message {
            ToWorker::Stop { .. } => self.port.stop().map(|_| ()),
            ToWorker::Sticks(slots) => {
                for (stick, sample) in slots.fresh(&mut self.sticks_seen) {
                    self.port.stick(stick, sample)?;
                }
                Ok(())
            }
            ToWorker::Request(request) => self.port.send(request),
            ToWorker::Cell(cell) => self.port.set_cell(cell),
        }
    }

    /// At `now`: a holder silent too long loses control, and the arm takes a protective stop
    /// (latched: nothing moves until a console holding control resumes). What changed, if
    /// anything.
    pub fn watch(&mut self, now: f64) -> Option<LeaseChange> {
        let change = self.lease.expire(now)?;
        self.sticks_seen = [0; STICKS];
        // A controller gone has stopped its drives already.
        let _ = self.port.stop();
        Some(change)
    }

    /// The state every console is sent: the latest snapshot, the latest [`EVENTS_KEPT`] events
    /// with their numbers, the lease, the memory's number.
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
            snapshot,
            events: self.events.iter().copied().collect(),
            lease: self.lease.state(),
            memory_version: self.memory.as_ref().map_or(0, |(v, _)| *v),
        }
    }

    /// The memory of space as sent to every console, if the node keeps one.
    #[must_use]
    pub fn memory_message(&self) -> Option<FromNode> {
        self.memory
            .as_ref()
            .map(|(version, json)| FromNode::Memory { version: *version, json: json.clone() })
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

#[cfg(test)]
mod tests;
