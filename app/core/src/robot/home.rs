//! The home pose of an arm loaded from a URDF, which carries none. The robot data's home (the
//! RV80's) is kept when it suits the arm: joints 3 to 6, P and the gripper centre well above the
//! base, no singularity near, the wrist standing out beyond the forearm rather than folded back
//! beside it. Where it does not (a UR at that pose lies stretched along the floor),
//! the ready pose nearest to it that does, the gripper pointing down where one can: joints 2 to 5
//! tried on a grid of quarter and eighth turns within their limits, joints 1 and 6 kept.

use super::{ArmModel, Joints};

/// Every point of the arm at least this high above the base, metres.
const CLEAR_OF_BASE_M: f64 = 0.25;
/// The angles tried for joints 2, 3 (degrees) and for joints 4, 5.
const ARM_GRID_DEG: [f64; 9] = [0.0, 45.0, -45.0, 90.0, -90.0, 135.0, -135.0, 180.0, -180.0];
const WRIST_GRID_DEG: [f64; 5] = [0.0, 90.0, -90.0, 180.0, -180.0];

/// How a candidate home suits the arm.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Fit {
    /// The lowest of the points of joints 3 to 6, P and the gripper centre, above the base, m.
    lowest_m: f64,
    /// Whether no singularity is near.
    regular: bool,
    /// Whether the wrist stands out beyond the forearm (P no nearer the elbow than axis 4's
    /// point), not folded back beside it.
    unfolded: bool,
    /// Whether the gripper points down (its centre below P by its offset, within 10°).
    pointing_down: bool,
}

impl Fit {
    fn of(model: &ArmModel, q: &Joints) -> Option<Self> {
        if model.joint_outside_limits(q).is_some() {
            return None;
        }
        let pose = model.forward(q);
        let base = pose.joint_origin(0).z.min(0.0);
        let tool = pose.point_in_world(&model.gripper_centre_in_ra);
        // Axes 1 and 2 stay where the base puts them: the points the arm moves are judged.
        let lowest = (2..6)
            .map(|i| pose.joint_origin(i).z)
            .chain([pose.wrist().z, tool.z, pose.world_from_flange.translation.z])
            .fold(f64::INFINITY, f64::min)
            - base;
        let drop = pose.wrist().z - tool.z;
        let offset = model.gripper_centre_in_ra.norm();
        let elbow = pose.joint_origin(2);
        let unfolded =
            (pose.wrist() - elbow).norm() + 1e-6 >= (pose.joint_origin(3) - elbow).norm();
        Some(Self {
            lowest_m: lowest,
            regular: pose.singularities().near.is_none(),
            unfolded,
            pointing_down: offset > 0.0 && drop > offset * 10f64.to_radians().cos(),
        })
    }

    fn suits(&self) -> bool {
        self.regular && self.unfolded && self.lowest_m >= CLEAR_OF_BASE_M
    }
}

/// The home pose for `model`: `preferred` if it suits the arm, else the suiting ready pose
/// nearest to it (largest joint difference), one pointing the gripper down first; `preferred`
/// when none suits.
#[must_use]
pub fn ready_pose(model: &ArmModel, preferred: &Joints) -> Joints {
    if Fit::of(model, preferred).is_some_and(|f| f.suits()) {
        return *preferred;
    }
    let mut best: Option<(bool, f64, Joints)> = None;
    for q2 in ARM_GRID_DEG {
        for q3 in ARM_GRID_DEG {
            for q4 in WRIST_GRID_DEG {
                for q5 in WRIST_GRID_DEG {
                    let mut q = *preferred;
                    for (i, deg) in [(1, q2), (2, q3), (3, q4), (4, q5)] {
                        q[i] = f64::to_radians(deg);
                    }
                    let Some(fit) = Fit::of(model, &q).filter(Fit::suits) else { continue };
                    let distance = (q - preferred).amax();
                    let better = best.is_none_or(|(down, d, _)| {
                        (fit.pointing_down && !down) || (fit.pointing_down == down && distance < d)
                    });
                    if better {
                        best = Some((fit.pointing_down, distance, q));
                    }
                }
            }
        }
    }
    best.map_or(*preferred, |(_, _, q)| q)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rv80_keeps_its_home() {
        let model = ArmModel::rv80().unwrap();
        assert_eq!(ready_pose(&model, &model.home), model.home);
    }

    #[test]
    fn a_home_in_the_floor_is_moved_to_a_ready_pose_pointing_down() {
        let model = ArmModel::rv80().unwrap();
        // The RV80 bent down, its wrist under the base.
        let low = Joints::from([0.0, 1.6, 1.1, 0.0, 0.5, 0.0]);
        assert!(!Fit::of(&model, &low).unwrap().suits());
        let home = ready_pose(&model, &low);
        let fit = Fit::of(&model, &home).unwrap();
        assert!(fit.suits() && fit.pointing_down, "{fit:?} at {home}");
    }
}
