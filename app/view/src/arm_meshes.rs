//! The arm's link meshes: simple, recognisable shapes (pedestal, turret, shoulder, upper arm,
//! forearm, wrist, flange and gripper) generated from the arm's own geometry at q = 0 — each piece
//! spans the joints it joins — and stored in each link's frame as OBJ files in `assets/meshes/`,
//! from which the view loads them. `teleassist robot meshes` writes them; a test keeps the files
//! equal to what the data generates.

use std::sync::Arc;

use glam::{Mat4, Quat, Vec3};
use teleassist_render::Mesh;

use super::convert;
use crate::robot::urdf::LINK_NAMES;
use crate::robot::{ArmModel, Joints};

/// The shipped meshes, embedded (base link, then links 1 to 6).
pub const RV80_MESHES: [&str; 7] = [
    include_str!("../../../assets/meshes/base_link.obj"),
    include_str!("../../../assets/meshes/link_1.obj"),
    include_str!("../../../assets/meshes/link_2.obj"),
    include_str!("../../../assets/meshes/link_3.obj"),
    include_str!("../../../assets/meshes/link_4.obj"),
    include_str!("../../../assets/meshes/link_5.obj"),
    include_str!("../../../assets/meshes/link_6.obj"),
];

/// A cylinder of `radius` from `a` to `b`.
fn rod(mesh: &mut Mesh, a: Vec3, b: Vec3, radius: f32) {
    let d = b - a;
    if d.length() < 1e-6 {
        return;
    }
    let rotation = Quat::from_rotation_arc(Vec3::Z, d.normalize());
    mesh.append(
        &Mesh::frustum(24, 1.0),
        Mat4::from_scale_rotation_translation(Vec3::new(radius, radius, d.length()), rotation, a),
    );
}

/// A box of half-sizes `half` centred at `centre`, turned so that its Z follows `z` and its X
/// lies as near `x` as it can.
fn block(mesh: &mut Mesh, centre: Vec3, half: Vec3, z: Vec3, x: Vec3) {
    let z = z.normalize();
    let y = z.cross(x).normalize_or(z.any_orthonormal_vector());
    let x = y.cross(z);
    let rotation = Quat::from_mat3(&glam::Mat3::from_cols(x, y, z));
    mesh.append(&Mesh::cube(), Mat4::from_scale_rotation_translation(half, rotation, centre));
}

/// A joint housing: a short, fat cylinder along `axis` centred at `at`.
fn housing(mesh: &mut Mesh, at: Vec3, axis: Vec3, radius: f32, width: f32) {
    rod(mesh, at - axis * width / 2.0, at + axis * width / 2.0, radius);
}

