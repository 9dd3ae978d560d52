//! Picking: which element lies under a pixel. Labels are tested first, in screen space (they are
//! drawn over everything); then a ray from the pixel through the camera is cast against every
//! marker's shape (a ball for a point, three capsules for a trihedron's arrows) and every placed
//! mesh (its triangles) in bounding-volume hierarchies (parry3d), and the nearest hit answers.
//! Three parts are indexed apart: the markers that stay where they are (the memory's absolute
//! tables, thousands of them), the markers attached to the gripper (a few), and the placed meshes
//! (`links`). While only the arm moves, the first is kept, the second made again and the third
//! refitted. A label is picked before any shape; the attached markers' labels are tried first.

mod links;

use glam::Vec3;
use parry3d::bounding_volume::Aabb;
use parry3d::partitioning::{Bvh, BvhBuildStrategy};
use parry3d::query::{Ray, RayCast};
use parry3d::shape::{Ball, Capsule};

use crate::frame::{Frame, PlacedLabel};
use crate::scene::{PickId, Scene};
use links::Links;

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

/// The markers of a scene (balls, capsules) and their labels, seen in one view size.
struct Markers {
    bvh: Bvh,
    leaves: Vec<Leaf>,
    labels: Vec<LabelBox>,
    camera: crate::camera::Camera,
    size: (u32, u32),
}

/// The pickable elements of one scene, seen in one view size.
pub struct PickIndex {
    fixed: Markers,
    attached: Markers,
    links: Links,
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
        // The labels as the frame places them, all markers together, then shared out.
        let attached: Vec<bool> = scene
            .points
            .iter()
            .map(|p| p.attached)
            .chain(scene.trihedra.iter().map(|t| t.attached))
            .collect();
        let (moving, fixed): (Vec<_>, Vec<_>) = Frame::labels_of(scene, width, height, None)
            .into_iter()
            .partition(|l| attached.get(l.marker).copied().unwrap_or(false));
        Self {
            fixed: Markers::build(scene, (width, height), false, fixed),
            attached: Markers::build(scene, (width, height), true, moving),
            links: Links::build(scene),
        }
    }

    /// Follows the arm of `scene` where it moved, its markers and the rest staying where they
    /// were: the markers attached to the gripper are indexed again, the placed meshes' small
    /// tree refitted, and the other markers' part kept.
    pub fn follow_arm(&mut self, scene: &Scene) {
        // The moving labels placed among themselves: the others' places are those of the build
        // (a label of the arm's that now covers one of theirs is tried first).
        let (width, height) = self.fixed.size;
        let labels = Frame::labels_of(scene, width, height, Some(true));
        self.attached = Markers::build(scene, (width, height), true, labels);
        self.links.follow(scene);
    }

    /// How many shapes are indexed.
    #[must_use]
    pub fn len(&self) -> usize {
        self.fixed.leaves.len() + self.attached.leaves.len() + self.links.len()
    }

    /// Whether nothing is pickable.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == 0 && self.fixed.labels.is_empty() && self.attached.labels.is_empty()
    }

    /// The element under pixel (`x`, `y`), if any: a label first, else the nearest shape.
    #[must_use]
    pub fn pick(&self, x: f32, y: f32) -> Option<Pick> {
        if let Some(label) =
            [&self.attached, &self.fixed].into_iter().find_map(|m| m.label_at(x, y))
        {
            return Some(Pick { id: label.id, point: label.anchor, distance: 0.0 });
        }
        let m = &self.fixed;
        let (origin, dir) = m.camera.ray(x, y, m.size.0, m.size.1);
        let ray = Ray::new(origin, dir);
        let mut best: Option<(PickId, f32)> = None;
        for markers in [&self.fixed, &self.attached] {
            let max = best.map_or(f32::MAX, |(_, toi)| toi);
            if let Some(hit) = markers.cast_ray(&ray, max) {
                best = Some(hit);
            }
        }
        let max = best.map_or(f32::MAX, |(_, toi)| toi);
        if let Some(hit) = self.links.cast(&ray, max) {
            best = Some(hit);
        }
        let (id, toi) = best?;
        Some(Pick { id, point: origin + dir * toi, distance: toi })
    }
}

impl Markers {
    /// The markers of `scene` that are `attached` to the arm, or those that are not, with their
    /// labels as placed.
    fn build(
        scene: &Scene,
        (width, height): (u32, u32),
        attached: bool,
        placed: Vec<PlacedLabel>,
    ) -> Self {
        let mut leaves = Vec::new();
        let mut boxes = Vec::new();
        for p in scene.points.iter().filter(|p| p.attached == attached) {
            if let Some(id) = p.id {
                let r = p.radius.max(1e-4);
                boxes.push(Aabb::new(p.position - Vec3::splat(r), p.position + Vec3::splat(r)));
                leaves.push(Leaf { id, shape: Shape::Ball(p.position, r) });
            }
        }
        for t in scene.trihedra.iter().filter(|t| t.attached == attached) {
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
        // A label's marker: points first, then trihedra (looked up, not listed: a motion makes
        // the attached part again every frame, among every marker of the scene).
        let marker = |m: usize| match scene.points.get(m) {
            Some(p) => Some((p.id?, p.position)),
            None => {
                scene.trihedra.get(m - scene.points.len()).and_then(|t| Some((t.id?, t.position)))
            }
        };
        let labels = placed
            .into_iter()
            .filter_map(|l| {
                let (id, anchor) = marker(l.marker)?;
                Some(LabelBox { id, anchor, rect: crate::frame::label_rect(&l) })
            })
            .collect();
        Self {
            bvh: Bvh::from_leaves(BvhBuildStrategy::default(), &boxes),
            leaves,
            labels,
            camera: scene.camera,
            size: (width, height),
        }
    }

    fn label_at(&self, x: f32, y: f32) -> Option<&LabelBox> {
        self.labels
            .iter()
            .rev()
            .find(|l| x >= l.rect[0] && x <= l.rect[2] && y >= l.rect[1] && y <= l.rect[3])
    }

    /// The nearest marker the ray meets within `max`, and how far along it.
    fn cast_ray(&self, ray: &Ray, max: f32) -> Option<(PickId, f32)> {
        let (leaf, toi) =
            self.bvh.cast_ray(ray, max, |i, best| self.cast(i as usize, ray, best))?;
        Some((self.leaves.get(leaf as usize)?.id, toi))
    }

    fn cast(&self, i: usize, ray: &Ray, max: f32) -> Option<f32> {
        match &self.leaves.get(i)?.shape {
            Shape::Ball(centre, radius) => {
                let local = Ray::new(ray.origin - *centre, ray.dir);
                Ball::new(*radius).cast_local_ray(&local, max, true)
            }
            Shape::Capsule(c) => c.cast_local_ray(ray, max, true),
        }
    }
}
