//! The controller node on the network (`teleassist serve`): the controller in its real-time
//! thread, the node's rules ([`Node`]) over it, and a Zenoh session. The transport's callbacks
//! never block: a STOP is taken in its callback, every other message goes into its session's
//! own bounded mailbox (`serve/mailroom`). One loop, outside the controller's tick, takes the
//! mail (the holder's first), watches the operator's silence at least every [`WATCH_SECS`]
//! (and the controller thread watches it too, on its own), and hands the state every
//! [`STATE_PERIOD_SECS`] (50 Hz), the memory of space and the cell when they change, the
//! operator's lines and the refusals to a thread that sends them (`serve/outbox`); questions
//! are answered from there too. The arm's joints go to ROS 2 alongside ([`crate::ros2_link`]).
//! What happens to the lease is written to the log with the controller's clock, so that a test
//! can set it beside the trace.

use std::collections::BTreeMap;
use std::io::Write;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, RecvTimeoutError, SyncSender};
use std::time::{Duration, Instant};

use teleassist_core::control::runtime::{
    ControllerPort, ControllerThread, TraceSample, holder_token,
};
use zenoh::Wait as _;
use zenoh::pubsub::Subscriber;
use zenoh::qos::{CongestionControl, Priority};
use zenoh::query::Queryable;

mod mailroom;
mod memory_check;
mod options;
mod outbox;
mod receive;

use crate::keys::{CellKeys, Channel};
use crate::link::{self, Role};
use crate::owned_cell::NodeCell;
use crate::ros2_link::Ros2Publisher;
use crate::wire::{ConsoleId, FromNode, LeaseState, encode_from_node};
use crate::{LeaseChange, Node};
use mailroom::{Delivery, Mailbox, Mailroom};
use memory_check::{MemoryJob, memory_checker};
use options::zenoh_error;
pub use options::{Ended, ServeError, ServeOptions};
use outbox::{Kept, Outbox, Outgoing};

/// How often the state is put, seconds (50 Hz).
pub const STATE_PERIOD_SECS: f64 = 0.02;
/// The longest the loop sleeps between two looks at the lease, seconds.
pub const WATCH_SECS: f64 = 0.002;
/// How soon after a stop or a request the state goes, seconds: the controller's execution
/// period (it takes them at its next tick) and a millisecond.
pub const HURRY_SECS: f64 = 0.006;
/// Messages the loop takes from the holder's mailbox in one round, and from each other's.
const HOLDER_ROUND: usize = 256;
const OTHER_ROUND: usize = 16;
/// A session not heard for this long has its mailbox let go, seconds.
const FORGET_SECS: f64 = 30.0;

/// Serves `thread` (the controller in its real-time loop, guarding `cell` from its first tick)
/// until `running` turns false; writes what happens to `log` and the trace samples to `trace`.
///
/// # Errors
/// [`ServeError`] when the session cannot be opened, or would listen beyond this machine
/// unauthenticated without `insecure` (nothing has moved the arm then); a failure once serving
/// comes back in [`Ended`], the arm stopped first.
pub fn serve(
    thread: ControllerThread,
    cell: NodeCell,
    options: &ServeOptions,
    running: &AtomicBool,
    log: &mut dyn Write,
    trace: &mut dyn FnMut(&[TraceSample]),
) -> Result<Ended, ServeError> {
    let config =
        link::session_config(Role::Node, options.zenoh_config.as_deref(), &options.listen)?;
    let exposure = link::exposure(&config, options.insecure)?;
    if let Some(warning) = exposure.warning() {
        writeln!(log, "{warning}")?;
    }
    let mut served = Served::open(thread, cell, options, config, exposure.insecure())?;
    // From here on nothing ends the loop but `running`: a log that cannot be written (stderr
    // gone, say) is not a reason to stop guarding the arm.
    let _ = writeln!(
        log,
        "node {} serving cell {} on {} (cell {}, {} obstacles)",
        served.session.zid(),
        options.keys.cell(),
        exposure.endpoints().join(", "),
        served.node.cell().version(),
        served.node.cell().in_force().obstacles.len()
    );
    let _ = log.flush();
    let start = Instant::now();
    let mut next_state = 0.0;
    let mut last_came = 0.0_f64;
    let mut failure = None;
    while running.load(Ordering::Relaxed) {
        let now = start.elapsed().as_secs_f64();
        let wait = (next_state - now).clamp(0.0, WATCH_SECS);
        if let Err(RecvTimeoutError::Disconnected) =
            served.delivery.doorbell.recv_timeout(Duration::from_secs_f64(wait))
        {
            // The session's callbacks are gone: nothing can reach the node any more.
            failure = Some(ServeError::Zenoh("the consoles' callbacks ended".to_owned()));
            break;
        }
        let now = start.elapsed().as_secs_f64();
        // The silence first, so that a lost lease is logged even when another console's
        // message comes at the moment it is lost (the node would find it lost then too).
        served.watch(now, log);
        // When each came, not when the loop got to it: a late loop does not prolong a lease;
        // in order, so that two consoles' messages never read as the clock going back.
        let mut dated = |came: Instant| {
            let t = came.saturating_duration_since(start).as_secs_f64().max(last_came).min(now);
            last_came = t;
            t
        };
        served.take_stops(&mut dated);
        served.deliver(&mut dated);
        if served.node.take_hurry() {
            // The state that shows a stop or a request taken goes as soon as the controller
            // has had a tick for it, not at the next period.
            next_state = next_state.min(now + HURRY_SECS);
        }
        served.watch(now, log);
        served.take_checked_memories();
        served.put_memory_and_cell();
        if now >= next_state {
            next_state = now + STATE_PERIOD_SECS;
            served.put_state();
            trace(&served.node.port().drain_trace());
        }
    }
    // The arm first, before anything is let go of.
    let _ = served.node.port().stop();
    let why = failure.as_ref().map_or_else(String::new, |e| format!(" ({e})"));
    let _ = writeln!(log, "node stopping{why}: {} messages dropped in all", served.dropped());
    Ok(Ended { thread: served.into_thread(), failure })
}

