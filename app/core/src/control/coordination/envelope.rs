//! The braking envelope (speed and separation monitoring, ISO/TS 15066): at every substep the
//! approach of each pair of the work cell is bounded so that the arm can still stop before the
//! stop distance d_s. A stop brakes the whole rate vector within every joint's acceleration
//! (the slowest joint to brake sets the pace β, per second), so a pair approaching at u
//! decelerates at a = β·u; counting on [`ENVELOPE_SHARE`] of it, after one strategy period of
//! latency, the pair may approach at most at u with u·T + u²/(2·a) ≤ d − d_s, that is
//! u ≤ (d − d_s) / (T + 1/(2·share·β)). With a share of one half, following the envelope down to
//! d_s asks the joints for no more than the stop's own deceleration.
//!
//! The damper's law (ξ·√((d − d_s)/(d_i − d_s)), [`crate::cell::damper`]) still shapes the approach,
//! but it is reached within the acceleration budget: a pair entering the band fast is braked at
//! the deceleration its weights allow, not cut in one substep (which the servo would turn into
//! a full-reverse spike). Between two strategy ticks the room of each pair shrinks by what the
//! reference travelled toward it.
//!
//! A stick's motion slides along what it nears (only the approach is cut, by projection); an
//! automatic motion, and the braking after a stop, are slowed in time along their path. Where
//! the envelope is already broken (an obstacle put in the way, a motion no session checked),
//! the reference brakes at the joints' full acceleration, never harder: a reference cut in one
//! substep would leave the arm behind it and the servo swinging; the cell's guard takes the
//! protective stop (`cell_guard`), the last resort.

use crate::cell::damper::{Limit, projected};
use crate::robot::Joints;

/// The share of the stop's deceleration the envelope counts on: the rest is the margin for the
/// path's curvature and for the servo's lag.
pub const ENVELOPE_SHARE: f64 = 0.5;

/// The rate at which the whole vector `rate` brakes within every joint's acceleration: the
/// deceleration per unit of rate (1/s) of the slowest joint to brake; infinite at rest.
#[must_use]
pub fn braking_rate(rate: &Joints, accel: &Joints) -> f64 {
    (0..6)
        .filter(|&j| rate[j] != 0.0)
        .map(|j| accel[j] / rate[j].abs())
        .fold(f64::INFINITY, f64::min)
}

/// The fastest approach (m/s) the envelope allows with `room` metres left, for rates braking at
/// `beta` (1/s) after `latency` seconds: zero when there is no room.
#[must_use]
pub fn envelope_speed(room: f64, beta: f64, latency: f64) -> f64 {
    stopping_speed(room, ENVELOPE_SHARE * beta, latency)
}

/// The fastest approach (m/s) from which the arm, braking at rate `beta` (1/s, so that a pair
/// approaching at u decelerates at β·u) after `latency` seconds, stops within `room` metres:
/// zero when there is no room.
#[must_use]
pub fn stopping_speed(room: f64, beta: f64, latency: f64) -> f64 {
    if room <= 0.0 {
        return 0.0;
    }
    room / (latency + 1.0 / (2.0 * beta))
}

/// The joints' full acceleration over the share the reference plans with: how much harder than
/// planned the reference may brake where the envelope is broken.
pub const FULL_OVER_PLANNED: f64 = 1.0 / super::reference::PLANNING_ACCEL_FRACTION;

/// A limit as the coordination level keeps it through the period.
#[derive(Debug, Clone, Copy)]
struct Guarded {
    limit: Limit,
    /// The deceleration along the normal that the least change of the rates meeting this limit
    /// can make within every joint's acceleration, m/s².
    decel: f64,
    /// How far the reference has approached the pair since the limit was taken, metres.
    travelled: f64,
}

/// The work cell's limits on the rates for one strategy period, with what each allows.
#[derive(Debug, Clone)]
pub struct Envelope {
    guarded: Vec<Guarded>,
    accel: Joints,
    latency: f64,
}

