//! Which arm a model is, as two ends of a link compare it: its name and a stable hash of its
//! geometry (the joints' origins, axes, ranges and speeds at q = 0, the flange and the gripper
//! centre). A console draws, plans and checks with its own model of the arm; on a node that
//! drives another arm it would show a pose the arm is not in and aim its motions at the wrong
//! places, so the node says which arm it drives and a console on another refuses to be its
//! console.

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

/// The longest arm name an identity keeps, characters.
pub const MAX_NAME: usize = 200;

impl ArmIdentity {
    /// The identity of `model`, its name made fit to show ([`ArmIdentity::fit_name`]).
    #[must_use]
    pub fn of(model: &ArmModel) -> Self {
        let shown: String =
            model.name.chars().map(|c| if unfit(c) { ' ' } else { c }).take(MAX_NAME).collect();
        let name = if shown.trim().is_empty() { "an unnamed arm".to_owned() } else { shown };
        Self { name, geometry: fnv1a(&geometry_text(model)) }
    }

    /// Whether `name` is one to show an operator: not blank, at most [`MAX_NAME`] characters,
    /// no control or formatting character (a line break, a terminal's escape, a bidirectional
    /// override). What a node or a file says is refused otherwise.
    #[must_use]
    pub fn fit_name(name: &str) -> bool {
        !name.trim().is_empty() && name.chars().count() <= MAX_NAME && !name.chars().any(unfit)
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
                "{} of another geometry than this console's {} (geometry {:016x}, not {:016x})",
                self.name, ours.name, self.geometry, ours.geometry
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
    let mut put = |values: &[(f64, i32)]| {
        let words: Vec<String> = values.iter().map(|&(v, d)| fixed(v, d)).collect();
        out.push_str(&words.join(" "));
        out.push(';');
    };
    for (j, joint) in model.joints.iter().enumerate() {
        let o = pose.joint_origin(j) * 1000.0;
        let a = pose.joint_axis(j);
        put(&[
            (o.x, 2),
            (o.y, 2),
            (o.z, 2),
            (a.x, 6),
            (a.y, 6),
            (a.z, 6),
            (joint.min_rad.to_degrees(), 3),
            (joint.max_rad.to_degrees(), 3),
            (joint.max_speed_rad_s.to_degrees(), 3),
        ]);
    }
    let f = &model.link6_from_flange;
    let t = f.translation.vector * 1000.0;
    // q and −q are one rotation: the one whose first component not zero once rounded (w, then
    // x, y, z) is positive.
    let r = f.rotation.coords;
    let first = [r.w, r.x, r.y, r.z].into_iter().find(|v| fixed(*v, 6) != fixed(0.0, 6));
    let r = if first.is_some_and(|v| v < 0.0) { -r } else { r };
    put(&[(t.x, 2), (t.y, 2), (t.z, 2), (r.x, 6), (r.y, 6), (r.z, 6), (r.w, 6)]);
    let g = model.gripper_centre_in_ra * 1000.0;
    put(&[(g.x, 2), (g.y, 2), (g.z, 2)]);
    out
}

/// A control character, or one of Unicode's format characters that reorder or hide text.
fn unfit(c: char) -> bool {
    c.is_control()
        || matches!(
            c,
            '\u{061c}'
                | '\u{180e}'
                | '\u{200b}'..='\u{200f}'
                | '\u{2028}'..='\u{202e}'
                | '\u{2060}'..='\u{206f}'
                | '\u{feff}'
        )
}

/// `v` rounded to `decimals`, as text, a negative zero written as zero (two machines whose
/// libraries differ in the last bit near zero give the same text).
fn fixed(v: f64, decimals: i32) -> String {
    let scale = 10f64.powi(decimals);
    let rounded = (v * scale).round() / scale + 0.0;
    #[allow(clippy::cast_sign_loss)] // a small positive count of decimals
    let d = decimals as usize;
    format!("{rounded:.d$}")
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
        // A sign lost near zero, or the flange's quaternion written as −q, is the same arm.
        let mut flipped = rv80();
        flipped.link6_from_flange.rotation =
            nalgebra::Unit::new_unchecked(-flipped.link6_from_flange.rotation.into_inner());
        flipped.gripper_centre_in_ra.x = -0.0;
        assert!(a.same_arm(&ArmIdentity::of(&flipped)));
        assert_eq!(fixed(-1e-9, 2), "0.00");
        // A name unfit to show is made fit; a node's or a file's is refused.
        let mut odd = rv80();
        odd.name = "arm\u{1b}[2J\u{202e}x".to_owned();
        let shown = ArmIdentity::of(&odd).name;
        assert!(ArmIdentity::fit_name(&shown), "{shown:?}");
        assert!(!ArmIdentity::fit_name("two\nlines") && !ArmIdentity::fit_name(" "));
        assert!(!ArmIdentity::fit_name("a\u{2028}b"), "a line separator");
        // A half turn about x (w = 0 up to rounding): q and −q alike.
        let mut half = rv80();
        half.link6_from_flange.rotation = nalgebra::UnitQuaternion::from_quaternion(
            nalgebra::Quaternion::new(1e-17, 1.0, 0.0, 0.0),
        );
        let mut other_sign = half.clone();
        other_sign.link6_from_flange.rotation = nalgebra::UnitQuaternion::from_quaternion(
            nalgebra::Quaternion::new(1e-17, -1.0, 0.0, 0.0),
        );
        assert!(ArmIdentity::of(&half).same_arm(&ArmIdentity::of(&other_sign)));
        assert!(!ArmIdentity::fit_name(&"x".repeat(MAX_NAME + 1)));
    }
}
