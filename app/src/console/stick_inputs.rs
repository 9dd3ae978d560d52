//! Where the console's sticks come from: the on-screen sticks dragged with the mouse, the keyboard
//! (W A S D Q E for stick 1, I J K L U O for stick 2), and a gamepad whose axes are mapped onto
//! the sticks by a mapping the operator edits and that is saved with the layout. The three are
//! added and clamped to −1…1 per axis; what each stick drives is read from the coordinations in
//! force.

use crate::control::sticks::STICKS;
use crate::interpreter::CoordinationSet;

/// A gamepad axis, as the mapping names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum PadAxis {
    /// The left stick, left–right.
    LeftStickX,
    /// The left stick, down–up.
    LeftStickY,
    /// The right stick, left–right.
    RightStickX,
    /// The right stick, down–up.
    RightStickY,
    /// The left trigger, 0…1.
    LeftTrigger,
    /// The right trigger, 0…1.
    RightTrigger,
    /// The cross, left–right (−1, 0, 1).
    DPadX,
    /// The cross, down–up.
    DPadY,
}

impl PadAxis {
    /// Every axis, in the mapping editor's order.
    pub const ALL: [Self; 8] = [
        Self::LeftStickX,
        Self::LeftStickY,
        Self::RightStickX,
        Self::RightStickY,
        Self::LeftTrigger,
        Self::RightTrigger,
        Self::DPadX,
        Self::DPadY,
    ];

    /// Its name in the editor.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::LeftStickX => "left stick x",
            Self::LeftStickY => "left stick y",
            Self::RightStickX => "right stick x",
            Self::RightStickY => "right stick y",
            Self::LeftTrigger => "left trigger",
            Self::RightTrigger => "right trigger",
            Self::DPadX => "cross x",
            Self::DPadY => "cross y",
        }
    }
}

/// Where one gamepad axis goes.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AxisBinding {
    /// The gamepad's axis.
    pub pad: PadAxis,
    /// The stick, 0-based, or `None` for unused.
    pub stick: Option<usize>,
    /// The stick's axis: 0 = x, 1 = y, 2 = z.
    pub axis: usize,
    /// Reversed.
    pub invert: bool,
}

/// The gamepad mapping.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PadMapping {
    /// One binding per gamepad axis.
    pub bindings: Vec<AxisBinding>,
    /// Deflections below this read 0; the rest is rescaled to 0…1.
    pub dead_zone: f64,
}

impl Default for PadMapping {
    /// Left stick → stick 1 x y, triggers → stick 1 z (right up, left down), right stick →
    /// stick 2 x y, cross → stick 3 x y.
    fn default() -> Self {
        let b = |pad, stick, axis, invert| AxisBinding { pad, stick: Some(stick), axis, invert };
        Self {
            bindings: vec![
                b(PadAxis::LeftStickX, 0, 0, false),
                b(PadAxis::LeftStickY, 0, 1, false),
                b(PadAxis::RightTrigger, 0, 2, false),
                b(PadAxis::LeftTrigger, 0, 2, true),
                b(PadAxis::RightStickX, 1, 0, false),
                b(PadAxis::RightStickY, 1, 1, false),
                b(PadAxis::DPadX, 2, 0, false),
                b(PadAxis::DPadY, 2, 1, false),
            ],
            dead_zone: 0.08,
        }
    }
}

/// Every stick's three axes.
pub type StickAxes = [[f64; 3]; STICKS];

impl PadMapping {
    /// The sticks' deflections for the gamepad's axis values.
    #[must_use]
    pub fn apply(&self, values: &[(PadAxis, f64)]) -> StickAxes {
        let mut out = [[0.0; 3]; STICKS];
        for b in &self.bindings {
            let Some(stick) = b.stick.filter(|s| *s < STICKS) else { continue };
            let Some(&(_, raw)) = values.iter().find(|(a, _)| *a == b.pad) else { continue };
            if !raw.is_finite() || b.axis > 2 {
                continue;
            }
            let live = (raw.abs() - self.dead_zone).max(0.0) / (1.0 - self.dead_zone).max(1e-6);
            let v = live.min(1.0) * raw.signum() * if b.invert { -1.0 } else { 1.0 };
            out[stick][b.axis] += v;
        }
        clamp(out)
    }
}

