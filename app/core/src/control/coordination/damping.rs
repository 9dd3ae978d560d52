//! Damped least squares for the 3×3 blocks of the decoupled inversion (the whole inversion's two
//! 3×6 stages are damped by the same law, [`super::whole_inversion`]), with the damping switched
//! on progressively as the block's smallest singular value falls below a threshold (Nakamura &
//! Hanafusa's variable damping): exact solves away from singularity, bounded rates near it.

use nalgebra::{Matrix3, Vector3};

/// When and how much to damp one 3×3 block (or one stage of the whole inversion).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Damping {
    /// Below this smallest singular value the damping starts.
    pub threshold: f64,
    /// The damping factor λ reached at a singular value of zero.
    pub max_lambda: f64,
}

/// The smallest singular value of a 3×3 matrix: the square root of the smallest eigenvalue of
/// MᵀM, in closed form (the trigonometric solution of the symmetric cubic).
#[must_use]
pub fn smallest_singular_value(m: &Matrix3<f64>) -> f64 {
    let a = m.transpose() * m;
    let p1 = a[(0, 1)].powi(2) + a[(0, 2)].powi(2) + a[(1, 2)].powi(2);
    let q = a.trace() / 3.0;
    let p2 = (a[(0, 0)] - q).powi(2) + (a[(1, 1)] - q).powi(2) + (a[(2, 2)] - q).powi(2) + 2.0 * p1;
    let p = (p2 / 6.0).sqrt();
    if p < 1e-300 {
        return q.max(0.0).sqrt();
    }
    let b = (a - Matrix3::identity() * q) / p;
    let r = (b.determinant() / 2.0).clamp(-1.0, 1.0);
    let phi = r.acos() / 3.0;
    // Eigenvalues q + 2p·cos(φ + 2πk/3); the smallest is k = 1.
    let smallest = q + 2.0 * p * (phi + 2.0 * std::f64::consts::FRAC_PI_3).cos();
    smallest.max(0.0).sqrt()
}

/// Solves M·x = b, damped: x = (MᵀM + λ²I)⁻¹ Mᵀ b with λ² = λ²max·(1 − (σ/ε)²) when σ < ε.
/// Returns x and whether damping was applied.
#[must_use]
pub fn damped_solve(m: &Matrix3<f64>, b: &Vector3<f64>, damping: &Damping) -> (Vector3<f64>, bool) {
    let sigma = smallest_singular_value(m);
    if sigma >= damping.threshold
        && let Some(inv) = m.try_inverse()
    {
        return (inv * b, false);
    }
    let ratio = (sigma / damping.threshold).min(1.0);
    let lambda_sq = damping.max_lambda.powi(2) * (1.0 - ratio * ratio);
    let mt = m.transpose();
    let normal = mt * m + Matrix3::identity() * lambda_sq.max(1e-12);
    let x = normal.try_inverse().map_or_else(Vector3::zeros, |inv| inv * (mt * b));
    (x, true)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn closed_form_matches_the_svd() {
        let m = Matrix3::new(0.3, -1.2, 0.5, 0.9, 0.1, -0.4, 0.2, 0.7, 1.1);
        let svd = m.svd(false, false);
        let expected = svd.singular_values.min();
        assert_relative_eq!(smallest_singular_value(&m), expected, epsilon = 1e-9);
        let singular = Matrix3::new(1.0, 2.0, 3.0, 2.0, 4.0, 6.0, 0.0, 1.0, 1.0);
        assert!(smallest_singular_value(&singular) < 1e-6);
    }

    #[test]
    fn damped_solution_stays_bounded_at_a_singularity() {
        let singular = Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0);
        let damping = Damping { threshold: 0.1, max_lambda: 0.1 };
        let (x, damped) = damped_solve(&singular, &Vector3::new(1.0, 1.0, 1.0), &damping);
        assert!(damped);
        assert!(x.norm() < 2.0, "{x}");
        let (exact, damped) =
            damped_solve(&Matrix3::identity(), &Vector3::new(1.0, 2.0, 3.0), &damping);
        assert!(!damped);
        assert_relative_eq!(exact, Vector3::new(1.0, 2.0, 3.0));
    }
}
