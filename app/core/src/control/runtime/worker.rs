//! The controller in a named worker thread, and the handle the console (or the node) holds.
//! STOP arrives out of band, as a counter the worker reads before every tick and before every
//! request (so a stop is taken before anything sent after it, and nothing queued can delay it);
//! so does the lease generation whose requests count (a request carries the generation it was
//! sent under, and a motion of an ended lease is refused or stopped), and the operator's
//! silence ([`HolderWatch`], marked by whoever hears the operator). The sticks come through a
//! triple buffer of latest values; a new work cell, prepared here off the real-time loop, through
//! a slot the worker only ever takes from, and the cell it replaces comes back to be dropped
//! here; the other requests through a bounded channel, taken at the start of a tick. The latest
//! snapshot leaves through a triple buffer (no lock, no allocation); events and trace samples
//! through bounded channels that drop rather than block. The loop itself is in `worker/run`.

mod run;

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc::{Receiver, SyncSender, TrySendError, sync_channel};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;

use super::holder_watch::HolderWatch;
use super::port::{StickSlots, check_stick};
use super::{Controller, ControllerPort, Event, Fault, PortError, Request, Snapshot, TraceSample};
use crate::cell::prepared::RetiredCell;
use crate::cell::{CellModel, Monitor, PreparedCell};
use crate::control::execution::JointHardware;
use crate::control::sticks::{STICKS, StickSample};
use crate::robot::ArmModel;
use run::Worker;

/// How the worker's time runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Clock {
    /// A fixed-rate loop on the wall clock.
    RealTime,
    /// As fast as possible, only for the time requested with [`Request::Advance`].
    Simulated,
}

/// Capacity of the request queue.
const REQUEST_CAPACITY: usize = 256;
/// Capacity of the event queue.
const EVENT_CAPACITY: usize = 1024;
/// Cells the worker has replaced and not yet handed back to be dropped.
const RETIRED_CAPACITY: usize = 4;

/// The lease generation no request is sent under: the controller's own watch of the holder's
/// silence puts it in force, so that the silent holder's requests are refused until the host
/// names a new lease.
pub const REVOKED: u64 = u64::MAX;

/// A request as it waits for the worker: the lease generation it was sent under, and itself.
type Tagged = (u64, Request);

/// The handle to a controller running in its own thread.
pub struct ControllerThread {
    stops: Arc<AtomicU64>,
    /// The lease generation whose requests count.
    authority: Arc<AtomicU64>,
    watch: HolderWatch,
    cell: Arc<Mutex<Option<PreparedCell>>>,
    /// The cells the worker replaced, to be dropped here.
    retired: Receiver<RetiredCell>,
    /// The arm, to build a new cell's monitor here rather than in the real-time loop.
    model: ArmModel,
    /// The last cell handed to the worker, and its monitor (the next is prepared against it).
    handed: (CellModel, Monitor),
    sticks: triple_buffer::Input<StickSlots>,
    stick_slots: StickSlots,
    requests: SyncSender<Tagged>,
    snapshots: triple_buffer::Output<Snapshot>,
    events: Receiver<Event>,
    trace: Receiver<TraceSample>,
    thread: Option<JoinHandle<()>>,
}

impl ControllerThread {
    /// Starts `controller` in a thread named `teleassist-controller`; `trace_capacity` trace
    /// samples are kept until read (0: none). Nobody's silence is watched until
    /// [`ControllerThread::holder_watch`] is told who holds control.
    ///
    /// # Errors
    /// The operating system's error when the thread cannot be spawned.
    pub fn spawn<H: JointHardware + 'static>(
        controller: Controller<H>,
        clock: Clock,
        trace_capacity: usize,
    ) -> std::io::Result<Self> {
        let watch = HolderWatch::new(std::time::Duration::from_millis(200));
        Self::spawn_watched(controller, clock, trace_capacity, watch)
    }

    /// The same, with the operator's silence watched by `watch` (its timeout the node's).
    ///
    /// # Errors
    /// The operating system's error when the thread cannot be spawned.
    pub fn spawn_watched<H: JointHardware + 'static>(
        controller: Controller<H>,
        clock: Clock,
        trace_capacity: usize,
        watch: HolderWatch,
    ) -> std::io::Result<Self> {
        let (requests, request_rx) = sync_channel(REQUEST_CAPACITY);
        let (event_tx, events) = sync_channel(EVENT_CAPACITY);
        let (trace_tx, trace) = sync_channel(trace_capacity);
        let (retire, retired) = sync_channel(RETIRED_CAPACITY);
        let (input, snapshots) = triple_buffer::triple_buffer(&controller.snapshot());
        let (sticks, stick_rx) = triple_buffer::triple_buffer(&StickSlots::default());
        let stops = Arc::new(AtomicU64::new(controller.snapshot().stop_seq));
        let authority = Arc::new(AtomicU64::new(controller.authority()));
        let cell = Arc::new(Mutex::new(None));
        let model = controller.model().clone();
        let handed = {
            let (cell, monitor) = controller.cell_and_monitor();
            (cell.clone(), monitor.with_cell(cell))
        };
        let worker = Worker {
            controller,
            input,
            stops: Arc::clone(&stops),
            authority: Arc::clone(&authority),
            watch: watch.clone(),
            cell: Arc::clone(&cell),
            retire,
            unretired: Vec::with_capacity(RETIRED_CAPACITY),
            sticks: stick_rx,
            sticks_seen: [0; STICKS],
            requests: request_rx,
            events: event_tx,
            trace: trace_tx,
        };
        let thread = std::thread::Builder::new()
            .name("teleassist-controller".to_owned())
            .spawn(move || worker.run(clock))?;
        Ok(Self {
            stops,
            authority,
            watch,
            cell,
            retired,
            model,
            handed,
            sticks,
            stick_slots: StickSlots::default(),
            requests,
            snapshots,
            events,
            trace,
            thread: Some(thread),
        })
    }

    /// A handle that asks this controller for a protective stop from any thread, as
    /// [`ControllerPort::stop`] does: for a host that must not let a stop wait behind its own
    /// loop (the network node takes it in its transport's callback).
    #[must_use]
    pub fn stop_handle(&self) -> StopHandle {
        StopHandle(Arc::clone(&self.stops))
    }

    /// The operator's silence as this thread watches it: whoever hears the operator marks it.
    #[must_use]
    pub fn holder_watch(&self) -> HolderWatch {
        self.watch.clone()
    }

    /// The trace samples recorded since the last call.
    pub fn drain_trace(&mut self) -> Vec<TraceSample> {
        self.trace.try_iter().collect()
    }

    /// Asks the worker to end and waits for it.
    pub fn shutdown(mut self) {
        self.stop_thread();
    }

    fn stop_thread(&mut self) {
        let _ = self.requests.send((self.authority.load(Ordering::SeqCst), Request::Shutdown));
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }

    fn alive(&self) -> bool {
        self.thread.as_ref().is_some_and(|t| !t.is_finished())
    }
}

