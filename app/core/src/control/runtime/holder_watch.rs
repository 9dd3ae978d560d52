//! The operator's silence, watched by the controller's own thread: whoever receives the holder's
//! messages (a network node's transport callback) marks it heard here, lock-free, and the
//! real-time loop takes a protective stop once the holder has been silent longer than the
//! timeout. No host loop stands between the two: a node whose own loop stalls (a flood, a slow
//! disk, a bug) still stops the arm when the operator falls silent.

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

/// Who holds control, as a token (0: nobody), and when they were last heard.
#[derive(Debug)]
struct Inner {
    base: Instant,
    timeout_us: u64,
    holder: AtomicU64,
    last_heard_us: AtomicU64,
}

/// The holder's silence, shared between whoever hears the holder and the controller's thread.
#[derive(Debug, Clone)]
pub struct HolderWatch(Arc<Inner>);

impl HolderWatch {
    /// A watch that stops the arm after `timeout` of the holder's silence; nobody holds control.
    #[must_use]
    pub fn new(timeout: Duration) -> Self {
        let timeout_us = u64::try_from(timeout.as_micros()).unwrap_or(u64::MAX);
        Self(Arc::new(Inner {
            base: Instant::now(),
            timeout_us,
            holder: AtomicU64::new(0),
            last_heard_us: AtomicU64::new(0),
        }))
    }

    fn now_us(&self) -> u64 {
        u64::try_from(self.0.base.elapsed().as_micros()).unwrap_or(u64::MAX)
    }

    /// `holder` (a token of the holder's session; 0 is nobody) holds control from now, heard now.
    pub fn hold(&self, holder: u64) {
        self.0.last_heard_us.store(self.now_us(), Ordering::SeqCst);
        self.0.holder.store(holder, Ordering::SeqCst);
    }

    /// Nobody holds control: nothing to watch.
    pub fn release(&self) {
        self.0.holder.store(0, Ordering::SeqCst);
    }

    /// A message of session `token` came now: if it holds control, it is alive.
    pub fn heard(&self, token: u64) {
        if token != 0 && self.0.holder.load(Ordering::SeqCst) == token {
            self.0.last_heard_us.fetch_max(self.now_us(), Ordering::SeqCst);
        }
    }

    /// The holder's token, if anyone holds control.
    #[must_use]
    pub fn holder(&self) -> Option<u64> {
        match self.0.holder.load(Ordering::SeqCst) {
            0 => None,
            token => Some(token),
        }
    }

    /// Whether the holder has been silent past the timeout; if so, nobody holds control any
    /// more (it answers true once per silence). Called by the controller's loop.
    #[must_use]
    pub fn take_silence(&self) -> bool {
        let holder = self.0.holder.load(Ordering::SeqCst);
        if holder == 0 {
            return false;
        }
        let last = self.0.last_heard_us.load(Ordering::SeqCst);
        let silent = self.now_us().saturating_sub(last) > self.0.timeout_us;
        silent
            && self.0.holder.compare_exchange(holder, 0, Ordering::SeqCst, Ordering::SeqCst).is_ok()
    }
}

/// A session's token for the watch: a hash of its name, never 0.
#[must_use]
pub fn holder_token(session: &str) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut hasher = std::collections::hash_map::DefaultHasher::new();
    session.hash(&mut hasher);
    hasher.finish() | 1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_holder_heard_stays_and_silent_is_taken_once() {
        let watch = HolderWatch::new(Duration::from_millis(30));
        assert!(!watch.take_silence(), "nobody holds control: nothing to watch");
        let (alice, bob) = (holder_token("alice/1"), holder_token("alice/2"));
        assert_ne!(alice, bob);
        watch.hold(alice);
        for _ in 0..5 {
            std::thread::sleep(Duration::from_millis(10));
            watch.heard(alice);
            // Another session of the same user keeps nothing alive.
            watch.heard(bob);
            assert!(!watch.take_silence());
        }
        let mut silent = false;
        for _ in 0..20 {
            std::thread::sleep(Duration::from_millis(5));
            watch.heard(bob);
            silent |= watch.take_silence();
        }
        assert!(silent, "the holder silent past the timeout");
        assert_eq!(watch.holder(), None);
        assert!(!watch.take_silence(), "once");
        watch.heard(alice);
        assert_eq!(watch.holder(), None, "a late word does not give control back");
    }
}
