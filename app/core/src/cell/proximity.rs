//! The distances of the cell, every strategy tick: for each body of the arm (the base, links 1–6,
//! the part it holds) the nearest point of each obstacle and of each other body in range, with
//! both points and the normal along which the distance grows. Computed with parry3d between the
//! body's convex pieces and the obstacles' shapes; the arm's shapes are padded by subtracting the
//! padding from the distances. The pairs of the arm with itself checked are those its sampled
//! reach can bring together (`self_pairs`, as MoveIt's setup assistant decides them) and that are
//! clear of each other at home, at the default margins at most ([`own_stop`]); those it never
//! brings near are a stop should they come within the stop distance all the same; the base and
//! the turret are not checked against the floor they stand on, nor the held part against the
//! gripper.

// parry3d computes in f32: at the cell's scale (metres) that keeps a fraction of a micrometre.
#![allow(clippy::cast_possible_truncation)]

use nalgebra::{Isometry3, Point3, Vector3};
use parry3d::math::{Pose, Rotation, Vector};
use parry3d::query;
use parry3d::shape::SharedShape;

use super::body::{self, BODIES, Piece};
use super::model::{CellModel, CellObstacle};
use crate::memory::ObstacleShape;
use crate::robot::ArmModel;

/// The body index of the part the gripper holds (it moves with link 6).
pub const HELD: usize = BODIES;

/// The stop distance of a pair of the arm with itself when the cell's is `stop`, metres: no more
/// than the default (and its padding no more than the default's). The arm's own shapes are its
/// maker's: margins raised to keep clear of the cell (`MARGES 200 80 30`) must not forbid the
/// wrist the folds it makes at home; margins lowered for a grasp lower it too.
#[must_use]
pub fn own_stop(stop: f64) -> f64 {
    stop.min(crate::memory::Margins::default().stop_mm / 1e3)
}

/// Whether the pair of `body` with `other` is between two of the arm's own bodies (the held
/// part is the cell's: its pairs keep the cell's margins).
#[must_use]
pub fn is_own(body: usize, other: Other) -> bool {
    body != HELD && matches!(other, Other::Body(_))
}

/// A pair of the arm with itself within this of its distance at home is resting, metres.
const RESTING_SLACK_M: f64 = 0.005;

/// What a body is near.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Other {
    /// Obstacle number (in OB).
    Obstacle(usize),
    /// Another body of the arm (0 the base, 1–6 the links).
    Body(usize),
}

/// The nearest pair between a body and something else, in R0, metres.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Proximity {
    /// The body (0 the base, 1–6 the links, [`HELD`] the held part).
    pub body: usize,
    /// What it is near.
    pub other: Other,
    /// The distance between them, the arm's padding taken off (negative: inside the padding).
    pub distance: f64,
    /// The nearest point of the body.
    pub point: Point3<f64>,
    /// The nearest point of the other.
    pub other_point: Point3<f64>,
    /// The unit direction, from the other toward the body, along which the distance grows.
    pub normal: Vector3<f64>,
    /// A pair of the arm with itself no nearer than at the home pose (the upper arm over the
    /// base): checked like any other, but not worth the operator's eye.
    #[serde(default)]
    pub resting: bool,
}

/// A nearest pair between two shapes, raw (unpadded): the distance, the point of the first, the
/// point of the second, and the normal from the second toward the first.
type Near = (f64, Point3<f64>, Point3<f64>, Vector3<f64>);

/// Shapes placed in R0.
type Placed = Vec<(SharedShape, Pose)>;

/// An obstacle's convex pieces, each with its pose (in R0, or in R_A when held).
type Pieces = Vec<(SharedShape, Isometry3<f64>)>;

/// The shapes of the arm and of the cell, ready for the distance queries.
pub struct Monitor {
    /// Each body's pieces, in its link's frame (the base's in R0).
    bodies: Vec<Vec<(SharedShape, Isometry3<f64>)>>,
    /// The obstacles: number, convex pieces with their poses (in R0, or in R_A when held), held.
    obstacles: Vec<(usize, Pieces, bool)>,
    /// The obstacles not held, placed in R0 once: they move only with a new cell.
    fixed: Vec<(usize, Placed)>,
    /// The pairs of bodies checked against each other, with their raw distance at home if it
    /// is in range there.
    self_pairs: Vec<(usize, usize, Option<f64>)>,
    /// The pairs of bodies the sampling never brought near: not slowed, but a stop should they
    /// come within the stop distance all the same (a pose the sampling missed).
    never_pairs: Vec<(usize, usize)>,
    /// The arm's shapes are its maker's (its URDF's collision elements): enveloping hulls
    /// already, its own pairs are not padded (MoveIt pads none), or its design clearances (a
    /// KR 6's upper arm passes 25 mm over its base) would forbid the motions it is made for.
    makers_shapes: bool,
    /// The padding, the influence and the stop distances, metres.
    padding: f64,
    influence: f64,
    stop: f64,
}

