//! The generated pieces of an arm whose wrist is not spherical (a UR, any other chain), where the
//! RV80's layout (a forearm tube along axis 4 into a wrist at P) does not apply. Each link is laid
//! along its chain: a housing on its own joint's axis, a tube along that axis to where it passes
//! nearest the next axis, and a tube across to the next axis (to the nearest point of it, from the
//! link's start, where the two are parallel). Their girth follows the arm's size: a UR5e's upper
//! arm is a third of the RV80's. Our gripper on the flange keeps its own size.

use nalgebra::{Point3, Vector3};

use super::{BODIES, Piece, gripper, housing, rod};
use crate::robot::{ArmModel, Joints};

/// Upper arm and forearm (axis 2 to axis 3, axis 3 to P) of the RV80, metres: the size the
/// girths below are for.
const REFERENCE_SIZE_M: f64 = 1.78;
/// The girths at that size, metres: tubes, joint housings (radius, width), the pedestal.
const TUBE_M: f64 = 0.11;
const HOUSING_M: f64 = 0.15;
const HOUSING_WIDTH_M: f64 = 0.24;
const PEDESTAL_M: f64 = 0.2;
/// Below two axes' cross product's length, parallel.
const PARALLEL: f64 = 1e-9;

/// The point of line a (through `oa`, unit `ua`) nearest line b; where they are parallel, the foot
/// of `from` on line a.
fn nearest_on(
    oa: &Point3<f64>,
    ua: &Vector3<f64>,
    ob: &Point3<f64>,
    ub: &Vector3<f64>,
    from: &Point3<f64>,
) -> Point3<f64> {
    let c = ua.dot(ub);
    let denom = 1.0 - c * c;
    if denom < PARALLEL {
        return oa + ua * ua.dot(&(from - oa));
    }
    let w = ob - oa;
    // x(t) = oa + t ua nearest line b: t = (ua·w − c (ub·w)) / (1 − c²).
    let t = (ua.dot(&w) - c * ub.dot(&w)) / denom;
    oa + ua * t
}

/// The pieces of each body (base, links 1–6) in the world, the arm at q = 0.
#[must_use]
pub(super) fn pieces_at_zero(model: &ArmModel) -> [Vec<Piece>; BODIES] {
    let pose = model.forward(&Joints::zeros());
    let o: Vec<Point3<f64>> = (0..6).map(|i| pose.joint_origin(i)).collect();
    let e: Vec<Vector3<f64>> =
        (0..6).map(|i| pose.joint_axis(i).try_normalize(0.0).unwrap_or_default()).collect();
    let p = pose.wrist();
    let flange = Point3::from(pose.world_from_flange.translation.vector);
    let tool_z = (pose.rotation() * Vector3::z()).try_normalize(0.0).unwrap_or_default();
    let centre = pose.point_in_world(&model.gripper_centre_in_ra);
    let size = (o[2] - o[1]).norm() + (p - o[2]).norm();
    let scale = (size / REFERENCE_SIZE_M).clamp(0.2, 1.5);
    let (tube, hub, width) = (TUBE_M * scale, HOUSING_M * scale, HOUSING_WIDTH_M * scale);
    let mut world: [Vec<Piece>; BODIES] = Default::default();
    // The base: a pedestal on axis 1, from under the base frame's origin to half way up to the
    // shoulder (the point of axis 1 nearest axis 2).
    let foot = o[0] + e[0] * e[0].dot(&(Point3::origin() - o[0]));
    let shoulder = nearest_on(&o[0], &e[0], &o[1], &e[1], &o[0]);
    let top = foot + (shoulder - foot) * 0.5;
    world[0].push(rod(foot, top, PEDESTAL_M * scale));
    // Links 1 to 5: each from where the last one reached its axis.
    let mut start = top;
    for k in 1..6 {
        let (axis_o, axis_u) = (o[k - 1], e[k - 1]);
        let along = nearest_on(&axis_o, &axis_u, &o[k], &e[k], &start);
        let across = nearest_on(&o[k], &e[k], &axis_o, &axis_u, &along);
        let body = &mut world[k];
        body.push(housing(start, axis_u, hub, width));
        if (along - start).norm() > 1e-6 {
            body.push(rod(start, along, tube));
        }
        if (across - along).norm() > 1e-6 {
            body.push(rod(along, across, tube));
        }
        start = across;
    }
    // Link 6: the last housing to the flange (the link's own piece, first), then our gripper.
    world[5].push(housing(start, e[5], hub, width));
    world[6].push(rod(start, flange, tube));
    let side = e[4] - tool_z * tool_z.dot(&e[4]);
    let side = side.try_normalize(1e-9).unwrap_or_else(|| tool_z.cross(&Vector3::x()));
    gripper(&mut world[6], flange, tool_z, side, centre);
    world
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_nearest_point_on_a_line_and_the_foot_on_a_parallel_one() {
        let (oa, ua) = (Point3::new(0.0, 0.0, 1.0), Vector3::x());
        let (ob, ub) = (Point3::new(2.0, 3.0, 0.0), Vector3::z());
        let at = nearest_on(&oa, &ua, &ob, &ub, &Point3::origin());
        assert!((at - Point3::new(2.0, 0.0, 1.0)).norm() < 1e-12, "{at}");
        let foot = nearest_on(&oa, &ua, &ob, &ua, &Point3::new(5.0, 1.0, 1.0));
        assert!((foot - Point3::new(5.0, 0.0, 1.0)).norm() < 1e-12, "{foot}");
    }

    #[test]
    fn the_rv80_size_is_the_reference() {
        let model = ArmModel::rv80().unwrap();
        let pose = model.forward(&Joints::zeros());
        let (o1, o2, p) = (pose.joint_origin(1), pose.joint_origin(2), pose.wrist());
        let size = (o2 - o1).norm() + (p - o2).norm();
        assert!((size - REFERENCE_SIZE_M).abs() < 0.01, "{size}");
    }
}
