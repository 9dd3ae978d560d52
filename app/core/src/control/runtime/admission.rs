//! Admission of a motion request: refuse, with the reason, what the arm cannot do before it
//! starts: numbers that are not finite, speeds outside (0, 100] %, a pose with no solution within
//! the joint limits (out of reach by how much, or which joint blocks), joint targets outside their
//! limits.

use super::{InvalidPart, Motion, Refusal};
use crate::robot::{ArmModel, IkSolver};

/// Checks a motion before it starts, the arm's joints at `from` (where a numerical search, on an
/// arm without a closed form, starts first: its check is bounded, see [`IkSolver::reachable`]).
pub fn admit(
    model: &ArmModel,
    ik: &IkSolver,
    motion: &Motion,
    from: &crate::robot::Joints,
) -> Result<(), Refusal> {
    match motion {
        Motion::Coincide(goal) => {
            check_speed(goal.speed_fraction)?;
            let finite = goal.target.coords.iter().all(|v| v.is_finite())
                && goal.point_in_ra.iter().all(|v| v.is_finite())
                && goal.rotation.coords.iter().all(|v| v.is_finite());
            if !finite {
                return Err(Refusal::Invalid(InvalidPart::Target));
            }
            let ra = ArmModel::ra_for_point(&goal.target, &goal.rotation, &goal.point_in_ra);
            ik.reachable(&ra, from).map_err(Refusal::Unreachable)?;
            Ok(())
        }
        Motion::Sticks(g) => {
            let mut dofs = g.translation.iter().chain(&g.rotation).flatten();
            let ok = dofs.all(|d| {
                d.direction.iter().all(|v| v.is_finite())
                    && (d.direction.norm() - 1.0).abs() < 1e-6
                    && d.input.stick < crate::control::sticks::STICKS
                    && d.input.axis < 3
            }) && g.full_speed_m_s.is_finite()
                && g.full_speed_m_s >= 0.0
                && g.full_turn_rad_s.is_finite()
                && g.full_turn_rad_s >= 0.0;
            if ok { Ok(()) } else { Err(Refusal::Invalid(InvalidPart::StickCoordination)) }
        }
        Motion::Joints(goal) => {
            check_speed(goal.speed_fraction)?;
            if !goal.q.iter().all(|v| v.is_finite()) {
                return Err(Refusal::Invalid(InvalidPart::JointTarget));
            }
            match model.joint_outside_limits(&goal.q) {
                None => Ok(()),
                Some(i) => Err(Refusal::JointTarget {
                    joint: i + 1,
                    angle_deg: goal.q[i].to_degrees(),
                    min_deg: model.joints[i].min_rad.to_degrees(),
                    max_deg: model.joints[i].max_rad.to_degrees(),
                }),
            }
        }
    }
}

fn check_speed(fraction: f64) -> Result<(), Refusal> {
    if fraction.is_finite() && fraction > 0.0 && fraction <= 1.0 {
        Ok(())
    } else {
        Err(Refusal::Invalid(InvalidPart::Speed))
    }
}
