//! A console's side of the node: [`RemotePort`] is a [`ControllerPort`] over Zenoh, so that
//! nothing above the port knows the controller is remote, and [`RemoteLink`] is what the
//! console shows and does about the link itself (connected or not, round trip, age of the last
//! state, who holds control; take, hand back, take over; the memory of space and the
//! operator's lines). The console is a session of its own (two windows of one user are two
//! consoles): its keys carry its user and its Zenoh session. STOP goes on the session's STOP key,
//! from a thread and a publisher of its own (`remote/stop`), so that it never waits behind
//! anything and never holds up the console's loop. On the request key: the requests, the cell
//! and the lease go at Zenoh's real-time priority and are never dropped; the sticks and the
//! heartbeat go below it and may be dropped under congestion (a lost heartbeat errs towards the
//! stop); the memory and the lines go lowest, never dropped. The heartbeat says the console is
//! alive only while its own loop reads the state or the link (a hung window stops beating). A
//! link thread beats every [`HEARTBEAT_SECS`], measures the round trip and fetches the memory
//! and the cell when the node's are newer. A node not heard for [`NODE_SILENT_SECS`] shows as
//! [`Fault::NodeSilent`] until its next state; the session reconnects by itself. A console that
//! observes keeps its tool and cell to itself (the operator's are the node's); they go when
//! it gains control.

use std::collections::VecDeque;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use teleassist_core::cell::CellModel;
use teleassist_core::control::runtime::web_messages::ToWorker;
use teleassist_core::control::runtime::{
    ControllerPort, Event, Fault, PortError, Request, Snapshot, StickSlots, StopSignal, check_stick,
};
use teleassist_core::control::sticks::StickSample;
use teleassist_core::robot::ArmIdentity;
use zenoh::Wait as _;
use zenoh::pubsub::{Publisher, Subscriber};
use zenoh::qos::{CongestionControl, Priority};
use zenoh::sample::Sample;

use crate::keys::{CellKeys, Channel, console_id};
use crate::link::{self, LinkError, Role};
mod handle;
mod inbox;
mod status;
mod stop;
mod threads;

pub use stop::RemoteStop;

use crate::wire::{ConsoleId, LeaseAsk, ToNode, decode_from_node, encode_to_node};
use inbox::Inbox;
pub use status::LinkStatus;
use threads::{bulk_loop, link_loop};

/// How often the console proves it is alive, seconds (the node waits 200 ms).
pub const HEARTBEAT_SECS: f64 = 0.025;
/// A node not heard for this long is shown as silent, seconds.
pub const NODE_SILENT_SECS: f64 = 0.5;
/// How often the round trip is measured, seconds.
const PING_SECS: f64 = 0.5;
/// The console counts as alive while its loop read the state or the link this recently,
/// seconds.
const ALIVE_SECS: f64 = 0.15;
/// How long an unanswered question for the memory waits before it is asked again.
const MEMORY_RETRY: Duration = Duration::from_secs(1);
/// The most refusals and line messages kept until read.
const KEPT: usize = 256;

/// Where and who.
#[derive(Debug, Clone)]
pub struct RemoteOptions {
    /// The node's endpoints.
    pub endpoints: Vec<String>,
    /// Zenoh's own configuration file (TLS, user and password).
    pub zenoh_config: Option<std::path::PathBuf>,
    /// The cell's keys.
    pub keys: CellKeys,
    /// The user this console authenticates as (its session is its own).
    pub user: String,
    /// The arm this console is on: a node that drives another is refused.
    pub arm: ArmIdentity,
}

struct Shared {
    session: zenoh::Session,
    keys: CellKeys,
    me: ConsoleId,
    urgent: Publisher<'static>,
    droppable: Publisher<'static>,
    /// The memory and the lines: never dropped, below the sticks' priority, so that a large
    /// memory never holds up a STOP.
    bulk: Publisher<'static>,
    inbox: Mutex<Inbox>,
    /// The node's run, its count of stops taken, the round trip (the stop thread reads them).
    node_heard: Arc<stop::NodeHeard>,
    running: AtomicBool,
    /// When the console's own loop last read the state or the link: the heartbeat says the
    /// console is alive only while its loop runs.
    alive: Mutex<Instant>,
    /// The memory and the lines waiting for the bulk thread, which sends them (a congested
    /// link blocks that thread, never the console's loop).
    outbox: Mutex<Outbox>,
    outbox_ready: Condvar,
}

/// What waits to be sent at the bulk priority.
#[derive(Default)]
struct Outbox {
    /// The newest memory (an older one not yet sent is replaced).
    memory: Option<String>,
    lines: VecDeque<Vec<String>>,
    /// The bulk thread is sending something.
    sending: bool,
}

