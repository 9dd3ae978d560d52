//! How a console's message reaches the node's loop, in the transport's callbacks, which never
//! block (a blocked callback stops Zenoh reading every link, STOPs and heartbeats included).
//! A put on a session's STOP key is a STOP, taken at once by the controller's stop handle,
//! whatever it carries and whoever the session is (access control says who may put there). A
//! put on a session's request key is judged by its key and size alone: it marks the holder
//! heard for the controller thread's own watch, then goes into that session's own bounded
//! mailbox (`try_send`): a session that floods fills its own box and loses its own messages, and
//! one that does not hold control may queue a few small messages only — anything larger is
//! refused unread; a user has a few sessions' boxes at most (its newest takes the place of its
//! least used). The node's loop takes the holder's mail first.

use std::collections::HashMap;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};
use std::sync::{Arc, Mutex};
use std::time::Instant;

use teleassist_core::control::runtime::{HolderWatch, StopHandle, holder_token};
use zenoh::sample::Sample;

use crate::keys::{CellKeys, Channel};
use crate::node::{HOLDER_MAX_BYTES, OBSERVER_MAX_BYTES};
use crate::wire::ConsoleId;

/// The most console sessions with a mailbox; past it, a new session's requests are dropped
/// (its STOP still counts).
pub(super) const MAX_SESSIONS: usize = 64;
/// The most sessions of one user with a mailbox at once.
const SESSIONS_PER_USER: usize = 8;
/// Messages one session's mailbox holds.
const MAILBOX_MESSAGES: usize = 256;
/// Bytes waiting in the holder's mailbox at most (two memories of the largest size).
const HOLDER_BUDGET: usize = 2 * HOLDER_MAX_BYTES;
/// Bytes waiting in another session's mailbox at most.
const OBSERVER_BUDGET: usize = 16 * OBSERVER_MAX_BYTES;
/// The largest put on a STOP key that counts as a STOP, bytes.
const STOP_MAX_BYTES: usize = 256;

/// A console's message as the loop takes it from the session's mailbox.
pub(super) enum Mail {
    /// Its text, and when it came.
    Text {
        /// When the callback had it.
        came: Instant,
        /// The payload, copied out of the transport's buffer (so that what waits is what is
        /// counted; UTF-8 checked by the loop).
        bytes: Vec<u8>,
    },
    /// It was larger than its sender may send: refused unread.
    TooLarge {
        /// When it came.
        came: Instant,
        /// Its size.
        bytes: usize,
    },
}

/// A session's mailbox as the loop holds it.
pub(super) struct Mailbox {
    pub(super) console: ConsoleId,
    pub(super) mail: Receiver<Mail>,
    /// Bytes waiting in it (the callback adds, the loop takes away).
    pub(super) waiting: Arc<AtomicUsize>,
    /// When the loop last took mail from it.
    pub(super) last: Instant,
    /// Its session's place in the mailroom went to another session: once empty it is let go.
    pub(super) gone: bool,
}

impl Mailbox {
    /// The next message, if any, its bytes taken off the count.
    pub(super) fn take(&mut self) -> Option<Mail> {
        let mail = match self.mail.try_recv() {
            Ok(mail) => mail,
            Err(std::sync::mpsc::TryRecvError::Empty) => return None,
            Err(std::sync::mpsc::TryRecvError::Disconnected) => {
                self.gone = true;
                return None;
            }
        };
        let bytes = match &mail {
            Mail::Text { bytes, .. } => bytes.len(),
            Mail::TooLarge { .. } => 0,
        };
        self.waiting.fetch_sub(bytes, Ordering::SeqCst);
        Some(mail)
    }
}

/// The callback's side of a mailbox.
struct Slot {
    tx: SyncSender<Mail>,
    waiting: Arc<AtomicUsize>,
    /// When it last had a message: a user's least used gives way to its newest.
    used: Instant,
}

impl Slot {
    /// Whether the loop has let its box go: only this side holds the count now.
    fn waiting_on_nobody(&self) -> bool {
        Arc::strong_count(&self.waiting) == 1
    }
}

/// What the callbacks share with the loop.
pub(super) struct Mailroom {
    keys: CellKeys,
    slots: Mutex<HashMap<ConsoleId, Slot>>,
    /// New mailboxes, for the loop to take.
    new_boxes: SyncSender<Mailbox>,
    /// STOPs taken, for the loop to log and hear.
    stops_taken: SyncSender<(ConsoleId, Instant)>,
    /// Rung (without waiting) whenever mail comes.
    doorbell: SyncSender<()>,
    /// The holder's token (0: nobody), as the loop last set it.
    pub(super) holder: AtomicU64,
    watch: HolderWatch,
    stops: StopHandle,
    /// Messages dropped: a full mailbox, too many sessions, a key that is no console's.
    pub(super) dropped: AtomicU64,
}

