//! Where the wrist point P lies, the origin of R_A. On the paper's arm, and on every arm of the
//! ortho-parallel family (KUKA, ABB, Fanuc, …), axes 4, 5 and 6 meet in one point: a spherical
//! wrist, P that point. A UR's wrist is offset (axes 4 and 5 meet, 5 and 6 meet, at two points):
//! P is where axes 5 and 6 meet, the point the last joint turns about. On any other chain, P is the
//! point of axis 6 nearest axis 5 (where the two are parallel, the flange's foot on axis 6). In
//! each case P is fixed on link 6 and on the roll axis, so turning joint 6 leaves it in place.

use nalgebra::{Matrix3, Point3, Vector3};

use super::{ArmModel, Joints, RobotError};

/// Largest distance (m) allowed between the wrist axes and their common point.
const WRIST_TOLERANCE_M: f64 = 1e-6;
/// Below this 1 − cos² of their angle (a milliradian), two axes count as parallel: nearer, their
/// nearest points would lie kilometres out.
const PARALLEL: f64 = 1e-6;

/// The wrist point found, and whether the last three axes meet there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct WristPoint {
    /// P in the last link's frame.
    pub in_link6: Point3<f64>,
    /// Whether axes 4, 5 and 6 pass within a micrometre of P.
    pub spherical: bool,
}

/// Finds P on the arm at q = 0.
///
/// # Errors
/// [`RobotError::BadValue`] when the geometry gives no finite point (numbers too large to work
/// with).
pub(super) fn find(model: &ArmModel) -> Result<WristPoint, RobotError> {
    let pose = model.forward(&Joints::zeros());
    let lines: [(Point3<f64>, Vector3<f64>); 3] =
        std::array::from_fn(|k| (pose.joint_origin(k + 3), pose.joint_axis(k + 3)));
    let world = if let Some(x) = common_point(&lines) {
        WristPoint { in_link6: x, spherical: true }
    } else {
        let (o5, u5) = lines[1];
        let (o6, u6) = lines[2];
        let at = nearest_on_second(&o5, &u5, &o6, &u6).unwrap_or_else(|| {
            let flange = Point3::from(pose.world_from_flange.translation.vector);
            o6 + u6 * u6.dot(&(flange - o6))
        });
        WristPoint { in_link6: at, spherical: false }
    };
    if !world.in_link6.coords.iter().all(|v| v.is_finite()) {
        return Err(RobotError::BadValue {
            what: "wrist point".to_owned(),
            expected: "finite",
            value: f64::NAN,
        });
    }
    let in_link6 = pose.world_from_link[5].inverse_transform_point(&world.in_link6);
    Ok(WristPoint { in_link6, ..world })
}

/// The point nearest to three lines (least squares), if every line passes within
/// [`WRIST_TOLERANCE_M`] of it.
fn common_point(lines: &[(Point3<f64>, Vector3<f64>); 3]) -> Option<Point3<f64>> {
    // Minimise Σ |(I − u uᵀ)(x − p)|²: Σ (I − u uᵀ) x = Σ (I − u uᵀ) p.
    let mut a = Matrix3::zeros();
    let mut b = Vector3::zeros();
    for (p, u) in lines {
        let m = Matrix3::identity() - u * u.transpose();
        a += m;
        b += m * p.coords;
    }
    let x = a.try_inverse()? * b;
    let gap = lines
        .iter()
        .map(|(p, u)| {
            let d = x - p.coords;
            (d - u * u.dot(&d)).norm()
        })
        .fold(0.0, f64::max);
    (gap <= WRIST_TOLERANCE_M).then_some(Point3::from(x))
}

/// The point of the second line (through `o2`, unit `u2`) nearest the first, unless the two are
/// parallel (within a milliradian).
pub(crate) fn nearest_on_second(
    o1: &Point3<f64>,
    u1: &Vector3<f64>,
    o2: &Point3<f64>,
    u2: &Vector3<f64>,
) -> Option<Point3<f64>> {
    let c = u1.dot(u2);
    let denom = 1.0 - c * c;
    if denom < PARALLEL {
        return None;
    }
    let w = o2 - o1;
    // x₂(t) = o₂ + t u₂ nearest line 1: t = (c (u₁·w) − u₂·w) / (1 − c²).
    let t = (c * u1.dot(&w) - u2.dot(&w)) / denom;
    Some(o2 + u2 * t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_nearest_point_of_two_skew_lines_is_on_their_common_perpendicular() {
        let o1 = Point3::new(0.0, 0.0, 0.0);
        let u1 = Vector3::x();
        let o2 = Point3::new(3.0, 5.0, 0.2);
        let u2 = Vector3::new(0.0, 1.0, 1.0).normalize();
        let x = nearest_on_second(&o1, &u1, &o2, &u2).unwrap();
        // On line 2, (3, 5 + τ, 0.2 + τ) is nearest the x axis at τ = −2.6.
        assert!((x - Point3::new(3.0, 2.4, -2.4)).norm() < 1e-12, "{x}");
        assert_eq!(nearest_on_second(&o1, &u1, &o2, &u1), None);
    }

    #[test]
    fn the_rv80_wrist_is_spherical() {
        let model = ArmModel::rv80().unwrap();
        assert!(model.spherical_wrist);
    }
}
