//! The browser's entry points, exported to JavaScript: `start` runs the workstation in a canvas
//! with its controller in a Web Worker, `worker_main` is what that worker runs (the same wasm
//! module, loaded a second time), `teleassist_status` reads the page's state for tests and for the
//! curious (the worker's tick counter and scope, the arm, the memory, where the command line is),
//! and `teleassist_trace` the encoder trace of the last minute. No `#[wasm_bindgen(start)]`: the
//! worker must not start the app too.

use std::cell::RefCell;

use wasm_bindgen::prelude::wasm_bindgen;
use wasm_bindgen::{JsCast, JsValue};

use crate::console::workstation::Workstation;
use crate::control::execution::SimulatedArm;
use crate::control::runtime::{Controller, ControllerConfig, WorkerPort, WorkerWatch};
use crate::robot::ArmModel;

/// What the page exposes of itself.
#[derive(Debug, Default, serde::Serialize)]
pub struct PageStatus {
    /// Frames drawn.
    pub frames: u64,
    /// `performance.now()` at the first frame with the 3D view drawn, ms.
    pub first_frame_ms: Option<f64>,
    /// The controller's tick counter, as the worker last reported it.
    pub ticks: u64,
    /// The worker's global scope, as it reported it.
    pub worker_scope: Option<String>,
    /// Why the worker died, if it did.
    pub worker_death: Option<String>,
    /// Messages received from the worker.
    pub worker_messages: u64,
    /// The active OT point, R0, mm.
    pub tool_mm: [f64; 3],
    /// The last motion's state.
    pub motion_state: String,
    /// The controller's fault, if any.
    pub fault: Option<String>,
    /// How many points MA holds.
    pub ma_count: usize,
    /// The command line's rectangle, CSS pixels: x, y, width, height.
    pub command_line: [f32; 4],
    /// The 3D view's rectangle, CSS pixels.
    pub view: [f32; 4],
    /// The restart button's rectangle, CSS pixels, when a dead controller shows it.
    pub restart_button: Option<[f32; 4]>,
    /// What the command line holds.
    pub command_line_text: String,
    /// Whether the command line has the keyboard.
    pub command_line_focused: bool,
    /// The console's last lines.
    pub console_tail: Vec<String>,
    /// The work cell's nearest pair as the worker measured it, mm, if one is in range.
    pub nearest_mm: Option<f64>,
    /// That pair in words ("90.0 mm from CRATE (OB04) by link 6").
    pub nearest: Option<String>,
    /// How many obstacles OB holds (the floor included).
    pub ob_count: usize,
    /// The worker's loop timing as it last reported it (its ticks, jitter, the time a tick's
    /// computation takes).
    pub timing: crate::control::runtime::TimingStats,
}

thread_local! {
    static STATUS: RefCell<PageStatus> = RefCell::new(PageStatus::default());
    static WORKER: RefCell<Option<WorkerWatch>> = const { RefCell::new(None) };
}

/// Records the workstation's state after a frame.
pub fn publish(w: &Workstation, view_drawn: bool) {
    let now = web_sys::window().and_then(|win| win.performance()).map(|p| p.now());
    let (scope, death, received) = WORKER.with(|watch| {
        watch.borrow().as_ref().map_or((None, None, 0), |w| (w.scope(), w.death(), w.received()))
    });
    STATUS.with(|status| {
        let mut s = status.borrow_mut();
        s.frames += 1;
        if view_drawn && s.first_frame_ms.is_none() {
            s.first_frame_ms = now;
        }
        let snapshot = w.snapshot();
        s.ticks = snapshot.tick;
        s.worker_scope = scope;
        s.worker_death = death;
        s.worker_messages = received;
        s.tool_mm = (snapshot.tool.coords * 1e3).into();
        s.motion_state = crate::interpreter::report::motion_words(snapshot);
        s.fault = snapshot.fault.map(|f| f.to_string());
        s.ma_count = w.memory().ma.len();
        let r = w.command_line_rect();
        s.command_line = [r.min.x, r.min.y, r.width(), r.height()];
        let v = w.view_rect();
        s.view = [v.min.x, v.min.y, v.width(), v.height()];
        s.restart_button =
            w.restart_button_rect().map(|r| [r.min.x, r.min.y, r.width(), r.height()]);
        w.command_line().clone_into(&mut s.command_line_text);
        s.command_line_focused = w.command_line_focused();
        s.console_tail = w.console_tail(8);
        s.nearest_mm = snapshot.nearest.map(|p| p.distance * 1e3);
        s.nearest = snapshot
            .nearest
            .map(|p| crate::interpreter::report::proximity_words(&p, |n| w.obstacle_label(n)));
        s.ob_count = w.memory().ob.len();
        s.timing = snapshot.timing;
    });
}

