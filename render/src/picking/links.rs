//! The placed meshes of a pick index (the arm's links, the cell's objects): each mesh's triangles
//! in a tree of their own, made once, and the instances in a small bounding-volume hierarchy of
//! their own, refitted when only the instances moved. The arm moves every frame of a motion while
//! the memory's thousands of markers stay where they are, so this part is kept apart from theirs.

use std::collections::HashMap;
use std::sync::Arc;

use glam::{Mat4, Vec3};
use parry3d::bounding_volume::Aabb;
use parry3d::partitioning::{Bvh, BvhBuildStrategy, BvhWorkspace};
use parry3d::query::{Ray, RayCast};
use parry3d::shape::TriMesh;

use crate::scene::{Mesh, PickId, Scene};

struct Placed {
    id: PickId,
    /// The mesh, by its address (the scene's `Arc`, kept in `Links::meshes`).
    mesh: usize,
    world_from_mesh: Mat4,
    mesh_from_world: Mat4,
}

/// The pickable placed meshes of a scene.
#[derive(Default)]
pub(crate) struct Links {
    bvh: Bvh,
    workspace: BvhWorkspace,
    placed: Vec<Placed>,
    /// Each mesh's triangles and bounds in its own frame, kept with the mesh they were made from.
    meshes: HashMap<usize, (Arc<Mesh>, TriMesh, Aabb)>,
}

/// The bounds of a mesh's box once placed (its eight corners moved).
fn placed_bounds(local: &Aabb, world_from_mesh: &Mat4) -> Aabb {
    let (lo, hi) = (local.mins, local.maxs);
    let (mut a, mut b) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
    for k in 0..8 {
        let corner = Vec3::new(
            if k & 1 == 0 { lo.x } else { hi.x },
            if k & 2 == 0 { lo.y } else { hi.y },
            if k & 4 == 0 { lo.z } else { hi.z },
        );
        let p = world_from_mesh.transform_point3(corner);
        a = a.min(p);
        b = b.max(p);
    }
    Aabb::new(a, b)
}

impl Links {
    /// The pickable instances of `scene`, in its order: its mesh's address, its id.
    fn pickable(scene: &Scene) -> impl Iterator<Item = (usize, &Arc<Mesh>, PickId, Mat4)> {
        scene.instances.iter().filter_map(|inst| {
            let (id, mesh) = (inst.id?, scene.meshes.get(inst.mesh)?);
            (!mesh.positions.is_empty()).then_some((
                Arc::as_ptr(mesh) as usize,
                mesh,
                id,
                inst.transform,
            ))
        })
    }

    /// Indexes the placed meshes of `scene`.
    pub(crate) fn build(scene: &Scene) -> Self {
        let mut links = Self::default();
        links.rebuild(scene);
        links
    }

    fn rebuild(&mut self, scene: &Scene) {
        let mut kept = std::mem::take(&mut self.meshes);
        self.placed.clear();
        let mut boxes = Vec::new();
        for (key, mesh, id, transform) in Self::pickable(scene) {
            if let std::collections::hash_map::Entry::Vacant(slot) = self.meshes.entry(key) {
                let entry = kept.remove(&key).or_else(|| {
                    let triangles =
                        mesh.indices.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect();
                    let tri = TriMesh::new(mesh.positions.clone(), triangles).ok()?;
                    let local = tri.local_aabb();
                    Some((Arc::clone(mesh), tri, local))
                });
                let Some(entry) = entry else { continue };
                slot.insert(entry);
            }
            let Some((_, _, local)) = self.meshes.get(&key) else { continue };
            boxes.push(placed_bounds(local, &transform));
            self.placed.push(Placed {
                id,
                mesh: key,
                world_from_mesh: transform,
                mesh_from_world: transform.inverse(),
            });
        }
        self.bvh = Bvh::from_leaves(BvhBuildStrategy::default(), &boxes);
    }

    /// Follows the instances of `scene` where they moved: when they are the same meshes with the
    /// same ids as before, their bounds are updated and the tree refitted; otherwise it is made
    /// again (the meshes' own trees are kept).
    pub(crate) fn follow(&mut self, scene: &Scene) {
        // Meshes that could not be indexed (a degenerate TriMesh) are left out of both sides.
        let same = Self::pickable(scene)
            .filter(|(key, ..)| self.meshes.contains_key(key))
            .map(|(key, _, id, _)| (key, id))
            .eq(self.placed.iter().map(|p| (p.mesh, p.id)));
        if !same {
            self.rebuild(scene);
            return;
        }
        let indexed = Self::pickable(scene).filter(|(key, ..)| self.meshes.contains_key(key));
        for (i, (_, _, _, transform)) in indexed.enumerate() {
            let (Some(placed), Some(index)) = (self.placed.get_mut(i), u32::try_from(i).ok())
            else {
                continue;
            };
            if placed.world_from_mesh == transform {
                continue;
            }
            placed.world_from_mesh = transform;
            placed.mesh_from_world = transform.inverse();
            if let Some((_, _, local)) = self.meshes.get(&placed.mesh) {
                self.bvh.insert_or_update_partially(placed_bounds(local, &transform), index, 0.0);
            }
        }
        self.bvh.refit(&mut self.workspace);
    }

    /// How many instances are indexed.
    pub(crate) fn len(&self) -> usize {
        self.placed.len()
    }

    /// The nearest instance the ray meets within `max`, and how far along it.
    pub(crate) fn cast(&self, ray: &Ray, max: f32) -> Option<(PickId, f32)> {
        let (leaf, toi) =
            self.bvh.cast_ray(ray, max, |i, best| self.cast_one(i as usize, ray, best))?;
        Some((self.placed.get(leaf as usize)?.id, toi))
    }

    fn cast_one(&self, i: usize, ray: &Ray, max: f32) -> Option<f32> {
        let placed = self.placed.get(i)?;
        let (_, tri, _) = self.meshes.get(&placed.mesh)?;
        let local = Ray::new(
            placed.mesh_from_world.transform_point3(ray.origin),
            placed.mesh_from_world.transform_vector3(ray.dir),
        );
        let t = tri.cast_local_ray(&local, f32::MAX, true)?;
        // Back to a world distance (the transform may scale).
        let hit = placed.world_from_mesh.transform_point3(local.origin + local.dir * t);
        let distance = (hit - ray.origin).length();
        (distance <= max).then_some(distance)
    }
}