/// The node and what it declared.
struct Served {
    session: zenoh::Session,
    keys: CellKeys,
    node: Node<ControllerThread>,
    room: std::sync::Arc<Mailroom>,
    delivery: Delivery,
    boxes: Vec<Mailbox>,
    /// Large memories to read apart, and what came of it.
    memory_check: SyncSender<MemoryJob>,
    memory_checked: Receiver<(ConsoleId, u64, Result<String, String>)>,
    outbox: Outbox,
    memory_put: Option<u64>,
    cell_put: u64,
    /// The lease as last logged.
    lease: LeaseState,
    /// When each console was last heard, on the controller's clock.
    heard: BTreeMap<ConsoleId, f64>,
    _subscribers: [Subscriber<()>; 2],
    _answers: [Queryable<()>; 3],
}

impl Served {
    fn open(
        thread: ControllerThread,
        cell: NodeCell,
        options: &ServeOptions,
        config: zenoh::Config,
        insecure: bool,
    ) -> Result<Self, ServeError> {
        let keys = options.keys.clone();
        let session = link::open_with(Role::Node, config, &options.listen)?;
        let run = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(1, |d| u64::try_from(d.as_nanos()).unwrap_or(u64::MAX));
        let watch = thread.holder_watch();
        let stops = thread.stop_handle();
        let mut node = Node::new(thread, cell)
            .with_run(run)
            .with_operators(options.operators.clone())
            .with_watch(watch.clone())
            .insecure(insecure);
        if let Some(json) = &options.memory_json {
            node = node.with_memory(json.clone());
        }
        let (room, delivery) = Mailroom::new(keys.clone(), stops, watch);
        let room = std::sync::Arc::new(room);
        let subscribe = |channel: Channel, room: std::sync::Arc<Mailroom>| {
            session
                .declare_subscriber(keys.every_console(channel))
                .callback(move |sample| match channel {
                    Channel::Stop => room.stop(&sample),
                    Channel::Request => room.request(sample),
                })
                .wait()
                .map_err(zenoh_error)
        };
        let subscribers = [
            subscribe(Channel::Stop, std::sync::Arc::clone(&room))?,
            subscribe(Channel::Request, std::sync::Arc::clone(&room))?,
        ];
        let state = session
            .declare_publisher(keys.state())
            .congestion_control(CongestionControl::Drop)
            .priority(Priority::InteractiveHigh)
            .wait()
            .map_err(zenoh_error)?;
        let ros_name = format!("teleassist_{}", keys.cell().replace('-', "_"));
        let ros2 = Ros2Publisher::declare(
            &session,
            options.ros_domain,
            &ros_name,
            &options.urdf,
            options.joint_names.clone(),
        )
        .map_err(zenoh_error)?;
        let outbox = Outbox::start(session.clone(), state, ros2, &keys)
            .map_err(|e| ServeError::Zenoh(format!("the sending thread: {e}")))?;
        let answer = |key: String, what: Kept| {
            let questions = outbox.questions();
            session
                .declare_queryable(key)
                .callback(move |query| questions.ask(query, what))
                .wait()
                .map_err(zenoh_error)
        };
        let answers = [
            answer(keys.memory(), Kept::Memory)?,
            answer(keys.cell_in_force(), Kept::Cell)?,
            answer(keys.ping(), Kept::Ping)?,
        ];
        let (memory_check, memory_checked) = memory_checker()?;
        let mut served = Self {
            memory_check,
            memory_checked,
            session,
            keys,
            node,
            room,
            delivery,
            boxes: Vec::new(),
            outbox,
            memory_put: None,
            cell_put: 0,
            lease: LeaseState::default(),
            heard: BTreeMap::new(),
            _subscribers: subscribers,
            _answers: answers,
        };
        served.put_memory_and_cell();
        Ok(served)
    }

