//! What an arm's URDF says it looks like, and what its collision shapes are: each link's
//! `<visual>` (and `<collision>`) elements (a mesh file with its
//! scale, a box, a cylinder, a capsule, a sphere; a colour where its material gives one), placed on
//! the arm's seven bodies (the base, links 1 to 6) in the body's frame. A link joined by fixed
//! joints (the `base` frame, the flange, a `Link1`) belongs to the body it hangs from; one behind a
//! joint that is not the arm's (a gripper's finger) is drawn at that joint's zero. The files are
//! named as written (`package://`, `file://`, relative): [`super::packages`] finds them.

use std::collections::{HashMap, HashSet};

use nalgebra::Isometry3;

use crate::robot::model::isometry_xyz_rpy;
use crate::robot::{ArmModel, RobotError};

/// The largest distance or size, metres, a visual element may have: past it, a number meant in
/// other units (or a hostile file) that the renderer's 32-bit floats would not hold well.
const LARGEST_M: f64 = 1000.0;
/// A mesh's scale, in magnitude, lies within this factor of 1 on each axis.
const LARGEST_SCALE: f64 = 1e6;

/// The shape of one visual element, in its own frame (URDF's conventions: a box centred, a
/// cylinder and a capsule along z, centred).
#[derive(Debug, Clone, PartialEq)]
pub enum VisualShape {
    /// A mesh file, as the URDF names it, and its scale along x, y, z.
    Mesh {
        /// The file name as written.
        filename: String,
        /// The scale.
        scale: [f64; 3],
    },
    /// A box of these sizes, metres.
    Box {
        /// Sizes along x, y, z.
        size: [f64; 3],
    },
    /// A cylinder.
    Cylinder {
        /// Radius, metres.
        radius: f64,
        /// Length, metres.
        length: f64,
    },
    /// A capsule (a cylinder with round ends; `length` between the ends' centres).
    Capsule {
        /// Radius, metres.
        radius: f64,
        /// Length, metres.
        length: f64,
    },
    /// A sphere.
    Sphere {
        /// Radius, metres.
        radius: f64,
    },
}

/// One visual element placed on a body of the arm.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyVisual {
    /// Which body: 0 the base, 1 to 6 the links.
    pub body: usize,
    /// The URDF link it belongs to (for messages).
    pub link: String,
    /// The element's frame in the body's frame.
    pub body_from_visual: Isometry3<f64>,
    /// Its shape.
    pub shape: VisualShape,
    /// Its colour (red, green, blue, alpha, 0 to 1), where its material gives one.
    pub rgba: Option<[f64; 4]>,
}

/// The visual elements of the arm `model` was loaded from (`text`, its URDF), on its bodies.
///
/// # Errors
/// [`RobotError::UrdfParse`] for text that is not a URDF, [`RobotError::UrdfChain`] naming the
/// link when an origin, a scale or a size is not a finite number (sizes: positive).
pub fn visuals(text: &str, model: &ArmModel) -> Result<Vec<BodyVisual>, RobotError> {
    elements(text, model, Element::Visual)
}

/// The collision elements of the arm `model` was loaded from (`text`, its URDF), on its bodies,
/// as [`visuals`] places the visual ones (no colour).
///
/// # Errors
/// As [`visuals`].
pub fn collisions(text: &str, model: &ArmModel) -> Result<Vec<BodyVisual>, RobotError> {
    elements(text, model, Element::Collision)
}

/// Which of a link's elements.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Element {
    Visual,
    Collision,
}

