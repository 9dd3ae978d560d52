//! Singularity measures of the arm: how near the pose is to each of its three singular families,
//! in units an operator reads (millimetres and degrees).
//!
//! - shoulder: the wrist point P in the plane of axis 1 and axis 2's normal that its lateral offset
//!   sets (on axis 1 itself when there is none): joint 1 no longer moves P sideways;
//! - elbow: the arm stretched or folded (axis 2, axis 3 and the forearm's end in one plane line:
//!   P on a spherical wrist, axis 4 on a UR's, whose axes 2, 3 and 4 are parallel);
//! - wrist: axes 4 and 6 aligned (joint 5 at 0° on both wrists).

use nalgebra::Vector3;

use super::ArmPose;

/// Which singular family.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Singularity {
    /// P on axis 1 (in the plane of axis 1 that the lateral offset sets).
    Shoulder,
    /// Arm stretched or folded.
    Elbow,
    /// Axes 4 and 6 aligned.
    Wrist,
}

impl Singularity {
    /// The name shown to the operator.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Shoulder => "shoulder",
            Self::Elbow => "elbow",
            Self::Wrist => "wrist",
        }
    }
}

/// Distances to the three singular families, and the nearest one within its warning threshold.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SingularityReport {
    /// Distance of P from the shoulder's singular plane (from axis 1 on an arm without a lateral
    /// offset), mm.
    pub shoulder_mm: f64,
    /// Angle by which the arm is short of stretched or folded, degrees.
    pub elbow_deg: f64,
    /// Angle between axes 4 and 6 (from aligned), degrees.
    pub wrist_deg: f64,
    /// The nearest family whose measure is under its threshold, if any.
    pub near: Option<Singularity>,
}

/// Below these the report names the singularity.
pub const SHOULDER_WARNING_MM: f64 = 100.0;
/// Elbow warning threshold, degrees.
pub const ELBOW_WARNING_DEG: f64 = 10.0;
/// Wrist warning threshold, degrees.
pub const WRIST_WARNING_DEG: f64 = 10.0;

impl ArmPose {
    /// How near this pose is to each singularity.
    #[must_use]
    pub fn singularities(&self) -> SingularityReport {
        let p = self.wrist();
        let z1 = self.joint_axis(0);
        let rel = p - self.joint_origin(0);
        // The lateral offset: P's component along axis 2, which joints 2 and up do not change
        // when axis 2 is perpendicular to axis 1 (every arm this names).
        let lateral = self.joint_axis(1).dot(&rel).abs();
        // The distance of P, across axis 1, from the plane where joint 1's two solutions meet.
        let radial_sq = (rel - z1 * z1.dot(&rel)).norm_squared();
        let shoulder_mm = (radial_sq - lateral * lateral).max(0.0).sqrt() * 1e3;

        let z3 = self.joint_axis(2);
        let flat = |v: Vector3<f64>| v - z3 * z3.dot(&v);
        let upper = flat(self.joint_origin(2) - self.joint_origin(1));
        let parallel_4 = self.joint_axis(3).cross(&z3).norm() < 1e-9;
        let end = if !self.spherical_wrist && parallel_4 { self.joint_origin(3) } else { p };
        let fore = flat(end - self.joint_origin(2));
        let elbow_deg = from_line_deg(&upper, &fore);
        let wrist_deg = from_line_deg(&self.joint_axis(3), &self.joint_axis(5));

        let ratios = [
            (Singularity::Shoulder, shoulder_mm / SHOULDER_WARNING_MM),
            (Singularity::Elbow, elbow_deg / ELBOW_WARNING_DEG),
            (Singularity::Wrist, wrist_deg / WRIST_WARNING_DEG),
        ];
        let near = ratios
            .iter()
            .filter(|(_, r)| *r < 1.0)
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(s, _)| *s);
        SingularityReport { shoulder_mm, elbow_deg, wrist_deg, near }
    }
}

/// The angle between two directions taken as lines (0 when parallel or antiparallel), degrees.
fn from_line_deg(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    let (na, nb) = (a.norm(), b.norm());
    if na == 0.0 || nb == 0.0 {
        return 0.0;
    }
    let angle = (a.dot(b) / (na * nb)).clamp(-1.0, 1.0).acos().to_degrees();
    angle.min(180.0 - angle)
}

#[cfg(test)]
mod tests {
    use crate::robot::{ArmModel, Joints, Singularity};

    #[test]
    fn zero_pose_is_wrist_singular_and_home_is_not() {
        let model = ArmModel::rv80().unwrap();
        let zero = model.forward(&Joints::zeros()).singularities();
        assert_eq!(zero.near, Some(Singularity::Wrist));
        assert!(zero.wrist_deg < 1e-9);
        let home = model.forward(&model.home).singularities();
        assert_eq!(home.near, None, "{home:?}");
        assert!((home.wrist_deg - 90.0).abs() < 1e-9);
        assert!((home.shoulder_mm - 1080.0).abs() < 1e-6);
    }

    #[test]
    fn wrist_over_the_base_is_shoulder_singular() {
        use nalgebra::{Isometry3, UnitQuaternion};
        let model = ArmModel::rv80().unwrap();
        let over_base = Isometry3::from_parts(
            nalgebra::Translation3::new(0.0, 0.0, 1.9),
            UnitQuaternion::from_euler_angles(0.0, std::f64::consts::FRAC_PI_2, 0.0),
        );
        let solution = model.inverse(&over_base).unwrap().as_slice()[0];
        let report = model.forward(&solution.q).singularities();
        assert!(report.shoulder_mm < 1e-6, "{report:?}");
        assert_eq!(report.near, Some(Singularity::Shoulder));
    }
}
