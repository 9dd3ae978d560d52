//! A real gamepad through `gilrs`: the first connected one is read, its axes named as the
//! mapping names them ([`PadAxis`]). Its STOP button ([`STOP_BUTTON`], B on an Xbox pad, circle
//! on a PlayStation one) is read from the press events, so that a press shorter than a frame is
//! not missed. On the desktop a thread of its own reads the gamepad every 2 ms and gives its STOP
//! to the controller's port at once, through the port's own STOP that any thread may give
//! (`gamepad/thread`): a minimised window, or a frame held up by a long computation, delays
//! nothing. In the browser (no threads) the page reads it once a frame (`gamepad/frame`). Where
//! the platform gives no gamepad support (no udev, a sandbox) the workstation runs without one
//! and says why.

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

/// The STOP presses among `gilrs`' events since the last look.
fn stop_presses(gilrs: &mut gilrs::Gilrs) -> u64 {
    let mut presses = 0;
    while let Some(event) = gilrs.next_event() {
        presses += u64::from(is_stop(pressed(&event.event)));
    }
    presses
}

/// The first connected gamepad's name and axes, or why there is none.
fn read_axes(gilrs: &gilrs::Gilrs) -> (String, Option<Vec<(PadAxis, f64)>>) {
    let Some((_, pad)) = gilrs.gamepads().find(|(_, g)| g.is_connected()) else {
        return ("no gamepad connected".to_owned(), None);
    };
    let axis = |a| f64::from(pad.value(a));
    let button = |b| pad.button_data(b).map_or(0.0, |d| f64::from(d.value()));
    let pressed = |b| f64::from(u8::from(pad.is_pressed(b)));
    let axes = vec![
        (PadAxis::LeftStickX, axis(Axis::LeftStickX)),
        (PadAxis::LeftStickY, axis(Axis::LeftStickY)),
        (PadAxis::RightStickX, axis(Axis::RightStickX)),
        (PadAxis::RightStickY, axis(Axis::RightStickY)),
        (PadAxis::LeftTrigger, button(Button::LeftTrigger2)),
        (PadAxis::RightTrigger, button(Button::RightTrigger2)),
        (PadAxis::DPadX, pressed(Button::DPadRight) - pressed(Button::DPadLeft)),
        (PadAxis::DPadY, pressed(Button::DPadUp) - pressed(Button::DPadDown)),
    ];
    (format!("gamepad: {}", pad.name()), Some(axes))
}

#[cfg(target_arch = "wasm32")]
mod frame;
#[cfg(not(target_arch = "wasm32"))]
mod thread;
#[cfg(target_arch = "wasm32")]
pub use frame::Gamepad;
#[cfg(not(target_arch = "wasm32"))]
pub use thread::Gamepad;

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
