//! URDF in and out: the URDF generated from the robot data file (`assets/rv80.urdf`), and any
//! other arm loaded from a URDF (six revolute joints in series from the root).

use std::fmt::Write as _;

use nalgebra::Isometry3;

#[cfg(feature = "urdf")]
mod chain;
#[cfg(feature = "urdf")]
pub mod packages;
#[cfg(feature = "urdf")]
mod read;
#[cfg(feature = "urdf")]
pub mod visuals;
#[cfg(feature = "urdf")]
pub use read::from_urdf;

use super::ArmModel;

/// Names of the links the generated URDF uses, base to flange; the meshes carry the same names.
pub const LINK_NAMES: [&str; 8] =
    ["base_link", "link_1", "link_2", "link_3", "link_4", "link_5", "link_6", "flange"];

/// Writes the URDF of an arm model: a revolute joint per chain joint, then a fixed joint to the
/// flange and one to the gripper centre (`tcp`).
#[must_use]
pub fn to_urdf(model: &ArmModel) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "<?xml version=\"1.0\"?>");
    let _ = writeln!(
        out,
        "<!-- Generated from assets/rv80.toml by `teleassist robot urdf`; do not edit. -->"
    );
    let _ = writeln!(out, "<!-- {} -->", model.name);
    let _ = writeln!(out, "<robot name=\"rv80\">");
    for link in LINK_NAMES.iter().chain(&["tcp"]) {
        let _ = writeln!(out, "  <link name=\"{link}\"/>");
    }
    for (i, joint) in model.joints.iter().enumerate() {
        let _ = writeln!(out, "  <joint name=\"{}\" type=\"revolute\">", joint.name);
        write_origin(&mut out, &joint.origin);
        let _ = writeln!(out, "    <parent link=\"{}\"/>", LINK_NAMES[i]);
        let _ = writeln!(out, "    <child link=\"{}\"/>", LINK_NAMES[i + 1]);
        let a = joint.axis;
        let _ = writeln!(out, "    <axis xyz=\"{} {} {}\"/>", num(a.x), num(a.y), num(a.z));
        let _ = writeln!(
            out,
            "    <limit lower=\"{}\" upper=\"{}\" velocity=\"{}\" effort=\"0\"/>",
            num(joint.min_rad),
            num(joint.max_rad),
            num(joint.max_speed_rad_s)
        );
        let _ = writeln!(out, "  </joint>");
    }
    let _ = writeln!(out, "  <joint name=\"flange_joint\" type=\"fixed\">");
    write_origin(&mut out, &model.link6_from_flange);
    let _ =
        writeln!(out, "    <parent link=\"link_6\"/>\n    <child link=\"flange\"/>\n  </joint>");
    // The gripper centre is given in R_A (origin P); in the flange frame it is shifted by −PF.
    let p_in_flange = model.link6_from_flange.inverse_transform_point(&model.wrist_in_link6);
    let tcp = p_in_flange.coords + model.gripper_centre_in_ra;
    let _ = writeln!(out, "  <joint name=\"tcp_joint\" type=\"fixed\">");
    write_origin(&mut out, &Isometry3::translation(tcp.x, tcp.y, tcp.z));
    let _ = writeln!(out, "    <parent link=\"flange\"/>\n    <child link=\"tcp\"/>\n  </joint>");
    let _ = writeln!(out, "</robot>");
    out
}

fn write_origin(out: &mut String, iso: &Isometry3<f64>) {
    let t = iso.translation.vector;
    let (r, p, y) = iso.rotation.euler_angles();
    let _ = writeln!(
        out,
        "    <origin xyz=\"{} {} {}\" rpy=\"{} {} {}\"/>",
        num(t.x),
        num(t.y),
        num(t.z),
        num(r),
        num(p),
        num(y)
    );
}

/// A number with enough digits to round-trip to 1e-12, without "-0".
fn num(v: f64) -> String {
    let rounded = (v * 1e12).round() / 1e12;
    if rounded == 0.0 { "0".to_owned() } else { format!("{rounded}") }
}
