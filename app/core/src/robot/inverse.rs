//! Inverse kinematics: every solution that lies within the joint limits, each with its whole-turn
//! aliases q + 2πk in the joints whose range spans more than a turn ([`turns`]), by the method the
//! arm's geometry allows ([`solver`]): this file's closed form for the spherical wrist, the UR's
//! closed form for its offset wrist ([`offset_wrist`]), a numerical search for any other chain
//! ([`search`]).
//!
//! The spherical wrist's closed form gives up to eight branches (shoulder front/back × elbow
//! up/down × wrist flip). It is written on the product-of-exponentials form of the chain at q = 0,
//! so it holds for any arm of the RV80's class loaded from a URDF, not only for its DH table. The
//! wrist point moves by the first three joints alone, P(q) = L₁(q₁)·L₂(q₂)·L₃(q₃)·P₀ (Lᵢ the
//! rotation about axis i), and when axes 2 and 3 are parallel and perpendicular to axis 1 that
//! splits into: the height along and the distance from axis 1 (which q₁ does not change) fix the
//! in-plane target of a planar two-link problem for q₂, q₃; q₁ then turns that point onto the
//! target. The wrist angles come from the Paden–Kahan subproblems 2 and 1.

use nalgebra::{Isometry3, Point3, Rotation3, Unit, UnitQuaternion, Vector2, Vector3};
use thiserror::Error;

mod arm;
mod offset_wrist;
mod search;
mod solver;

use arm::{Arm, Arms, angle_2d, axis_rotation, perpendicular, same_branch, wrap};
pub use solver::{IkMethod, IkSolver};

use super::subproblems::{TwoAngles, angle_about};
use super::turns::{Aliases, Miss, joint_fits};
use super::{ArmModel, Joints};

/// Two axes whose directions differ by less than this (sine, or cosine for perpendicularity) are
/// taken as parallel (perpendicular).
const AXIS_TOLERANCE: f64 = 1e-9;
/// Two solutions closer than this (radians, every joint, modulo whole turns) are the same branch.
const SAME_SOLUTION: f64 = 1e-9;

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
    /// The pose asked is not finite numbers.
    #[error("the pose asked is not finite numbers")]
    NotFinite,
    /// No wrist angles turn the gripper to the attitude asked, from any shoulder solution.
    #[error("the gripper cannot be turned to that attitude there")]
    Attitude,
    /// A numerical search (an arm without a closed form) converged from none of its starts.
    #[error(
        "a numerical search from {starts} starts found no solution (the pose may be out of reach)"
    )]
    NotFound {
        /// How many starts it tried.
        starts: usize,
    },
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
    /// Whether these are known to be every solution (a closed form), not only those a numerical
    /// search found.
    every: bool,
}

impl IkSolutions {
    /// The solutions found.
    #[must_use]
    pub fn as_slice(&self) -> &[IkSolution] {
        &self.items
    }

