//! Arms for the core's unit tests that the robot data does not ship: a UR5e, as
//! `tests/urdf/ur5e.urdf` writes it (ur_description's frames, Universal Robots' DH dimensions),
//! built here in code since the core's tests read no file.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};

use super::model::{ArmParts, Joint, isometry_xyz_rpy};
use super::{ArmModel, Joints};

/// A UR5e at a ready pose (0, −90°, 90°, 90°, 90°, 0).
#[must_use]
pub fn ur5e() -> ArmModel {
    let Ok(rv80) = ArmModel::rv80() else { unreachable!("the shipped robot data loads") };
    let origins = [
        ([0.0, 0.0, 0.1625], [0.0, 0.0, PI]),
        ([0.0, 0.0, 0.0], [FRAC_PI_2, 0.0, 0.0]),
        ([-0.425, 0.0, 0.0], [0.0, 0.0, 0.0]),
        ([-0.3922, 0.0, 0.1333], [0.0, 0.0, 0.0]),
        ([0.0, -0.0997, 0.0], [FRAC_PI_2, 0.0, 0.0]),
        ([0.0, 0.0996, 0.0], [FRAC_PI_2, PI, PI]),
    ];
    let joints = origins
        .iter()
        .enumerate()
        .map(|(i, (xyz, rpy))| Joint {
            name: format!("j{}", i + 1),
            origin: isometry_xyz_rpy(*xyz, *rpy),
            axis: Unit::new_normalize(Vector3::z()),
            min_rad: if i == 2 { -PI } else { -TAU },
            max_rad: if i == 2 { PI } else { TAU },
            max_speed_rad_s: PI,
        })
        .collect();
    let made = ArmModel::new(ArmParts {
        name: "ur5e".to_owned(),
        joints,
        link6_from_flange: Isometry3::from_parts(
            Translation3::identity(),
            UnitQuaternion::from_euler_angles(0.0, -FRAC_PI_2, -FRAC_PI_2),
        ),
        gripper_centre_in_ra: rv80.gripper_centre_in_ra,
        home: Joints::from([0.0, -FRAC_PI_2, FRAC_PI_2, FRAC_PI_2, FRAC_PI_2, 0.0]),
        servo: rv80.servo,
        motion: rv80.motion,
    });
    let Ok(model) = made else { unreachable!("the UR5e's numbers are valid") };
    model
}