fn elements(text: &str, model: &ArmModel, which: Element) -> Result<Vec<BodyVisual>, RobotError> {
    let robot =
        urdf_rs::read_from_string(text).map_err(|e| RobotError::UrdfParse(e.to_string()))?;
    let colours: HashMap<&str, [f64; 4]> = robot
        .materials
        .iter()
        .filter_map(|m| m.color.as_ref().map(|c| (m.name.as_str(), c.rgba.0)))
        .collect();
    let mut children: HashMap<&str, Vec<&urdf_rs::Joint>> = HashMap::new();
    let mut parented = HashSet::new();
    for j in &robot.joints {
        children.entry(j.parent.link.as_str()).or_default().push(j);
        parented.insert(j.child.link.as_str());
    }
    let Some(root) = robot.links.iter().find(|l| !parented.contains(l.name.as_str())) else {
        return Err(bad("the URDF", "has no root link".to_owned()));
    };
    // Each link's body and its frame in the body's, from the root down.
    let mut placed: HashMap<&str, (usize, Isometry3<f64>)> = HashMap::new();
    let mut todo = vec![(root.name.as_str(), 0, Isometry3::identity())];
    while let Some((link, body, frame)) = todo.pop() {
        if placed.insert(link, (body, frame)).is_some() {
            continue; // a malformed tree that comes back to a link: placed once
        }
        for j in children.get(link).map_or(&[][..], Vec::as_slice) {
            let arm = model.joints.iter().position(|a| a.name == j.name);
            let next = match arm {
                Some(k) => (k + 1, Isometry3::identity()),
                None => (body, frame * checked_origin(&j.origin, &j.child.link)?),
            };
            todo.push((j.child.link.as_str(), next.0, next.1));
        }
    }
    let mut out = Vec::new();
    for link in &robot.links {
        let Some(&(body, frame)) = placed.get(link.name.as_str()) else { continue };
        let found: Vec<(&urdf_rs::Pose, &urdf_rs::Geometry, Option<[f64; 4]>)> = match which {
            Element::Visual => link
                .visual
                .iter()
                .map(|v| {
                    let rgba = v.material.as_ref().and_then(|m| {
                        let own = m.color.as_ref().map(|c| c.rgba.0);
                        own.or_else(|| colours.get(m.name.as_str()).copied())
                    });
                    (&v.origin, &v.geometry, rgba)
                })
                .collect(),
            Element::Collision => {
                link.collision.iter().map(|c| (&c.origin, &c.geometry, None)).collect()
            }
        };
        for (origin, geometry, rgba) in found {
            let shape = shape(geometry).map_err(|why| bad(&link.name, why))?;
            out.push(BodyVisual {
                body,
                link: link.name.clone(),
                body_from_visual: frame * checked_origin(origin, &link.name)?,
                shape,
                rgba: rgba.filter(|c| c.iter().all(|x| x.is_finite())),
            });
        }
    }
    Ok(out)
}

fn checked_origin(pose: &urdf_rs::Pose, link: &str) -> Result<Isometry3<f64>, RobotError> {
    let (xyz, rpy) = (pose.xyz.0, pose.rpy.0);
    let finite = xyz.iter().chain(&rpy).all(|v| v.is_finite());
    if finite && xyz.iter().all(|v| v.abs() <= LARGEST_M) {
        Ok(isometry_xyz_rpy(xyz, rpy))
    } else {
        Err(bad(link, format!("has an origin that is not finite numbers within {LARGEST_M} m")))
    }
}

fn shape(geometry: &urdf_rs::Geometry) -> Result<VisualShape, String> {
    let positive = |what: &str, v: f64| {
        if v.is_finite() && v > 0.0 && v <= LARGEST_M {
            Ok(v)
        } else {
            Err(format!("has a {what} of {v} (a size is above 0 and up to {LARGEST_M} m)"))
        }
    };
    Ok(match geometry {
        urdf_rs::Geometry::Mesh { filename, scale } => {
            let scale = scale.as_ref().map_or([1.0; 3], |s| s.0);
            let fits =
                |s: &f64| s.is_finite() && (1.0 / LARGEST_SCALE..=LARGEST_SCALE).contains(&s.abs());
            if !scale.iter().all(fits) {
                return Err(format!(
                    "scales its mesh {filename} by {} {} {} (each within {LARGEST_SCALE:e} times 1, \
                     either way)",
                    scale[0], scale[1], scale[2]
                ));
            }
            VisualShape::Mesh { filename: filename.clone(), scale }
        }
        urdf_rs::Geometry::Box { size } => {
            let s = size.0;
            for v in s {
                positive("box size", v)?;
            }
            VisualShape::Box { size: s }
        }
        urdf_rs::Geometry::Cylinder { radius, length } => VisualShape::Cylinder {
            radius: positive("cylinder radius", *radius)?,
            length: positive("cylinder length", *length)?,
        },
        urdf_rs::Geometry::Capsule { radius, length } => VisualShape::Capsule {
            radius: positive("capsule radius", *radius)?,
            length: positive("capsule length", *length)?,
        },
        urdf_rs::Geometry::Sphere { radius } => {
            VisualShape::Sphere { radius: positive("sphere radius", *radius)? }
        }
    })
}

