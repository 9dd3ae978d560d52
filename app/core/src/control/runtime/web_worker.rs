//! The controller's loop in a dedicated Web Worker: the same [`Controller`] as the desktop's
//! thread, ticked from a 5 ms interval timer that catches up on `performance.now()` (a browser
//! timer fires late, and a hidden tab's much later: the ticks owed are run at once, at most a
//! second's worth). Requests arrive by message; after every batch of ticks the state, the
//! events and the encoder trace of its strategy ticks go back to the page. The page's main
//! thread never runs the control loop.

use std::cell::RefCell;
use std::rc::Rc;
use std::time::Duration;

use wasm_bindgen::closure::Closure;
use wasm_bindgen::{JsCast, JsValue};

use super::web_messages::{self, FromWorker, ToWorker};
use super::{Controller, ControllerConfig, LoopTiming, TraceSample};
use crate::control::execution::SimulatedArm;
use crate::robot::ArmModel;

/// The most ticks run in one timer call (a second at 5 ms).
const MAX_CATCH_UP: u32 = 200;

struct Loop {
    controller: Controller<SimulatedArm>,
    /// When the next tick is due, ms on the worker's clock.
    due_ms: f64,
    period_ms: f64,
    timing: LoopTiming,
    /// How many samples of each stick the worker has seen.
    sticks_seen: [u64; crate::control::sticks::STICKS],
    /// The encoder trace of the strategy ticks since the last message to the page.
    trace: Vec<TraceSample>,
}

/// Starts the controller in this worker: answers the page's messages and ticks on a timer.
///
/// # Errors
/// When not in a dedicated worker, or the arm's data or the timer cannot be had.
pub fn run() -> Result<(), JsValue> {
    let scope: web_sys::DedicatedWorkerGlobalScope = js_sys::global().dyn_into()?;
    // A panic traps the worker's wasm: tell the page what it was before it does.
    {
        let scope = scope.clone();
        std::panic::set_hook(Box::new(move |info| {
            let message = FromWorker::Panicked { message: info.to_string() };
            let _ = scope.post_message(&web_messages::encode(&message).into());
        }));
    }
    let model = ArmModel::rv80().map_err(|e| JsValue::from_str(&e.to_string()))?;
    let arm = SimulatedArm::new(&model, model.home);
    let controller = Controller::new(model, ControllerConfig::default(), arm)
        .map_err(|e| JsValue::from_str(&e.to_string()))?;
    let period_secs = controller.config().execution_period_secs;
    let performance = scope.performance().ok_or("no performance clock in the worker")?;
    let state = Rc::new(RefCell::new(Loop {
        controller,
        due_ms: performance.now(),
        period_ms: period_secs * 1e3,
        timing: LoopTiming::new(period_secs),
        sticks_seen: [0; crate::control::sticks::STICKS],
        trace: Vec::new(),
    }));

    let on_message = {
        let state = Rc::clone(&state);
        Closure::<dyn FnMut(web_sys::MessageEvent)>::new(move |e: web_sys::MessageEvent| {
            let Some(text) = e.data().as_string() else { return };
            let mut s = state.borrow_mut();
            match web_messages::decode_request(&text) {
                Ok(ToWorker::Stop { seq }) => s.controller.protective_stop(seq),
                Ok(ToWorker::Sticks(slots)) => {
                    let mut seen = s.sticks_seen;
                    for (stick, sample) in slots.fresh(&mut seen) {
                        s.controller.record_stick(stick, sample);
                    }
                    s.sticks_seen = seen;
                }
                Ok(ToWorker::Request(request)) => s.controller.handle(&request),
                Ok(ToWorker::Cell(cell)) => {
                    s.controller.set_cell(cell);
                }
                Err(err) => {
                    web_sys::console::error_1(&format!("teleassist worker: refused: {err}").into());
                }
            }
        })
    };
    scope.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
    on_message.forget();

    let tick = {
        let scope = scope.clone();
        Closure::<dyn FnMut()>::new(move || {
            let now = performance.now();
            let mut s = state.borrow_mut();
            let mut ran = 0;
            while s.due_ms <= now && ran < MAX_CATCH_UP {
                let late = Duration::from_secs_f64(((now - s.due_ms) / 1e3).max(0.0));
                let started = performance.now();
                if let Some(sample) = s.controller.tick() {
                    s.trace.push(sample);
                }
                let step = Duration::from_secs_f64(((performance.now() - started) / 1e3).max(0.0));
                s.timing.record(late, step);
                s.due_ms += s.period_ms;
                ran += 1;
            }
            if now - s.due_ms > s.period_ms * f64::from(MAX_CATCH_UP) {
                // Far behind (the tab slept): start afresh rather than in a burst.
                s.due_ms = now;
            }
            if ran == 0 {
                return;
            }
            let timing = s.timing.stats();
            s.controller.set_timing(timing);
            let events = s.controller.drain_events().collect();
            let trace = std::mem::take(&mut s.trace);
            let message = FromWorker::State { snapshot: s.controller.snapshot(), events, trace };
            let _ = scope.post_message(&web_messages::encode(&message).into());
        })
    };
    #[allow(clippy::cast_possible_truncation)] // 5 ms
    let interval = (period_secs * 1e3).round() as i32;
    scope.set_interval_with_callback_and_timeout_and_arguments_0(
        tick.as_ref().unchecked_ref(),
        interval,
    )?;
    tick.forget();

    let name =
        js_sys::Reflect::get(&js_sys::Object::get_prototype_of(&scope), &"constructor".into())
            .and_then(|c| js_sys::Reflect::get(&c, &"name".into()))
            .ok()
            .and_then(|n| n.as_string())
            .unwrap_or_default();
    let hello = FromWorker::Hello { scope: name };
    scope.post_message(&web_messages::encode(&hello).into())?;
    Ok(())
}
