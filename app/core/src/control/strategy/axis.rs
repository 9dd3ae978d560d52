//! The axis (ROTAXE): the end effector turned about an axis through an OT point whose absolute
//! position is frozen for the command's life. In modes V and P a degree of freedom of the
//! orientation group (the centre held still when nothing translates); in mode A a coincidence of
//! the centre with itself at the turned attitude.

use nalgebra::{Unit, UnitQuaternion, Vector3};

use super::{Dof, StickInput};

/// The axis's degree of freedom on a stick axis; `range` (radians below and above the start) for
/// mode P, `None` for mode V.
#[must_use]
pub fn axis_dof(axis: &Vector3<f64>, input: StickInput, range: Option<(f64, f64)>) -> Dof {
    Dof::fixed(axis, input, range)
}

/// Mode A: the attitude `attitude` turned by `angle` radians about `axis` (in R0).
#[must_use]
pub fn turned(
    attitude: &UnitQuaternion<f64>,
    axis: &Vector3<f64>,
    angle: f64,
) -> UnitQuaternion<f64> {
    UnitQuaternion::from_axis_angle(&Unit::new_normalize(*axis), angle) * attitude
}