fn clamp(mut axes: StickAxes) -> StickAxes {
    for v in axes.iter_mut().flatten() {
        *v = v.clamp(-1.0, 1.0);
    }
    axes
}

/// The keys of sticks 1 and 2: (negative, positive) per axis.
pub const KEYS: [[(egui::Key, egui::Key); 3]; 2] = [
    [(egui::Key::A, egui::Key::D), (egui::Key::S, egui::Key::W), (egui::Key::Q, egui::Key::E)],
    [(egui::Key::J, egui::Key::L), (egui::Key::K, egui::Key::I), (egui::Key::U, egui::Key::O)],
];

/// The sticks' deflections from the keys held.
#[must_use]
pub fn from_keys(held: impl Fn(egui::Key) -> bool) -> StickAxes {
    let mut out = [[0.0; 3]; STICKS];
    for (stick, axes) in KEYS.iter().enumerate() {
        for (axis, (minus, plus)) in axes.iter().enumerate() {
            out[stick][axis] = f64::from(u8::from(held(*plus))) - f64::from(u8::from(held(*minus)));
        }
    }
    out
}

/// The sum of the sources, clamped.
#[must_use]
pub fn combine(sources: &[StickAxes]) -> StickAxes {
    let mut out = [[0.0; 3]; STICKS];
    for s in sources {
        for (o, v) in out.iter_mut().flatten().zip(s.iter().flatten()) {
            *o += v;
        }
    }
    clamp(out)
}

/// What a stick drives: for each of its axes, the label of the coordination reading it.
#[must_use]
pub fn assignments(set: &CoordinationSet, stick: usize) -> [Option<String>; 3] {
    let mut out: [Option<String>; 3] = Default::default();
    for c in set.commands() {
        for d in c.dofs.iter().filter(|d| d.input.stick == stick) {
            if let Some(slot) = out.get_mut(d.input.axis) {
                let name = c.label.split(" on stick").next().unwrap_or(&c.label);
                *slot = Some(name.to_owned());
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_mapping_puts_the_left_stick_and_triggers_on_stick_1() {
        let m = PadMapping::default();
        let out = m.apply(&[
            (PadAxis::LeftStickX, 1.0),
            (PadAxis::LeftStickY, -0.5),
            (PadAxis::LeftTrigger, 0.6),
            (PadAxis::RightStickY, 0.04),
        ]);
        assert!((out[0][0] - 1.0).abs() < 1e-12);
        let half = (0.5 - 0.08) / 0.92;
        assert!((out[0][1] + half).abs() < 1e-12, "{}", out[0][1]);
        assert!(out[0][2] < -0.5, "the left trigger drives z down: {}", out[0][2]);
        assert!(out[1][1].abs() < 1e-12, "inside the dead zone");
    }

    #[test]
    fn an_edited_mapping_moves_an_axis_to_another_stick_and_survives_json() {
        let mut m = PadMapping::default();
        m.bindings[0] =
            AxisBinding { pad: PadAxis::LeftStickX, stick: Some(3), axis: 2, invert: true };
        let back: PadMapping = serde_json::from_str(&serde_json::to_string(&m).unwrap()).unwrap();
        assert_eq!(back, m);
        let out = back.apply(&[(PadAxis::LeftStickX, 1.0)]);
        assert!((out[3][2] + 1.0).abs() < 1e-12);
        assert!(out[0][0].abs() < 1e-12);
    }

    #[test]
    fn keys_and_sources_add_and_clamp() {
        let keys = from_keys(|k| k == egui::Key::W || k == egui::Key::L);
        assert!((keys[0][1] - 1.0).abs() < 1e-12 && (keys[1][0] - 1.0).abs() < 1e-12);
        let mut drag = [[0.0; 3]; STICKS];
        drag[0][1] = 0.7;
        let sum = combine(&[keys, drag]);
        assert!((sum[0][1] - 1.0).abs() < 1e-12, "clamped");
    }
}