impl Envelope {
    /// An envelope for joints of accelerations `accel` (rad/s²), with `latency` seconds between
    /// two takings of the distances.
    #[must_use]
    pub fn new(accel: Joints, latency: f64) -> Self {
        // Room for every limit a tick may make: the real-time thread never grows it.
        Self { guarded: Vec::with_capacity(crate::cell::damper::LIMITS_KEPT), accel, latency }
    }

    /// The limits for the coming period (none: the cell is clear). Allocates nothing once the
    /// buffer has grown.
    pub fn set(&mut self, limits: &[Limit]) {
        self.guarded.clear();
        let accel = self.accel;
        self.guarded.extend(limits.iter().map(|&limit| {
            let norm2 = limit.a.norm_squared();
            let decel = (0..6)
                .filter(|&j| limit.a[j].abs() > 1e-12)
                .map(|j| accel[j] * norm2 / limit.a[j].abs())
                .fold(f64::INFINITY, f64::min);
            Guarded { limit, decel, travelled: 0.0 }
        }));
    }

    /// Whether there is no limit.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.guarded.is_empty()
    }

    /// The approach (m/s) that limit `g` allows from `previous` (the last substep's rates) for
    /// rates braking at `beta`, over a substep of `h` seconds.
    fn allowed(&self, g: &Guarded, previous: &Joints, beta: f64, h: f64) -> f64 {
        let room = g.limit.room - g.travelled;
        let braking = envelope_speed(room, beta, self.latency);
        // The damper's law, reached from the last approach within the budget.
        let was = -g.limit.a.dot(previous);
        let shaped = (-g.limit.bound).max(was - g.decel * h);
        // Never cut faster than the joints can brake; negative (the pair to be opened) only
        // within the arrival margin.
        braking.min(shaped).max(was - g.decel * h * FULL_OVER_PLANNED)
    }

    /// `rate` within every limit, from `previous`: projected onto them when `slide` (a stick's
    /// motion slides along an obstacle; the arm's own pairs still slow it as a whole), else the
    /// whole of it slowed; unchanged when it meets them all.
    #[must_use]
    pub fn apply(&self, rate: &Joints, previous: &Joints, h: f64, slide: bool) -> Joints {
        if slide {
            if rate.amax() < 1e-12 {
                // Still: nothing moves the arm by itself.
                return *rate;
            }
            let beta = braking_rate(rate, &self.accel);
            // Slid along obstacles. (An own pair within the arrival margin is not pushed open by
            // the projection: that moves the wrist faster than it follows, a fault in the soak;
            // slowed, the motion holds it there, short of the stop distance.)
            let bounds = self
                .guarded
                .iter()
                .filter(|g| g.limit.slides)
                .map(|g| (g.limit.a, -self.allowed(g, previous, beta, h)));
            let slid = projected(rate, &bounds);
            // Then every limit again on what was slid, at its own braking rate: the projection
            // may have moved the motion onto joints that brake more slowly, and left a hair over
            // (its sweeps are finite); the arm's own pairs slow it as a whole.
            return self.slowed(&slid, previous, h, |_| true);
        }
        self.slowed(rate, previous, h, |_| true)
    }

    /// `rate` slowed as a whole so that it meets the limits `which` picks, from `previous`.
    fn slowed(
        &self,
        rate: &Joints,
        previous: &Joints,
        h: f64,
        which: impl Fn(&Guarded) -> bool,
    ) -> Joints {
        let beta = braking_rate(rate, &self.accel);
        // Slowed as a whole, the motion brakes at β of the last rates per unit of rate: the
        // approach of each pair from the last substep, within the planned and the full budget.
        let beta_was = braking_rate(previous, &self.accel);
        let mut scale: f64 = 1.0;
        for g in self.guarded.iter().filter(|g| which(g)) {
            let approach = -g.limit.a.dot(rate);
            if approach <= 0.0 || approach <= self.allowed(g, previous, beta, h).max(0.0) {
                continue;
            }
            // Slowed by s, the approach is s·u and the braking rate β/s: the largest s with
            // s·u ≤ room / (T + s/(2·share·β)), and no faster than the damper's law.
            let room = g.limit.room - g.travelled;
            let braking = if room <= 0.0 {
                0.0
            } else {
                let a = approach / (2.0 * ENVELOPE_SHARE * beta);
                let b = approach * self.latency;
                (-b + (b * b + 4.0 * a * room).sqrt()) / (2.0 * a)
            };
            let was = (-g.limit.a.dot(previous)).max(0.0);
            let shaped = (-g.limit.bound).max(was * (1.0 - beta_was * h)) / approach;
            // Never slowed faster than the joints can brake.
            let fastest = was * (1.0 - beta_was * h * FULL_OVER_PLANNED).max(0.0) / approach;
            scale = scale.min(braking.min(shaped).max(fastest));
        }
        rate * scale.clamp(0.0, 1.0)
    }

    /// Counts the substep's motion toward each pair (`rate` for `h` seconds).
    pub fn advance(&mut self, rate: &Joints, h: f64) {
        for g in &mut self.guarded {
            g.travelled -= g.limit.a.dot(rate) * h;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limit(room: f64, bound: f64) -> Limit {
        Limit { a: Joints::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0), bound, room, slides: true }
    }

    #[test]
    fn the_envelope_lets_the_stop_fit_in_the_room() {
        // Braking at β·share·u from u after the latency: u·T + u²/(2·a) is the room.
        let (room, beta, t) = (0.3, 2.0, 0.02);
        let u = envelope_speed(room, beta, t);
        let a = ENVELOPE_SHARE * beta * u;
        assert!((u * t + u * u / (2.0 * a) - room).abs() < 1e-12, "{u}");
        assert!(envelope_speed(-0.01, beta, t).abs() < 1e-15);
    }

    #[test]
    fn a_fast_approach_is_slowed_in_time_within_the_envelope() {
        let accel = Joints::repeat(4.0);
        let mut envelope = Envelope::new(accel, 0.02);
        // 100 mm of room, far outside the damper's band (its law allows 0.2 m/s).
        envelope.set(&[limit(0.1, -0.2)]);
        let rate = Joints::new(-2.0, 1.0, 0.0, 0.0, 0.0, 0.0);
        let out = envelope.apply(&rate, &rate, 0.001, false);
        let s = out[0] / rate[0];
        assert!((out[1] / rate[1] - s).abs() < 1e-12, "the path kept: {out}");
        // The envelope is broken (2 m/s with 100 mm left): braked at the joints' full
        // acceleration (β = 2/s at 0.8 of it), not cut to what the envelope allows.
        assert!((s - (1.0 - 2.0 * 0.001 / 0.8)).abs() < 1e-12, "{s}");
        // Where it has room, the approach is brought under it.
        envelope.set(&[limit(0.8, -0.2)]);
        let slow = Joints::new(-0.9, 0.45, 0.0, 0.0, 0.0, 0.0);
        let out = envelope.apply(&slow, &slow, 0.001, false);
        let beta = braking_rate(&out, &accel);
        assert!(-out[0] <= envelope_speed(0.8, beta, 0.02) + 1e-9, "{out}");
        assert!(-out[0] > 0.8, "slowed no more than it has to: {out}");
    }

    #[test]
    fn a_sticks_motion_slides_along_an_obstacle_and_slows_whole_at_the_arms_own_fold() {
        let accel = Joints::repeat(4.0);
        let mut envelope = Envelope::new(accel, 0.02);
        let rate = Joints::new(-2.0, 1.0, 0.0, 0.0, 0.0, 0.0);
        // An obstacle's pair: the approach cut, the rest kept (it slides).
        envelope.set(&[limit(0.1, -0.2)]);
        let slid = envelope.apply(&rate, &rate, 0.001, true);
        assert!(slid[0] > rate[0] && (slid[1] - rate[1]).abs() < 1e-12, "{slid}");
        // One of the arm's own pairs: the whole motion slowed, its direction kept.
        envelope.set(&[Limit { slides: false, ..limit(0.1, -0.2) }]);
        let slowed = envelope.apply(&rate, &rate, 0.001, true);
        let s = slowed[0] / rate[0];
        assert!(s < 1.0 && (slowed[1] / rate[1] - s).abs() < 1e-12, "{slowed}");
    }

    #[test]
    fn a_slid_motion_is_judged_at_its_own_braking_rate() {
        // The projection moves a fast joint's motion partly onto a slow one (accelerations 10 and
        // 1 rad/s²): the slid rates brake more slowly than the stick's, and must fit the room at
        // their own braking rate.
        let accel = Joints::new(10.0, 1.0, 4.0, 4.0, 4.0, 4.0);
        let mut envelope = Envelope::new(accel, 0.02);
        let a = Joints::new(-1.0, 1.0, 0.0, 0.0, 0.0, 0.0);
        envelope.set(&[Limit { a, bound: f64::NEG_INFINITY, room: 0.01, slides: true }]);
        let rate = Joints::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        let out = envelope.apply(&rate, &Joints::zeros(), 0.001, true);
        let approach = -a.dot(&out);
        let beta = braking_rate(&out, &accel);
        assert!(approach > 0.0, "still moving: {out}");
        assert!(approach <= envelope_speed(0.01, beta, 0.02) + 1e-9, "{approach} m/s at β {beta}");
    }

    #[test]
    fn the_dampers_law_is_reached_within_the_budget() {
        let accel = Joints::repeat(4.0);
        let mut envelope = Envelope::new(accel, 0.02);
        // Plenty of room for the braking: only the damper's law binds, reached at 4 m/s² a step.
        envelope.set(&[limit(5.0, -0.2)]);
        let rate = Joints::new(-1.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        let out = envelope.apply(&rate, &rate, 0.001, true);
        assert!((out[0] + 1.0 - 0.004).abs() < 1e-12, "{out}");
    }

    #[test]
    fn within_the_stop_distance_only_backing_away_is_free() {
        let mut envelope = Envelope::new(Joints::repeat(4.0), 0.02);
        envelope.set(&[limit(-0.001, 0.0)]);
        let toward = Joints::new(-0.1, 0.0, 0.0, 0.0, 0.0, 0.0);
        let still = Joints::zeros();
        // From rest, no approach at all.
        assert!(envelope.apply(&toward, &still, 0.001, true)[0].abs() < 1e-15);
        assert!(envelope.apply(&toward, &still, 0.001, false)[0].abs() < 1e-15);
        // Approaching already, braked at the joints' full acceleration (4 / 0.8), not cut.
        let full = 0.1 - 4.0 / 0.8 * 0.001;
        assert!((envelope.apply(&toward, &toward, 0.001, true)[0] + full).abs() < 1e-12);
        assert!((envelope.apply(&toward, &toward, 0.001, false)[0] + full).abs() < 1e-12);
        assert_eq!(envelope.apply(&-toward, &-toward, 0.001, false), -toward);
    }

    #[test]
    fn the_room_shrinks_with_the_motion_of_the_period() {
        let mut envelope = Envelope::new(Joints::repeat(4.0), 0.02);
        envelope.set(&[limit(0.05, -0.2)]);
        let rate = Joints::new(-0.2, 0.0, 0.0, 0.0, 0.0, 0.0);
        for _ in 0..200 {
            envelope.advance(&rate, 0.001);
        }
        // 40 mm travelled of the 50: 10 mm left.
        let room = envelope.guarded[0].limit.room - envelope.guarded[0].travelled;
        assert!((room - 0.01).abs() < 1e-12, "{room}");
    }
}