/// The seven meshes (base, links 1–6), each in its link's frame, for any arm of the class.
#[must_use]
pub fn generate(model: &ArmModel) -> [Mesh; 7] {
    let pose = model.forward(&Joints::zeros());
    let o: Vec<Vec3> = (0..6).map(|i| convert::point(&pose.joint_origin(i))).collect();
    let e: Vec<Vec3> =
        (0..6).map(|i| convert::vector(&pose.joint_axis(i)).normalize_or_zero()).collect();
    let p = convert::point(&pose.wrist());
    let tool_z = convert::vector(&(pose.rotation() * nalgebra::Vector3::z())).normalize_or_zero();
    let flange = convert::vector(&pose.world_from_flange.translation.vector);
    let centre = convert::point(&pose.point_in_world(&model.gripper_centre_in_ra));
    let mut world: [Mesh; 7] = Default::default();
    // Base: a pedestal up to just under the turret.
    let turret_foot = o[0] + e[0] * (o[1] - o[0]).dot(e[0]) * 0.55;
    rod(&mut world[0], o[0], turret_foot - e[0] * 0.02, 0.34);
    rod(&mut world[0], o[0], o[0] + e[0] * 0.05, 0.45);
    // Link 1: the turret, and the shoulder housing offset on it.
    let shoulder_height = o[0] + e[0] * (o[1] - o[0]).dot(e[0]);
    rod(&mut world[1], turret_foot, shoulder_height, 0.29);
    block(
        &mut world[1],
        (shoulder_height + o[1]) / 2.0,
        Vec3::new(((o[1] - shoulder_height).length() / 2.0).max(0.12), 0.2, 0.18),
        e[0],
        o[1] - shoulder_height,
    );
    housing(&mut world[1], o[1] - e[1] * 0.18, e[1], 0.2, 0.12);
    // Link 2: the upper arm, shoulder to elbow.
    housing(&mut world[2], o[1], e[1], 0.17, 0.26);
    rod(&mut world[2], o[1], o[2], 0.12);
    housing(&mut world[2], o[2], e[2], 0.15, 0.26);
    // Link 3: the forearm: the elbow block out to where axis 4 passes nearest the elbow, then a
    // tube toward the wrist.
    let foot = p + e[3] * (o[2] - p).dot(e[3]);
    let split = foot + (p - foot) * 0.55;
    let offset = foot - o[2];
    let (z, half_len) =
        if offset.length() > 1e-3 { (offset, offset.length() / 2.0 + 0.1) } else { (e[3], 0.12) };
    block(&mut world[3], (o[2] + foot) / 2.0, Vec3::new(0.13, 0.13, half_len), z, e[2]);
    rod(&mut world[3], foot, split, 0.11);
    // Link 4: the wrist roll body up to the wrist.
    rod(&mut world[4], split, p - e[3] * 0.06, 0.09);
    // Link 5: the wrist pitch housing at P.
    housing(&mut world[5], p, e[4], 0.085, 0.17);
    rod(&mut world[5], p, p + tool_z * 0.09, 0.065);
    // Link 6: the flange, the gripper body and two fingers reaching the gripper centre.
    rod(&mut world[6], p + tool_z * 0.09, flange, 0.055);
    rod(&mut world[6], flange, flange + tool_z * 0.03, 0.09);
    let side = e[4];
    block(&mut world[6], flange + tool_z * 0.06, Vec3::new(0.11, 0.035, 0.03), tool_z, side);
    for s in [-1.0f32, 1.0] {
        let base = flange + tool_z * 0.09 + side * (0.07 * s);
        block(
            &mut world[6],
            (base + centre + side * (0.05 * s)) / 2.0,
            Vec3::new(0.012, 0.03, ((centre - base).dot(tool_z) / 2.0).max(0.01)),
            tool_z,
            side,
        );
    }
    // Into each link's frame.
    let mut out: [Mesh; 7] = Default::default();
    for (k, mesh) in world.iter().enumerate() {
        let link_from_world = if k == 0 {
            Mat4::IDENTITY
        } else {
            convert::transform(&pose.world_from_link[k - 1]).inverse()
        };
        out[k].append(mesh, link_from_world);
    }
    out
}

/// The OBJ text of each generated mesh, with its file name.
#[must_use]
pub fn generate_obj(model: &ArmModel) -> Vec<(String, String)> {
    generate(model)
        .iter()
        .enumerate()
        .map(|(k, mesh)| {
            let name = LINK_NAMES[k];
            let comment = format!("{name} of {}, in its link's frame (metres).\nGenerated from assets/rv80.toml by `teleassist robot meshes`; do not edit.", model.name);
            (format!("{name}.obj"), mesh.to_obj(&comment))
        })
        .collect()
}

/// The shipped meshes, read from their embedded OBJ text.
///
/// # Errors
/// The OBJ error of a broken file (a test rules it out).
pub fn rv80_meshes() -> Result<[Arc<Mesh>; 7], teleassist_render::mesh::ObjError> {
    let mut out: Vec<Arc<Mesh>> = Vec::with_capacity(7);
    for text in RV80_MESHES {
        out.push(Arc::new(Mesh::from_obj(text)?));
    }
    Ok(std::array::from_fn(|i| Arc::clone(&out[i])))
}
