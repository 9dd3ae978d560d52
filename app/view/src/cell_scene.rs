//! The work cell in the 3D view: each obstacle of OB (boxes, cylinders, spheres, the convex pieces of meshes; the floor is the
//! view's own grid), tinted from neutral to red as the arm nears it, the held one moving with the
//! gripper; the nearest pair as a line with its distance; and a protective stop taken by the
//! cell, marked where the pair met.

use std::sync::{Arc, OnceLock};

use glam::{Mat4, Vec3};
use nalgebra::Isometry3;
use teleassist_render::{Colour, Emphasis, Mesh, MeshInstance, PointMarker, Scene, Segment};

use super::convert;
use crate::cell::{Other, Proximity};
use crate::memory::{Margins, ObstacleShape, SpaceMemory};

/// What the view shows of the cell.
#[derive(Debug, Clone, Copy)]
pub struct CellInputs<'a> {
    /// The memory of space (its OB table and margins).
    pub memory: &'a SpaceMemory,
    /// Where R_A is (a held obstacle moves with it).
    pub world_from_ra: Isometry3<f64>,
    /// The nearest pair, if one is within the influence distance.
    pub nearest: Option<Proximity>,
    /// The pair that took the protective stop in force.
    pub cell_stop: Option<Proximity>,
}

// Linear colours: a steel grey for obstacles, red for what is near, amber for the pair's line.
const OBSTACLE: Colour = [0.32, 0.36, 0.42, 1.0];
const NEAR: Colour = [0.95, 0.08, 0.04, 1.0];
const PAIR: Colour = [1.0, 0.62, 0.1, 1.0];
const STOPPED: Colour = [1.0, 0.05, 0.05, 1.0];

/// How near the pair is, 0 (at the influence distance) to 1 (at the stop distance).
#[must_use]
pub fn nearness(distance_m: f64, margins: &Margins) -> f32 {
    let (di, ds) = (margins.influence_mm / 1e3, margins.stop_mm / 1e3);
    convert::scalar(((di - distance_m) / (di - ds)).clamp(0.0, 1.0))
}

/// `from` turned toward `to` by `t` (0 to 1).
#[must_use]
pub fn tint(from: Colour, to: Colour, t: f32) -> Colour {
    std::array::from_fn(|i| from[i] + (to[i] - from[i]) * t)
}

/// The primitive meshes obstacles are drawn with: a cube (−1…1), a cylinder (radius 1, z 0…1),
/// a sphere (radius 1).
fn primitives() -> &'static [Arc<Mesh>; 3] {
    static MESHES: OnceLock<[Arc<Mesh>; 3]> = OnceLock::new();
    MESHES.get_or_init(|| {
        [Arc::new(Mesh::cube()), Arc::new(Mesh::frustum(32, 1.0)), Arc::new(Mesh::sphere(12, 24))]
    })
}

/// Adds the cell to `scene`.
pub fn add_cell(scene: &mut Scene, cell: &CellInputs<'_>) {
    let first = scene.meshes.len();
    let memory = cell.memory;
    if memory.ob.iter().any(|(_, o)| o.shape != ObstacleShape::Floor) {
        scene.meshes.extend(primitives().iter().cloned());
    }
    for (n, o) in memory.ob.iter() {
        // Tinted when it is the nearest pair's obstacle, or the held part that is near.
        let near = cell
            .nearest
            .filter(|p| p.other == Other::Obstacle(n) || (o.held && p.body == crate::cell::HELD));
        let t = near.map_or(0.0, |p| nearness(p.distance, &memory.margins));
        let (mesh, shape) = match &o.shape {
            ObstacleShape::Floor => continue,
            ObstacleShape::Box { size } => (0, Mat4::from_scale(convert::vector(&(size / 2000.0)))),
            ObstacleShape::Cylinder { radius, height } => {
                let (r, h) = (convert::scalar(radius / 1e3), convert::scalar(height / 1e3));
                (
                    1,
                    Mat4::from_translation(Vec3::new(0.0, 0.0, -h / 2.0))
                        * Mat4::from_scale(Vec3::new(r, r, h)),
                )
            }
            ObstacleShape::Sphere { radius } => {
                (2, Mat4::from_scale(Vec3::splat(convert::scalar(radius / 1e3))))
            }
            ObstacleShape::Mesh { pieces, .. } => {
                scene.meshes.push(super::mesh_obstacle::mesh_of(pieces));
                (scene.meshes.len() - 1 - first, Mat4::IDENTITY)
            }
        };
        let at = Isometry3::from_parts((o.centre / 1e3).into(), o.rotation);
        let world = if o.held { cell.world_from_ra * at } else { at };
        scene.instances.push(MeshInstance {
            mesh: first + mesh,
            transform: convert::transform(&world) * shape,
            colour: tint(OBSTACLE, NEAR, t),
            id: None,
            emphasis: Emphasis::Normal,
        });
    }
    if let Some(p) = cell.nearest {
        let t = nearness(
            p.distance,
            &memory.margins.for_pair(crate::cell::proximity::is_own(p.body, p.other)),
        );
        let (a, b) = (convert::point(&p.point), convert::point(&p.other_point));
        scene.segments.push(Segment { from: a, to: b, colour: tint(PAIR, NEAR, t), radius: 0.004 });
        scene.points.push(PointMarker {
            position: (a + b) / 2.0,
            radius: 0.006,
            colour: tint(PAIR, NEAR, t),
            label: Some(format!("{:.0} mm", p.distance * 1e3)),
            id: None,
            emphasis: Emphasis::Normal,
            // The nearest pair moves with the arm: picking keeps it with the arm.
            attached: true,
        });
    }
    if let Some(p) = cell.cell_stop {
        scene.points.push(PointMarker {
            position: convert::point(&p.point),
            radius: 0.03,
            colour: STOPPED,
            label: Some("STOP".to_owned()),
            id: None,
            emphasis: Emphasis::Normal,
            attached: false,
        });
    }
}
