//! How fast the arm's bodies can move, for how far the cell's pairs must be looked for: a pair
//! the arm could not reach before it stopped needs no limit, one it could must be seen now,
//! however far beyond the influence distance it lies (the braking envelope of the coordination
//! level bounds its approach from there).

use nalgebra::{Isometry3, Point3, Vector3};
use parry3d::shape::SharedShape;

use super::{Monitor, pose, vector};
use crate::robot::{ArmModel, ArmPose, Joints};

/// The sphere holding a set of shapes placed by `at` from their own frames, metres (centred on
/// their spheres' mean centre); allocates nothing.
fn sphere_of<'a>(
    shapes: impl Iterator<Item = &'a (SharedShape, Isometry3<f64>)> + Clone,
    at: &Isometry3<f64>,
) -> Option<(Point3<f64>, f64)> {
    let spheres = shapes.map(|(shape, local)| {
        let s = shape.compute_bounding_sphere(&pose(&(at * local)));
        (vector(s.center), f64::from(s.radius))
    });
    let (sum, n) =
        spheres.clone().fold((Vector3::zeros(), 0_u32), |(sum, n), (c, _)| (sum + c, n + 1));
    if n == 0 {
        return None;
    }
    let centre = sum / f64::from(n);
    let radius = spheres.map(|(c, r)| (c - centre).norm() + r).fold(0.0, f64::max);
    Some((Point3::from(centre), radius))
}

impl Monitor {
    /// A bound on the speed of every point of the arm, its bodies and the part it holds, at
    /// `pose` (of joints `q`) under joint rates no larger than `rates` in size, m/s: each body's
    /// sphere swept by every joint before it.
    #[must_use]
    pub fn point_speed_bound(
        &self,
        model: &ArmModel,
        q: &Joints,
        pose: &ArmPose,
        rates: &Joints,
    ) -> f64 {
        let swept = |centre: &Point3<f64>, radius: f64, joints: usize| -> f64 {
            (0..joints)
                .map(|j| {
                    let lever = pose.joint_axis(j).cross(&(centre - pose.joint_origin(j))).norm();
                    rates[j].abs() * (lever + radius)
                })
                .sum()
        };
        let mut fastest: f64 = 0.0;
        for (k, pieces) in self.bodies.iter().enumerate().skip(1) {
            if let Some((centre, radius)) = sphere_of(pieces.iter(), &pose.world_from_link[k - 1]) {
                fastest = fastest.max(swept(&centre, radius, k));
            }
        }
        let world_from_ra = model.world_from_ra(q);
        let held = self.obstacles.iter().filter(|(_, _, held)| *held).flat_map(|(_, p, _)| p);
        if let Some((centre, radius)) = sphere_of(held, &world_from_ra) {
            fastest = fastest.max(swept(&centre, radius, 6));
        }
        fastest
    }
}
