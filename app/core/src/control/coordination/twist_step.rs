//! The change of the reference's twist within the joints' acceleration limits, made along the
//! twist rather than in joint space. Between two substeps the reference goes from the twist it
//! moves by toward the twist it is asked for: the rates are interpolated between the rates of
//! those two twists at the present pose, as far as the joints' acceleration allows. Every
//! intermediate rate vector is then the inversion of an intermediate twist, so a turn keeps its
//! centre and a line its direction while the arm speeds up or slows down. (Scaling the change of
//! the rates alone keeps the joint-space direction of the last substep: when braking a turn, the
//! joints went on along that direction while the pose changed under them, and the centre drifted
//! by millimetres.)

use super::setpoint::Twist;
use crate::robot::{ArmPose, Joints};

/// The twist the joint rates `rates` give point `a` (in R0) at the pose.
#[must_use]
pub fn twist_of_rates(pose: &ArmPose, a: &nalgebra::Point3<f64>, rates: &Joints) -> Twist {
    let v = pose.jacobian_at(a) * rates;
    Twist { linear: v.fixed_rows::<3>(0).into(), angular: v.fixed_rows::<3>(3).into() }
}

/// The twist `twist` of point `from` carried to point `to` of the same body (both in R0).
#[must_use]
pub fn carried(twist: &Twist, from: &nalgebra::Point3<f64>, to: &nalgebra::Point3<f64>) -> Twist {
    Twist { linear: twist.linear + twist.angular.cross(&(to - from)), angular: twist.angular }
}

/// The largest x in [0, 1] for which `base + x·direction` stays within `budget` of `previous` on
/// every joint, or `None` when no x does.
fn furthest(previous: &Joints, base: &Joints, direction: &Joints, budget: &Joints) -> Option<f64> {
    let (mut low, mut high): (f64, f64) = (0.0, 1.0);
    for i in 0..6 {
        let offset = base[i] - previous[i];
        if direction[i] == 0.0 {
            if offset.abs() > budget[i] {
                return None;
            }
            continue;
        }
        let a = (-budget[i] - offset) / direction[i];
        let b = (budget[i] - offset) / direction[i];
        low = low.max(a.min(b));
        high = high.min(a.max(b));
    }
    (low <= high).then_some(high)
}

/// How far beyond its acceleration budget a step may go where none within it serves (the budget
/// is `PLANNING_ACCEL_FRACTION` of what the drives can do): a twist that rides the edge of its
/// budget may need a hair more on the next substep.
pub const BUDGET_OVERSHOOT: f64 = 1.2;

/// [`furthest`] within the budget, or else within the least inflation of it (up to
/// [`BUDGET_OVERSHOOT`]) that admits some x.
fn furthest_inflated(
    previous: &Joints,
    base: &Joints,
    direction: &Joints,
    budget: &Joints,
) -> Option<f64> {
    if let Some(x) = furthest(previous, base, direction, budget) {
        return Some(x);
    }
    furthest(previous, base, direction, &(budget * BUDGET_OVERSHOOT))?;
    let (mut low, mut high) = (1.0, BUDGET_OVERSHOOT);
    for _ in 0..24 {
        let middle = 0.5 * (low + high);
        if furthest(previous, base, direction, &(budget * middle)).is_some() {
            high = middle;
        } else {
            low = middle;
        }
    }
    furthest(previous, base, direction, &(budget * high))
}

/// The largest λ in [0, 1] for which `from + λ·(to − from)` stays within `budget` of `previous`
/// on every joint (the change one substep's acceleration allows), or `None` when none does even
/// with the budget inflated by [`BUDGET_OVERSHOOT`]: the pose changes so fast under the present
/// twist that the joints cannot follow any of these.
#[must_use]
pub fn twist_step(previous: &Joints, from: &Joints, to: &Joints, budget: &Joints) -> Option<f64> {
    furthest_inflated(previous, from, &(to - from), budget)
}

