//! A console's STOP: on a publisher of its own, on the session's STOP key (which every known
//! user may put on, apart from the requests), sent by a thread of its own, so that the console's
//! loop never waits on the network for it and a congested link holds up nothing else. Any
//! thread may ask for it ([`RemoteStop`]: the gamepad's, the window's): asking only counts the
//! stop and wakes the thread. A put that leaves is no proof that the node took it (a link that is
//! down drops it): the thread sends the STOP again until the node's state shows a stop taken
//! since it was asked — no sooner than [`RESEND`] and twice the link's round trip after the
//! last, so that a slow link's confirmation is not taken for a loss (each STOP that arrives is a
//! latch of its own), for [`RESEND_FOR`] at most. A node that restarted has no motion of this
//! console's under way: its first state ends the resending.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use teleassist_core::control::runtime::StopSignal;
use teleassist_core::control::runtime::web_messages::ToWorker;
use zenoh::Wait as _;
use zenoh::pubsub::Publisher;

use crate::wire::{ToNode, encode_to_node};

/// How long an unconfirmed STOP waits at least before it is sent again.
pub const RESEND: Duration = Duration::from_millis(100);
/// How long an unconfirmed STOP is sent again for.
pub const RESEND_FOR: Duration = Duration::from_secs(10);

/// What the console last heard of the node: its run, its count of stops taken, the link's
/// round trip (µs); the console's inbox keeps them current.
#[derive(Debug, Default)]
pub struct NodeHeard {
    /// Which run of the node (0: none heard yet).
    pub run: AtomicU64,
    /// Its count of stops taken.
    pub stops: AtomicU64,
    /// The link's last round trip, µs (0: not measured yet).
    pub round_trip_us: AtomicU64,
}

/// What the stop thread and whoever asks share.
#[derive(Debug, Default)]
struct Asked {
    /// STOPs asked for.
    count: AtomicU64,
    /// The node's run, and its count of stops, that would show the last one taken.
    until_run: AtomicU64,
    until: AtomicU64,
    /// Puts that failed (the session closed).
    failed: AtomicU64,
    running: AtomicBool,
    wake: Mutex<()>,
    ready: Condvar,
}

/// Asks the console's stop thread for a STOP, from any thread, never waiting.
#[derive(Debug, Clone)]
pub struct RemoteStop {
    shared: Arc<Asked>,
    heard: Arc<NodeHeard>,
}

impl RemoteStop {
    /// Counts a STOP and wakes the thread; the node's count that will show it taken.
    #[allow(clippy::must_use_candidate)] // the stop is the point; its count is for who wants it
    pub fn ask(&self) -> u64 {
        let run = self.heard.run.load(Ordering::SeqCst);
        let until = self.heard.stops.load(Ordering::SeqCst).saturating_add(1);
        if self.shared.until_run.swap(run, Ordering::SeqCst) == run {
            self.shared.until.fetch_max(until, Ordering::SeqCst);
        } else {
            self.shared.until.store(until, Ordering::SeqCst);
        }
        self.shared.count.fetch_add(1, Ordering::SeqCst);
        // Through the lock, so that a thread about to wait has either seen the count or waits
        // already when woken (the lock is only ever held for that look).
        drop(self.shared.wake.lock());
        self.shared.ready.notify_all();
        until
    }

    /// Whether a STOP failed to leave (the session is closed).
    #[must_use]
    pub fn failed(&self) -> bool {
        self.shared.failed.load(Ordering::SeqCst) > 0
    }
}

impl StopSignal for RemoteStop {
    fn stop(&self) -> bool {
        self.ask();
        !self.failed()
    }
}

/// The stop thread, ended when dropped.
pub(super) struct StopThread {
    signal: RemoteStop,
    thread: Option<JoinHandle<()>>,
}

impl StopThread {
    /// Starts the thread that sends STOPs with `publisher`; `heard` is what the console last
    /// heard of the node.
    pub(super) fn start(
        publisher: Publisher<'static>,
        heard: Arc<NodeHeard>,
    ) -> std::io::Result<Self> {
        let shared = Arc::new(Asked { running: AtomicBool::new(true), ..Asked::default() });
        let signal = RemoteStop { shared: Arc::clone(&shared), heard: Arc::clone(&heard) };
        let thread = std::thread::Builder::new()
            .name("teleassist-stop".to_owned())
            .spawn(move || stop_loop(&shared, &heard, &publisher))?;
        Ok(Self { signal, thread: Some(thread) })
    }

    /// The handle that asks it for a STOP.
    pub(super) fn signal(&self) -> RemoteStop {
        self.signal.clone()
    }
}

/// Whether the node's state shows the STOPs asked for taken (or it is another run of the node).
fn confirmed(shared: &Asked, heard: &NodeHeard) -> bool {
    let run = heard.run.load(Ordering::SeqCst);
    run != shared.until_run.load(Ordering::SeqCst)
        || heard.stops.load(Ordering::SeqCst) >= shared.until.load(Ordering::SeqCst)
}

/// How long after the last a STOP not yet confirmed goes again.
fn resend_after(heard: &NodeHeard) -> Duration {
    let round_trip = Duration::from_micros(heard.round_trip_us.load(Ordering::SeqCst));
    RESEND.max(round_trip * 2)
}

/// Sends a STOP for each one asked for, then again until the node shows one taken.
fn stop_loop(shared: &Asked, heard: &NodeHeard, publisher: &Publisher<'static>) {
    let text = encode_to_node(&ToNode::Controller(ToWorker::Stop { seq: 0 }));
    let mut sent = 0;
    // When the STOPs not yet confirmed were first and last sent.
    let mut unconfirmed: Option<(Instant, Instant)> = None;
    loop {
        let guard = shared.wake.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        let asked = shared.count.load(Ordering::SeqCst);
        let confirmed = confirmed(shared, heard);
        let resend = !confirmed
            && unconfirmed.is_some_and(|(first, last)| {
                last.elapsed() >= resend_after(heard) && first.elapsed() < RESEND_FOR
            });
        if asked > sent || resend {
            drop(guard);
            if publisher.put(text.as_str()).wait().is_err() {
                shared.failed.fetch_add(1, Ordering::SeqCst);
            }
            let now = Instant::now();
            let first = if asked > sent { now } else { unconfirmed.map_or(now, |(f, _)| f) };
            unconfirmed = Some((first, now));
            sent = asked;
            continue;
        }
        if confirmed {
            unconfirmed = None;
        }
        if !shared.running.load(Ordering::SeqCst) {
            return;
        }
        // Woken by a STOP; looks again every 10 ms whatever happens.
        drop(shared.ready.wait_timeout(guard, Duration::from_millis(10)));
    }
}

impl Drop for StopThread {
    fn drop(&mut self) {
        // The STOPs asked for leave first.
        self.signal.shared.running.store(false, Ordering::SeqCst);
        drop(self.signal.shared.wake.lock());
        self.signal.shared.ready.notify_all();
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}
