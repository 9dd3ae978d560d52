//! The controller's Web Worker in the browser version: a wasm module of its own, built on the
//! GUI-free core alone (no eframe, egui, wgpu), so the worker loads a fraction of what the page
//! does. `assets/web/worker.js` loads it and calls [`worker_main`]: the same `Controller` as the
//! desktop's thread, ticked on a catching-up timer, answering the page by messages (see
//! `teleassist_core::control::runtime::web_worker`). On other targets the crate is empty.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen::prelude::wasm_bindgen;

/// What the controller's worker runs.
///
/// # Errors
/// When not in a dedicated worker, or the controller cannot start.
#[cfg(target_arch = "wasm32")]
#[wasm_bindgen]
pub fn worker_main() -> Result<(), wasm_bindgen::JsValue> {
    teleassist_core::control::runtime::web_worker::run()
}
