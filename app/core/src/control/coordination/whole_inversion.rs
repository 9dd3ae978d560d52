//! The inversion of an arm whose wrist is not spherical (a UR, any other chain): the 6×6 Jacobian
//! at the guided point A solved at once, damped as its smallest singular value falls (the same
//! variable damping as the paper's blocks). The angular rows are weighed by a length, so that the
//! singular values read in metres per radian as the arm block's do.

use nalgebra::{Matrix6, Point3, Vector3, Vector6};

use super::damping::Damping;
use crate::robot::{ArmPose, Joints};

/// The length (m) that weighs a turn against a displacement.
const TURN_LENGTH_M: f64 = 0.5;

/// Joint rates for the twist (`v_a` of point `a`, `omega`) at the pose, and whether they were
/// damped.
#[must_use]
pub fn whole_rates(
    pose: &ArmPose,
    a: &Point3<f64>,
    v_a: &Vector3<f64>,
    omega: &Vector3<f64>,
    damping: &Damping,
) -> (Joints, bool) {
    let mut j = pose.jacobian_at(a);
    for r in 3..6 {
        for c in 0..6 {
            j[(r, c)] *= TURN_LENGTH_M;
        }
    }
    let b = Vector6::new(
        v_a.x,
        v_a.y,
        v_a.z,
        omega.x * TURN_LENGTH_M,
        omega.y * TURN_LENGTH_M,
        omega.z * TURN_LENGTH_M,
    );
    // A non-finite Jacobian or twist (a fault upstream) gives rates that are not numbers, which the
    // controller latches as a fault: nalgebra's SVD does not end on NaNs, so none is tried.
    if !j.iter().chain(b.iter()).all(|v| v.is_finite()) {
        return (Joints::repeat(f64::NAN), true);
    }
    let Some(svd) = nalgebra::SVD::try_new(j, false, false, f64::EPSILON, 200) else {
        return (Joints::repeat(f64::NAN), true);
    };
    let sigma = svd.singular_values.min();
    if sigma >= damping.threshold
        && let Some(x) = j.lu().solve(&b)
    {
        return (x, false);
    }
    let ratio = (sigma / damping.threshold).clamp(0.0, 1.0);
    let lambda_sq = damping.max_lambda.powi(2) * (1.0 - ratio * ratio);
    let jt = j.transpose();
    let normal = jt * j + Matrix6::identity() * lambda_sq.max(1e-12);
    let x = normal.cholesky().map_or_else(Joints::zeros, |c| c.solve(&(jt * b)));
    (x, true)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::ArmModel;

    #[test]
    fn away_from_singularity_the_twist_is_given_exactly() {
        let model = ArmModel::rv80().unwrap();
        let pose = model.forward(&model.home);
        let a = pose.point_in_world(&model.gripper_centre_in_ra);
        let (v, w) = (Vector3::new(0.1, -0.05, 0.2), Vector3::new(0.0, 0.3, -0.1));
        let damping = Damping { threshold: 0.05, max_lambda: 0.05 };
        let (rates, damped) = whole_rates(&pose, &a, &v, &w, &damping);
        assert!(!damped);
        let twist = pose.jacobian_at(&a) * rates;
        assert!((twist - Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z)).norm() < 1e-9, "{twist}");
    }

    #[test]
    fn at_a_singularity_the_rates_stay_bounded() {
        let model = ArmModel::rv80().unwrap();
        // q5 = 0: axes 4 and 6 aligned.
        let pose = model.forward(&nalgebra::Vector6::zeros());
        let a = pose.point_in_world(&model.gripper_centre_in_ra);
        let damping = Damping { threshold: 0.05, max_lambda: 0.05 };
        let w = Vector3::new(1.0, 1.0, 1.0);
        let (rates, damped) = whole_rates(&pose, &a, &Vector3::zeros(), &w, &damping);
        assert!(damped);
        assert!(rates.iter().all(|r| r.is_finite()) && rates.amax() < 100.0, "{rates}");
    }

    #[test]
    fn a_twist_that_is_not_numbers_gives_rates_that_are_not_either() {
        let model = ArmModel::rv80().unwrap();
        let pose = model.forward(&model.home);
        let a = pose.point_in_world(&model.gripper_centre_in_ra);
        let damping = Damping { threshold: 0.05, max_lambda: 0.05 };
        let v = Vector3::new(f64::NAN, 0.0, 0.0);
        let (rates, _) = whole_rates(&pose, &a, &v, &Vector3::zeros(), &damping);
        assert!(rates.iter().all(|r| r.is_nan()), "{rates}");
    }
}
