//! The two angle systems of the trihedra (SPEC §3). System 1, the aeronautical angles ψ θ φ:
//! R = Rz(ψ)·Ry(θ)·Rx(φ), singular at |θ| = 90°. System 2, α β γ with its singularity in
//! quadrature: R = Rz(α)·Rx(β)·Ry(γ), singular at |β| = 90°, shown beside system 1 when
//! |θ| > 60°. Angles are radians here; the interfaces show degrees.

use nalgebra::{Rotation3, UnitQuaternion, Vector3};

/// |θ| above which system 2 is shown as well, radians (60°).
pub const SECOND_SYSTEM_THRESHOLD_RAD: f64 = std::f64::consts::FRAC_PI_3;

/// Angles of system 1, (ψ, θ, φ), radians.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Angles1 {
    /// ψ, about Z (yaw).
    pub psi: f64,
    /// θ, about Y (pitch).
    pub theta: f64,
    /// φ, about X (roll).
    pub phi: f64,
}

/// Angles of system 2, (α, β, γ), radians.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Angles2 {
    /// α, about Z.
    pub alpha: f64,
    /// β, about X.
    pub beta: f64,
    /// γ, about Y.
    pub gamma: f64,
}

fn rot(axis: nalgebra::Unit<Vector3<f64>>, angle: f64) -> Rotation3<f64> {
    Rotation3::from_axis_angle(&axis, angle)
}

impl Angles1 {
    /// The rotation Rz(ψ)·Ry(θ)·Rx(φ).
    #[must_use]
    pub fn to_rotation(self) -> UnitQuaternion<f64> {
        let r = rot(Vector3::z_axis(), self.psi)
            * rot(Vector3::y_axis(), self.theta)
            * rot(Vector3::x_axis(), self.phi);
        UnitQuaternion::from_rotation_matrix(&r)
    }

    /// The angles of a rotation; at |θ| = 90° ψ and φ are not apart, and φ is reported as 0.
    #[must_use]
    pub fn from_rotation(q: &UnitQuaternion<f64>) -> Self {
        let m = q.to_rotation_matrix().into_inner();
        let theta = (-m[(2, 0)]).clamp(-1.0, 1.0).asin();
        if m[(2, 0)].abs() > 1.0 - 1e-12 {
            // Gimbal lock: only ψ − φ·sign(θ) is defined; put it all in ψ.
            let psi = (-m[(0, 1)]).atan2(m[(1, 1)]);
            return Self { psi, theta, phi: 0.0 };
        }
        Self { psi: m[(1, 0)].atan2(m[(0, 0)]), theta, phi: m[(2, 1)].atan2(m[(2, 2)]) }
    }

    /// Whether system 2 should be shown beside system 1.
    #[must_use]
    pub fn needs_second_system(self) -> bool {
        self.theta.abs() > SECOND_SYSTEM_THRESHOLD_RAD
    }
}

impl Angles2 {
    /// The rotation Rz(α)·Rx(β)·Ry(γ).
    #[must_use]
    pub fn to_rotation(self) -> UnitQuaternion<f64> {
        let r = rot(Vector3::z_axis(), self.alpha)
            * rot(Vector3::x_axis(), self.beta)
            * rot(Vector3::y_axis(), self.gamma);
        UnitQuaternion::from_rotation_matrix(&r)
    }

    /// The angles of a rotation; at |β| = 90° γ is reported as 0.
    #[must_use]
    pub fn from_rotation(q: &UnitQuaternion<f64>) -> Self {
        let m = q.to_rotation_matrix().into_inner();
        let beta = m[(2, 1)].clamp(-1.0, 1.0).asin();
        if m[(2, 1)].abs() > 1.0 - 1e-12 {
            let alpha = m[(1, 0)].atan2(m[(0, 0)]);
            return Self { alpha, beta, gamma: 0.0 };
        }
        Self { alpha: (-m[(0, 1)]).atan2(m[(1, 1)]), beta, gamma: (-m[(2, 0)]).atan2(m[(2, 2)]) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn both_systems_round_trip_away_from_their_singularities() {
        for (a, b, c) in [(0.3, -0.5, 2.0), (-2.9, 1.2, -0.1), (1.0, -1.5, 3.0)] {
            let r = Angles1 { psi: a, theta: b, phi: c }.to_rotation();
            let back = Angles1::from_rotation(&r);
            assert_relative_eq!(back.to_rotation(), r, epsilon = 1e-12);
            let r2 = Angles2 { alpha: a, beta: b, gamma: c }.to_rotation();
            assert_relative_eq!(Angles2::from_rotation(&r2).to_rotation(), r2, epsilon = 1e-12);
        }
    }

    #[test]
    fn system_1_at_gimbal_lock_keeps_the_rotation() {
        let r = Angles1 { psi: 0.4, theta: std::f64::consts::FRAC_PI_2, phi: -0.3 }.to_rotation();
        let back = Angles1::from_rotation(&r);
        assert_relative_eq!(back.to_rotation(), r, epsilon = 1e-9);
        let second = Angles2::from_rotation(&r);
        assert!(second.beta.abs() < 1.0, "system 2 is regular there: {second:?}");
        assert_relative_eq!(second.to_rotation(), r, epsilon = 1e-12);
    }

    #[test]
    fn tool_down_is_phi_180() {
        let down = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(
            nalgebra::Matrix3::new(1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, -1.0),
        ));
        let a = Angles1::from_rotation(&down);
        assert_relative_eq!(a.psi, 0.0, epsilon = 1e-12);
        assert_relative_eq!(a.theta, 0.0, epsilon = 1e-12);
        assert_relative_eq!(a.phi.abs(), std::f64::consts::PI, epsilon = 1e-12);
    }
}
