// The controller's Web Worker: a small wasm module of its own (crate teleassist-worker, the
// GUI-free core alone), running worker_main (the control loop, ticked every 5 ms, answering the
// page by messages). An error that escapes the
// wasm (a trap, a failed start) is told to the page before the worker falls silent.
const tell = (what) =>
  self.postMessage(JSON.stringify({ Panicked: { message: String(what) } }));
self.addEventListener("error", (e) => tell(e.message || e));
self.addEventListener("unhandledrejection", (e) => tell(e.reason));

import init, { worker_main } from "./pkg/teleassist_worker.js";

await init();
worker_main();