impl Shared {
    fn inbox(&self) -> MutexGuard<'_, Inbox> {
        // A panic elsewhere while holding it leaves data that is still whole.
        self.inbox.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
    }

    fn outbox(&self) -> MutexGuard<'_, Outbox> {
        self.outbox.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
    }

    fn mark_alive(&self) {
        if let Ok(mut t) = self.alive.lock() {
            *t = Instant::now();
        }
    }

    /// Refused while the node drives another arm than this console's, and until a state says
    /// it drives this one.
    fn refuse_other_arm(&self) -> Result<(), PortError> {
        let inbox = self.inbox();
        if inbox.refusal().is_some() {
            Err(PortError::OtherArm)
        } else if inbox.arm_is_ours() {
            Ok(())
        } else {
            Err(PortError::Disconnected)
        }
    }

    fn put_urgent(&self, message: &ToNode) -> Result<(), PortError> {
        self.refuse_other_arm()?;
        self.urgent.put(encode_to_node(message)).wait().map_err(|_| PortError::Disconnected)
    }

    fn put_bulk(&self, message: &ToNode) -> Result<(), PortError> {
        self.refuse_other_arm()?;
        self.bulk.put(encode_to_node(message)).wait().map_err(|_| PortError::Disconnected)
    }

    fn put_droppable(&self, message: &ToNode) -> Result<(), PortError> {
        self.refuse_other_arm()?;
        self.droppable.put(encode_to_node(message)).wait().map_err(|_| PortError::Disconnected)
    }

    fn receive(&self, sample: &Sample) {
        let Ok(text) = sample.payload().try_to_string() else { return };
        let message = decode_from_node(&text);
        let mut inbox = self.inbox();
        inbox.bytes += text.len() as u64;
        if let Ok(message) = message {
            inbox.on_message(&self.me, message);
            if let Some(run) = inbox.run {
                self.node_heard.run.store(run, Ordering::SeqCst);
                self.node_heard.stops.store(inbox.latest.stop_seq, Ordering::SeqCst);
            }
        }
    }
}

/// The controller on a remote node, as the console's port.
pub struct RemotePort {
    shared: Arc<Shared>,
    sticks: StickSlots,
    _subscribers: Vec<Subscriber<()>>,
    link_thread: Option<JoinHandle<()>>,
    bulk_thread: Option<JoinHandle<()>>,
    stop_thread: stop::StopThread,
}

/// The link itself, for the console to show and act on (a handle beside the port).
#[derive(Clone)]
pub struct RemoteLink {
    shared: Arc<Shared>,
}

impl RemotePort {
    /// Connects to the node; `initial` stands for the state until the first comes.
    ///
    /// # Errors
    /// [`LinkError`] when the node cannot be reached or the session refuses to open.
    pub fn connect(
        options: &RemoteOptions,
        initial: Snapshot,
    ) -> Result<(Self, RemoteLink), LinkError> {
        let session =
            link::open(Role::Console, options.zenoh_config.as_deref(), &options.endpoints)?;
        let zenoh = |e: zenoh::Error| LinkError::Open(e.to_string());
        let keys = options.keys.clone();
        // The session's own name: Zenoh's id of it, unique to this console's run.
        let me = console_id(&options.user, &session.zid().to_string())
            .map_err(|e| LinkError::Open(e.to_string()))?;
        let request_key = keys.console(&me, Channel::Request);
        let stop_publisher = session
            .declare_publisher(keys.console(&me, Channel::Stop))
            .congestion_control(CongestionControl::Block)
            .priority(Priority::RealTime)
            .express(true)
            .wait()
            .map_err(zenoh)?;
        let node_heard = Arc::new(stop::NodeHeard::default());
        let stop_thread = stop::StopThread::start(stop_publisher, Arc::clone(&node_heard))
            .map_err(|e| LinkError::Open(format!("the stop thread: {e}")))?;
        let urgent = session
            .declare_publisher(request_key.clone())
            .congestion_control(CongestionControl::Block)
            .priority(Priority::RealTime)
            .express(true)
            .wait()
            .map_err(zenoh)?;
        let bulk = session
            .declare_publisher(request_key.clone())
            .congestion_control(CongestionControl::Block)
            .priority(Priority::Data)
            .wait()
            .map_err(zenoh)?;
        let droppable = session
            .declare_publisher(request_key)
            .congestion_control(CongestionControl::Drop)
            .priority(Priority::InteractiveHigh)
            .express(true)
            .wait()
            .map_err(zenoh)?;
        let shared = Arc::new(Shared {
            session: session.clone(),
            keys: keys.clone(),
            me: me.clone(),
            node_heard,
            urgent,
            droppable,
            bulk,
            inbox: Mutex::new(Inbox::new(options.arm.clone(), &initial)),
            running: AtomicBool::new(true),
            alive: Mutex::new(Instant::now()),
            outbox: Mutex::new(Outbox::default()),
            outbox_ready: Condvar::new(),
        });
        let mut subscribers = Vec::new();
        for key in
            [keys.state(), keys.reply(&me), keys.lines(), keys.memory(), keys.cell_in_force()]
        {
            let shared = Arc::clone(&shared);
            let subscriber = session
                .declare_subscriber(key)
                .callback(move |sample| shared.receive(&sample))
                .wait()
                .map_err(zenoh)?;
            subscribers.push(subscriber);
        }
        let spawn = |name: &str, body: fn(&Arc<Shared>)| {
            let shared = Arc::clone(&shared);
            std::thread::Builder::new()
                .name(format!("teleassist-{name}"))
                .spawn(move || body(&shared))
                .map_err(|e| LinkError::Open(format!("the {name} thread: {e}")))
        };
        let link_thread = spawn("link", link_loop)?;
        let bulk_thread = spawn("bulk", bulk_loop)?;
        let link = RemoteLink { shared: Arc::clone(&shared) };
        Ok((
            Self {
                shared,
                sticks: StickSlots::default(),
                _subscribers: subscribers,
                link_thread: Some(link_thread),
                bulk_thread: Some(bulk_thread),
                stop_thread,
            },
            link,
        ))
    }
}

