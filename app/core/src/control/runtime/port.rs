//! The controller's message interface as the console sees it, whatever runs the controller (a
//! native thread, a Web Worker, or the caller's own thread in simulated time).
//!
//! Three ways in, so that nothing can hold up or displace a STOP:
//! - [`ControllerPort::stop`] goes out of band: never queued behind a request, never dropped;
//!   each stop has a number, and the snapshot says which one the controller has taken;
//! - [`ControllerPort::stick`] writes a latest-value slot per stick: a flood of samples only
//!   overwrites the slot, it neither delays nor displaces a request;
//! - [`ControllerPort::send`] queues the other requests in order; each motion is answered by an
//!   event that names it.
//!
//! The work cell ([`ControllerPort::set_cell`]) goes through a latest-value slot of its own: it
//! is rare and large, and the newest description is the only one that matters.

use thiserror::Error;

use super::{Event, Request, Snapshot};
use crate::cell::CellModel;
use crate::control::sticks::{STICKS, StickSample};

/// Why something could not be delivered.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Error)]
pub enum PortError {
    /// The request queue is full: the controller is not keeping up.
    #[error("the controller's request queue is full")]
    Full,
    /// The controller is gone.
    #[error("the controller is not running")]
    Disconnected,
    /// A number was not finite, or a stick is not one of the four.
    #[error("a stick sample that is not a number, or no such stick")]
    Invalid,
    /// The controller drives another arm than the console's model (a node's): nothing is sent
    /// to it but a STOP.
    #[error("the node drives another arm than this console's")]
    OtherArm,
}

/// Requests in, snapshots and events out.
pub trait ControllerPort {
    /// Asks for a protective stop, out of band; never blocks. Returns the stop's number, which
    /// [`Snapshot::stop_seq`] reaches once the controller has taken it.
    ///
    /// # Errors
    /// [`PortError::Disconnected`] when the controller is gone (its drives are stopped already).
    fn stop(&mut self) -> Result<u64, PortError>;

    /// Writes stick `stick`'s (0-based) latest deflection; never blocks, never queues.
    ///
    /// # Errors
    /// [`PortError::Invalid`] for a non-finite deflection or a stick out of range;
    /// [`PortError::Disconnected`] when the controller is gone.
    fn stick(&mut self, stick: usize, sample: StickSample) -> Result<(), PortError>;

    /// Queues a request; never blocks.
    ///
    /// # Errors
    /// [`PortError`] when the request cannot be queued.
    fn send(&mut self, request: Request) -> Result<(), PortError>;

    /// The latest state; never blocks. A controller that died reports
    /// [`super::Fault::WorkerGone`] or [`super::Fault::Panicked`] in it.
    fn latest(&mut self) -> Snapshot;

    /// The next event, if any; never blocks.
    fn poll_event(&mut self) -> Option<Event>;

    /// The work cell to keep the arm out of: the newest replaces the last, whole.
    ///
    /// # Errors
    /// [`PortError::Invalid`] for a cell that is not valid (the floor missing, a number that is
    /// not finite, margins that do not make sense: the cell in force stays);
    /// [`PortError::Disconnected`] when the controller is gone.
    fn set_cell(&mut self, cell: CellModel) -> Result<(), PortError>;

    /// What is true of the arm when [`ControllerPort::stop`] fails on this port, in words for
    /// the operator (what stopped it already, and what to do).
    fn stop_failure(&self) -> String {
        "the stop could not be delivered".to_owned()
    }

    /// A STOP that any thread may give without the console's own loop (a gamepad read on a
    /// thread of its own), if this port has one.
    fn stop_signal(&self) -> Option<std::sync::Arc<dyn StopSignal>> {
        None
    }
}

/// A STOP given from any thread, never blocking: the console's loop may be the thing that is
/// stuck (a minimised window, a long computation).
pub trait StopSignal: Send + Sync {
    /// Asks for a protective stop; whether it left (a link that is down: it did not).
    fn stop(&self) -> bool;
}

/// Checks a stick sample at the port's boundary.
///
/// # Errors
/// [`PortError::Invalid`] for a stick out of range or a non-finite axis.
pub fn check_stick(stick: usize, sample: &StickSample) -> Result<(), PortError> {
    if stick < STICKS && sample.axes.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(PortError::Invalid)
    }
}

/// The latest sample of every stick, with a count of the samples written to each (so that the
/// controller can tell a new sample, even an equal one, from silence).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct StickSlots {
    /// The latest sample of each stick.
    pub samples: [StickSample; STICKS],
    /// How many samples each stick has written.
    pub written: [u64; STICKS],
}

impl StickSlots {
    /// Writes a sample of `stick` (checked by the caller).
    pub fn write(&mut self, stick: usize, sample: StickSample) {
        if let (Some(slot), Some(n)) = (self.samples.get_mut(stick), self.written.get_mut(stick)) {
            *slot = sample;
            *n += 1;
        }
    }

    /// The sticks written since `seen` (as [`StickSlots::written`] was then), and updates `seen`.
    pub fn fresh(&self, seen: &mut [u64; STICKS]) -> impl Iterator<Item = (usize, StickSample)> {
        let fresh: [bool; STICKS] = std::array::from_fn(|s| self.written[s] != seen[s]);
        *seen = self.written;
        let samples = self.samples;
        (0..STICKS).filter(move |s| fresh[*s]).map(move |s| (s, samples[s]))
    }
}

/// The console holds its controller as a boxed port: a thread on the desktop, a Web Worker in
/// the browser.
impl ControllerPort for Box<dyn ControllerPort> {
    fn stop(&mut self) -> Result<u64, PortError> {
        (**self).stop()
    }

    fn stick(&mut self, stick: usize, sample: StickSample) -> Result<(), PortError> {
        (**self).stick(stick, sample)
    }

    fn send(&mut self, request: Request) -> Result<(), PortError> {
        (**self).send(request)
    }

    fn latest(&mut self) -> Snapshot {
        (**self).latest()
    }

    fn poll_event(&mut self) -> Option<Event> {
        (**self).poll_event()
    }

    fn set_cell(&mut self, cell: CellModel) -> Result<(), PortError> {
        (**self).set_cell(cell)
    }

    fn stop_failure(&self) -> String {
        (**self).stop_failure()
    }

    fn stop_signal(&self) -> Option<std::sync::Arc<dyn StopSignal>> {
        (**self).stop_signal()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fresh_samples_are_told_from_silence() {
        let mut slots = StickSlots::default();
        let mut seen = [0; STICKS];
        assert_eq!(slots.fresh(&mut seen).count(), 0);
        slots.write(1, StickSample { axes: [0.5, 0.0, 0.0] });
        slots.write(1, StickSample { axes: [0.5, 0.0, 0.0] });
        let fresh: Vec<_> = slots.fresh(&mut seen).collect();
        assert_eq!(fresh, vec![(1, StickSample { axes: [0.5, 0.0, 0.0] })]);
        assert_eq!(slots.fresh(&mut seen).count(), 0, "nothing new");
        assert!(check_stick(4, &StickSample::default()).is_err());
        assert!(check_stick(0, &StickSample { axes: [f64::NAN, 0.0, 0.0] }).is_err());
    }
}
