//! Loop timing statistics: the wake-up jitter of the fixed-rate loop (mean, median, 99th
//! percentile, maximum, overruns) and the time one tick takes. The percentiles come from a
//! histogram the loop keeps (`LoopTiming`); the statistics themselves are small and `Copy`, since
//! every snapshot carries them.

use std::time::Duration;

/// Timing of the controller loop since start.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct TimingStats {
    /// Ticks measured.
    pub ticks: u64,
    /// The loop's period, seconds.
    pub period_secs: f64,
    /// Mean lateness of the wake-ups, microseconds.
    pub mean_jitter_us: f64,
    /// Largest lateness of a wake-up, microseconds.
    pub max_jitter_us: f64,
    /// Median lateness of the wake-ups, microseconds (to the histogram's 10 µs).
    #[serde(default)]
    pub p50_jitter_us: f64,
    /// 99th percentile of the wake-ups' lateness, microseconds (to the histogram's 10 µs).
    #[serde(default)]
    pub p99_jitter_us: f64,
    /// Ticks that started more than one period late.
    pub overruns: u64,
    /// Ticks skipped: their time had passed when the loop came to them (it never runs them in
    /// a burst).
    #[serde(default)]
    pub skipped: u64,
    /// Mean duration of one tick's computation, microseconds.
    pub mean_step_us: f64,
    /// Longest tick, microseconds.
    pub max_step_us: f64,
    /// Whether the loop runs at a real-time priority (SCHED_FIFO): what a user who may have one
    /// gets, and what keeps its wake-ups on time while the machine is busy.
    #[serde(default)]
    pub realtime_priority: bool,
}

impl TimingStats {
    /// Statistics of a loop of this period, none measured yet.
    #[must_use]
    pub fn new(period_secs: f64) -> Self {
        Self { period_secs, ..Self::default() }
    }

    /// Records one tick.
    pub fn record(&mut self, lateness: Duration, step: Duration) {
        let jitter = lateness.as_secs_f64() * 1e6;
        let step = step.as_secs_f64() * 1e6;
        self.ticks += 1;
        let n = self.ticks as f64;
        self.mean_jitter_us += (jitter - self.mean_jitter_us) / n;
        self.mean_step_us += (step - self.mean_step_us) / n;
        self.max_jitter_us = self.max_jitter_us.max(jitter);
        self.max_step_us = self.max_step_us.max(step);
        if jitter > self.period_secs * 1e6 {
            self.overruns += 1;
        }
    }
}

/// Width of a histogram bin, microseconds.
const BIN_US: f64 = 10.0;
/// Bins: 0 to 5 ms in 10 µs, and one for anything later.
const BINS: usize = 501;
/// Ticks between two readings of the percentiles (reading them walks the bins).
const PERCENTILES_EVERY: u64 = 100;

/// The loop's timing: the statistics and the histogram of lateness its percentiles are read
/// from.
#[derive(Debug, Clone)]
pub struct LoopTiming {
    stats: TimingStats,
    bins: Vec<u64>,
}

impl LoopTiming {
    /// The timing of a loop of this period, nothing measured yet.
    #[must_use]
    pub fn new(period_secs: f64) -> Self {
        Self { stats: TimingStats::new(period_secs), bins: vec![0; BINS] }
    }

    /// Records one tick.
    pub fn record(&mut self, lateness: Duration, step: Duration) {
        self.stats.record(lateness, step);
        // Lateness is finite and non-negative (a Duration); the cast saturates at the last bin.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let bin = ((lateness.as_secs_f64() * 1e6 / BIN_US) as usize).min(BINS - 1);
        self.bins[bin] += 1;
        if self.stats.ticks % PERCENTILES_EVERY == 1 {
            self.read_percentiles();
        }
    }

    fn read_percentiles(&mut self) {
        self.stats.p50_jitter_us = self.percentile(0.5);
        self.stats.p99_jitter_us = self.percentile(0.99);
    }

    /// Records `n` ticks skipped.
    pub fn skipped(&mut self, n: u64) {
        self.stats.skipped = self.stats.skipped.saturating_add(n);
    }

    /// Notes whether the loop runs at a real-time priority.
    pub fn set_realtime_priority(&mut self, realtime: bool) {
        self.stats.realtime_priority = realtime;
    }

    /// The statistics so far (the percentiles as of the last hundredth tick).
    #[must_use]
    pub fn stats(&self) -> TimingStats {
        self.stats
    }

    /// The statistics so far, the percentiles read now (for a last report).
    #[must_use]
    pub fn final_stats(&mut self) -> TimingStats {
        self.read_percentiles();
        self.stats
    }

    /// The lateness that fraction `p` of the wake-ups did not exceed, microseconds: the upper
    /// edge of its bin (so never below the truth), the maximum for the last bin.
    fn percentile(&self, p: f64) -> f64 {
        let total: u64 = self.bins.iter().sum();
        let mut seen = 0;
        for (i, n) in self.bins.iter().enumerate() {
            seen += n;
            if seen as f64 >= p * total as f64 && seen > 0 {
                return if i == BINS - 1 {
                    self.stats.max_jitter_us
                } else {
                    ((i + 1) as f64 * BIN_US).min(self.stats.max_jitter_us)
                };
            }
        }
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_from_the_histogram() {
        let mut t = LoopTiming::new(0.001);
        // 980 wake-ups 35 µs late, 15 at 420 µs, 5 at 7 ms (past the bins).
        for k in 0..1000u32 {
            let late = match k % 200 {
                0 => 7000,
                1..=3 => 420,
                _ => 35,
            };
            t.record(Duration::from_micros(late), Duration::from_micros(5));
        }
        // Read at the next hundredth tick.
        t.record(Duration::from_micros(35), Duration::from_micros(5));
        let s = t.stats();
        assert!((s.p50_jitter_us - 40.0).abs() < 1e-9, "{}", s.p50_jitter_us);
        assert!((s.p99_jitter_us - 430.0).abs() < 1e-9, "{}", s.p99_jitter_us);
        assert!((s.max_jitter_us - 7000.0).abs() < 1e-9);
        assert_eq!(s.overruns, 5);
        // Wake-ups all within the first bin: the percentiles are the maximum, not the bin's edge;
        // and read at once for a last report, short of a hundredth tick.
        let mut t = LoopTiming::new(0.001);
        for _ in 0..50 {
            t.record(Duration::from_micros(3), Duration::from_micros(1));
        }
        let s = t.final_stats();
        assert!((s.p50_jitter_us - 3.0).abs() < 1e-9 && (s.p99_jitter_us - 3.0).abs() < 1e-9);
    }

    #[test]
    fn means_and_maxima() {
        let mut t = TimingStats::new(0.005);
        t.record(Duration::from_micros(100), Duration::from_micros(10));
        t.record(Duration::from_micros(300), Duration::from_micros(30));
        t.record(Duration::from_millis(6), Duration::from_micros(20));
        assert!((t.mean_jitter_us - 2133.333).abs() < 1e-2);
        assert!((t.max_step_us - 30.0).abs() < 1e-9);
        assert_eq!(t.overruns, 1);
    }
}
