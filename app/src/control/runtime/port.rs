//! The controller's message interface as the console sees it, whatever runs the controller (a
//! native thread, a Web Worker, or the caller's own thread in simulated time).

use thiserror::Error;

use super::{Event, Request, Snapshot};

/// Why a request could not be delivered.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Error)]
pub enum PortError {
    /// The request queue is full: the controller is not keeping up.
    #[error("the controller's request queue is full")]
    Full,
    /// The controller is gone.
    #[error("the controller is not running")]
    Disconnected,
}

/// Requests in, snapshots and events out.
pub trait ControllerPort {
    /// Sends a request; never blocks.
    ///
    /// # Errors
    /// [`PortError`] when the request cannot be queued.
    fn send(&mut self, request: Request) -> Result<(), PortError>;

    /// The latest state; never blocks. A controller that died reports
    /// [`super::Fault::WorkerGone`] or [`super::Fault::Panicked`] in it.
    fn latest(&mut self) -> Snapshot;

    /// The next event, if any; never blocks.
    fn poll_event(&mut self) -> Option<Event>;
}

/// The console holds its controller as a boxed port: a thread on the desktop, a Web Worker in
/// the browser.
impl ControllerPort for Box<dyn ControllerPort> {
    fn send(&mut self, request: Request) -> Result<(), PortError> {
        (**self).send(request)
    }

    fn latest(&mut self) -> Snapshot {
        (**self).latest()
    }

    fn poll_event(&mut self) -> Option<Event> {
        (**self).poll_event()
    }
}
