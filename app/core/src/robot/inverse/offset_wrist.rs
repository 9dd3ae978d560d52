//! The closed form of the UR's offset wrist: axis 1 perpendicular to axes 2, 3 and 4, which are
//! parallel; axis 5 perpendicular to them, meeting axis 4 at one point and axis 6 at P. Up to
//! eight branches (shoulder left/right × wrist up/down × elbow up/down), the solution Hawkins
//! published for the UR5 and UR10, written here on the product-of-exponentials form of the chain
//! at q = 0 (so on any URDF of the family, whatever its frames and signs):
//!
//! - every rotation about an axis parallel to n = ω₂ keeps a point's component along n, so
//!   n(q₁)·(P − o₁) is the arm's lateral offset: q₁ (two solutions);
//! - the component of axis 6 along n is turned by q₅ alone: q₅ (two, Paden–Kahan subproblem 4);
//! - θ = q₂ + q₃ + q₄ (signed by the axes' directions) turns axis 6 onto its target about n, and
//!   q₆ turns the rest (subproblem 1 twice);
//! - the point where axes 4 and 5 meet, P less the wrist's offset turned by θ, is then the end of
//!   a planar two-link arm in q₂, q₃ (two).

use nalgebra::{Isometry3, Point3, Rotation3, Unit, Vector2, Vector3};

use super::arm::{angle_2d, gather, perpendicular, wrap};
use super::{AXIS_TOLERANCE, IkError, IkSolutions};
use crate::robot::subproblems::angle_about;
use crate::robot::turns::Miss;
use crate::robot::{ArmModel, Joints};

/// Two axes farther apart than this (m) do not meet.
const MEET_TOLERANCE_M: f64 = 1e-6;

/// The zero-configuration geometry of the offset wrist's closed form.
#[derive(Debug, Clone)]
pub(super) struct OffsetWrist {
    omega: [Unit<Vector3<f64>>; 6],
    /// Points on axes 1, 2 and 3 at q = 0.
    o1: Point3<f64>,
    o2: Point3<f64>,
    /// n = ω₂, and e = ω₁ × n: (e, ω₁) the right-handed axes of the plane normal to n.
    n: Unit<Vector3<f64>>,
    e: Vector3<f64>,
    /// The direction of axes 3 and 4 along n: ±1.
    sign3: f64,
    sign4: f64,
    /// n·(P₄₅ − o₁): the lateral offset.
    lateral_m: f64,
    /// P₀ − P₄₅ at q = 0 (along axis 5).
    wrist_offset: Vector3<f64>,
    /// The two links in the plane: axis 2 → axis 3, axis 3 → P₄₅.
    link_a: Vector2<f64>,
    link_b: Vector2<f64>,
    la: f64,
    lb: f64,
    phi: f64,
    /// q₅'s equation A cos q₅ + B sin q₅ = n·axis 6: its amplitude and phase.
    q5_amplitude: f64,
    q5_phase: f64,
    /// Axis 6 at q = 0, and a unit vector perpendicular to it.
    u6: Vector3<f64>,
    probe: Vector3<f64>,
    r0_inv: nalgebra::UnitQuaternion<f64>,
    limits: [(f64, f64); 6],
}

