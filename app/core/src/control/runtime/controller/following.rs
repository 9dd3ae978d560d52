//! The following error's limits: the arm may not be farther from its reference, at the active
//! OT point, than the stop distance in force (the reference is kept that far from everything: an
//! arm farther from it could be inside the stop distance unseen between two ticks), nor more
//! than 5° behind on any joint. The fault names the joint whose error moves the tool most and
//! the error in millimetres at the tool.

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
        let tool = &self.snapshot.tool_in_ra;
        let measured = self.model.forward(&reading.position);
        let at = measured.point_in_world(tool);
        let error_m = (self.model.forward(reference).point_in_world(tool) - at).norm();
        let limit_m = self.cell.stop_distance();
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
