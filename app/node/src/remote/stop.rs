//! A console's STOP: on a publisher of its own, on the session's STOP key (which every known
//! user may put on, apart from the requests), sent by a thread of its own, so that the console's
//! loop never waits on the network for it and a congested link holds up nothing else. Any
//! thread may ask for it ([`RemoteStop`]: the gamepad's, the window's): asking only counts the
//! stop and wakes the thread, which sends one STOP for every count it has not sent.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::thread::JoinHandle;
use std::time::Duration;

use teleassist_core::control::runtime::StopSignal;
use teleassist_core::control::runtime::web_messages::ToWorker;
use zenoh::Wait as _;
use zenoh::pubsub::Publisher;

use crate::wire::{ToNode, encode_to_node};

/// What the stop thread and whoever asks share.
#[derive(Debug, Default)]
struct Asked {
    /// STOPs asked for.
    count: AtomicU64,
    /// STOPs that left.
    sent: AtomicU64,
    /// Puts that failed (the session closed).
    failed: AtomicU64,
    running: AtomicBool,
    wake: Mutex<()>,
    ready: Condvar,
}

/// Asks the console's stop thread for a STOP, from any thread, never waiting.
#[derive(Debug, Clone)]
pub struct RemoteStop(Arc<Asked>);

impl RemoteStop {
    /// Counts a STOP and wakes the thread; the STOP's count.
    #[allow(clippy::must_use_candidate)] // the stop is the point; its count is for who wants it
    pub fn ask(&self) -> u64 {
        let n = self.0.count.fetch_add(1, Ordering::SeqCst) + 1;
        // Through the lock, so that a thread about to wait has either seen the count or waits
        // already when woken (the lock is only ever held for that look).
        drop(self.0.wake.lock());
        self.0.ready.notify_all();
        n
    }

    /// Whether every STOP asked for has left this console.
    #[must_use]
    pub fn all_sent(&self) -> bool {
        self.0.sent.load(Ordering::SeqCst) >= self.0.count.load(Ordering::SeqCst)
    }

    /// Whether a STOP failed to leave (the session is closed).
    #[must_use]
    pub fn failed(&self) -> bool {
        self.0.failed.load(Ordering::SeqCst) > 0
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
    /// Starts the thread that sends STOPs with `publisher`.
    pub(super) fn start(publisher: Publisher<'static>) -> std::io::Result<Self> {
        let shared = Arc::new(Asked { running: AtomicBool::new(true), ..Asked::default() });
        let signal = RemoteStop(Arc::clone(&shared));
        let thread =
            std::thread::Builder::new().name("teleassist-stop".to_owned()).spawn(move || {
                let text = encode_to_node(&ToNode::Controller(ToWorker::Stop { seq: 0 }));
                loop {
                    let guard =
                        shared.wake.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
                    let asked = shared.count.load(Ordering::SeqCst);
                    if asked > shared.sent.load(Ordering::SeqCst) {
                        drop(guard);
                        if publisher.put(text.as_str()).wait().is_err() {
                            shared.failed.fetch_add(1, Ordering::SeqCst);
                        }
                        shared.sent.store(asked, Ordering::SeqCst);
                        continue;
                    }
                    if !shared.running.load(Ordering::SeqCst) {
                        return;
                    }
                    // Woken by a STOP; looks again every 10 ms whatever happens.
                    drop(shared.ready.wait_timeout(guard, Duration::from_millis(10)));
                }
            })?;
        Ok(Self { signal, thread: Some(thread) })
    }

    /// The handle that asks it for a STOP.
    pub(super) fn signal(&self) -> RemoteStop {
        self.signal.clone()
    }
}

impl Drop for StopThread {
    fn drop(&mut self) {
        // The STOPs asked for leave first.
        self.signal.0.running.store(false, Ordering::SeqCst);
        drop(self.signal.0.wake.lock());
        self.signal.0.ready.notify_all();
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}
