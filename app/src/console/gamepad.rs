//! A real gamepad through `gilrs`: the first connected one is read each frame, its axes named as
//! the mapping names them ([`PadAxis`]). Where the platform gives no gamepad support (no udev,
//! a sandbox) the workstation runs without one and says why.

use gilrs::{Axis, Button};

use super::stick_inputs::PadAxis;

/// The gamepad reader.
pub struct Gamepad {
    gilrs: Option<gilrs::Gilrs>,
    status: String,
}

impl Gamepad {
    /// Opens the platform's gamepad support.
    #[must_use]
    pub fn new() -> Self {
        match gilrs::Gilrs::new() {
            Ok(gilrs) => Self { gilrs: Some(gilrs), status: "no gamepad connected".to_owned() },
            Err(e) => Self { gilrs: None, status: format!("no gamepad support: {e}") },
        }
    }

    /// What the reader has: the gamepad's name, or why there is none.
    #[must_use]
    pub fn status(&self) -> &str {
        &self.status
    }

    /// The axes of the first connected gamepad, or `None` without one.
    pub fn poll(&mut self) -> Option<Vec<(PadAxis, f64)>> {
        let gilrs = self.gilrs.as_mut()?;
        while gilrs.next_event().is_some() {}
        let Some((_, pad)) = gilrs.gamepads().find(|(_, g)| g.is_connected()) else {
            "no gamepad connected".clone_into(&mut self.status);
            return None;
        };
        self.status = format!("gamepad: {}", pad.name());
        let axis = |a| f64::from(pad.value(a));
        let button = |b| pad.button_data(b).map_or(0.0, |d| f64::from(d.value()));
        let pressed = |b| f64::from(u8::from(pad.is_pressed(b)));

        Some(vec![
            (PadAxis::LeftStickX, axis(Axis::LeftStickX)),
            (PadAxis::LeftStickY, axis(Axis::LeftStickY)),
            (PadAxis::RightStickX, axis(Axis::RightStickX)),
            (PadAxis::RightStickY, axis(Axis::RightStickY)),
            (PadAxis::LeftTrigger, button(Button::LeftTrigger2)),
            (PadAxis::RightTrigger, button(Button::RightTrigger2)),
            (PadAxis::DPadX, pressed(Button::DPadRight) - pressed(Button::DPadLeft)),
            (PadAxis::DPadY, pressed(Button::DPadUp) - pressed(Button::DPadDown)),
        ])
    }
}

impl Default for Gamepad {
    fn default() -> Self {
        Self::new()
    }
}
