//! The runtime: the three levels stepped together by [`Controller`], behind one message interface
//! ([`ControllerPort`]: requests in, state snapshots and events out), run either in a named worker
//! thread on a fixed-rate real-time loop ([`ControllerThread`]) or in simulated time, as fast as
//! possible, in the caller's thread ([`SteppedController`]). Both run the same `tick`, so identical
//! inputs give identical trajectories.

mod admission;
mod config;
mod controller;
mod messages;
mod port;
mod stepped;
mod timing;
mod worker;

pub use config::{ConfigError, ControllerConfig};
pub use controller::Controller;
pub use messages::{
    BlockReason, Event, Fault, Motion, MotionKind, MotionState, Refusal, Request, Snapshot,
    TraceSample,
};
pub use port::{ControllerPort, PortError};
pub use stepped::SteppedController;
pub use timing::TimingStats;
pub use worker::{Clock, ControllerThread};
