//! Loop timing statistics: the wake-up jitter of the fixed-rate loop and the time one tick takes.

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
    /// Ticks that started more than one period late.
    pub overruns: u64,
    /// Mean duration of one tick's computation, microseconds.
    pub mean_step_us: f64,
    /// Longest tick, microseconds.
    pub max_step_us: f64,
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

#[cfg(test)]
mod tests {
    use super::*;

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
