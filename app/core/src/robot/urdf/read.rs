//! Reading an arm from a URDF (urdf-rs): the chain of six revolute joints from the root link and
//! the flange. Behind the core's `urdf` feature: the command line and the node read URDF files,
//! the browser module has none to read and leaves urdf-rs and its XML reader out.

use nalgebra::{Isometry3, Unit, Vector3};

use crate::robot::model::{ArmParts, Joint, MotionLimits, ServoModel, isometry_xyz_rpy};
use crate::robot::{ArmModel, Joints, RobotError};

/// Loads an arm from URDF text: the chain of revolute joints from the root link, six of them;
/// a fixed joint after the sixth, if any, is the flange. What a URDF does not carry (servo model,
/// Cartesian limits, home pose, gripper centre) comes from `defaults`.
///
/// # Errors
/// [`RobotError::UrdfParse`] for XML that is not a URDF, [`RobotError::UrdfChain`] when the
/// joints do not form one serial chain of six revolute joints, and the errors of
/// [`ArmModel::new`] (among them [`RobotError::NoWristPoint`]).
pub fn from_urdf(text: &str, defaults: &ArmModel) -> Result<ArmModel, RobotError> {
    let robot =
        urdf_rs::read_from_string(text).map_err(|e| RobotError::UrdfParse(e.to_string()))?;
    let children: std::collections::HashSet<&str> =
        robot.joints.iter().map(|j| j.child.link.as_str()).collect();
    let roots: Vec<&str> = robot
        .links
        .iter()
        .map(|l| l.name.as_str())
        .filter(|name| !children.contains(name))
        .collect();
    let [root] = roots.as_slice() else {
        return Err(chain_error(format!("expected one root link, found {}", roots.len())));
    };
    let mut link = (*root).to_owned();
    let mut joints = Vec::new();
    let mut flange = Isometry3::identity();
    loop {
        let next: Vec<&urdf_rs::Joint> =
            robot.joints.iter().filter(|j| j.parent.link == link).collect();
        let joint = match next.as_slice() {
            [] => break,
            [one] => *one,
            _ => {
                return Err(chain_error(format!(
                    "link {link} branches into {} joints",
                    next.len()
                )));
            }
        };
        let origin = isometry_xyz_rpy(*joint.origin.xyz, *joint.origin.rpy);
        match joint.joint_type {
            urdf_rs::JointType::Revolute if joints.len() < 6 => {
                let axis = Vector3::from(*joint.axis.xyz);
                let axis = Unit::try_new(axis, 1e-9)
                    .ok_or_else(|| chain_error(format!("joint {} has a zero axis", joint.name)))?;
                joints.push(Joint {
                    name: joint.name.clone(),
                    origin,
                    axis,
                    min_rad: joint.limit.lower,
                    max_rad: joint.limit.upper,
                    max_speed_rad_s: joint.limit.velocity,
                });
            }
            urdf_rs::JointType::Fixed if joints.len() == 6 => {
                flange = origin;
                break;
            }
            urdf_rs::JointType::Fixed if joints.is_empty() => {
                return Err(chain_error(format!(
                    "fixed joint {} before the first revolute joint (not supported)",
                    joint.name
                )));
            }
            _ => {
                return Err(chain_error(format!(
                    "joint {} is neither revolute nor fixed (prismatic, continuous, floating or \
                     planar); the arm must be six revolute joints in series",
                    joint.name
                )));
            }
        }
        link.clone_from(&joint.child.link);
    }
    let servo: ServoModel = defaults.servo;
    let motion: MotionLimits = defaults.motion;
    let home = clamp_home(&defaults.home, &joints);
    ArmModel::new(ArmParts {
        name: robot.name.clone(),
        joints,
        link6_from_flange: flange,
        gripper_centre_in_ra: defaults.gripper_centre_in_ra,
        home,
        servo,
        motion,
    })
}

/// The default home pose, each joint brought inside the loaded arm's limits (a six-joint chain is
/// checked later, by [`ArmModel::new`]).
fn clamp_home(home: &Joints, joints: &[Joint]) -> Joints {
    Joints::from_fn(|i, _| match joints.get(i) {
        Some(j) if j.min_rad <= j.max_rad => home[i].clamp(j.min_rad, j.max_rad),
        _ => home[i],
    })
}

fn chain_error(reason: String) -> RobotError {
    RobotError::UrdfChain { reason }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::urdf::to_urdf;
    use approx::assert_relative_eq;

    #[test]
    fn generated_urdf_loads_back_to_the_same_kinematics() {
        let model = ArmModel::rv80().unwrap();
        let loaded = from_urdf(&to_urdf(&model), &model).unwrap();
        for q in [model.home, Joints::from([0.3, -0.5, 0.4, 1.0, -0.7, 2.0])] {
            let a = model.forward(&q).world_from_ra;
            let b = loaded.forward(&q).world_from_ra;
            assert_relative_eq!(a.to_homogeneous(), b.to_homogeneous(), epsilon = 1e-9);
        }
    }

    #[test]
    fn a_wrist_whose_axes_miss_each_other_is_refused() {
        let model = ArmModel::rv80().unwrap();
        let text = to_urdf(&model);
        // Shift joint 6 sideways by 5 mm: axis 6 no longer passes through P.
        let joint6 = text.find("name=\"joint_6\"").unwrap();
        let origin = joint6 + text[joint6..].find("xyz=\"").unwrap() + 5;
        let mut bad = text.clone();
        bad.replace_range(origin..=origin, "0.005");
        let err = from_urdf(&bad, &model).unwrap_err().to_string();
        assert!(err.contains("do not meet"), "{err}");
    }

    #[test]
    fn a_branching_or_short_chain_is_refused() {
        let model = ArmModel::rv80().unwrap();
        let short = to_urdf(&model).replace("type=\"revolute\"", "type=\"prismatic\"");
        let err = from_urdf(&short, &model).unwrap_err().to_string();
        assert!(err.contains("six revolute"), "{err}");
    }
}
