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

use teleassist_core::control::runtime::web_messages::ToWorker;
use teleassist_core::control::runtime::{ControllerPort, MotionKind, PortError, Request};
use teleassist_core::control::sticks::STICKS;

use crate::lease::{Lease, LeaseChange};
use crate::wire::{ConsoleId, FromNode, ToNode, decode_to_node};

/// The node: the controller's port, the lease, and what the consoles are sent.
pub struct Node<P: ControllerPort> {
    port: P,
    lease: Lease,
    /// The holder's stick counters already forwarded (reset when control changes hands).
    sticks_seen: [u64; STICKS],
}

impl<P: ControllerPort> Node<P> {
    /// A node over `port`, nobody holding control.
    pub fn new(port: P) -> Self {
        Self { port, lease: Lease::new(), sticks_seen: [0; STICKS] }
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
    /// the node's clock; the refusal to send back to it, if any.
    pub fn receive(&mut self, console: &ConsoleId, text: &str, now: f64) -> Option<FromNode> {
        let refuse = |reason: String| Some(FromNode::Refused { console: console.clone(), reason });
        let message = match decode_to_node(text) {
            Ok(m) => m,
            Err(e) => return refuse(format!("the node could not read the message: {e}")),
        };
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
                    // Handed back while the arm moves: nobody would watch it.
                    if matches!(change, Some(LeaseChange::HandedBack(_)))
                        && self.port.latest().motion != MotionKind::Idle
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

    fn forward(&mut self, message: ToWorker) -> Result<(), PortError> {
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

    /// The state every console is sent: the latest snapshot, the events since the last, the
    /// lease.
    pub fn state(&mut self) -> FromNode {
        let snapshot = self.port.latest();
        let events = std::iter::from_fn(|| self.port.poll_event()).collect();
        FromNode::State { snapshot, events, lease: self.lease.state() }
    }
}

/// A port's refusal in words.
fn port_words(e: PortError) -> String {
    format!("the controller refused it: {e}")
}

#[cfg(test)]
mod tests;
