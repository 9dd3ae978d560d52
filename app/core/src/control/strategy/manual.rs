//! The manual mode (MANUEL): two three-axis sticks, translation and rotation along and about the
//! axes of R0 or of R_A (the latter following the end effector) — the assistance reduced to the
//! change of coordinates.

use nalgebra::Vector3;

use super::{Dof, DofMode, StickInput};

/// The three degrees of freedom of one stick: X, Y, Z of R0 (`in_tool` false) or of R_A.
#[must_use]
pub fn manual_dofs(stick: usize, in_tool: bool) -> [Dof; 3] {
    let axes = [Vector3::x(), Vector3::y(), Vector3::z()];
    std::array::from_fn(|i| Dof {
        direction: axes[i],
        tool_frame: in_tool,
        follows_pointing: false,
        input: StickInput { stick, axis: i },
        sign: 1.0,
        mode: DofMode::Velocity,
    })
}
