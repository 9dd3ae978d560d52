//! The pointing (ORIENT): the direction of the end effector's Z set by its azimuth (about Z of R0)
//! and its elevation (about the horizontal axis across the present pointing direction, found
//! again at every tick), an OT point held in R0. Two degrees of freedom of the orientation group on one stick's x and y, or in mode A a
//! turn of both angles. Pointing straight up or down, azimuth and the turn about the pointing
//! direction are the same axis (the parameterisation's own singularity).

use nalgebra::{UnitQuaternion, Vector3};

use super::{Dof, StickInput, axis_dof, turned};

/// The azimuth and elevation axes (in R0) at an attitude.
#[must_use]
pub fn pointing_axes(attitude: &UnitQuaternion<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let z = attitude * Vector3::z();
    let vertical = Vector3::z();
    // Elevation turns the pointing direction up toward Z of R0: about z × Z0.
    let elevation = z.cross(&vertical);
    let elevation =
        if elevation.norm() > 1e-6 { elevation.normalize() } else { attitude * Vector3::x() };
    (vertical, elevation)
}

/// The two degrees of freedom: azimuth on the stick's x, about Z of R0; elevation on its y,
/// about the horizontal axis across the pointing direction as it stands at each tick (so that
/// after any turn of azimuth the elevation stick still raises and lowers the pointing direction).
#[must_use]
pub fn pointing_dofs(
    attitude: &UnitQuaternion<f64>,
    stick: usize,
    ranges: [Option<(f64, f64)>; 2],
) -> [Dof; 2] {
    let (azimuth, elevation) = pointing_axes(attitude);
    let elevation = Dof {
        follows_pointing: true,
        ..axis_dof(&elevation, StickInput { stick, axis: 1 }, ranges[1])
    };
    [axis_dof(&azimuth, StickInput { stick, axis: 0 }, ranges[0]), elevation]
}

/// Mode A: the attitude with its azimuth changed by `psi` and its elevation by `theta`, radians.
#[must_use]
pub fn repointed(attitude: &UnitQuaternion<f64>, psi: f64, theta: f64) -> UnitQuaternion<f64> {
    let (azimuth, elevation) = pointing_axes(attitude);
    turned(&turned(attitude, &elevation, theta), &azimuth, psi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn elevation_raises_the_pointing_direction() {
        let forward = UnitQuaternion::from_euler_angles(0.0, std::f64::consts::FRAC_PI_2, 0.0);
        let raised = repointed(&forward, 0.0, 0.3);
        assert!((raised * Vector3::z()).z > 0.29);
    }
}
