//! The generated pieces of an arm whose wrist is not spherical (a UR, any other chain), where the
//! RV80's layout (a forearm tube along axis 4 into a wrist at P) does not apply. Each link is laid
//! along its chain: a housing on its own joint's axis, a tube along that axis to where it passes
//! nearest the next axis, and a tube across to the next axis. Where the two axes are parallel (a
//! UR's upper arm), the chain does not say where along them the real link sits (a UR5e's upper arm
//! is 138 mm out along axis 2 from where its DH table puts it): the first such link is a slab that
//! spans the width the links take along that axis, with the tube's girth on each side; the next
//! (the forearm, back near the chain) a tube. Their girth follows the arm's size: a UR5e's upper arm is a third of the RV80's. Our
//! gripper on the flange keeps its own size.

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
/// Below this 1 − cos² of their angle (a milliradian), two axes count as parallel (as
/// `robot::wrist` counts them): nearer, their nearest points would lie kilometres out.
const PARALLEL: f64 = 1e-6;

/// The point of line a (through `oa`, unit `ua`) nearest line b; where they are parallel (within a
/// milliradian), the foot of `from` on line a.
fn nearest_on(
    oa: &Point3<f64>,
    ua: &Vector3<f64>,
    ob: &Point3<f64>,
    ub: &Vector3<f64>,
    from: &Point3<f64>,
) -> Point3<f64> {
    crate::robot::wrist::nearest_on_second(ob, ub, oa, ua)
        .unwrap_or_else(|| oa + ua * ua.dot(&(from - oa)))
}

/// A link between two parallel axes (along `u`), from `a` on the first to `b` on the second: a
/// slab `girth` thick, as wide along `u` as every point of the links' `chain`, and `girth` more.
fn slab(
    chain: &[Point3<f64>],
    a: Point3<f64>,
    b: Point3<f64>,
    u: Vector3<f64>,
    girth: f64,
) -> Piece {
    let (low, high) = chain
        .iter()
        .map(|x| u.dot(&x.coords))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), s| (l.min(s), h.max(s)));
    let middle = a + (b - a) / 2.0;
    let shift = f64::midpoint(low, high) - u.dot(&middle.coords);
    Piece::Block {
        centre: middle + u * shift,
        half: Vector3::new((high - low) / 2.0 + girth, girth, (b - a).norm() / 2.0 + girth),
        z: b - a,
        x: u,
    }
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
    // Links 1 to 5: each from where the last one reached its axis (start, along its axis, across
    // to the next one).
    let mut legs = [(top, top, top); 5];
    let mut start = top;
    for (k, leg) in legs.iter_mut().enumerate().map(|(i, l)| (i + 1, l)) {
        let (axis_o, axis_u) = (o[k - 1], e[k - 1]);
        let along = nearest_on(&axis_o, &axis_u, &o[k], &e[k], &start);
        let across = nearest_on(&o[k], &e[k], &axis_o, &axis_u, &along);
        *leg = (start, along, across);
        start = across;
    }
    // The width the chain takes along parallel axes: where its links run, not where the wrist
    // and the flange stand out from it (a slab out to them would touch the wrist at home and take
    // the forearm's pairs with the wrist and the gripper out of the check).
    let chain: Vec<Point3<f64>> = legs.iter().flat_map(|(s, a, c)| [*s, *a, *c]).collect();
    for (k, &(start, along, across)) in legs.iter().enumerate().map(|(i, l)| (i + 1, l)) {
        let axis_u = e[k - 1];
        let body = &mut world[k];
        body.push(housing(start, axis_u, hub, width));
        if (along - start).norm() > 1e-6 {
            body.push(rod(start, along, tube));
        }
        if (across - along).norm() <= 1e-6 {
            continue;
        }
        // The first link between parallel axes (a UR's upper arm) carries the shoulder's offset
        // along them (138 mm on a UR5e), which the chain does not show: a slab over the chain's
        // width. The next (its forearm) sits back near the chain (7 mm): a tube, so that the wrist
        // folded back beside it is not taken for touching it.
        let parallel = 1.0 - axis_u.dot(&e[k]).powi(2) < PARALLEL;
        let first_parallel = parallel && (k < 2 || 1.0 - e[k - 2].dot(&axis_u).powi(2) >= PARALLEL);
        if first_parallel {
            body.push(slab(&chain, along, across, axis_u, tube));
        } else {
            body.push(rod(along, across, tube));
        }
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