fn bad(link: &str, why: impl std::fmt::Display) -> RobotError {
    RobotError::UrdfChain { reason: format!("link {link} {why}") }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use super::*;
    use crate::robot::urdf::{from_urdf, to_urdf};

    /// The shipped arm's URDF with visuals added: on link 3, and on a frame fixed to link 6.
    fn with_visuals() -> (String, ArmModel) {
        let model = ArmModel::rv80().unwrap();
        let text = to_urdf(&model)
            .replace(
                "<link name=\"link_3\"/>",
                "<link name=\"link_3\"><visual><origin xyz=\"0.1 0 0\" rpy=\"0 0 0\"/>\
                 <geometry><box size=\"0.2 0.1 0.1\"/></geometry><material name=\"orange\"/>\
                 </visual></link>",
            )
            .replace(
                "<link name=\"tcp\"/>",
                "<link name=\"tcp\"><visual><geometry><mesh filename=\"package://arm/m.stl\" \
                 scale=\"0.001 0.001 0.001\"/></geometry><material name=\"grey\"><color \
                 rgba=\"0.5 0.5 0.5 1\"/></material></visual></link>",
            )
            .replace(
                "</robot>",
                "<material name=\"orange\"><color rgba=\"1 0.5 0 1\"/></material></robot>",
            );
        let loaded = from_urdf(&text, &model).unwrap();
        (text, loaded)
    }

    #[test]
    fn each_visual_is_on_its_body_in_that_bodys_frame() {
        let (text, model) = with_visuals();
        let v = visuals(&text, &model).unwrap();
        assert_eq!(v.len(), 2);
        let block = v.iter().find(|v| v.link == "link_3").unwrap();
        assert_eq!(block.body, 3);
        assert!((block.body_from_visual.translation.vector.x - 0.1).abs() < 1e-12);
        assert_eq!(block.rgba, Some([1.0, 0.5, 0.0, 1.0]), "the robot's named material");
        let tool = v.iter().find(|v| v.link == "tcp").unwrap();
        assert_eq!(tool.body, 6, "the gripper centre's frame hangs from link 6");
        // Its frame is the flange's then the tcp's: as the forward kinematics put it.
        let pose = model.forward(&crate::robot::Joints::zeros());
        let at = pose.world_from_link[5] * tool.body_from_visual;
        let p_in_flange = model.link6_from_flange.inverse_transform_point(&model.wrist_in_link6);
        let tcp = pose.world_from_flange
            * nalgebra::Point3::from(p_in_flange.coords + model.gripper_centre_in_ra);
        assert!((at.translation.vector - tcp.coords).norm() < 1e-9);
        assert!(
            matches!(&tool.shape, VisualShape::Mesh { filename, .. } if filename == "package://arm/m.stl")
        );
    }

    #[test]
    fn a_size_that_is_not_a_positive_number_names_its_link() {
        let (text, model) = with_visuals();
        let bad = text.replace("size=\"0.2 0.1 0.1\"", "size=\"0.2 -0.1 0.1\"");
        let err = visuals(&bad, &model).unwrap_err().to_string();
        assert!(err.contains("link_3") && err.contains("box size"), "{err}");
        // A scale the renderer's floats would round to nothing, an origin a kilometre away.
        let tiny = text.replace("scale=\"0.001 0.001 0.001\"", "scale=\"1e-50 0.001 0.001\"");
        let err = visuals(&tiny, &model).unwrap_err().to_string();
        assert!(err.contains("link tcp") && err.contains("scales its mesh"), "{err}");
        let far = text.replace("<origin xyz=\"0.1 0 0\"", "<origin xyz=\"2000 0 0\"");
        let err = visuals(&far, &model).unwrap_err().to_string();
        assert!(err.contains("link_3") && err.contains("within 1000 m"), "{err}");
    }
}
