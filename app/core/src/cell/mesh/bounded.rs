//! The convex hull of an arm's collision mesh, bounded: its vertices as a mesh file gives them
//! (an STL repeats each at every triangle) snapped and merged, the exact hull taken, and only a
//! hull with more than [`MAX_HULL_POINTS`] vertices coarsened: each of its vertices replaced by
//! the corners of the grid cell it falls in, the grid as fine as the bound allows. The coarse
//! hull holds the exact one (each vertex lies in its cell, whose corners are kept), grown by a
//! cell's diagonal at most: the cell may stop the arm a little early, never late.

use std::collections::HashSet;

use nalgebra::{Point3, Vector3};

use super::{TriangleMesh, encloses_volume, hull_triangles};
use crate::robot::collision::MAX_HULL_POINTS;

/// The vertices (metres) of the hull of `points` (metres), at most [`MAX_HULL_POINTS`] of them.
///
/// # Errors
/// In words, for a point that is not finite or points that enclose no volume.
pub fn bounded_hull(points: &[Point3<f64>]) -> Result<Vec<Point3<f64>>, String> {
    if !points.iter().all(|p| p.iter().all(|v| v.is_finite())) {
        return Err("a vertex that is not a finite number".to_owned());
    }
    let mm: Vec<Vector3<f64>> = points.iter().map(|p| p.coords * 1e3).collect();
    let flat = || "its collision mesh encloses no volume".to_owned();
    let exact = hull_triangles(&mm).ok_or_else(flat)?;
    if !encloses_volume(&exact.vertices) {
        return Err(flat());
    }
    let mut vertices = exact.vertices;
    if vertices.len() > MAX_HULL_POINTS {
        vertices = coarsened(&vertices).ok_or_else(flat)?.vertices;
    }
    Ok(vertices.iter().map(|v| Point3::from(v / 1e3)).collect())
}

/// The hull of the corners of the finest grid's cells the hull's `vertices` (mm) fall in that
/// leaves at most [`MAX_HULL_POINTS`] vertices.
fn coarsened(vertices: &[Vector3<f64>]) -> Option<TriangleMesh> {
    let (lo, hi) = vertices.iter().fold(
        (Vector3::repeat(f64::INFINITY), Vector3::repeat(f64::NEG_INFINITY)),
        |(lo, hi), p| (lo.inf(p), hi.sup(p)),
    );
    let extent = (hi - lo).max().max(1e-3);
    let mut cells = 64_u32;
    loop {
        let size = extent / f64::from(cells);
        let mut keys = HashSet::new();
        for p in vertices {
            // Bounded: the points are finite, `size` a positive share of their extent.
            #[allow(clippy::cast_possible_truncation)]
            let k = ((p - lo) / size).map(|v| v.floor() as i64);
            for c in 0..8_i64 {
                keys.insert([k.x + (c & 1), k.y + ((c >> 1) & 1), k.z + ((c >> 2) & 1)]);
            }
        }
        #[allow(clippy::cast_precision_loss)]
        let corners: Vec<Vector3<f64>> = keys
            .iter()
            .map(|k| lo + Vector3::new(k[0] as f64, k[1] as f64, k[2] as f64) * size)
            .collect();
        let hull = hull_triangles(&corners)?;
        if hull.vertices.len() <= MAX_HULL_POINTS || cells == 1 {
            return Some(hull);
        }
        cells /= 2;
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use super::*;

    /// `n` points on a sphere of radius `r` metres.
    fn sphere(n: u32, r: f64) -> Vec<Point3<f64>> {
        (0..n)
            .map(|i| {
                let t = f64::from(i) * 2.399_963;
                let z = 1.0 - 2.0 * (f64::from(i) + 0.5) / f64::from(n);
                let s = (1.0 - z * z).sqrt();
                Point3::new(s * t.cos(), s * t.sin(), z) * r
            })
            .collect()
    }

    /// The furthest any of `points` reaches along `d`.
    fn support(points: &[Point3<f64>], d: &Vector3<f64>) -> f64 {
        points.iter().map(|p| p.coords.dot(d)).fold(f64::NEG_INFINITY, f64::max)
    }

    #[test]
    fn an_stls_repeated_vertices_leave_the_hull_exact() {
        // A cube's 8 corners, each repeated as an STL repeats it at its triangles.
        let corners: Vec<Point3<f64>> = (0..8)
            .map(|c| Point3::new(f64::from(c & 1), f64::from((c >> 1) & 1), f64::from(c >> 2)))
            .collect();
        let repeated: Vec<Point3<f64>> = (0..100).flat_map(|_| corners.clone()).collect();
        let hull = bounded_hull(&repeated).unwrap();
        assert_eq!(hull.len(), 8);
        for d in sphere(50, 1.0) {
            let d = d.coords;
            assert!((support(&hull, &d) - support(&corners, &d)).abs() < 1e-6);
        }
    }

    #[test]
    fn a_dense_hull_is_bounded_and_holds_the_exact_one_in_every_direction() {
        let points = sphere(4000, 0.1);
        let hull = bounded_hull(&points).unwrap();
        assert!(hull.len() <= MAX_HULL_POINTS, "{}", hull.len());
        // Every direction: the coarse hull reaches at least as far, and at most a cell's
        // diagonal (0.2 m / 64 · √3, with the grid halved at most twice) further.
        let mut grown: f64 = 0.0;
        for d in sphere(200, 1.0) {
            let d = d.coords;
            let (coarse, exact) = (support(&hull, &d), support(&points, &d));
            assert!(coarse >= exact - 1e-5, "shrunk along {d}: {coarse} < {exact}");
            grown = grown.max(coarse - exact);
        }
        assert!(grown < 0.2 / 16.0 * 3f64.sqrt(), "grown by {:.1} mm", grown * 1e3);
        assert!(bounded_hull(&[Point3::new(f64::NAN, 0.0, 0.0)]).is_err());
        assert!(bounded_hull(&points[..3]).is_err(), "three points enclose nothing");
    }
}
