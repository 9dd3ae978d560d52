//! The controller node on the network (`teleassist serve`): the controller in its real-time
//! thread, the node's rules ([`Node`]) over it, and a Zenoh session. One loop, outside the
//! controller's tick, reads every console's messages as they come (the sender is the key they
//! were put on), watches the operator's silence at least every [`WATCH_SECS`], and puts the
//! state every [`STATE_PERIOD_SECS`] (50 Hz), the memory of space when it changes and the
//! operator's lines as they come; the memory is also answered to whoever asks (a console that
//! joins or rejoins). The arm's joints go to ROS 2 alongside ([`crate::ros2_link`]). What
//! happens to the lease is written to the log with the controller's clock, so that a test can
//! set it beside the trace.

use std::collections::BTreeMap;
use std::io::Write;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, RecvTimeoutError, SyncSender, sync_channel};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use teleassist_core::control::runtime::{ControllerPort, ControllerThread, TraceSample};
use zenoh::Wait as _;
use zenoh::pubsub::{Publisher, Subscriber};
use zenoh::qos::{CongestionControl, Priority};
use zenoh::query::Queryable;
use zenoh::sample::Sample;

mod arrivals;

use crate::keys::CellKeys;
use crate::link::{self, LinkError, Role};
use crate::ros2_link::Ros2Publisher;
use crate::wire::{ConsoleId, FromNode, LeaseState, encode_from_node};
use crate::{LeaseChange, Node};
use arrivals::{Arrival, MemoryJob, is_stop, memory_checker};

/// How often the state is put, seconds (50 Hz).
pub const STATE_PERIOD_SECS: f64 = 0.02;
/// The longest the loop sleeps between two looks at the lease, seconds.
pub const WATCH_SECS: f64 = 0.002;
/// How soon after a stop or a request the state goes, seconds: the controller's execution
/// period (it takes them at its next tick) and a millisecond.
pub const HURRY_SECS: f64 = 0.006;
/// How many consoles' messages wait for the loop at most.
const REQUESTS_KEPT: usize = 1024;

/// What the node serves.
#[derive(Debug, Clone)]
pub struct ServeOptions {
    /// The cell's keys.
    pub keys: CellKeys,
    /// Endpoints to listen on.
    pub listen: Vec<String>,
    /// Zenoh's own configuration file (security).
    pub zenoh_config: Option<std::path::PathBuf>,
    /// The memory of space to start with (a memory file's JSON, checked).
    pub memory_json: Option<String>,
    /// The URDF to publish on `robot_description`.
    pub urdf: String,
    /// The ROS 2 domain.
    pub ros_domain: u32,
}