fn pose(iso: &Isometry3<f64>) -> Pose {
    let t = iso.translation.vector;
    let q = iso.rotation.quaternion();
    Pose::from_parts(
        Vector::new(t.x as f32, t.y as f32, t.z as f32),
        Rotation::from_xyzw(q.i as f32, q.j as f32, q.k as f32, q.w as f32).normalize(),
    )
}

fn vector(v: Vector) -> Vector3<f64> {
    Vector3::new(f64::from(v.x), f64::from(v.y), f64::from(v.z))
}

/// The rotation that takes Y (parry's cylinder axis) or Z (a box's) to `to`.
fn arc(from: &Vector3<f64>, to: &Vector3<f64>) -> nalgebra::UnitQuaternion<f64> {
    nalgebra::UnitQuaternion::rotation_between(from, to).unwrap_or_else(|| {
        // Opposite: half a turn about any perpendicular.
        let axis = nalgebra::Unit::new_normalize(
            from.cross(&Vector3::x()).try_normalize(1e-9).unwrap_or_else(Vector3::z),
        );
        nalgebra::UnitQuaternion::from_axis_angle(&axis, std::f64::consts::PI)
    })
}

/// A piece as a parry shape and its pose in its body's frame.
fn piece_shape(piece: &Piece) -> Option<(SharedShape, Isometry3<f64>)> {
    match *piece {
        Piece::Hull(ref points) => {
            let v: Vec<Vector> =
                points.iter().map(|p| Vector::new(p.x as f32, p.y as f32, p.z as f32)).collect();
            // Flat after all: the ball that holds them, so that nothing of the link goes
            // unchecked.
            SharedShape::convex_hull(&v).map(|shape| (shape, Isometry3::identity())).or_else(|| {
                let n = points.len().max(1) as f64;
                let c = points.iter().map(|p| p.coords).sum::<Vector3<f64>>() / n;
                let r = points.iter().map(|p| (p.coords - c).norm()).fold(1e-4, f64::max);
                Some((SharedShape::ball(r as f32), Isometry3::translation(c.x, c.y, c.z)))
            })
        }
        Piece::Ball { centre, radius } => Some((
            SharedShape::ball(radius as f32),
            Isometry3::translation(centre.x, centre.y, centre.z),
        )),
        Piece::Rod { a, b, radius } => {
            let d = b - a;
            (d.norm() > 1e-6).then(|| {
                let rotation = arc(&Vector3::y(), &d);
                let centre = a + d / 2.0;
                let shape = SharedShape::cylinder((d.norm() / 2.0) as f32, radius as f32);
                (shape, Isometry3::from_parts(centre.coords.into(), rotation))
            })
        }
        Piece::Block { centre, half, z, x } => {
            let z = z.try_normalize(1e-12)?;
            let y = z.cross(&x).try_normalize(1e-12).unwrap_or_else(|| {
                z.cross(&Vector3::x()).try_normalize(1e-12).unwrap_or_else(Vector3::y)
            });
            let x = y.cross(&z);
            let m = nalgebra::Matrix3::from_columns(&[x, y, z]);
            let rotation = nalgebra::UnitQuaternion::from_rotation_matrix(
                &nalgebra::Rotation3::from_matrix_unchecked(m),
            );
            let shape = SharedShape::cuboid(half.x as f32, half.y as f32, half.z as f32);
            Some((shape, Isometry3::from_parts(centre.coords.into(), rotation)))
        }
    }
}

