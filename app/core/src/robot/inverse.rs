//! Closed-form inverse kinematics of the spherical-wrist arm: every solution that lies within the
//! joint limits: up to eight branches (shoulder front/back × elbow up/down × wrist flip), each with
//! its whole-turn aliases q + 2πk in the joints whose range spans more than a turn ([`turns`]).
//!
//! Written on the product-of-exponentials form of the chain at q = 0, so it holds for any arm of
//! the RV80's class loaded from a URDF, not only for its DH table. The wrist point moves by the
//! first three joints alone, P(q) = L₁(q₁)·L₂(q₂)·L₃(q₃)·P₀ (Lᵢ the rotation about axis i), and
//! when axes 2 and 3 are parallel and perpendicular to axis 1 that splits into: the height along
//! and the distance from axis 1 (which q₁ does not change) fix the in-plane target of a planar
//! two-link problem for q₂, q₃; q₁ then turns that point onto the target. The wrist angles come from
//! the Paden–Kahan subproblems 2 and 1.

use nalgebra::{Isometry3, Point3, Rotation3, Unit, UnitQuaternion, Vector2, Vector3};
use thiserror::Error;

use super::subproblems::{angle_about, two_angles};
use super::turns::{Aliases, Miss};
use super::{ArmModel, Joints};

/// Two axes whose directions differ by less than this (sine, or cosine for perpendicularity) are
/// taken as parallel (perpendicular).
const AXIS_TOLERANCE: f64 = 1e-9;
/// Two solutions closer than this (radians, every joint, modulo whole turns) are the same branch.
const SAME_SOLUTION: f64 = 1e-9;

/// Why the closed-form solver does not apply to an arm.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Error, serde::Serialize, serde::Deserialize)]
pub enum UnsupportedAxes {
    /// Axes 2 and 3 are not parallel.
    #[error("axes 2 and 3 are not parallel")]
    NotParallel,
    /// Axes 1 and 2 are not perpendicular.
    #[error("axes 1 and 2 are not perpendicular")]
    NotPerpendicular,
}

/// Why a pose has no inverse-kinematics solution within the joint limits.
#[derive(Debug, Clone, Copy, PartialEq, Error, serde::Serialize, serde::Deserialize)]
pub enum IkError {
    /// The wrist point cannot be reached by the first three joints whatever their limits.
    #[error("out of reach by {by_mm:.1} mm")]
    OutOfReach {
        /// How far the wrist point lies outside the arm's reachable shell, mm.
        by_mm: f64,
    },
    /// Every solution puts some joint beyond its limits; this is the nearest miss.
    #[error(
        "joint {joint} would have to be at {angle_deg:.1}°, outside its limits {min_deg:.0}…{max_deg:.0}°"
    )]
    JointLimit {
        /// Joint number, 1 to 6.
        joint: usize,
        /// The angle the solution needs, degrees.
        angle_deg: f64,
        /// Its lower limit, degrees.
        min_deg: f64,
        /// Its upper limit, degrees.
        max_deg: f64,
    },
    /// The arm is not of the class the closed form covers.
    #[error("closed-form IK needs axes 2 and 3 parallel and perpendicular to axis 1 ({0})")]
    Unsupported(UnsupportedAxes),
}

/// One inverse-kinematics solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkSolution {
    /// The joint angles, radians, each within its limits.
    pub q: Joints,
}

/// Every solution within the limits, whole-turn aliases included: branch by branch, in each the
/// alias nearest to zero first.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct IkSolutions {
    items: Vec<IkSolution>,
}

impl IkSolutions {
    /// The solutions found.
    #[must_use]
    pub fn as_slice(&self) -> &[IkSolution] {
        &self.items
    }

    /// The solution nearest to `q` (largest joint difference), if any: with the aliases listed,
    /// the turn of each joint nearest to `q`'s, so a motion followed this way passes ±180°.
    #[must_use]
    pub fn nearest_to(&self, q: &Joints) -> Option<IkSolution> {
        self.as_slice().iter().copied().min_by(|a, b| {
            let da = (a.q - q).amax();
            let db = (b.q - q).amax();
            da.total_cmp(&db)
        })
    }
}

