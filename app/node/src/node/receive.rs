//! A console's message as the node admits it: by who sent it and its size first (a console that
//! does not hold control may send small messages only), then read; the lease asked of (only the
//! operators take control), STOP from anyone, the clock and the controller's life refused to
//! every console, the memory and the lines kept from the holder alone, the cell merged into the
//! node's, the rest forwarded under the lease in force.

use teleassist_core::control::runtime::web_messages::ToWorker;
use teleassist_core::control::runtime::{LeasedPort, MotionKind, Request};

use super::{
    HOLDER_MAX_BYTES, LINES_MAX, Node, OBSERVERS_KEEP_NOTHING, OBSERVES, observers_message_unread,
    port_words,
};
use crate::owned_cell::{ArmNow, STILL_M_S};
use crate::wire::{ConsoleId, FromNode, LeaseAsk, ToNode, decode_to_node};

impl<P: LeasedPort> Node<P> {
    /// A message `text` from `console` (as the transport authenticated it) at `now`, seconds of
    /// the node's clock; what to send: a refusal (to that console), or the operator's lines (to
    /// every console).
    pub fn receive(&mut self, console: &ConsoleId, text: &str, now: f64) -> Option<FromNode> {
        // A holder silent too long has lost control before its late message counts.
        self.watch(now);
        let refused = |reason: String, motion: Option<u64>| {
            Some(FromNode::Refused { console: console.clone(), reason, motion })
        };
        if text.len() > self.max_bytes(console) {
            // Refused by who sent it and its size alone, unread.
            let reason = if self.lease.holds(console) {
                format!("a message over {} MB is not read", HOLDER_MAX_BYTES >> 20)
            } else {
                observers_message_unread(text.len())
            };
            return refused(reason, None);
        }
        let message = match decode_to_node(text) {
            Ok(m) => m,
            Err(e) => return refused(format!("the node could not read the message: {e}"), None),
        };
        let motion = match &message {
            ToNode::Controller(ToWorker::Request(Request::Motion { id, .. })) => Some(*id),
            _ => None,
        };
        let refuse = |reason: String| refused(reason, motion);
        self.lease.heard(console, now);
        match message {
            ToNode::Heartbeat => None,
            ToNode::Lease(LeaseAsk::Take | LeaseAsk::TakeOver)
                if !self.operators.admits(&console.user) =>
            {
                refuse(format!(
                    "{} may observe only: the node's operators take control",
                    console.user
                ))
            }
            ToNode::Lease(ask) => match self.lease.ask(console, ask, now) {
                Ok(change) => {
                    if change.is_some() {
                        self.lease_changed();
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
            // Anyone may stop the arm (the STOP key is the way; one on the request key counts
            // too); the rest is the holder's.
            ToNode::Controller(ToWorker::Stop { .. }) => {
                self.hurry = true;
                let _ = self.port.stop();
                None
            }
            ToNode::Controller(_) if !self.lease.holds(console) => refuse(OBSERVES.to_owned()),
            ToNode::Controller(ToWorker::Cell(cell)) => {
                let notes = self.merge_cell(&cell);
                (!notes.is_empty()).then(|| FromNode::Refused {
                    console: console.clone(),
                    reason: format!("the node's cell: {}", notes.join("; ")),
                    motion: None,
                })
            }
            ToNode::Controller(m) => self.forward(&m).err().and_then(|e| refuse(port_words(e))),
        }
    }

    /// A console's cell, merged into the node's; what was not taken, in words.
    fn merge_cell(&mut self, asked: &teleassist_core::cell::CellModel) -> Vec<String> {
        let s = self.port.latest();
        let still = s.tool_speed_m_s < STILL_M_S && s.motion == MotionKind::Idle;
        let arm = ArmNow { joints: s.joints, reference: s.joints_reference, still };
        let mut merged = self.cell.merge(asked, &arm);
        if let Some(cell) = merged.cell.take() {
            match self.port.set_cell(cell.clone()) {
                Ok(()) => self.cell.commit(cell),
                Err(e) => merged.notes.push(port_words(e)),
            }
        }
        merged.notes
    }
}