/// Asks a [`ControllerThread`] for a protective stop, from any thread.
#[derive(Debug, Clone)]
pub struct StopHandle(Arc<AtomicU64>);

impl StopHandle {
    /// The stop's number, as [`ControllerPort::stop`] returns it (the thread reads the
    /// counter before every tick).
    #[allow(clippy::must_use_candidate)] // the stop is the point; its number is for who wants it
    pub fn stop(&self) -> u64 {
        self.0.fetch_add(1, Ordering::SeqCst) + 1
    }
}

impl super::StopSignal for StopHandle {
    fn stop(&self) -> bool {
        StopHandle::stop(self);
        true
    }
}

impl Drop for ControllerThread {
    fn drop(&mut self) {
        self.stop_thread();
    }
}

/// A port whose requests carry the lease under which they were sent: the network node's hold on
/// its controller. Control changing hands is told to the controller out of band, before
/// anything sent after it; a motion asked under an ended lease is refused, and one running is
/// stopped.
pub trait LeasedPort: ControllerPort {
    /// From now, only requests of lease generation `generation` count.
    fn set_authority(&mut self, generation: u64);

    /// Queues `request`, sent under lease generation `generation`; never blocks.
    ///
    /// # Errors
    /// [`PortError`] when it cannot be queued.
    fn send_as(&mut self, generation: u64, request: Request) -> Result<(), PortError>;
}

impl LeasedPort for ControllerThread {
    fn set_authority(&mut self, generation: u64) {
        self.authority.store(generation, Ordering::SeqCst);
    }

    fn send_as(&mut self, generation: u64, request: Request) -> Result<(), PortError> {
        self.requests.try_send((generation, request)).map_err(|e| match e {
            TrySendError::Full(_) => PortError::Full,
            TrySendError::Disconnected(_) => PortError::Disconnected,
        })
    }
}

impl ControllerPort for ControllerThread {
    fn stop(&mut self) -> Result<u64, PortError> {
        let seq = self.stops.fetch_add(1, Ordering::SeqCst) + 1;
        if self.alive() { Ok(seq) } else { Err(PortError::Disconnected) }
    }

    fn stick(&mut self, stick: usize, sample: StickSample) -> Result<(), PortError> {
        check_stick(stick, &sample)?;
        if !self.alive() {
            return Err(PortError::Disconnected);
        }
        self.stick_slots.write(stick, sample);
        self.sticks.write(self.stick_slots);
        Ok(())
    }

    fn send(&mut self, request: Request) -> Result<(), PortError> {
        let generation = self.authority.load(Ordering::SeqCst);
        self.send_as(generation, request)
    }

    fn latest(&mut self) -> Snapshot {
        let mut snapshot = *self.snapshots.read();
        let finished = self.thread.as_ref().is_none_or(JoinHandle::is_finished);
        if finished && snapshot.fault.is_none() {
            snapshot.fault = Some(Fault::WorkerGone);
        }
        snapshot
    }

    fn poll_event(&mut self) -> Option<Event> {
        self.events.try_recv().ok()
    }

    fn stop_failure(&self) -> String {
        "the controller thread is gone: it left the drives at zero velocity as it ended \
         (restart it from the status panel)"
            .to_owned()
    }

    fn stop_signal(&self) -> Option<Arc<dyn super::StopSignal>> {
        Some(Arc::new(self.stop_handle()))
    }

    fn set_cell(&mut self, cell: CellModel) -> Result<(), PortError> {
        if !cell.is_valid() {
            return Err(PortError::Invalid);
        }
        if !self.alive() {
            return Err(PortError::Disconnected);
        }
        // What the worker replaced is dropped here, not in its loop.
        while self.retired.try_recv().is_ok() {}
        let (old_cell, old_monitor) = &self.handed;
        let prepared = PreparedCell::new(&self.model, Some(old_cell), Some(old_monitor), cell);
        self.handed = (prepared.cell.clone(), prepared.monitor.with_cell(&prepared.cell));
        // The worker only ever holds the lock to take what is there.
        let mut slot = self.cell.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        let prepared = match slot.take() {
            // Not taken yet: it never will be, and this one follows the cell the worker has.
            Some(untaken) => prepared.after(untaken),
            None => prepared,
        };
        *slot = Some(prepared);
        Ok(())
    }
}
