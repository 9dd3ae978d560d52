//! Speed saturation and ramps for the strategy level's twist. One scale factor for the whole
//! twist (linear and angular together, or every joint together) keeps the commanded motion's
//! direction, so the path stays straight and position and attitude arrive together. The factor
//! honours: the speed limit, an acceleration ramp from the last commanded speed, and a braking
//! curve toward the goal that joins the proportional law without a jump in deceleration (the
//! "square-root controller": v = √(2a·(d − a/2k²)) far from the goal, v = k·d within a/k²; at
//! the junction both speed and deceleration agree).

/// Limits of one channel of motion (linear, angular, or normalised joint speed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Envelope {
    /// Largest speed.
    pub max_speed: f64,
    /// Acceleration of the ramps.
    pub accel: f64,
}

/// The last commanded speed of each of two channels.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Ramp {
    last: [f64; 2],
}

impl Ramp {
    /// Forgets the last speeds (the arm is at rest).
    pub fn reset(&mut self) {
        self.last = [0.0; 2];
    }

    /// The scale in [0, 1] to apply to a motion whose two channels demand `speeds` (from the
    /// proportional law of gain `gain_per_s`), with `remaining` distance to go in each, over the
    /// next `dt_secs`; remembers the result.
    pub fn scale(
        &mut self,
        speeds: [f64; 2],
        remaining: [f64; 2],
        envelopes: [Envelope; 2],
        gain_per_s: f64,
        dt_secs: f64,
    ) -> f64 {
        let mut scale: f64 = 1.0;
        for (((demanded, remaining), env), last) in
            speeds.iter().zip(remaining).zip(envelopes).zip(self.last)
        {
            if *demanded <= 0.0 {
                continue;
            }
            let ramp = last + env.accel * dt_secs;
            let brake = braking_speed(remaining, env.accel, gain_per_s);
            let allowed = env.max_speed.min(ramp).min(brake);
            scale = scale.min(allowed / *demanded);
        }
        let scale = scale.clamp(0.0, 1.0);
        self.last = speeds.map(|v| v * scale);
        scale
    }
}

/// The speed allowed at distance `d` from the goal: the braking curve of deceleration `accel`
/// that meets the proportional law of gain `k` with matching speed and deceleration.
#[must_use]
pub fn braking_speed(d: f64, accel: f64, k: f64) -> f64 {
    let linear_zone = accel / (k * k);
    if d <= linear_zone { k * d } else { (2.0 * accel * (d - linear_zone / 2.0)).sqrt() }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn braking_curve_is_continuous_in_speed_and_deceleration() {
        let (a, k) = (3.0, 5.0);
        let d0 = a / (k * k);
        let below = braking_speed(d0 - 1e-9, a, k);
        let above = braking_speed(d0 + 1e-9, a, k);
        assert!((below - above).abs() < 1e-6);
        // Deceleration v·dv/dd: k²·d on the linear side, a on the curve.
        let decel_curve = above * (braking_speed(d0 + 1e-6, a, k) - above) / (1e-6 - 1e-9);
        assert!((decel_curve - a).abs() < 1e-3, "{decel_curve}");
        assert!((k * k * d0 - a).abs() < 1e-12);
    }

    const ENV: Envelope = Envelope { max_speed: 1.0, accel: 2.0 };

    #[test]
    fn ramps_up_then_saturates() {
        let mut ramp = Ramp::default();
        let s = ramp.scale([10.0, 0.0], [10.0, 0.0], [ENV, ENV], 5.0, 0.1);
        assert!((s * 10.0 - 0.2).abs() < 1e-12, "first step is accel·dt");
        for _ in 0..20 {
            ramp.scale([10.0, 0.0], [10.0, 0.0], [ENV, ENV], 5.0, 0.1);
        }
        let s = ramp.scale([10.0, 0.0], [10.0, 0.0], [ENV, ENV], 5.0, 0.1);
        assert!((s * 10.0 - 1.0).abs() < 1e-12, "saturated at the max speed");
    }

    #[test]
    fn slowest_channel_sets_the_common_scale() {
        let mut ramp = Ramp { last: [5.0, 5.0] };
        let s = ramp.scale([2.0, 4.0], [100.0, 100.0], [ENV, ENV], 5.0, 0.1);
        assert!((s - 0.25).abs() < 1e-12);
    }

    #[test]
    fn brakes_near_the_goal() {
        let mut ramp = Ramp { last: [1.0, 0.0] };
        // 0.1 from the goal the curve allows √(2·2·(0.1 − 0.04)) ≈ 0.49 of the 1.0 demanded.
        let s = ramp.scale([1.0, 0.0], [0.1, 0.0], [ENV, ENV], 5.0, 0.1);
        assert!((s - braking_speed(0.1, 2.0, 5.0)).abs() < 1e-12);
        assert!((s - 0.24f64.sqrt()).abs() < 1e-12);
    }
}
