//! The sticks: four analog inputs of up to three axes each (on-screen sticks, keys, a gamepad,
//! or `MANCHE` in a script). Each sample is stamped with the controller's time when it arrives; a
//! stick that has sent nothing for 200 ms reads as released (lost focus, closed tab, unplugged
//! gamepad), so the arm stops without being told.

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
    /// are clamped, non-finite ones read as 0.
    pub fn record(&mut self, stick: usize, sample: StickSample, now_secs: f64) {
        if let Some(slot) = self.latest.get_mut(stick) {
            let axes = sample.axes.map(|v| if v.is_finite() { v.clamp(-1.0, 1.0) } else { 0.0 });
            *slot = (StickSample { axes }, now_secs);
        }
    }

    /// Releases every stick (STOP).
    pub fn release_all(&mut self) {
        self.latest = [(StickSample::default(), f64::NEG_INFINITY); STICKS];
    }

    /// The deflection of axis `axis` of stick `stick` at `now_secs`: 0 when silent for 200 ms.
    #[must_use]
    pub fn value(&self, stick: usize, axis: usize, now_secs: f64) -> f64 {
        match self.latest.get(stick) {
            Some((sample, at)) if now_secs - at <= RELEASE_AFTER_SECS => {
                sample.axes.get(axis).copied().unwrap_or(0.0)
            }
            _ => 0.0,
        }
    }

    /// Every stick's deflection at `now_secs`.
    #[must_use]
    pub fn values(&self, now_secs: f64) -> [[f64; 3]; STICKS] {
        std::array::from_fn(|s| std::array::from_fn(|a| self.value(s, a, now_secs)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_silent_stick_reads_as_released_after_200_ms() {
        let mut sticks = Sticks::default();
        sticks.record(1, StickSample { axes: [0.5, -2.0, f64::NAN] }, 1.0);
        assert!((sticks.value(1, 0, 1.1) - 0.5).abs() < f64::EPSILON);
        assert!((sticks.value(1, 1, 1.1) + 1.0).abs() < f64::EPSILON, "clamped");
        assert!(sticks.value(1, 2, 1.1).abs() < f64::EPSILON, "NaN reads 0");
        assert!(sticks.value(1, 0, 1.21).abs() < f64::EPSILON, "released");
        assert!(sticks.value(7, 0, 1.0).abs() < f64::EPSILON);
    }
}
