//! Everything the node sends goes from threads of their own, so that neither the node's loop
//! nor a transport callback ever waits on the network. One thread puts the state (to the
//! consoles and to ROS 2), the memory of space, the cell in force, the operator's lines and the
//! answers to one console, every put dropped rather than waiting for a console that does not
//! read. Another answers questions (the memory, the cell, the round trip), which the
//! queryables' callbacks only hand over: a reply goes as the question asked (Zenoh's reply
//! takes the query's congestion control), so a console that asks and then stops reading holds
//! up that thread alone, never the state. What waits is bounded and dropped when full
//! (counted): the state goes again 20 ms later, and a console that misses the memory or the cell
//! asks again. The memory and the cell are kept as Zenoh bytes, shared by every put and answer,
//! never copied.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc::{SyncSender, sync_channel};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;

use teleassist_core::control::runtime::Snapshot;
use zenoh::Wait as _;
use zenoh::bytes::ZBytes;
use zenoh::pubsub::Publisher;
use zenoh::qos::{CongestionControl, Priority};
use zenoh::query::Query;

use crate::keys::CellKeys;
use crate::ros2_link::Ros2Publisher;

/// Messages waiting to be put at most.
const WAITING: usize = 256;
/// Questions waiting to be answered at most.
const QUESTIONS: usize = 64;

/// What the node asks to be sent.
pub(super) enum Outgoing {
    /// The state (its text) and the snapshot it carries (for ROS 2).
    State(String, Box<Snapshot>),
    /// A put on `key`; at the memory's low priority when `bulk`.
    Put {
        /// Where.
        key: String,
        /// What.
        payload: ZBytes,
        /// The memory and the cell go below the state's priority.
        bulk: bool,
    },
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
struct Shelf {
    memory: Option<ZBytes>,
    cell: Option<ZBytes>,
}

/// The queryables' side: hands a question to the answering thread, never waits.
#[derive(Clone)]
pub(super) struct Questions {
    tx: SyncSender<(Query, Kept)>,
    dropped: Arc<AtomicU64>,
}

impl Questions {
    /// A question to answer; dropped (and counted) when too many wait.
    pub(super) fn ask(&self, query: Query, what: Kept) {
        if self.tx.try_send((query, what)).is_err() {
            self.dropped.fetch_add(1, Ordering::Relaxed);
        }
    }
}

/// The loop's side of the sending threads.
pub(super) struct Outbox {
    tx: SyncSender<Outgoing>,
    questions: Questions,
    shelf: Arc<Mutex<Shelf>>,
    pub(super) dropped: Arc<AtomicU64>,
    thread: Option<JoinHandle<()>>,
}

impl Outbox {
    /// Starts the threads that send on `session` with `state` and `ros2`.
    pub(super) fn start(
        session: zenoh::Session,
        state: Publisher<'static>,
        mut ros2: Ros2Publisher,
        keys: &CellKeys,
    ) -> std::io::Result<Self> {
        let (tx, rx) = sync_channel(WAITING);
        let shelf = Arc::new(Mutex::new(Shelf::default()));
        let dropped = Arc::new(AtomicU64::new(0));
        let thread =
            std::thread::Builder::new().name("teleassist-outbox".to_owned()).spawn(move || {
                for out in rx {
                    match out {
                        Outgoing::State(text, snapshot) => {
                            let _ = ros2.publish(&snapshot);
                            let _ = state.put(text).wait();
                        }
                        Outgoing::Put { key, payload, bulk } => {
                            let priority =
                                if bulk { Priority::Data } else { Priority::InteractiveHigh };
                            let _ = session
                                .put(key, payload)
                                .congestion_control(CongestionControl::Drop)
                                .priority(priority)
                                .wait();
                        }
                        Outgoing::End => return,
                    }
                }
            })?;
        let (qtx, qrx) = sync_channel::<(Query, Kept)>(QUESTIONS);
        let (memory_key, cell_key) = (keys.memory(), keys.cell_in_force());
        let kept = Arc::clone(&shelf);
        // Detached: a reply held up by a console that asked and stopped reading must not hold
        // up the node's end; the thread ends when its queue does.
        drop(std::thread::Builder::new().name("teleassist-answers".to_owned()).spawn(
            move || {
                for (query, what) in qrx {
                    let (key, payload) = {
                        let shelf = kept.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
                        match what {
                            Kept::Memory => (memory_key.clone(), shelf.memory.clone()),
                            Kept::Cell => (cell_key.clone(), shelf.cell.clone()),
                            Kept::Ping => (query.key_expr().to_string(), Some(ZBytes::new())),
                        }
                    };
                    if let Some(payload) = payload {
                        let _ = query.reply(key, payload).wait();
                    }
                }
            },
        )?);
        let questions = Questions { tx: qtx, dropped: Arc::clone(&dropped) };
        Ok(Self { tx, questions, shelf, dropped, thread: Some(thread) })
    }

    /// The queryables' side, for their callbacks.
    pub(super) fn questions(&self) -> Questions {
        self.questions.clone()
    }

    /// Hands `out` over; dropped (and counted) when too much waits.
    pub(super) fn send(&self, out: Outgoing) {
        if self.tx.try_send(out).is_err() {
            self.dropped.fetch_add(1, Ordering::Relaxed);
        }
    }

    /// Keeps the memory's or the cell's text for whoever asks, and puts it for every console.
    pub(super) fn shelve_and_put(&self, what: Kept, key: String, text: String) {
        let payload = ZBytes::from(text);
        {
            let mut shelf = self.shelf.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
            match what {
                Kept::Memory => shelf.memory = Some(payload.clone()),
                Kept::Cell => shelf.cell = Some(payload.clone()),
                Kept::Ping => {}
            }
        }
        self.send(Outgoing::Put { key, payload, bulk: true });
    }
}

impl Drop for Outbox {
    fn drop(&mut self) {
        // What waits goes first (every put is dropped rather than wait: it drains); the thread
        // then ends.
        let _ = self.tx.send(Outgoing::End);
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}