/// An obstacle's convex pieces as parry shapes, each with its pose (metres, in R0 or in R_A
/// when held).
fn obstacle_shapes(o: &CellObstacle) -> Pieces {
    let at = Isometry3::from_parts(o.centre.into(), o.rotation);
    match &o.shape {
        ObstacleShape::Floor => vec![(SharedShape::halfspace(Vector::Z), at)],
        ObstacleShape::Box { size } => {
            let h = size / 2000.0;
            vec![(SharedShape::cuboid(h.x as f32, h.y as f32, h.z as f32), at)]
        }
        ObstacleShape::Cylinder { radius, height } => {
            let shape = SharedShape::cylinder((height / 2000.0) as f32, (radius / 1000.0) as f32);
            vec![(shape, at * arc(&Vector3::y(), &Vector3::z()))]
        }
        ObstacleShape::Sphere { radius } => {
            vec![(SharedShape::ball((radius / 1000.0) as f32), at)]
        }
        ObstacleShape::Mesh { pieces, .. } => {
            pieces.iter().map(|p| hull(p)).map(|(shape, local)| (shape, at * local)).collect()
        }
    }
}

/// The convex hull of a mesh piece's vertices (mm) in metres; should they be flat after all,
/// the ball that holds them, so that nothing of the obstacle goes unchecked (a valid cell has no
/// flat piece: [`CellModel::is_valid`]).
fn hull(points_mm: &[Vector3<f64>]) -> (SharedShape, Isometry3<f64>) {
    let polyhedron = super::mesh::hull_triangles(points_mm).and_then(|h| {
        let v: Vec<Vector> = h
            .vertices
            .iter()
            .map(|v| Vector::new((v.x / 1e3) as f32, (v.y / 1e3) as f32, (v.z / 1e3) as f32))
            .collect();
        SharedShape::convex_mesh(v, &h.triangles)
    });
    if let Some(shape) = polyhedron {
        return (shape, Isometry3::identity());
    }
    let n = points_mm.len().max(1) as f64;
    let centre = points_mm.iter().sum::<Vector3<f64>>() / n / 1e3;
    let radius = points_mm.iter().map(|p| (p / 1e3 - centre).norm()).fold(1e-4, f64::max);
    (SharedShape::ball(radius as f32), Isometry3::translation(centre.x, centre.y, centre.z))
}

/// The nearest pair between a convex shape and a half-space (parry's general contact query
/// mixes their frames up when the half-space comes second): the shape's point furthest along
/// the inward normal, and its foot on the plane.
fn below_plane(
    shape: &SharedShape,
    at: &Pose,
    local_normal: Vector,
    plane_at: &Pose,
) -> Option<Near> {
    let support = shape.as_support_map()?;
    let n = plane_at.rotation * local_normal;
    let p = support.support_point(at, -n);
    let d = (p - plane_at.translation).dot(n);
    let foot = p - n * d;
    Some((f64::from(d), vector(p).into(), vector(foot).into(), vector(n)))
}

impl Monitor {
    /// The monitor of `cell` for the arm `model`.
    #[must_use]
    pub fn new(model: &ArmModel, cell: &CellModel) -> Self {
        let bodies: Vec<Vec<_>> = body::pieces(model)
            .iter()
            .map(|pieces| pieces.iter().filter_map(piece_shape).collect())
            .collect();
        let obstacles = Self::obstacles_of(cell);
        let fixed = Self::fixed_of(&obstacles);
        let m = cell.margins;
        let mut monitor = Self {
            bodies,
            obstacles,
            fixed,
            self_pairs: Vec::new(),
            never_pairs: Vec::new(),
            makers_shapes: model.collision.is_some(),
            padding: m.padding_mm / 1e3,
            influence: m.influence_mm / 1e3,
            stop: m.stop_mm / 1e3,
        };
        // Which pairs are checked does not depend on the margins in force: the arm's sampled
        // reach decides (with the default margins); each checked pair's distance at home tells
        // a pair at rest (the upper arm over the base) from one that came nearer.
        let matrix = monitor.self_collision(model);
        let home = model.forward(&model.home);
        let mut placed = Vec::new();
        monitor.place_bodies(&home, &mut placed);
        let range = crate::memory::Margins::default().influence_mm / 1e3 + 2.0 * monitor.padding;
        monitor.never_pairs = matrix.never.iter().map(|&[i, j]| (i, j)).collect();
        // A pair within the stop distance at home is left out (MoveIt's "default"): an arm's
        // shapes that touch where it starts would forbid every motion (none of the RV80's do).
        let m = crate::memory::Margins::default();
        let pad = if monitor.makers_shapes { 0.0 } else { m.padding_mm / 1e3 };
        let (pads, stop) = (2.0 * pad, m.stop_mm / 1e3);
        for &[i, j] in &matrix.checked {
            let near = Self::nearest(&placed[i], &placed[j], range);
            if near.is_none_or(|(d, ..)| d - pads > stop) {
                monitor.self_pairs.push((i, j, near.map(|(d, ..)| d)));
            }
        }
        monitor
    }

