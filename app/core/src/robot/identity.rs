//! Which arm a model is, as two ends of a link compare it: its name and a stable hash of its
//! geometry (the joints' origins, axes, ranges and speeds at q = 0, the flange and the gripper
//! centre). A console draws, plans and checks with its own model of the arm; on a node that
//! drives another arm it would show a pose the arm is not in and aim its motions at the wrong
//! places, so the node says which arm it drives and a console on another refuses to be its
//! console.

use std::fmt::Write as _;

use super::{ArmModel, Joints};

/// An arm's name and the hash of its geometry.
#[derive(Debug, Clone, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub struct ArmIdentity {
    /// The arm's display name.
    pub name: String,
    /// FNV-1a of the geometry as text rounded to a hundredth of a millimetre and a thousandth of
    /// a degree: the same on every machine and release.
    pub geometry: u64,
}

impl ArmIdentity {
    /// The identity of `model`.
    #[must_use]
    pub fn of(model: &ArmModel) -> Self {
        Self { name: model.name.clone(), geometry: fnv1a(&geometry_text(model)) }
    }

    /// Whether `other` is the same arm: the same geometry (the name is for people; two files
    /// may name one arm differently, and one name may be given to two arms).
    #[must_use]
    pub fn same_arm(&self, other: &Self) -> bool {
        self.geometry == other.geometry
    }
}

impl ArmIdentity {
    /// What this arm (a node's) is to a console on `ours`, in words: `kuka_kr16_2, and this
    /// console is on RV80 (proxy geometry)`, or, of one name, the geometries' hashes.
    #[must_use]
    pub fn against(&self, ours: &Self) -> String {
        if self.name == ours.name {
            format!(
                "{} of another geometry than this console's {} (hash {:08x}, not {:08x})",
                self.name,
                ours.name,
                self.geometry >> 32,
                ours.geometry >> 32
            )
        } else {
            format!("{}, and this console is on {}", self.name, ours.name)
        }
    }
}

/// The geometry as text: every joint's origin and axis in R0 at q = 0 (mm, unit), range (°) and
/// speed (°/s), then the flange (mm, quaternion) and the gripper centre (mm).
fn geometry_text(model: &ArmModel) -> String {
    let pose = model.forward(&Joints::zeros());
    let mut out = String::new();
    for (j, joint) in model.joints.iter().enumerate() {
        let o = pose.joint_origin(j) * 1000.0;
        let a = pose.joint_axis(j);
        let _ = write!(
            out,
            "{:.2} {:.2} {:.2} {:.6} {:.6} {:.6} {:.3} {:.3} {:.3};",
            o.x,
            o.y,
            o.z,
            a.x,
            a.y,
            a.z,
            joint.min_rad.to_degrees(),
            joint.max_rad.to_degrees(),
            joint.max_speed_rad_s.to_degrees()
        );
    }
    let f = &model.link6_from_flange;
    let t = f.translation.vector * 1000.0;
    let r = f.rotation.coords;
    let _ = write!(
        out,
        "{:.2} {:.2} {:.2} {:.6} {:.6} {:.6} {:.6};",
        t.x, t.y, t.z, r.x, r.y, r.z, r.w
    );
    let g = model.gripper_centre_in_ra * 1000.0;
    let _ = write!(out, "{:.2} {:.2} {:.2}", g.x, g.y, g.z);
    // "-0.00" and "0.00" are one number.
    out.replace("-0.00 ", "0.00 ").replace("-0.000000 ", "0.000000 ")
}

/// FNV-1a, 64 bits: a stable hash (the standard library's is not stable between releases).
#[must_use]
pub fn fnv1a(text: &str) -> u64 {
    text.bytes()
        .fold(0xcbf2_9ce4_8422_2325_u64, |h, b| (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rv80() -> ArmModel {
        ArmModel::rv80().unwrap()
    }

    #[test]
    fn one_arm_has_one_identity_and_a_change_of_geometry_another() {
        let a = ArmIdentity::of(&rv80());
        assert!(a.same_arm(&ArmIdentity::of(&rv80())));
        // A millimetre on one joint's origin, or one degree of range, is another arm.
        let mut moved = rv80();
        moved.joints[2].origin.translation.vector.x += 0.001;
        assert!(!a.same_arm(&ArmIdentity::of(&moved)));
        let mut narrower = rv80();
        narrower.joints[4].max_rad -= 1f64.to_radians();
        assert!(!a.same_arm(&ArmIdentity::of(&narrower)));
        // The name alone does not make another arm.
        let mut renamed = rv80();
        renamed.name = "my RV80".to_owned();
        assert!(a.same_arm(&ArmIdentity::of(&renamed)));
        let kuka = ArmIdentity { name: "kuka_kr16_2".to_owned(), geometry: 1 };
        assert_eq!(kuka.against(&a), "kuka_kr16_2, and this console is on RV80 (proxy geometry)");
        let other = ArmIdentity::of(&moved);
        assert!(other.against(&a).contains("of another geometry than this console's RV80"));
    }
}
