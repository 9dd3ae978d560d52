//! The controller in a named worker thread. STOP arrives out of band, as a counter the worker
//! reads before every tick and before every request (so a stop is taken before anything sent
//! after it, and nothing queued can delay it); the sticks through a triple buffer of latest
//! values; the other requests through a bounded channel, taken at the start of a tick. The latest
//! snapshot leaves through a triple buffer (no lock, no allocation); events and trace samples
//! through bounded channels that drop rather than block.
//! In real time the loop is fixed-rate (sleep to the next deadline, lateness measured); in
//! simulated time it runs as fast as possible for the time it was asked to advance. A panic in
//! the controller stops the drives and is published as a fault; the thread then only answers.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc::{
    Receiver, RecvTimeoutError, SyncSender, TryRecvError, TrySendError, sync_channel,
};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use super::port::{StickSlots, check_stick};
use super::{
    Controller, ControllerPort, Event, Fault, LoopTiming, PortError, Request, Snapshot,
    TimingStats, TraceSample,
};
use crate::cell::{CellModel, Monitor};
use crate::control::execution::JointHardware;
use crate::control::periods::periods_in;
use crate::control::sticks::{STICKS, StickSample};
use crate::robot::ArmModel;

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

/// The handle to a controller running in its own thread.
pub struct ControllerThread {
    stops: Arc<AtomicU64>,
    cell: Arc<Mutex<Option<(CellModel, Monitor)>>>,
    /// The arm, to build a new cell's monitor here rather than in the real-time loop.
    model: ArmModel,
    /// The last monitor built (its arm's shapes and pairs are kept for the next).
    monitor: Option<Monitor>,
    sticks: triple_buffer::Input<StickSlots>,
    stick_slots: StickSlots,
    requests: SyncSender<Request>,
    snapshots: triple_buffer::Output<Snapshot>,
    events: Receiver<Event>,
    trace: Receiver<TraceSample>,
    thread: Option<JoinHandle<()>>,
}