/// The loop's side of the mailroom.
pub(super) struct Delivery {
    pub(super) new_boxes: Receiver<Mailbox>,
    pub(super) stops_taken: Receiver<(ConsoleId, Instant)>,
    pub(super) doorbell: Receiver<()>,
}

impl Mailroom {
    /// The mailroom of `keys`' cell, taking STOPs with `stops` and marking the holder heard in
    /// `watch`.
    pub(super) fn new(keys: CellKeys, stops: StopHandle, watch: HolderWatch) -> (Self, Delivery) {
        let (new_boxes, new_rx) = sync_channel(MAX_SESSIONS);
        let (stops_taken, stops_rx) = sync_channel(1024);
        let (doorbell, bell_rx) = sync_channel(1);
        let room = Self {
            keys,
            slots: Mutex::new(HashMap::new()),
            new_boxes,
            stops_taken,
            doorbell,
            holder: AtomicU64::new(0),
            watch,
            stops,
            dropped: AtomicU64::new(0),
        };
        (room, Delivery { new_boxes: new_rx, stops_taken: stops_rx, doorbell: bell_rx })
    }

    fn drop_one(&self) {
        self.dropped.fetch_add(1, Ordering::Relaxed);
    }

    /// A put on a STOP key: taken at once.
    pub(super) fn stop(&self, sample: &Sample) {
        let came = Instant::now();
        let Some((console, Channel::Stop)) = self.keys.console_of(sample.key_expr().as_str())
        else {
            return self.drop_one();
        };
        if sample.payload().len() > STOP_MAX_BYTES {
            return self.drop_one();
        }
        self.stops.stop();
        self.watch.heard(holder_token(&console.path()));
        let _ = self.stops_taken.try_send((console, came));
        let _ = self.doorbell.try_send(());
    }

    /// A put on a request key: into its session's mailbox, or dropped.
    pub(super) fn request(&self, sample: Sample) {
        let came = Instant::now();
        let Some((console, Channel::Request)) = self.keys.console_of(sample.key_expr().as_str())
        else {
            return self.drop_one();
        };
        let token = holder_token(&console.path());
        // Proof of life as soon as a word of the holder comes, before any loop reads it.
        self.watch.heard(token);
        let holder = self.holder.load(Ordering::SeqCst) == token;
        let bytes = sample.payload().len();
        let (limit, budget) = if holder {
            (HOLDER_MAX_BYTES, HOLDER_BUDGET)
        } else {
            (OBSERVER_MAX_BYTES, OBSERVER_BUDGET)
        };

        let counted = if bytes > limit { 0 } else { bytes };
        let mut slots = self.slots.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        // A box the loop let go of (its session silent for long) is made anew.
        if slots.get(&console).is_some_and(Slot::waiting_on_nobody) {
            slots.remove(&console);
        }
        if !slots.contains_key(&console) {
            if slots.len() >= MAX_SESSIONS {
                // The boxes the loop has let go of make room.
                slots.retain(|_, slot| !slot.waiting_on_nobody());
            }
            // One user's sessions are few: its newest takes the place of its oldest (never the
            // holder's), so that no user can fill the room with session names.
            let holder = self.holder.load(Ordering::SeqCst);
            let own: Vec<(Instant, ConsoleId)> = slots
                .iter()
                .filter(|(c, _)| c.user == console.user && holder_token(&c.path()) != holder)
                .map(|(c, slot)| (slot.used, c.clone()))
                .collect();
            if own.len() >= SESSIONS_PER_USER
                && let Some((_, oldest)) = own.into_iter().min_by_key(|(used, _)| *used)
            {
                slots.remove(&oldest);
            }
            if slots.len() >= MAX_SESSIONS {
                return self.drop_one();
            }
            let (tx, rx) = sync_channel(MAILBOX_MESSAGES);
            let waiting = Arc::new(AtomicUsize::new(0));
            let mailbox = Mailbox {
                console: console.clone(),
                mail: rx,
                waiting: Arc::clone(&waiting),
                last: came,
                gone: false,
            };
            if self.new_boxes.try_send(mailbox).is_err() {
                return self.drop_one();
            }
            slots.insert(console.clone(), Slot { tx, waiting, used: came });
        }
        let Some(slot) = slots.get_mut(&console) else { return self.drop_one() };
        slot.used = came;
        if slot.waiting.load(Ordering::SeqCst) + counted > budget {
            return self.drop_one();
        }
        // Copied only once it has room: a refused message is never copied.
        let mail = if bytes > limit {
            Mail::TooLarge { came, bytes }
        } else {
            Mail::Text { came, bytes: sample.payload().to_bytes().into_owned() }
        };
        drop(sample);
        slot.waiting.fetch_add(counted, Ordering::SeqCst);
        if slot.tx.try_send(mail).is_err() {
            slot.waiting.fetch_sub(counted, Ordering::SeqCst);
            self.drop_one();
        }
        drop(slots);
        let _ = self.doorbell.try_send(());
    }
}
