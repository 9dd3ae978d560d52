//! The shapes the distances are taken between, as parry's: the arm's pieces (rods, blocks, the
//! hulls and balls of its URDF's collision elements) and the obstacles' (the floor, boxes,
//! cylinders, spheres, the convex pieces of a mesh), each with its pose.

// parry3d computes in f32: at the cell's scale (metres) that keeps a fraction of a micrometre.
#![allow(clippy::cast_possible_truncation)]

use nalgebra::{Isometry3, Vector3};
use parry3d::math::{Pose, Rotation, Vector};
use parry3d::shape::SharedShape;

use super::Pieces;
use crate::cell::body::Piece;
use crate::cell::model::CellObstacle;
use crate::memory::ObstacleShape;

pub(super) fn pose(iso: &Isometry3<f64>) -> Pose {
    let t = iso.translation.vector;
    let q = iso.rotation.quaternion();
    Pose::from_parts(
        Vector::new(t.x as f32, t.y as f32, t.z as f32),
        Rotation::from_xyzw(q.i as f32, q.j as f32, q.k as f32, q.w as f32).normalize(),
    )
}

pub(super) fn vector(v: Vector) -> Vector3<f64> {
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
pub(super) fn piece_shape(piece: &Piece) -> Option<(SharedShape, Isometry3<f64>)> {
    match *piece {
        Piece::Hull(ref points) => {
            // As an obstacle's convex piece (the hull taken again, its checks caught).
            let mm: Vec<Vector3<f64>> = points.iter().map(|p| p.coords * 1e3).collect();
            Some(hull(&mm))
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
pub(super) fn obstacle_shapes(o: &CellObstacle) -> Pieces {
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
    let polyhedron = crate::cell::mesh::hull_triangles(points_mm).and_then(|h| {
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