impl ControllerThread {
    /// Starts `controller` in a thread named `teleassist-controller`; `trace_capacity` trace
    /// samples are kept until read (0: none).
    ///
    /// # Errors
    /// The operating system's error when the thread cannot be spawned.
    pub fn spawn<H: JointHardware + 'static>(
        controller: Controller<H>,
        clock: Clock,
        trace_capacity: usize,
    ) -> std::io::Result<Self> {
        let (requests, request_rx) = sync_channel(REQUEST_CAPACITY);
        let (event_tx, events) = sync_channel(EVENT_CAPACITY);
        let (trace_tx, trace) = sync_channel(trace_capacity);
        let (input, snapshots) = triple_buffer::triple_buffer(&controller.snapshot());
        let (sticks, stick_rx) = triple_buffer::triple_buffer(&StickSlots::default());
        let stops = Arc::new(AtomicU64::new(controller.snapshot().stop_seq));
        let cell = Arc::new(Mutex::new(None));
        let model = controller.model().clone();
        let worker = Worker {
            controller,
            input,
            stops: Arc::clone(&stops),
            cell: Arc::clone(&cell),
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
            cell,
            model,
            monitor: None,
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

    /// The trace samples recorded since the last call.
    pub fn drain_trace(&mut self) -> Vec<TraceSample> {
        self.trace.try_iter().collect()
    }

    /// Asks the worker to end and waits for it.
    pub fn shutdown(mut self) {
        self.stop_thread();
    }

    fn stop_thread(&mut self) {
        let _ = self.requests.send(Request::Shutdown);
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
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

impl Drop for ControllerThread {
    fn drop(&mut self) {
        self.stop_thread();
    }
}

impl ControllerThread {
    fn alive(&self) -> bool {
        self.thread.as_ref().is_some_and(|t| !t.is_finished())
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
        self.requests.try_send(request).map_err(|e| match e {
            TrySendError::Full(_) => PortError::Full,
            TrySendError::Disconnected(_) => PortError::Disconnected,
        })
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

    fn set_cell(&mut self, cell: CellModel) -> Result<(), PortError> {
        if !cell.is_valid() {
            return Err(PortError::Invalid);
        }
        if !self.alive() {
            return Err(PortError::Disconnected);
        }
        let monitor = match &self.monitor {
            Some(m) => m.with_cell(&cell),
            None => Monitor::new(&self.model, &cell),
        };
        self.monitor = Some(monitor.with_cell(&cell));
        // The worker only ever holds the lock to take what is there.
        *self.cell.lock().unwrap_or_else(std::sync::PoisonError::into_inner) =
            Some((cell, monitor));
        Ok(())
    }
}

struct Worker<H: JointHardware> {
    controller: Controller<H>,
    input: triple_buffer::Input<Snapshot>,
    stops: Arc<AtomicU64>,
    cell: Arc<Mutex<Option<(CellModel, Monitor)>>>,
    sticks: triple_buffer::Output<StickSlots>,
    sticks_seen: [u64; STICKS],
    requests: Receiver<Request>,
    events: SyncSender<Event>,
    trace: SyncSender<TraceSample>,
}

/// How long the loop sleeps between ticks when it is behind its deadlines.
const BEHIND_PAUSE: Duration = Duration::from_micros(50);

impl<H: JointHardware> Worker<H> {
    fn run(mut self, clock: Clock) {
        let period = Duration::from_secs_f64(self.controller.config().execution_period_secs);
        let mut timing = LoopTiming::new(period.as_secs_f64());
        if clock == Clock::RealTime {
            timing.set_realtime_priority(super::priority::take_realtime_priority());
        }
        let mut credit: u64 = 0;
        let start = Instant::now();
        let mut deadline = start;
        loop {
            // Requests: in simulated time with nothing to run, wait for one (a stop wakes the
            // worker within a period, since it does not travel through the queue).
            let wait =
                if clock == Clock::Simulated && credit == 0 { period } else { Duration::ZERO };
            let mut next =
                if wait.is_zero() { self.try_next() } else { self.requests.recv_timeout(wait) };
            loop {
                if self.take_stop_and_sticks().is_err() {
                    return self.after_panic();
                }
                match next {
                    Ok(Request::Shutdown) | Err(RecvTimeoutError::Disconnected) => {
                        // Whatever ends the worker, the drives are left at zero velocity.
                        let _ = self.guarded(|c| c.fault(Fault::WorkerGone));
                        self.publish(timing.final_stats());
                        return;
                    }
                    Ok(Request::Advance { secs }) => {
                        credit = credit.saturating_add(periods_in(secs, period.as_secs_f64()));
                    }
                    Ok(request) => {
                        if self.guarded(|c| c.handle(&request)).is_err() {
                            return self.after_panic();
                        }
                    }
                    Err(RecvTimeoutError::Timeout) => break,
                }
                next = self.try_next();
            }
            if clock == Clock::Simulated && credit == 0 {
                self.publish(timing.stats());
                continue;
            }
            let woke = Instant::now();
            let lateness = woke.saturating_duration_since(deadline);
            let Ok(sample) = self.guarded(Controller::tick) else {
                return self.after_panic();
            };
            if clock == Clock::RealTime {
                timing.record(lateness, woke.elapsed());
            }
            if let Some(sample) = sample {
                let _ = self.trace.try_send(sample);
            }
            self.publish(timing.stats());
            match clock {
                Clock::Simulated => credit -= 1,
                Clock::RealTime => {
                    deadline += period;
                    let now = Instant::now();
                    if deadline > now {
                        std::thread::sleep(deadline - now);
                    } else {
                        // Behind: catch up, but leave the core a moment (at a real-time priority
                        // a loop that never sleeps would hold it from every normal thread).
                        std::thread::sleep(BEHIND_PAUSE);
                        if now - deadline > period * 10 {
                            // Far behind (the machine was suspended, say): start afresh, not in
                            // a burst.
                            deadline = now;
                        }
                    }
                }
            }
        }
    }

    fn try_next(&self) -> Result<Request, RecvTimeoutError> {
        self.requests.try_recv().map_err(|e| match e {
            TryRecvError::Empty => RecvTimeoutError::Timeout,
            TryRecvError::Disconnected => RecvTimeoutError::Disconnected,
        })
    }

    /// Takes a stop asked for since the last look, then the sticks' latest samples.
    fn take_stop_and_sticks(&mut self) -> Result<(), ()> {
        let seq = self.stops.load(Ordering::SeqCst);
        if seq > self.controller.snapshot().stop_seq {
            self.guarded(|c| c.protective_stop(seq))?;
        }
        // Never waits: a console writing the slot now is read at the next tick.
        let new_cell = self.cell.try_lock().ok().and_then(|mut slot| slot.take());
        if let Some((cell, monitor)) = new_cell {
            // The old cell is dropped here, a few hundred bytes: the new one was built outside.
            self.guarded(|c| c.set_monitored_cell(cell, monitor))?;
        }
        if self.sticks.update() {
            let slots = *self.sticks.output_buffer();
            let mut seen = self.sticks_seen;
            let recorded = self.guarded(|c| {
                for (stick, sample) in slots.fresh(&mut seen) {
                    c.record_stick(stick, sample);
                }
            });
            self.sticks_seen = seen;
            recorded?;
        }
        Ok(())
    }

    fn guarded<T>(&mut self, f: impl FnOnce(&mut Controller<H>) -> T) -> Result<T, ()> {
        catch_unwind(AssertUnwindSafe(|| f(&mut self.controller))).map_err(|_| ())
    }

    fn publish(&mut self, timing: TimingStats) {
        self.controller.set_timing(timing);
        for event in self.controller.drain_events() {
            let _ = self.events.try_send(event);
        }
        self.input.write(self.controller.snapshot());
    }

    /// After a panic the controller's state is suspect: stop the drives, publish the fault, and
    /// answer nothing but shutdown.
    fn after_panic(mut self) {
        let stopped = catch_unwind(AssertUnwindSafe(|| self.controller.fault(Fault::Panicked)));
        let mut snapshot = self.controller.snapshot();
        snapshot.fault = Some(Fault::Panicked);
        if stopped.is_err() {
            snapshot.motion = super::MotionKind::Idle;
        }
        self.input.write(snapshot);
        let _ = self.events.try_send(Event::Faulted(Fault::Panicked));
        while let Ok(request) = self.requests.recv() {
            if request == Request::Shutdown {
                return;
            }
        }
    }
}
