//! The page's side of the controller in a Web Worker: requests are posted to the worker as JSON,
//! its state and events come back by message and wait here until the console asks. If the worker
//! dies (an error, a trap in its wasm), the port says so: the snapshot carries
//! [`Fault::WorkerGone`] and the arm, which lived in the worker, is stopped with it. A worker
//! that stops answering for 4 s (terminated, or stuck) counts as dead too. The encoder trace the
//! worker sends is kept for its last minute, for the page's `teleassist_trace`. A stop is posted at
//! once, ahead of whatever waits for the worker's hello; the sticks wait in a latest-value slot
//! and go at most once a frame (when the console reads the state), so that they never fill the
//! worker's queue ahead of a stop.

use std::cell::RefCell;
use std::collections::VecDeque;
use std::rc::Rc;

use wasm_bindgen::JsCast;
use wasm_bindgen::closure::Closure;

use super::web_messages::{self, FromWorker, ToWorker};
use super::{
    ControllerPort, Event, Fault, PortError, Request, Snapshot, StickSlots, TraceSample,
    check_stick,
};
use crate::cell::CellModel;
use crate::control::sticks::StickSample;

/// What the worker told the page.
struct Inbox {
    latest: Snapshot,
    events: VecDeque<Event>,
    scope: Option<String>,
    dead: Option<String>,
    /// When the last message came, ms on the page's clock.
    heard_ms: f64,
    /// Messages received.
    received: u64,
    /// The encoder trace of the last [`TRACE_KEPT`] strategy ticks, oldest first.
    trace: VecDeque<TraceSample>,
}

/// How many trace samples the page keeps: the last minute at the strategy rate.
pub const TRACE_KEPT: usize = 3000;

/// A worker not heard for longer than this is shown as not answering, ms (it reports every
/// 5 ms). Not heard is not dead: a page busy drawing (software WebGL under load, a burst of input)
/// hears its messages late, all at once, and recovers when they come.
const SILENCE_MS: f64 = 4000.0;
/// A worker not heard for this long is taken as dead, ms.
const DEAD_MS: f64 = 20_000.0;

fn now_ms() -> f64 {
    web_sys::window().and_then(|w| w.performance()).map_or(0.0, |p| p.now())
}

impl Inbox {
    fn die(&mut self, why: String) {
        if self.dead.is_none() {
            self.dead = Some(why);
            self.latest.fault = Some(Fault::WorkerGone);
            self.events.push_back(Event::Faulted(Fault::WorkerGone));
        }
    }
}

/// The controller in a Web Worker, as the console sees it.
pub struct WorkerPort {
    worker: web_sys::Worker,
    /// Requests sent before the worker said hello (it would not have heard them).
    waiting: Vec<String>,
    /// The sticks' latest values, and whether they changed since last posted.
    sticks: StickSlots,
    sticks_dirty: bool,
    /// The last stop's number.
    stops: u64,
    inbox: Rc<RefCell<Inbox>>,
    _on_message: Closure<dyn FnMut(web_sys::MessageEvent)>,
    _on_error: Closure<dyn FnMut(web_sys::Event)>,
}

impl WorkerPort {
    /// Starts the module worker at `url` (it calls `worker_main`); `initial` stands for its state
    /// until the first message.
    ///
    /// # Errors
    /// The browser's error when the worker cannot be created.
    pub fn start(url: &str, initial: Snapshot) -> Result<Self, wasm_bindgen::JsValue> {
        let options = web_sys::WorkerOptions::new();
        options.set_type(web_sys::WorkerType::Module);
        options.set_name("teleassist-controller");
        let worker = web_sys::Worker::new_with_options(url, &options)?;
        let inbox = Rc::new(RefCell::new(Inbox {
            latest: initial,
            events: VecDeque::new(),
            scope: None,
            dead: None,
            heard_ms: now_ms(),
            received: 0,
            trace: VecDeque::with_capacity(TRACE_KEPT),
        }));
        let on_message = {
            let inbox = Rc::clone(&inbox);
            Closure::<dyn FnMut(web_sys::MessageEvent)>::new(move |e: web_sys::MessageEvent| {
                let Some(text) = e.data().as_string() else { return };
                let mut inbox = inbox.borrow_mut();
                inbox.received += 1;
                if inbox.dead.is_some() {
                    return;
                }
                inbox.heard_ms = now_ms();
                match web_messages::decode(&text) {
                    Ok(FromWorker::Hello { scope }) => inbox.scope = Some(scope),
                    Ok(FromWorker::Panicked { message }) => {
                        web_sys::console::error_1(
                            &format!("teleassist: the controller panicked: {message}").into(),
                        );
                        inbox.die(format!("the controller panicked: {message}"));
                    }
                    Ok(FromWorker::State { snapshot, events, trace }) => {
                        inbox.latest = snapshot;
                        inbox.events.extend(events);
                        for sample in trace {
                            if inbox.trace.len() == TRACE_KEPT {
                                inbox.trace.pop_front();
                            }
                            inbox.trace.push_back(sample);
                        }
                    }
                    Err(err) => {
                        web_sys::console::error_1(
                            &format!("teleassist: refused from the worker: {err}").into(),
                        );
                    }
                }
            })
        };
        let on_error = {
            let inbox = Rc::clone(&inbox);
            Closure::<dyn FnMut(web_sys::Event)>::new(move |e: web_sys::Event| {
                let why = e
                    .dyn_ref::<web_sys::ErrorEvent>()
                    .map_or_else(|| "the worker failed".to_owned(), web_sys::ErrorEvent::message);
                inbox.borrow_mut().die(why);
            })
        };
        worker.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
        worker.set_onerror(Some(on_error.as_ref().unchecked_ref()));
        Ok(Self {
            worker,
            waiting: Vec::new(),
            sticks: StickSlots::default(),
            sticks_dirty: false,
            stops: 0,
            inbox,
            _on_message: on_message,
            _on_error: on_error,
        })
    }

