//! The reachable range of a coordination in mode P, computed, not guessed: the closed-form IK
//! is sampled along the line (or about the axis), following the arm's present configuration
//! branch, until no solution within the joint limits continues it.

use nalgebra::{Point3, Unit, UnitQuaternion, Vector3};

use crate::robot::{ArmModel, IkSolver, Joints};

/// Step along a line, metres.
const LINE_STEP_M: f64 = 0.005;
/// Farthest a line is followed, metres.
const LINE_LIMIT_M: f64 = 4.0;
/// Step about an axis, radians (1°).
const TURN_STEP_RAD: f64 = 0.017_453_292_519_943_295;
/// A turn in mode P spans at most ±180°.
const TURN_LIMIT_RAD: f64 = std::f64::consts::PI;
/// A step whose nearest solution moves a joint more than this has left the branch (15°).
const BRANCH_JUMP_RAD: f64 = 0.261_799_387_799_149_4;

/// How far the pose family `pose_at(s)` can go in each direction from s = 0, following the branch
/// from `q`: (below ≤ 0, above ≥ 0), in the family's parameter.
fn range(
    model: &ArmModel,
    q: &Joints,
    step: f64,
    limit: f64,
    pose_at: impl Fn(f64) -> nalgebra::Isometry3<f64>,
) -> (f64, f64) {
    let Ok(solver) = IkSolver::new(model) else { return (0.0, 0.0) };
    let mut ends = [0.0; 2];
    for (k, sign) in [-1.0, 1.0].into_iter().enumerate() {
        let mut previous = *q;
        let mut reached = 0.0;
        let mut s = step;
        while s <= limit + 1e-12 {
            let next =
                solver.solve(&pose_at(sign * s)).ok().and_then(|sols| sols.nearest_to(&previous));
            match next {
                Some(sol) if (sol.q - previous).amax() < BRANCH_JUMP_RAD => {
                    previous = sol.q;
                    reached = s;
                }
                _ => break,
            }
            s += step;
        }
        ends[k] = sign * reached;
    }
    (ends[0], ends[1])
}

/// The reachable part of the line through `start` along the unit `direction`, for the OT point
/// `point_in_ra` at attitude `rotation`: (below ≤ 0, above ≥ 0), metres.
#[must_use]
pub fn line_range(
    model: &ArmModel,
    q: &Joints,
    point_in_ra: &Vector3<f64>,
    start: &Point3<f64>,
    direction: &Vector3<f64>,
    rotation: &UnitQuaternion<f64>,
) -> (f64, f64) {
    range(model, q, LINE_STEP_M, LINE_LIMIT_M, |t| {
        ArmModel::ra_for_point(&(start + direction * t), rotation, point_in_ra)
    })
}

/// The reachable turn about the unit `axis` through the OT point `centre_in_ra` (at `centre` in
/// R0), from attitude `rotation`: (below ≤ 0, above ≥ 0), radians, at most ±180°.
#[must_use]
pub fn turn_range(
    model: &ArmModel,
    q: &Joints,
    centre_in_ra: &Vector3<f64>,
    centre: &Point3<f64>,
    axis: &Vector3<f64>,
    rotation: &UnitQuaternion<f64>,
) -> (f64, f64) {
    let axis = Unit::new_normalize(*axis);
    range(model, q, TURN_STEP_RAD, TURN_LIMIT_RAD, |a| {
        ArmModel::ra_for_point(
            centre,
            &(UnitQuaternion::from_axis_angle(&axis, a) * rotation),
            centre_in_ra,
        )
    })
}