/// The zero-configuration geometry the closed form works on, computed once per arm.
#[derive(Debug, Clone)]
pub struct IkSolver {
    /// Axis directions at q = 0, in R0.
    omega: [Unit<Vector3<f64>>; 6],
    /// A point on each of the first three axes at q = 0.
    origin: [Point3<f64>; 3],
    /// The wrist point at q = 0.
    p0: Point3<f64>,
    /// The rotation of R_A at q = 0.
    r0: UnitQuaternion<f64>,
    /// e = ω₁ × ω₂: with ω₁ it spans the plane of the two-link problem.
    e: Vector3<f64>,
    /// Distance of the two-link plane from axis 1, along ω₂ (the lateral offset).
    lateral_m: f64,
    /// The component of (o₂ − o₁) along ω₁ and along e.
    o2_height_m: f64,
    o2_along_e_m: f64,
    /// The two links in the plane, (e, ω₁) coordinates: axis 2 → axis 3, axis 3 → P.
    link_a: Vector2<f64>,
    link_b: Vector2<f64>,
    limits: [(f64, f64); 6],
}

impl IkSolver {
    /// Prepares the closed form for an arm.
    ///
    /// # Errors
    /// [`IkError::Unsupported`] when axes 2 and 3 are not parallel, or not perpendicular to axis 1.
    pub fn new(model: &ArmModel) -> Result<Self, IkError> {
        let zero = model.forward(&Joints::zeros());
        let omega: [Unit<Vector3<f64>>; 6] =
            std::array::from_fn(|i| Unit::new_normalize(zero.joint_axis(i)));
        if omega[1].cross(&omega[2]).norm() > AXIS_TOLERANCE {
            return Err(IkError::Unsupported(UnsupportedAxes::NotParallel));
        }
        if omega[0].dot(&omega[1]).abs() > AXIS_TOLERANCE {
            return Err(IkError::Unsupported(UnsupportedAxes::NotPerpendicular));
        }
        let origin: [Point3<f64>; 3] = std::array::from_fn(|i| zero.joint_origin(i));
        let p0 = zero.wrist();
        let (z1, z2) = (omega[0].into_inner(), omega[1].into_inner());
        let e = z1.cross(&z2);
        let d = origin[1] - origin[0];
        let in_plane = |v: Vector3<f64>| Vector2::new(e.dot(&v), z1.dot(&v));
        Ok(Self {
            omega,
            origin,
            p0,
            r0: zero.rotation(),
            e,
            lateral_m: z2.dot(&d) + z2.dot(&(p0 - origin[1])),
            o2_height_m: z1.dot(&d),
            o2_along_e_m: e.dot(&d),
            link_a: in_plane(origin[2] - origin[1]),
            link_b: in_plane(p0 - origin[2]),
            limits: std::array::from_fn(|i| (model.joints[i].min_rad, model.joints[i].max_rad)),
        })
    }

    /// Every solution within the joint limits that puts R_A at `world_from_ra`, the whole-turn
    /// aliases of every joint included.
    ///
    /// # Errors
    /// [`IkError::OutOfReach`] when the wrist point cannot be reached, [`IkError::JointLimit`]
    /// when every solution leaves some joint's limits: the branch that misses by least (its worst
    /// joint, at its nearest turn) is named.
    pub fn solve(&self, world_from_ra: &Isometry3<f64>) -> Result<IkSolutions, IkError> {
        let target_p = Point3::from(world_from_ra.translation.vector);
        let r_target = world_from_ra.rotation;
        let mut found = IkSolutions { items: Vec::with_capacity(16) };
        let mut nearest_miss: Option<Miss> = None;
        // The branches met so far (at most 4 arms × 2 wrists), to drop a repeated one.
        let mut branches = [Joints::zeros(); 8];
        let mut n_branches = 0;
        let arms = self.position_solutions(&target_p)?;
        for &(q1, q2, q3) in arms.as_slice() {
            let r123 = Rotation3::from_axis_angle(&self.omega[0], q1)
                * Rotation3::from_axis_angle(&self.omega[1], q2)
                * Rotation3::from_axis_angle(&self.omega[2], q3);
            let r_wrist = r123.inverse() * (r_target * self.r0.inverse()).to_rotation_matrix();
            let (w4, w5, w6) = (&self.omega[3], &self.omega[4], &self.omega[5]);
            let (pairs, n) = two_angles(w4, w5, &w6.into_inner(), &(r_wrist * w6.into_inner()));
            for &(q4, q5) in &pairs[..n] {
                let r45 = Rotation3::from_axis_angle(w4, q4) * Rotation3::from_axis_angle(w5, q5);
                let rest = r45.inverse() * r_wrist;
                let probe = perpendicular(w6);
                let q6 = angle_about(w6, &probe, &(rest * probe)).unwrap_or(0.0);
                let raw = Joints::from([q1, q2, q3, q4, q5, q6]);
                if branches[..n_branches].iter().any(|b| same_branch(b, &raw)) {
                    continue;
                }
                if n_branches < branches.len() {
                    branches[n_branches] = raw;
                    n_branches += 1;
                }
                match Aliases::within(&raw, &self.limits) {
                    Ok(aliases) => aliases.push_into(&mut found.items),
                    Err((excess, err)) => {
                        if nearest_miss.is_none_or(|(best, _)| excess < best) {
                            nearest_miss = Some((excess, err));
                        }
                    }
                }
            }
        }
        match (found.items.len(), nearest_miss) {
            (0, Some((_, err))) => Err(err),
            _ => Ok(found),
        }
    }

