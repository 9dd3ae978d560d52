//! The 3D view's content: the arm at its joints, the memory of space (absolute points and
//! trihedra, the OT's points and trihedra moving with the gripper, their numbers), the active OT
//! point, the target of an automatic move, the line, axis or plane of each stick coordination,
//! and the trace of the OT point — as a plain scene for the renderer.
//!
//! A trihedron is an orientation without a position: the absolute ones stand in a row along the
//! floor's front edge, labelled; the OT's stand at the active OT point, moving with it.

use std::sync::Arc;

use glam::Vec3;
use nalgebra::{Point3, UnitQuaternion};
use teleassist_render::{
    Camera, Colour, Emphasis, Mesh, MeshInstance, PickId, PlanePatch, PointMarker, Scene, Segment,
    TrihedronMarker, View,
};

use super::cell_scene::{CellInputs, add_cell, nearness, tint};
use super::convert::{self, mm, point as g, rotation as gq, vector as gv};
use crate::cell::Proximity;
use crate::interpreter::{CoordinationSet, Group};
use crate::memory::{SpaceMemory, TableKind};
use crate::robot::{ArmModel, Joints};

/// What an element of the view is, as a pick answers it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ViewElement {
    /// A point of MA or MP.
    Point(TableKind, usize),
    /// A trihedron of TA or TP.
    Trihedron(TableKind, usize),
    /// A link of the arm: 0 the base, 1–6 the links.
    Link(usize),
}

impl ViewElement {
    /// Its pick identifier.
    #[must_use]
    pub fn id(self) -> PickId {
        let table = |t: TableKind| match t {
            TableKind::Ma => 0,
            TableKind::Ta => 1,
            TableKind::Mp => 2,
            TableKind::Tp => 3,
            // Obstacles are neither points nor trihedra: no element of the view is one yet.
            TableKind::Ob => 4,
        };
        PickId(match self {
            Self::Point(t, n) | Self::Trihedron(t, n) => (table(t) << 32) | n as u64,
            Self::Link(k) => (8 << 32) | k as u64,
        })
    }

    /// The element a pick identifier stands for.
    #[must_use]
    pub fn from_id(id: PickId) -> Option<Self> {
        let (kind, n) = (id.0 >> 32, (id.0 & 0xffff_ffff) as usize);
        Some(match kind {
            0 => Self::Point(TableKind::Ma, n),
            1 => Self::Trihedron(TableKind::Ta, n),
            2 => Self::Point(TableKind::Mp, n),
            3 => Self::Trihedron(TableKind::Tp, n),
            8 => Self::Link(n),
            _ => return None,
        })
    }
}

/// Frames the arm and the memory in `camera`, from where it looks, with the floor's near half in
/// view.
pub fn frame(camera: &mut Camera, scene: &Scene, aspect: f32) {
    if let Some((lo, hi)) = scene.bounds() {
        camera.fit(
            (lo.min(Vec3::new(-0.4, -0.7, 0.0)), hi.max(Vec3::new(1.4, 0.7, 1.8))),
            aspect * 1.15,
        );
    }
}

/// What the view shows.
pub struct ViewInputs<'a> {
    /// The arm.
    pub model: &'a ArmModel,
    /// Its link meshes (base, links 1–6).
    pub meshes: &'a [Arc<Mesh>; 7],
    /// Its joints, radians.
    pub joints: Joints,
    /// The memory of space.
    pub memory: &'a SpaceMemory,
    /// The stick coordinations in force.
    pub coordinations: &'a CoordinationSet,
    /// The target of the automatic move under way: the guided point in R0 and R_A's attitude.
    pub target: Option<(Point3<f64>, UnitQuaternion<f64>)>,
    /// The OT point's path, R0, metres.
    pub trace: &'a [Point3<f64>],
    /// The element under the mouse.
    pub hovered: Option<ViewElement>,
    /// The element selected.
    pub selected: Option<ViewElement>,
    /// The work cell's nearest pair within the influence distance.
    pub nearest: Option<Proximity>,
    /// The pair that took the protective stop in force, if the cell took it.
    pub cell_stop: Option<Proximity>,
}

