//! The reachable range of a coordination in mode P, computed, not guessed: the arm's IK (its
//! closed form, or the numerical search from the previous sample) is sampled along the line (or
//! about the axis), following the arm's present configuration branch, until no solution within
//! the joint limits continues it.
//!
//! Each sample takes the solution nearest to the previous one, among every solution the IK lists,
//! whole-turn aliases included: a joint whose range spans more than a turn (J4, J6 on the RV80) is
//! followed past ±180° on the turn it is on, not wrapped back (which would read as leaving the
//! branch and cut the range there).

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
    let solver = IkSolver::new(model);
    let mut ends = [0.0; 2];
    for (k, sign) in [-1.0, 1.0].into_iter().enumerate() {
        let mut previous = *q;
        let mut reached = 0.0;
        let mut s = step;
        while s <= limit + 1e-12 {
            // The alias nearest to the previous configuration: the same branch, on the same turns.
            let next = solver.nearest(&pose_at(sign * s), &previous);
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

#[cfg(test)]
mod tests {
    use super::*;

    fn degrees(q: [f64; 6]) -> Joints {
        Joints::from(q).map(f64::to_radians)
    }

    /// The turn range about the tool's Z axis (axis 6) through the gripper centre, from `q`.
    fn tool_z_range(model: &ArmModel, q: &Joints) -> (f64, f64) {
        let pose = model.forward(q);
        let rotation = pose.rotation();
        let centre = pose.point_in_world(&model.gripper_centre_in_ra);
        let axis = rotation * Vector3::z();
        turn_range(model, q, &model.gripper_centre_in_ra, &centre, &axis, &rotation)
    }

    #[test]
    fn a_turn_about_the_tool_axis_follows_q6_past_180_degrees() {
        let model = ArmModel::rv80().unwrap();
        // q6 = 170°: a turn of ±180° about the tool axis takes q6 over −10…350°, within ±360°.
        let (below, above) = tool_z_range(&model, &degrees([10.0, 20.0, -10.0, 30.0, 40.0, 170.0]));
        let near_half = TURN_LIMIT_RAD - 1e-9;
        assert!(below <= -near_half && above >= near_half, "{below} … {above} rad");
        // q6 = 300°: 60° left before +360° one way, the whole half turn the other.
        let (below, above) = tool_z_range(&model, &degrees([10.0, 20.0, -10.0, 30.0, 40.0, 300.0]));
        let (short, long) = if below.abs() < above { (below, above) } else { (above, below) };
        assert!((short.abs().to_degrees() - 60.0).abs() <= 1.0 + 1e-9, "{below} … {above}");
        assert!(long.abs() >= near_half, "{below} … {above}");
    }

    #[test]
    fn a_line_follows_q4_past_180_degrees() {
        let model = ArmModel::rv80().unwrap();
        // Along +Y of R0 from here, attitude held, q4 grows from 178° to its limit of 200°.
        let q = degrees([10.0, 20.0, -10.0, 178.0, 40.0, 30.0]);
        let pose = model.forward(&q);
        let start = pose.point_in_world(&model.gripper_centre_in_ra);
        let tool = model.gripper_centre_in_ra;
        let (below, above) = line_range(&model, &q, &tool, &start, &Vector3::y(), &pose.rotation());
        // Wrapped to (−180°, 180°], the branch was lost after 35 mm.
        assert!(below < -1.0 && above > 0.4, "{below} … {above} m");
        let end = ArmModel::ra_for_point(&(start + Vector3::y() * above), &pose.rotation(), &tool);
        let sols = IkSolver::new(&model).solve(&end).unwrap();
        assert!(sols.as_slice().iter().any(|s| s.q[3] > 190f64.to_radians()), "{sols:?}");
    }
}
