//! The Paden–Kahan subproblems on rotations about axes through one point, as used by the
//! closed-form wrist solution (Murray, Li & Sastry, *A Mathematical Introduction to Robotic
//! Manipulation*, §3.3).

use nalgebra::Vector3;

/// Below this |ω₁ × ω₂| two axes count as parallel, and below this length a vector's projection
/// on a plane counts as zero.
const DEGENERATE: f64 = 1e-12;

/// Subproblem 1: the angle θ that turns `u` onto `v` about the unit axis `w`, or `None` when `u`
/// lies on the axis (any angle will do).
pub fn angle_about(w: &Vector3<f64>, u: &Vector3<f64>, v: &Vector3<f64>) -> Option<f64> {
    let u_perp = u - w * w.dot(u);
    let v_perp = v - w * w.dot(v);
    if u_perp.norm_squared() < DEGENERATE || v_perp.norm_squared() < DEGENERATE {
        return None;
    }
    Some(w.dot(&u_perp.cross(&v_perp)).atan2(u_perp.dot(&v_perp)))
}

/// Subproblem 2: the pairs (θ₁, θ₂) with Rot(w₁, θ₁)·Rot(w₂, θ₂)·p = q, for unit axes w₁, w₂ not
/// parallel and |p| = |q|: zero, one (tangent case) or two pairs; when p lies on w₂, θ₂ is free
/// and reported as 0. Prepared for fixed axes and a fixed `p`, the parts that depend on them
/// alone computed once (the tests check it against the plain formula, bit for bit).
#[derive(Debug, Clone, Copy)]
pub struct TwoAngles {
    w1: Vector3<f64>,
    w2: Vector3<f64>,
    c12: f64,
    cross: Vector3<f64>,
    cross_sq: f64,
    denom: f64,
    w2_p: f64,
    p_sq: f64,
    /// p's part off w₂, and whether it counts as zero.
    p_perp: Vector3<f64>,
    p_on_w2: bool,
}

impl TwoAngles {
    /// Prepares subproblem 2 for the axes `w1`, `w2` and the vector `p`.
    #[must_use]
    pub fn new(w1: &Vector3<f64>, w2: &Vector3<f64>, p: &Vector3<f64>) -> Self {
        let c12 = w1.dot(w2);
        let cross = w1.cross(w2);
        let p_perp = p - w2 * w2.dot(p);
        Self {
            w1: *w1,
            w2: *w2,
            c12,
            cross,
            cross_sq: cross.norm_squared(),
            denom: c12 * c12 - 1.0,
            w2_p: w2.dot(p),
            p_sq: p.norm_squared(),
            p_perp,
            p_on_w2: p_perp.norm_squared() < DEGENERATE,
        }
    }

