//! The geometric Jacobian: joint rates to the twist (V_A, Ω) of a point A of the end effector,
//! both in R0. Column i is (eᵢ × IᵢA ; eᵢ), with Iᵢ a point of axis i.

use nalgebra::{Matrix6, Point3};

use super::ArmPose;

impl ArmPose {
    /// The 6×6 Jacobian at the point `a` (in R0): rows 0..3 the linear velocity of A, rows 3..6
    /// the angular velocity, both in R0.
    #[must_use]
    #[inline]
    pub fn jacobian_at(&self, a: &Point3<f64>) -> Matrix6<f64> {
        let mut j = Matrix6::zeros();
        for i in 0..6 {
            let e = self.axes[i];
            let lever = a - self.joint_origin(i);
            j.fixed_view_mut::<3, 1>(0, i).copy_from(&e.cross(&lever));
            j.fixed_view_mut::<3, 1>(3, i).copy_from(&e);
        }
        j
    }
}