    /// The monitor of another cell for the same arm: the arm's shapes and the pairs it checks
    /// against itself are kept (they depend on the arm alone), the obstacles and margins replaced.
    #[must_use]
    pub fn with_cell(&self, cell: &CellModel) -> Self {
        let m = cell.margins;
        let obstacles = Self::obstacles_of(cell);
        Self {
            bodies: self.bodies.clone(),
            fixed: Self::fixed_of(&obstacles),
            obstacles,
            self_pairs: self.self_pairs.clone(),
            never_pairs: self.never_pairs.clone(),
            makers_shapes: self.makers_shapes,
            padding: m.padding_mm / 1e3,
            influence: m.influence_mm / 1e3,
            stop: m.stop_mm / 1e3,
        }
    }

    fn obstacles_of(cell: &CellModel) -> Vec<(usize, Pieces, bool)> {
        cell.obstacles.iter().map(|o| (o.number, obstacle_shapes(o), o.held)).collect()
    }

    fn fixed_of(obstacles: &[(usize, Pieces, bool)]) -> Vec<(usize, Placed)> {
        obstacles
            .iter()
            .filter(|(_, _, held)| !held)
            .map(|(n, pieces, _)| {
                (*n, pieces.iter().map(|(s, at)| (s.clone(), pose(at))).collect())
            })
            .collect()
    }

    /// The stop distance, metres.
    #[must_use]
    pub fn stop_distance(&self) -> f64 {
        self.stop
    }

    /// The influence distance, metres.
    #[must_use]
    pub fn influence_distance(&self) -> f64 {
        self.influence
    }

    /// The stop distance the pair of `body` with `other` is judged against, metres: the cell's
    /// for an obstacle and for the held part; between two of the arm's own bodies
    /// ([`own_stop`]) no more than the default.
    #[must_use]
    pub fn stop_for(&self, body: usize, other: Other) -> f64 {
        if is_own(body, other) { own_stop(self.stop) } else { self.stop }
    }

    /// The influence distance of the pair of `body` with `other`, metres: the cell's, but between
    /// two of the arm's own bodies no more than the default (the cell's is at least 50 mm past
    /// its stop distance, and so past [`own_stop`]).
    #[must_use]
    pub fn influence_for(&self, body: usize, other: Other) -> f64 {
        if is_own(body, other) {
            self.influence.min(crate::memory::Margins::default().influence_mm / 1e3)
        } else {
            self.influence
        }
    }

    /// The padding of each of two of the arm's own bodies, metres: the cell's, no more than the
    /// default; none on the maker's shapes.
    pub(super) fn own_padding(&self) -> f64 {
        if self.makers_shapes {
            return 0.0;
        }
        self.padding.min(crate::memory::Margins::default().padding_mm / 1e3)
    }

    /// The nearest pair between two sets of placed shapes within `range` (raw, unpadded):
    /// (distance, point of the first, point of the second, normal from the second to the first).
    fn nearest(a: &[(SharedShape, Pose)], b: &[(SharedShape, Pose)], range: f64) -> Option<Near> {
        let mut best: Option<Near> = None;
        for (sa, pa) in a {
            let ba = sa.compute_bounding_sphere(pa);
            for (sb, pb) in b {
                if let Some(plane) = sb.as_halfspace() {
                    let near = below_plane(sa, pa, plane.normal, pb);
                    if near.is_some_and(|(d, ..)| best.is_none_or(|(bd, ..)| d < bd)) {
                        best = near;
                    }
                    continue;
                }
                let bb = sb.compute_bounding_sphere(pb);
                let gap = f64::from((ba.center - bb.center).length() - ba.radius - bb.radius);
                if gap > range || best.is_some_and(|(d, ..)| gap > d) {
                    continue;
                }
                let Ok(Some(c)) = query::contact(pa, sa.as_ref(), pb, sb.as_ref(), range as f32)
                else {
                    continue;
                };
                let d = f64::from(c.dist);
                if best.is_none_or(|(bd, ..)| d < bd) {
                    let (p1, p2) = (vector(c.point1), vector(c.point2));
                    best = Some((d, p1.into(), p2.into(), -vector(c.normal1)));
                }
            }
        }
        best
    }
}

mod reach;
mod self_pairs;
mod tick;
pub use self_pairs::{SAMPLES, SEED, SelfCollisionMatrix, fingerprint};
pub use tick::Scratch;

#[cfg(test)]
mod tests;
