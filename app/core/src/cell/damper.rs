//! The velocity damper (after Faverjon & Tournassoud, 1987): inside the influence distance d_i
//! the speed at which a body's nearest point approaches what it is near, along the separation
//! normal, may not exceed ξ·√((d − d_s)/(d_i − d_s)); at d_s and below it may not approach at
//! all. The square root makes the approach one of constant deceleration, ξ²/(2·(d_i − d_s)),
//! that comes to rest at d_s in a finite time (their linear law only tends to it, the arm
//! creeping on for seconds).
//! Each pair gives one linear limit on the joint rates, aᵀ·q̇ ≥ b, with a = Jᵀ·n (J the
//! positional Jacobian of the body's nearest point, less the other body's for a pair of the arm
//! with itself), and the room left before d_s, from which the coordination level bounds the
//! approach by what the arm can brake ([`crate::control::coordination::envelope`]): pairs come
//! from as far as the braking takes, not from d_i alone. The coordination level meets the limits
//! by projection (a stick's motion slides along, only the approach cut) or by slowing the whole
//! motion in time (an automatic motion keeps its path).

use nalgebra::{Point3, Vector3};

use super::proximity::{HELD, Monitor, Other, Proximity};
use crate::robot::{ArmPose, Joints};

/// The damper's speed at the influence distance, m/s (ξ).
pub const APPROACH_SPEED_M_S: f64 = 0.2;

/// How far outside d_s an approach comes to rest, metres: within a period the room left is
/// predicted to first order, and the nearest point moving over a turning body may carry the
/// reference some micrometres past the prediction; stopping this short keeps it outside d_s.
pub const ARRIVAL_M: f64 = 2e-4;

/// How fast a pair carried within [`ARRIVAL_M`] of d_s is opened again by a motion that slides
/// along it, per second of what it is within.
pub const RECOVERY_PER_S: f64 = 5.0;

/// One limit on the joint rates: `a · q̇ ≥ bound` (m/s along the normal), and the room left.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limit {
    /// The rates' weights: the speed along the normal that each joint gives, m/s per rad/s.
    pub a: Joints,
    /// The lowest speed along the normal the damper's law allows (negative: an approach), m/s;
    /// positive within [`ARRIVAL_M`] of d_s (the pair to be opened again), minus infinity beyond
    /// d_i (where only the braking bounds it).
    pub bound: f64,
    /// The pair's distance less d_s and [`ARRIVAL_M`] when it was taken, metres (negative:
    /// within it).
    pub room: f64,
    /// Whether a stick's motion may slide along it (projected off the normal): an obstacle's
    /// pair. A pair of two of the arm's bodies (the held part's too) slows the whole motion
    /// instead: sliding along the arm's own fold would change what the motion is (a rotation
    /// would leave its centre).
    pub slides: bool,
}

/// The most limits a strategy tick may make, with room to spare: every body against every
/// obstacle and every other body, at the reference and at the measured joints, and as many again
/// for the arm's pieces against its own bodies (buffers of this size are never grown in the
/// real-time loop).
pub const LIMITS_KEPT: usize = 4 * (HELD + 1) * (crate::cell::model::MAX_OBSTACLES + 8);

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

/// The limits the proximities at `pose` put on the joint rates, added to `out`; each pair's d_s
/// and d_i are those `monitor` judges it against. Allocates nothing once `out` has grown.
pub fn limits_into(pose: &ArmPose, near: &[Proximity], monitor: &Monitor, out: &mut Vec<Limit>) {
    for p in near {
        let (stop, influence) =
            (monitor.stop_for(p.body, p.other), monitor.influence_for(p.body, p.other));
        let mine = point_jacobian(pose, p.body, &p.point);
        let theirs = match p.other {
            Other::Body(i) => point_jacobian(pose, i, &p.other_point),
            Other::Obstacle(_) => [Vector3::zeros(); 6],
        };
        let a = Joints::from_fn(|j, _| (mine[j] - theirs[j]).dot(&p.normal));
        if a.norm() < 1e-9 {
            continue;
        }
        // Beyond d_i only the braking bounds the approach (the pairs come from as far as it).
        let room = p.distance - stop - ARRIVAL_M;
        let bound = if room <= 0.0 {
            // Carried within it (a slide's curvature, which the rates' first order does not
            // see): a motion opens it again.
            -room * RECOVERY_PER_S
        } else if p.distance > influence {
            f64::NEG_INFINITY
        } else {
            -APPROACH_SPEED_M_S * (room / (influence - stop)).sqrt()
        };
        // Only an obstacle is slid along: a pair of two of the arm's bodies (the held part's
        // included, which moves with the gripper) is the arm against itself.
        let slides = matches!(p.other, Other::Obstacle(_));
        out.push(Limit { a, bound, room, slides });
    }
}

/// `rate` changed as little as possible (in the joint rates' norm) so that `a · q̇ ≥ bound` for
/// every `(a, bound)`: cyclic projections, which meet one limit exactly and several to within a
/// hair after a few sweeps. Returns it unchanged when it meets them all.
#[must_use]
pub fn projected(rate: &Joints, limits: &(impl Iterator<Item = (Joints, f64)> + Clone)) -> Joints {
    let mut q = *rate;
    for _ in 0..8 {
        let mut changed = false;
        for (a, bound) in limits.clone() {
            let speed = a.dot(&q);
            if speed < bound {
                q += a * ((bound - speed) / a.norm_squared());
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
        let limit = [(a, -0.1)];
        // Approaching at 0.5 along the normal while sliding at 0.3: the approach is cut to 0.1,
        // the slide kept.
        let rate = Joints::new(-0.5, 0.3, 0.0, 0.0, 0.0, 0.0);
        let out = projected(&rate, &limit.iter().copied());
        assert!((out[0] + 0.1).abs() < 1e-12 && (out[1] - 0.3).abs() < 1e-12, "{out}");
        // Backing away is free.
        let away = Joints::new(0.5, 0.3, 0.0, 0.0, 0.0, 0.0);
        assert_eq!(projected(&away, &limit.iter().copied()), away);
    }

    #[test]
    fn several_limits_are_met_together() {
        let (a1, a2) =
            (Joints::new(1.0, 1.0, 0.0, 0.0, 0.0, 0.0), Joints::new(1.0, -1.0, 0.0, 0.0, 0.0, 0.0));
        let limits = [(a1, 0.0), (a2, 0.0)];
        let out = projected(&Joints::new(-1.0, 0.2, 0.0, 0.0, 0.0, 0.0), &limits.iter().copied());
        assert!(a1.dot(&out) > -1e-3 && a2.dot(&out) > -1e-3, "{out}");
    }
}
