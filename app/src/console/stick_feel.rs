//! The on-screen sticks resist as the arm nears the cell: for each axis of a stick that drives a
//! translation, the half of its travel that brings the nearest body toward what it is near is
//! shaded in proportion to the speed the velocity damper cuts (the knob then needs more
//! deflection for the same speed, which the damper already gives), and the knob turns from its
//! neutral colour to red as the distance shrinks.

use nalgebra::Vector3;

use super::cell_scene::nearness;
use super::workstation::Workstation;
use crate::interpreter::Group;

/// How a stick feels the cell.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StickFeel {
    /// For each axis: the shaded half's sign (+ or − deflection approaches) times the share of
    /// the speed cut, −1 to 1; 0 where the axis does not approach.
    pub resist: [f32; 3],
    /// How near the cell is, 0 (beyond the influence distance) to 1 (at the stop distance).
    pub nearness: f32,
}

impl Workstation {
    /// How stick `stick` feels the cell now.
    #[must_use]
    pub fn stick_feel(&self, stick: usize) -> StickFeel {
        let s = &self.snapshot;
        let Some(p) = s.nearest else { return StickFeel::default() };
        let margins =
            self.session.memory().margins.for_pair(crate::cell::proximity::is_own(p.body, p.other));
        let near = nearness(p.distance, &margins);
        let cut = super::convert::scalar((1.0 - s.cell_scale).clamp(0.0, 1.0));
        let toward: Vector3<f64> = -p.normal;
        let mut resist = [0.0f32; 3];
        let commands = self.session.coordinations().commands();
        for c in commands.iter().filter(|c| c.group == Group::Position) {
            for d in c.dofs.iter().filter(|d| d.input.stick == stick) {
                let direction = if d.tool_frame { s.rotation * d.direction } else { d.direction };
                let along = d.sign * direction.dot(&toward);
                if let Some(slot) = resist.get_mut(d.input.axis)
                    && along.abs() > 0.1
                {
                    *slot = if along > 0.0 { cut } else { -cut };
                }
            }
        }
        StickFeel { resist, nearness: near }
    }
}
