//! The runtime: the three levels stepped together by [`Controller`], behind one message interface
//! ([`ControllerPort`]: requests in, state snapshots and events out), run either in a named worker
//! thread on a fixed-rate real-time loop ([`ControllerThread`]) or in simulated time, as fast as
//! possible, in the caller's thread ([`SteppedController`]), or in the browser in a dedicated Web
//! Worker (`web_worker`, reached from the page through `WorkerPort`, with the messages of
//! [`web_messages`]). All run the same `tick`, so identical inputs give identical trajectories.

mod admission;
pub use admission::admit;
mod config;
mod controller;
mod holder_watch;
mod messages;
mod port;
mod priority;
mod stepped;
mod timing;
pub mod web_messages;
#[cfg(target_arch = "wasm32")]
mod web_port;
#[cfg(target_arch = "wasm32")]
pub mod web_worker;
mod worker;

pub use config::{ConfigError, ControllerConfig};
pub use controller::Controller;
pub use holder_watch::{HolderWatch, holder_token};
pub use messages::{
    BlockReason, Event, Fault, InvalidPart, Level, MAX_TOOL_OFFSET_M, Motion, MotionKind,
    MotionState, Refusal, Request, Snapshot, TraceSample,
};
pub use port::{ControllerPort, PortError, StickSlots, StopSignal, check_stick};
pub use priority::take_realtime_priority;
pub use stepped::SteppedController;
pub use timing::{LoopTiming, TimingStats};
#[cfg(target_arch = "wasm32")]
pub use web_port::{WorkerPort, WorkerWatch};
pub use worker::{Clock, ControllerThread, LeasedPort, StopHandle};
