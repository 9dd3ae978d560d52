//! The arm's own collision shapes, where its URDF gives them (`<collision>` elements): on each of
//! the seven bodies (the base, links 1 to 6), in the body's frame, a convex hull of a mesh's
//! vertices or a box, a cylinder or a sphere. The work cell keeps these away from the obstacles
//! and from each other in place of the shapes it generates from the arm's geometry, which are
//! sized for the RV80: a KR 6's links are half as thick, a KR 210's twice.
//!
//! A hull keeps at most [`MAX_HULL_POINTS`] vertices (`cell::mesh::bounded_hull` makes it), so
//! that a dense mesh costs no more a tick; a coarser hull always holds the finer one.

use nalgebra::{Isometry3, Point3, Vector3};

/// The most vertices one hull keeps.
pub const MAX_HULL_POINTS: usize = 512;

/// One convex collision shape, in its body's frame, metres.
#[derive(Debug, Clone, PartialEq)]
pub enum Solid {
    /// The convex hull of these points.
    Hull(Vec<Point3<f64>>),
    /// A box of half-sizes `half` at `at` (its axes the box's).
    Box {
        /// Its frame.
        at: Isometry3<f64>,
        /// Half-sizes along its x, y, z.
        half: Vector3<f64>,
    },
    /// A cylinder along `at`'s z, centred at its origin.
    Cylinder {
        /// Its frame.
        at: Isometry3<f64>,
        /// Radius.
        radius: f64,
        /// Length.
        length: f64,
    },
    /// A sphere.
    Sphere {
        /// Centre.
        centre: Point3<f64>,
        /// Radius.
        radius: f64,
    },
}

/// The arm's collision shapes, body by body (0 the base, 1 to 6 the links); a body with none is
/// given the generated shape.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ArmCollision {
    /// The shapes of each body.
    pub bodies: [Vec<Solid>; 7],
    /// Where they came from, for people ("the 7 collision meshes of its URDF").
    pub source: String,
}
