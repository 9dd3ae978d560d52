//! The plane (TRAPLA): the active OT point translated in a plane through a point, spanned by two
//! directions that need not be orthogonal; the attitude held. Two degrees of freedom of the
//! position group on one stick's x and y, or in mode A a coincidence to a point of the plane.

use nalgebra::{Point3, Vector3};

use super::{Dof, StickInput, line_dof};

/// The point of the plane through `origin` spanned by `d1` and `d2` nearest to `p`.
#[must_use]
pub fn project_on_plane(
    p: &Point3<f64>,
    origin: &Point3<f64>,
    d1: &Vector3<f64>,
    d2: &Vector3<f64>,
) -> Point3<f64> {
    let n = d1.cross(d2).normalize();
    p - n * n.dot(&(p - origin))
}

/// Whether two directions span a plane.
#[must_use]
pub fn spans_a_plane(d1: &Vector3<f64>, d2: &Vector3<f64>) -> bool {
    d1.cross(d2).norm() > 1e-6
}

/// The plane's two degrees of freedom: `d1` on the stick's x, `d2` on its y.
#[must_use]
pub fn plane_dofs(
    d1: &Vector3<f64>,
    d2: &Vector3<f64>,
    stick: usize,
    ranges: [Option<(f64, f64)>; 2],
) -> [Dof; 2] {
    [
        line_dof(d1, StickInput { stick, axis: 0 }, ranges[0]),
        line_dof(d2, StickInput { stick, axis: 1 }, ranges[1]),
    ]
}

/// Mode A: the target `u` along `d1` and `v` along `d2` from `start`, metres.
#[must_use]
pub fn plane_target(
    start: &Point3<f64>,
    d1: &Vector3<f64>,
    d2: &Vector3<f64>,
    (u, v): (f64, f64),
) -> Point3<f64> {
    start + d1.normalize() * u + d2.normalize() * v
}
