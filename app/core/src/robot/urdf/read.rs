//! Reading an arm from a URDF (urdf-rs): the chain of six revolute joints from the root link and
//! the flange (found in the tree by `chain`). Behind the core's `urdf` feature: the command line and the node read URDF files,
//! the browser module has none to read and leaves urdf-rs and its XML reader out.

use nalgebra::{Unit, Vector3};

use crate::robot::model::{ArmParts, Joint, MotionLimits, ServoModel, isometry_is_finite};
use crate::robot::{ArmModel, Joints, RobotError};

/// Loads an arm from URDF text: the chain of revolute joints from the root link, six of them
/// (fixed joints along it folded in, side branches of fixed joints left out); the flange is
/// `tool0` (else `flange`) after the sixth, else link 6's frame. What a URDF does not carry (servo model,
/// Cartesian limits, gripper centre) comes from `defaults`; so does the home pose, where it suits
/// the arm ([`crate::robot::home`]).
///
/// # Errors
/// [`RobotError::UrdfParse`] for XML that is not a URDF, [`RobotError::UrdfChain`] when the
/// joints do not form one serial chain of six revolute joints, and the errors of
/// [`ArmModel::new`].
pub fn from_urdf(text: &str, defaults: &ArmModel) -> Result<ArmModel, RobotError> {
    let robot =
        urdf_rs::read_from_string(text).map_err(|e| RobotError::UrdfParse(e.to_string()))?;
    // A tree: each link the child of one joint at most, none its own parent (the chain's walk
    // from the root then visits each link once).
    let mut parent_of: std::collections::HashMap<&str, &str> = std::collections::HashMap::new();
    for j in &robot.joints {
        if j.parent.link == j.child.link {
            return Err(chain_error(format!(
                "joint {} joins link {} to itself",
                j.name, j.child.link
            )));
        }
        if let Some(other) = parent_of.insert(j.child.link.as_str(), j.name.as_str()) {
            return Err(chain_error(format!(
                "link {} is the child of two joints ({other} and {}): a URDF is a tree",
                j.child.link, j.name
            )));
        }
    }
    let children: std::collections::HashSet<&str> = parent_of.keys().copied().collect();
    let roots: Vec<&str> = robot
        .links
        .iter()
        .map(|l| l.name.as_str())
        .filter(|name| !children.contains(name))
        .collect();
    let [root] = roots.as_slice() else {
        return Err(chain_error(format!("expected one root link, found {}", roots.len())));
    };
    let chain = super::chain::chain(&robot, root).map_err(chain_error)?;
    let mut joints = Vec::with_capacity(6);
    for (joint, origin) in chain.joints {
        let axis = Vector3::from(*joint.axis.xyz);
        if !axis.iter().all(|v| v.is_finite()) || !isometry_is_finite(&origin) {
            return Err(chain_error(format!(
                "joint {} has an origin or an axis that is not finite numbers",
                joint.name
            )));
        }
        let axis = Unit::try_new(axis, 1e-9)
            .ok_or_else(|| chain_error(format!("joint {} has a zero axis", joint.name)))?;
        let (min_rad, max_rad) = (joint.limit.lower, joint.limit.upper);
        let finite = min_rad.is_finite() && max_rad.is_finite();
        if !finite || min_rad >= max_rad {
            return Err(chain_error(format!(
                "joint {} has no range (its limits are not finite, its lower limit is not below \
                 its upper one, or it has no limits)",
                joint.name
            )));
        }
        let speed = joint.limit.velocity;
        if !speed.is_finite() || speed <= 0.0 {
            return Err(chain_error(format!(
                "joint {} has no speed limit (its limit's velocity must be a positive number)",
                joint.name
            )));
        }
        joints.push(Joint {
            name: joint.name.clone(),
            origin,
            axis,
            min_rad,
            max_rad,
            max_speed_rad_s: joint.limit.velocity,
        });
    }
    let flange = chain.flange;
    if !isometry_is_finite(&flange) {
        return Err(chain_error("the flange's origin is not finite numbers".to_owned()));
    }
    let servo: ServoModel = defaults.servo;
    let motion: MotionLimits = defaults.motion;
    let home = clamp_home(&defaults.home, &joints);
    let mut model = ArmModel::new(ArmParts {
        name: robot.name.clone(),
        joints,
        link6_from_flange: flange,
        gripper_centre_in_ra: defaults.gripper_centre_in_ra,
        home,
        servo,
        motion,
    })?;
    model.home = crate::robot::home::ready_pose(&model, &home);
    Ok(model)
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
    fn a_wrist_whose_axes_miss_each_other_loads_as_an_offset_wrist() {
        let model = ArmModel::rv80().unwrap();
        let text = to_urdf(&model);
        // Shift joint 6 sideways by 5 mm: axis 6 no longer passes through P.
        let joint6 = text.find("name=\"joint_6\"").unwrap();
        let origin = joint6 + text[joint6..].find("xyz=\"").unwrap() + 5;
        let mut bad = text.clone();
        bad.replace_range(origin..=origin, "0.005");
        let loaded = from_urdf(&bad, &model).unwrap();
        assert!(model.spherical_wrist && !loaded.spherical_wrist);
        // P is on axis 6, nearest axis 5.
        let pose = loaded.forward(&loaded.home);
        let (o6, u6) = (pose.joint_origin(5), pose.joint_axis(5));
        let d = pose.wrist() - o6;
        assert!((d - u6 * u6.dot(&d)).norm() < 1e-12);
    }

    #[test]
    fn a_branching_or_short_chain_is_refused() {
        let model = ArmModel::rv80().unwrap();
        // Not a tree: a link with two parents, a joint on its own link.
        let fixed = |name: &str, parent: &str, child: &str| {
            let joint = format!(
                "<joint name=\"{name}\" type=\"fixed\"><parent link=\"{parent}\"/><child \
                 link=\"{child}\"/></joint></robot>"
            );
            let text = to_urdf(&model).replace("</robot>", &joint);
            from_urdf(&text, &model).unwrap_err().to_string()
        };
        let err = fixed("again", "link_2", "link_4");
        assert!(err.contains("link link_4 is the child of two joints"), "{err}");
        let err = fixed("loop", "tcp", "tcp");
        assert!(err.contains("joins link tcp to itself"), "{err}");
        // An origin that is not a number.
        let nan = to_urdf(&model).replacen("<origin xyz=\"0 0 ", "<origin xyz=\"nan 0 ", 1);
        assert_ne!(nan, to_urdf(&model));
        let err = from_urdf(&nan, &model).unwrap_err().to_string();
        assert!(err.contains("not finite"), "{err}");
        let short = to_urdf(&model).replace("type=\"revolute\"", "type=\"prismatic\"");
        let err = from_urdf(&short, &model).unwrap_err().to_string();
        assert!(err.contains("six revolute"), "{err}");
    }
}