    /// The pairs (θ₁, θ₂) with Rot(w₁, θ₁)·Rot(w₂, θ₂)·p = q.
    #[must_use]
    pub fn solve(&self, q: &Vector3<f64>) -> ([(f64, f64); 2], usize) {
        let mut out = [(0.0, 0.0); 2];
        if self.cross_sq < DEGENERATE {
            return (out, 0);
        }
        let (w1, w2, c12) = (&self.w1, &self.w2, self.c12);
        let w1_q = w1.dot(q);
        let alpha = (c12 * self.w2_p - w1_q) / self.denom;
        let beta = (c12 * w1_q - self.w2_p) / self.denom;
        let gamma_sq =
            (self.p_sq - alpha * alpha - beta * beta - 2.0 * alpha * beta * c12) / self.cross_sq;
        let (gammas, n) = if gamma_sq < -1e-9 {
            return (out, 0);
        } else if gamma_sq <= 1e-12 {
            ([0.0, 0.0], 1)
        } else {
            let g = gamma_sq.sqrt();
            ([g, -g], 2)
        };
        let q_perp = q - w1 * w1_q;
        let q_small = q_perp.norm_squared() < DEGENERATE;
        for (k, &gamma) in gammas[..n].iter().enumerate() {
            let c = alpha * w1 + beta * w2 + gamma * self.cross;
            let c_perp2 = c - w2 * w2.dot(&c);
            let t2 = if self.p_on_w2 || c_perp2.norm_squared() < DEGENERATE {
                None
            } else {
                Some((w2.dot(&self.p_perp.cross(&c_perp2)), self.p_perp.dot(&c_perp2)))
            };
            let c_perp1 = c - w1 * w1.dot(&c);
            let t1 = if q_small || c_perp1.norm_squared() < DEGENERATE {
                None
            } else {
                Some((w1.dot(&c_perp1.cross(&q_perp)), c_perp1.dot(&q_perp)))
            };
            out[k] = (t1.map_or(0.0, |(y, x)| y.atan2(x)), t2.map_or(0.0, |(y, x)| y.atan2(x)));
        }
        (out, n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use nalgebra::{Rotation3, Unit};

    /// Subproblem 2: the pairs (θ₁, θ₂) with Rot(w₁, θ₁)·Rot(w₂, θ₂)·p = q, for unit axes w₁, w₂ not
    /// parallel and |p| = |q|. Returns zero, one (tangent case) or two pairs; when p lies on w₂, θ₂ is
    /// free and reported as 0: the plain formula, which [`TwoAngles`] must reproduce.
    fn two_angles(
        w1: &Vector3<f64>,
        w2: &Vector3<f64>,
        p: &Vector3<f64>,
        q: &Vector3<f64>,
    ) -> ([(f64, f64); 2], usize) {
        let mut out = [(0.0, 0.0); 2];
        let c12 = w1.dot(w2);
        let cross = w1.cross(w2);
        let denom = c12 * c12 - 1.0;
        if cross.norm_squared() < DEGENERATE {
            return (out, 0);
        }
        let alpha = (c12 * w2.dot(p) - w1.dot(q)) / denom;
        let beta = (c12 * w1.dot(q) - w2.dot(p)) / denom;
        let gamma_sq = (p.norm_squared() - alpha * alpha - beta * beta - 2.0 * alpha * beta * c12)
            / cross.norm_squared();
        // A slightly negative γ² is rounding at the tangent case.
        let (gammas, n) = if gamma_sq < -1e-9 {
            return (out, 0);
        } else if gamma_sq <= 1e-12 {
            ([0.0, 0.0], 1)
        } else {
            let g = gamma_sq.sqrt();
            ([g, -g], 2)
        };
        let mut count = 0;
        for &gamma in &gammas[..n] {
            let c = alpha * w1 + beta * w2 + gamma * cross;
            let theta2 = angle_about(w2, p, &c).unwrap_or(0.0);
            let theta1 = angle_about(w1, &c, q).unwrap_or(0.0);
            out[count] = (theta1, theta2);
            count += 1;
        }
        (out, count)
    }

    #[test]
    fn angle_about_recovers_a_rotation() {
        let w = Unit::new_normalize(Vector3::new(0.2, -0.4, 1.0));
        let u = Vector3::new(1.0, 0.3, -0.2);
        let v = Rotation3::from_axis_angle(&w, 1.234) * u;
        assert_relative_eq!(angle_about(&w, &u, &v).unwrap(), 1.234, epsilon = 1e-12);
    }

    #[test]
    fn the_prepared_subproblem_gives_what_the_plain_one_gives_bit_for_bit() {
        let w1 = Unit::new_normalize(Vector3::new(0.1, -0.2, 1.0)).into_inner();
        let w2 = Unit::new_normalize(Vector3::new(0.0, 1.0, 0.3)).into_inner();
        let p = Vector3::new(0.3, 0.1, 0.9).normalize();
        let prepared = TwoAngles::new(&w1, &w2, &p);
        for k in 0..200 {
            let (a, b) = (f64::from(k) * 0.137 - 3.0, f64::from(k) * 0.071 - 2.0);
            let q = Rotation3::from_axis_angle(&Unit::new_unchecked(w1), a)
                * Rotation3::from_axis_angle(&Unit::new_unchecked(w2), b)
                * p;
            assert_eq!(prepared.solve(&q), two_angles(&w1, &w2, &p, &q));
        }
        // p on w₂ (θ₂ free) and q off the reachable cone.
        let on = TwoAngles::new(&w1, &w2, &w2);
        assert_eq!(on.solve(&w1), two_angles(&w1, &w2, &w2, &w1));
        assert_eq!(prepared.solve(&(-w1)), two_angles(&w1, &w2, &p, &(-w1)));
    }

    #[test]
    fn two_angles_solves_both_branches() {
        let w1 = Vector3::z_axis();
        let w2 = Vector3::y_axis();
        let p = Vector3::new(0.3, 0.1, 0.9).normalize();
        let q = Rotation3::from_axis_angle(&w1, 0.7) * Rotation3::from_axis_angle(&w2, -0.4) * p;
        let (sols, n) = two_angles(&w1, &w2, &p, &q);
        assert_eq!(n, 2);
        for (t1, t2) in &sols[..n] {
            let back =
                Rotation3::from_axis_angle(&w1, *t1) * Rotation3::from_axis_angle(&w2, *t2) * p;
            assert_relative_eq!(back, q, epsilon = 1e-12);
        }
    }
}
