//! Forward kinematics: the pose of every link, of the wrist point P, of the flange, of R_A and of
//! any point attached to the end effector.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

use super::{ArmModel, Joints};

/// The arm's geometry at one joint configuration, in R0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmPose {
    /// Each link's frame (after its joint's rotation), base to last link.
    pub world_from_link: [Isometry3<f64>; 6],
    /// The flange frame.
    pub world_from_flange: Isometry3<f64>,
    /// R_A: origin at P, axes of the flange.
    pub world_from_ra: Isometry3<f64>,
    /// Each joint's axis direction in R0.
    pub axes: [Vector3<f64>; 6],
    /// Whether axes 4, 5 and 6 meet at P (the arm's, see [`ArmModel::spherical_wrist`]).
    pub spherical_wrist: bool,
}

impl ArmPose {
    /// Origin of joint i's frame (a point on its axis), i in 0..6.
    #[must_use]
    pub fn joint_origin(&self, i: usize) -> Point3<f64> {
        Point3::from(self.world_from_link[i].translation.vector)
    }

    /// Direction of joint i's axis in R0 (the same before and after its own rotation).
    #[must_use]
    pub fn joint_axis(&self, i: usize) -> Vector3<f64> {
        self.axes[i]
    }

    /// The wrist point P.
    #[must_use]
    pub fn wrist(&self) -> Point3<f64> {
        Point3::from(self.world_from_ra.translation.vector)
    }

    /// A point given in R_A, in R0.
    #[must_use]
    pub fn point_in_world(&self, point_in_ra: &Vector3<f64>) -> Point3<f64> {
        self.world_from_ra * Point3::from(*point_in_ra)
    }

    /// The rotation of R_A in R0 (its columns are R_A's axes).
    #[must_use]
    pub fn rotation(&self) -> UnitQuaternion<f64> {
        self.world_from_ra.rotation
    }
}

impl ArmModel {
    /// Forward kinematics of every frame.
    #[must_use]
    pub fn forward(&self, q: &Joints) -> ArmPose {
        let mut frame = Isometry3::identity();
        let mut world_from_link = [Isometry3::identity(); 6];
        let mut axes = [Vector3::zeros(); 6];
        for (i, joint) in self.joints.iter().enumerate() {
            frame *= joint.origin;
            axes[i] = frame.rotation * joint.axis.into_inner();
            frame *= Isometry3::from_parts(
                Translation3::identity(),
                UnitQuaternion::from_axis_angle(&joint.axis, q[i]),
            );
            world_from_link[i] = frame;
        }
        let world_from_flange = frame * self.link6_from_flange;
        let wrist = frame * self.wrist_in_link6;
        let world_from_ra =
            Isometry3::from_parts(Translation3::from(wrist.coords), world_from_flange.rotation);
        let spherical_wrist = self.spherical_wrist;
        ArmPose { world_from_link, world_from_flange, world_from_ra, axes, spherical_wrist }
    }

    /// The pose of R_A in R0.
    #[must_use]
    pub fn world_from_ra(&self, q: &Joints) -> Isometry3<f64> {
        self.forward(q).world_from_ra
    }
}