    /// The (q₁, q₂, q₃) that put the wrist point at `target`: up to four.
    fn position_solutions(&self, target: &Point3<f64>) -> Result<Arms, IkError> {
        let z1 = self.omega[0].into_inner();
        let rel = target - self.origin[0];
        let height = z1.dot(&rel);
        let radius_sq = (rel - z1 * height).norm_squared();
        let lateral_sq = self.lateral_m * self.lateral_m;
        // A micrometre of slack: the lateral offset of an arm without one is rounding.
        if radius_sq.sqrt() < self.lateral_m.abs() - 1e-6 {
            return Err(IkError::OutOfReach {
                by_mm: (self.lateral_m.abs() - radius_sq.sqrt()) * 1e3,
            });
        }
        let root = (radius_sq - lateral_sq).max(0.0).sqrt();
        let (la, lb) = (self.link_a.norm(), self.link_b.norm());
        let mut arms = Arms::default();
        let mut least_excess = f64::INFINITY;
        for u_e in [root - self.o2_along_e_m, -root - self.o2_along_e_m] {
            let w = Vector2::new(u_e, height - self.o2_height_m);
            let reach = w.norm();
            let cos = (reach * reach - la * la - lb * lb) / (2.0 * la * lb);
            if !(-1.0..=1.0).contains(&cos) {
                let excess = if cos > 1.0 { reach - (la + lb) } else { (la - lb).abs() - reach };
                least_excess = least_excess.min(excess);
                continue;
            }
            let phi = angle_2d(&self.link_b) - angle_2d(&self.link_a);
            let acos = cos.acos();
            for q3 in [acos - phi, -acos - phi] {
                let q3 = wrap(q3);
                let v = self.link_a + rotate_2d(&self.link_b, q3);
                let q2 = wrap(angle_2d(&w) - angle_2d(&v));
                let x = self.turn(1, q2, &self.turn(2, q3, &self.p0));
                let q1 = angle_about(&self.omega[0], &(x - self.origin[0]), &rel).unwrap_or(0.0);
                arms.push((q1, q2, q3));
            }
        }
        if arms.len == 0 {
            return Err(IkError::OutOfReach { by_mm: least_excess * 1e3 });
        }
        Ok(arms)
    }

    /// Rotates `p` by `angle` about axis `i` (through its zero-configuration point).
    fn turn(&self, i: usize, angle: f64, p: &Point3<f64>) -> Point3<f64> {
        let o = self.origin[i];
        o + Rotation3::from_axis_angle(&self.omega[i], angle) * (p - o)
    }

    /// The unit vector e = ω₁ × ω₂ of the two-link plane.
    #[must_use]
    pub fn plane_axis(&self) -> Vector3<f64> {
        self.e
    }
}

impl ArmModel {
    /// Every IK solution within limits for R_A at `world_from_ra`.
    ///
    /// # Errors
    /// As [`IkSolver::new`] and [`IkSolver::solve`].
    pub fn inverse(&self, world_from_ra: &Isometry3<f64>) -> Result<IkSolutions, IkError> {
        IkSolver::new(self)?.solve(world_from_ra)
    }