    /// A handle that reads how the worker is, kept by the page after the port goes to the
    /// console.
    #[must_use]
    pub fn watch(&self) -> WorkerWatch {
        WorkerWatch { inbox: Rc::clone(&self.inbox), worker: self.worker.clone() }
    }
}

/// How the worker is, read from the page.
pub struct WorkerWatch {
    inbox: Rc<RefCell<Inbox>>,
    worker: web_sys::Worker,
}

impl WorkerWatch {
    /// The worker's global scope as it reported it (`DedicatedWorkerGlobalScope`), once it did.
    #[must_use]
    pub fn scope(&self) -> Option<String> {
        self.inbox.borrow().scope.clone()
    }

    /// How many messages came from the worker.
    #[must_use]
    pub fn received(&self) -> u64 {
        self.inbox.borrow().received
    }

    /// The encoder trace the worker sent, its last minute, oldest first: what the arm did.
    #[must_use]
    pub fn trace(&self) -> Vec<TraceSample> {
        self.inbox.borrow().trace.iter().copied().collect()
    }

    /// Why the worker died, if it did.
    #[must_use]
    pub fn death(&self) -> Option<String> {
        self.inbox.borrow().dead.clone()
    }

    /// Ends the worker, as a crash would (for the test that the page notices): the page knows it
    /// ended it.
    pub fn terminate(&self) {
        self.worker.terminate();
        self.inbox.borrow_mut().die("the page ended the worker".to_owned());
    }
}

impl WorkerPort {
    /// Sends what waited for the worker's hello, then the sticks if they changed.
    fn flush(&mut self) -> Result<(), PortError> {
        for text in std::mem::take(&mut self.waiting) {
            self.post(&text)?;
        }
        if self.sticks_dirty {
            self.sticks_dirty = false;
            self.post(&web_messages::encode_request(&ToWorker::Sticks(self.sticks)))?;
        }
        Ok(())
    }

    fn post(&self, text: &str) -> Result<(), PortError> {
        self.worker.post_message(&text.into()).map_err(|_| PortError::Disconnected)
    }

    fn dead(&self) -> bool {
        self.inbox.borrow().dead.is_some()
    }

    fn heard_hello(&self) -> bool {
        self.inbox.borrow().scope.is_some()
    }
}

impl WorkerPort {
    /// Posts a message behind everything sent before it (kept until the worker's hello).
    fn in_order(&mut self, text: String) -> Result<(), PortError> {
        if !self.heard_hello() {
            self.waiting.push(text);
            return Ok(());
        }
        self.flush()?;
        self.post(&text)
    }
}

impl ControllerPort for WorkerPort {
    fn set_cell(&mut self, cell: CellModel) -> Result<(), PortError> {
        if !cell.is_valid() {
            return Err(PortError::Invalid);
        }
        if self.dead() {
            return Err(PortError::Disconnected);
        }
        self.in_order(web_messages::encode_request(&ToWorker::Cell(cell)))
    }

    fn stop(&mut self) -> Result<u64, PortError> {
        if self.dead() {
            return Err(PortError::Disconnected);
        }
        self.stops += 1;
        let text = web_messages::encode_request(&ToWorker::Stop { seq: self.stops });
        if self.heard_hello() {
            self.post(&text)?;
        } else {
            // Ahead of every request that waits for the hello.
            self.waiting.insert(0, text);
        }
        Ok(self.stops)
    }

    fn stick(&mut self, stick: usize, sample: StickSample) -> Result<(), PortError> {
        check_stick(stick, &sample)?;
        if self.dead() {
            return Err(PortError::Disconnected);
        }
        self.sticks.write(stick, sample);
        self.sticks_dirty = true;
        Ok(())
    }

    fn send(&mut self, request: Request) -> Result<(), PortError> {
        if self.dead() {
            return Err(PortError::Disconnected);
        }
        self.in_order(web_messages::encode_request(&ToWorker::Request(request)))
    }

    fn latest(&mut self) -> Snapshot {
        if self.heard_hello() && !self.dead() {
            let _ = self.flush();
        }
        let mut inbox = self.inbox.borrow_mut();
        let silent_ms = now_ms() - inbox.heard_ms;
        if inbox.scope.is_some() && inbox.dead.is_none() {
            if silent_ms > DEAD_MS {
                inbox.die(format!("no word from the worker for {} s", DEAD_MS / 1e3));
            } else if silent_ms > SILENCE_MS {
                if inbox.latest.fault.is_none() {
                    inbox.events.push_back(Event::Faulted(Fault::WorkerSilent));
                }
                // Until its next message says otherwise.
                inbox.latest.fault = Some(Fault::WorkerSilent);
            }
        }
        inbox.latest
    }

    fn poll_event(&mut self) -> Option<Event> {
        self.inbox.borrow_mut().events.pop_front()
    }

    fn stop_failure(&self) -> String {
        "the controller worker is gone, and the simulated arm with it: nothing moves \
         (restart it from the status panel)"
            .to_owned()
    }
}

impl Drop for WorkerPort {
    fn drop(&mut self) {
        self.worker.terminate();
    }
}
