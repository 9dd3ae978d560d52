//! Picking: which element lies under a pixel. Labels are tested first, in screen space (they are
//! drawn over everything); then a ray from the pixel through the camera is cast against every
//! marker's shape (a ball for a point, three capsules for a trihedron's arrows) and every placed
//! mesh (its triangles) in a bounding-volume hierarchy (parry3d), and the nearest hit answers.

use std::collections::HashMap;

use glam::{Mat4, Vec3};
use parry3d::bounding_volume::Aabb;
use parry3d::partitioning::{Bvh, BvhBuildStrategy};
use parry3d::query::{Ray, RayCast};
use parry3d::shape::{Ball, Capsule, TriMesh};

use crate::frame::Frame;
use crate::scene::{PickId, Scene};

/// What a pick found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pick {
    /// The element.
    pub id: PickId,
    /// Where the ray met it (for a label: the marker's position), metres.
    pub point: Vec3,
    /// How far along the ray, metres (0 for a label).
    pub distance: f32,
}

enum Shape {
    Ball(Vec3, f32),
    Capsule(Capsule),
    Mesh { mesh: usize, world_from_mesh: Mat4, mesh_from_world: Mat4 },
}

struct Leaf {
    id: PickId,
    shape: Shape,
}

/// A label's rectangle on screen.
struct LabelBox {
    id: PickId,
    anchor: Vec3,
    rect: [f32; 4],
}

/// The pickable elements of one scene, seen in one view size.
pub struct PickIndex {
    bvh: Bvh,
    leaves: Vec<Leaf>,
    meshes: HashMap<usize, TriMesh>,
    labels: Vec<LabelBox>,
    camera: crate::camera::Camera,
    size: (u32, u32),
}

fn aabb_of(points: impl IntoIterator<Item = Vec3>) -> Aabb {
    let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
    for p in points {
        lo = lo.min(p);
        hi = hi.max(p);
    }
    Aabb::new(lo, hi)
}

impl PickIndex {
    /// Indexes the pickable elements of `scene` for a `width` × `height` view.
    #[must_use]
    pub fn build(scene: &Scene, width: u32, height: u32) -> Self {
        let mut leaves = Vec::new();
        let mut boxes = Vec::new();
        for p in &scene.points {
            if let Some(id) = p.id {
                let r = p.radius.max(1e-4);
                boxes.push(Aabb::new(p.position - Vec3::splat(r), p.position + Vec3::splat(r)));
                leaves.push(Leaf { id, shape: Shape::Ball(p.position, r) });
            }
        }
        for t in &scene.trihedra {
            let Some(id) = t.id else { continue };
            for axis in [Vec3::X, Vec3::Y, Vec3::Z] {
                let tip = t.position + t.rotation * axis * t.size;
                let radius = t.size * 0.07;
                boxes.push(aabb_of([
                    t.position - Vec3::splat(radius),
                    tip + Vec3::splat(radius),
                    t.position + Vec3::splat(radius),
                    tip - Vec3::splat(radius),
                ]));
                leaves.push(Leaf {
                    id,
                    shape: Shape::Capsule(Capsule::new(t.position, tip, radius)),
                });
            }
        }
        let mut meshes = HashMap::new();
        for inst in &scene.instances {
            let (Some(id), Some(mesh)) = (inst.id, scene.meshes.get(inst.mesh)) else { continue };
            if mesh.positions.is_empty() {
                continue;
            }
            if let std::collections::hash_map::Entry::Vacant(slot) = meshes.entry(inst.mesh) {
                let triangles = mesh.indices.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect();
                let Ok(tri) = TriMesh::new(mesh.positions.clone(), triangles) else { continue };
                slot.insert(tri);
            }
            boxes.push(aabb_of(mesh.positions.iter().map(|p| inst.transform.transform_point3(*p))));
            leaves.push(Leaf {
                id,
                shape: Shape::Mesh {
                    mesh: inst.mesh,
                    world_from_mesh: inst.transform,
                    mesh_from_world: inst.transform.inverse(),
                },
            });
        }
        let ids: Vec<Option<PickId>> =
            scene.points.iter().map(|p| p.id).chain(scene.trihedra.iter().map(|t| t.id)).collect();
        let anchors: Vec<Vec3> = scene
            .points
            .iter()
            .map(|p| p.position)
            .chain(scene.trihedra.iter().map(|t| t.position))
            .collect();
        let labels = Frame::build(scene, width, height)
            .labels
            .into_iter()
            .filter_map(|l| {
                let id = ids.get(l.marker).copied().flatten()?;
                Some(LabelBox { id, anchor: anchors[l.marker], rect: crate::frame::label_rect(&l) })
            })
            .collect();
        Self {
            bvh: Bvh::from_leaves(BvhBuildStrategy::default(), &boxes),
            leaves,
            meshes,
            labels,
            camera: scene.camera,
            size: (width, height),
        }
    }

    /// How many shapes are indexed.
    #[must_use]
    pub fn len(&self) -> usize {
        self.leaves.len()
    }

    /// Whether nothing is pickable.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.leaves.is_empty() && self.labels.is_empty()
    }

    /// The element under pixel (`x`, `y`), if any: a label first, else the nearest shape.
    #[must_use]
    pub fn pick(&self, x: f32, y: f32) -> Option<Pick> {
        if let Some(label) = self
            .labels
            .iter()
            .rev()
            .find(|l| x >= l.rect[0] && x <= l.rect[2] && y >= l.rect[1] && y <= l.rect[3])
        {
            return Some(Pick { id: label.id, point: label.anchor, distance: 0.0 });
        }
        let (origin, dir) = self.camera.ray(x, y, self.size.0, self.size.1);
        let ray = Ray::new(origin, dir);
        let (leaf, toi) =
            self.bvh.cast_ray(&ray, f32::MAX, |i, best| self.cast(i as usize, &ray, best))?;
        Some(Pick { id: self.leaves[leaf as usize].id, point: origin + dir * toi, distance: toi })
    }

    fn cast(&self, i: usize, ray: &Ray, max: f32) -> Option<f32> {
        match &self.leaves.get(i)?.shape {
            Shape::Ball(centre, radius) => {
                let local = Ray::new(ray.origin - *centre, ray.dir);
                Ball::new(*radius).cast_local_ray(&local, max, true)
            }
            Shape::Capsule(c) => c.cast_local_ray(ray, max, true),
            Shape::Mesh { mesh, world_from_mesh, mesh_from_world } => {
                let tri = self.meshes.get(mesh)?;
                let local = Ray::new(
                    mesh_from_world.transform_point3(ray.origin),
                    mesh_from_world.transform_vector3(ray.dir),
                );
                let t = tri.cast_local_ray(&local, f32::MAX, true)?;
                // Back to a world distance (the transform may scale).
                let hit = world_from_mesh.transform_point3(local.origin + local.dir * t);
                let distance = (hit - ray.origin).length();
                (distance <= max).then_some(distance)
            }
        }
    }
}
