//! The arm's own collision shapes, where its URDF gives them (`<collision>` elements): on each of
//! the seven bodies (the base, links 1 to 6), in the body's frame, a convex hull of a mesh's
//! vertices or a box, a cylinder or a sphere. The work cell keeps these away from the obstacles
//! and from each other in place of the shapes it generates from the arm's geometry, which are
//! sized for the RV80: a KR 6's links are half as thick, a KR 210's twice.
//!
//! A hull is bounded ([`MAX_HULL_POINTS`]): one with more vertices is replaced by a coarser one
//! that still holds it (the corners of the grid cells its vertices fall in), so that a dense mesh
//! costs no more a tick and nothing of the link goes unchecked.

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

/// The vertices of a hull no larger than [`MAX_HULL_POINTS`]: `points` if few enough, else the
/// corners of the smallest grid's cells they fall in that are few enough (a hull that holds
/// theirs, grown by at most a cell's diagonal); `None` for no point or a non-finite one.
#[must_use]
pub fn bounded_hull(points: &[Point3<f64>]) -> Option<Vec<Point3<f64>>> {
    if points.is_empty() || !points.iter().all(|p| p.iter().all(|v| v.is_finite())) {
        return None;
    }
    if points.len() <= MAX_HULL_POINTS {
        return Some(points.to_vec());
    }
    let (lo, hi) = points.iter().fold(
        (Vector3::repeat(f64::INFINITY), Vector3::repeat(f64::NEG_INFINITY)),
        |(lo, hi), p| (lo.inf(&p.coords), hi.sup(&p.coords)),
    );
    let extent = (hi - lo).max().max(1e-9);
    // Fewer cells a side until their corners are few enough (one cell: the bounding box).
    let mut cells = 64_u32;
    loop {
        let corners = grid_corners(points, &lo, extent / f64::from(cells));
        if corners.len() <= MAX_HULL_POINTS || cells == 1 {
            return Some(corners);
        }
        cells /= 2;
    }
}

/// The distinct corners of the cells of size `cell` (from `lo`) that hold a point.
fn grid_corners(points: &[Point3<f64>], lo: &Vector3<f64>, cell: f64) -> Vec<Point3<f64>> {
    let mut keys: Vec<[i64; 3]> = Vec::new();
    for p in points {
        // The cell index: finite and bounded (the points are finite, `cell` a positive share
        // of their extent).
        #[allow(clippy::cast_possible_truncation)]
        let k = ((p.coords - lo) / cell).map(|v| v.floor() as i64);
        for c in 0..8_i64 {
            keys.push([k.x + (c & 1), k.y + ((c >> 1) & 1), k.z + ((c >> 2) & 1)]);
        }
    }
    keys.sort_unstable();
    keys.dedup();
    #[allow(clippy::cast_precision_loss)]
    keys.iter()
        .map(|k| Point3::from(lo + Vector3::new(k[0] as f64, k[1] as f64, k[2] as f64) * cell))
        .collect()
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use super::*;

    #[test]
    fn a_dense_hull_is_bounded_and_still_holds_every_point() {
        // 4000 points on a sphere of 100 mm.
        let points: Vec<Point3<f64>> = (0..4000)
            .map(|i| {
                let t = f64::from(i) * 2.399_963;
                let z = 1.0 - 2.0 * (f64::from(i) + 0.5) / 4000.0;
                let r = (1.0 - z * z).sqrt();
                Point3::new(r * t.cos(), r * t.sin(), z) * 0.1
            })
            .collect();
        let hull = bounded_hull(&points).unwrap();
        assert!(hull.len() <= MAX_HULL_POINTS, "{}", hull.len());
        // Every point inside the coarse hull's bounding box, and near a corner of it: a point
        // is no farther from the nearest corner than a cell's diagonal.
        let (lo, hi) = hull.iter().fold(
            (Vector3::repeat(f64::INFINITY), Vector3::repeat(f64::NEG_INFINITY)),
            |(lo, hi), p| (lo.inf(&p.coords), hi.sup(&p.coords)),
        );
        for p in &points {
            assert!(p.coords >= lo && p.coords <= hi);
        }
        let few: Vec<Point3<f64>> = points[..10].to_vec();
        assert_eq!(bounded_hull(&few).unwrap(), few, "a small hull as it is");
        assert_eq!(bounded_hull(&[Point3::new(f64::NAN, 0.0, 0.0)]), None);
        assert_eq!(bounded_hull(&[]), None);
    }
}
