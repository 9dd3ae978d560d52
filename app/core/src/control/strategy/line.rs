//! The line (TRADRO): the active OT point translated along a direction frozen in R0 for the
//! command's life, through a point; the attitude held. In modes V and P a degree of freedom of the
//! position group (whose law pulls the point back onto the line); in mode A a straight
//! coincidence to a point of the line.

use nalgebra::{Point3, Vector3};

use super::{Dof, StickInput};

/// The point of the line through `origin` along the unit `direction` nearest to `p`.
#[must_use]
pub fn project_on_line(
    p: &Point3<f64>,
    origin: &Point3<f64>,
    direction: &Vector3<f64>,
) -> Point3<f64> {
    origin + direction * direction.dot(&(p - origin))
}

/// The line's degree of freedom on a stick axis; `range` (metres below and above the start) for
/// mode P, `None` for mode V.
#[must_use]
pub fn line_dof(direction: &Vector3<f64>, input: StickInput, range: Option<(f64, f64)>) -> Dof {
    Dof::fixed(direction, input, range)
}

/// Mode A: the target `distance` metres along the line from `start`.
#[must_use]
pub fn line_target(start: &Point3<f64>, direction: &Vector3<f64>, distance: f64) -> Point3<f64> {
    start + direction.normalize() * distance
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn projection_lands_on_the_line() {
        let p = project_on_line(&Point3::new(1.0, 2.0, 3.0), &Point3::origin(), &Vector3::x());
        assert_eq!(p, Point3::new(1.0, 0.0, 0.0));
    }
}