    /// The pose of R_A that puts a point of the end effector (`point_in_ra`) at `point` with
    /// R_A's rotation `rotation`.
    #[must_use]
    pub fn ra_for_point(
        point: &Point3<f64>,
        rotation: &UnitQuaternion<f64>,
        point_in_ra: &Vector3<f64>,
    ) -> Isometry3<f64> {
        let wrist = point - rotation * point_in_ra;
        Isometry3::from_parts(wrist.coords.into(), *rotation)
    }
}

/// Up to four arm solutions.
#[derive(Debug, Default)]
struct Arms {
    items: [(f64, f64, f64); 4],
    len: usize,
}

impl Arms {
    fn push(&mut self, arm: (f64, f64, f64)) {
        if self.len < 4 {
            self.items[self.len] = arm;
            self.len += 1;
        }
    }

    fn as_slice(&self) -> &[(f64, f64, f64)] {
        &self.items[..self.len]
    }
}

fn angle_2d(v: &Vector2<f64>) -> f64 {
    v.y.atan2(v.x)
}

fn rotate_2d(v: &Vector2<f64>, angle: f64) -> Vector2<f64> {
    let (s, c) = angle.sin_cos();
    Vector2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

/// Whether two joint vectors are the same modulo whole turns of each joint.
fn same_branch(a: &Joints, b: &Joints) -> bool {
    a.iter().zip(b.iter()).all(|(x, y)| wrap(x - y).abs() < SAME_SOLUTION)
}

/// Wraps an angle into (−π, π].
fn wrap(angle: f64) -> f64 {
    let a = angle.rem_euclid(std::f64::consts::TAU);
    if a > std::f64::consts::PI { a - std::f64::consts::TAU } else { a }
}

/// Some unit vector perpendicular to `w`.
fn perpendicular(w: &Unit<Vector3<f64>>) -> Vector3<f64> {
    let helper = if w.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
    w.cross(&helper).normalize()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rv80() -> ArmModel {
        ArmModel::rv80().unwrap()
    }

    #[test]
    fn home_pose_is_among_its_solutions() {
        let model = rv80();
        let target = model.world_from_ra(&model.home);
        let sols = model.inverse(&target).unwrap();
        assert!(sols.as_slice().len() >= 2, "{sols:?}");
        let nearest = sols.nearest_to(&model.home).unwrap();
        assert!((nearest.q - model.home).amax() < 1e-9, "{nearest:?}");
    }

    #[test]
    fn the_turns_of_j4_and_j6_beyond_half_a_turn_are_listed() {
        let model = rv80();
        let q = Joints::from([10.0, 20.0, -10.0, 190.0, 40.0, 250.0]).map(f64::to_radians);
        let target = model.world_from_ra(&q);
        let sols = model.inverse(&target).unwrap();
        // This wrist with J4 and J6 each on both of its turns, and the flipped wrist (q4 = 10°,
        // q5 = −40°) with J6 on both of its.
        for (q4, q6) in [(190.0, 250.0), (-170.0, 250.0), (190.0, -110.0), (-170.0, -110.0)] {
            let alias = Joints::from([10.0, 20.0, -10.0, q4, 40.0, q6]).map(f64::to_radians);
            assert!(sols.as_slice().iter().any(|s| (s.q - alias).amax() < 1e-6), "{sols:?}");
        }
        assert_eq!(sols.as_slice().len(), 6, "{sols:?}");
        for s in sols.as_slice() {
            let back = model.world_from_ra(&s.q);
            assert!((back.translation.vector - target.translation.vector).norm() < 1e-9);
            assert!(back.rotation.angle_to(&target.rotation) < 1e-9);
            assert_eq!(model.joint_outside_limits(&s.q), None, "{s:?}");
        }
        let nearest = sols.nearest_to(&q).unwrap();
        assert!((nearest.q - q).amax() < 1e-6, "{nearest:?}");
    }

    #[test]
    fn far_target_is_out_of_reach_by_its_distance() {
        let model = rv80();
        let target = ArmModel::ra_for_point(
            &Point3::new(4.0, 0.0, 1.0),
            &UnitQuaternion::identity(),
            &Vector3::zeros(),
        );
        match model.inverse(&target) {
            Err(IkError::OutOfReach { by_mm }) => assert!(by_mm > 1500.0 && by_mm < 2500.0),
            other => panic!("{other:?}"),
        }
    }
}
