//! The arm's collision shapes from its URDF's `<collision>` elements, for the work cell: a mesh
//! file (read as the visual ones are, bounded alike) becomes the convex hull of its vertices in
//! its body's frame ([`bounded_hull`]: its repeated vertices merged, a dense one coarsened, never
//! shrunk), a box, a cylinder or
//! a sphere stays itself, a capsule is a cylinder and two spheres. A hull holds every concavity
//! of its mesh: the cell may stop the arm a little earlier than the link's surface needs, never
//! later. ROS-Industrial's collision meshes are hulls already.

use nalgebra::{Point3, Vector3};
use teleassist_core::cell::mesh::bounded_hull;
use teleassist_core::robot::collision::{ArmCollision, Solid};
use teleassist_core::robot::urdf::packages::PackagePaths;
use teleassist_core::robot::urdf::visuals::{VisualShape, collisions};

use super::{ArmFilesError, MAX_TRIANGLES, ReadFile, disk_reader, shape_mesh};
use crate::robot::ArmModel;

/// The collision shapes of `model` from its URDF `text` (a file's, whose files `paths` finds),
/// `None` when it gives none.
///
/// # Errors
/// As [`from_urdf`].
pub fn from_urdf_file(
    model: &ArmModel,
    text: &str,
    paths: &PackagePaths,
) -> Result<Option<ArmCollision>, ArmFilesError> {
    let mut total = 0_u64;
    from_urdf(model, text, &mut disk_reader(paths, &mut total))
}

/// The collision shapes of `model` from its URDF `text`, each mesh file's bytes given by `read`;
/// `None` when it gives none.
///
/// # Errors
/// [`ArmFilesError::Urdf`] for the URDF, [`ArmFilesError::File`] naming the link for a file
/// `read` could not give, that is not a mesh or whose hull has no volume,
/// [`ArmFilesError::TooLarge`] past [`MAX_TRIANGLES`].
pub fn from_urdf(
    model: &ArmModel,
    text: &str,
    read: &mut ReadFile<'_>,
) -> Result<Option<ArmCollision>, ArmFilesError> {
    let elements = collisions(text, model)?;
    if elements.is_empty() {
        return Ok(None);
    }
    let mut out = ArmCollision::default();
    let mut meshes = 0;
    let mut read_so_far = 0;
    for c in &elements {
        let Some(body) = out.bodies.get_mut(c.body) else { continue };
        let at = c.body_from_visual;
        match c.shape {
            VisualShape::Box { size } => {
                let half = Vector3::new(size[0], size[1], size[2]) / 2.0;
                body.push(Solid::Box { at, half });
            }
            VisualShape::Cylinder { radius, length } => {
                body.push(Solid::Cylinder { at, radius, length });
            }
            VisualShape::Sphere { radius } => {
                body.push(Solid::Sphere { centre: at * Point3::origin(), radius });
            }
            VisualShape::Capsule { radius, length } => {
                body.push(Solid::Cylinder { at, radius, length });
                for z in [-length / 2.0, length / 2.0] {
                    body.push(Solid::Sphere { centre: at * Point3::new(0.0, 0.0, z), radius });
                }
            }
            VisualShape::Mesh { .. } => {
                let mesh = shape_mesh(c, read, MAX_TRIANGLES.saturating_sub(read_so_far))?;
                read_so_far += (mesh.indices.len() / 3).max(mesh.positions.len());
                if read_so_far > MAX_TRIANGLES {
                    return Err(ArmFilesError::TooLarge { link: c.link.clone() });
                }
                let points: Vec<Point3<f64>> = mesh
                    .positions
                    .iter()
                    .map(|p| at * Point3::new(f64::from(p.x), f64::from(p.y), f64::from(p.z)))
                    .collect();
                let hull = bounded_hull(&points).map_err(|why| ArmFilesError::File {
                    link: c.link.clone(),
                    why: format!("{}: {why}", mesh_name(&c.shape)),
                })?;
                body.push(Solid::Hull(hull));
                meshes += 1;
            }
        }
    }
    out.source = format!(
        "the {} collision elements of its URDF ({meshes} meshes as their convex hulls)",
        elements.len()
    );
    Ok(Some(out))
}

/// The mesh file an element names, for messages.
fn mesh_name(shape: &VisualShape) -> &str {
    match shape {
        VisualShape::Mesh { filename, .. } => filename,
        _ => "its shape",
    }
}
