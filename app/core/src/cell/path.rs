//! Automatic motions checked against the cell before they start (SPEC §7): the path a COINCI
//! takes (its guided point on the straight line, the attitude turning uniformly, the joints on
//! the inverse kinematics' branch nearest the last sample) or an ARTIC takes (the straight line
//! in joint space) is sampled, and a motion that would bring a pair within the stop distance, or
//! closer than it already is inside it, is refused with the pair, the place along the path and
//! the distance; a sample the inverse kinematics cannot reach is refused too (nothing checked
//! it: the controller would take the path its own way). While it runs, the damper still acts.

use super::proximity::{Monitor, Proximity};
use crate::control::periods::periods_in;
use crate::control::runtime::Motion;
use crate::robot::{ArmModel, IkSolver, Joints};

/// The longest step between two samples of a path: of the guided point, metres; of a joint,
/// radians.
const STEP_M: f64 = 0.005;
const STEP_RAD: f64 = 0.01;
/// The most samples of a path.
const MOST_SAMPLES: usize = 800;
/// A pair inside the stop distance may come this much closer (measurement noise), metres.
const SLACK_M: f64 = 1e-3;

/// Where a path would come too near.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PathClash {
    /// The pair and its distance there.
    pub near: Proximity,
    /// How far along the path, 0 to 1.
    pub along: f64,
}

/// Why a path is refused.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum PathRefusal {
    /// A pair would come too near.
    Clash(PathClash),
    /// A sample of the path has no solution within the joint limits near the last one.
    Unreachable {
        /// How far along the path, 0 to 1.
        along: f64,
    },
}

/// How many steps of at most about `step` cover `length`, within 1 and [`MOST_SAMPLES`].
fn sample_count(length: f64, step: f64) -> usize {
    let n = periods_in(length, step) + 1;
    usize::try_from(n).unwrap_or(MOST_SAMPLES).clamp(1, MOST_SAMPLES)
}

/// The joint positions along `motion` from `start`, sampled; `Ok(None)` for a motion without a
/// path of its own (the sticks).
///
/// # Errors
/// How far along the path the first sample lies that the solver cannot reach.
fn samples(
    model: &ArmModel,
    ik: &IkSolver,
    start: &Joints,
    motion: &Motion,
) -> Result<Option<Vec<Joints>>, f64> {
    match motion {
        Motion::Joints(goal) => {
            let n = sample_count((goal.q - start).amax(), STEP_RAD);
            Ok(Some((0..=n).map(|i| start + (goal.q - start) * (i as f64 / n as f64)).collect()))
        }
        Motion::Coincide(goal) => {
            let pose = model.forward(start);
            let from = pose.point_in_world(&goal.point_in_ra);
            let turn = pose.rotation().angle_to(&goal.rotation);
            let n =
                sample_count((goal.target - from).norm(), STEP_M).max(sample_count(turn, STEP_RAD));
            let mut q = *start;
            let mut out = vec![q];
            for i in 1..=n {
                let t = i as f64 / n as f64;
                let point = from + (goal.target - from) * t;
                let rotation = pose.rotation().slerp(&goal.rotation, t);
                let ra = ArmModel::ra_for_point(&point, &rotation, &goal.point_in_ra);
                q = ik.nearest(&ra, &q).ok_or(t)?.q;
                out.push(q);
            }
            Ok(Some(out))
        }
        Motion::Sticks(_) => Ok(None),
    }
}

/// Checks the path of `motion` from `start`: the first place where a pair comes within the stop
/// distance (or closer than it started, inside it), or that the solver cannot reach.
///
/// # Errors
/// [`PathRefusal`]: the pair, where along the path, how near; or where it cannot be reached.
pub fn check_path(
    monitor: &Monitor,
    model: &ArmModel,
    ik: &IkSolver,
    start: &Joints,
    motion: &Motion,
) -> Result<(), PathRefusal> {
    let path =
        samples(model, ik, start, motion).map_err(|along| PathRefusal::Unreachable { along })?;
    let Some(path) = path else { return Ok(()) };
    let stop = monitor.stop_distance();
    let at_start = monitor.proximities(model, start);
    let last = path.len().saturating_sub(1).max(1) as f64;
    for (i, q) in path.iter().enumerate().skip(1) {
        for near in monitor.proximities(model, q) {
            if near.distance >= stop {
                break; // nearest first
            }
            if near.distance >= monitor.stop_for(near.body, near.other) {
                continue; // the arm's own pairs at the default's stop distance at most
            }
            let before = at_start
                .iter()
                .find(|p| p.body == near.body && p.other == near.other)
                .map_or(f64::INFINITY, |p| p.distance);
            if near.distance < before - SLACK_M {
                return Err(PathRefusal::Clash(PathClash { near, along: i as f64 / last }));
            }
        }
    }
    Ok(())
}
