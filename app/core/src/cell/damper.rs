//! The velocity damper (Faverjon & Tournassoud, 1987): inside the influence distance d_i the
//! speed at which a body's nearest point approaches what it is near, along the separation
//! normal, may not exceed ξ·(d − d_s)/(d_i − d_s); at d_s and below it may not approach at all.
//! Each pair gives one linear limit on the joint rates, aᵀ·q̇ ≥ b, with a = Jᵀ·n (J the
//! positional Jacobian of the body's nearest point, less the other body's for a pair of the arm
//! with itself). The rates the coordination level asks for are projected onto these limits,
//! changed as little as possible: only the approach is cut, sliding along and backing away stay
//! as they were, in every coordination.

use nalgebra::{Point3, Vector3};

use super::proximity::{HELD, Other, Proximity};
use crate::robot::{ArmPose, Joints};

/// The damper's speed at the influence distance, m/s (ξ).
pub const APPROACH_SPEED_M_S: f64 = 0.2;

/// One limit on the joint rates: `a · q̇ ≥ bound` (m/s along the normal).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limit {
    /// The rates' weights: the speed along the normal that each joint gives, m/s per rad/s.
    pub a: Joints,
    /// The lowest speed along the normal allowed (negative: an approach), m/s.
    pub bound: f64,
}

/// The linear velocity of `point`, carried by body `body` (0 the base, 1–6 the links, the held
/// part with link 6), per joint rate: a 3×6 map, as its six columns.
fn point_jacobian(pose: &ArmPose, body: usize, point: &Point3<f64>) -> [Vector3<f64>; 6] {
    let link = if body == HELD { 6 } else { body };
    std::array::from_fn(|j| {
        if j < link {
            pose.joint_axis(j).cross(&(point - pose.joint_origin(j)))
        } else {
            Vector3::zeros()
        }
    })
}

/// The limits the proximities at `pose` put on the joint rates; `stop` and `influence` are d_s
/// and d_i, metres.
#[must_use]
pub fn limits(pose: &ArmPose, near: &[Proximity], stop: f64, influence: f64) -> Vec<Limit> {
    let mut out = Vec::with_capacity(near.len());
    for p in near {
        let mine = point_jacobian(pose, p.body, &p.point);
        let theirs = match p.other {
            Other::Body(i) => point_jacobian(pose, i, &p.other_point),
            Other::Obstacle(_) => [Vector3::zeros(); 6],
        };
        let a = Joints::from_fn(|j, _| (mine[j] - theirs[j]).dot(&p.normal));
        if a.norm() < 1e-9 {
            continue;
        }
        let bound = if p.distance <= stop {
            0.0
        } else {
            -APPROACH_SPEED_M_S * ((p.distance - stop) / (influence - stop)).min(1.0)
        };
        out.push(Limit { a, bound });
    }
    out
}

/// `rate` changed as little as possible (in the joint rates' norm) to meet every limit: cyclic
/// projections, which meet one limit exactly and several to within a hair after a few sweeps.
/// Returns it unchanged when it meets them all.
#[must_use]
pub fn damped(rate: &Joints, limits: &[Limit]) -> Joints {
    let mut q = *rate;
    for _ in 0..8 {
        let mut changed = false;
        for l in limits {
            let speed = l.a.dot(&q);
            if speed < l.bound {
                q += l.a * ((l.bound - speed) / l.a.norm_squared());
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    q
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_the_approach_is_cut() {
        let a = Joints::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        let limit = Limit { a, bound: -0.1 };
        // Approaching at 0.5 along the normal while sliding at 0.3: the approach is cut to 0.1,
        // the slide kept.
        let rate = Joints::new(-0.5, 0.3, 0.0, 0.0, 0.0, 0.0);
        let out = damped(&rate, &[limit]);
        assert!((out[0] + 0.1).abs() < 1e-12 && (out[1] - 0.3).abs() < 1e-12, "{out}");
        // Backing away is free.
        let away = Joints::new(0.5, 0.3, 0.0, 0.0, 0.0, 0.0);
        assert_eq!(damped(&away, &[limit]), away);
    }

    #[test]
    fn several_limits_are_met_together() {
        let l1 = Limit { a: Joints::new(1.0, 1.0, 0.0, 0.0, 0.0, 0.0), bound: 0.0 };
        let l2 = Limit { a: Joints::new(1.0, -1.0, 0.0, 0.0, 0.0, 0.0), bound: 0.0 };
        let out = damped(&Joints::new(-1.0, 0.2, 0.0, 0.0, 0.0, 0.0), &[l1, l2]);
        assert!(l1.a.dot(&out) > -1e-3 && l2.a.dot(&out) > -1e-3, "{out}");
    }
}
