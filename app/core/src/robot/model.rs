//! The arm as a serial chain: each joint a fixed transform from the previous link and a rotation
//! axis, as in URDF, plus the joint limits and speeds, the simulated servo model and the Cartesian
//! motion limits that belong to the robot's data. Where the wrist point P lies is found by
//! [`super::wrist`].

use nalgebra::{Isometry3, Point3, Translation3, Unit, UnitQuaternion, Vector3, Vector6};

use super::RobotError;

/// Joint values, one a joint (radians, radians per second, …).
pub type Joints = Vector6<f64>;

/// One revolute joint of the chain.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// The joint's name (from the data file or the URDF).
    pub name: String,
    /// Transform from the previous link's frame to this joint's frame, at q = 0.
    pub origin: Isometry3<f64>,
    /// The rotation axis, in this joint's frame.
    pub axis: Unit<Vector3<f64>>,
    /// Lower joint limit, radians.
    pub min_rad: f64,
    /// Upper joint limit, radians.
    pub max_rad: f64,
    /// Largest speed, radians per second.
    pub max_speed_rad_s: f64,
}

/// The simulated joint servos: our model of the drives, part of the robot data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServoModel {
    /// First-order lag of each velocity loop, seconds.
    pub lag_secs: f64,
    /// Acceleration limit of each joint, radians per second squared.
    pub accel_rad_s2: Joints,
    /// Encoder resolution, radians.
    pub encoder_resolution_rad: f64,
}

/// Cartesian limits of the motion commands.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotionLimits {
    /// Speed of the OT point at V 100, metres per second.
    pub max_speed_m_s: f64,
    /// Turning speed at V 100, radians per second.
    pub max_turn_rad_s: f64,
    /// Speed cap of the OT point in the stick modes, metres per second.
    pub stick_speed_m_s: f64,
    /// Linear acceleration of the speed ramps, metres per second squared.
    pub accel_m_s2: f64,
    /// Angular acceleration of the speed ramps, radians per second squared.
    pub turn_accel_rad_s2: f64,
}

/// A six-axis arm of revolute joints in series, with its wrist point P: where its last three axes
/// meet (a spherical wrist), else where axes 5 and 6 meet (a UR's offset wrist), else the point of
/// axis 6 nearest axis 5.
#[derive(Debug, Clone)]
pub struct ArmModel {
    /// Display name, e.g. "RV80 (proxy geometry)".
    pub name: String,
    /// The six joints, base to flange.
    pub joints: [Joint; 6],
    /// Transform from the last link's frame to the flange frame (whose axes are R_A's).
    pub link6_from_flange: Isometry3<f64>,
    /// The wrist point P in the last link's frame.
    pub wrist_in_link6: Point3<f64>,
    /// Whether axes 4, 5 and 6 meet at P (the paper's decoupled inversion and the closed form of
    /// the spherical wrist hold).
    pub spherical_wrist: bool,
    /// The gripper centre (MP01) in R_A, metres.
    pub gripper_centre_in_ra: Vector3<f64>,
    /// The home pose, radians.
    pub home: Joints,
    /// The simulated servos.
    pub servo: ServoModel,
    /// The Cartesian motion limits.
    pub motion: MotionLimits,
    /// The collision shapes its URDF gives, if any (else the cell generates them).
    pub collision: Option<std::sync::Arc<super::collision::ArmCollision>>,
}

/// Everything an [`ArmModel`] is built from, but the wrist point, which is found.
#[derive(Debug, Clone)]
pub struct ArmParts {
    /// Display name.
    pub name: String,
    /// The six joints.
    pub joints: Vec<Joint>,
    /// Last link to flange.
    pub link6_from_flange: Isometry3<f64>,
    /// The gripper centre in R_A, metres.
    pub gripper_centre_in_ra: Vector3<f64>,
    /// Home pose, radians.
    pub home: Joints,
    /// Servo model.
    pub servo: ServoModel,
    /// Motion limits.
    pub motion: MotionLimits,
}