// Linear colours (the target is sRGB): an industrial orange, a dark grey.
const ARM: Colour = [0.86, 0.3, 0.035, 1.0];
const DARK: Colour = [0.09, 0.095, 0.11, 1.0];
const ABSOLUTE_POINT: Colour = [0.25, 0.7, 1.0, 1.0];
const OT_POINT: Colour = [0.85, 0.35, 0.95, 1.0];
const ACTIVE_TOOL: Colour = [1.0, 0.95, 0.2, 1.0];
const TARGET: Colour = [0.3, 1.0, 0.55, 1.0];
const POSITION_GROUP: Colour = [0.2, 0.95, 0.95, 1.0];
const ORIENTATION_GROUP: Colour = [1.0, 0.35, 0.55, 1.0];

impl<'a> ViewInputs<'a> {
    /// The arm at `joints` among the memory and the coordinations, and nothing else: no motion
    /// under way, no trace, nothing under the mouse or selected, the cell quiet.
    #[must_use]
    pub fn still(
        model: &'a ArmModel,
        meshes: &'a [Arc<Mesh>; 7],
        joints: Joints,
        memory: &'a SpaceMemory,
        coordinations: &'a CoordinationSet,
    ) -> Self {
        Self {
            model,
            meshes,
            joints,
            memory,
            coordinations,
            target: None,
            trace: &[],
            hovered: None,
            selected: None,
            nearest: None,
            cell_stop: None,
        }
    }
}