/// Why the node stopped serving.
#[derive(Debug, thiserror::Error)]
pub enum ServeError {
    /// The session could not be opened.
    #[error(transparent)]
    Link(#[from] LinkError),
    /// Zenoh refused to declare something.
    #[error("the node's session: {0}")]
    Zenoh(String),
    /// The log could not be written.
    #[error("the log: {0}")]
    Log(#[from] std::io::Error),
}

fn zenoh_error(e: impl std::fmt::Display) -> ServeError {
    ServeError::Zenoh(e.to_string())
}

/// Serves `thread` (the controller in its real-time loop) until `running` turns false;
/// writes what happens to `log` and the trace samples to `trace`.
///
/// # Errors
/// [`ServeError`] when the session cannot be opened or used.
pub fn serve(
    thread: ControllerThread,
    options: &ServeOptions,
    running: &AtomicBool,
    log: &mut dyn Write,
    trace: &mut dyn FnMut(&[TraceSample]),
) -> Result<(), ServeError> {
    let mut served = Served::open(thread, options)?;
    writeln!(
        log,
        "node {} serving cell {} on {}",
        served.session.zid(),
        options.keys.cell(),
        if options.listen.is_empty() {
            "the endpoints of its Zenoh configuration".to_owned()
        } else {
            options.listen.join(", ")
        }
    )?;
    log.flush()?;
    let start = Instant::now();
    let mut next_state = 0.0;
    let mut last_came = 0.0_f64;
    while running.load(Ordering::Relaxed) {
        let now = start.elapsed().as_secs_f64();
        let wait = (next_state - now).clamp(0.0, WATCH_SECS);
        let sample = match served.requests.recv_timeout(Duration::from_secs_f64(wait)) {
            Ok(s) => Some(s),
            Err(RecvTimeoutError::Timeout) => None,
            Err(RecvTimeoutError::Disconnected) => {
                return Err(ServeError::Zenoh("the subscription to the consoles ended".to_owned()));
            }
        };
        let now = start.elapsed().as_secs_f64();
        // The silence first, so that a lost lease is logged even when another console's
        // message comes at the moment it is lost (the node would find it lost then too).
        served.watch(now, log)?;
        if let Some(Arrival { came, sample, stop_taken }) = sample {
            // When it came, not when the loop got to it: a late loop does not prolong a lease.
            // Kept in order, so that two consoles' messages never read as the clock going back.
            let came = came.saturating_duration_since(start).as_secs_f64().max(last_came).min(now);
            last_came = came;
            served.receive(&sample, came, now, stop_taken)?;
            if served.node.take_hurry() {
                // The state that shows a stop or a request taken goes as soon as the
                // controller has had a tick for it, not at the next period.
                next_state = next_state.min(now + HURRY_SECS);
            }
        }
        served.watch(now, log)?;
        served.take_checked_memories()?;
        served.put_memory()?;
        if now >= next_state {
            next_state = now + STATE_PERIOD_SECS;
            served.put_state()?;
            trace(&served.node.port().drain_trace());
        }
    }
    writeln!(log, "node stopped")?;
    Ok(())
}

/// The node and what it declared.
struct Served {
    session: zenoh::Session,
    keys: CellKeys,
    node: Node<ControllerThread>,
    /// Every console's messages, with when each came.
    requests: Receiver<Arrival>,
    /// Large memories to read apart, and what came of it.
    memory_check: SyncSender<MemoryJob>,
    memory_checked: Receiver<(ConsoleId, u64, Result<String, String>)>,
    _subscriber: Subscriber<()>,
    state: Publisher<'static>,
    ros2: Ros2Publisher,
    /// The memory as last put, for whoever asks, and its number.
    kept: Arc<Mutex<Option<String>>>,
    memory_put: Option<u64>,
    /// The lease as last logged.
    lease: LeaseState,
    /// When each console was last heard, on the controller's clock.
    heard: BTreeMap<ConsoleId, f64>,
    _answers: [Queryable<()>; 2],
}

impl Served {
    fn open(thread: ControllerThread, options: &ServeOptions) -> Result<Self, ServeError> {
        let keys = options.keys.clone();
        let session = link::open(Role::Node, options.zenoh_config.as_deref(), &options.listen)?;
        let run = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(1, |d| u64::try_from(d.as_nanos()).unwrap_or(u64::MAX));
        let mut node = Node::new(thread).with_run(run);
        if let Some(json) = &options.memory_json {
            node = node.with_memory(json.clone());
        }
        // A STOP is taken here, as it comes, never behind the loop; the loop hears of it after.
        // Bounded: a loop that falls far behind holds the consoles back (down to their
        // publishers) rather than dropping a message.
        let (came, requests) = sync_channel(REQUESTS_KEPT);
        let stops = node.port().stop_handle();
        let subscriber = session
            .declare_subscriber(keys.requests())
            .callback(move |sample| {
                let at = Instant::now();
                let stop_taken = is_stop(&sample);
                if stop_taken {
                    stops.stop();
                }
                let _ = came.send(Arrival { came: at, sample, stop_taken });
            })
            .wait()
            .map_err(zenoh_error)?;
        let state = session
            .declare_publisher(keys.state())
            .congestion_control(CongestionControl::Drop)
            .priority(Priority::InteractiveHigh)
            .wait()
            .map_err(zenoh_error)?;
        let kept = Arc::new(Mutex::new(node.memory_message().map(|m| encode_from_node(&m))));
        let memory_answers = {
            let kept = Arc::clone(&kept);
            let key = keys.memory();
            session
                .declare_queryable(keys.memory())
                .callback(move |query| {
                    let text = kept.lock().ok().and_then(|k| k.clone());
                    if let Some(text) = text {
                        let _ = query.reply(key.as_str(), text).wait();
                    }
                })
                .wait()
                .map_err(zenoh_error)?
        };
        let ping = session
            .declare_queryable(keys.ping())
            .callback(|query| {
                let _ = query.reply(query.key_expr().clone(), "").wait();
            })
            .wait()
            .map_err(zenoh_error)?;
        let ros_name = format!("teleassist_{}", keys.cell().replace('-', "_"));
        let ros2 = Ros2Publisher::declare(&session, options.ros_domain, &ros_name, &options.urdf)
            .map_err(zenoh_error)?;
        let memory_put = node.memory().map(|(v, _)| v);
        let (memory_check, memory_checked) = memory_checker()?;
        Ok(Self {
            memory_check,
            memory_checked,
            session,
            keys,
            node,
            requests,
            _subscriber: subscriber,
            state,
            ros2,
            kept,
            memory_put,
            lease: LeaseState::default(),
            heard: BTreeMap::new(),
            _answers: [memory_answers, ping],
        })
    }

    /// A console's message that came at `came` (now is `now`): the sender is the key it came
    /// on.
    fn receive(
        &mut self,
        sample: &Sample,
        came: f64,
        now: f64,
        stop_taken: bool,
    ) -> Result<(), ServeError> {
        let Some(console) = self.keys.console_of(sample.key_expr().as_str()) else {
            return Ok(());
        };
        // On the controller's clock, for the log beside the trace.
        let controller_secs = self.node.port().latest().time_secs - (now - came);
        self.heard.insert(console.clone(), controller_secs);
        if stop_taken {
            self.node.stopped_by(&console, came);
            return Ok(());
        }
        let text = sample.payload().try_to_string().unwrap_or_default();
        if text.starts_with("{\"Memory\"") {
            // Every memory is read apart, in order, so that the loop goes on watching
            // meanwhile; only the holder's, and only while it holds control.
            self.node.heard_from(&console, came);
            let generation = self.node.lease().state().generation;
            let refusal = if !self.node.lease().holds(&console) {
                Some(crate::node::OBSERVERS_KEEP_NOTHING)
            } else if self
                .memory_check
                .try_send((console.clone(), generation, text.into_owned()))
                .is_err()
            {
                Some("the node is still reading the memories sent before: send it again")
            } else {
                None
            };
            if let Some(reason) = refusal {
                let refused = FromNode::Refused {
                    console: console.clone(),
                    reason: reason.to_owned(),
                    motion: None,
                };
                self.put_reply(&console, &refused)?;
            }
            return Ok(());
        }
        match self.node.receive(&console, &text, came) {
            Some(refused @ FromNode::Refused { .. }) => self.put_reply(&console, &refused),
            Some(lines @ FromNode::Lines { .. }) => self
                .session
                .put(self.keys.lines(), encode_from_node(&lines))
                .wait()
                .map_err(zenoh_error),
            _ => Ok(()),
        }
    }

    /// The memories read apart: kept if their console held control when it sent them and holds
    /// it still.
    fn take_checked_memories(&mut self) -> Result<(), ServeError> {
        while let Ok((console, generation, checked)) = self.memory_checked.try_recv() {
            let refused = match checked {
                Ok(json) => self.node.keep_checked_memory(&console, generation, json),
                Err(reason) => {
                    Some(FromNode::Refused { console: console.clone(), reason, motion: None })
                }
            };
            if let Some(refused) = refused {
                self.put_reply(&console, &refused)?;
            }
        }
        Ok(())
    }

    /// An answer to one console: above the memory's priority, dropped rather than wait for a
    /// console that does not read.
    fn put_reply(&self, console: &ConsoleId, reply: &FromNode) -> Result<(), ServeError> {
        self.session
            .put(self.keys.reply(console), encode_from_node(reply))
            .priority(Priority::InteractiveHigh)
            .wait()
            .map_err(zenoh_error)
    }

    /// The operator's silence, and the lease's changes to the log.
    fn watch(&mut self, now: f64, log: &mut dyn Write) -> Result<(), ServeError> {
        if let Some(LeaseChange::Lost(who)) = self.node.watch(now) {
            let s = self.node.port().latest();
            let last = self.heard.get(&who).copied().unwrap_or(f64::NAN);
            writeln!(
                log,
                "lease lost: {who} silent since {last:.3} s; protective stop asked at {:.3} s (controller clock)",
                s.time_secs
            )?;
        }
        let lease = self.node.lease().state();
        if lease != self.lease {
            let holder =
                lease.holder.as_ref().map_or_else(|| "nobody".to_owned(), ToString::to_string);
            writeln!(log, "lease: {holder} holds control (change {})", lease.generation)?;
            log.flush()?;
            self.lease = lease;
        }
        Ok(())
    }

    /// The memory of space, when the operator sent a new one.
    fn put_memory(&mut self) -> Result<(), ServeError> {
        let version = self.node.memory().map(|(v, _)| v);
        if version == self.memory_put {
            return Ok(());
        }
        self.memory_put = version;
        let Some(text) = self.node.memory_message().map(|m| encode_from_node(&m)) else {
            return Ok(());
        };
        // Dropped rather than wait for a console that does not read: the state says which
        // memory the node has, and a console that missed it asks.
        self.session
            .put(self.keys.memory(), text.as_str())
            .congestion_control(CongestionControl::Drop)
            .priority(Priority::Data)
            .wait()
            .map_err(zenoh_error)?;
        if let Ok(mut kept) = self.kept.lock() {
            *kept = Some(text);
        }
        Ok(())
    }

    /// The state, to the consoles and to ROS 2.
    fn put_state(&mut self) -> Result<(), ServeError> {
        let message = self.node.state();
        if let FromNode::State { snapshot, .. } = &message {
            self.ros2.publish(snapshot).map_err(zenoh_error)?;
        }
        self.state.put(encode_from_node(&message)).wait().map_err(zenoh_error)
    }
}
