//! The controller in simulated time, in the caller's thread: requests take effect at once, and
//! time runs only when the caller advances it, as fast as the machine allows. Scripts and tests use
//! it; it runs the same `tick` as the real-time worker.

use std::collections::VecDeque;

use super::port::check_stick;
use super::{Controller, ControllerPort, Event, PortError, Request, Snapshot, TraceSample};
use crate::cell::CellModel;
use crate::control::execution::JointHardware;
use crate::control::periods::periods_in;
use crate::control::sticks::StickSample;

/// A controller stepped by its caller.
pub struct SteppedController<H: JointHardware> {
    controller: Controller<H>,
    events: VecDeque<Event>,
    trace: Option<Vec<TraceSample>>,
    stops: u64,
}

impl<H: JointHardware> SteppedController<H> {
    /// Wraps a controller; `record_trace` keeps a trace sample of every strategy tick.
    #[must_use]
    pub fn new(controller: Controller<H>, record_trace: bool) -> Self {
        let stops = controller.snapshot().stop_seq;
        Self { controller, events: VecDeque::new(), trace: record_trace.then(Vec::new), stops }
    }

    /// The controller inside (for its model and its hardware's true state).
    #[must_use]
    pub fn controller(&self) -> &Controller<H> {
        &self.controller
    }

    /// Runs one execution tick.
    pub fn tick(&mut self) {
        let sample = self.controller.tick();
        if let (Some(trace), Some(sample)) = (self.trace.as_mut(), sample) {
            trace.push(sample);
        }
        self.events.extend(self.controller.drain_events());
    }

    /// Runs `secs` of simulated time.
    pub fn advance(&mut self, secs: f64) {
        let ticks = periods_in(secs, self.controller.config().execution_period_secs);
        for _ in 0..ticks {
            self.tick();
        }
    }

    /// Runs until `until` holds for the latest snapshot or `max_secs` have passed; true if it held.
    pub fn run_until(&mut self, max_secs: f64, mut until: impl FnMut(&Snapshot) -> bool) -> bool {
        let end = self.controller.snapshot().time_secs + max_secs;
        while self.controller.snapshot().time_secs < end {
            if until(&self.controller.snapshot()) {
                return true;
            }
            self.tick();
        }
        until(&self.controller.snapshot())
    }

    /// The trace recorded so far.
    #[must_use]
    pub fn trace(&self) -> &[TraceSample] {
        self.trace.as_deref().unwrap_or(&[])
    }

    /// Takes the trace recorded so far.
    pub fn take_trace(&mut self) -> Vec<TraceSample> {
        self.trace.as_mut().map(std::mem::take).unwrap_or_default()
    }
}

impl<H: JointHardware> super::LeasedPort for SteppedController<H> {
    fn set_authority(&mut self, generation: u64) {
        self.controller.set_authority(generation);
        self.events.extend(self.controller.drain_events());
    }

    fn send_as(&mut self, generation: u64, request: Request) -> Result<(), PortError> {
        match request {
            Request::Advance { secs } => self.advance(secs),
            other => self.controller.handle_as(generation, &other),
        }
        self.events.extend(self.controller.drain_events());
        Ok(())
    }
}

impl<H: JointHardware> ControllerPort for SteppedController<H> {
    fn stop(&mut self) -> Result<u64, PortError> {
        self.stops += 1;
        self.controller.protective_stop(self.stops);
        self.events.extend(self.controller.drain_events());
        Ok(self.stops)
    }

    fn stick(&mut self, stick: usize, sample: StickSample) -> Result<(), PortError> {
        check_stick(stick, &sample)?;
        self.controller.record_stick(stick, sample);
        Ok(())
    }

    fn send(&mut self, request: Request) -> Result<(), PortError> {
        match request {
            Request::Advance { secs } => self.advance(secs),
            other => self.controller.handle(&other),
        }
        self.events.extend(self.controller.drain_events());
        Ok(())
    }

    fn latest(&mut self) -> Snapshot {
        self.controller.snapshot()
    }

    fn poll_event(&mut self) -> Option<Event> {
        self.events.pop_front()
    }

    fn set_cell(&mut self, cell: CellModel) -> Result<(), PortError> {
        if self.controller.set_cell(cell) { Ok(()) } else { Err(PortError::Invalid) }
    }

    fn stop_failure(&self) -> String {
        "the stop is taken at once in simulated time; it cannot fail".to_owned()
    }
}
