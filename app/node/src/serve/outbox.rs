//! Everything the node sends goes from a thread of its own, so that neither the node's loop
//! nor a transport callback ever waits on the network: the state (to the consoles and to ROS 2),
//! the memory of space, the cell in force, the operator's lines, the answers to one console,
//! and the answers to questions (the memory, the cell, the round trip), which the queryables'
//! callbacks only hand over. What the loop hands over waits in a bounded queue and is dropped
//! when it is full (counted): the state goes again 20 ms later, and a console that misses the
//! memory or the cell asks again.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;

use teleassist_core::control::runtime::Snapshot;
use zenoh::Wait as _;
use zenoh::pubsub::Publisher;
use zenoh::qos::{CongestionControl, Priority};
use zenoh::query::Query;

use crate::keys::CellKeys;
use crate::ros2_link::Ros2Publisher;

/// Messages waiting to be sent at most.
const WAITING: usize = 256;

/// What the node asks to be sent.
pub(super) enum Outgoing {
    /// The state (its text) and the snapshot it carries (for ROS 2).
    State(String, Box<Snapshot>),
    /// A put on `key`, dropped rather than wait for a console that does not read; at the
    /// memory's low priority when `bulk`.
    Put {
        /// Where.
        key: String,
        /// What.
        text: String,
        /// The memory and the cell go below the state's priority.
        bulk: bool,
    },
    /// A question to answer with what is kept.
    Answer(Query, Kept),
    /// End the thread.
    End,
}

/// What a question asks for.
#[derive(Debug, Clone, Copy)]
pub(super) enum Kept {
    /// The memory of space.
    Memory,
    /// The cell in force.
    Cell,
    /// Nothing: the round trip.
    Ping,
}

/// The texts kept for whoever asks.
#[derive(Default)]
pub(super) struct Shelf {
    pub(super) memory: Option<String>,
    pub(super) cell: Option<String>,
}

/// The loop's side of the sending thread.
pub(super) struct Outbox {
    tx: SyncSender<Outgoing>,
    pub(super) shelf: Arc<Mutex<Shelf>>,
    pub(super) dropped: Arc<AtomicU64>,
    thread: Option<JoinHandle<()>>,
}

impl Outbox {
    /// Starts the thread that sends on `session` with `state` and `ros2`.
    pub(super) fn start(
        session: zenoh::Session,
        state: Publisher<'static>,
        mut ros2: Ros2Publisher,
        keys: &CellKeys,
    ) -> std::io::Result<Self> {
        let (tx, rx): (SyncSender<Outgoing>, Receiver<Outgoing>) = sync_channel(WAITING);
        let shelf = Arc::new(Mutex::new(Shelf::default()));
        let dropped = Arc::new(AtomicU64::new(0));
        let (memory_key, cell_key) = (keys.memory(), keys.cell_in_force());
        let kept = Arc::clone(&shelf);
        let thread =
            std::thread::Builder::new().name("teleassist-outbox".to_owned()).spawn(move || {
                for out in rx {
                    match out {
                        Outgoing::State(text, snapshot) => {
                            let _ = ros2.publish(&snapshot);
                            let _ = state.put(text).wait();
                        }
                        Outgoing::Put { key, text, bulk } => {
                            let priority =
                                if bulk { Priority::Data } else { Priority::InteractiveHigh };
                            let _ = session
                                .put(key, text)
                                .congestion_control(CongestionControl::Drop)
                                .priority(priority)
                                .wait();
                        }
                        Outgoing::Answer(query, what) => {
                            let (key, text) = {
                                let shelf =
                                    kept.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
                                match what {
                                    Kept::Memory => (memory_key.clone(), shelf.memory.clone()),
                                    Kept::Cell => (cell_key.clone(), shelf.cell.clone()),
                                    Kept::Ping => {
                                        (query.key_expr().to_string(), Some(String::new()))
                                    }
                                }
                            };
                            if let Some(text) = text {
                                let _ = query.reply(key, text).wait();
                            }
                        }
                        Outgoing::End => return,
                    }
                }
            })?;
        Ok(Self { tx, shelf, dropped, thread: Some(thread) })
    }

    /// A sender for the queryables' callbacks.
    pub(super) fn sender(&self) -> (SyncSender<Outgoing>, Arc<AtomicU64>) {
        (self.tx.clone(), Arc::clone(&self.dropped))
    }

    /// Hands `out` over; dropped (and counted) when too much waits.
    pub(super) fn send(&self, out: Outgoing) {
        if self.tx.try_send(out).is_err() {
            self.dropped.fetch_add(1, Ordering::Relaxed);
        }
    }

    /// Keeps the memory's or the cell's text for whoever asks.
    pub(super) fn shelve(&self, what: Kept, text: String) {
        let mut shelf = self.shelf.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        match what {
            Kept::Memory => shelf.memory = Some(text),
            Kept::Cell => shelf.cell = Some(text),
            Kept::Ping => {}
        }
    }
}

impl Drop for Outbox {
    fn drop(&mut self) {
        // What waits goes first; the thread then ends.
        let _ = self.tx.send(Outgoing::End);
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}

/// A queryable's callback: hands the question over, never waits.
pub(super) fn answer_later(
    out: &SyncSender<Outgoing>,
    dropped: &AtomicU64,
    query: Query,
    what: Kept,
) {
    if out.try_send(Outgoing::Answer(query, what)).is_err() {
        dropped.fetch_add(1, Ordering::Relaxed);
    }
}