impl RemotePort {
    fn holds(&self) -> bool {
        self.shared.inbox().lease.holder.as_ref() == Some(&self.shared.me)
    }
}

impl ControllerPort for RemotePort {
    /// Hands the STOP to the stop thread (it never waits here), which sends it until the node
    /// shows it taken; says the link is down when no state came for [`NODE_SILENT_SECS`].
    fn stop(&mut self) -> Result<u64, PortError> {
        let heard = {
            let inbox = self.shared.inbox();
            inbox.heard.is_some_and(|t| t.elapsed().as_secs_f64() < NODE_SILENT_SECS)
        };
        let seq = self.stop_thread.signal().ask();
        if heard && !self.stop_thread.signal().failed() {
            Ok(seq)
        } else {
            Err(PortError::Disconnected)
        }
    }

    fn stop_failure(&self) -> String {
        "the node has not been heard from for half a second: the STOP goes again every 100 ms \
         until the node shows it taken (for 10 s). The node stops the arm by itself 200 ms \
         after it last heard the console that holds control; if the arm moves, use the cell's \
         emergency stop"
            .to_owned()
    }

    fn stop_signal(&self) -> Option<Arc<dyn StopSignal>> {
        Some(Arc::new(self.stop_thread.signal()))
    }

    fn stick(&mut self, stick: usize, sample: StickSample) -> Result<(), PortError> {
        check_stick(stick, &sample)?;
        self.sticks.write(stick, sample);
        self.shared.put_droppable(&ToNode::Controller(ToWorker::Sticks(self.sticks)))
    }

    fn send(&mut self, request: Request) -> Result<(), PortError> {
        // An observer's tool is its own business: the operator's is the node's.
        if matches!(request, Request::SetTool { .. }) && !self.holds() {
            return Ok(());
        }
        // REPRISE names the node's stop epoch as the session saw it in the node's state.
        self.shared.put_urgent(&ToNode::Controller(ToWorker::Request(request)))
    }

    fn latest(&mut self) -> Snapshot {
        self.shared.mark_alive();
        let mut inbox = self.shared.inbox();
        let silent = inbox.heard.is_none_or(|t| t.elapsed().as_secs_f64() >= NODE_SILENT_SECS);
        if silent && inbox.heard.is_some() {
            if !inbox.silent_told {
                inbox.silent_told = true;
                inbox.events.push_back(Event::Faulted(Fault::NodeSilent));
            }
            // Until its next state says otherwise.
            inbox.latest.fault = Some(Fault::NodeSilent);
        }
        inbox.latest
    }

    fn poll_event(&mut self) -> Option<Event> {
        self.shared.inbox().events.pop_front()
    }

    fn set_cell(&mut self, cell: CellModel) -> Result<(), PortError> {
        if !cell.is_valid() {
            return Err(PortError::Invalid);
        }
        // As the tool: the operator's cell is the node's.
        if !self.holds() {
            return Ok(());
        }
        self.shared.put_urgent(&ToNode::Controller(ToWorker::Cell(cell)))
    }
}

impl Drop for RemotePort {
    fn drop(&mut self) {
        // What the operator's console had to say leaves before it goes.
        let _ = RemoteLink { shared: Arc::clone(&self.shared) }.flush(Duration::from_secs(1));
        self.shared.running.store(false, Ordering::Relaxed);
        self.shared.outbox_ready.notify_all();
        if let Some(thread) = self.link_thread.take() {
            let _ = thread.join();
        }
        // The bulk thread ends after what it is sending: a congested link does not hold up
        // the console that lets it go.
        drop(self.bulk_thread.take());
        // Control handed back rather than left to time out (on a node refused since, too: the
        // hand-back is the one thing but a STOP it is sent).
        let (holds, due) = {
            let inbox = self.shared.inbox();
            (inbox.lease.holder.as_ref() == Some(&self.shared.me), inbox.hand_back_due)
        };
        if holds || due {
            let _ =
                self.shared.urgent.put(encode_to_node(&ToNode::Lease(LeaseAsk::HandBack))).wait();
        }
    }
}
