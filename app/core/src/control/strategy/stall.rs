//! Watches an automatic motion's progress: a motion whose remaining error has not shrunk for a
//! while (held at a joint limit, or crawling at a singularity) is reported blocked instead of
//! running forever.

/// How long a motion may go without progress, seconds.
pub const STALL_SECS: f64 = 1.5;
/// The least decrease of the error that counts as progress (metres, or radians × 0.1 m).
const PROGRESS: f64 = 1e-5;

/// The best error seen and when.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StallWatch {
    best: f64,
    since_secs: f64,
}

impl StallWatch {
    /// Starts watching at time `now_secs`.
    #[must_use]
    pub fn new(now_secs: f64) -> Self {
        Self { best: f64::INFINITY, since_secs: now_secs }
    }

    /// Records the error at `now_secs`; true when the motion has stalled.
    pub fn stalled(&mut self, error: f64, now_secs: f64) -> bool {
        if error < self.best - PROGRESS {
            self.best = error;
            self.since_secs = now_secs;
            return false;
        }
        now_secs - self.since_secs > STALL_SECS
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn progress_resets_the_clock() {
        let mut watch = StallWatch::new(0.0);
        assert!(!watch.stalled(1.0, 0.0));
        assert!(!watch.stalled(0.5, 1.0));
        assert!(!watch.stalled(0.5, 2.4));
        assert!(watch.stalled(0.5, 2.6));
    }
}
