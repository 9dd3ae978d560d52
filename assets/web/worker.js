// The controller's Web Worker: the same wasm module as the page, running worker_main (the
// control loop, ticked every 5 ms, answering the page by messages).
import init, { worker_main } from "./pkg/teleassist.js";

await init();
worker_main();
