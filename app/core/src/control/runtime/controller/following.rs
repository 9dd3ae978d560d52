//! The following error's limits: the arm may not be farther from its reference, at the active
//! OT point or at the gripper centre (whichever is farther off: an OT point at P would hide the
//! wrist's errors), than the stop distance in force, no more than the default (the reference is
//! kept that far from everything, and from the arm's own bodies the default's: an arm farther
//! from it could be inside the stop distance unseen between two ticks), nor more than 5° behind
//! on any joint. The fault names the joint whose error moves the tool most and the error in
//! millimetres at the tool.

use super::Controller;
use crate::control::execution::{FOLLOWING_ERROR_LIMIT_RAD, JointHardware, JointReading};
use crate::control::runtime::Fault;
use crate::robot::Joints;

impl<H: JointHardware> Controller<H> {
    /// The following error as a fault, if past its limits: at the active OT point, more than the
    /// stop distance in force (the reference is kept that far from everything: an arm farther
    /// from its reference could be inside it unseen); on any joint, more than 5°.
    pub(super) fn following_error(
        &self,
        reference: &Joints,
        reading: &JointReading,
        (worst, worst_rad): (usize, f64),
    ) -> Option<Fault> {
        let measured = self.model.forward(&reading.position);
        let wanted = self.model.forward(reference);
        let off = |tool: &nalgebra::Vector3<f64>| {
            let at = measured.point_in_world(tool);
            (at, (wanted.point_in_world(tool) - at).norm())
        };
        let (active, centre) =
            (off(&self.snapshot.tool_in_ra), off(&self.model.gripper_centre_in_ra));
        let (at, error_m) = if centre.1 > active.1 { centre } else { active };
        // The arm's own pairs are kept only their own stop distance apart (at most the default).
        let limit_m = crate::cell::proximity::own_stop(self.cell.stop_distance());
        if error_m <= limit_m && worst_rad <= FOLLOWING_ERROR_LIMIT_RAD {
            return None;
        }
        // The joint whose error moves the tool most (its lever: the tool's distance from the
        // joint's axis), or the one past 5°.
        let error = reference - reading.position;
        let joint = if worst_rad > FOLLOWING_ERROR_LIMIT_RAD {
            worst
        } else {
            (0..6)
                .map(|j| {
                    let lever = measured.joint_axis(j).cross(&(at - measured.joint_origin(j)));
                    (j, error[j].abs() * lever.norm())
                })
                .fold((0, -1.0), |best, (j, m)| if m > best.1 { (j, m) } else { best })
                .0
        };
        Some(Fault::FollowingError {
            joint: joint + 1,
            error_deg: error[joint].abs().to_degrees(),
            error_mm: error_m * 1e3,
            limit_mm: limit_m * 1e3,
        })
    }
}

#[cfg(test)]
mod tests {
    use crate::control::execution::SimulatedArm;
    use crate::control::runtime::{ControllerConfig, Fault, Request};
    use crate::robot::ArmModel;

    #[test]
    fn a_wrist_error_is_a_fault_even_with_the_ot_point_at_p() {
        // The active OT point at P, where joint 4's error moves nothing; the gripper centre is
        // 260 mm out: 4.8° (under the 5° limit) is 21.8 mm there, past the 20 mm stop distance.
        let model = ArmModel::rv80().unwrap_or_else(|e| panic!("{e}"));
        let arm = SimulatedArm::new(&model, model.home);
        let mut c = super::Controller::new(model.clone(), ControllerConfig::default(), arm)
            .unwrap_or_else(|e| panic!("{e}"));
        c.handle(&Request::SetTool { point_in_ra: nalgebra::Vector3::zeros() });
        let mut q = model.home;
        q[3] += 4.8f64.to_radians();
        c.coordination.reset(q);
        let _ = c.tick();
        match c.snapshot().fault {
            Some(Fault::FollowingError { joint: 4, error_mm, .. }) => {
                assert!(error_mm > 20.0 && error_mm < 23.0, "{error_mm}");
            }
            other => panic!("{other:?}"),
        }
    }
}
