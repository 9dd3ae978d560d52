//! The sticks: four analog inputs of up to three axes each (on-screen sticks, keys, a gamepad,
//! or `MANCHE` in a script). Each sample is stamped with the controller's time when it arrives; a
//! stick that has sent nothing for 200 ms reads as released (lost focus, closed tab, unplugged
//! gamepad), so the arm stops without being told. Silence is not a release: a silent stick reads
//! as "no word" (`None`), which holds the arm where it is in every mode, while the operator's own
//! release (a zero sent) reads as zero, which in mode P returns the axis to its start.

/// How many sticks.
pub const STICKS: usize = 4;
/// A stick silent for longer than this reads as released, seconds.
pub const RELEASE_AFTER_SECS: f64 = 0.2;

/// The deflection of one stick, each axis in −1…1.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct StickSample {
    /// x, y, z, each in −1…1.
    pub axes: [f64; 3],
}

/// The latest sample of every stick and when it came.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sticks {
    latest: [(StickSample, f64); STICKS],
}

impl Sticks {
    /// Records a sample of stick `stick` (0-based) at time `now_secs`; out-of-range deflections
    /// are clamped; a sample with a non-finite axis is ignored (the stick then falls silent).
    pub fn record(&mut self, stick: usize, sample: StickSample, now_secs: f64) {
        if !sample.axes.iter().all(|v| v.is_finite()) {
            return;
        }
        if let Some(slot) = self.latest.get_mut(stick) {
            let axes = sample.axes.map(|v| v.clamp(-1.0, 1.0));
            *slot = (StickSample { axes }, now_secs);
        }
    }

    /// Releases every stick (STOP).
    pub fn release_all(&mut self) {
        self.latest = [(StickSample::default(), f64::NEG_INFINITY); STICKS];
    }

    /// The deflection of stick `stick` at `now_secs`; `None` when it has been silent for 200 ms
    /// (or never spoke).
    #[must_use]
    pub fn sample(&self, stick: usize, now_secs: f64) -> Option<[f64; 3]> {
        match self.latest.get(stick) {
            Some((sample, at)) if now_secs - at <= RELEASE_AFTER_SECS => Some(sample.axes),
            _ => None,
        }
    }

    /// The deflection of axis `axis` of stick `stick` at `now_secs`: 0 when silent.
    #[must_use]
    pub fn value(&self, stick: usize, axis: usize, now_secs: f64) -> f64 {
        self.sample(stick, now_secs).and_then(|a| a.get(axis).copied()).unwrap_or(0.0)
    }

    /// Every stick's deflection at `now_secs`, `None` for a silent one.
    #[must_use]
    pub fn values(&self, now_secs: f64) -> [Option<[f64; 3]>; STICKS] {
        std::array::from_fn(|s| self.sample(s, now_secs))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_silent_stick_reads_as_released_after_200_ms() {
        let mut sticks = Sticks::default();
        sticks.record(1, StickSample { axes: [0.5, -2.0, 0.0] }, 1.0);
        sticks.record(1, StickSample { axes: [0.1, f64::NAN, 0.0] }, 1.05);
        assert!((sticks.value(1, 0, 1.1) - 0.5).abs() < f64::EPSILON, "the NaN sample ignored");
        assert!((sticks.value(1, 1, 1.1) + 1.0).abs() < f64::EPSILON, "clamped");
        assert_eq!(sticks.sample(1, 1.21), None, "silent");
        assert_eq!(sticks.sample(0, 1.0), None, "never spoke");
        assert!(sticks.value(7, 0, 1.0).abs() < f64::EPSILON);
    }
}