impl OffsetWrist {
    /// Prepares the closed form, or `None` when the arm is not of the family.
    pub(super) fn new(model: &ArmModel) -> Option<Self> {
        if model.spherical_wrist {
            return None;
        }
        let zero = model.forward(&Joints::zeros());
        let omega: [Unit<Vector3<f64>>; 6] =
            std::array::from_fn(|i| Unit::new_normalize(zero.joint_axis(i)));
        let parallel = |a: usize, b: usize| omega[a].cross(&omega[b]).norm() <= AXIS_TOLERANCE;
        let perpendicular_to = |a: usize, b: usize| omega[a].dot(&omega[b]).abs() <= AXIS_TOLERANCE;
        if !(parallel(1, 2) && parallel(1, 3) && perpendicular_to(0, 1) && perpendicular_to(3, 4))
            || parallel(4, 5)
        {
            return None;
        }
        let p0 = zero.wrist();
        let (o4, o5, o6) = (zero.joint_origin(3), zero.joint_origin(4), zero.joint_origin(5));
        // P on axis 5 (it is on axis 6 by construction), and where axis 4 meets axis 5.
        if off_line(&p0, &o5, &omega[4]) > MEET_TOLERANCE_M
            || off_line(&p0, &o6, &omega[5]) > MEET_TOLERANCE_M
        {
            return None;
        }
        let p45 = meeting_point(&o4, &omega[3], &o5, &omega[4])?;
        let n = omega[1];
        let z1 = omega[0].into_inner();
        let e = z1.cross(&n);
        let (o1, o2, o3) = (zero.joint_origin(0), zero.joint_origin(1), zero.joint_origin(2));
        let in_plane = |v: Vector3<f64>| Vector2::new(e.dot(&v), z1.dot(&v));
        let (link_a, link_b) = (in_plane(o3 - o2), in_plane(p45 - o3));
        let (la, lb) = (link_a.norm(), link_b.norm());
        if la < MEET_TOLERANCE_M || lb < MEET_TOLERANCE_M {
            return None;
        }
        let (u5, u6) = (omega[4].into_inner(), omega[5].into_inner());
        let a = n.dot(&(u6 - u5 * u5.dot(&u6)));
        let b = n.dot(&u5.cross(&u6));
        Some(Self {
            omega,
            o1,
            o2,
            n,
            e,
            sign3: omega[2].dot(&n).signum(),
            sign4: omega[3].dot(&n).signum(),
            lateral_m: n.dot(&(p45 - o1)),
            wrist_offset: p0 - p45,
            link_a,
            link_b,
            la,
            lb,
            phi: angle_2d(&link_b) - angle_2d(&link_a),
            q5_amplitude: a.hypot(b),
            q5_phase: b.atan2(a),
            u6,
            probe: perpendicular(&omega[5]),
            r0_inv: zero.rotation().inverse(),
            limits: std::array::from_fn(|i| (model.joints[i].min_rad, model.joints[i].max_rad)),
        })
    }

    /// Every solution within the joint limits, aliases included.
    pub(super) fn solve(&self, world_from_ra: &Isometry3<f64>) -> Result<IkSolutions, IkError> {
        let p = Point3::from(world_from_ra.translation.vector);
        let r_t = (world_from_ra.rotation * self.r0_inv).to_rotation_matrix();
        let rel = p - self.o1;
        let (a, b) = (self.n.dot(&rel), self.e.dot(&rel));
        let radius = a.hypot(b);
        let lateral = self.lateral_m.abs();
        if radius < lateral - MEET_TOLERANCE_M {
            return Err(IkError::OutOfReach { by_mm: (lateral - radius) * 1e3 });
        }
        let spread =
            if radius > 0.0 { (self.lateral_m / radius).clamp(-1.0, 1.0).acos() } else { 0.0 };
        let base = b.atan2(a);
        let mut found = IkSolutions { items: Vec::with_capacity(64), every: true };
        let mut branches: Vec<Joints> = Vec::with_capacity(8);
        let mut nearest_miss: Option<Miss> = None;
        let mut least_excess = f64::INFINITY;
        let axis6 = r_t * self.u6;
        for q1 in [wrap(base + spread), wrap(base - spread)] {
            let undo1 = Rotation3::from_axis_angle(&self.omega[0], -q1);
            let target6 = undo1 * axis6;
            let m = undo1 * r_t;
            let p_turned = self.o1 + undo1 * rel;
            // No q₅ turns axis 6 that far from n (only where axes 5 and 6 are not perpendicular).
            let Some(spread5) = self.q5_spread(&target6) else { continue };
            for q5 in [wrap(self.q5_phase + spread5), wrap(self.q5_phase - spread5)] {
                let r5 = Rotation3::from_axis_angle(&self.omega[4], q5);
                let theta = angle_about(&self.n, &(r5 * self.u6), &target6)
                    .or_else(|| angle_about(&self.n, &(r5 * self.probe), &(m * self.probe)))
                    .unwrap_or(0.0);
                let r_theta = Rotation3::from_axis_angle(&self.n, theta);
                let rest = (r_theta * r5).inverse() * m;
                let q6 =
                    angle_about(&self.omega[5], &self.probe, &(rest * self.probe)).unwrap_or(0.0);
                let p45 = p_turned - r_theta * self.wrist_offset;
                let v = p45 - self.o2;
                let w = Vector2::new(self.e.dot(&v), self.omega[0].dot(&v));
                let reach = w.norm();
                let (la, lb) = (self.la, self.lb);
                let cos = (reach * reach - la * la - lb * lb) / (2.0 * la * lb);
                if !(-1.0..=1.0).contains(&cos) {
                    let excess =
                        if cos > 1.0 { reach - (la + lb) } else { (la - lb).abs() - reach };
                    least_excess = least_excess.min(excess);
                    continue;
                }
                let acos = cos.acos();
                for phi3 in [acos - self.phi, -acos - self.phi] {
                    let (s3, c3) = phi3.sin_cos();
                    let l = &self.link_b;
                    let reached =
                        self.link_a + Vector2::new(c3 * l.x - s3 * l.y, s3 * l.x + c3 * l.y);
                    let psi2 = angle_2d(&w) - angle_2d(&reached);
                    let raw = Joints::from([
                        q1,
                        wrap(psi2),
                        wrap(self.sign3 * phi3),
                        wrap(self.sign4 * (theta - psi2 - phi3)),
                        q5,
                        wrap(q6),
                    ]);
                    let (branches, out) = (&mut branches, &mut found.items);
                    gather(&raw, &self.limits, branches, out, &mut nearest_miss);
                }
            }
        }
        if !found.items.is_empty() {
            return Ok(found);
        }
        match nearest_miss {
            Some((_, err)) => Err(err),
            None if least_excess.is_finite() => {
                Err(IkError::OutOfReach { by_mm: least_excess * 1e3 })
            }
            None => Err(IkError::Attitude),
        }
    }
}