    /// Whether the list is known to hold every solution: false when a numerical search made it,
    /// which may have missed some.
    #[must_use]
    pub fn is_every_solution(&self) -> bool {
        self.every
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

/// The zero-configuration geometry the spherical wrist's closed form works on, computed once per
/// arm.
#[derive(Debug, Clone)]
pub(super) struct SphericalWrist {
    /// Axis directions at q = 0, in R0.
    omega: [Unit<Vector3<f64>>; 6],
    /// A point on each of the first three axes at q = 0.
    origin: [Point3<f64>; 3],
    /// The wrist point at q = 0.
    p0: Point3<f64>,
    /// Distance of the two-link plane from axis 1, along ω₂ (the lateral offset).
    lateral_m: f64,
    /// The component of (o₂ − o₁) along ω₁ and along e.
    o2_height_m: f64,
    o2_along_e_m: f64,
    /// The two links in the plane, (e, ω₁) coordinates: axis 2 → axis 3, axis 3 → P.
    link_a: Vector2<f64>,
    link_b: Vector2<f64>,
    limits: [(f64, f64); 6],
    /// R₀⁻¹.
    r0_inv: UnitQuaternion<f64>,
    /// The links' lengths, and φ, the angle from link a to link b.
    la: f64,
    lb: f64,
    phi: f64,
    /// A unit vector perpendicular to ω₆, turned to find q₆.
    probe: Vector3<f64>,
    /// Subproblem 2 of the wrist: ω₄, ω₅ onto ω₆.
    wrist: TwoAngles,
}

impl SphericalWrist {
    /// Prepares the closed form for an arm, or `None` when it is not of the class: a spherical
    /// wrist, axes 2 and 3 parallel and perpendicular to axis 1.
    pub(super) fn new(model: &ArmModel) -> Option<Self> {
        if !model.spherical_wrist {
            return None;
        }
        let zero = model.forward(&Joints::zeros());
        let omega: [Unit<Vector3<f64>>; 6] =
            std::array::from_fn(|i| Unit::new_normalize(zero.joint_axis(i)));
        if omega[1].cross(&omega[2]).norm() > AXIS_TOLERANCE
            || omega[0].dot(&omega[1]).abs() > AXIS_TOLERANCE
        {
            return None;
        }
        let origin: [Point3<f64>; 3] = std::array::from_fn(|i| zero.joint_origin(i));
        let p0 = zero.wrist();
        let (z1, z2) = (omega[0].into_inner(), omega[1].into_inner());
        let e = z1.cross(&z2);
        let d = origin[1] - origin[0];
        let in_plane = |v: Vector3<f64>| Vector2::new(e.dot(&v), z1.dot(&v));
        let (link_a, link_b) = (in_plane(origin[2] - origin[1]), in_plane(p0 - origin[2]));
        let r0 = zero.rotation();
        Some(Self {
            omega,
            origin,
            p0,
            lateral_m: z2.dot(&d) + z2.dot(&(p0 - origin[1])),
            o2_height_m: z1.dot(&d),
            o2_along_e_m: e.dot(&d),
            link_a,
            link_b,
            limits: std::array::from_fn(|i| (model.joints[i].min_rad, model.joints[i].max_rad)),
            r0_inv: r0.inverse(),
            la: link_a.norm(),
            lb: link_b.norm(),
            phi: angle_2d(&link_b) - angle_2d(&link_a),
            probe: perpendicular(&omega[5]),
            wrist: TwoAngles::new(&omega[3], &omega[4], &omega[5]),
        })
    }

    /// Every solution within the joint limits that puts R_A at `world_from_ra`, the whole-turn
    /// aliases of every joint included.
    ///
    /// # Errors
    /// [`IkError::OutOfReach`] when the wrist point cannot be reached, [`IkError::JointLimit`]
    /// when every solution leaves some joint's limits: the branch that misses by least (its worst
    /// joint, at its nearest turn) is named.
    pub(super) fn solve(&self, world_from_ra: &Isometry3<f64>) -> Result<IkSolutions, IkError> {
        let target_p = Point3::from(world_from_ra.translation.vector);
        let mut arms = self.position_solutions(&target_p)?;
        let r_t = (world_from_ra.rotation * self.r0_inv).to_rotation_matrix();
        // An arm with q₁, q₂ or q₃ outside the limits at every turn gives only misses: its wrist
        // (and, when q₂ or q₃ is out, its q₁) is solved only when no arm gives a solution (then
        // every arm is solved again, in order, for the nearest miss). That changes nothing unless
        // one of its branches would have hidden a later, fitting one as a repeat: where an arm
        // that fits comes that near one that does not, every arm is solved at once.
        let mut fits = [false; 4];
        let rel = arms.rel;
        for (k, arm) in arms.items[..arms.len].iter_mut().enumerate() {
            if joint_fits(arm.q2, self.limits[1]) && joint_fits(arm.q3, self.limits[2]) {
                self.complete(arm, &rel);
                fits[k] = joint_fits(arm.q1, self.limits[0]);
            }
        }
        // Near in q₁, q₂, q₃ (in q₂, q₃ alone where some q₁ is not known).
        let near = |a: &Arm, b: &Arm| {
            let close = |x: f64, y: f64| wrap(x - y).abs() < SAME_SOLUTION;
            (!a.ready || !b.ready || close(a.q1, b.q1)) && close(a.q2, b.q2) && close(a.q3, b.q3)
        };
        let lazy = arms.as_slice().iter().enumerate().all(|(k, a)| {
            !fits[k] || arms.as_slice().iter().enumerate().all(|(m, b)| fits[m] || !near(a, b))
        });
        let mut found = IkSolutions { items: Vec::with_capacity(16), every: true };
        if lazy {
            self.solve_arms(&arms, &r_t, Some(&fits), &mut found);
            if !found.items.is_empty() {
                return Ok(found);
            }
        }
        for arm in &mut arms.items[..arms.len] {
            self.complete(arm, &rel);
        }
        let nearest_miss = self.solve_arms(&arms, &r_t, None, &mut found);
        match (found.items.len(), nearest_miss) {
            (0, Some((_, err))) => Err(err),
            _ => Ok(found),
        }
    }

    /// [`Self::solve`] without its shortcut: the wrist of every arm solved, in order. The tests
    /// check that the shortcut changes nothing.
    #[cfg(test)]
    fn solve_every_arm(&self, world_from_ra: &Isometry3<f64>) -> Result<IkSolutions, IkError> {
        let mut arms = self.position_solutions(&Point3::from(world_from_ra.translation.vector))?;
        let r_t = (world_from_ra.rotation * self.r0_inv).to_rotation_matrix();
        let rel = arms.rel;
        for arm in &mut arms.items[..arms.len] {
            self.complete(arm, &rel);
        }
        let mut found = IkSolutions { items: Vec::new(), every: true };
        match (self.solve_arms(&arms, &r_t, None, &mut found), found.items.len()) {
            (Some((_, err)), 0) => Err(err),
            _ => Ok(found),
        }
    }

    /// The wrist solutions of every arm (of those that `only` marks, when given), their aliases
    /// within the limits pushed to `found`: the nearest miss, if any.
    fn solve_arms(
        &self,
        arms: &Arms,
        r_t: &Rotation3<f64>,
        only: Option<&[bool; 4]>,
        found: &mut IkSolutions,
    ) -> Option<Miss> {
        let mut nearest_miss: Option<Miss> = None;
        // The branches met so far (at most 4 arms × 2 wrists), to drop a repeated one.
        let mut branches = [Joints::zeros(); 8];
        let mut n_branches = 0;
        let (w4, w5, w6) = (&self.omega[3], &self.omega[4], &self.omega[5]);
        for (k, arm) in arms.as_slice().iter().enumerate() {
            if only.is_some_and(|only| !only[k]) {
                continue;
            }
            let (q1, q2, q3) = (arm.q1, arm.q2, arm.q3);
            let (s1, c1) = q1.sin_cos();
            let r123 = axis_rotation(&self.omega[0], q1, s1, c1) * arm.r2 * arm.r3;
            let r_wrist = r123.inverse() * r_t;
            let (pairs, n) = self.wrist.solve(&(r_wrist * w6.into_inner()));
            for &(q4, q5) in &pairs[..n] {
                let (s4, c4) = q4.sin_cos();
                let (s5, c5) = q5.sin_cos();
                let r45 = axis_rotation(w4, q4, s4, c4) * axis_rotation(w5, q5, s5, c5);
                let rest = r45.inverse() * r_wrist;
                let probe = self.probe;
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
        nearest_miss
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
        let (la, lb) = (self.la, self.lb);
        let mut arms = Arms { rel, ..Arms::default() };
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
            let phi = self.phi;
            let angle_w = angle_2d(&w);
            let acos = cos.acos();
            for q3 in [acos - phi, -acos - phi] {
                let q3 = wrap(q3);
                // Each angle's sine and cosine once, for every rotation by it (bit for bit what
                // `rotate_2d` and `Rotation3::from_axis_angle` compute from it).
                let (s3, c3) = q3.sin_cos();
                let b = &self.link_b;
                let v = self.link_a + Vector2::new(c3 * b.x - s3 * b.y, s3 * b.x + c3 * b.y);
                let q2 = wrap(angle_w - angle_2d(&v));
                arms.push(Arm { q2, q3, s3, c3, ..Arm::default() });
            }
        }
        if arms.len == 0 {
            return Err(IkError::OutOfReach { by_mm: least_excess * 1e3 });
        }
        Ok(arms)
    }

    /// Completes an arm of `position_solutions` with q₁ and the rotations by q₂, q₃ (once).
    fn complete(&self, arm: &mut Arm, rel: &Vector3<f64>) {
        if arm.ready {
            return;
        }
        let (s2, c2) = arm.q2.sin_cos();
        arm.r2 = axis_rotation(&self.omega[1], arm.q2, s2, c2);
        arm.r3 = axis_rotation(&self.omega[2], arm.q3, arm.s3, arm.c3);
        let (o2, o3) = (self.origin[1], self.origin[2]);
        let x = o2 + arm.r2 * ((o3 + arm.r3 * (self.p0 - o3)) - o2);
        arm.q1 = angle_about(&self.omega[0], &(x - self.origin[0]), rel).unwrap_or(0.0);
        arm.ready = true;
    }
}

#[cfg(test)]
mod tests;
