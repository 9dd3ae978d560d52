//! A real gamepad through `gilrs`: the first connected one is read each frame, its axes named as
//! the mapping names them ([`PadAxis`]). Its STOP button ([`STOP_BUTTON`], B on an Xbox pad,
//! circle on a PlayStation one) is read from the press events, so that a press shorter than a
//! frame is not missed. Where the platform gives no gamepad support (no udev, a sandbox) the
//! workstation runs without one and says why.

use gilrs::{Axis, Button, EventType};

/// The gamepad's STOP button: the right face button (B, circle), the usual "cancel".
pub const STOP_BUTTON: Button = Button::East;

/// The button a gamepad event presses, if it is a press.
fn pressed(event: &EventType) -> Option<Button> {
    match event {
        EventType::ButtonPressed(b, _) => Some(*b),
        _ => None,
    }
}

/// Whether a press of `button` is a STOP.
#[must_use]
pub fn is_stop(button: Option<Button>) -> bool {
    button == Some(STOP_BUTTON)
}

use super::stick_inputs::PadAxis;

/// The gamepad reader.
pub struct Gamepad {
    gilrs: Option<gilrs::Gilrs>,
    status: String,
    /// A press of the STOP button not yet taken.
    stop: bool,
    /// The rumble's effects on the gamepad in use, when it has force feedback.
    #[cfg(not(target_arch = "wasm32"))]
    motors: Option<super::rumble::Motors>,
    /// When the page last played a rumble.
    #[cfg(target_arch = "wasm32")]
    played: Option<web_time::Instant>,
}

impl Gamepad {
    /// Opens the platform's gamepad support.
    #[must_use]
    pub fn new() -> Self {
        match gilrs::Gilrs::new() {
            Ok(gilrs) => Self::with(Some(gilrs), "no gamepad connected".to_owned()),
            Err(e) => Self::with(None, format!("no gamepad support: {e}")),
        }
    }

    fn with(gilrs: Option<gilrs::Gilrs>, status: String) -> Self {
        Self {
            gilrs,
            status,
            stop: false,
            #[cfg(not(target_arch = "wasm32"))]
            motors: None,
            #[cfg(target_arch = "wasm32")]
            played: None,
        }
    }

    /// Lets the operator feel the cell: the rumble's `strength` (0 to 1), and the stop's pulse.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn feel(&mut self, strength: f32, pulse: bool) {
        let Some(gilrs) = self.gilrs.as_mut() else { return };
        let pad = gilrs.gamepads().find(|(_, g)| g.is_connected()).map(|(id, _)| id);
        if pad != self.motors.as_ref().map(super::rumble::Motors::pad) {
            self.motors = pad.and_then(|id| super::rumble::Motors::new(gilrs, id));
        }
        if let Some(motors) = &self.motors {
            motors.update(strength, pulse);
        }
    }

    /// Lets the operator feel the cell: in the browser, the page plays it (every 40 ms at most).
    #[cfg(target_arch = "wasm32")]
    pub fn feel(&mut self, strength: f32, pulse: bool) {
        let now = web_time::Instant::now();
        let due = self.played.is_none_or(|t| now.duration_since(t).as_millis() >= 40);
        if pulse || (due && strength > 0.0) {
            self.played = Some(now);
            super::rumble::play_in_page(strength, pulse);
        }
    }

    /// What the reader has: the gamepad's name, or why there is none.
    #[must_use]
    pub fn status(&self) -> &str {
        &self.status
    }

    /// Whether the STOP button was pressed since the last call (on any gamepad).
    pub fn take_stop(&mut self) -> bool {
        self.read_events();
        std::mem::take(&mut self.stop)
    }

    fn read_events(&mut self) {
        let Some(gilrs) = self.gilrs.as_mut() else { return };
        while let Some(event) = gilrs.next_event() {
            self.stop |= is_stop(pressed(&event.event));
        }
    }

    /// The axes of the first connected gamepad, or `None` without one.
    pub fn poll(&mut self) -> Option<Vec<(PadAxis, f64)>> {
        self.read_events();
        let gilrs = self.gilrs.as_mut()?;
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_a_press_of_the_stop_button_is_a_stop() {
        assert!(is_stop(Some(Button::East)));
        assert!(!is_stop(Some(Button::South)));
        assert!(!is_stop(None));
    }
}
