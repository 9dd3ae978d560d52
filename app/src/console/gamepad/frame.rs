//! The gamepad in the browser, read once a frame (the page has no threads; a hidden tab draws no
//! frames, and the controller releases the sticks 200 ms after their last sample).

use super::super::stick_inputs::PadAxis;
use super::{read_axes, stop_presses};

/// The gamepad reader.
pub struct Gamepad {
    gilrs: Option<gilrs::Gilrs>,
    status: String,
    /// A press of the STOP button not yet taken.
    stop: bool,
    /// When the page last played a rumble.
    played: Option<web_time::Instant>,
}

impl Gamepad {
    /// Opens the platform's gamepad support.
    #[must_use]
    pub fn new() -> Self {
        let (gilrs, status) = match gilrs::Gilrs::new() {
            Ok(gilrs) => (Some(gilrs), "no gamepad connected".to_owned()),
            Err(e) => (None, format!("no gamepad support: {e}")),
        };
        Self { gilrs, status, stop: false, played: None }
    }

    /// In the browser the page's own STOP is the one a press gives, once a frame.
    pub fn set_stop_signal(
        &mut self,
        _signal: Option<std::sync::Arc<dyn crate::control::runtime::StopSignal>>,
    ) {
    }

    /// Lets the operator feel the cell: in the browser, the page plays it (every 40 ms at most).
    pub fn feel(&mut self, strength: f32, pulse: bool) {
        let now = web_time::Instant::now();
        let due = self.played.is_none_or(|t| now.duration_since(t).as_millis() >= 40);
        if pulse || (due && strength > 0.0) {
            self.played = Some(now);
            super::super::rumble::play_in_page(strength, pulse);
        }
    }

    /// What the reader has: the gamepad's name, or why there is none.
    #[must_use]
    pub fn status(&self) -> &str {
        &self.status
    }

    /// Whether the STOP button was pressed since the last call (on any gamepad).
    pub fn take_stop(&mut self) -> bool {
        if let Some(gilrs) = self.gilrs.as_mut() {
            self.stop |= stop_presses(gilrs) > 0;
        }
        std::mem::take(&mut self.stop)
    }

    /// The axes of the first connected gamepad, or `None` without one.
    pub fn poll(&mut self) -> Option<Vec<(PadAxis, f64)>> {
        let gilrs = self.gilrs.as_mut()?;
        self.stop |= stop_presses(gilrs) > 0;
        let (status, axes) = read_axes(gilrs);
        self.status = status;
        axes
    }
}
