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
use teleassist_core::cell::body::{self, Piece};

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

/// One piece drawn into `mesh`, in the piece's frame.
fn draw(mesh: &mut Mesh, piece: &Piece) {
    match piece {
        Piece::Rod { a, b, radius } => {
            rod(mesh, convert::point(a), convert::point(b), convert::scalar(*radius));
        }
        Piece::Block { centre, half, z, x } => block(
            mesh,
            convert::point(centre),
            convert::vector(half),
            convert::vector(z),
            convert::vector(x),
        ),
        Piece::Hull(points) => {
            // Drawn as an obstacle's convex piece is (its points in millimetres).
            let mm: Vec<nalgebra::Vector3<f64>> = points.iter().map(|p| p.coords * 1e3).collect();
            mesh.append(&super::mesh_obstacle::mesh_of(&[mm]), Mat4::IDENTITY);
        }
        Piece::Ball { centre, radius } => mesh.append(
            &Mesh::sphere(12, 24),
            Mat4::from_scale_rotation_translation(
                Vec3::splat(convert::scalar(*radius)),
                Quat::IDENTITY,
                convert::point(centre),
            ),
        ),
    }
}

/// The seven meshes (base, links 1–6), each in its link's frame, for any arm of the class: the
/// body's pieces ([`teleassist_core::cell::body`]), which the controller checks against the
/// obstacles too, drawn: an arm's collision shapes where its URDF gives them.
#[must_use]
pub fn generate(model: &ArmModel) -> [Mesh; 7] {
    let mut out: [Mesh; 7] = Default::default();
    if model.collision.is_some() {
        for (mesh, pieces) in out.iter_mut().zip(body::pieces(model)) {
            for piece in &pieces {
                draw(mesh, piece);
            }
        }
        return out;
    }
    let pose = model.forward(&Joints::zeros());
    let mut world: [Mesh; 7] = Default::default();
    for (mesh, pieces) in world.iter_mut().zip(body::pieces_at_zero(model)) {
        for piece in &pieces {
            draw(mesh, piece);
        }
    }
    // Into each link's frame.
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

/// The meshes the view draws `model` with: the shipped ones for the shipped arm, else generated
/// from the arm's own geometry (the proxies the cell checks too; an arm's own meshes from its
/// URDF are the rest of issue 24).
///
/// # Errors
/// As [`rv80_meshes`].
pub fn for_arm(model: &ArmModel) -> Result<[Arc<Mesh>; 7], teleassist_render::mesh::ObjError> {
    if model.is_shipped() {
        return rv80_meshes();
    }
    Ok(generate(model).map(Arc::new))
}