/// The page's state as JSON (see [`PageStatus`]).
#[wasm_bindgen]
#[must_use]
pub fn teleassist_status() -> String {
    STATUS.with(|s| serde_json::to_string(&*s.borrow()).unwrap_or_default())
}

/// The encoder trace of the last minute, as the worker sent it, JSON: one row a strategy tick,
/// oldest first (`time_secs`, `joints` in radians, `tool` in R0 in metres, `rotation` as a
/// quaternion `[i, j, k, w]`). What the arm did, for tests that judge it and for the curious.
#[wasm_bindgen]
#[must_use]
pub fn teleassist_trace() -> String {
    let trace = WORKER.with(|w| w.borrow().as_ref().map(WorkerWatch::trace).unwrap_or_default());
    serde_json::to_string(&trace).unwrap_or_default()
}

/// Ends the controller's worker as a crash would: the page must notice (for the browser test).
#[wasm_bindgen]
pub fn teleassist_terminate_worker() {
    WORKER.with(|w| {
        if let Some(watch) = w.borrow().as_ref() {
            watch.terminate();
        }
    });
}

/// Runs the workstation in the canvas of id `canvas_id`, with the controller in the module
/// worker at `worker_url`.
///
/// # Errors
/// When the canvas, the worker or the renderer cannot be had.
#[wasm_bindgen]
pub async fn start(canvas_id: String, worker_url: String) -> Result<(), JsValue> {
    let document = web_sys::window().and_then(|w| w.document()).ok_or("no document")?;
    let canvas = document
        .get_element_by_id(&canvas_id)
        .ok_or_else(|| format!("no element #{canvas_id}"))?
        .dyn_into::<web_sys::HtmlCanvasElement>()?;
    // The state until the worker first reports: the arm at home, at rest.
    let model = ArmModel::rv80().map_err(|e| e.to_string())?;
    let arm = SimulatedArm::new(&model, model.home);
    let initial = Controller::new(model, ControllerConfig::default(), arm)
        .map_err(|e| e.to_string())?
        .snapshot();
    let port = WorkerPort::start(&worker_url, initial)?;
    WORKER.with(|w| *w.borrow_mut() = Some(port.watch()));
    let runner = eframe::WebRunner::new();
    runner
        .start(
            canvas,
            eframe::WebOptions::default(),
            Box::new(move |cc| {
                cc.egui_ctx.set_fonts(crate::console::fonts::web_fonts());
                let mut w = Workstation::open(cc, Box::new(port))?;
                // A worker that died is started afresh: its simulated arm starts at home.
                w.set_restart(Box::new(move |_joints| {
                    let port = WorkerPort::start(&worker_url, initial).map_err(|e| {
                        e.as_string().unwrap_or_else(|| "the browser refused the worker".to_owned())
                    })?;
                    WORKER.with(|w| *w.borrow_mut() = Some(port.watch()));
                    Ok(Box::new(port) as Box<dyn crate::control::runtime::ControllerPort>)
                }));
                Ok(Box::new(w) as Box<dyn eframe::App>)
            }),
        )
        .await
}