impl OffsetWrist {
    /// The x of R cos x = n·a (R the amplitude of q₅'s equation, a the target's axis 6 with q₁
    /// undone), from the sine of a's angle to n (|n × a|) rather than from the arc cosine of the
    /// cosine: near the wrist singularity (a along n) the arc cosine loses half the digits, and
    /// q₅ would be 10⁻⁸ rad off.
    fn q5_spread(&self, a: &Vector3<f64>) -> Option<f64> {
        let (c, s) = (self.n.dot(a), self.n.cross(a).norm());
        let r = self.q5_amplitude;
        // R² − c² = R² − 1 + s² for a unit a; R is 1 when axis 6 is perpendicular to axis 5.
        let excess = r * r - 1.0;
        let excess = if excess.abs() < 1e-12 { 0.0 } else { excess };
        let sine_sq = excess + s * s;
        (sine_sq > -1e-9).then(|| sine_sq.max(0.0).sqrt().atan2(c))
    }
}

/// The distance of `point` from the line through `on` along the unit `u`.
fn off_line(point: &Point3<f64>, on: &Point3<f64>, u: &Vector3<f64>) -> f64 {
    let d = point - on;
    (d - u * u.dot(&d)).norm()
}

/// Where two lines meet (within [`MEET_TOLERANCE_M`]), unless they are parallel or pass apart.
fn meeting_point(
    o1: &Point3<f64>,
    u1: &Vector3<f64>,
    o2: &Point3<f64>,
    u2: &Vector3<f64>,
) -> Option<Point3<f64>> {
    let at = crate::robot::wrist::nearest_on_second(o1, u1, o2, u2)?;
    (off_line(&at, o1, u1) <= MEET_TOLERANCE_M).then_some(at)
}

#[cfg(test)]
mod tests {
    use nalgebra::Isometry3;

    use super::*;

    fn ur5e() -> ArmModel {
        crate::robot::test_arms::ur5e()
    }

    #[test]
    fn a_wrist_singular_pose_still_lands_on_its_target() {
        // q5 = 0: axis 6 parallel to axes 2, 3 and 4; θ and q6 share one turn, q6 taken as 0.
        let model = ur5e();
        let solver = OffsetWrist::new(&model).unwrap();
        let q = Joints::from([0.3, -1.0, 1.2, -0.7, 0.0, 0.4]);
        let target = model.world_from_ra(&q);
        let solutions = solver.solve(&target).unwrap();
        assert!(!solutions.as_slice().is_empty());
        for s in solutions.as_slice() {
            let at = model.world_from_ra(&s.q);
            assert!((at.translation.vector - target.translation.vector).norm() < 1e-9, "{s:?}");
            assert!(at.rotation.angle_to(&target.rotation) < 1e-9, "{s:?}");
        }
    }

    #[test]
    fn a_target_beyond_reach_is_named_by_its_distance() {
        let model = ur5e();
        let solver = OffsetWrist::new(&model).unwrap();
        let far = Isometry3::translation(2.0, 0.0, 0.3);
        match solver.solve(&far) {
            Err(IkError::OutOfReach { by_mm }) => assert!(by_mm > 500.0, "{by_mm}"),
            other => panic!("{other:?}"),
        }
        // On axis 1: inside the shoulder's offset cylinder, where no q1 puts P.
        match solver.solve(&Isometry3::translation(0.0, 0.0, 0.6)) {
            Err(IkError::OutOfReach { by_mm }) => assert!((by_mm - 133.3).abs() < 0.1, "{by_mm}"),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn a_spherical_wrist_is_not_taken_for_an_offset_one() {
        assert!(OffsetWrist::new(&ArmModel::rv80().unwrap()).is_none());
    }
}
