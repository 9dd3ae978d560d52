//! Joint limits in the coordination level, each applied as one scale factor on the whole rate
//! vector (the path keeps its shape):
//! - speed: no joint above its speed limit;
//! - acceleration: the change of the rates from one substep to the next within what the drives
//!   can follow (this also makes a stop a maximum-deceleration stop, not a jump);
//! - position: motion toward a limit brakes on the curve v ≤ √(2·a·d) and stops at a soft limit a
//!   little inside the mechanical one, so the lagging arm never reaches the stop. The whole rate
//!   vector brakes with the joint nearing its limit, so `a` is the deceleration that keeps every
//!   joint within its own acceleration (a fast joint beside a slow one that nears its limit would
//!   otherwise brake beyond what its drive can follow).

use crate::robot::Joints;

/// The soft limits lie this far inside the joint limits, radians (0.2°).
pub const SOFT_LIMIT_MARGIN_RAD: f64 = 0.003_490_658_503_988_659;

/// The factor in (0, 1] that brings every |q̇ᵢ| within its limit.
#[must_use]
pub fn speed_limit_scale(rates: &Joints, limits: &Joints) -> f64 {
    let worst = rates.iter().zip(limits.iter()).map(|(r, l)| r.abs() / l).fold(0.0, f64::max);
    if worst > 1.0 { 1.0 / worst } else { 1.0 }
}

/// The rates reached from `previous` toward `wanted` in one step of `h` seconds, the change
/// scaled as one vector so that no joint accelerates beyond `accel`.
#[must_use]
pub fn accel_limited(previous: &Joints, wanted: &Joints, accel: &Joints, h: f64) -> Joints {
    let change = wanted - previous;
    let worst = change.iter().zip(accel.iter()).map(|(c, a)| c.abs() / (a * h)).fold(0.0, f64::max);
    if worst > 1.0 { previous + change / worst } else { *wanted }
}

/// The factor in [0, 1] that keeps the reference braking toward, and stopping at, the soft
/// limits, and the joint (0-based) that sets it when it is below 1.
#[must_use]
pub fn position_limit_scale(
    q: &Joints,
    rates: &Joints,
    dt_secs: f64,
    (min, max): (&Joints, &Joints),
    accel: &Joints,
) -> (f64, Option<usize>) {
    let mut scale = 1.0;
    let mut joint = None;
    // The vector's deceleration, per unit of rate: the slowest joint to brake sets it.
    let braking = (0..6)
        .filter(|&j| rates[j] != 0.0)
        .map(|j| accel[j] / rates[j].abs())
        .fold(f64::INFINITY, f64::min);
    for i in 0..6 {
        let speed = rates[i].abs();
        if speed == 0.0 {
            continue;
        }
        let room = if rates[i] > 0.0 {
            max[i] - SOFT_LIMIT_MARGIN_RAD - q[i]
        } else {
            q[i] - (min[i] + SOFT_LIMIT_MARGIN_RAD)
        }
        .max(0.0);
        let allowed = (room / dt_secs).min((2.0 * braking * speed * room).sqrt());
        let s = (allowed / speed).min(1.0);
        if s < scale {
            scale = s;
            joint = Some(i);
        }
    }
    (scale, joint)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fastest_joint_sets_the_speed_scale() {
        let rates = Joints::from([1.0, -4.0, 0.0, 0.0, 0.0, 0.0]);
        let limits = Joints::repeat(2.0);
        assert!((speed_limit_scale(&rates, &limits) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn acceleration_is_limited_as_one_vector() {
        let previous = Joints::zeros();
        let wanted = Joints::from([2.0, 1.0, 0.0, 0.0, 0.0, 0.0]);
        let got = accel_limited(&previous, &wanted, &Joints::repeat(10.0), 0.01);
        assert!((got[0] - 0.1).abs() < 1e-12 && (got[1] - 0.05).abs() < 1e-12, "{got}");
    }

    #[test]
    fn motion_brakes_toward_a_limit_stops_short_of_it_and_may_leave_it() {
        let (min, max) = (Joints::repeat(-1.0), Joints::repeat(1.0));
        let accel = Joints::repeat(5.0);
        let rates = Joints::from([0.0, 0.0, 0.0, 2.0, 0.0, 0.0]);
        let mut q = Joints::zeros();
        q[3] = 0.9;
        let (s, j) = position_limit_scale(&q, &rates, 0.001, (&min, &max), &accel);
        let room: f64 = 0.1 - SOFT_LIMIT_MARGIN_RAD;
        assert!((s * 2.0 - (2.0 * 5.0 * room).sqrt()).abs() < 1e-9, "braking curve: {s}");
        assert_eq!(j, Some(3));
        q[3] = 1.0 - SOFT_LIMIT_MARGIN_RAD;
        assert_eq!(position_limit_scale(&q, &rates, 0.001, (&min, &max), &accel), (0.0, Some(3)));
        assert_eq!(position_limit_scale(&q, &(-rates), 0.001, (&min, &max), &accel), (1.0, None));
    }

    #[test]
    fn a_fast_joint_beside_the_one_near_its_limit_brakes_within_its_own_acceleration() {
        let (min, max) = (Joints::repeat(-1.0), Joints::repeat(1.0));
        let accel = Joints::repeat(5.0);
        // Joint 4 nears its limit at 1 rad/s while joint 1 runs at 4 rad/s: the vector brakes at
        // 5/4 per unit of rate, joint 4 at 1.25 rad/s², so that joint 1 decelerates at 5.
        let rates = Joints::from([4.0, 0.0, 0.0, 1.0, 0.0, 0.0]);
        let mut q = Joints::zeros();
        q[3] = 0.9;
        let (s, j) = position_limit_scale(&q, &rates, 0.001, (&min, &max), &accel);
        let room: f64 = 0.1 - SOFT_LIMIT_MARGIN_RAD;
        assert!((s - (2.0 * 1.25 * room).sqrt()).abs() < 1e-9, "braking curve: {s}");
        assert_eq!(j, Some(3));
    }
}