impl ViewInputs<'_> {
    fn emphasis(&self, e: ViewElement) -> Emphasis {
        if self.selected == Some(e) {
            Emphasis::Selected
        } else if self.hovered == Some(e) {
            Emphasis::Hovered
        } else {
            Emphasis::Normal
        }
    }

    /// The scene, seen from `view` and framed on the arm and the memory.
    #[must_use]
    pub fn scene(&self, view: View, aspect: f32) -> Scene {
        let mut scene = Scene { meshes: self.meshes.to_vec(), ..Scene::default() };
        let pose = self.model.forward(&self.joints);
        self.arm(&mut scene, &pose);
        for (n, p) in self.memory.ma.iter() {
            let e = ViewElement::Point(TableKind::Ma, n);
            let position = mm(p);
            scene.points.push(PointMarker {
                position,
                radius: 0.022,
                colour: ABSOLUTE_POINT,
                label: Some(format!("MA{n:02}")),
                id: Some(e.id()),
                emphasis: self.emphasis(e),
                attached: false,
            });
        }
        for (n, p) in self.memory.mp.iter() {
            let e = ViewElement::Point(TableKind::Mp, n);
            let active = n == self.memory.active_tool;
            let position = g(&pose.point_in_world(&(p / 1000.0)));
            let (radius, colour) = if active { (0.026, ACTIVE_TOOL) } else { (0.018, OT_POINT) };
            scene.points.push(PointMarker {
                position,
                radius,
                colour,
                label: Some(format!("MP{n:02}")),
                id: Some(e.id()),
                emphasis: self.emphasis(e),
                attached: true,
            });
        }
        for (k, (n, q)) in self.memory.ta.iter().enumerate() {
            let e = ViewElement::Trihedron(TableKind::Ta, n);
            let position = Vec3::new(1.85, -1.3 + 0.36 * k as f32, 0.02);
            scene.trihedra.push(TrihedronMarker {
                position,
                rotation: gq(q),
                size: 0.16,
                label: Some(format!("TA{n:02}")),
                id: Some(e.id()),
                emphasis: self.emphasis(e),
                attached: false,
            });
        }
        let tool = self.memory.active_tool_mm().unwrap_or_default() / 1000.0;
        let at_tool = g(&pose.point_in_world(&tool));
        for (n, q) in self.memory.tp.iter() {
            let e = ViewElement::Trihedron(TableKind::Tp, n);
            let rotation = gq(&(pose.rotation() * q));
            scene.trihedra.push(TrihedronMarker {
                position: at_tool,
                rotation,
                size: 0.12,
                label: (n > 0).then(|| format!("TP{n:02}")),
                id: Some(e.id()),
                emphasis: self.emphasis(e),
                attached: true,
            });
        }
        if let Some((point, rotation)) = &self.target {
            scene.points.push(PointMarker {
                position: g(point),
                radius: 0.03,
                colour: TARGET,
                label: Some("target".into()),
                id: None,
                emphasis: Emphasis::Normal,
                attached: false,
            });
            scene.trihedra.push(TrihedronMarker {
                position: g(point),
                rotation: gq(rotation),
                size: 0.14,
                label: None,
                id: None,
                emphasis: Emphasis::Normal,
                attached: false,
            });
        }
        self.coordination_geometry(&mut scene, &pose);
        scene.trace = self.trace.iter().map(g).collect();
        let mut camera = Camera::default();
        camera.set_view(view);
        frame(&mut camera, &scene, aspect);
        scene.camera = camera;
        // Framed on the arm and the memory; the cell's obstacles may reach beyond.
        add_cell(
            &mut scene,
            &CellInputs {
                memory: self.memory,
                world_from_ra: self.model.world_from_ra(&self.joints),
                nearest: self.nearest,
                cell_stop: self.cell_stop,
            },
        );
        scene
    }

    /// The arm's seven bodies, the one nearest the cell tinted.
    fn arm(&self, scene: &mut Scene, pose: &crate::robot::ArmPose) {
        for k in 0..7 {
            let transform = if k == 0 {
                glam::Mat4::IDENTITY
            } else {
                convert::transform(&pose.world_from_link[k - 1])
            };
            let base = if matches!(k, 0 | 5 | 6) { DARK } else { ARM };
            // The link nearest the cell turns red as it nears.
            let near = self.nearest.filter(|p| p.body == k);
            let colour = near.map_or(base, |p| {
                let margins =
                    self.memory.margins.for_pair(crate::cell::proximity::is_own(p.body, p.other));
                tint(base, [0.95, 0.08, 0.04, 1.0], nearness(p.distance, &margins))
            });
            let e = ViewElement::Link(k);
            scene.instances.push(MeshInstance {
                mesh: k,
                transform,
                colour,
                id: Some(e.id()),
                emphasis: self.emphasis(e),
            });
        }
    }

    fn coordination_geometry(&self, scene: &mut Scene, pose: &crate::robot::ArmPose) {
        for command in self.coordinations.commands() {
            // ORIENT's elevation axis follows the present pointing direction.
            let world_dirs: Vec<Vec3> = command
                .dofs
                .iter()
                .filter(|d| !d.tool_frame)
                .map(|d| {
                    if d.follows_pointing {
                        gv(&crate::control::strategy::pointing_axes(&pose.rotation()).1)
                    } else {
                        gv(&d.direction)
                    }
                })
                .collect();
            match command.group {
                Group::Position => {
                    let Some(origin) = command.origin else { continue };
                    let o = g(&origin);
                    match world_dirs.as_slice() {
                        [d] => scene.segments.push(Segment {
                            from: o - *d * 1.5,
                            to: o + *d * 1.5,
                            colour: POSITION_GROUP,
                            radius: 0.004,
                        }),
                        [a, b] => scene.planes.push(PlanePatch {
                            centre: o,
                            u: *a * 0.5,
                            v: *b * 0.5,
                            colour: [0.2, 0.95, 0.95, 0.22],
                        }),
                        _ => {}
                    }
                }
                Group::Orientation => {
                    let centre =
                        command.centre_in_ra.map_or(Vec3::ZERO, |c| g(&pose.point_in_world(&c)));
                    for d in &world_dirs {
                        scene.segments.push(Segment {
                            from: centre - *d * 0.6,
                            to: centre + *d * 0.6,
                            colour: ORIENTATION_GROUP,
                            radius: 0.004,
                        });
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pick_ids_round_trip() {
        for e in [
            ViewElement::Point(TableKind::Ma, 3),
            ViewElement::Trihedron(TableKind::Tp, 9999),
            ViewElement::Link(6),
        ] {
            assert_eq!(ViewElement::from_id(e.id()), Some(e));
        }
    }
}