/// Where no step toward the new twist serves: the largest μ in [0, 1] for which `μ·from` stays
/// within `budget` of `previous` on every joint (the turn slowed as little as the joints' drives
/// need: near a wrist singularity keeping a turn asks the wrist's joints for ever more
/// acceleration, and a slower turn asks less), or `None` when no slowing does, even with the
/// budget inflated by [`BUDGET_OVERSHOOT`].
#[must_use]
pub fn slowed(previous: &Joints, from: &Joints, budget: &Joints) -> Option<f64> {
    furthest_inflated(previous, &Joints::zeros(), from, budget)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_step_goes_as_far_as_the_worst_joint_allows() {
        let previous = Joints::from([1.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        // Keeping the twist needs a change of 0.05 on joint 2; the new twist, a fall of 1.0 on
        // joint 1: 0.1 of budget leaves λ = 0.1 on joint 1 and (0.1 − 0.05)/0.5 = 0.1 on joint 2.
        let from = Joints::from([1.0, 0.05, 0.0, 0.0, 0.0, 0.0]);
        let to = Joints::from([0.0, 0.55, 0.0, 0.0, 0.0, 0.0]);
        let lambda = twist_step(&previous, &from, &to, &Joints::repeat(0.1)).unwrap_or(-1.0);
        assert!((lambda - 0.1).abs() < 1e-12, "{lambda}");
        let to = Joints::from([0.95, 0.05, 0.0, 0.0, 0.0, 0.0]);
        assert_eq!(twist_step(&previous, &from, &to, &Joints::repeat(0.1)), Some(1.0));
        // Keeping the twist would take joint 2 beyond its budget (0.2 of 0.1): a step toward
        // the new twist brings it back within, from λ = 0.5 to 1 toward 0, from 0.25 to 0.75
        // toward −0.2, and never toward 0.4.
        let from = Joints::from([1.0, 0.2, 0.0, 0.0, 0.0, 0.0]);
        let to = Joints::from([1.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        let lambda = twist_step(&previous, &from, &to, &Joints::repeat(0.1)).unwrap_or(-1.0);
        assert!((lambda - 1.0).abs() < 1e-12, "{lambda}");
        let to = Joints::from([1.0, -0.2, 0.0, 0.0, 0.0, 0.0]);
        let lambda = twist_step(&previous, &from, &to, &Joints::repeat(0.1)).unwrap_or(-1.0);
        assert!((lambda - 0.75).abs() < 1e-12, "{lambda}");
        let to = Joints::from([1.0, 0.4, 0.0, 0.0, 0.0, 0.0]);
        assert_eq!(twist_step(&previous, &from, &to, &Joints::repeat(0.1)), None);
        // On the edge: keeping the twist takes 0.11 of 0.1, and the step toward the new twist
        // adds to it; the least inflation that serves (1.1) is taken, at λ = 0.
        let from = Joints::from([1.0, 0.11, 0.0, 0.0, 0.0, 0.0]);
        let lambda = twist_step(&previous, &from, &to, &Joints::repeat(0.1)).unwrap_or(-1.0);
        assert!(lambda.abs() < 1e-6, "{lambda}");
    }

    #[test]
    fn a_twist_the_joints_cannot_keep_is_slowed_as_little_as_they_need() {
        // Keeping the twist asks joint 4 for 2.4 → 3.0 in one substep, 0.2 allowed: μ = 2.6/3.
        let previous = Joints::from([0.5, 0.0, 0.0, 2.4, 0.0, 0.0]);
        let from = Joints::from([0.5, 0.0, 0.0, 3.0, 0.0, 0.0]);
        let budget = Joints::repeat(0.2);
        let mu = slowed(&previous, &from, &budget).unwrap_or(-1.0);
        assert!((mu - 2.6 / 3.0).abs() < 1e-12, "{mu}");
        // Joint 1 then changes by 0.5·(1 − μ) ≈ 0.07, within its budget.
        assert!((from[0] * mu - previous[0]).abs() <= 0.2);
        // One joint must speed up while another cannot slow down enough: no slowing serves.
        let from = Joints::from([2.0, 0.0, 0.0, 3.0, 0.0, 0.0]);
        let previous = Joints::from([2.5, 0.0, 0.0, 2.4, 0.0, 0.0]);
        assert_eq!(slowed(&previous, &from, &budget), None);
    }
}