impl ArmModel {
    /// Builds the model, checking its numbers and finding the wrist point P.
    ///
    /// # Errors
    /// [`RobotError::JointCount`] unless there are six joints, [`RobotError::BadValue`] for an
    /// empty or inverted joint range or a non-positive speed.
    pub fn new(parts: ArmParts) -> Result<Self, RobotError> {
        let ArmParts { name, joints, link6_from_flange, gripper_centre_in_ra, home, servo, motion } =
            parts;
        let found = joints.len();
        let joints: [Joint; 6] = joints.try_into().map_err(|_| RobotError::JointCount { found })?;
        let iso_finite = isometry_is_finite;
        for joint in &joints {
            if !iso_finite(&joint.origin) || !joint.axis.iter().all(|v| v.is_finite()) {
                return Err(RobotError::BadValue {
                    what: format!("{} origin or axis", joint.name),
                    expected: "finite",
                    value: f64::NAN,
                });
            }
            check(&format!("{} range", joint.name), "positive", joint.max_rad - joint.min_rad)?;
            check(&format!("{} speed", joint.name), "positive", joint.max_speed_rad_s)?;
        }
        if !iso_finite(&link6_from_flange) || !gripper_centre_in_ra.iter().all(|v| v.is_finite()) {
            return Err(RobotError::BadValue {
                what: "flange or gripper centre".to_owned(),
                expected: "finite",
                value: f64::NAN,
            });
        }
        check("servo lag", "positive", servo.lag_secs)?;
        check("encoder resolution", "positive", servo.encoder_resolution_rad)?;
        for a in &servo.accel_rad_s2 {
            check("joint acceleration", "positive", *a)?;
        }
        for (what, v) in [
            ("max speed", motion.max_speed_m_s),
            ("max turn", motion.max_turn_rad_s),
            ("stick speed", motion.stick_speed_m_s),
            ("acceleration", motion.accel_m_s2),
            ("turn acceleration", motion.turn_accel_rad_s2),
        ] {
            check(what, "positive", v)?;
        }
        let mut model = Self {
            name,
            joints,
            link6_from_flange,
            wrist_in_link6: Point3::origin(),
            spherical_wrist: true,
            gripper_centre_in_ra,
            home,
            servo,
            motion,
            collision: None,
        };
        let wrist = super::wrist::find(&model)?;
        model.wrist_in_link6 = wrist.in_link6;
        model.spherical_wrist = wrist.spherical;
        Ok(model)
    }

    /// Lower limits of all joints, radians.
    #[must_use]
    pub fn min_limits(&self) -> Joints {
        Joints::from_fn(|i, _| self.joints[i].min_rad)
    }

    /// Upper limits of all joints, radians.
    #[must_use]
    pub fn max_limits(&self) -> Joints {
        Joints::from_fn(|i, _| self.joints[i].max_rad)
    }

    /// Speed limits of all joints, radians per second.
    #[must_use]
    pub fn speed_limits(&self) -> Joints {
        Joints::from_fn(|i, _| self.joints[i].max_speed_rad_s)
    }

    /// The first joint whose limits `q` leaves, if any.
    #[must_use]
    pub fn joint_outside_limits(&self, q: &Joints) -> Option<usize> {
        (0..6).find(|&i| !(self.joints[i].min_rad..=self.joints[i].max_rad).contains(&q[i]))
    }
}

fn check(what: &str, expected: &'static str, value: f64) -> Result<(), RobotError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(RobotError::BadValue { what: what.to_owned(), expected, value })
    }
}

/// Whether every number of a rigid transform is finite.
#[must_use]
pub fn isometry_is_finite(iso: &Isometry3<f64>) -> bool {
    iso.translation.vector.iter().chain(iso.rotation.coords.iter()).all(|v| v.is_finite())
}

/// The rigid transform of a translation (metres) and roll-pitch-yaw angles (radians, URDF's
/// convention R = Rz(yaw)·Ry(pitch)·Rx(roll)).
#[must_use]
pub fn isometry_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(xyz[0], xyz[1], xyz[2]),
        UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    )
}
