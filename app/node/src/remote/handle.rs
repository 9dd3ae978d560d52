//! What the console does with the link itself ([`RemoteLink`]): its status, the lease, the
//! memory and the lines to send and received, the node's cell, the refusals, and waiting for
//! the link.

use std::time::{Duration, Instant};

use teleassist_core::control::runtime::PortError;

use super::{KEPT, LinkStatus, NODE_SILENT_SECS, RemoteLink};
use crate::wire::{ConsoleId, LeaseAsk, ToNode};

impl RemoteLink {
    /// The link as it stands.
    #[must_use]
    pub fn status(&self) -> LinkStatus {
        self.shared.mark_alive();
        let inbox = self.shared.inbox();
        let age = inbox.heard.map(|t| t.elapsed().as_secs_f64());
        LinkStatus {
            me: self.shared.me.clone(),
            connected: age.is_some_and(|a| a < NODE_SILENT_SECS),
            round_trip_secs: inbox.round_trip.map(|d| d.as_secs_f64()),
            state_age_secs: age,
            lease: inbox.lease.clone(),
            states: inbox.states,
            events_missed: inbox.events_missed,
            memory_version: inbox.node_memory_version,
            cell_version: inbox.node_cell_version,
            insecure: inbox.insecure,
            bytes_received: inbox.bytes,
            other_arm: inbox.other_arm(),
            refused: inbox.refusal(),
        }
    }

    /// Asks the node for control (`Take`), gives it back, or takes it over.
    ///
    /// # Errors
    /// [`PortError::Disconnected`] when the message cannot leave.
    pub fn ask(&self, ask: LeaseAsk) -> Result<(), PortError> {
        self.shared.put_urgent(&ToNode::Lease(ask))
    }

    /// Sends the operator's memory of space (a memory file's JSON) for the node to keep; never
    /// blocks (a newer memory replaces one not yet sent).
    pub fn send_memory(&self, json: String) {
        self.shared.outbox().memory = Some(json);
        self.shared.outbox_ready.notify_all();
    }

    /// Sends lines the operator's console printed, for the observers; never blocks.
    pub fn send_lines(&self, lines: Vec<String>) {
        let mut out = self.shared.outbox();
        if out.lines.len() < KEPT {
            out.lines.push_back(lines);
        }
        drop(out);
        self.shared.outbox_ready.notify_all();
    }

    /// Waits up to `timeout` until the memory and the lines have left; whether they did.
    #[must_use]
    pub fn flush(&self, timeout: Duration) -> bool {
        let start = Instant::now();
        let mut out = self.shared.outbox();
        while out.sending || out.memory.is_some() || !out.lines.is_empty() {
            // Waiting here is the console's loop waiting: it is alive.
            self.shared.mark_alive();
            let left = timeout.saturating_sub(start.elapsed());
            if left.is_zero() {
                return false;
            }
            out = self
                .shared
                .outbox_ready
                .wait_timeout(out, left.min(Duration::from_millis(10)))
                .map_or_else(|e| e.into_inner().0, |(g, _)| g);
        }
        true
    }

    /// The memory of space the node keeps, once fetched, and its number.
    #[must_use]
    pub fn memory(&self) -> Option<(u64, String)> {
        self.shared.inbox().memory.clone()
    }

    /// The node's cell in force, once fetched, and its number.
    #[must_use]
    pub fn node_cell(&self) -> Option<(u64, teleassist_core::cell::CellModel)> {
        self.shared.inbox().cell.clone()
    }

    /// The refusals the node sent this console since the last call, in words.
    #[must_use]
    pub fn refusals(&self) -> Vec<String> {
        self.shared.inbox().refusals.drain(..).collect()
    }

    /// The operator's lines relayed since the last call, with whose console.
    #[must_use]
    pub fn lines(&self) -> Vec<(ConsoleId, Vec<String>)> {
        self.shared.inbox().lines.drain(..).collect()
    }

    /// Waits up to `timeout` until `ready` holds of the link's status; whether it did.
    pub fn wait_for(&self, timeout: Duration, ready: impl Fn(&LinkStatus) -> bool) -> bool {
        let start = Instant::now();
        loop {
            if ready(&self.status()) {
                return true;
            }
            if start.elapsed() >= timeout {
                return false;
            }
            std::thread::sleep(Duration::from_millis(5));
        }
    }
}