    fn into_thread(self) -> ControllerThread {
        let Self { node, .. } = self;
        node.into_port()
    }

    fn dropped(&self) -> u64 {
        self.room.dropped.load(Ordering::Relaxed) + self.outbox.dropped.load(Ordering::Relaxed)
    }

    /// The STOPs the callbacks took: the node hears their consoles.
    fn take_stops(&mut self, dated: &mut impl FnMut(Instant) -> f64) {
        while let Ok((console, came)) = self.delivery.stops_taken.try_recv() {
            self.note_heard(&console, came);
            let came = dated(came);
            self.node.stopped_by(&console, came);
        }
    }

    /// The mail: new mailboxes taken in, the holder's read first, then a round of everyone
    /// else's; a box silent for long let go.
    fn deliver(&mut self, dated: &mut impl FnMut(Instant) -> f64) {
        while let Ok(mailbox) = self.delivery.new_boxes.try_recv() {
            self.boxes.push(mailbox);
        }
        let holder = self.node.lease().state().holder;
        let mut order: Vec<usize> = (0..self.boxes.len()).collect();
        order.sort_by_key(|i| Some(&self.boxes[*i].console) != holder.as_ref());
        for i in order {
            let round = if Some(&self.boxes[i].console) == holder.as_ref() {
                HOLDER_ROUND
            } else {
                OTHER_ROUND
            };
            for _ in 0..round {
                let Some(mail) = self.boxes[i].take() else { break };
                self.boxes[i].last = Instant::now();
                let console = self.boxes[i].console.clone();
                self.receive(&console, mail, dated);
            }
        }
        self.boxes.retain(|b| !b.gone && b.last.elapsed().as_secs_f64() < FORGET_SECS);
        // When each was last heard, kept for the sessions the node still reads (a STOP from a
        // new session name every time grows nothing).
        let holder = self.node.lease().state().holder;
        let read: std::collections::HashSet<&ConsoleId> =
            self.boxes.iter().map(|b| &b.console).collect();
        self.heard.retain(|c, _| Some(c) == holder.as_ref() || read.contains(c));
        self.sync_holder();
    }

    /// The callbacks' idea of the holder, after the lease moved.
    fn sync_holder(&self) {
        let token = self.node.lease().state().holder.map_or(0, |h| holder_token(&h.path()));
        self.room.holder.store(token, Ordering::SeqCst);
    }

    /// `console` heard at `came`, as the transport's callback dated it, noted on the
    /// controller's clock for the log beside the trace.
    pub(super) fn note_heard(&mut self, console: &ConsoleId, came: Instant) {
        let controller_secs = self.node.port().latest().time_secs - came.elapsed().as_secs_f64();
        self.heard.insert(console.clone(), controller_secs);
    }

    /// The operator's silence, and the lease's changes to the log (as best it can be written).
    fn watch(&mut self, now: f64, log: &mut dyn Write) {
        let _ = self.node.watch(now);
        // Every lease lost, here or as a message was read.
        for (lost, asked_secs) in self.node.take_lost() {
            let LeaseChange::Lost(who) = lost else { continue };
            let last = self.heard.get(&who).copied().unwrap_or(f64::NAN);
            let _ = writeln!(
                log,
                "lease lost: {who} silent since {last:.3} s; protective stop asked at {asked_secs:.3} s (controller clock)"
            );
        }
        let lease = self.node.lease().state();
        if lease != self.lease {
            let holder =
                lease.holder.as_ref().map_or_else(|| "nobody".to_owned(), ToString::to_string);
            let _ = writeln!(log, "lease: {holder} holds control (change {})", lease.generation);
            let _ = log.flush();
            self.lease = lease;
            self.sync_holder();
        }
    }

    /// The memory of space when the operator sent a new one, and the cell when it changed:
    /// put for every console, and kept for whoever asks.
    fn put_memory_and_cell(&mut self) {
        let version = self.node.memory().map(|(v, _)| v);
        if version != self.memory_put {
            self.memory_put = version;
            if let Some(text) = self.node.memory_message().map(|m| encode_from_node(&m)) {
                self.outbox.shelve_and_put(Kept::Memory, self.keys.memory(), text);
            }
        }
        let cell = self.node.cell().version();
        if cell != self.cell_put {
            self.cell_put = cell;
            let text = encode_from_node(&self.node.cell_message());
            self.outbox.shelve_and_put(Kept::Cell, self.keys.cell_in_force(), text);
        }
    }

    /// The state, to the consoles and to ROS 2.
    fn put_state(&mut self) {
        let message = self.node.state();
        if let FromNode::State { snapshot, .. } = &message {
            self.outbox.send(Outgoing::State(encode_from_node(&message), Box::new(*snapshot)));
        }
    }
}
