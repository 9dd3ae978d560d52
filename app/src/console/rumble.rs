//! Sensation feedback through the gamepad (the paper's section IV: "un moyen d'entrée à retour de
//! sensation"): the nearness of the cell as the strong motor's rumble, ((d_i − d)/(d_i − d_s))²,
//! refreshed every frame (well within 50 ms), and a distinct pulse when the cell takes a
//! protective stop. On the desktop through gilrs' force feedback; in the browser through the
//! page's Gamepad API (`vibrationActuator.playEffect("dual-rumble", …)`: the Gamepad API is not
//! in workers, so the page plays it, not the controller's worker).

use crate::memory::Margins;

/// How strongly the strong motor rumbles, 0 to 1, for the nearest pair at `distance_m`.
#[must_use]
pub fn strength(distance_m: Option<f64>, margins: &Margins) -> f32 {
    let Some(d) = distance_m.filter(|d| d.is_finite()) else { return 0.0 };
    let (di, ds) = (margins.influence_mm / 1e3, margins.stop_mm / 1e3);
    let near = ((di - d) / (di - ds)).clamp(0.0, 1.0);
    // 0 to 1: no truncation that matters.
    #[allow(clippy::cast_possible_truncation)]
    let s = (near * near) as f32;
    s
}

/// How long the stop's pulse lasts, milliseconds.
pub const PULSE_MS: u32 = 350;

#[cfg(not(target_arch = "wasm32"))]
mod native {
    use gilrs::ff::{BaseEffect, BaseEffectType, Effect, EffectBuilder, Replay, Ticks};
    use gilrs::{GamepadId, Gilrs};

    /// The effects playing on one gamepad: the continuous rumble (its gain follows the
    /// distance) and the stop's pulse.
    pub struct Motors {
        pad: GamepadId,
        rumble: Effect,
        pulse: Effect,
    }

    fn effect(
        gilrs: &mut Gilrs,
        pad: GamepadId,
        kinds: &[BaseEffectType],
        ms: u32,
        repeat: bool,
    ) -> Option<Effect> {
        let mut builder = EffectBuilder::new();
        for kind in kinds {
            builder.add_effect(BaseEffect {
                kind: *kind,
                scheduling: Replay { play_for: Ticks::from_ms(ms), ..Replay::default() },
                envelope: gilrs::ff::Envelope::default(),
            });
        }
        if !repeat {
            builder.repeat(gilrs::ff::Repeat::For(Ticks::from_ms(ms)));
        }
        builder.gamepads(&[pad]).finish(gilrs).ok()
    }

    impl Motors {
        /// The effects on gamepad `pad`, if it has force feedback.
        #[must_use]
        pub fn new(gilrs: &mut Gilrs, pad: GamepadId) -> Option<Self> {
            if !gilrs.gamepad(pad).is_ff_supported() {
                return None;
            }
            let strong = BaseEffectType::Strong { magnitude: u16::MAX };
            let weak = BaseEffectType::Weak { magnitude: u16::MAX };
            let rumble = effect(gilrs, pad, &[strong], 100, true)?;
            let pulse = effect(gilrs, pad, &[strong, weak], super::PULSE_MS, false)?;
            rumble.set_gain(0.0).ok()?;
            rumble.play().ok()?;
            Some(Self { pad, rumble, pulse })
        }

        /// The gamepad they play on.
        #[must_use]
        pub fn pad(&self) -> GamepadId {
            self.pad
        }

        /// Sets the rumble's strength (0 to 1), and plays the pulse if `pulse`.
        pub fn update(&self, strength: f32, pulse: bool) {
            // A gamepad gone mid-play: nothing to feel, nothing to report.
            let _ = self.rumble.set_gain(strength);
            if pulse {
                let _ = self.pulse.play();
            }
        }
    }
}

#[cfg(not(target_arch = "wasm32"))]
pub use native::Motors;

/// In the browser: plays a short dual rumble on every gamepad that has a vibration actuator.
#[cfg(target_arch = "wasm32")]
pub fn play_in_page(strength: f32, pulse: bool) {
    use wasm_bindgen::{JsCast, JsValue};
    let get = |o: &JsValue, k: &str| js_sys::Reflect::get(o, &JsValue::from_str(k)).ok();
    let Some(window) = web_sys::window() else { return };
    let Some(navigator) = get(&window, "navigator") else { return };
    let Some(get_pads) =
        get(&navigator, "getGamepads").and_then(|f| f.dyn_into::<js_sys::Function>().ok())
    else {
        return;
    };
    let Ok(pads) = get_pads.call0(&navigator) else { return };
    let (ms, strong, weak) =
        if pulse { (PULSE_MS, 1.0, 1.0) } else { (100, f64::from(strength), 0.0) };
    let params = js_sys::Object::new();
    for (k, v) in
        [("duration", f64::from(ms)), ("strongMagnitude", strong), ("weakMagnitude", weak)]
    {
        let _ = js_sys::Reflect::set(&params, &JsValue::from_str(k), &JsValue::from_f64(v));
    }
    for pad in js_sys::Array::from(&pads).iter().filter(JsValue::is_object) {
        let Some(actuator) = get(&pad, "vibrationActuator").filter(JsValue::is_object) else {
            continue;
        };
        if let Some(play) =
            get(&actuator, "playEffect").and_then(|f| f.dyn_into::<js_sys::Function>().ok())
        {
            let _ = play.call2(&actuator, &JsValue::from_str("dual-rumble"), &params);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rumble_grows_as_the_square_of_the_nearness() {
        let m = Margins::default();
        assert!(strength(None, &m).abs() < f32::EPSILON);
        assert!(strength(Some(0.2), &m).abs() < f32::EPSILON, "beyond d_i: still");
        assert!((strength(Some(0.02), &m) - 1.0).abs() < 1e-6, "at d_s: full");
        let halfway = 0.02 + (0.15 - 0.02) / 2.0;
        assert!((strength(Some(halfway), &m) - 0.25).abs() < 1e-6);
        assert!((strength(Some(0.0), &m) - 1.0).abs() < 1e-6, "inside d_s: full");
        assert!(strength(Some(f64::NAN), &m).abs() < f32::EPSILON);
    }
}
