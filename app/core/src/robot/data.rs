//! The robot data file (`assets/rv80.toml`): a standard Denavit–Hartenberg table with joint
//! limits and speeds, the servo model and the motion limits, in millimetres and degrees. It is the
//! one source of the arm's numbers; the chain model and the URDF are derived from it.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use serde::Deserialize;

use super::model::{ArmParts, Joint, Joints, MotionLimits, ServoModel};
use super::{ArmModel, RobotError};

/// The RV80 data file shipped in `assets/`, embedded so that the wasm build needs no file system.
pub const RV80_TOML: &str = include_str!("../../../../assets/rv80.toml");

/// The robot data file as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotData {
    /// Display name.
    pub name: String,
    /// Where the numbers come from.
    pub source: String,
    /// The six DH rows.
    pub joint: Vec<DhRow>,
    /// Home pose, degrees.
    pub home_deg: [f64; 6],
    /// MP01 in R_A, millimetres.
    pub gripper_centre_mm: [f64; 3],
    /// Simulated servos.
    pub servo: ServoData,
    /// Cartesian motion limits.
    pub motion: MotionData,
}

/// One row of the standard (distal) DH table: Rz(q + offset) · Tz(d) · Tx(a) · Rx(alpha), with
/// the joint's limits and speed.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)] // the fields are the table's columns, named with their units
pub struct DhRow {
    pub name: String,
    pub d_mm: f64,
    pub a_mm: f64,
    pub alpha_deg: f64,
    pub offset_deg: f64,
    pub min_deg: f64,
    pub max_deg: f64,
    pub max_speed_deg_s: f64,
}

/// The `[servo]` table.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct ServoData {
    pub lag_s: f64,
    pub accel_deg_s2: [f64; 6],
    pub encoder_resolution_deg: f64,
}

/// The `[motion]` table.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct MotionData {
    pub max_speed_mm_s: f64,
    pub max_turn_deg_s: f64,
    pub stick_speed_mm_s: f64,
    pub accel_mm_s2: f64,
    pub turn_accel_deg_s2: f64,
}

impl DhRow {
    /// The row's fixed part, Rz(offset) · Tz(d) · Tx(a) · Rx(alpha), in metres.
    #[must_use]
    pub fn fixed_transform(&self) -> Isometry3<f64> {
        let rz = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), self.offset_deg.to_radians());
        let rx = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), self.alpha_deg.to_radians());
        Isometry3::from_parts(Translation3::identity(), rz)
            * Isometry3::translation(0.0, 0.0, self.d_mm / 1000.0)
            * Isometry3::translation(self.a_mm / 1000.0, 0.0, 0.0)
            * Isometry3::from_parts(Translation3::identity(), rx)
    }
}

impl RobotData {
    /// Parses a robot data file.
    ///
    /// # Errors
    /// [`RobotError::Data`] with the line and column of the fault.
    pub fn parse(text: &str) -> Result<Self, RobotError> {
        Ok(toml::from_str(text)?)
    }

    /// The shipped RV80.
    ///
    /// # Errors
    /// Only if the embedded file were broken, which a test rules out.
    pub fn rv80() -> Result<Self, RobotError> {
        Self::parse(RV80_TOML)
    }

    /// The servo model, in SI units.
    #[must_use]
    pub fn servo_model(&self) -> ServoModel {
        ServoModel {
            lag_secs: self.servo.lag_s,
            accel_rad_s2: Joints::from_fn(|i, _| self.servo.accel_deg_s2[i].to_radians()),
            encoder_resolution_rad: self.servo.encoder_resolution_deg.to_radians(),
        }
    }

    /// The motion limits, in SI units.
    #[must_use]
    pub fn motion_limits(&self) -> MotionLimits {
        let m = &self.motion;
        MotionLimits {
            max_speed_m_s: m.max_speed_mm_s / 1000.0,
            max_turn_rad_s: m.max_turn_deg_s.to_radians(),
            stick_speed_m_s: m.stick_speed_mm_s / 1000.0,
            accel_m_s2: m.accel_mm_s2 / 1000.0,
            turn_accel_rad_s2: m.turn_accel_deg_s2.to_radians(),
        }
    }

    /// The chain model: joint i's origin is row i−1's fixed part (identity for joint 1), its axis
    /// the z of its frame, and the flange is row 6's fixed part.
    ///
    /// # Errors
    /// As [`ArmModel::new`].
    pub fn to_model(&self) -> Result<ArmModel, RobotError> {
        let mut origin = Isometry3::identity();
        let mut joints = Vec::with_capacity(self.joint.len());
        for row in &self.joint {
            joints.push(Joint {
                name: row.name.clone(),
                origin,
                axis: Vector3::z_axis(),
                min_rad: row.min_deg.to_radians(),
                max_rad: row.max_deg.to_radians(),
                max_speed_rad_s: row.max_speed_deg_s.to_radians(),
            });
            origin = row.fixed_transform();
        }
        let [x, y, z] = self.gripper_centre_mm;
        ArmModel::new(ArmParts {
            name: self.name.clone(),
            joints,
            link6_from_flange: origin,
            gripper_centre_in_ra: Vector3::new(x, y, z) / 1000.0,
            home: Joints::from_fn(|i, _| self.home_deg[i].to_radians()),
            servo: self.servo_model(),
            motion: self.motion_limits(),
        })
    }
}

impl ArmModel {
    /// The shipped RV80 (proxy geometry).
    ///
    /// # Errors
    /// Only if the embedded data file were broken, which a test rules out.
    pub fn rv80() -> Result<Self, RobotError> {
        RobotData::rv80()?.to_model()
    }

    /// Whether this is the shipped RV80: its name, joints, flange and gripper centre (what the
    /// shipped meshes, memory and self-collision matrix were made for).
    #[must_use]
    pub fn is_shipped(&self) -> bool {
        Self::rv80().is_ok_and(|rv80| {
            rv80.name == self.name
                && rv80.joints == self.joints
                && rv80.link6_from_flange == self.link6_from_flange
                && rv80.gripper_centre_in_ra == self.gripper_centre_in_ra
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shipped_arm_is_known_and_another_is_not() {
        let mut model = ArmModel::rv80().unwrap();
        assert!(model.is_shipped());
        model.joints[1].origin.translation.vector.z += 0.001;
        assert!(!model.is_shipped());
    }

    #[test]
    fn shipped_data_parses_into_a_model() {
        let model = ArmModel::rv80().unwrap();
        assert_eq!(model.joints.len(), 6);
        assert_eq!(model.name, "RV80 (proxy geometry)");
        assert!((model.joints[1].max_rad - 96f64.to_radians()).abs() < 1e-12);
    }

    #[test]
    fn unknown_field_is_refused_with_its_line() {
        let text = RV80_TOML.replace("lag_s = 0.020", "lag_s = 0.020\nlagg = 1");
        let err = RobotData::parse(&text).unwrap_err().to_string();
        assert!(err.contains("lagg"), "{err}");
        assert!(err.contains("line"), "{err}");
    }

    #[test]
    fn inverted_limits_are_refused() {
        let mut data = RobotData::rv80().unwrap();
        data.joint[2].min_deg = 70.0;
        let err = data.to_model().unwrap_err().to_string();
        assert!(err.contains("joint_3 range"), "{err}");
    }
}
